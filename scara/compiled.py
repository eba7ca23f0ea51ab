"""Numba-compiled model functions for simulation kernels.

Every function of :mod:`scara._generated` compiled with ``@njit(cache=True)`` under the same name
and signature (``name(q, ..., P, out)``), plus a hand-written 4x4 symmetric positive-definite solve
and the forward dynamics built on it. They allocate nothing when given their buffers, so they can
sit inside a compiled simulation loop.

**These kernels check nothing, by design**: they sit inside loops of tens of thousands of steps,
where a check would cost more than the arithmetic. They expect C-contiguous float64 arrays of the
documented shapes, a parameter array from :meth:`scara.ScaraParameters.as_array` (whose
constructor refuses bad parameters, including any for which ``B(q)`` is not positive definite),
and finite numbers; anything else gives garbage, NaN or a crash, not an error naming the
argument. Every Python-level entry that feeds them (:class:`scara.Scara`,
:func:`scara.clik.run_clik`, the experiments) checks its arguments first
(:mod:`scara.validate`); call the kernels directly only from code that has done the same.

The first call in a new environment compiles (seconds); later processes load the machine code
from numba's cache: ``__pycache__`` beside :mod:`scara._generated` when the package folder is
writable, otherwise ``$XDG_CACHE_HOME/scara-numba`` (``~/.cache/scara-numba``), seeded from a
shipped ``__pycache__``; set ``NUMBA_CACHE_DIR`` to choose another folder (see
:mod:`scara._numba_cache`).
"""

import numpy as np
from numba import njit

from . import _generated as _g
from . import _numba_cache  # chooses numba's cache folder before anything compiles
from .smallmat import solve_spd4

__all__ = [
    "fkine", "jacobian", "analytic_jacobian", "analytic_jacobian_dot", "inertia", "coriolis",
    "gravity", "kinetic_energy", "potential_energy", "regressor", "regressor_base",
    "dynamic_parameters", "base_parameters", "solve_spd4", "forward_dynamics_into",
    "forward_dynamics", "inverse_dynamics_into", "task_pose", "pose_into", "warm_up",
]

_jit = njit(cache=_numba_cache.ENABLED, fastmath=False, error_model="numpy")

fkine = _jit(_g.fkine)
jacobian = _jit(_g.jacobian)
analytic_jacobian = _jit(_g.analytic_jacobian)
analytic_jacobian_dot = _jit(_g.analytic_jacobian_dot)
inertia = _jit(_g.inertia)
coriolis = _jit(_g.coriolis)
gravity = _jit(_g.gravity)
kinetic_energy = _jit(_g.kinetic_energy)
potential_energy = _jit(_g.potential_energy)
regressor = _jit(_g.regressor)
regressor_base = _jit(_g.regressor_base)
dynamic_parameters = _jit(_g.dynamic_parameters)
base_parameters = _jit(_g.base_parameters)

for _kernel in (fkine, jacobian, analytic_jacobian, analytic_jacobian_dot, inertia, coriolis, gravity, kinetic_energy,
                potential_energy, regressor, regressor_base, dynamic_parameters, base_parameters):
    _kernel.__doc__ = (
        f"{_kernel.py_func.__doc__}\n\n"
        f"Compiled :func:`scara._generated.{_kernel.py_func.__name__}`: fills ``out`` and checks nothing (no shapes, "
        f"dtypes or finiteness): see :mod:`scara.compiled`."
    )
del _kernel


@_jit
def forward_dynamics_into(q, qd, tau, P, B, C, g, rhs, qdd):
    """``qdd = B(q)^-1 (tau - C(q, qd) qd - g(q))`` into ``qdd`` (4,), with work buffers. Checks nothing.

    Parameters
    ----------
    q, qd, tau : (4,) float arrays
        Joint positions (rad, m), velocities (rad/s, m/s), joint torques/forces (N m, N).
    P : (27,) float array
        Flat parameters, :meth:`scara.ScaraParameters.as_array`.
    B, C : (4, 4) float arrays; g, rhs : (4,) float arrays
        Work buffers (overwritten).
    qdd : (4,) float array
        Output accelerations.

    Returns
    -------
    bool
        ``False`` if ``B`` was not positive definite (parameters without mass or inertia).
    """
    inertia(q, P, B)
    coriolis(q, qd, P, C)
    gravity(q, P, g)
    for i in range(4):
        s = tau[i] - g[i]
        for j in range(4):
            s -= C[i, j] * qd[j]
        rhs[i] = s
    return solve_spd4(B, rhs, qdd)


