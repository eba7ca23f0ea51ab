"""Where numba caches the package's compiled kernels, chosen before anything is compiled.

Every module that compiles with numba imports this module first and passes ``cache=ENABLED``
to ``njit``. The choice, made once per process:

1. ``NUMBA_CACHE_DIR`` set by the user: numba uses it (nothing is changed).
2. The package folder is writable: numba's default, ``__pycache__`` beside each source file
   (where a shipped warm cache also lives).
3. The package folder is not writable (a system-wide or container install): the per-user
   directory ``$XDG_CACHE_HOME/scara-numba`` (default ``~/.cache/scara-numba``) becomes
   ``NUMBA_CACHE_DIR`` for this process (and its children), after copying into it the shipped
   cache files of the package's ``__pycache__`` folders that are missing there or newer than
   its copies, so a warm cache still loads instead of recompiling. Numba then also caches other
   code of the same process there.
4. Nothing writable: caching is switched off, with one ``RuntimeWarning``; the kernels
   compile in every new process (seconds).

The outcome is in :data:`MODE` (``"user"``, ``"package"``, ``"per-user"``, ``"off"``) and
:data:`CACHE_DIR` (the directory used, or ``None`` when caching is off).

A cold cache costs about a minute at a notebook's start (part of it while ``scara.experiments`` is
imported: the control laws have explicit signatures and compile when their modules load). So that
minute does not pass without a word, this module listens to numba's ``"numba:compile"`` event, which
numba broadcasts only when it really compiles (not when it loads a function from the cache): at the
first compilation of a function of the package it prints :data:`NOTICE` once, and
:func:`end_compile_notice` (called at the end of
:func:`scara.experiments.warm_up() <scara.experiments.warmup.warm_up>`) prints the time it
took and stops listening. With a warm cache nothing is printed. In a Jupyter kernel the lines go to
stdout (a plain line under the cell; the book's pages drop it with the first cell's tag
``remove-stdout``); elsewhere to stderr, so that they never mix with what a program prints.
"""

import hashlib
import os
import shutil
import sys
import tempfile
import time
import warnings
from pathlib import Path

__all__ = ["CACHE_DIR", "ENABLED", "MODE", "NOTICE", "PACKAGE_DIR", "cache_subpath", "end_compile_notice",
           "user_cache_root"]

ENV = "NUMBA_CACHE_DIR"
PACKAGE_DIR = Path(os.path.abspath(os.path.dirname(__file__)))  # as numba spells source paths
_CACHE_SUFFIXES = (".nbi", ".nbc")


def _writable(directory):
    """Whether files can be created in ``directory`` (created if missing), tested as numba does."""
    try:
        os.makedirs(directory, exist_ok=True)
        tempfile.TemporaryFile(dir=directory).close()
    except OSError:
        return False
    return True


def _source_dirs():
    """Folders of the package that hold Python sources (each has its own ``__pycache__``)."""
    dirs = []
    for root, subdirs, files in os.walk(PACKAGE_DIR):
        subdirs[:] = sorted(d for d in subdirs if d != "__pycache__" and not d.startswith("."))
        if any(f.endswith(".py") for f in files):
            dirs.append(Path(root))
    return dirs


def cache_subpath(directory):
    """The sub-folder numba uses under ``NUMBA_CACHE_DIR`` for sources in ``directory``.

    Numba's rule (``_CacheLocator.get_suitable_cache_subpath``): the folder's name, ``_``, and the
    SHA-1 of its absolute path.

    Parameters
    ----------
    directory : str or os.PathLike
        A folder holding compiled source files.

    Returns
    -------
    str
    """
    path = os.path.abspath(directory)
    return "_".join([os.path.split(path)[-1], hashlib.sha1(path.encode()).hexdigest()])


def user_cache_root():
    """The per-user cache folder: ``$XDG_CACHE_HOME/scara-numba`` or ``~/.cache/scara-numba``."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "scara-numba"


def _seed(root, dirs):
    """Copy the shipped cache files of ``dirs``' ``__pycache__`` into ``root`` where missing or older."""
    for d in dirs:
        shipped = d / "__pycache__"
        if not shipped.is_dir():
            continue
        target = root / cache_subpath(d)
        for src in shipped.iterdir():
            if src.suffix not in _CACHE_SUFFIXES:
                continue
            dst = target / src.name
            try:
                if not dst.exists() or dst.stat().st_mtime < src.stat().st_mtime:
                    target.mkdir(parents=True, exist_ok=True)
                    shutil.copy2(src, dst)
            except OSError:  # an unreadable shipped file: numba compiles that function instead
                continue


def _configure():
    if os.environ.get(ENV):
        return "user", os.environ[ENV]
    dirs = _source_dirs()
    if all(_writable(d / "__pycache__") for d in dirs):
        return "package", str(PACKAGE_DIR)
    root = user_cache_root()
    if _writable(root):
        _seed(root, dirs)
        os.environ[ENV] = str(root)
        if "numba" in sys.modules:  # numba read its configuration at import: read it again
            from numba.core import config

            config.reload_config()
        return "per-user", str(root)
    warnings.warn(
        f"scara: neither the package folder {PACKAGE_DIR} nor {root} is writable, so numba's cache is off "
        f"and the kernels compile in every process; set {ENV} to a writable folder to cache them",
        RuntimeWarning,
        stacklevel=2,
    )
    return "off", None


MODE, CACHE_DIR = _configure()
"""The choice made at import: ``MODE`` is ``"user"``, ``"package"``, ``"per-user"`` or ``"off"`` (in the
order above), ``CACHE_DIR`` the folder numba caches in (``None`` when the cache is off)."""
ENABLED = MODE != "off"


NOTICE = (
    "compiling the simulation kernels once (about a minute on first use; cached for later sessions)..."
    if ENABLED
    else "compiling the simulation kernels (about a minute; numba's cache is off, so every session compiles them)..."
)
"""The line printed when a function of the package first compiles in a process."""


def _say(line):
    """Print ``line`` to stdout in a Jupyter kernel, to stderr elsewhere, at once."""
    in_kernel = type(sys.stdout).__module__.startswith("ipykernel")
    print(line, file=sys.stdout if in_kernel else sys.stderr, flush=True)


def _ours(dispatcher):
    module = getattr(getattr(dispatcher, "py_func", None), "__module__", None) or ""
    return module == __package__ or module.startswith(__package__ + ".")


def _listen():
    """Register, after the cache folder is chosen (importing numba reads it), the listener that prints
    :data:`NOTICE` at the first compilation of a function of the package; returns it."""
    from numba.core import event

    class CompileNotice(event.Listener):
        started = None  # time.monotonic() of the first compilation, once there was one

        def on_start(self, ev):
            if self.started is None and _ours(ev.data.get("dispatcher")):
                self.started = time.monotonic()
                _say(NOTICE)

        def on_end(self, ev):
            pass

    listener = CompileNotice()
    event.register("numba:compile", listener)
    return listener


_notice = _listen()


def end_compile_notice():
    """Stop announcing compilations; if :data:`NOTICE` was printed, print how long the compilation took.

    Returns
    -------
    float or None
        Seconds from the first compilation to now, or None when nothing compiled since the import (a warm
        cache) or the notice was already ended.
    """
    global _notice
    if _notice is None:
        return None
    from numba.core import event

    event.unregister("numba:compile", _notice)
    started, _notice = _notice.started, None
    if started is None:
        return None
    elapsed = time.monotonic() - started
    _say(f"compiled in {elapsed:.0f} s.")
    return elapsed
