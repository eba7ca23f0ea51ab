"""Kinematics against independent checks: finite differences, closed-form geometry, Eq. 17."""

import numpy as np
import pytest
from hypothesis import given, settings
from states import joint_positions, joint_rates, random_states

from scara import Scara, ScaraValueError, UnreachableError

# Central differences: truncation error ~ h^2 |f'''| / 6 ~ 1e-12 for h = 1e-6 and O(1) derivatives,
# round-off ~ eps |f| / h ~ 2e-10; 1e-8 bounds both with margin.
H = 1e-6
FD_TOL = 1e-8


def central_difference(f, q, h=H):
    """d f / d q by central differences, (..., 4) -> stack over the last axis."""
    cols = []
    for k in range(4):
        e = np.zeros(4)
        e[k] = h
        cols.append((f(q + e) - f(q - e)) / (2 * h))
    return np.stack(cols, axis=-1)


def test_fkine_matches_planar_geometry(robot):
    q = np.array([0.3, -1.1, 0.42, 0.7])
    a1, a2 = robot.params.a1, robot.params.a2
    T = robot.fkine(q)
    assert T[:3, 3] == pytest.approx(
        [a1 * np.cos(0.3) + a2 * np.cos(-0.8), a1 * np.sin(0.3) + a2 * np.sin(-0.8), 0.42], abs=1e-15
    )
    phi = 0.3 - 1.1 + 0.7
    assert T[:3, :3] == pytest.approx(
        np.array([[np.cos(phi), -np.sin(phi), 0], [np.sin(phi), np.cos(phi), 0], [0, 0, 1]]), abs=1e-15
    )
    assert T[3] == pytest.approx([0, 0, 0, 1])


@settings(max_examples=60, deadline=None)
@given(q=joint_positions)
def test_geometric_jacobian_against_finite_differences(q):
    robot = Scara()
    J = robot.jacobian(q)
    dp = central_difference(lambda x: robot.fkine(x)[:3, 3], q)
    assert np.abs(J[:3] - dp).max() < FD_TOL
    # angular part: omega = dphi/dt z0 for this robot; R(q) = Rot_z(phi)
    dR = central_difference(lambda x: robot.fkine(x)[:3, :3], q)
    R = robot.fkine(q)[:3, :3]
    for k in range(4):
        S = dR[..., k] @ R.T  # skew matrix of the k-th angular-velocity column
        omega = np.array([S[2, 1], S[0, 2], S[1, 0]])
        assert np.abs(J[3:, k] - omega).max() < FD_TOL


@settings(max_examples=60, deadline=None)
@given(q=joint_positions, qd=joint_rates)
def test_analytic_jacobian_and_its_derivative(q, qd):
    robot = Scara()
    JA = robot.analytic_jacobian(q)
    assert np.abs(JA - central_difference(robot.pose, q)).max() < FD_TOL
    JAd = robot.analytic_jacobian_dot(q, qd)
    fd = (robot.analytic_jacobian(q + H * qd) - robot.analytic_jacobian(q - H * qd)) / (2 * H)
    assert np.abs(JAd - fd).max() < FD_TOL * (1 + np.abs(qd).max())


def test_jacobian_is_report_eq17_symbolically():
    import sympy as sp

    from scara.symbolic import kinematics, report

    assert sp.simplify(kinematics.geometric_jacobian() - report.JACOBIAN_EQ17) == sp.zeros(6, 4)


def test_vectorised_equals_single(robot):
    q, qd, _ = random_states(7, seed=1)
    J = robot.jacobian(q)
    assert J.shape == (7, 6, 4)
    for i in range(7):
        assert np.array_equal(J[i], robot.jacobian(q[i]))
    assert robot.fkine(q.reshape(7, 1, 4)).shape == (7, 1, 4, 4)


@pytest.mark.parametrize("elbow", [1, -1])
def test_ikine_round_trip(robot, elbow):
    q, _, _ = random_states(500, seed=2)
    q[:, 1] = elbow * np.abs(q[:, 1])  # pick the branch of theta2 with the requested sign
    x = robot.pose(q)
    q_back = robot.ikine(x, elbow=elbow)
    assert np.abs(robot.pose(q_back) - x)[:, :3].max() < 1e-12
    wrap = lambda a: np.angle(np.exp(1j * a))  # noqa: E731
    assert np.abs(wrap(q_back - q)).max() < 1e-9  # joint angles agree modulo 2 pi
    assert np.abs(q_back[:, 2] - q[:, 2]).max() < 1e-15


def test_ikine_unreachable_names_the_point(robot):
    with pytest.raises(UnreachableError, match=r"\(1\.2, 0\.3, 0\.5, 0\.0\).*outside the workspace annulus \[0, 1\]"):
        robot.ikine([1.2, 0.3, 0.5, 0.0])
    with pytest.raises(UnreachableError) as info:
        robot.ikine([[0.5, 0.0, 0.5, 0.0], [0.0, 1.5, 0.1, 0.0]])
    assert info.value.point == (0.0, 1.5, 0.1, 0.0)
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize(
    "bad, field",
    [([0.1, 0.2, 0.3], "x must have shape"), ([np.nan, 0, 0, 0], "x must be finite"), ("abc", "x must be")],
)
def test_ikine_bad_input(robot, bad, field):
    with pytest.raises(ScaraValueError, match=field):
        robot.ikine(bad)
    with pytest.raises(ScaraValueError, match="elbow must be 1 or -1, got 0"):
        robot.ikine([0.5, 0.1, 0.2, 0.0], elbow=0)


def test_manipulability_measures(robot):
    q, _, _ = random_states(200, seed=3)
    a1, a2 = robot.params.a1, robot.params.a2
    for task in ("xy", "xyz", "xyzphi"):
        w = robot.manipulability(q, task)
        assert np.abs(w - a1 * a2 * np.abs(np.sin(q[:, 1]))).max() < 1e-12
        ratio = robot.singular_value_ratio(q, task)
        assert np.all((ratio >= 0) & (ratio <= 1))
    # stretched arm: singular
    assert robot.manipulability([0.2, 0.0, 0.3, 0.0]) < 1e-15
    assert robot.singular_value_ratio([0.2, 0.0, 0.3, 0.0], "xy") < 1e-15
    with pytest.raises(ScaraValueError, match="task must be one of"):
        robot.manipulability(q, task="xyzabc")
