"""A study saved as it runs: a directory of Parquet files that a rerun resumes from.

The directory (conventionally named ``*.parquet``) holds

* ``_study.json``, the manifest: the experiment's name, the metrics, the table's columns, number of
  rows and hash, and the package's version (the leading underscore keeps it out of what
  ``pandas.read_parquet`` reads);
* one ``part-<first run>.parquet`` per finished task: its runs' parameters, metrics, ``outcome`` and
  ``seconds``, indexed by ``run``. Each is written to a hidden temporary name first and then moved
  into place with ``os.replace``, so a study killed while writing leaves no half file.

``pandas.read_parquet(path)`` reads the whole result (rows in the order of the files; sort by the
index for table order); :func:`read_study` does so, checks that no run is saved twice and sorts.
"""

import json
import os
import uuid

from ..errors import ScaraValueError

__all__ = ["MANIFEST", "StudyStore", "read_study"]

MANIFEST = "_study.json"
"""The manifest's file name inside a study's directory."""


def read_study(path):
    """The rows saved in a study's directory, in table order.

    Parameters
    ----------
    path : str or os.PathLike
        The study's directory.

    Returns
    -------
    pandas.DataFrame
        The saved rows (all of them once the study is complete), index ``run``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``path`` is not a study's directory, or a run is saved twice (the store never does this).
    """
    import pandas as pd

    if not os.path.isfile(os.path.join(path, MANIFEST)):
        raise ScaraValueError(f"path {os.fspath(path)!r} is not a study's directory (it has no {MANIFEST})")
    parts = sorted(f for f in os.listdir(path) if f.startswith("part-") and f.endswith(".parquet"))
    if not parts:
        return None
    frame = pd.concat([pd.read_parquet(os.path.join(path, f)) for f in parts])
    twice = frame.index[frame.index.duplicated()]
    if len(twice):
        raise ScaraValueError(f"path {os.fspath(path)!r} holds runs saved twice: {sorted(set(twice.tolist()))}")
    return frame.sort_index()


class StudyStore:
    """The directory of one study: its manifest checked or written, its saved rows, new parts written.

    Parameters
    ----------
    path : str or os.PathLike
        The directory; created when missing.
    manifest : dict
        What identifies the study (experiment, metrics, columns, rows, table hash, version); an
        existing directory must hold the same.

    Attributes
    ----------
    path : str
        The directory.
    saved : pandas.DataFrame or None
        The rows saved before (a resumed study), index ``run``; ``None`` when there are none.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``path`` is a file, a non-empty directory that is not a study, or the directory of a
        different study (the message says what differs).
    """

    def __init__(self, path, manifest):
        self.path = os.fspath(path)
        if os.path.exists(self.path) and not os.path.isdir(self.path):
            raise ScaraValueError(f"path must be a directory for the study's Parquet files, got the file {self.path!r}")
        os.makedirs(self.path, exist_ok=True)
        file = os.path.join(self.path, MANIFEST)
        if os.path.isfile(file):
            with open(file) as f:
                _check_same(self.path, json.load(f), manifest)
        else:
            if any(not f.startswith(".") for f in os.listdir(self.path)):
                raise ScaraValueError(f"path {self.path!r} is a non-empty directory that holds no study ({MANIFEST})")
            self._write_atomic(MANIFEST, json.dumps(manifest, indent=1).encode())
        for f in os.listdir(self.path):  # temporary files of a study killed while writing
            if f.startswith(".") and f.endswith(".tmp"):
                os.remove(os.path.join(self.path, f))
        self.saved = read_study(self.path)

    def saved_runs(self):
        """The run numbers saved so far.

        Returns
        -------
        set of int
            Runs of the table already saved.
        """
        return set() if self.saved is None else set(self.saved.index.tolist())

    def write(self, frame):
        """Save the rows of one finished task as one Parquet file, atomically.

        Parameters
        ----------
        frame : pandas.DataFrame
            Its rows (parameters, metrics, ``outcome``, ``seconds``), index ``run``; none saved before.
        """
        import io

        buffer = io.BytesIO()
        frame.to_parquet(buffer, index=True)  # the index a column, also when it is a range
        self._write_atomic(f"part-{int(frame.index[0]):07d}.parquet", buffer.getvalue())

    def _write_atomic(self, name, data):
        tmp = os.path.join(self.path, f".{name}.{uuid.uuid4().hex}.tmp")
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, os.path.join(self.path, name))


def _check_same(path, found, wanted):
    for key in ("experiment", "metrics", "columns", "rows", "table_hash", "version"):
        if found.get(key) != wanted.get(key):
            what = {"metrics": "its metrics differ", "experiment": "its experiment differs",
                    "version": "it was saved by another version of scara"}.get(key, "its table differs")
            raise ScaraValueError(
                f"path {path!r} holds a different study: {what} ({key} {found.get(key)!r} there, "
                f"{wanted.get(key)!r} here); give another path, or delete the directory to start over"
            )
