"""Lagrangian dynamics of the SCARA with links and motors.

Bodies (conventions of the book):

* link i (i = 1, 2): centre of mass on the link's axis at distance ``l_i`` from joint i; ``I_li`` is
  its moment of inertia about the vertical axis through the centre of mass;
* links 3 (the vertical quill) and 4 (the wrist): centre of mass on the joint-3/4 axis, ``l3``, ``l4``
  below the origins of frames 3 and 4; ``I_l3``, ``I_l4`` about that vertical axis;
* motor i: stator and rotor on joint i's axis, carried by the body before it (motor 1 by the base,
  motor 2 by link 1); motors 3 and 4 travel with the vertical stage (their height follows ``d3``, as
  the report's ``g(q)`` and ``b33`` require). The rotor of motor i spins at ``k_ri * qd_i``
  relative to the body that carries it (for the prismatic joint, ``k_r3`` is in rad/m, as for a
  ball screw), so its absolute angular velocity is ``omega_{i-1} + k_ri qd_i z_{i-1}``.

Every body turns about a vertical axis, so only the inertia about ``z`` enters the kinetic energy;
:func:`angular_velocities` checks that the horizontal components vanish.
"""

from functools import cache

import sympy as sp

from .kinematics import DH_TABLE, frame_transforms, geometric_jacobian
from .symbols import N_JOINTS, I_l, I_m, g0, k_r, l1, l2, l3, l4, m_l, m_m, q, qd

Z = sp.Matrix([0, 0, 1])


@cache
def _centres_of_mass():
    """Positions of the link and motor centres of mass, two lists of ``(3, 1)`` matrices."""
    T = frame_transforms()
    origin = [Ti[:3, 3] for Ti in T]
    x_axis = [Ti[:3, 0] for Ti in T]
    links = [
        origin[0] + l1 * x_axis[1],  # link 1 between joint 1 and joint 2
        origin[1] + l2 * x_axis[2],  # link 2 between joint 2 and joint 3
        origin[3] - l3 * Z,  # link 3: the quill, moves with d3
        origin[4] - l4 * Z,  # link 4: the wrist
    ]
    # motor i sits on joint i's axis; joint 3's and 4's axis is at the end of link 2, and these two
    # motors ride on the vertical stage (height d3).
    motors = [origin[0], origin[1], origin[3], origin[3]]
    return links, motors


@cache
def angular_velocities():
    """Absolute angular velocities of links and rotors, two lists of ``(3, 1)`` matrices."""
    J_O = geometric_jacobian()[3:, :]
    links = [sp.simplify(J_O[:, : i + 1] * qd[: i + 1, :]) for i in range(N_JOINTS)]
    T = frame_transforms()
    rotors = []
    for i in range(N_JOINTS):
        carrier = links[i - 1] if i > 0 else sp.zeros(3, 1)
        rotors.append(sp.simplify(carrier + k_r[i] * qd[i] * T[i][:3, 2]))
    for w in links + rotors:
        assert w[0] == 0 and w[1] == 0, "every body must turn about a vertical axis"
    return links, rotors


def _velocity(p):
    return p.jacobian(q) * qd


@cache
def kinetic_energy():
    """Total kinetic energy ``T(q, qd)``, J."""
    p_links, p_motors = _centres_of_mass()
    w_links, w_rotors = angular_velocities()
    T = 0
    for i in range(N_JOINTS):
        v = _velocity(p_links[i])
        T += m_l[i] * (v.T * v)[0] / 2 + I_l[i] * w_links[i][2] ** 2 / 2
        v = _velocity(p_motors[i])
        T += m_m[i] * (v.T * v)[0] / 2 + I_m[i] * w_rotors[i][2] ** 2 / 2
    return sp.expand(sp.simplify(T))


@cache
def potential_energy():
    """Gravitational potential energy ``U(q)``, J, with gravity ``-g0 z0`` and ``U = 0`` at ``z = 0``."""
    p_links, p_motors = _centres_of_mass()
    U = sum(m_l[i] * g0 * p_links[i][2] + m_m[i] * g0 * p_motors[i][2] for i in range(N_JOINTS))
    return sp.expand(U)


@cache
def inertia_matrix():
    """``B(q)``, ``(4, 4)``: the Hessian of the kinetic energy in ``qd``."""
    T = kinetic_energy()
    return sp.Matrix(N_JOINTS, N_JOINTS, lambda i, j: sp.factor_terms(sp.expand(sp.diff(T, qd[i], qd[j]))))


def christoffel_coriolis(B):
    """``C(q, qd)`` from the Christoffel symbols of the first kind of ``B``.

    ``c_ij = sum_k c_ijk qd_k``, ``c_ijk = (db_ij/dq_k + db_ik/dq_j - db_jk/dq_i) / 2``.

    Parameters
    ----------
    B : sympy.Matrix
        The inertia matrix ``B(q)``, (4, 4), in the joint symbols ``q``.

    Returns
    -------
    sympy.Matrix
        ``C``, (4, 4).
    """

    def c(i, j):
        return sp.factor_terms(
            sp.simplify(
                sum(
                    (sp.diff(B[i, j], q[k]) + sp.diff(B[i, k], q[j]) - sp.diff(B[j, k], q[i])) * qd[k] / 2
                    for k in range(N_JOINTS)
                )
            )
        )

    return sp.Matrix(N_JOINTS, N_JOINTS, c)


def gravity_vector():
    """``g(q) = dU/dq``, ``(4, 1)``.

    Returns
    -------
    sympy.Matrix
        ``g``, (4, 1).
    """
    return sp.Matrix([sp.diff(potential_energy(), qi) for qi in q])


@cache
def model():
    """The whole dynamic model: a dict with ``T``, ``U``, ``B``, ``C``, ``g``."""
    B = inertia_matrix()
    return {
        "T": kinetic_energy(),
        "U": potential_energy(),
        "B": B,
        "C": christoffel_coriolis(B),
        "g": gravity_vector(),
    }


def joint_kinds():
    """Joint kinds from the DH table, tuple of ``"revolute"`` / ``"prismatic"``.

    Returns
    -------
    tuple of str
        ``"revolute"`` or ``"prismatic"`` per joint.
    """
    return tuple(row[-1] for row in DH_TABLE)
