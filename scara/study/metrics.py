"""The numbers a study keeps from each run of a :class:`~scara.sim.SimResult` experiment: :data:`METRICS`.

Each metric is a function of one run returning a float, computed on the worker that ran it, so only
numbers travel back. Errors are measured after the start-up transient :data:`SETTLE` (as the
chapters' summaries do); peaks and RMS of the torque over the whole run.

==================  =====  =============================================================================
name                unit   value
==================  =====  =============================================================================
position_rms        m      RMS of ``|p_d - p|`` after SETTLE
position_max        m      largest ``|p_d - p|`` after SETTLE
position_max_all    m      largest ``|p_d - p|`` over the whole run
torque_peak         N m    largest ``|tau_i|`` over the run and the joints (N for joint 3)
torque_peak_1..4    N m    largest ``|tau_i|`` of joint i over the run (N for joint 3)
torque_rms          N m    RMS over the run of the torque norm ``|tau|`` (mixed N m and N)
joint_error_max     rad    largest ``|q_d,i - q_i|`` of joints 1, 2 and 4 after SETTLE
duration            s      simulated time: ``t[-1] - t[0]``, or when a run diverged, the time it did
==================  =====  =============================================================================

A run that diverged gets NaN for every metric but ``duration`` (the time of the divergence).
"""

from dataclasses import dataclass

import numpy as np

from ..errors import ScaraValueError
from ..sim.metrics import error_stats

__all__ = ["SETTLE", "Metric", "METRICS", "diverged_duration"]

SETTLE = 1.0
"""Start-up time left out of the error metrics, s."""


@dataclass(frozen=True)
class Metric:
    """One number measured on a run.

    Parameters
    ----------
    name : str
        Its name (a column of the study's result).
    unit : str
        Its unit.
    description : str
        What it measures.
    function : callable
        ``function(result) -> float`` for a :class:`~scara.sim.SimResult` ``result``.
    partial : bool
        Whether it is also measured on a run that diverged (only ``duration``); else such a run gets NaN.
    """

    name: str
    unit: str
    description: str
    function: object
    partial: bool = False


def _settled(result):
    """Mask of the samples at or after ``t[0] + SETTLE``, (N,) bool."""
    t = np.asarray(result.t, dtype=float)
    mask = t >= t[0] + SETTLE - 1e-12
    if not mask.any():
        raise ScaraValueError(
            f"the run lasts {t[-1] - t[0]!r} s, less than study.SETTLE = {SETTLE} s: use the metrics over the whole run"
        )
    return mask


def _position_rms(result):
    return error_stats(result, settle=SETTLE)["position_rms"]


def _position_max(result):
    return error_stats(result, settle=SETTLE)["position_max"]


def _position_max_all(result):
    return float(np.max(result.position_error))


def _torque_peak(result):
    return float(np.max(np.abs(result.tau)))


def _joint_peak(joint):
    def peak(result):
        return float(np.max(np.abs(np.asarray(result.tau)[:, joint - 1])))

    peak.__name__ = f"_torque_peak_{joint}"
    return peak


def _torque_rms(result):
    tau = np.asarray(result.tau, dtype=float)
    return float(np.sqrt(np.mean(np.sum(tau**2, axis=1))))


def _joint_error_max(result):
    error = (np.asarray(result.q_d) - np.asarray(result.q))[_settled(result)]
    return float(np.max(np.abs(error[:, [0, 1, 3]])))


def _duration(result):
    t = np.asarray(result.t, dtype=float)
    if getattr(result, "status", "ok") != "ok":
        return diverged_duration(result)
    return float(t[-1] - t[0])


def diverged_duration(result, time=None):
    """How long a run that diverged lasted: the time the divergence was detected, s.

    Parameters
    ----------
    result : SimResult or None
        The partial run (its ``k`` samples before the divergence, sampled every ``result.dt`` s).
    time : float, optional
        The time the divergence was detected (``SimulationDiverged.time``), s; taken
        when given.

    Returns
    -------
    float
        ``time``, else ``t[0] + k dt`` of the partial run (the sample that failed its checks), s; NaN
        when neither is known.
    """
    if time is not None:
        return float(time)
    if result is None or len(result.t) == 0:
        return float("nan")
    return float(result.t[0] + len(result.t) * result.dt)


METRICS = {m.name: m for m in [
    Metric("position_rms", "m", "RMS of the position error |p_d - p| after SETTLE", _position_rms),
    Metric("position_max", "m", "largest position error |p_d - p| after SETTLE", _position_max),
    Metric("position_max_all", "m", "largest position error |p_d - p| over the whole run", _position_max_all),
    Metric("torque_peak", "N m", "largest |tau_i| over the run and the joints (N for joint 3)", _torque_peak),
    *[Metric(f"torque_peak_{i}", "N" if i == 3 else "N m", f"largest |tau_{i}| over the run", _joint_peak(i))
      for i in range(1, 5)],
    Metric("torque_rms", "N m", "RMS over the run of the torque norm |tau|", _torque_rms),
    Metric("joint_error_max", "rad", "largest |q_d - q| of joints 1, 2 and 4 after SETTLE", _joint_error_max),
    Metric("duration", "s", "simulated time (until the divergence when the run diverged)", _duration, partial=True),
]}
"""The metrics of a :class:`~scara.sim.SimResult` experiment, by name: :class:`Metric` entries."""
