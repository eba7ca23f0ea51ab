"""Tiny experiments for the tests of :mod:`scara.study`, importable by the clusters' workers.

The tests put this directory on ``sys.path`` (pytest does, for the test process, and the local clusters'
worker processes inherit it; the separately started workers get it through ``PYTHONPATH``), so Dask
pickles these functions by reference, as it does the package's own experiments.

:func:`ramp` builds a :class:`~scara.sim.SimResult` in closed form (no simulation, nothing compiled)
whose metrics have exact values (:func:`ramp_metrics`); :func:`counted` is a row experiment that
leaves a file per call (so a test counts calls across processes) and raises on one row while a stop
file exists.
"""

import contextlib
import math
import os
import time
import uuid

import numpy as np

from scara import study
from scara.errors import SimulationDiverged
from scara.sim import SimResult

DT = 1e-3
"""Sample period of :func:`ramp`'s runs, s."""


def synthetic_result(a=0.01, b=2.0, n=1501, status="ok"):
    """A SimResult of ``n`` samples whose errors and torques are set by ``a`` and ``b``.

    Position error ``p_d - p = (2a, 0, 0)`` before ``study.SETTLE`` and ``(a, 0, 0)`` after (m, with
    the desired pose fixed); torques ``(b, -2b, 3b, -4b)`` at every sample but the last, where joint 2
    carries ``-10 b`` (N m, N for joint 3); joint errors ``q_d - q = (a, -2a, 7a, 3a)`` after SETTLE
    (joint 3, left out of ``joint_error_max``, the largest) and ``(5a, 0, 0, 0)`` before.
    """
    t = np.arange(n) * DT
    late = t >= study.SETTLE - 1e-12
    x_d = np.tile([0.4, 0.3, 0.1, 0.2], (n, 1))
    x = x_d.copy()
    x[:, 0] -= np.where(late, a, 2 * a)
    tau = np.tile([b, -2 * b, 3 * b, -4 * b], (n, 1))
    tau[-1, 1] = -10 * b
    q_d = np.tile([0.5, 1.0, 0.05, 0.0], (n, 1))
    q = q_d - np.where(late[:, None], [a, -2 * a, 7 * a, 3 * a], [5 * a, 0.0, 0.0, 0.0])
    h = np.zeros((n, 6))
    return SimResult(t=t, q=q, qd=np.zeros((n, 4)), tau=tau, x=x, x_d=x_d, q_d=q_d, h=h, controller="synthetic",
                     status=status, dt=DT)


def ramp_metrics(a, b, n):
    """The exact :data:`scara.study.METRICS` of ``synthetic_result(a, b, n)`` (with ``n`` > 1001)."""
    norms = np.full(n, b * math.sqrt(1 + 4 + 9 + 16))
    norms[-1] = b * math.sqrt(1 + 100 + 9 + 16)
    return {
        "position_rms": a, "position_max": a, "position_max_all": 2 * a,
        "torque_peak": 10 * b, "torque_peak_1": b, "torque_peak_2": 10 * b, "torque_peak_3": 3 * b,
        "torque_peak_4": 4 * b, "torque_rms": float(np.sqrt(np.mean(norms**2))), "joint_error_max": 3 * a,
        "duration": (n - 1) * DT,
    }


@study.experiment
def ramp(a=0.01, b=2.0, n=1501, sleep=0.0, diverge=False, stop=False):
    """A synthetic run (:func:`synthetic_result`), after ``sleep`` s; ``diverge``: raises SimulationDiverged at
    0.5 s with the partial run; ``stop``: returns a run whose status is not "ok"."""
    if sleep:
        time.sleep(sleep)
    if diverge:
        partial = synthetic_result(a, b, 500, status="diverged: the state became non-finite")
        raise SimulationDiverged("the state became non-finite at t = 0.5 s", time=0.5, result=partial)
    return synthetic_result(a, b, n, status="stopped early" if stop else "ok")


@study.experiment(returns=("square", "cube"))
def counted(x=0, log="", fail_at=-1, stop_file=""):
    """``x**2`` and ``x**3``; a file per call in ``log``; raises on ``x == fail_at`` while ``stop_file`` exists."""
    if log:
        with open(os.path.join(log, f"{x}-{uuid.uuid4().hex}"), "w"):
            pass
    if x == fail_at and stop_file and os.path.exists(stop_file):
        raise RuntimeError(f"asked to fail at x = {x}")
    return {"square": float(x * x), "cube": float(x**3), "other": 1.0}


def warm_marker():
    """A warm-up that leaves a file per call in the directory named by ``SCARA_TEST_WARM_DIR`` (if set)."""
    where = os.environ.get("SCARA_TEST_WARM_DIR")
    if where:
        with open(os.path.join(where, f"warm-{os.getpid()}-{uuid.uuid4().hex}"), "w"):
            pass


@study.experiment(returns=("value",), warm=warm_marker)
def warmed(x=1.0):
    """``x`` itself; its workers run :func:`warm_marker` once each."""
    return {"value": float(x)}


@contextlib.contextmanager
def local_client(workers=2):
    """A client of a local cluster as a study starts one (processes, one thread each, 127.0.0.1, no dashboard)."""
    from distributed import Client

    from scara.study.cluster import local_cluster

    with local_cluster(workers) as cluster, Client(cluster, set_as_default=False) as client:
        yield client


def wait_idle(client, timeout=30.0):
    """Wait until no worker holds a task (the runs of a stopped study still running finish)."""
    end = time.monotonic() + timeout
    while any(client.processing().values()) and time.monotonic() < end:
        time.sleep(0.05)


def serial_metrics(experiment, table, metrics):
    """The metrics of each row run here, one after the other: ``[{metric: value}, ...]``."""
    out = []
    for row in table:
        value = experiment(**row)
        out.append({m: float(value[m]) if isinstance(value, dict) else study.METRICS[m].function(value)
                    for m in metrics})
    return out


def warm_tracking():
    """Load computed torque's law and the engine from numba's cache (a worker's warm-up)."""
    from scara.control import computed_torque
    from scara.sim import warm_up

    warm_up([computed_torque.controller()])


@study.experiment(warm=warm_tracking)
def tracking(payload=4.0, duration=0.2):
    """Computed torque on the report's path for ``duration`` s with ``payload`` kg: a real simulation."""
    from scara.control import computed_torque
    from scara.sim import Plant, simulate

    return simulate(computed_torque.controller(), Plant(payload=payload), duration=duration)
