"""The compiled plant step shared by every simulation: the plant's rates and one RK4 sample.

All functions are numba kernels that allocate nothing and slice nothing: every buffer is its own
array, made once per run by :func:`new_workspace` (a view of a larger array would cost a reference
count per use, which at four stages per step is as dear as the arithmetic). The plant's rates are

``qdd = B(q)^-1 (tau - C(q, qd) qd - g(q) - b qd - f_c tanh(qd / v_eps) + J(q)^T h)``

with ``h = env(t, q, qd, x, xd, env_params)`` evaluated only when ``with_env`` is true (free space
costs nothing), and the Coulomb term only on joints where ``f_c != 0``.
"""

import numpy as np
from numba import njit

from .. import compiled as _c

__all__ = ["add_wrench", "new_workspace", "plant_rates", "pose_into", "rk4_sample", "wrench_into"]

_jit = njit(cache=True, error_model="numpy")


def new_workspace():
    """Buffers of one run, in the order :func:`rk4_sample` takes them after ``env_params``:
    ``T`` (4, 4), ``J`` (6, 4), ``B``, ``C`` (4, 4), ``g``, ``rhs``, ``net``, ``x``, ``xd`` (4,), ``h`` (6,),
    ``q1``, ``qd1``, ``qdd`` (4,), ``kq``, ``kv`` (4, 4)."""
    m = lambda *s: np.zeros(s)  # noqa: E731
    return (m(4, 4), m(6, 4), m(4, 4), m(4, 4), m(4), m(4), m(4), m(4), m(4), m(6), m(4), m(4), m(4), m(4, 4),
            m(4, 4))  # fmt: skip


@_jit
def pose_into(q, qd, P, T, J, x, xd):
    """End-effector ``x = [x, y, z, phi]`` and ``xd`` (4,) of a state, with ``T`` (4, 4), ``J`` (6, 4) work."""
    _c.fkine(q, P, T)
    _c.jacobian(q, P, J)
    x[0] = T[0, 3]
    x[1] = T[1, 3]
    x[2] = T[2, 3]
    x[3] = q[0] + q[1] + q[3]
    for i in range(4):
        r = 5 if i == 3 else i
        s = 0.0
        for j in range(4):
            s += J[r, j] * qd[j]
        xd[i] = s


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


@_jit
def plant_rates(env, with_env, t, q, qd, tau, P, viscous, coulomb, v_eps, env_params, T, J, B, C, g, rhs, net, x, xd,
                h, qdd):  # fmt: skip
    """Accelerations ``qdd`` (4,) of the plant under the held torque ``tau``; False if ``B`` is singular.

    ``h`` (6,) receives the environment's wrench (left untouched in free space); the other arrays after
    ``env_params`` are work buffers.
    """
    for i in range(4):
        r = tau[i] - viscous[i] * qd[i]
        if coulomb[i] != 0.0:  # tanh costs a tenth of the dynamics: skipped when off
            r -= coulomb[i] * np.tanh(qd[i] / v_eps)
        net[i] = r
    if with_env:
        wrench_into(env, t, q, qd, P, env_params, T, J, x, xd, h)
        for j in range(4):
            s = 0.0
            for r in range(6):
                s += J[r, j] * h[r]
            net[j] += s
    return _c.forward_dynamics_into(q, qd, net, P, B, C, g, rhs, qdd)


@_jit
def rk4_sample(env, with_env, t, dt, substeps, q, qd, tau, P, viscous, coulomb, v_eps, env_params, T, J, B, C, g, rhs,
               net, x, xd, h, q1, qd1, qdd, kq, kv):  # fmt: skip
    """Advance ``(q, qd)`` in place over one sample ``dt`` by ``substeps`` classical RK4 steps, ``tau`` held.

    The arrays after ``env_params`` are the work buffers of :func:`new_workspace`. Returns False (the
    state then undefined) if ``B`` lost positive definiteness on the way.
    """
    step = dt / substeps
    for s in range(substeps):
        ts = t + s * step
        for stage in range(4):
            c = 0.0 if stage == 0 else (0.5 * step if stage < 3 else step)
            for i in range(4):
                if stage == 0:
                    q1[i] = q[i]
                    qd1[i] = qd[i]
                else:
                    q1[i] = q[i] + c * kq[stage - 1, i]
                    qd1[i] = qd[i] + c * kv[stage - 1, i]
                kq[stage, i] = qd1[i]
            ok = plant_rates(env, with_env, ts + c, q1, qd1, tau, P, viscous, coulomb, v_eps, env_params, T, J, B, C,
                             g, rhs, net, x, xd, h, qdd)  # fmt: skip
            if not ok:
                return False
            for i in range(4):
                kv[stage, i] = qdd[i]
        w = step / 6.0
        for i in range(4):
            q[i] += w * (kq[0, i] + 2.0 * kq[1, i] + 2.0 * kq[2, i] + kq[3, i])
            qd[i] += w * (kv[0, i] + 2.0 * kv[1, i] + 2.0 * kv[2, i] + kv[3, i])
    return True
