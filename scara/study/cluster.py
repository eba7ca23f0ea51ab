"""Where a study runs: a Dask cluster, given, found or started, and the warm-up of its workers.

:func:`connect` gives a ``distributed.Client`` for the ``client`` argument of
:func:`~scara.study.runner.run_study`:

* a ``Client``: used as it is, and left open;
* a scheduler's address (``"tcp://127.0.0.1:8786"``): connected, and the connection closed after;
* ``None``: the address in the environment variable :data:`ENV_SCHEDULER` when it is set, else a
  local cluster started for the study and closed after it, one worker process per core
  (``os.cpu_count()``), one thread each, listening on 127.0.0.1 only, with no dashboard.

The workers, and the scheduler (it unpickles the tasks, which name the package's functions), must
import the same ``scara`` (and the module of the experiment): the local cluster's processes inherit
this one's environment and ``sys.path``; a scheduler and workers started by hand need the same
installation (or ``PYTHONPATH``).

Each worker runs the experiment's warm-up once through a :class:`~scara.study.warm.WarmUp` plugin, registered under a
name derived from the warm-up function, so registering it again (the next study on the same cluster)
does nothing.
"""

import contextlib
import logging
import os

from ..errors import ScaraValueError
from ..validate import int_index, show

__all__ = [
    "ENV_SCHEDULER", "CONNECT_TIMEOUT", "check_client", "connect", "local_cluster", "worker_count", "register_warm_up",
]

ENV_SCHEDULER = "SCARA_DASK_SCHEDULER"
"""The environment variable holding the address of the scheduler a study runs on by default."""

CONNECT_TIMEOUT = 30.0
"""How long connecting to a scheduler may take, s."""


def check_client(client):
    """``client`` checked: None, a scheduler address or a ``distributed.Client``.

    Parameters
    ----------
    client : object
        A study's ``client`` argument.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``client`` is of another type.
    """
    from distributed import Client

    if client is None or isinstance(client, (Client, str)):
        return
    raise ScaraValueError(f"client must be None, a scheduler address (str) or a distributed.Client, got {show(client)}")


def _connect_address(address, name):
    from distributed import Client

    try:
        return Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as e:
        raise ScaraValueError(f"{name} = {address!r}: no Dask scheduler could be reached there ({e})") from None


@contextlib.contextmanager
def connect(client):
    """A Dask client for a study, closed after it when the study opened it.

    Parameters
    ----------
    client : distributed.Client, str or None
        A client (used, left open), a scheduler's address (connected, closed after) or ``None``
        (:data:`ENV_SCHEDULER`'s address if set, else a local cluster started and closed).

    Yields
    ------
    distributed.Client
        The client to submit the study's tasks to.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``client`` is of another type, or no scheduler answers at the address.
    """
    from distributed import Client

    check_client(client)
    if isinstance(client, Client):
        yield client
        return
    address = client if client is not None else os.environ.get(ENV_SCHEDULER) or None
    if address is not None:
        name = "client" if client is not None else f"the environment variable {ENV_SCHEDULER}"
        own = _connect_address(address, name)
        try:
            yield own
        finally:
            own.close()
        return
    with local_cluster() as cluster, Client(cluster, set_as_default=False) as own:
        yield own


def local_cluster(workers=None):
    """A local Dask cluster as a study starts one: a worker process per core, one thread each, 127.0.0.1 only.

    Every server of it (the scheduler, the workers, their nannies, the scheduler's HTTP routes) listens on
    127.0.0.1 at a free port; no dashboard; logs only for errors.

    Parameters
    ----------
    workers : int, optional
        Worker processes, >= 1; ``None``: ``os.cpu_count()``.

    Returns
    -------
    distributed.LocalCluster
        The started cluster (a context manager; close it after).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``workers`` is not an integer >= 1.
    """
    from distributed import LocalCluster

    workers = os.cpu_count() or 1 if workers is None else int_index(workers, "workers", low=1)
    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                        dashboard_address=None, silence_logs=logging.ERROR,
                        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"})


def worker_count(client):
    """How many workers the cluster has now (at least 1, for the batching rule).

    Parameters
    ----------
    client : distributed.Client
        A connected client.

    Returns
    -------
    int
        The number of workers, >= 1.
    """
    return max(1, len(client.scheduler_info(n_workers=-1).get("workers", {})))


def register_warm_up(client, warm):
    """Have every worker of the cluster run ``warm`` once; nothing when ``warm`` is None.

    Parameters
    ----------
    client : distributed.Client
        The study's client.
    warm : callable or None
        The experiment's warm-up (``ExperimentInfo.warm``).
    """
    if warm is None:
        return
    from .warm import WarmUp

    plugin = WarmUp(warm)
    client.register_plugin(plugin, name=plugin.name)
