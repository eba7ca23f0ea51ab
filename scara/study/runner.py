"""Running a study on a Dask cluster: :func:`run_study` (a table of metrics) and :func:`run_many` (the runs).

Both take an experiment (a function marked by :func:`~scara.study.marker.experiment`) and a table of parameter
sets, cut the runs into batches (:mod:`scara.study.batching`), submit one task per batch with
``distributed.Client.submit`` and collect the results with ``distributed.as_completed`` as
they come. A task lost with its worker is run again by the scheduler on another one; each
batch's rows are kept once, when its task's result arrives, so every run counts exactly once.
"""

import functools
import math
import os

from .. import __version__
from ..errors import ScaraValueError, SimulationDiverged, StudyError
from ..sim.result import SimResult
from ..validate import flag, show
from .batching import batch_size, batches, check_batch
from .cluster import check_client, connect, register_warm_up, worker_count
from .marker import experiment_info
from .metrics import METRICS
from .progress import check_progress, progress_bar
from .store import StudyStore
from .table import check_table, rows, table_hash
from .tasks import measure_batch, run_batch

__all__ = ["run_study", "run_many", "check_fixed", "IN_PROCESS_SECONDS"]

RESULT_COLUMNS = ("outcome", "seconds")
"""The columns after the metrics in a study's result."""

IN_PROCESS_SECONDS = 5.0
"""With no cluster given (``client=None``), a study whose runs all take at most this long in total (s,
estimated from its first run, made here) runs in the calling process: connecting to a cluster, or
starting one, and sending its tasks would cost more than the cores it adds. Longer studies go to the
cluster named by :data:`~scara.study.cluster.ENV_SCHEDULER`, or to a local cluster started for them."""

_WARMED = set()
"""Names of the warm-ups run in this process (by :func:`_warm_here`)."""


def _check_metrics(metrics, info):
    known = list(info.returns) if info.returns is not None else list(METRICS)
    if isinstance(metrics, str) or not isinstance(metrics, (list, tuple)) or not metrics:
        raise ScaraValueError(f"metrics must be a non-empty list of metric names (of {known}), got {show(metrics)}")
    for name in metrics:
        if not isinstance(name, str) or name not in known:
            raise ScaraValueError(f"metrics names the unknown metric {name!r}; the known ones are {known}")
    if len(set(metrics)) != len(metrics):
        raise ScaraValueError(f"metrics names a metric twice: {list(metrics)}")
    return tuple(metrics)


def _raise_failure(failure, params):
    run = failure["run"]
    if failure.get("bad_input") is not None:  # the experiment refused its arguments: bad input, wherever found
        raise ScaraValueError(f"{failure['bad_input']} (run {run} of the study)")
    raise StudyError(f"run {run} with parameters {params[run]} raised {failure['error']} (the runs finished "
                     f"before are kept; the traceback on the worker:\n{failure['traceback']})",
                     run=run, parameters=params[run], traceback=failure["traceback"])


def check_fixed(fixed, info, columns):
    """``fixed`` checked: the keyword arguments every run of a study gets, besides its row of the table.

    Parameters
    ----------
    fixed : dict or None
        Keyword parameters of the experiment and their values (any value the workers can unpickle: a
        :class:`~scara.ScaraParameters`, a tuple of gains), the same for every run.
    info : ExperimentInfo
        The experiment's mark.
    columns : sequence of str
        The table's columns, which ``fixed`` may not repeat.

    Returns
    -------
    dict
        A copy of ``fixed`` (empty for ``None``).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``fixed`` is not a dict, names a parameter the experiment does not have or a column of the table.
    """
    if fixed is None:
        return {}
    if not isinstance(fixed, dict):
        raise ScaraValueError(f"fixed must be a dict of keyword arguments, got {show(fixed)}")
    for name in fixed:
        if name not in info.parameters:
            raise ScaraValueError(f"fixed names {name!r}, which is not a parameter of {info.name}; its parameters "
                                  f"are {list(info.parameters)}")
        if name in columns:
            raise ScaraValueError(f"fixed names {name!r}, which is also a column of the table")
    return dict(fixed)


def _warm_here(warm):
    """Run an experiment's warm-up in this process, once."""
    if warm is not None and warm not in _WARMED:
        warm()
        _WARMED.add(warm)


def _execute(client, info, task, params, pending, batch, collect):
    """Run the ``pending`` rows, batched, with ``task(runs, params_of_runs)``; ``collect`` each batch's result.

    With no cluster given (``client`` None) and ``batch`` None, the first run is made here: if the rest
    would take at most :data:`IN_PROCESS_SECONDS` at its pace, they are made here too; else the cluster of
    :data:`~scara.study.cluster.ENV_SCHEDULER`, or a local cluster started for them, runs them, in batches
    sized from that run.
    """
    def args(runs):
        return runs, [params[i] for i in runs]

    if client is None and batch is None:
        _warm_here(info.warm)
        payload = task(*args(pending[:1]))
        collect(pending[:1], payload)
        pending = pending[1:]
        seconds = payload["seconds"][0] if payload["seconds"] else 0.0
        if seconds * len(pending) <= IN_PROCESS_SECONDS:
            for runs in batches(pending, batch_size(seconds, len(pending), 1)):
                collect(runs, task(*args(runs)))
            return
        batch = batch_size(seconds, len(pending), os.cpu_count() or 1)
    if not pending:
        return
    with connect(client) as c:
        register_warm_up(c, info.warm)

        def submit(runs):
            return c.submit(task, *args(runs), pure=False)

        _schedule(c, submit, pending, batch, collect)


