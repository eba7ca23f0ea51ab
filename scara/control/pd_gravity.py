"""PD control with gravity compensation in joint space (Siciliano et al., *Robotics*, section 8.5.1).

.. math::

   \\tau = K_P (q_d - q) + K_D (\\dot q_d - \\dot q) + g(q)

with ``g`` from the model the controller believes and diagonal gains in torque units. It cancels
gravity but neither the inertia nor the Coriolis terms, so along a moving reference it lags (the
error is driven by ``B qdd_d + C qd``); at rest with an exact gravity model the error vanishes
(Lyapunov, :math:`V = \\dot q^T B \\dot q / 2 + e^T K_P e / 2`).

Default gains (:class:`Gains`): ``K_P = B_ii omega^2`` and ``K_D = 2 B_ii omega`` with
``omega = 20 rad/s`` and ``B_ii`` the inertia diagonal at the report path's start
(14.06, 2.727, 8.474, 0.006 in kg m^2 and kg), rounded: ``K_P = (5600, 1100, 3400, 2.4)`` N m/rad
(N/m), ``K_D = (560, 110, 340, 0.24)`` N m s/rad (N s/m). Treating each joint alone,
``B_ii s^2 + K_D s + K_P``: at the start configuration the poles lie within 10 % of ``-20 rad/s`` on
every joint (the rounding moves the double pole: -22.0 and -18.3 rad/s on joint 2, -19.9 +- 1.3j on
joint 1). Joint 1's inertia falls to 4.10 kg m^2 when the elbow folds along the path, which moves its
poles to about ``-10.9`` and ``-126 rad/s`` (over-damped); the fastest pole times the 1 ms sample
stays far below the discrete stability limit (:mod:`scara.control.sampled_gains` with ``K_P,i / B_ii`` and
``K_D,i / B_ii`` for one joint alone: ``K_D,1 dt / B_11`` = 0.14 at the folded elbow, where 2 is the limit).
"""

from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import _numba_cache  # chooses where numba caches (before anything compiles)
from .. import compiled as _c
from ..errors import ScaraValueError
from ..loop_interface import LAW_SIG, REF_Q, REF_QD, Controller
from ..validate import real_array
from ._checks import JointPD, check_gains, check_model

__all__ = ["Gains", "controller", "pd_gravity_law", "joint_poles", "lyapunov", "dissipation", "WORK_SIZE"]

WORK_SIZE = 4
"""Scratch the law needs: ``g`` (4)."""


@dataclass(frozen=True)
class Gains(JointPD):
    """Gains of PD with gravity compensation, the book's defaults.

    The law does not cancel the inertia, so the gains carry it: joint ``i`` alone behaves as
    ``B_ii s^2 + K_D,i s + K_P,i``, and ``K_P,i = B_ii omega^2``, ``K_D,i = 2 B_ii omega`` place its double
    pole at ``-omega = -20 rad/s``, as computed torque's. With ``B_ii`` at the report path's start
    (14.06, 2.727, 8.474, 0.006 in kg m^2 and kg), rounded to two figures: for the vertical axis
    ``K_P,3 = 8.474 kg * (20 rad/s)^2 = 3390``, i.e. 3400 N/m, and ``K_D,3 = 2 * 8.474 * 20 = 339``, i.e.
    340 N s/m (the module docstring gives the poles this rounding leaves).

    Parameters
    ----------
    K_P : float or 4-tuple
        Proportional gains, N m/rad (N/m for joint 3), > 0.
    K_D : float or 4-tuple
        Derivative gains, N m s/rad (N s/m), > 0.
    """

    K_P: object = (5600.0, 1100.0, 3400.0, 2.4)
    K_D: object = (560.0, 110.0, 340.0, 0.24)


@njit(LAW_SIG, cache=_numba_cache.ENABLED, error_model="numpy")
def pd_gravity_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """:math:`\\tau = K_P e + K_D \\dot e + g(q)` with the believed ``model`` (signature ``LAW_SIG``).

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
    """
    g = work[0:4]
    _c.gravity(q, model, g)
    for i in range(4):
        tau[i] = gains[i] * (ref[REF_Q + i] - q[i]) + gains[4 + i] * (ref[REF_QD + i] - qd[i]) + g[i]


def joint_poles(B_diag, gains=None):
    """Poles of ``B_ii s^2 + K_D,i s + K_P,i`` per joint (each joint alone), (4, 2) complex array, rad/s.

    Parameters
    ----------
    B_diag : (4,) array
        Diagonal of the inertia matrix at the configuration of interest (kg m^2, kg).
    gains : Gains, optional
        Default :class:`Gains`.

    Returns
    -------
    (4, 2) complex ndarray
        The two poles of each joint, rad/s.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``B_diag`` is not four positive numbers.
    """
    g = (gains or Gains()).as_array()
    b = np.asarray(B_diag, dtype=float)
    if b.shape != (4,) or not np.all(b > 0):
        raise ScaraValueError(f"B_diag must be 4 positive numbers, got {B_diag!r}")
    return np.array([np.roots([b[i], g[4 + i], g[i]]) for i in range(4)])


