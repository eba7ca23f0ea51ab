"""Gaussian potentials: gradients and Hessians against finite differences, compiled kernels, bad input,
the environment adapter, the gravity-compensation law and the kinematic planner near a singularity."""

import numpy as np
import pytest

from scara import ScaraValueError, SingularJacobianError, UnreachableError
from scara.control import gravity_compensation
from scara.potentials import (
    GOAL_TOLERANCE,
    Field,
    Goal,
    Obstacle,
    check_reachable,
    field_gradient,
    field_potential,
    run_kinematic,
    stationary_point,
)
from scara.sim.fields import environment_params, potential_environment

FIELD = Field(Goal((-0.5, 0.55)), (Obstacle((0.45, 0.05), 0.15, 15.0), Obstacle((0.05, 0.4), 0.12, 15.0)))


@pytest.fixture(scope="module")
def points():
    return np.random.default_rng(7).uniform(-1.0, 1.0, size=(200, 2))


def test_gradient_matches_central_differences(points):
    h = 1e-6
    fd = np.stack([(FIELD.potential(points + h * e) - FIELD.potential(points - h * e)) / (2 * h) for e in np.eye(2)],
                  axis=-1)
    # central differences: truncation ~ h^2 |U'''| (< 1e-8 N here) plus round-off ~ 1e-16 |U| / h (< 1e-8 N)
    assert np.abs(FIELD.gradient(points) - fd).max() < 1e-7
    assert np.abs(FIELD.gradient(points)).max() > 1.0  # the points do feel the field


def test_hessian_matches_differences_of_the_gradient(points):
    h = 1e-6
    fd = np.stack([(FIELD.gradient(points + h * e) - FIELD.gradient(points - h * e)) / (2 * h) for e in np.eye(2)],
                  axis=-1)
    H = FIELD.hessian(points)
    assert np.abs(H - fd).max() < 1e-5
    assert np.abs(H - np.swapaxes(H, -1, -2)).max() < 1e-12


def test_compiled_kernels_equal_the_numpy_field(points):
    F = np.array(FIELD.as_array())
    u = np.array([field_potential(x, y, F) for x, y in points])
    g = np.array([field_gradient(x, y, F) for x, y in points])
    np.testing.assert_allclose(u, FIELD.potential(points), rtol=0, atol=1e-12)
    np.testing.assert_allclose(g, FIELD.gradient(points), rtol=0, atol=1e-12)


def test_goal_is_the_minimum_of_its_well():
    goal = Goal((0.3, -0.2), spread=0.4, height=10.0)
    f = Field(goal)
    assert f.potential(goal.position) == pytest.approx(-10.0)
    np.testing.assert_allclose(f.hessian(goal.position), np.eye(2) * 10.0 / 0.4**2)  # spring height / spread^2
    r = np.linspace(0.0, 1.0, 101)
    pull = np.linalg.norm(f.gradient(np.stack([0.3 + r, np.full_like(r, -0.2)], -1)), axis=1)
    assert pull.max() == pytest.approx(goal.peak_force, rel=1e-3)
    assert r[np.argmax(pull)] == pytest.approx(0.4, abs=0.01)
    p, ok = stationary_point(f, [0.35, -0.1])
    assert ok and np.linalg.norm(p - goal.position) < 1e-12


def test_force_is_minus_gradient_minus_damping():
    p, pd = np.array([0.2, 0.1]), np.array([0.3, -0.4])
    np.testing.assert_allclose(FIELD.force(p, pd, 5.0), -FIELD.gradient(p) - 5.0 * pd)


@pytest.mark.parametrize("kind", [Goal, Obstacle])
@pytest.mark.parametrize("field_name, value", [("spread", 0.0), ("spread", -0.1), ("height", 0.0), ("height", -2.0),
                                                ("spread", float("nan"))])
def test_non_positive_spread_or_height_refused(kind, field_name, value):
    with pytest.raises(ScaraValueError, match=rf"{kind.__name__}\.{field_name}.*{value!r}"):
        kind((0.0, 0.5), **{field_name: value})


def test_bad_positions_refused():
    with pytest.raises(ScaraValueError, match="Goal.position"):
        Goal((0.1, 0.2, 0.3))
    with pytest.raises(ScaraValueError, match="Obstacle.position"):
        Obstacle(("a", 1.0))
    with pytest.raises(ScaraValueError, match=r"obstacles\[1\]"):
        Field(Goal((0.5, 0.5)), (Obstacle((0.0, 0.0)), (0.1, 0.1)))


def test_obstacle_on_the_goal_refused():
    goal = Goal((0.5, 0.5))
    with pytest.raises(ScaraValueError, match=r"obstacles\[1\].*sits on the goal.*no longer a minimum"):
        Field(goal, (Obstacle((-0.5, -0.5)), Obstacle((0.52, 0.5))))
    with pytest.raises(ScaraValueError, match=r"obstacles\[0\].*minimum moves"):
        Field(goal, (Obstacle((0.5, 0.2), spread=0.15, height=15.0),))
    far = Field(goal, (Obstacle((0.5, -0.1), spread=0.1, height=15.0),))  # 6 spreads away: accepted
    p, ok = stationary_point(far, goal.position)
    assert ok and np.linalg.norm(p - goal.position) < GOAL_TOLERANCE / 2


