"""Build the book with Jupyter Book, its sources read (and its notebooks executed) by several processes.

``jupyter-book build`` runs Sphinx with one process. Its Python entry point takes a number of processes
(Sphinx's ``-j``), which this script passes: Sphinx reads the sources in chunks, one process per chunk,
up to ``--jobs`` at a time, so that two notebooks execute at once on a 2-core machine.
(``book/parallel_read.py`` lets Sphinx do it.) Every other argument goes to ``jupyter-book build``::

    python book/build.py --jobs 2 --all .
"""

import argparse
import functools
import os
import sys


def main(argv=None):
    """Run ``jupyter-book build`` with Sphinx's number of processes set.

    Parameters
    ----------
    argv : list of str, optional
        ``[--jobs N] ARGS...``; ``ARGS`` go to ``jupyter-book build``. ``N`` defaults to the number of cores.

    Returns
    -------
    int
        The exit status of ``jupyter-book build``.
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="processes that read the sources (default: the number of cores)")
    args, rest = parser.parse_known_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs must be at least 1, got {args.jobs}")
    import jupyter_book.sphinx as sphinx_build
    from jupyter_book.cli.main import main as cli

    sphinx_build.build_sphinx = functools.partial(sphinx_build.build_sphinx, jobs=args.jobs)
    try:
        cli(["build", *rest], standalone_mode=False)
    except SystemExit as exc:
        return int(exc.code or 0)
    return 0


if __name__ == "__main__":
    sys.exit(main())
