"""Compiled pieces of the plant step: the end-effector pose and the environment's joint torques.

Numba kernels that allocate nothing; their buffers come from the caller. The engine
(:mod:`scara.sim.engine`) integrates

.. math::

   \\ddot q = B(q)^{-1} \\bigl(\\tau - C(q, \\dot q)\\,\\dot q - g(q) - b\\,\\dot q
   - f_c \\tanh(\\dot q / v_\\epsilon) + J(q)^T h\\bigr)

with ``h = env(t, q, qd, x, xd, env_params)`` added by :func:`add_wrench` only when an environment is
attached (free space costs nothing).
"""

from numba import njit

from .. import _numba_cache  # chooses where numba caches (before anything compiles)
from ..compiled import pose_into  # the shared pose helper, re-exported here for the plant's pieces

__all__ = ["add_wrench", "pose_into", "wrench_into"]

_jit = njit(cache=_numba_cache.ENABLED, error_model="numpy")


@_jit
def wrench_into(env, t, q, qd, P, env_params, T, J, x, xd, h):
    """The environment's wrench ``h`` (6,) at a state (also leaves ``J`` (6, 4) and ``x``, ``xd`` set).

    Parameters
    ----------
    env : numba function
        The environment, compiled with :data:`scara.loop_interface.ENV_SIG`.
    t : float
        Time, s.
    q, qd : (4,) ndarray
        Joint positions (rad, m) and velocities (rad/s, m/s).
    P : (27,) ndarray
        Robot parameters, :meth:`scara.ScaraParameters.as_array`.
    env_params : (P,) ndarray
        The environment's parameters.
    T : (4, 4) ndarray
        Work: the end-effector pose.
    J : (6, 4) ndarray
        Work: the geometric Jacobian (left set on return).
    x, xd : (4,) ndarray
        Output: end-effector ``[x, y, z, phi]`` (m, rad) and its rate (m/s, rad/s).
    h : (6,) ndarray
        Output: the environment's wrench, base frame ``[f, mu]``, N and N m.
    """
    pose_into(q, qd, P, T, J, x, xd)
    env(t, q, qd, x, xd, env_params, h)


@_jit
def add_wrench(env, t, q, qd, P, env_params, T, J, x, xd, h, net):
    """``net += J(q)^T h`` with ``h`` (6,) the environment's wrench at the state (``T``, ``J``, ``x``, ``xd``: work).

    Parameters
    ----------
    env : numba function
        The environment, compiled with :data:`scara.loop_interface.ENV_SIG`.
    t : float
        Time, s.
    q, qd : (4,) ndarray
        Joint positions (rad, m) and velocities (rad/s, m/s).
    P : (27,) ndarray
        Robot parameters, :meth:`scara.ScaraParameters.as_array`.
    env_params : (P,) ndarray
        The environment's parameters.
    T : (4, 4) ndarray
        Work: the end-effector pose.
    J : (6, 4) ndarray
        Work: the geometric Jacobian (left set on return).
    x, xd : (4,) ndarray
        Output: end-effector ``[x, y, z, phi]`` (m, rad) and its rate (m/s, rad/s).
    h : (6,) ndarray
        Output: the environment's wrench, base frame ``[f, mu]``, N and N m.
    net : (4,) ndarray
        Joint torques (N m, N for joint 3) to which ``J^T h`` is added in place.
    """
    wrench_into(env, t, q, qd, P, env_params, T, J, x, xd, h)
    for j in range(4):
        s = 0.0
        for r in range(6):
            s += J[r, j] * h[r]
        net[j] += s