def _schedule(client, submit, pending, batch, collect):
    """Submit ``pending`` in batches (after a pilot when ``batch`` is None); ``collect`` each result in turn.

    ``submit(runs)`` returns a future; ``collect(runs, payload)`` handles a task's result (and raises to
    stop). When anything raises (a failed run, an interrupt), the tasks not finished are cancelled, in one call.
    """
    from distributed import as_completed

    futures, workers = [], None
    try:
        if batch is None:
            first = submit(pending[:1])
            futures.append(first)
            payload = _result(first, pending[:1])
            collect(pending[:1], payload)
            pending = pending[1:]
            seconds = payload["seconds"][0] if payload["seconds"] else 0.0
            workers = worker_count(client)
            batch = batch_size(seconds, len(pending), workers)
        submitted = {}
        for runs in batches(pending, batch, workers):
            future = submit(runs)
            submitted[future.key] = runs
            futures.append(future)
        for future in as_completed(futures[len(futures) - len(submitted):], loop=client.loop):
            runs = submitted[future.key]
            collect(runs, _result(future, runs))
    except BaseException:
        left = [f for f in futures if not f.done()]
        if left:
            client.cancel(left)
        raise


def _result(future, runs):
    try:
        return future.result()
    except Exception as e:  # the task itself failed (e.g. its workers were lost too often)
        raise StudyError(f"the task of runs {runs[0]}..{runs[-1]} failed: {type(e).__name__}: {e}") from e


def _metric_frame(runs, values, metrics):
    """The metrics, outcome and seconds of finished runs as a DataFrame indexed by ``run``."""
    import pandas as pd

    part = pd.DataFrame(values, index=pd.Index(runs, name="run"), columns=[*metrics, *RESULT_COLUMNS])
    return part.astype({m: float for m in metrics} | {"outcome": "str", "seconds": float})


def _collect_study(frame, metrics, store, found, bar, params):
    """``collect`` of :func:`run_study`: rows kept (and saved, a part file per task), the bar moved, a failure
    raised. Without a store the rows are only kept (as ``(runs, values)``), to be tabulated once at the end."""

    def collect(runs, payload):
        if payload["runs"]:
            if store is not None:
                part = frame.loc[payload["runs"]].join(_metric_frame(payload["runs"], payload["values"], metrics))
                store.write(part)
            found.append((payload["runs"], payload["values"]))
            bar.update(len(payload["runs"]))
        if payload["failure"] is not None:
            _raise_failure(payload["failure"], params)

    return collect


def _run_pending(experiment, info, frame, fixed, metrics, pending, store, client, batch, progress):
    """Run the ``pending`` rows of a study; ``[(runs, values), ...]`` of the tasks finished."""
    params, found = [{**fixed, **p} for p in rows(frame)], []
    tasks = 2 if batch is None and len(pending) > 1 else math.ceil(len(pending) / (batch or 1))
    bar = progress_bar(progress, len(frame), len(frame) - len(pending), tasks, info.name)
    try:
        task = functools.partial(measure_batch, experiment, info.returns, metrics)
        _execute(client, info, task, params, pending, batch, _collect_study(frame, metrics, store, found, bar,
                                                                             params))
    finally:
        bar.close()
    return found


