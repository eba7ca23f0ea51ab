"""Compiled pieces of the plant step: the end-effector pose and the environment's joint torques.

Numba kernels that allocate nothing; their buffers come from the caller. The engine
(:mod:`scara.sim.engine`) integrates

``qdd = B(q)^-1 (tau - C(q, qd) qd - g(q) - b qd - f_c tanh(qd / v_eps) + J(q)^T h)``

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
    """The environment's wrench ``h`` (6,) at a state (also leaves ``J`` (6, 4) and ``x``, ``xd`` set)."""
    pose_into(q, qd, P, T, J, x, xd)
    env(t, q, qd, x, xd, env_params, h)


@_jit
def add_wrench(env, t, q, qd, P, env_params, T, J, x, xd, h, net):
    """``net += J(q)^T h`` with ``h`` (6,) the environment's wrench at the state (``T``, ``J``, ``x``, ``xd``: work)."""
    wrench_into(env, t, q, qd, P, env_params, T, J, x, xd, h)
    for j in range(4):
        s = 0.0
        for r in range(6):
            s += J[r, j] * h[r]
        net[j] += s
