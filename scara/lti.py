"""Linear time-invariant models with numpy and scipy only: transfer functions and state-space responses.

The book's linear predictions need little of a control toolbox: a transfer function from polynomial
coefficients, a unity feedback loop closed around it, its step response on a time grid and a few
measures read off that response (the contact chapter); a state-space error model, continuous or
discrete, released from an initial state (the inverse-kinematics chapter). python-control does all of
it, but importing any part of it runs its package ``__init__``, which imports its plotting modules and
with them ``matplotlib.pyplot`` (python-control 0.10.2: ``ctrlplot``, ``timeplot``, ``freqplot``...
import pyplot at module level). The layers below :mod:`scara.viz` never load matplotlib, so the models
are scipy's: ``scipy.signal.TransferFunction`` (coefficients in decreasing powers of ``s``;
``.num``, ``.den``, ``.poles``, ``.zeros``) and :class:`StateModel` (python-control's names:
``.A``, ``.C``, ``.dt``, ``.poles()``, ``.isdtime()``), and the few operations on them are here. The
same systems in python-control are ``control.tf(sys.num, sys.den)`` and ``control.ss(sys.A, sys.B,
sys.C, sys.D, sys.dt)``.

>>> # L(s) = 4 / (s^2 + 2 s), closed loop 4 / (s^2 + 2 s + 4)
>>> sys = feedback([4.0], [1.0, 2.0, 0.0])
>>> sys.den.tolist(), dc_gain(sys)
([1.0, 2.0, 4.0], 1.0)

scipy.signal takes seconds to import on a cold machine, so it is imported where a model is built, not
with this module (which :mod:`scara.clik` imports).
"""

import sys as _sys
from dataclasses import dataclass

import numpy as np

from .errors import ScaraValueError
from .validate import real_array, real_scalar

__all__ = [
    "transfer_function", "feedback", "cancel", "dc_gain", "step_response", "step_info", "StateModel",
    "initial_response",
]


def transfer_function(num, den):
    """``num(s) / den(s)`` as a ``scipy.signal.TransferFunction``.

    Parameters
    ----------
    num, den : 1-D arrays of float
        Coefficients in decreasing powers of ``s`` (units: those of the output over the input); ``den``
        not all zero, of degree at least that of ``num``.

    Returns
    -------
    scipy.signal.TransferFunction
        Continuous time.

    Raises
    ------
    scara.errors.ScaraValueError
        If a coefficient is not a finite number, ``den`` is all zero, or ``num`` has the higher degree.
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
    from scipy import signal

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
    from scipy import signal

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

    Raises
    ------
    scara.errors.ScaraValueError
        If ``T`` or ``y`` are not finite arrays of one length.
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


@dataclass(frozen=True)
class StateModel:
    """The autonomous linear system ``xdot = A x`` (or ``x[k+1] = A x[k]``) with output ``y = C x``.

    No input: the error models of the inverse-kinematics chapter are released from an initial state.
    The attribute and method names are python-control's (``A``, ``B``, ``C``, ``D``, ``dt``, ``nstates``,
    ``poles()``, ``isdtime()``), so code written for its ``StateSpace`` reads these too; scipy's
    ``StateSpace`` is not used because its ``poles`` go through a transfer function, which a system with
    no input does not have.

    Parameters
    ----------
    A : (n, n) array
        State matrix, 1/s in continuous time, dimensionless in discrete time.
    C : (1, n) array, optional
        Output row; default the first state, ``[1, 0, ...]``.
    dt : float
        Sample time, s, of a discrete system; 0 (the default) for continuous time.

    Examples
    --------
    >>> m = StateModel([[0.0, 1.0], [-4.0, -2.0]])
    >>> m.nstates, m.isdtime(), np.round(m.poles(), 6).tolist()
    (2, False, [(-1+1.732051j), (-1-1.732051j)])
    """

    A: np.ndarray
    C: np.ndarray = None
    dt: float = 0.0

    def __post_init__(self):
        A = real_array(self.A, "A", shape=(None, None))
        n = A.shape[0]
        if A.shape != (n, n) or n == 0:
            raise ScaraValueError(f"A must be a non-empty square matrix, got shape {A.shape}")
        if self.C is None:
            C = np.zeros((1, n))
            C[0, 0] = 1.0
        else:
            C = real_array(self.C, "C", shape=(1, n))
        dt = real_scalar(self.dt, "dt", nonnegative=True, unit="s")
        object.__setattr__(self, "A", A)
        object.__setattr__(self, "C", C)
        object.__setattr__(self, "dt", dt)

    @property
    def nstates(self):
        """Number of states ``n``."""
        return self.A.shape[0]

    @property
    def B(self):
        """The input column, zero: ``(n, 1)``."""
        return np.zeros((self.nstates, 1))

    @property
    def D(self):
        """The feedthrough, zero: ``(1, 1)``."""
        return np.zeros((1, 1))

    def poles(self):
        """Eigenvalues of ``A``: poles (1/s) in continuous time, the map's eigenvalues in discrete time.

        Returns
        -------
        (n,) complex array
        """
        return np.linalg.eigvals(self.A).astype(complex)

    def isdtime(self):
        """Whether the system is discrete (``dt > 0``).

        Returns
        -------
        bool
        """
        return self.dt > 0


def initial_response(sys, t, x0):
    """Output of the autonomous ``sys`` released from the state ``x0`` at ``t = 0``, sampled at ``t``.

    Exact at the samples: continuous systems step by ``expm(A (t[1] - t[0]))``, discrete ones by ``A``
    (their sample time must be the grid's step).

    Parameters
    ----------
    sys : StateModel
    t : (N,) array
        Times, s, evenly spaced from 0.
    x0 : (n,) array
        Initial state.

    Returns
    -------
    (N,) float array
        ``y = C x``.

    Raises
    ------
    scara.errors.ScaraValueError
        If the model, ``T`` or ``X0`` are not finite arrays of matching sizes.
    """
    t = _grid(t)
    A = np.asarray(sys.A, dtype=float)
    x = real_array(x0, "x0", shape=(A.shape[0],)).copy()
    h = t[1] - t[0]
    if not sys.isdtime():
        from scipy import linalg

        step = linalg.expm(A * h)
    else:
        if abs(h - sys.dt) > 1e-9 * sys.dt:
            raise ScaraValueError(f"t must step by the system's sample time dt = {sys.dt!r} s, got a step of {h!r} s")
        step = A
    C = np.asarray(sys.C, dtype=float)[0]
    y = np.empty(len(t))
    for k in range(len(t)):
        y[k] = C @ x
        x = step @ x
    return y