def run_study(experiment, table, metrics, *, fixed=None, path=None, client=None, batch=None, progress="auto"):
    """Run an experiment once per row of a table, on a Dask cluster, and tabulate metrics of each run.

    Parameters
    ----------
    experiment : function
        A function marked by :func:`~scara.study.marker.experiment`: it returns a :class:`~scara.sim.SimResult`
        (measured by :data:`~scara.study.metrics.METRICS`) or, marked with ``returns=``, a dict of numbers.
    table : pandas.DataFrame, list of dict or dict of sequences
        One parameter set per run, at least one: each column a keyword parameter of ``experiment``,
        each value a number, a bool or a string (not NaN).
    metrics : sequence of str
        The metrics to keep: names of :data:`~scara.study.metrics.METRICS` (a SimResult experiment), or of the
        experiment's ``returns``.
    fixed : dict, optional
        Keyword arguments every run gets besides its row (any picklable value, e.g. a model's
        :class:`~scara.ScaraParameters`); not columns of the result. Part of what a resumed study must match.
    path : str or os.PathLike, optional
        A directory (``*.parquet`` by convention) the rows are saved into as they finish, one Parquet
        file per task; a rerun with the same path, experiment, table and metrics runs only the rows not
        saved yet. ``None``: nothing saved.
    client : distributed.Client or str, optional
        The cluster: a client (used, left open) or a scheduler's address (connected, closed after).
        ``None``: the first run is made in this process and, unless the rest would take at most
        :data:`IN_PROCESS_SECONDS` here too, the cluster at the address in ``SCARA_DASK_SCHEDULER`` runs
        them, or if it is unset a local cluster of one worker process per core (started and closed by
        the call).
    batch : int, optional
        Runs per task; ``None``: a pilot task of one run times a run, then tasks of about
        :data:`~scara.study.batching.TASK_SECONDS` each (:mod:`scara.study.batching`).
    progress : {"auto", True, False}
        A progress bar on stderr (or in a notebook): ``"auto"`` when someone can see it.

    Returns
    -------
    pandas.DataFrame
        One row per table row, in table order, index ``run`` (0 .. n-1): the table's columns, the
        metrics (float; NaN for a run that diverged, but ``duration``), ``outcome`` (``"ok"`` or
        ``"diverged"``) and ``seconds`` (the run's compute time on its worker, s).

    Raises
    ------
    scara.errors.ScaraValueError
        If an argument is invalid (the message names it), ``path`` holds a different study, or a run
        refused its parameters with this error (its message, and the run's number).
    scara.errors.StudyError
        If a run raised another error than a divergence (after the rows finished before are saved).
    """
    import pandas as pd

    info = experiment_info(experiment)
    metrics = _check_metrics(metrics, info)
    frame = check_table(table, info.parameters)
    batch, progress = check_batch(batch), check_progress(progress)
    check_client(client)
    fixed = check_fixed(fixed, info, frame.columns)
    store = None if path is None else StudyStore(path, {
        "experiment": info.name, "metrics": list(metrics), "columns": list(frame.columns), "rows": len(frame),
        "table_hash": table_hash(frame), "fixed": {k: repr(v) for k, v in sorted(fixed.items())},
        "version": __version__})
    pending = sorted(set(range(len(frame))) - (store.saved_runs() if store else set()))
    found = (_run_pending(experiment, info, frame, fixed, metrics, pending, store, client, batch, progress)
             if pending else [])
    runs = [r for rs, _ in found for r in rs]
    parts = [] if store is None or store.saved is None else [store.saved]
    if runs:
        parts.append(frame.loc[runs].join(_metric_frame(runs, [v for _, vs in found for v in vs], metrics)))
    result = pd.concat(parts).sort_index() if len(parts) > 1 else parts[0].sort_index()
    if len(result) != len(frame) or result.index.has_duplicates:  # every run exactly once
        raise StudyError(f"the study's rows {result.index.tolist()} are not its runs 0..{len(frame) - 1}")
    return result[[*frame.columns, *metrics, *RESULT_COLUMNS]]


def run_many(experiment, table, *, fixed=None, client=None, batch=None, partial=False):
    """Run an experiment once per row of a table, on a Dask cluster, and return every run.

    The same scheduling as :func:`run_study`, for what needs whole runs (a sweep's figures, a slider's
    frames): no metrics, nothing saved, no progress bar.

    Parameters
    ----------
    experiment : function
        A function marked by :func:`~scara.study.marker.experiment`.
    table : pandas.DataFrame, list of dict or dict of sequences
        One parameter set per run (as :func:`run_study`'s).
    fixed : dict, optional
        Keyword arguments every run gets besides its row (as :func:`run_study`'s).
    client : distributed.Client or str, optional
        The cluster (as :func:`run_study`'s; a short set of runs is made in this process).
    batch : int, optional
        Runs per task; ``None``: automatic (as :func:`run_study`'s).
    partial : bool
        What a run that diverged gives: ``False`` (default), the study raises its
        :class:`~scara.errors.SimulationDiverged` here, as the experiment called directly would; ``True``, its
        partial run takes its place in the list.

    Returns
    -------
    list
        What the experiment returned for each row, in table order (with ``partial``, for a run that
        diverged, its partial run, whose ``status`` says what happened).

    Raises
    ------
    scara.errors.ScaraValueError
        If an argument is invalid (the message names it), or a run refused its parameters with this
        error (its message, and the run's number).
    scara.errors.StudyError
        If a run raised another error.
    scara.errors.SimulationDiverged
        If a run diverged and ``partial`` is False (the first such run in table order).
    """
    info = experiment_info(experiment)
    frame = check_table(table, info.parameters)
    batch = check_batch(batch)
    partial = flag(partial, "partial")
    check_client(client)
    fixed = check_fixed(fixed, info, frame.columns)
    params = [{**fixed, **p} for p in rows(frame)]
    values = {}

    def collect(runs, payload):
        values.update(zip(payload["runs"], payload["values"]))
        if payload["failure"] is not None:
            _raise_failure(payload["failure"], params)

    _execute(client, info, functools.partial(run_batch, experiment), params, list(range(len(frame))), batch, collect)
    out = [values[i] for i in range(len(frame))]
    for i, value in enumerate(out):
        if not partial and isinstance(value, SimResult) and value.status != "ok":
            end = float(value.t[-1]) if len(value.t) else 0.0
            raise SimulationDiverged(f"run {i} of the study ({params[i]}) stopped at t = {end:.6g} s: {value.status}",
                                     time=end, result=value)
    return out
