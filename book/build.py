"""Build the book with Jupyter Book, its sources read (and its notebooks executed) by several processes.

``jupyter-book build`` runs Sphinx with one process. Its Python entry point takes a number of processes
(Sphinx's ``-j``), which this script passes: Sphinx reads the sources in chunks, one process per chunk,
up to ``--jobs`` at a time, so that two notebooks execute at once on a 2-core machine.
(``book/parallel_read.py`` lets Sphinx do it.)

The book's studies and precomputed sweeps go through :mod:`scara.study`. The long ones (the robustness
study) run on one Dask cluster for the whole build, a worker process per core started here: its address
goes to the notebooks' kernels in ``SCARA_DASK_SCHEDULER``, so no notebook starts a cluster of its own.
The short ones (a slider's few runs, under :data:`scara.study.runner.IN_PROCESS_SECONDS`) stay in their
kernel: sent to the cluster they made the build slower (measured: benchmarks/README.md, "Studies on
Dask"). ``--no-cluster`` leaves the variable as it is (a long study then starts a cluster of its own).
Every other argument goes to ``jupyter-book build``::

    python book/build.py --jobs 2 --all .
"""

import argparse
import contextlib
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
    parser.add_argument("--no-cluster", dest="cluster", action="store_false",
                        help="no Dask cluster for the build's studies (SCARA_DASK_SCHEDULER left as it is)")
    args, rest = parser.parse_known_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs must be at least 1, got {args.jobs}")
    import jupyter_book.sphinx as sphinx_build
    from jupyter_book.cli.main import main as cli

    sphinx_build.build_sphinx = functools.partial(sphinx_build.build_sphinx, jobs=args.jobs)
    with study_cluster() if args.cluster else contextlib.nullcontext():
        try:
            cli(["build", *rest], standalone_mode=False)
        except SystemExit as exc:
            return int(exc.code or 0)
    return 0


@contextlib.contextmanager
def study_cluster():
    """A local Dask cluster for the build (:func:`scara.study.cluster.local_cluster`), its address in
    ``SCARA_DASK_SCHEDULER`` while it runs (the variable restored after)."""
    from scara.study.cluster import ENV_SCHEDULER, local_cluster

    before = os.environ.get(ENV_SCHEDULER)
    with local_cluster() as cluster:
        os.environ[ENV_SCHEDULER] = cluster.scheduler_address
        print(f"book/build.py: the studies run on {cluster.scheduler_address} ({len(cluster.workers)} workers)",
              flush=True)
        try:
            yield cluster
        finally:
            if before is None:
                os.environ.pop(ENV_SCHEDULER, None)
            else:
                os.environ[ENV_SCHEDULER] = before


if __name__ == "__main__":
    sys.exit(main())
