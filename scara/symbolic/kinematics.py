"""Kinematics of the SCARA from its Denavit--Hartenberg table (report Table 4).

Standard DH convention: ``A_i = Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)``.
All joint axes are parallel to ``z0``, which points up.
"""

from functools import cache

import sympy as sp

from .symbols import a1, a2, q, qd

DH_TABLE = (
    # (a_i, alpha_i, d_i, theta_i, joint kind)
    (a1, 0, 0, q[0], "revolute"),
    (a2, 0, 0, q[1], "revolute"),
    (0, 0, q[2], 0, "prismatic"),
    (0, 0, 0, q[3], "revolute"),
)
"""Report Table 4 with ``a1 = a2 = 0.5`` m kept symbolic."""


def dh_transform(a, alpha, d, theta):
    """Homogeneous transform of one DH row, ``(4, 4)`` sympy matrix.

    Parameters
    ----------
    a, alpha, d, theta : sympy.Expr or float
        The DH row: link length (m), twist (rad), offset (m) and joint angle (rad).

    Returns
    -------
    sympy.Matrix
        The transform, (4, 4).
    """
    ct, st = sp.cos(theta), sp.sin(theta)
    ca, sa = sp.cos(alpha), sp.sin(alpha)
    return sp.Matrix(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0, sa, ca, d],
            [0, 0, 0, 1],
        ]
    )


@cache
def frame_transforms():
    """Transforms ``T_0^i`` for ``i = 0..4`` (base to frame i), tuple of ``(4, 4)`` matrices."""
    frames = [sp.eye(4)]
    for a, alpha, d, theta, _ in DH_TABLE:
        frames.append(sp.simplify(frames[-1] * dh_transform(a, alpha, d, theta)))
    return tuple(frames)


def forward_kinematics():
    """End-effector pose ``T_0^4(q)``, ``(4, 4)``.

    Returns
    -------
    sympy.Matrix
        ``T_0^4``, (4, 4).
    """
    return frame_transforms()[-1]


@cache
def geometric_jacobian():
    """Geometric Jacobian ``J(q)``, ``(6, 4)``: rows ``[v; omega]`` in the base frame.

    Column i is ``[z_{i-1} x (p_e - p_{i-1}); z_{i-1}]`` for a revolute joint and ``[z_{i-1}; 0]`` for
    a prismatic joint.
    """
    frames = frame_transforms()
    p_e = frames[-1][:3, 3]
    columns = []
    for i, (*_, kind) in enumerate(DH_TABLE):
        z = frames[i][:3, 2]
        p = frames[i][:3, 3]
        if kind == "revolute":
            columns.append(sp.Matrix.vstack(z.cross(p_e - p), z))
        else:
            columns.append(sp.Matrix.vstack(z, sp.zeros(3, 1)))
    return sp.simplify(sp.Matrix.hstack(*columns))


@cache
def task_coordinates():
    """Task coordinates ``x = [x, y, z, phi]`` as functions of ``q``, ``(4, 1)``.

    ``phi`` is the rotation of the end-effector frame about ``z0``: the sum of the revolute joint
    angles, since every axis is parallel to ``z0``.
    """
    T = forward_kinematics()
    # R = Rot_z(phi) exactly; read phi off the rotation, then check it is the angle sum.
    phi = q[0] + q[1] + q[3]
    assert sp.simplify(T[:3, :3] - sp.rot_axis3(-phi)) == sp.zeros(3, 3)
    return sp.Matrix([T[0, 3], T[1, 3], T[2, 3], phi])


@cache
def analytic_jacobian():
    """Analytic Jacobian ``J_A = d[x, y, z, phi]/dq``, ``(4, 4)``."""
    return sp.simplify(task_coordinates().jacobian(q))


def time_derivative(matrix):
    """Total time derivative of a matrix of ``q`` along ``qd``: ``sum_k d(M)/dq_k qd_k``.

    Parameters
    ----------
    matrix : sympy.Matrix
        A matrix of expressions in the joint symbols ``q``.

    Returns
    -------
    sympy.Matrix
        ``dM/dt``, the shape of ``matrix``.
    """
    return sp.simplify(sum((sp.diff(matrix, q[k]) * qd[k] for k in range(len(q))), sp.zeros(*matrix.shape)))


def analytic_jacobian_dot():
    """``dJ_A/dt (q, qd)``, ``(4, 4)``.

    Returns
    -------
    sympy.Matrix
        ``dJ_A/dt``, (4, 4).
    """
    return time_derivative(analytic_jacobian())
