"""Numbers that summarise a simulation: tracking errors, torque effort, chattering.

Every function takes a :class:`~scara.sim.SimResult` (or anything with ``t``, ``e`` and ``tau``).

Chattering is measured two ways:

* the torque's total variation per second, ``sum_k |tau_{k+1} - tau_k| / T`` (N m/s): a smooth torque
  of amplitude A and frequency f gives about ``4 A f``; a switching one, ``2 A`` per switch;
* the fraction of the torque's power (its variance, the mean removed) above a cut-off frequency,
  from the FFT of the sampled torque. The default cut-off :data:`CHATTER_CUTOFF` = 50 Hz lies more
  than ten times above the closed-loop bandwidths of the book's controllers (poles at 20 rad/s, about
  3 Hz) and the content of the report's path (segments of seconds): torque there is no longer tracking,
  it is switching the actuators cannot follow.
"""

import numpy as np

from ..errors import ScaraValueError
from ..validate import real_scalar

__all__ = [
    "CHATTER_CUTOFF", "position_error", "error_stats", "torque_rms", "torque_total_variation",
    "chattering_power_fraction", "capped_settle", "tracking_summary", "torque_levels", "run_deviation",
]

CHATTER_CUTOFF = 50.0
"""Default cut-off frequency of :func:`~scara.sim.chattering_power_fraction`, Hz."""


def _after(result, settle):
    t = np.asarray(result.t)
    try:
        settle = float(settle)
    except (TypeError, ValueError):
        raise ScaraValueError(f"settle must be a time in s, got {settle!r}") from None
    if not np.isfinite(settle) or settle < 0:
        raise ScaraValueError(f"settle must be finite and >= 0 s, got {settle!r}")
    mask = t >= t[0] + settle - 1e-12
    if not np.any(mask):
        raise ScaraValueError(f"settle = {settle!r} s leaves no sample (the run lasts {t[-1] - t[0]!r} s)")
    return mask


def position_error(result):
    """Norm of the position error ``|p_d - p|`` over time, m, (N,).

    Parameters
    ----------
    result : SimResult
        A run; its task error ``result.e = x_d - x`` (N, 4) gives ``p_d - p`` in its first three columns
        (x, y, z in m).

    Returns
    -------
    (N,) ndarray
        ``|p_d - p|`` at each sample, m.
    """
    return np.linalg.norm(np.asarray(result.e)[:, :3], axis=1)


def error_stats(result, settle=0.0):
    """RMS and maximum of the position and orientation errors after a settling time.

    Parameters
    ----------
    result : SimResult
    settle : float
        Samples before ``t[0] + settle`` (s) are left out, >= 0.

    Returns
    -------
    dict
        ``position_rms``, ``position_max`` (m), ``orientation_rms``, ``orientation_max`` (rad, of
        ``|phi_d - phi|``), ``z_max`` (m, of ``|z_d - z|``).
    """
    mask = _after(result, settle)
    p = position_error(result)[mask]
    o = np.abs(np.asarray(result.e)[mask, 3])
    z = np.abs(np.asarray(result.e)[mask, 2])
    return {
        "position_rms": float(np.sqrt(np.mean(p**2))), "position_max": float(p.max()),
        "orientation_rms": float(np.sqrt(np.mean(o**2))), "orientation_max": float(o.max()),
        "z_max": float(z.max()),
    }


def torque_rms(result, settle=0.0):
    """RMS of each joint's torque after ``settle`` s, (4,) (N m, N for joint 3).

    Parameters
    ----------
    result : SimResult
        A run; its applied torques ``result.tau`` (N, 4) (N m, N for joint 3) are used.
    settle : float
        Samples before ``t[0] + settle`` (s) are left out, >= 0. Default 0: the whole run.

    Returns
    -------
    (4,) ndarray
        RMS torque of each joint, N m (N for joint 3).
    """
    mask = _after(result, settle)
    return np.sqrt(np.mean(np.asarray(result.tau)[mask] ** 2, axis=0))


def torque_total_variation(result, settle=0.0):
    """Total variation of each joint's torque per second, ``sum |tau_{k+1} - tau_k| / T``, (4,) (N m/s, N/s).

    Parameters
    ----------
    result : SimResult
        A run; its applied torques ``result.tau`` (N, 4) (N m, N for joint 3) and times ``result.t`` (s).
    settle : float
        Samples before ``t[0] + settle`` (s) are left out, >= 0; ``T`` is the duration of the samples
        kept. Default 0: the whole run.

    Returns
    -------
    (4,) ndarray
        Total variation per second of each joint, N m/s (N/s for joint 3).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``settle`` is negative or not a number, or leaves fewer than two samples.
    """
    mask = _after(result, settle)
    tau = np.asarray(result.tau)[mask]
    t = np.asarray(result.t)[mask]
    if len(t) < 2:
        raise ScaraValueError("the torque's total variation needs at least two samples")
    return np.sum(np.abs(np.diff(tau, axis=0)), axis=0) / (t[-1] - t[0])


