"""The SCARA of :mod:`scara` rebuilt as a pinocchio model, for cross-checks and benchmarks.

Pinocchio is an independent rigid-body library (spatial-algebra recursions, no symbolic algebra), so
agreement with it checks the generated Lagrangian model. The tree follows the DH table:

====  ============  ===================================  ============================================
body  joint         placement in the parent's frame      carries
====  ============  ===================================  ============================================
1     RZ (theta1)   identity (base frame 0)              link 1; motor 2 (mass and rotor) at x = a1
2     RZ (theta2)   translation (a1, 0, 0)               link 2
3     PZ (d3)       translation (a2, 0, 0)               link 3 at z = -l3; motors 3 and 4 at z = 0
4     RZ (theta4)   identity                             link 4 at z = -l4
====  ============  ===================================  ============================================

Body 3 (the vertical stage) turns with ``theta1 + theta2`` like link 2, so motors 3 and 4 riding on it
have the height ``d3`` and the carrier angular velocity the model gives them. Motor 1 sits on the fixed
base: only its rotor counts.

A rotor is a body spinning relative to its carrier at ``k_r qd_i``; its kinetic energy is
``I_m (omega_carrier + k_r qd_i)^2 / 2``. Of the three terms of that square:

* ``I_m omega_carrier^2 / 2`` -- the rotor's inertia rigidly attached to the carrier body (put into
  that body's spatial inertia here);
* ``I_m k_r^2 qd_i^2 / 2`` -- pinocchio's ``model.armature[i] = k_r^2 I_m`` (added to the diagonal of
  ``M`` by ``crba``, and also used by ``rnea`` and ``aba``);
* ``I_m k_r omega_carrier qd_i`` -- the gyroscopic coupling, which pinocchio has no slot for. Since
  every carrier turns about ``z`` at a constant combination of joint rates, this is ``qd^T K qd / 2``
  with a constant symmetric matrix ``K`` (:func:`rotor_coupling`); a constant addition to ``B``
  adds nothing to the Christoffel symbols, hence nothing to ``C`` or to ``rnea(q, qd, 0)``.

So ``B_scara = M_pinocchio + K`` and ``C qd + g = nle_pinocchio``.
"""

import numpy as np
import pinocchio as pin

__all__ = ["build_pinocchio_model", "rotor_coupling", "END_EFFECTOR_FRAME"]

END_EFFECTOR_FRAME = "end_effector"
"""Name of the frame at the origin of DH frame 4 (the end-effector), attached to joint 4."""


def _body(mass, lever, inertia_z):
    """Spatial inertia of a body turning about ``z``: ``inertia_z`` about the vertical axis through the COM.

    Only the ``zz`` entry ever enters (angular velocities are vertical); the horizontal moments are set
    equal to it so the inertia is a valid one (pinocchio's ``Inertia(m, c, I)`` takes ``I`` about the
    centre of mass ``c``, in the body's frame).
    """
    return pin.Inertia(float(mass), np.asarray(lever, dtype=float), float(inertia_z) * np.eye(3))


def build_pinocchio_model(params):
    """A :class:`pinocchio.Model` of the SCARA described by ``params`` (a :class:`scara.ScaraParameters`).

    The model has ``nq = nv = 4`` in the order ``[theta1, theta2, d3, theta4]``, gravity ``-g0 z0``,
    ``armature = k_r^2 I_m`` and a frame :data:`END_EFFECTOR_FRAME` at the end-effector. The rotor
    coupling it lacks is :func:`rotor_coupling`.
    """
    p = params
    m_l, I_l, m_m, I_m = p.m_l, p.I_l, p.m_m, p.I_m
    model = pin.Model()
    model.name = "scara"
    identity = pin.SE3.Identity()

    def shift(x, y, z):
        return pin.SE3(np.eye(3), np.array([x, y, z], dtype=float))

    j1 = model.addJoint(0, pin.JointModelRZ(), identity, "theta1")
    body1 = _body(m_l[0], [p.l1, 0.0, 0.0], I_l[0]) + _body(m_m[1], [p.a1, 0.0, 0.0], I_m[1])
    model.appendBodyToJoint(j1, body1, identity)

    j2 = model.addJoint(j1, pin.JointModelRZ(), shift(p.a1, 0.0, 0.0), "theta2")
    model.appendBodyToJoint(j2, _body(m_l[1], [p.l2, 0.0, 0.0], I_l[1]), identity)

    j3 = model.addJoint(j2, pin.JointModelPZ(), shift(p.a2, 0.0, 0.0), "d3")
    body3 = (
        _body(m_l[2], [0.0, 0.0, -p.l3], I_l[2])
        + _body(m_m[2], [0.0, 0.0, 0.0], I_m[2])
        + _body(m_m[3], [0.0, 0.0, 0.0], I_m[3])
    )
    model.appendBodyToJoint(j3, body3, identity)

    j4 = model.addJoint(j3, pin.JointModelRZ(), identity, "theta4")
    model.appendBodyToJoint(j4, _body(m_l[3], [0.0, 0.0, -p.l4], I_l[3]), identity)
    model.addFrame(pin.Frame(END_EFFECTOR_FRAME, j4, identity, pin.FrameType.OP_FRAME))

    model.armature = np.array([k * k * inertia for k, inertia in zip(p.k_r, I_m)])
    model.gravity = pin.Motion(np.array([0.0, 0.0, -p.g0]), np.zeros(3))
    return model


def rotor_coupling(params):
    """The constant gyroscopic part ``K`` (4, 4) of the rotors' kinetic energy, ``B = M_pinocchio + K``.

    Rotor i contributes ``I_mi k_ri omega_{i-1,z} qd_i``, with ``omega_{i-1,z}`` the sum of the rates of
    the revolute joints that turn its carrier: joint 1 for motor 2 (carried by link 1), joints 1 and 2
    for motors 3 and 4 (carried by link 2 / the vertical stage, which joint 3 translates without
    turning). Each such joint j adds ``I_mi k_ri`` to ``K[i, j]`` and ``K[j, i]``.
    """
    I_m, k_r = params.I_m, params.k_r
    K = np.zeros((4, 4))
    carriers = {1: (0,), 2: (0, 1), 3: (0, 1)}  # rotor (0-based joint) -> joints turning its carrier
    for i, joints in carriers.items():
        for j in joints:
            K[i, j] += I_m[i] * k_r[i]
            K[j, i] = K[i, j]
    return K
