"""Studies: one experiment run over a table of parameter sets, on every core or on a Dask cluster.

A study takes an experiment (a function of the package marked with :func:`~scara.study.marker.experiment`), a table of
parameter sets and the metrics to keep, and returns a table with one row per run: its parameters,
its metrics, its outcome (``"ok"`` or ``"diverged"``) and its compute time. The runs are batched
into tasks of about :data:`~scara.study.batching.TASK_SECONDS` each and scheduled by ``dask.distributed`` on a local
cluster of one worker process per core (started and closed by the call), or on any cluster given by
a client or a scheduler's address (or the environment variable :data:`~scara.study.cluster.ENV_SCHEDULER`). Saved to a
Parquet directory as it goes, an interrupted study resumes from the rows it saved.

>>> from scara import study
>>> from scara.study.demo import damped_oscillator
>>> table = {"zeta": [0.05, 0.2, 0.7]}
>>> metrics = ["overshoot"]
>>> r = study.run_study(damped_oscillator, table, metrics)  # doctest: +SKIP
>>> r["overshoot"].round(3).tolist()  # doctest: +SKIP
[0.854, 0.527, 0.046]

In a script, start the study under ``if __name__ == "__main__":``: the local cluster's worker
processes import the script's main module again (Python's ``spawn`` start method), and must not
start a study of their own.
"""

from ..errors import StudyError
from .batching import TASK_SECONDS
from .cluster import ENV_SCHEDULER
from .marker import ExperimentInfo, experiment, experiment_info, is_experiment
from .metrics import METRICS, SETTLE, Metric
from .runner import run_many, run_study
from .store import read_study

__all__ = [
    "experiment", "ExperimentInfo", "is_experiment", "experiment_info", "METRICS", "Metric", "SETTLE",
    "run_study", "run_many", "read_study", "StudyError", "TASK_SECONDS", "ENV_SCHEDULER",
]
