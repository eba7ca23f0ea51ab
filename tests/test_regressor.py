"""The Slotine--Li regressor: identity at random states, base parameters, numerical rank."""

import numpy as np
from hypothesis import given, settings
from states import joint_positions, joint_rates, parameter_sets, random_states

from scara import Scara, _generated


@settings(max_examples=60, deadline=None)
@given(params=parameter_sets(), q=joint_positions, qd=joint_rates, qd_r=joint_rates, qdd_r=joint_rates)
def test_regressor_identity(params, q, qd, qd_r, qdd_r):
    """Y pi = B qdd_r + C(q, qd) qd_r + g, computed from B, C, g directly."""
    robot = Scara(params)
    lhs = robot.regressor(q, qd, qd_r, qdd_r) @ robot.dynamic_parameters()
    rhs = robot.inertia(q) @ qdd_r + robot.coriolis(q, qd) @ qd_r + robot.gravity(q)
    scale = np.abs(robot.inertia(q)).max() * (1 + np.abs(qdd_r).max() + np.abs(qd).max() * np.abs(qd_r).max())
    assert np.abs(lhs - rhs).max() < 1e-12 * (scale + np.abs(robot.gravity(q)).max())
    lhs_b = robot.regressor_base(q, qd, qd_r, qdd_r) @ robot.base_parameters()
    assert np.abs(lhs_b - rhs).max() < 1e-12 * (scale + np.abs(robot.gravity(q)).max())


def test_regressor_does_not_depend_on_masses():
    """Y holds only geometry, gear ratios and g0: changing masses changes pi, not Y."""
    a, b = Scara(), Scara(Scara().params.replace(m_l=(1.0, 2.0, 3.0, 4.0), I_m=(1e-5, 2e-5, 3e-5, 4e-5)))
    q, qd, qdd = random_states(20, seed=20)
    assert np.array_equal(a.regressor(q, qd, qd, qdd), b.regressor(q, qd, qd, qdd))


def test_numerical_rank_is_eight(robot):
    """Stacked regressor over random states has rank 8 of 20 (the base parameters)."""
    q, qd, qdd = random_states(200, seed=21)
    _, qd_r, _ = random_states(200, seed=22)
    W = robot.regressor(q, qd, qd_r, qdd).reshape(-1, 20)
    s = np.linalg.svd(W, compute_uv=False)
    # 800 x 20 matrix of O(1..1e5) entries: exact zero singular values come out near eps * s_max * 800
    tol = s[0] * 800 * np.finfo(float).eps
    assert int((s > tol).sum()) == 8
    assert s[7] > 1e6 * tol  # a wide gap, not a borderline decision
    Wb = robot.regressor_base(q, qd, qd_r, qdd).reshape(-1, 8)
    assert np.linalg.matrix_rank(Wb) == 8


def test_unidentifiable_columns_are_zero(robot):
    q, qd, qdd = random_states(50, seed=23)
    Y = robot.regressor(q, qd, qd, qdd)
    names = _generated.PI_NAMES
    zero = [names[j] for j in range(20) if np.all(Y[..., j] == 0)]
    assert zero == ["m_l1", "m_l1*l1", "m_l3*l3", "m_l4*l4", "m_m1"]


def test_base_parameters_group_the_report_parameters(robot):
    p = robot.params
    beta = robot.base_parameters()
    expected = [
        p.I_l[0] + p.m_l[0] * p.l1**2 + p.k_r[0] ** 2 * p.I_m[0] + p.a1**2 * (p.m_l[1] + p.m_m[1]),
        p.I_l[1] + p.m_l[1] * p.l2**2 + p.I_l[2],
        p.m_l[1] * p.l2,
        p.m_l[2] + p.m_l[3] + p.m_m[2] + p.m_m[3],
        p.I_l[3],
        p.I_m[1],
        p.I_m[2],
        p.I_m[3],
    ]
    assert np.allclose(beta, expected, rtol=1e-15, atol=0)
