"""Continuous-time single-input single-output transfer functions, with numpy and scipy only.

The linear predictions of the interaction chapter need little of a transfer function: build it from
polynomial coefficients, close a unity feedback loop, take its step response on a time grid and read
a few measures off that response. python-control does all of it, but importing any part of it runs its
package ``__init__``, which imports its plotting modules and with them ``matplotlib.pyplot``
(python-control 0.10.2: ``ctrlplot``, ``timeplot``, ``freqplot``... import pyplot at module level). The
layers below :mod:`scara.viz` never load matplotlib, so the models of :mod:`scara.control` are
:class:`scipy.signal.TransferFunction` objects (coefficients in decreasing powers of ``s``, ``.num``,
``.den``, ``.poles``, ``.zeros``) and the few operations they need are here. A python-control model of
the same system is ``control.tf(sys.num, sys.den)``.

>>> sys = feedback([4.0], [1.0, 2.0, 0.0])   # L(s) = 4 / (s^2 + 2 s), closed: 4 / (s^2 + 2 s + 4)
>>> sys.den.tolist(), dc_gain(sys)
([1.0, 2.0, 4.0], 1.0)
"""

import sys as _sys

import numpy as np
from scipy import signal

from ..errors import ScaraValueError
from ..validate import real_array

__all__ = ["transfer_function", "feedback", "cancel", "dc_gain", "step_response", "step_info"]


def transfer_function(num, den):
    """``num(s) / den(s)`` as a :class:`scipy.signal.TransferFunction`.

    Parameters
    ----------
    num, den : 1-D arrays of float
        Coefficients in decreasing powers of ``s`` (units: those of the output over the input); ``den``
        not all zero, of degree at least that of ``num``.

    Returns
    -------
    scipy.signal.TransferFunction
        Continuous time.
    """
    num = real_array(np.atleast_1d(num), "num", shape=(None,))
    den = real_array(np.atleast_1d(den), "den", shape=(None,))
    num = np.trim_zeros(num, "f") if np.any(num) else np.zeros(1)
    if not np.any(den):
        raise ScaraValueError(f"den must have a non-zero coefficient, got {den.tolist()}")
    den = np.trim_zeros(den, "f")
    if len(num) > len(den):
        raise ScaraValueError(
            f"num must not have a higher degree than den (improper), got {num.tolist()} / {den.tolist()}"
        )
    return signal.TransferFunction(num, den)


