"""PD control with gravity compensation in joint space.

``tau = K_P (q_d - q) + K_D (qd_d - qd) + g(q)``

with ``g`` from the model the controller believes and diagonal gains in torque units. It cancels
gravity but neither the inertia nor the Coriolis terms, so along a moving reference it lags (the
error is driven by ``B qdd_d + C qd``); at rest with an exact gravity model the error vanishes
(Lyapunov, ``V = qd^T B qd / 2 + e^T K_P e / 2``).

Default gains (:class:`Gains`): ``K_P = B_ii omega^2`` and ``K_D = 2 B_ii omega`` with
``omega = 20 rad/s`` and ``B_ii`` the inertia diagonal at the report path's start
(14.06, 2.727, 8.474, 0.006 in kg m^2 and kg), rounded: ``K_P = (5600, 1100, 3400, 2.4)`` N m/rad
(N/m), ``K_D = (560, 110, 340, 0.24)`` N m s/rad (N s/m). Treating each joint alone,
``B_ii s^2 + K_D s + K_P``: at the start configuration the poles lie within 10 % of ``-20 rad/s`` on
every joint (the rounding moves the double pole: -22.0 and -18.3 rad/s on joint 2, -19.9 +- 1.3j on
joint 1). Joint 1's inertia falls to 4.10 kg m^2 when the elbow folds along the path, which moves its
poles to about ``-10.9`` and ``-126 rad/s`` (over-damped); the fastest pole times the 1 ms sample
stays far below the discrete stability limit.
"""

from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import _numba_cache  # chooses where numba caches (before anything compiles)
from .. import compiled as _c
from ..errors import ScaraValueError
from ..loop_interface import LAW_SIG, REF_Q, REF_QD, Controller
from ._checks import JointPD, check_gains, check_model

__all__ = ["Gains", "controller", "pd_gravity_law", "joint_poles", "WORK_SIZE"]

WORK_SIZE = 4
"""Scratch the law needs: ``g`` (4)."""


@dataclass(frozen=True)
class Gains(JointPD):
    """Gains of PD with gravity compensation, the book's defaults.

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
    """``tau = K_P e + K_D ed + g(q)`` with the believed ``model`` (signature ``LAW_SIG``).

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