def controller(gains=None, model=None):
    """PD with gravity compensation ready for :func:`scara.sim.simulate`.

    Parameters
    ----------
    gains : Gains, optional
        Default :class:`Gains` (the book's).
    model : ScaraParameters, optional
        The parameters whose gravity the controller cancels (default the book's robot without payload).

    Returns
    -------
    scara.loop_interface.Controller
    """
    gains = check_gains(gains, Gains)
    _, model = check_model(model)
    return Controller(
        name="pd_gravity", law=pd_gravity_law, gains=gains.as_array(), model=model,
        state0=np.zeros(0), work_size=WORK_SIZE,
    )


def _states(q, qd):
    q = real_array(q, "q", shape=(..., 4))
    qd = real_array(qd, "qd", shape=(..., 4))
    if q.shape != qd.shape:
        raise ScaraValueError(f"q and qd must have the same shape (..., 4), got {q.shape} and {qd.shape}")
    return q, qd


def lyapunov(q, qd, q_goal, gains=None, params=None):
    """The Lyapunov function of PD + gravity for a set point, :math:`V = \\dot q^T B(q) \\dot q / 2 + e^T K_P e / 2`, J.

    ``e = q_goal - q``. Along the closed loop with an exact gravity model, no friction and a constant
    ``q_goal``, ``Vdot = -qd^T K_D qd <= 0`` in continuous time (the Coriolis term drops out since
    ``Bdot - 2 C`` is skew-symmetric); :func:`dissipation` integrates that rate.

    Parameters
    ----------
    q : (..., 4) array
        Joint positions (rad, m), e.g. ``result.q`` of a run (N, 4).
    qd : (..., 4) array
        Joint velocities (rad/s, m/s), the shape of ``q``.
    q_goal : (4,) array
        The set point (rad, m).
    gains : Gains, optional
        Default :class:`Gains`: ``K_P`` in N m/rad (N/m for joint 3).
    params : ScaraParameters, optional
        The robot whose inertia ``B(q)`` counts (the plant's, with any payload it carries); default the
        book's robot, ``ScaraParameters()``.

    Returns
    -------
    (...) ndarray
        ``V`` per sample, J.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q``, ``qd`` are not finite arrays of one shape (..., 4), ``q_goal`` not 4 finite numbers,
        ``gains`` not a :class:`Gains` or ``params`` not a ScaraParameters.

    Examples
    --------
    >>> q, goal = [0.0, 1.0, 0.1, 0.0], [0.0, 1.0, 0.2, 0.0]
    >>> float(lyapunov(q, np.zeros(4), goal))  # at rest: 3400 * 0.1^2 / 2
    17.0
    """
    from ..params import ScaraParameters
    from ..robot import Scara

    q, qd = _states(q, qd)
    q_goal = real_array(q_goal, "q_goal", shape=(4,))
    K_P = np.array(check_gains(gains, Gains).K_P)
    params = ScaraParameters() if params is None else params
    if not isinstance(params, ScaraParameters):
        raise ScaraValueError(f"params must be a ScaraParameters, got {type(params).__name__}")
    e = q_goal - q
    return Scara(params).kinetic_energy(q, qd) + 0.5 * np.einsum("...i,i,...i->...", e, K_P, e)


def dissipation(t, qd, gains=None):
    """The energy the damping has taken, ``D(t) = integral_0^t qd^T K_D qd dt`` (trapezoid rule), J.

    For a set point with an exact gravity model and no friction, ``V(t) - V(0) = -D(t)`` in continuous
    time (:func:`lyapunov`). Sampled control breaks it slightly: the torque held over each sample lags the
    continuous law by ``dt / 2`` on average, which feeds the energy ``(dt / 2) integral qd^T K_P qd dt`` back
    (to first order in ``dt``; with the book's gains a fraction ``omega dt / 4`` = 0.5 % of ``D``).

    Parameters
    ----------
    t : (N,) array
        Sample times, s, increasing (e.g. ``result.t``).
    qd : (N, 4) array
        Joint velocities at those times (rad/s, m/s).
    gains : Gains, optional
        Default :class:`Gains`: ``K_D`` in N m s/rad (N s/m for joint 3).

    Returns
    -------
    (N,) ndarray
        ``D`` at each sample, J, from ``D[0] = 0``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``t`` is not increasing and finite, ``qd`` not a finite (N, 4) array or ``gains`` not a :class:`Gains`.

    Examples
    --------
    >>> qd = [[0.0, 0.0, 1.0, 0.0]] * 2  # 1 m/s on joint 3, K_D,3 = 340
    >>> dissipation([0.0, 1.0], qd).tolist()
    [0.0, 340.0]
    """
    t = real_array(t, "t", shape=(None,), min_size=1)
    qd = real_array(qd, "qd", shape=(len(t), 4))
    if len(t) > 1 and not np.all(np.diff(t) > 0):
        raise ScaraValueError(f"t must be increasing, got steps down to {float(np.diff(t).min())!r} s")
    K_D = np.array(check_gains(gains, Gains).K_D)
    power = np.einsum("ni,i,ni->n", qd, K_D, qd)
    out = np.zeros(len(t))
    out[1:] = np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))
    return out
