"""Cross-check of the generated dynamic model against pinocchio, an independent rigid-body library.

The same robot is built as a ``pinocchio.Model`` (``benchmarks/_pin_scara.py``, shared with the
benchmark). Pinocchio models each rotor's spin through ``model.armature = k_r^2 I_m`` (``crba``, ``rnea``
and ``aba`` all use it; checked below) but not the gyroscopic coupling of a rotor with the body carrying
it: rotor i's kinetic energy is ``I_mi (omega_{i-1,z} + k_ri qd_i)^2 / 2``, and its cross term
``I_mi k_ri omega_{i-1,z} qd_i`` adds ``I_mi k_ri`` to ``B[i, j]`` and ``B[j, i]`` for every revolute
joint j < i that turns body i-1. For this robot: ``B[1, 0] += I_m2 k_r2`` (motor 2 on link 1, turned by
joint 1), ``B[2, 0], B[2, 1] += I_m3 k_r3`` and ``B[3, 0], B[3, 1] += I_m4 k_r4`` (motors 3 and 4 on the
stage, turned by joints 1 and 2). That matrix ``K`` is constant, so it adds nothing to ``C``:

* ``B(q) = M_pin(q) + K``;
* ``C(q, qd) qd + g(q) = rnea(q, qd, 0)``;
* ``qdd = (M_pin + K)^-1 (tau - nle)``; with every ``I_m = 0`` (no armature, no ``K``) simply ``aba``.

Tolerance: both sides evaluate exact closed-form (ours) or exact recursive (pinocchio) models in double
precision, so they differ only by rounding, ~1e-15 relative; 1e-10 relative leaves room for the
conditioning of ``B`` (the rotor terms ``k_r^2 I_m`` make it ~1e3) and still catches any modelling
error, which would show at the 1e-3 level or above.
"""

import pathlib
import sys

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

from states import random_states  # noqa: E402

from scara import Scara, ScaraParameters, compiled  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "benchmarks"))
try:
    from _pin_scara import END_EFFECTOR_FRAME, build_pinocchio_model, rotor_coupling  # noqa: E402
finally:
    sys.path.pop(0)

RTOL = 1e-10
N_STATES = 50


def _random_parameters(rng):
    """A random, physically valid parameter set (one gear ratio negative: a reversed rotor)."""
    u = rng.uniform
    k_r = tuple(u(5.0, 150.0, 4) * np.array([1.0, -1.0, 1.0, 1.0]))
    return ScaraParameters(
        a1=u(0.2, 0.8), a2=u(0.2, 0.8), l1=u(0.05, 0.5), l2=u(0.05, 0.5), l3=u(0.0, 0.3), l4=u(0.0, 0.2),
        g0=u(1.0, 12.0), m_l=tuple(u(0.5, 20.0, 4)), I_l=tuple(u(1e-3, 0.5, 4)),
        m_m=tuple(u(0.2, 6.0, 4)), I_m=tuple(u(1e-6, 5e-4, 4)), k_r=k_r,
    )


PARAMETER_SETS = {
    "default": ScaraParameters(),
    "random": _random_parameters(np.random.default_rng(20261212)),
}


def _states(seed, n=N_STATES):
    """``n`` random ``(q, qd, tau)``: angles in [-pi, pi], d3 in [0.1, 0.8] m, rates in [-2, 2], tau in [-50, 50]."""
    q, qd, _ = random_states(n, seed)
    tau = np.random.default_rng(seed + 1000).uniform(-50.0, 50.0, (n, 4))
    return q, qd, tau


def _crba(model, data, q):
    """Pinocchio's joint-space inertia (with armature), symmetrised from the upper triangle it fills."""
    M = pin.crba(model, data, q)
    return np.triu(M) + np.triu(M, 1).T


@pytest.fixture(params=sorted(PARAMETER_SETS), ids=str)
def case(request):
    params = PARAMETER_SETS[request.param]
    model = build_pinocchio_model(params)
    return Scara(params), model, model.createData(), rotor_coupling(params)


def test_pinocchio_conventions():
    """What the builder relies on: ``Inertia(m, c, I)`` takes ``I`` about the COM, ``PZ`` moves along +z."""
    body = pin.Inertia(2.0, np.array([1.0, 0.0, 0.0]), np.diag([0.1, 0.2, 0.5]))
    # rotational inertia about the frame origin = I_com + m (|c|^2 1 - c c^T)
    assert np.allclose(body.matrix()[3:, 3:], np.diag([0.1, 2.2, 2.5]), rtol=0, atol=1e-15)
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelPZ(), pin.SE3.Identity(), "z")
    model.appendBodyToJoint(joint, pin.Inertia.Identity(), pin.SE3.Identity())
    data = model.createData()
    pin.forwardKinematics(model, data, np.array([0.3]))
    assert np.allclose(data.oMi[joint].translation, [0.0, 0.0, 0.3], rtol=0, atol=1e-15)


