"""nbval's output check on the notebooks the book build executed, without executing them again.

``make test`` builds the book first, and the build executes every notebook (``jupyter-book build
--all``, which fails on any cell error) and writes the executed copies to ``_build/jupyter_execute``.
Running ``pytest --nbval-lax notebooks/`` afterwards would execute every notebook a second time only
to compare the outputs of the marked summary cells. This test makes that comparison on the build's
executed copies instead, the way ``pytest --nbval-lax --nbval-sanitize-with tests/nbval_sanitize.cfg``
does: the cells marked with the tag ``nbval-check-output`` (or the comment ``# NBVAL_CHECK_OUTPUT``)
are found with nbval's own marker readers, streams are merged with nbval's ``coalesce_streams``, the
regexes of ``tests/nbval_sanitize.cfg`` are applied to both sides, and the same output keys are
skipped (metadata, execution counts, widget model ids, PNG/JPEG data).

The executed copy must be newer than the notebook: a stale build fails the test rather than
comparing old outputs. ``pytest --nbval-lax ... notebooks/NN_x.ipynb`` still checks one notebook by
executing it, while working on it.
"""

from __future__ import annotations

import copy
import re
from collections import defaultdict
from pathlib import Path

import nbformat
import pytest
from nbval.plugin import (
    coalesce_streams,
    find_comment_markers,
    find_metadata_tags,
    get_sanitize_patterns,
    transform_streams_for_comparison,
)

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
EXECUTED = ROOT / "_build" / "jupyter_execute" / "notebooks"
SANITIZE = ROOT / "tests" / "nbval_sanitize.cfg"
# the keys nbval 0.11 skips when it compares (IPyNbFile.skip_compare, without --nbdime)
SKIP_COMPARE = {
    "metadata",
    "traceback",
    "prompt_number",
    "output_type",
    "name",
    "execution_count",
    "application/vnd.jupyter.widget-view+json",
    "image/png",
    "image/jpeg",
}
PATTERNS = get_sanitize_patterns(SANITIZE.read_text(encoding="utf-8"))


def _sanitize(value):
    if not isinstance(value, str):
        return value
    for regex, replace in PATTERNS:
        value = re.sub(regex, replace, value)
    return value


def _flatten(outputs) -> dict:
    """nbval's comparison form: every kept key (``data`` flattened) to the list of its sanitized values."""
    flat = defaultdict(list)
    # nbval's coalesce_streams merges streams in place: work on a copy
    for output in transform_streams_for_comparison(coalesce_streams(copy.deepcopy(outputs))):
        for key, value in output.items():
            if key in SKIP_COMPARE:
                continue
            if key == "data":
                for mime, data in value.items():
                    if mime not in SKIP_COMPARE:
                        flat[mime].append(_sanitize(data))
            else:
                flat[key].append(_sanitize(value))
    return dict(flat)


def _checked(cell) -> bool:
    markers = dict(find_comment_markers(cell.source))
    markers.update(dict(find_metadata_tags(cell.metadata)))
    return bool(markers.get("check")) and not markers.get("skip")


def test_every_notebook_has_an_executed_copy():
    assert NOTEBOOKS, "no notebook found"
    missing = [nb.name for nb in NOTEBOOKS if not (EXECUTED / nb.name).is_file()]
    if missing:
        pytest.fail(f"not executed by the book build: {missing}; run `make book` first", pytrace=False)


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=[nb.stem for nb in NOTEBOOKS])
def test_marked_outputs_match_the_stored_ones(notebook: Path):
    executed_path = EXECUTED / notebook.name
    if not executed_path.is_file():
        pytest.fail(f"{executed_path} is missing: run `make book` first", pytrace=False)
    if executed_path.stat().st_mtime < notebook.stat().st_mtime:
        pytest.fail(f"{executed_path} is older than {notebook.name}: run `make book` again", pytrace=False)
    stored = nbformat.read(notebook, as_version=4)
    executed = nbformat.read(executed_path, as_version=4)
    ran = {cell.get("id"): cell for cell in executed.cells if cell.cell_type == "code"}
    marked = [cell for cell in stored.cells if cell.cell_type == "code" and _checked(cell)]
    failures = []
    for cell in marked:
        assert cell.outputs, f"{notebook.name}: marked cell {cell.get('id')} has no stored output"
        fresh = ran.get(cell.get("id"))
        assert fresh is not None, f"{notebook.name}: cell {cell.get('id')} not in the executed copy"
        want, got = _flatten(cell.outputs), _flatten(fresh.outputs)
        if want != got:
            failures.append(f"cell {cell.get('id')}:\n  stored:   {want}\n  executed: {got}")
    assert not failures, f"{notebook.name}: outputs differ from the stored ones\n" + "\n".join(failures)


def test_the_comparison_sees_a_changed_number():
    """The check can fail: a changed digit in a stream is a difference, a changed address is not."""
    out = [nbformat.v4.new_output("stream", name="stdout", text="rank: 8 at 0x7f00aa\n")]
    same = [nbformat.v4.new_output("stream", name="stdout", text="rank: 8 at 0x55bb01\n")]
    other = [nbformat.v4.new_output("stream", name="stdout", text="rank: 9 at 0x7f00aa\n")]
    assert _flatten(out) == _flatten(same)
    assert _flatten(out) != _flatten(other)
