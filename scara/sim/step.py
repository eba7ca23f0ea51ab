"""The compiled plant step shared by every simulation: rates of the plant and one RK4 sample.

All functions are numba kernels that allocate nothing; their buffers come from :class:`Buffers`
(:func:`new_buffers`) allocated once per run. The plant's rates are

``qdd = B(q)^-1 (tau - C(q, qd) qd - g(q) - b qd - f_c tanh(qd / v_eps) + J(q)^T h)``

with ``h = env(t, q, qd, x, xd, env_params)`` evaluated only when ``with_env`` is true (free space
costs nothing).
"""

import numpy as np
from numba import njit

from .. import compiled as _c

__all__ = ["new_buffers", "pose_into", "wrench_into", "plant_rates", "rk4_sample"]

_jit = njit(cache=True, error_model="numpy")

# rows of the (N_VEC, 4) vector buffer
_X, _XD, _TAU, _G, _RHS, _Q1, _QD1 = 0, 1, 2, 3, 4, 5, 6
_KQ, _KV = 7, 11  # the 4 stage slopes of q (rows 7..10) and of qd (rows 11..14)
N_VEC = 15


def new_buffers():
    """Work buffers of one run: ``mats`` (3, 4, 4), ``J`` (6, 4), ``vecs`` (15, 4), ``h`` (6,)."""
    return np.zeros((3, 4, 4)), np.zeros((6, 4)), np.zeros((N_VEC, 4)), np.zeros(6)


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
def plant_rates(env, with_env, t, q, qd, tau, P, viscous, coulomb, v_eps, env_params, mats, J, vecs, h, qdd):
    """Accelerations ``qdd`` (4,) of the plant under the held torque ``tau``; False if ``B`` is singular.

    ``h`` (6,) receives the environment's wrench (left untouched in free space).
    """
    rhs = vecs[_TAU]
    for i in range(4):
        rhs[i] = tau[i] - viscous[i] * qd[i] - coulomb[i] * np.tanh(qd[i] / v_eps)
    if with_env:
        wrench_into(env, t, q, qd, P, env_params, mats[0], J, vecs[_X], vecs[_XD], h)
        for j in range(4):
            s = 0.0
            for r in range(6):
                s += J[r, j] * h[r]
            rhs[j] += s
    return _c.forward_dynamics_into(q, qd, rhs, P, mats[1], mats[2], vecs[_G], vecs[_RHS], qdd)


@_jit
def rk4_sample(env, with_env, t, dt, substeps, q, qd, tau, P, viscous, coulomb, v_eps, env_params, mats, J, vecs, h):
    """Advance ``(q, qd)`` in place over one sample ``dt`` by ``substeps`` classical RK4 steps, ``tau`` held.

    Returns False (state then undefined) if ``B`` lost positive definiteness on the way.
    """
    step = dt / substeps
    q1 = vecs[_Q1]
    qd1 = vecs[_QD1]
    for s in range(substeps):
        ts = t + s * step
        for stage in range(4):
            if stage == 0:
                c = 0.0
                for i in range(4):
                    q1[i] = q[i]
                    qd1[i] = qd[i]
            else:
                c = 0.5 * step if stage < 3 else step
                kq = vecs[_KQ + stage - 1]
                kv = vecs[_KV + stage - 1]
                for i in range(4):
                    q1[i] = q[i] + c * kq[i]
                    qd1[i] = qd[i] + c * kv[i]
            kq = vecs[_KQ + stage]
            for i in range(4):
                kq[i] = qd1[i]
            if not plant_rates(env, with_env, ts + c, q1, qd1, tau, P, viscous, coulomb, v_eps, env_params, mats, J,
                               vecs, h, vecs[_KV + stage]):  # fmt: skip
                return False
        w = step / 6.0
        for i in range(4):
            q[i] += w * (vecs[_KQ, i] + 2.0 * vecs[_KQ + 1, i] + 2.0 * vecs[_KQ + 2, i] + vecs[_KQ + 3, i])
            qd[i] += w * (vecs[_KV, i] + 2.0 * vecs[_KV + 1, i] + 2.0 * vecs[_KV + 2, i] + vecs[_KV + 3, i])
    return True
