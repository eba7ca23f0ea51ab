"""How many runs go into one task: the batching rule of a study.

Scheduling a task on a Dask cluster costs a few milliseconds (sending it, the result back, the
bookkeeping on both ends); a run of the book's experiments, tens of milliseconds. One run per task
would spend a sizeable share of the time on scheduling, so runs are batched: with ``batch=None`` a
first task of one run (the pilot) measures how long a run takes, ``t_run``; the rest go in tasks of

.. math:: b = \\max\\bigl(1, \\min(\\operatorname{round}(T / t_{run}),\\ \\lfloor n / (4 w) \\rfloor)\\bigr)

runs, with ``T`` = :data:`TASK_SECONDS`, ``n`` the runs left and ``w`` the workers: a task lasts
about ``T``, whose scheduling cost is then well under 5 % of it, and each worker still gets at least
four tasks while there are enough runs (so the load evens out and a lost worker costs little). The
last ``w b`` runs, the cluster's last round, go in tasks of ``max(1, b // 4)`` runs
(:func:`batches`): the worker that finishes first then waits on a quarter of a task at most, not a
whole one. A fixed ``batch`` is taken as it is.
"""

import math

from ..validate import int_index

__all__ = [
    "TASK_SECONDS", "TASKS_PER_WORKER", "check_batch", "batch_size", "batches", "tail_size", "task_count",
]

TASK_SECONDS = 0.5
"""Aimed-at compute time of one task, s."""

TASKS_PER_WORKER = 4
"""The fewest tasks each worker gets while there are enough runs."""


def check_batch(batch):
    """``batch`` checked: ``None`` (automatic) or an int >= 1.

    Parameters
    ----------
    batch : int or None
        Runs per task, or ``None``.

    Returns
    -------
    int or None
        ``batch`` as a Python int, or ``None``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``batch`` is not None nor an integer >= 1 (a bool, a float or a string is refused).
    """
    return None if batch is None else int_index(batch, "batch", low=1)


def batch_size(run_seconds, runs, workers):
    """The automatic batch: runs per task after the pilot (the rule of the module's docstring).

    Parameters
    ----------
    run_seconds : float
        The pilot run's compute time, s (>= 0; 0 for a run too short to time).
    runs : int
        Runs left to schedule.
    workers : int
        Workers of the cluster, >= 1.

    Returns
    -------
    int
        Runs per task, >= 1.
    """
    by_time = math.inf if run_seconds <= 0 else round(TASK_SECONDS / run_seconds)
    by_load = runs // (TASKS_PER_WORKER * max(1, workers))
    return int(max(1, min(by_time, by_load)))


def batches(runs, size, workers=None):
    """``runs`` cut into consecutive batches of ``size``; with ``workers``, the last round tapered.

    With ``workers`` (the automatic batching), the last ``workers * size`` runs, one round of the
    cluster, go in batches of :func:`tail_size` instead: when the workers finish at different times,
    the one left working then waits on a quarter of a task, not a whole one.

    Parameters
    ----------
    runs : list of int
        Run numbers, in table order.
    size : int
        Runs per batch, >= 1.
    workers : int, optional
        Workers of the cluster, >= 1; ``None``: no tapering (a fixed ``batch``).

    Returns
    -------
    list of list of int
        The batches (the last of each size may be shorter).
    """
    def cut(part, n):
        return [part[i:i + n] for i in range(0, len(part), n)]

    if workers is None:
        return cut(runs, size)
    main = max(0, len(runs) - workers * size)
    return cut(runs[:main], size) + cut(runs[main:], tail_size(size))


def tail_size(size):
    """Runs per task in the last round of an automatic batching: ``max(1, size // 4)``.

    Parameters
    ----------
    size : int
        The batch of the tasks before, >= 1.

    Returns
    -------
    int
        The tail's batch, >= 1.
    """
    return max(1, size // 4)


def task_count(runs, workers, run_seconds=None, batch=None):
    """How many tasks a study of ``runs`` runs submits.

    Parameters
    ----------
    runs : int
        Runs to compute, >= 0.
    workers : int
        Workers of the cluster, >= 1.
    run_seconds : float, optional
        The pilot's run time, s (needed when ``batch`` is None).
    batch : int, optional
        A fixed batch; ``None``: the pilot and then :func:`batch_size`, the last round tapered.

    Returns
    -------
    int
        The number of tasks.
    """
    if runs == 0:
        return 0
    if batch is not None:
        return math.ceil(runs / batch)
    if runs == 1:
        return 1
    size = batch_size(run_seconds, runs - 1, workers)
    tail = min(runs - 1, workers * size)
    return 1 + math.ceil((runs - 1 - tail) / size) + math.ceil(tail / tail_size(size))