def test_rotor_coupling_matches_the_stated_entries():
    p = ScaraParameters()
    K = rotor_coupling(p)
    expected = np.zeros((4, 4))
    expected[1, 0] = p.I_m[1] * p.k_r[1]
    expected[2, 0] = expected[2, 1] = p.I_m[2] * p.k_r[2]
    expected[3, 0] = expected[3, 1] = p.I_m[3] * p.k_r[3]
    assert np.array_equal(K, expected + expected.T)


def test_inertia_matches_crba_plus_rotor_coupling(case):
    robot, model, data, K = case
    q, _, _ = _states(1)
    B = robot.inertia(q)
    for k in range(len(q)):
        expected = _crba(model, data, q[k]) + K
        assert np.linalg.norm(B[k] - expected) <= RTOL * np.linalg.norm(expected), k


def test_geometric_jacobian_matches_pinocchio(case):
    robot, model, data, _ = case
    frame = model.getFrameId(END_EFFECTOR_FRAME)
    q, _, _ = _states(2)
    J = robot.jacobian(q)
    for k in range(len(q)):
        expected = pin.computeFrameJacobian(model, data, q[k], frame, pin.LOCAL_WORLD_ALIGNED)
        assert np.linalg.norm(J[k] - expected) <= RTOL * np.linalg.norm(expected), k


def test_coriolis_and_gravity_match_rnea(case):
    robot, model, data, _ = case
    q, qd, _ = _states(3)
    ours = (robot.coriolis(q, qd) @ qd[..., None])[..., 0] + robot.gravity(q)
    for k in range(len(q)):
        expected = pin.rnea(model, data, q[k], qd[k], np.zeros(4))
        assert np.linalg.norm(ours[k] - expected) <= RTOL * np.linalg.norm(expected), k
        g = pin.computeGeneralizedGravity(model, data, q[k])
        assert np.linalg.norm(robot.gravity(q[k]) - g) <= RTOL * np.linalg.norm(g), k


def test_compiled_forward_dynamics_matches_pinocchio(case):
    robot, model, data, K = case
    q, qd, tau = _states(4)
    P = robot.P
    for k in range(len(q)):
        M = _crba(model, data, q[k]) + K
        nle = pin.nonLinearEffects(model, data, q[k], qd[k])
        expected = np.linalg.solve(M, tau[k] - nle)
        qdd = compiled.forward_dynamics(q[k], qd[k], tau[k], P)
        assert np.linalg.norm(qdd - expected) <= RTOL * np.linalg.norm(expected), k


@pytest.mark.parametrize("name", sorted(PARAMETER_SETS))
def test_compiled_forward_dynamics_equals_aba_without_rotors(name):
    params = PARAMETER_SETS[name].replace(I_m=(0.0, 0.0, 0.0, 0.0))
    model = build_pinocchio_model(params)
    data = model.createData()
    assert not np.any(rotor_coupling(params)) and not np.any(model.armature)
    q, qd, tau = _states(5)
    P = params.as_array()
    for k in range(len(q)):
        expected = pin.aba(model, data, q[k], qd[k], tau[k])
        qdd = compiled.forward_dynamics(q[k], qd[k], tau[k], P)
        assert np.linalg.norm(qdd - expected) <= RTOL * np.linalg.norm(expected), k


def test_pinocchio_uses_armature_in_rnea_and_aba(case):
    """``rnea`` and ``aba`` agree with ``crba`` (which holds the armature on its diagonal) and ``nle``."""
    _, model, data, _ = case
    assert np.any(model.armature)
    q, qd, tau = _states(6, n=10)
    for k in range(len(q)):
        M = _crba(model, data, q[k])
        nle = pin.nonLinearEffects(model, data, q[k], qd[k])
        qdd = pin.aba(model, data, q[k], qd[k], tau[k])
        assert np.linalg.norm(M @ qdd + nle - tau[k]) <= RTOL * np.linalg.norm(tau[k]), k
        assert np.linalg.norm(pin.rnea(model, data, q[k], qd[k], qdd) - tau[k]) <= RTOL * np.linalg.norm(tau[k]), k