def cancel(num, den, tol=None):
    """Remove the zeros of ``num`` that coincide with roots of ``den`` (a minimal realisation).

    A zero ``z`` cancels a pole when they are closer than ``tol``, by default ``1000 max(eps, |z| sqrt(eps))``
    (the rule of python-control's ``minreal``). When nothing cancels the coefficients are returned as given.

    Parameters
    ----------
    num, den : 1-D arrays of float
        Coefficients in decreasing powers of ``s``.
    tol : float, optional
        Distance below which a zero and a pole cancel, rad/s.

    Returns
    -------
    scipy.signal.TransferFunction
    """
    num = np.trim_zeros(np.atleast_1d(np.asarray(num, dtype=float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(den, dtype=float)), "f")
    if len(num) < 2 or len(den) < 2:
        return transfer_function(num if len(num) else [0.0], den)
    zeros, poles = np.roots(num), np.roots(den)
    eps = _sys.float_info.epsilon
    kept, cancelled = [], False
    for z in zeros:
        t = tol if tol is not None else 1000 * max(eps, abs(z) * np.sqrt(eps))
        idx = np.nonzero(np.abs(z - poles) < t)[0]
        if len(idx):
            poles = np.delete(poles, idx[0])
            cancelled = True
        else:
            kept.append(z)
    if not cancelled:
        return transfer_function(num, den)
    gain = num[0] / den[0]
    return transfer_function(gain * np.atleast_1d(np.real(np.poly(kept))), np.atleast_1d(np.real(np.poly(poles))))


def feedback(num, den):
    """Closed unity negative feedback loop ``L / (1 + L)`` of the open loop ``L = num / den``, cancelled.

    Parameters
    ----------
    num, den : 1-D arrays of float
        Coefficients of the open loop in decreasing powers of ``s``.

    Returns
    -------
    scipy.signal.TransferFunction
        ``num / (den + num)`` after :func:`cancel`.
    """
    num = np.atleast_1d(np.asarray(num, dtype=float))
    den = np.atleast_1d(np.asarray(den, dtype=float))
    return cancel(num, np.polyadd(den, num))


def dc_gain(sys):
    """Steady-state gain ``num(0) / den(0)`` (``inf`` with a pole at the origin).

    Parameters
    ----------
    sys : scipy.signal.TransferFunction

    Returns
    -------
    float
    """
    n0, d0 = float(sys.num[-1]), float(sys.den[-1])
    if d0 == 0.0:
        return np.inf if n0 != 0.0 else np.nan
    return n0 / d0


def _grid(t):
    t = real_array(t, "t", shape=(None,))
    if len(t) < 2 or abs(t[0]) > 1e-12 * max(abs(t[-1]), 1.0):
        raise ScaraValueError(f"t must be at least 2 times starting at 0 s, got {len(t)} starting at {t[:1].tolist()}")
    step = np.diff(t)
    if not (step.min() > 0 and step.max() - step.min() <= 1e-9 * step.max()):
        raise ScaraValueError(
            f"t must be evenly spaced and increasing, got steps in [{step.min()!r}, {step.max()!r}] s"
        )
    return t


def step_response(sys, t):
    """Output of ``sys`` for a unit step applied at ``t = 0``, from rest (exact at the samples).

    Parameters
    ----------
    sys : scipy.signal.TransferFunction
        Continuous time.
    t : (N,) array
        Times, s, evenly spaced from 0.

    Returns
    -------
    (N,) float array
        The response, in the output's unit per unit of input.
    """
    t = _grid(t)
    return np.asarray(signal.step(sys, T=t)[1], dtype=float)


def step_info(sys, t, rise_limits=(0.1, 0.9)):
    """Rise time, overshoot and peak of the step response of ``sys`` sampled on ``t``.

    Measured on the samples as python-control's ``step_info`` measures them: the rise time between the
    first samples at or past ``rise_limits`` of the final value, the peak at the largest ``|y|``.

    Parameters
    ----------
    sys : scipy.signal.TransferFunction
        A stable system with a finite, non-zero :func:`dc_gain`.
    t : (N,) array
        Times, s, evenly spaced from 0, long enough for the response to rise and settle.
    rise_limits : (float, float)
        Fractions of the final value between which the rise time is measured.

    Returns
    -------
    dict
        ``final`` (the dc gain), ``rise_time`` (s), ``overshoot`` (% of the final value, 0 if none),
        ``peak`` (largest ``|y|``), ``peak_time`` (s).
    """
    t = _grid(t)
    y = step_response(sys, t)
    final = dc_gain(sys)
    if not (np.isfinite(final) and final != 0.0):
        raise ScaraValueError(f"sys must have a finite non-zero dc gain for step_info, got {final!r}")
    low, high = real_array(rise_limits, "rise_limits", shape=(2,), low=0.0, high=1.0)
    sign = np.sign(final)
    above_low = np.nonzero(sign * (y - low * final) >= 0)[0]
    above_high = np.nonzero(sign * (y - high * final) >= 0)[0]
    if not (len(above_low) and len(above_high)):
        raise ScaraValueError(f"t must be long enough for the response to reach {high:g} of its final value")
    over = abs((sign * y).max()) - abs(final)
    peak = int(np.abs(y).argmax())
    return {
        "final": float(final), "rise_time": float(t[above_high[0]] - t[above_low[0]]),
        "overshoot": float(abs(100.0 * over / final)) if over > 0 else 0.0,
        "peak": float(abs(y[peak])), "peak_time": float(t[peak]),
    }