def test_goal_outside_the_workspace_refused():
    with pytest.raises(UnreachableError, match="unreachable"):
        check_reachable((0.9, 0.6), (0.0, 1.0))
    check_reachable((0.6, 0.8), (0.0, 1.0))  # on the boundary: reachable


def test_environment_adapter_pushes_with_minus_gradient_and_damps():
    D = 7.0
    params = environment_params(FIELD, D)
    x = np.array([0.1, -0.2, 0.5, 0.3])
    xd = np.array([0.4, 0.2, -0.1, 2.0])
    h = np.full(6, np.nan)
    potential_environment(0.0, np.zeros(4), np.zeros(4), x, xd, params, h)
    np.testing.assert_allclose(h[:2], -FIELD.gradient(x[:2]) - D * xd[:2], atol=1e-12)
    assert np.all(h[2:] == 0.0)
    with pytest.raises(ScaraValueError, match="damping"):
        environment_params(FIELD, -1.0)


def test_gravity_compensation_law_returns_g(robot):
    c = gravity_compensation.controller()
    q = np.array([0.3, -1.0, 0.4, 2.0])
    tau = np.zeros(4)
    c.law(0.0, 1e-3, q, np.ones(4), np.zeros(24), np.zeros(6), c.gains, c.model, c.state0, np.zeros(0), tau)
    np.testing.assert_allclose(tau, robot.gravity(q), atol=1e-12)


def _through_origin(robot, offset, method):
    """Gradient flow from (0.6, 0) to a goal at (-0.6, 2 offset): it passes about ``offset`` from the base axis."""
    f = Field(Goal((-0.6, 2 * offset)))
    return run_kinematic(f, robot.ikine([0.6, 0.0, 0.5, 0.0]), robot.P, method=method, duration=10.0)


def test_plain_inverse_joint_speed_grows_as_one_over_the_distance_to_the_singularity(robot):
    """Crossing near the folded arm (theta2 = pi, end-effector on the base axis), theta1 must turn by
    about pi while the end-effector moves a few times the pass distance: |qd1| ~ v / r_min."""
    peaks = []
    for offset in (0.05, 0.01, 0.001):
        r = _through_origin(robot, offset, "inverse")
        assert r.status == "ok" and r.goal_distance[-1] < GOAL_TOLERANCE
        r_min = np.hypot(r.x[:, 0], r.x[:, 1]).min()
        v = np.hypot(*np.gradient(r.x[:, :2], r.dt, axis=0).T)
        k = np.argmin(np.hypot(r.x[:, 0], r.x[:, 1]))
        peaks.append(np.abs(r.qd[:, 0]).max())
        assert peaks[-1] == pytest.approx(v[k] / r_min, rel=0.1)
    assert peaks[2] > 50 * peaks[0]


def test_dls_bounds_the_joint_speed_near_the_singularity(robot):
    for offset in (0.05, 0.01, 0.001):
        inv = _through_origin(robot, offset, "inverse")
        dls = _through_origin(robot, offset, "dls")
        assert dls.status == "ok" and dls.goal_distance[-1] < GOAL_TOLERANCE
        assert np.abs(dls.qd[:, 0]).max() < 3.0  # rad/s, while the plain inverse reaches 8, 42, 790 rad/s
        assert np.abs(dls.qd[:, 0]).max() < np.abs(inv.qd[:, 0]).max()


def test_plain_inverse_stops_at_an_exact_singularity(robot):
    """Started folded (theta2 = pi, end-effector on the base axis) the inverse has nothing to invert; DLS moves off."""
    f = Field(Goal((-0.6, 0.1)))
    q0 = [0.0, np.pi, 0.5, 0.0]
    with pytest.raises(SingularJacobianError, match=r"singular at t = 0\.0000 s.*method='dls'") as info:
        run_kinematic(f, q0, robot.P, method="inverse", duration=1.0)
    assert info.value.time == 0.0 and len(info.value.result) == 0  # nothing before the first sample
    assert info.value.result.status.startswith("singular at t = 0.0000 s")
    d = run_kinematic(f, q0, robot.P, method="dls", duration=10.0)
    assert d.status == "ok" and d.goal_distance[-1] < GOAL_TOLERANCE


def test_kinematic_bad_input(robot):
    q0 = robot.ikine([0.6, 0.0, 0.5, 0.0])
    for kw, name in (({"method": "pinv"}, "method"), ({"order": 3}, "order"), ({"gain": 0.0}, "gain"),
                     ({"dls_damping": -1.0}, "dls_damping"), ({"damping": -1.0}, "damping")):
        with pytest.raises(ScaraValueError, match=name):
            run_kinematic(FIELD, q0, robot.P, **kw)
