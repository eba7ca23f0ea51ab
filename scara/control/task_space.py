"""Inverse dynamics in task space: the common inner core of the interaction controllers (ch. 8).

Every controller of the force chapter commands a task acceleration ``a`` for ``x = [x, y, z, phi]``
and turns it into joint torques with the model it believes (Siciliano et al., Eq. 9.26 ff.):

.. math::

   \\tau = B(q)\\,y + C(q, \\dot q)\\,\\dot q + g(q) - J(q)^T h, \\qquad
   y = J_A(q)^{-1} \\bigl(a - \\dot J_A(q, \\dot q)\\,\\dot q\\bigr),

where ``h`` is the measured wrench the environment exerts on the end-effector (the engine's
convention; the textbook's ``h_e = -h`` is the wrench the end-effector exerts, so ``-J^T h`` is its
``+J^T h_e``). With an exact model the plant ``B qdd + C qd + g = tau + J^T h`` then moves as
``xdd = a``: the controllers only choose ``a``.

:func:`task_space_torque` needs :data:`CORE_WORK` floats of scratch; the laws place their own scratch
after it.
"""

import numpy as np
from numba import njit

from .. import _numba_cache  # first: chooses where numba caches
from .. import compiled as _c
from ..errors import ScaraValueError
from ..smallmat import solve4
from ..validate import real_array

__all__ = ["CORE_WORK", "RCOND", "task_state", "task_space_torque", "contact_wrench_A", "axis_gains"]

CORE_WORK = 144
"""Scratch of :func:`task_space_torque` and :func:`task_state`: B, C, J_A, Jdot_A, T (16 each), J (24),
g, rhs, y (4 each), the solve's (4, 5) and x, xd (4 each)."""

RCOND = 1e-9
"""Pivot tolerance of the analytic-Jacobian solve; below it the law returns NaN torques (the engine then
stops with a clear reason)."""

_jit = njit(cache=_numba_cache.ENABLED, error_model="numpy")


@_jit
def task_state(q, qd, model, work):
    """End-effector ``x`` and ``xd`` (views into ``work``, 4 each) of a state, with the believed kinematics.

    Parameters
    ----------
    q, qd : (4,) ndarray
        Joint positions (rad, m) and velocities (rad/s, m/s).
    model : (27,) ndarray
        The parameters the controller believes, :meth:`scara.ScaraParameters.as_array`.
    work : (W,) ndarray
        The law's scratch space (the slices used are fixed by this module).

    Returns
    -------
    x, xd : (4,) ndarray
        Views into ``work``: end-effector ``[x, y, z, phi]`` (m, rad) and its rate (m/s, rad/s).
    """
    T = work[64:80].reshape((4, 4))
    JA = work[32:48].reshape((4, 4))
    x = work[136:140]
    xd = work[140:144]
    _c.fkine(q, model, T)
    _c.analytic_jacobian(q, model, JA)
    x[0] = T[0, 3]
    x[1] = T[1, 3]
    x[2] = T[2, 3]
    x[3] = q[0] + q[1] + q[3]
    for i in range(4):
        s = 0.0
        for j in range(4):
            s += JA[i, j] * qd[j]
        xd[i] = s
    return x, xd


@_jit
def contact_wrench_A(h, i):
    """Component ``i`` of the task-space wrench the end-effector exerts, ``h_A = [f_e, mu_e,z]`` (``h_e = -h``).

    Parameters
    ----------
    h : (6,) ndarray
        Measured wrench on the end-effector, base frame ``[f, mu]``, N and N m.
    i : int
        Component, 0..3 (``f_x, f_y, f_z, mu_z``).

    Returns
    -------
    float
        ``h_A[i]``, N (N m for ``i = 3``).
    """
    return -h[5] if i == 3 else -h[i]


@_jit
def task_space_torque(q, qd, a, h, model, work, tau):
    """Joint torques realising the task acceleration ``a`` (4,), into ``tau`` (4,).

    Returns False (``tau`` set to NaN) if the analytic Jacobian is singular at ``q``.

    Parameters
    ----------
    q, qd : (4,) ndarray
        Joint positions (rad, m) and velocities (rad/s, m/s).
    a : (4,) ndarray
        Task acceleration ``[x, y, z, phi]''``, m/s^2 and rad/s^2.
    h : (6,) ndarray
        Measured wrench on the end-effector, base frame ``[f, mu]``, N and N m.
    model : (27,) ndarray
        The parameters the controller believes, :meth:`scara.ScaraParameters.as_array`.
    work : (W,) ndarray
        The law's scratch space (the slices used are fixed by this module).
    tau : (4,) ndarray
        Output: joint torques and force, N m and N, written in place.

    Returns
    -------
    bool
        False when the analytic Jacobian is singular at ``q`` (``tau`` then NaN), else True.
    """
    B = work[0:16].reshape((4, 4))
    C = work[16:32].reshape((4, 4))
    JA = work[32:48].reshape((4, 4))
    JAd = work[48:64].reshape((4, 4))
    J = work[80:104].reshape((6, 4))
    g = work[104:108]
    rhs = work[108:112]
    y = work[112:116]
    sw = work[116:136].reshape((4, 5))
    _c.analytic_jacobian(q, model, JA)
    _c.analytic_jacobian_dot(q, qd, model, JAd)
    for i in range(4):
        s = a[i]
        for j in range(4):
            s -= JAd[i, j] * qd[j]
        rhs[i] = s
    if not solve4(JA, rhs, y, sw, RCOND):
        for i in range(4):
            tau[i] = np.nan
        return False
    _c.inverse_dynamics_into(q, qd, y, model, B, C, g, tau)
    _c.jacobian(q, model, J)
    for j in range(4):
        s = 0.0
        for r in range(6):
            s += J[r, j] * h[r]
        tau[j] -= s
    return True


def axis_gains(name, value, strict=True, owner="Gains"):
    """A gain per task axis ``[x, y, z, phi]``: a number or 4 numbers, finite and > 0 (>= 0 if not ``strict``).

    Parameters
    ----------
    name : str
        The gain's field name (for the message).
    value : float or 4 floats
    strict : bool
        Require > 0 (True) or >= 0.
    owner : str
        The gains class's name (for the message).

    Returns
    -------
    (4,) float array

    Raises
    ------
    ScaraValueError
        Naming ``owner.name`` and the value.
    """
    a = real_array(value, f"{owner}.{name}")  # bools and strings refused
    a = np.full(4, float(a)) if a.ndim == 0 else a
    if a.shape != (4,):
        raise ScaraValueError(f"{owner}.{name} must be a number or 4 numbers (x, y, z, phi), got {value!r}")
    if not np.all(np.isfinite(a)):
        raise ScaraValueError(f"{owner}.{name} must be finite, got {value!r}")
    bad = np.flatnonzero(a <= 0) if strict else np.flatnonzero(a < 0)
    if bad.size:
        i = int(bad[0])
        what = "> 0" if strict else ">= 0"
        extra = " (a zero makes the matrix singular)" if strict and a[i] == 0 else ""
        raise ScaraValueError(f"{owner}.{name}[{i}] must be {what}{extra}, got {float(a[i])!r} in {value!r}")
    return a