def chattering_power_fraction(result, cutoff=CHATTER_CUTOFF, settle=0.0):
    """Fraction of each joint's torque power (mean removed) above ``cutoff`` Hz, (4,) in [0, 1].

    Parameters
    ----------
    result : SimResult
    cutoff : float
        Cut-off frequency, Hz, in ``(0, 1 / (2 dt))`` (below the Nyquist frequency).
    settle : float
        Samples before ``t[0] + settle`` (s) are left out.

    Returns
    -------
    (4,) array
        ``sum_{f > cutoff} |X(f)|^2 / sum_{f > 0} |X(f)|^2`` of the real FFT ``X`` of the torque
        minus its mean; 0 for a constant torque.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``cutoff`` is not a frequency in (0, Nyquist), or ``settle`` is negative or leaves fewer than four
        samples.
    """
    mask = _after(result, settle)
    tau = np.asarray(result.tau)[mask]
    t = np.asarray(result.t)[mask]
    if len(t) < 4:
        raise ScaraValueError("the torque spectrum needs at least four samples")
    dt = float(t[1] - t[0])
    nyquist = 0.5 / dt
    try:
        cutoff = float(cutoff)
    except (TypeError, ValueError):
        raise ScaraValueError(f"cutoff must be a frequency in Hz, got {cutoff!r}") from None
    if not (0 < cutoff < nyquist):
        raise ScaraValueError(f"cutoff must be in (0, {nyquist:g}) Hz (the Nyquist frequency), got {cutoff!r}")
    X = np.fft.rfft(tau - tau.mean(axis=0), axis=0)
    f = np.fft.rfftfreq(len(t), dt)
    power = np.abs(X) ** 2
    total = power[f > 0].sum(axis=0)
    high = power[f > cutoff].sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, high / np.where(total > 0, total, 1.0), 0.0)


def capped_settle(result, settle):
    """A start-up time to leave out of a run's summary, at most half the run: ``min(settle, T / 2)``, s.

    A short run (a preview, a slider's frame) then keeps its second half for the summary instead of
    being refused by a settling time longer than the run.

    Parameters
    ----------
    result : SimResult
        A run; its times ``result.t`` (N,) (s) give its length ``T = t[-1] - t[0]``.
    settle : float
        The wanted start-up time, s, >= 0.

    Returns
    -------
    float
        ``min(settle, T / 2)``, s.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``settle`` is not a finite number >= 0.
    """
    settle = real_scalar(settle, "settle", nonnegative=True, unit="s")
    t = np.asarray(result.t)
    return min(settle, 0.5 * float(t[-1] - t[0]))


def tracking_summary(result, settle=0.0):
    """Position error RMS and total torque variation of a run after a settling time.

    Parameters
    ----------
    result : SimResult
        A run: times ``t`` (N,) in s, task error ``e`` (N, 4) and torques ``tau`` (N, 4).
    settle : float
        Samples before ``t[0] + settle`` (s) are left out, >= 0.

    Returns
    -------
    position_rms : float
        RMS of ``|p_d - p|`` over the samples kept, m.
    total_variation : float
        :func:`~scara.sim.torque_total_variation` summed over the four joints, N m/s (joint 3 in N/s).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``settle`` is negative or not a number, or leaves fewer than two samples.
    """
    mask = _after(result, settle)
    pos = position_error(result)[mask]
    return float(np.sqrt(np.mean(pos**2))), float(np.sum(torque_total_variation(result, settle=settle)))


def torque_levels(result, settle=0.0):
    """Each joint's torque magnitude on its own scale: ``|tau_i(t)| / max |tau_i|``, clipped to [0, 1], (N, 4).

    The maximum is taken over the samples after ``settle`` (a start-up transient can exceed the rest
    of the run many times); a joint whose torque is zero there keeps its unscaled magnitude (clipped).

    Parameters
    ----------
    result : SimResult
        A run; its torques ``result.tau`` (N, 4) (N m, N for joint 3) and times ``result.t`` (s).
    settle : float
        Samples before ``t[0] + settle`` (s) are left out of the maximum, >= 0.

    Returns
    -------
    (N, 4) ndarray
        Dimensionless levels in [0, 1], every sample of the run.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``settle`` is negative or not a number, or leaves no sample.
    """
    tau = np.abs(np.asarray(result.tau, dtype=float))
    scale = tau[_after(result, settle)].max(axis=0)
    return np.clip(tau / np.where(scale > 0, scale, 1.0), 0.0, 1.0)



def run_deviation(run, baseline):
    """How far a run strays from a baseline run on the same time grid: per joint and at the end-effector.

    Works for any two results with ``q`` and ``x`` (a :class:`~scara.sim.SimResult` or a CLIK result),
    e.g. a null-space run against the plain minimum-norm run.

    Parameters
    ----------
    run, baseline : result
        Runs of the same length: joint positions ``q`` (N, 4) in rad and m, task coordinates ``x``
        (N, 4) with the position in the first three columns, m.

    Returns
    -------
    dq : (4,) ndarray
        ``max_t |q_i - q_base,i|`` per joint, rad (m for joint 3).
    dp : float
        ``max_t ||p - p_base||``, m.

    Raises
    ------
    scara.errors.ScaraValueError
        If the two runs do not have the same number of samples.
    """
    q, q0 = np.asarray(run.q, dtype=float), np.asarray(baseline.q, dtype=float)
    x, x0 = np.asarray(run.x, dtype=float), np.asarray(baseline.x, dtype=float)
    if q.shape != q0.shape or x.shape != x0.shape:
        raise ScaraValueError(f"run and baseline must have the same samples, got q of shapes {q.shape} and {q0.shape}")
    return np.abs(q - q0).max(axis=0), float(np.linalg.norm(x[:, :3] - x0[:, :3], axis=1).max())
