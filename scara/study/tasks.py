"""What one task of a study does on its worker: run a batch of rows, one after the other.

A task receives the experiment (by reference), the run numbers and their parameters as plain dicts,
and returns a plain dict: for :func:`~scara.study.runner.run_study` the metrics of each run (numbers only,
computed here), for :func:`~scara.study.runner.run_many` what the experiment returned. A run that diverges
(:class:`~scara.errors.SimulationDiverged`, or a :class:`~scara.sim.SimResult` whose ``status`` is not
``"ok"``) is an outcome, ``"diverged"``; any other error ends the batch, and the task returns the
runs finished before it with the error as text (its type, message and traceback), so the client can
save them and stop the study naming the run.
"""

import math
import time
import traceback

from ..errors import SimulationDiverged
from ..sim.result import SimResult
from .metrics import METRICS

__all__ = ["OK", "DIVERGED", "measure_batch", "run_batch", "metric_row", "diverged_row"]

OK = "ok"
"""The outcome of a run that finished."""
DIVERGED = "diverged"
"""The outcome of a run that diverged."""


def metric_row(value, metrics, returns):
    """The metrics of one run's returned value, and its outcome.

    Parameters
    ----------
    value : SimResult or dict
        What the experiment returned.
    metrics : tuple of str
        The metrics to keep.
    returns : tuple of str or None
        The experiment's returned names (a row experiment), or ``None`` (a SimResult experiment).

    Returns
    -------
    row : dict
        ``{metric: float}``.
    outcome : str
        :data:`OK`, or :data:`DIVERGED` for a SimResult whose ``status`` is not ``"ok"`` (its metrics
        NaN, but those measured on partial runs).

    Raises
    ------
    TypeError
        If a SimResult experiment returned something else, or a row experiment something that is not a
        dict holding the metrics.
    """
    if returns is not None:
        if not isinstance(value, dict) or any(m not in value for m in metrics):
            raise TypeError(f"a row experiment must return a dict holding {list(metrics)}, got {value!r:.200}")
        return {m: float(value[m]) for m in metrics}, OK
    if not isinstance(value, SimResult):
        raise TypeError(f"the experiment must return a SimResult (or be marked with returns=...), got "
                        f"{type(value).__name__}")
    if value.status != "ok":
        return diverged_row(metrics, returns, value), DIVERGED
    return {m: float(METRICS[m].function(value)) for m in metrics}, OK


def diverged_row(metrics, returns, partial):
    """The metrics of a run that diverged: NaN, but those measured on the partial run.

    Parameters
    ----------
    metrics : tuple of str
        The metrics to keep.
    returns : tuple of str or None
        The experiment's returned names, or ``None`` (a SimResult experiment).
    partial : SimResult or None
        The run up to the divergence.

    Returns
    -------
    dict
        ``{metric: float}``.
    """
    row = dict.fromkeys(metrics, math.nan)
    if returns is None and isinstance(partial, SimResult) and len(partial.t):
        for m in metrics:
            if METRICS[m].partial:
                row[m] = float(METRICS[m].function(partial))
    return row


def _failure(run, error):
    return {"run": run, "error": f"{type(error).__name__}: {error}", "traceback": traceback.format_exc()}


def measure_batch(experiment, returns, metrics, runs, params):
    """Run a batch and measure each run (a task of :func:`~scara.study.runner.run_study`).

    Parameters
    ----------
    experiment : function
        The experiment.
    returns : tuple of str or None
        Its returned names, or ``None``.
    metrics : tuple of str
        The metrics to keep.
    runs : list of int
        The run numbers.
    params : list of dict
        Their parameters, ``{name: value}`` each.

    Returns
    -------
    dict
        ``runs`` (the runs finished), ``values`` (a dict per run: the metrics, ``outcome`` and
        ``seconds``, the run's compute time here, s), ``seconds`` (those times, a list) and ``failure``
        (``None``, or the ``run``, ``error`` and ``traceback`` of the run that raised).
    """
    done, values = [], []
    for run, p in zip(runs, params):
        start = time.perf_counter()
        try:
            try:
                row, outcome = metric_row(experiment(**p), metrics, returns)
            except SimulationDiverged as e:
                row, outcome = diverged_row(metrics, returns, e.result), DIVERGED
        except Exception as e:
            return {"runs": done, "values": values, "seconds": [v["seconds"] for v in values],
                    "failure": _failure(run, e)}
        row.update(outcome=outcome, seconds=time.perf_counter() - start)
        done.append(run)
        values.append(row)
    return {"runs": done, "values": values, "seconds": [v["seconds"] for v in values], "failure": None}


def run_batch(experiment, runs, params):
    """Run a batch and keep what each run returned (a task of :func:`~scara.study.runner.run_many`).

    A run that raises :class:`~scara.errors.SimulationDiverged` gives its partial run
    (``exception.result``, whose ``status`` says what happened).

    Parameters
    ----------
    experiment : function
        The experiment.
    runs : list of int
        The run numbers.
    params : list of dict
        Their parameters, ``{name: value}`` each.

    Returns
    -------
    dict
        ``runs``, ``values`` (what each run returned), ``seconds`` (each run's compute time, s) and
        ``failure`` (as :func:`measure_batch`'s).
    """
    done, values, seconds = [], [], []
    for run, p in zip(runs, params):
        start = time.perf_counter()
        try:
            try:
                value = experiment(**p)
            except SimulationDiverged as e:
                if e.result is None:
                    raise
                value = e.result
        except Exception as e:
            return {"runs": done, "values": values, "seconds": seconds, "failure": _failure(run, e)}
        seconds.append(time.perf_counter() - start)
        done.append(run)
        values.append(value)
    return {"runs": done, "values": values, "seconds": seconds, "failure": None}