@_jit
def forward_dynamics(q, qd, tau, P):
    """Joint accelerations ``(4,)`` for one state; allocates its buffers (see ``forward_dynamics_into``).

    Checks nothing but the definiteness of ``B`` (a plain ``ValueError``).
    """
    B = np.empty((4, 4))
    C = np.empty((4, 4))
    g = np.empty(4)
    rhs = np.empty(4)
    qdd = np.empty(4)
    if not forward_dynamics_into(q, qd, tau, P, B, C, g, rhs, qdd):
        raise ValueError("inertia matrix B(q) is not positive definite: check the masses and inertias in P")
    return qdd


@_jit
def inverse_dynamics_into(q, qd, qdd, P, B, C, g, tau):
    """``tau = B(q) qdd + C(q, qd) qd + g(q)`` into ``tau`` (4,), with work buffers ``B``, ``C``, ``g``.

    Checks nothing.
    """
    inertia(q, P, B)
    coriolis(q, qd, P, C)
    gravity(q, P, g)
    for i in range(4):
        s = g[i]
        for j in range(4):
            s += B[i, j] * qdd[j] + C[i, j] * qd[j]
        tau[i] = s


@_jit
def task_pose(q, P, T, x):
    """End-effector ``x = [x, y, z, phi]`` (4,) of ``q``, m and rad, with ``T`` (4, 4) work. Checks nothing.

    Parameters
    ----------
    q : (4,) float array
        Joint positions (rad, m).
    P : (27,) float array
        Flat parameters, :meth:`scara.ScaraParameters.as_array`.
    T : (4, 4) float array
        Work buffer: left holding the forward kinematics.
    x : (4,) float array
        Output pose; the yaw ``phi = theta1 + theta2 + theta4`` is not wrapped.
    """
    fkine(q, P, T)
    x[0] = T[0, 3]
    x[1] = T[1, 3]
    x[2] = T[2, 3]
    x[3] = q[0] + q[1] + q[3]


@_jit
def pose_into(q, qd, P, T, J, x, xd):
    """End-effector ``x = [x, y, z, phi]`` and its rate ``xd`` (4,) of a state. Checks nothing.

    Parameters
    ----------
    q, qd : (4,) float arrays
        Joint positions (rad, m) and velocities (rad/s, m/s).
    P : (27,) float array
        Flat parameters, :meth:`scara.ScaraParameters.as_array`.
    T, J : (4, 4), (6, 4) float arrays
        Work buffers: left holding the forward kinematics and the geometric Jacobian.
    x, xd : (4,) float arrays
        Output pose (m, rad) and rate (m/s, rad/s): rows 0, 1, 2 and 5 of ``J qd``.
    """
    task_pose(q, P, T, x)
    jacobian(q, P, J)
    for i in range(4):
        r = 5 if i == 3 else i
        s = 0.0
        for j in range(4):
            s += J[r, j] * qd[j]
        xd[i] = s


def warm_up(P=None):
    """Compile (or load from cache) the kernels once, so the first interactive call is fast.

    Parameters
    ----------
    P : (27,) float array, optional
        Any valid parameter array; defaults to the book's robot.
    """
    if P is None:
        from .params import ScaraParameters

        P = ScaraParameters().as_array()
    from .validate import real_array

    P = np.ascontiguousarray(real_array(P, "P", shape=(len(_g.PARAMETER_NAMES),)))
    z = np.zeros(4)
    forward_dynamics(z, z, z, P)
    out44 = np.empty((4, 4))
    for f in (fkine, analytic_jacobian, inertia):
        f(z, P, out44)
    jacobian(z, P, np.empty((6, 4)))
    analytic_jacobian_dot(z, z, P, out44)
    coriolis(z, z, P, out44)
    regressor(z, z, z, z, P, np.empty((4, 20)))
    regressor_base(z, z, z, z, P, np.empty((4, len(_g.BASE_NAMES))))
    pose_into(z, z, P, out44, np.empty((6, 4)), np.empty(4), np.empty(4))
