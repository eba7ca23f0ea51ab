"""The potential-field experiments as numbers: slaloms reach the goal, a trap is detected, energy is
conserved without damping and dissipated with it, and bad input is refused."""

import re

import numpy as np
import pytest

from scara import Scara, ScaraValueError, UnreachableError
from scara.experiments.potentials import (
    CHASE_MARGIN,
    LOCAL_MINIMUM,
    SLALOMS,
    SPEED_TOLERANCE,
    Chase,
    LocalMinimumRule,
    energy_drift,
    field_message,
    make_field,
    obstacle_clearance,
    potential_field,
    potential_kinematic,
    scripted_chase,
)
from scara.params import ScaraParameters
from scara.potentials import GOAL_TOLERANCE, stationary_point


@pytest.fixture(scope="module")
def slaloms():
    return [potential_field(**c) for c in SLALOMS]


@pytest.mark.parametrize("i", range(3))
def test_slalom_reaches_the_goal_and_clears_the_obstacles(slaloms, i):
    r = slaloms[i]
    assert r.extras["outcome"] == "goal" and "goal reached" in r.status
    assert r.extras["goal_distance"][-1] < GOAL_TOLERANCE and r.extras["speed"][-1] < SPEED_TOLERANCE
    assert r.t[-1] < 15.0
    # always farther from each obstacle's centre than its spread
    spreads = np.array([o[2] for o in SLALOMS[i]["obstacles"]])
    assert np.all(obstacle_clearance(r) > spreads)
    # it was not a straight line: the path is longer than the straight segment by a margin
    length = np.sum(np.hypot(*np.diff(r.x[:, :2], axis=0).T))
    assert length > 1.15 * np.hypot(*np.subtract(SLALOMS[i]["goal"], SLALOMS[i]["start"]))


def test_slaloms_cross_the_arm_singularities(slaloms):
    """Each run passes within 3 mm of the base axis (folded arm) or within 1 mm of full reach (stretched)."""
    for r in slaloms:
        radius = np.hypot(r.x[:, 0], r.x[:, 1])
        assert radius.min() < 3e-3 or radius.max() > 1.0 - 1e-3
        assert np.abs(np.sin(r.q[:, 1])).min() < 0.05
    assert np.hypot(slaloms[0].x[:, 0], slaloms[0].x[:, 1]).min() < 1e-4  # the first goes through the base axis


def test_local_minimum_detected_and_is_a_true_minimum():
    r = potential_field(**LOCAL_MINIMUM, duration=30.0)
    assert r.extras["outcome"] == "local_minimum" and "local minimum" in r.status
    assert r.t[-1] < 15.0  # stopped, not run to the 30 s
    fld = make_field(LOCAL_MINIMUM["goal"], LOCAL_MINIMUM["obstacles"])
    p_stop = r.x[-1, :2]
    p, is_min = stationary_point(fld, p_stop)
    assert is_min  # a strict local minimum of U (positive-definite Hessian), not a saddle
    assert np.linalg.norm(p - p_stop) < 0.01
    assert np.linalg.norm(p - LOCAL_MINIMUM["goal"]) > 1.0
    assert fld.potential(p) > fld.potential(LOCAL_MINIMUM["goal"]) + 30.0  # far above the goal's well


def test_local_minimum_rule_validated():
    with pytest.raises(ScaraValueError, match="LocalMinimumRule.hold"):
        LocalMinimumRule(hold=0.0)
    with pytest.raises(ScaraValueError, match="local_minimum"):
        potential_field(local_minimum=0.5)


def test_stopping_does_not_change_the_motion(slaloms):
    """The chunked run equals one uninterrupted run of the same length (the same compiled steps)."""
    r = slaloms[0]
    whole = potential_field(**SLALOMS[0], stop=False, duration=r.t[-1])
    assert whole.status == "ok" and whole.extras["outcome"] == "timeout"
    assert len(whole.t) == len(r.t)
    np.testing.assert_allclose(whole.q, r.q, rtol=0, atol=1e-12)


def test_undamped_energy_is_conserved_to_fourth_order():
    """Without damping T + U is constant; RK4's drift falls 16 times per halved step."""
    r1 = potential_field(damping=0.0, stop=False, duration=10.0)
    r2 = potential_field(damping=0.0, stop=False, duration=10.0, substeps=2)
    d1, d2 = energy_drift(r1), energy_drift(r2)
    assert d1 < 1e-6  # measured 3.2e-11 at dt = 1 ms
    assert 10 < d1 / d2 < 24  # measured 16.0
    assert r1.extras["kinetic"].max() > 10.0  # it does swing: tens of joules change hands
    assert np.ptp(r1.extras["potential"]) > 10.0


def test_damping_dissipates_exactly_the_damper_power():
    """E(0) - E(t) = integral of D |pd|^2 dt (the damper's power), to the trapezoid rule's error."""
    D = 30.0
    r = potential_field(damping=D, stop=False, duration=6.0, dt=5e-4)
    E = r.extras["energy"]
    power = D * r.extras["speed"] ** 2
    dissipated = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * r.dt)])
    assert E[0] - E[-1] > 5.0
    assert np.abs(E[0] - E - dissipated).max() < 1e-4 * (E[0] - E[-1])
    assert np.all(np.diff(E) < 1e-9)


def test_felt_gravity_drops_the_quill_and_keeps_energy_with_m_g_z(robot):
    """With gravity felt, nothing holds joint 3: it falls with acceleration m g0 / B_33 (the rotor of motor 3
    adds inertia, not weight); T + U + m g z stays constant."""
    r = potential_field(damping=0.0, stop=False, duration=0.5, gravity="felt")
    drop = r.x[0, 2] - r.x[-1, 2]
    B33 = robot.inertia(r.q[0])[2, 2]
    a = robot.gravity(r.q[0])[2] / B33
    assert drop == pytest.approx(0.5 * a * 0.5**2, rel=0.02)  # the arm's rotation couples a little through B_31
    assert energy_drift(r) < 1e-6
    assert np.ptp(r.extras["gravity_energy"]) > 20.0


def test_compensated_gravity_keeps_the_height():
    r = potential_field(stop=False, duration=4.0)
    assert np.ptp(r.x[:, 2]) < 2e-3  # only the rotor coupling B_31 moves the quill


@pytest.mark.parametrize("kwargs, error, match", [
    ({"goal": (1.2, 0.3)}, UnreachableError, "unreachable"),
    ({"start": (0.0, 1.01)}, UnreachableError, "unreachable"),
    ({"obstacles": [(0.2, 0.1), (0.3, 0.1, 0.0)]}, ScaraValueError, r"obstacles\[1\].*spread.*0\.0"),
    ({"obstacles": [(0.2, 0.1, -0.1)]}, ScaraValueError, r"obstacles\[0\].*spread"),
    ({"obstacles": [(0.2, 0.1, 0.1, 0.0)]}, ScaraValueError, r"obstacles\[0\].*height"),
    ({"goal_spread": 0.0}, ScaraValueError, "goal_spread"),
    ({"goal_height": -3.0}, ScaraValueError, "goal_height"),
    ({"obstacles": [(-0.5, 0.52)]}, ScaraValueError, r"obstacles\[0\].*sits on the goal"),
    ({"obstacles": [(0.2,)]}, ScaraValueError, r"obstacles\[0\]"),
    ({"damping": -1.0}, ScaraValueError, "damping"),
    ({"gravity": "off"}, ScaraValueError, "gravity"),
    ({"tolerance": 0.0}, ScaraValueError, "tolerance"),
    ({"duration": -1.0}, ScaraValueError, "duration"),
    ({"q0": [0.0, 1.0]}, ScaraValueError, "q0"),
])
def test_bad_input_refused(kwargs, error, match):
    with pytest.raises(error, match=match):
        potential_field(**kwargs)


def test_result_layout(slaloms):
    r = slaloms[1]
    n = len(r.t)
    assert r.q.shape == r.x.shape == r.x_d.shape == (n, 4) and r.h.shape == (n, 6)
    np.testing.assert_allclose(r.x_d[:, :2], np.broadcast_to(SLALOMS[1]["goal"], (n, 2)))
    np.testing.assert_allclose(r.extras["goal_distance"], np.hypot(r.e[:, 0], r.e[:, 1]), atol=1e-12)
    assert r.extras["obstacle_distance"].shape == (n, 2)
    # the wrench the plant felt is the field's force at the measured state
    fld = make_field(SLALOMS[1]["goal"], SLALOMS[1]["obstacles"])
    pd = np.einsum("nij,nj->ni", Scara().jacobian(r.q)[:, :2], r.qd)
    np.testing.assert_allclose(r.h[:, :2], fld.force(r.x[:, :2], pd, r.extras["damping"]), atol=1e-9)


@pytest.mark.parametrize("model", ["kinematic", "dynamic"])
def test_chase_follows_a_moved_goal(model):
    """Damped, the chaser settles on the new goal; undamped, its energy keeps it inside the level of its start:
    it never gets farther from the goal than where it started (1 % slack for the kinematic Euler steps)."""
    d0 = np.hypot(0.3, 0.3)
    damped = Chase((0.5, 0.3), start=(0.5, 0.3), model=model, damping=40.0)
    x = np.concatenate([damped.step((0.2, 0.6), 0.1) for _ in range(80)])
    d = np.hypot(x[:, 0] - 0.2, x[:, 1] - 0.6)
    assert d[0] == pytest.approx(d0, abs=1e-3) and d[-1] < GOAL_TOLERANCE and damped.t == pytest.approx(8.0)
    free = Chase((0.5, 0.3), start=(0.5, 0.3), model=model)
    x = np.concatenate([free.step((0.2, 0.6), 0.1) for _ in range(80)])
    d = np.hypot(x[:, 0] - 0.2, x[:, 1] - 0.6)
    assert d.max() < 1.01 * d0 and d.min() < 0.1  # it swings through the goal's neighbourhood


def test_chase_dls_switch_near_the_workspace_boundary():
    """A goal dragged beyond reach is projected inside; the point mass runs into the stretched arm. The plain
    inverse then blows up (the piece stops, a message says so); the DLS switch keeps the joint speeds bounded."""
    runs = {}
    for dls in (False, True):
        c = Chase((0.5, 0.3), start=(0.5, 0.3), dls=dls)
        peak, messages = 0.0, []
        for _ in range(150):
            c.step((1.3, 0.8), 0.033)
            peak = max(peak, np.abs(c.qd).max())
            messages += [c.message] if c.message else []
        assert np.hypot(*c.goal) == pytest.approx(0.999)
        runs[dls] = peak, messages
    assert runs[False][1] and "diverged" in runs[False][1][0]
    assert not runs[True][1]
    assert runs[True][0] < 40.0 < runs[False][0]  # rad/s; measured 22 against 394


@pytest.mark.parametrize("model", ["kinematic", "dynamic"])
def test_chase_keeps_a_goal_in_the_inner_hole_out_of_it(model):
    """Links 0.6 and 0.4 m leave a hole of radius 0.2 m round the base axis. A goal dragged into it goes
    radially out to r_min + margin (on the axis itself: along the last goal) and stays put while the robot
    moves. The damped point mass settles on it. The damped robot gets there too, but keeps swinging slowly
    through the folded arm: there the Jacobian loses the radial direction, so a joint motion that barely
    moves the end-effector is barely damped by the Cartesian ``D``."""
    robot = Scara(ScaraParameters(a1=0.6, a2=0.4))
    r_min, r_max = robot.reach
    assert r_min == pytest.approx(0.2) and r_max == pytest.approx(1.0)
    c = Chase((0.4, -0.3), start=(0.5, 0.3), model=model, damping=40.0, robot=robot)
    assert c.goal == (0.4, -0.3)  # inside the annulus: as given
    x = np.concatenate([c.step((0.05, 0.05), 0.1) for _ in range(80)])
    np.testing.assert_allclose(c.goal, (r_min + CHASE_MARGIN) * np.array([1.0, 1.0]) / np.sqrt(2.0), rtol=1e-12)
    before = c.goal
    x = np.concatenate([x] + [c.step((0.0, 0.0), 0.1) for _ in range(20)])
    np.testing.assert_allclose(c.goal, before, rtol=1e-12)
    d = np.hypot(x[:, 0] - c.goal[0], x[:, 1] - c.goal[1])
    assert d[0] > 0.35 and d.min() < GOAL_TOLERANCE  # from 0.39 m away
    if model == "kinematic":
        assert d[-300:].max() < GOAL_TOLERANCE  # settled over the last 0.3 s
    assert np.hypot(x[:, 0], x[:, 1]).min() > r_min - 1e-6  # the arm cannot enter the hole either
    c.step((1.3, 0.8), 0.01)
    assert np.hypot(*c.goal) == pytest.approx(r_max - CHASE_MARGIN, rel=1e-12)


def test_chase_keeps_the_book_robots_goal_off_the_base_axis():
    """The book's robot (a1 = a2) reaches the axis, a singular point; a goal within the margin of it goes out
    to the margin, on the axis itself along the end-effector's direction at the start."""
    c = Chase((0.0, 0.0), start=(0.6, 0.8))
    np.testing.assert_allclose(c.goal, (CHASE_MARGIN * 0.6, CHASE_MARGIN * 0.8), rtol=1e-9)
    c.step((-4e-4, 0.0), 0.01)
    np.testing.assert_allclose(c.goal, (-CHASE_MARGIN, 0.0), rtol=1e-12)
    c.step((0.3, 0.6), 0.01)
    assert c.goal == (0.3, 0.6)
    for bad in [(np.nan, 0.0), (0.1, 0.2, 0.3), "goal"]:
        with pytest.raises(ScaraValueError, match="goal"):
            c.step(bad, 0.01)


def test_chase_bad_model():
    with pytest.raises(ScaraValueError, match="model"):
        Chase(model="spring")


def test_the_field_leaves_the_yaw_alone(slaloms):
    """No moment and no torque on the wrist in the dynamic model; zero yaw rate commanded in the kinematic one."""
    r = slaloms[0]
    J = Scara().jacobian(r.q)
    torques = np.einsum("nji,nj->ni", J, r.h)
    assert np.abs(torques[:, 3]).max() < 1e-12 < np.abs(torques[:, :2]).max()
    k = potential_kinematic(**SLALOMS[0], method="inverse", duration=20.0)
    assert np.ptp(k.x[:, 3]) < 1e-10 and k.goal_distance[-1] < GOAL_TOLERANCE


def test_a_flat_field_is_not_called_a_local_minimum():
    """A goal of 0.3 m spread 1.6 m away pulls with e^-14 of its peak: the robot stalls where it starts,
    and Newton's method finds no minimum there."""
    r = potential_field(**SLALOMS[0], goal_spread=0.3, duration=20.0)
    assert r.extras["outcome"] == "flat" and "flat field" in r.status
    assert r.t[-1] < 1.0 and r.extras["goal_distance"][-1] > 1.5


@pytest.mark.parametrize("dt", [4e-3, 3e-3])
def test_a_step_that_does_not_divide_the_chunk_still_runs_evenly(dt):
    """The run goes in chunks of 0.25 s: a dt that does not divide it gives chunks of whole steps, evenly
    spaced samples, and round(duration / dt) steps in all."""
    r = potential_field(dt=dt, duration=2.0, stop=False)
    assert r.status == "ok" and len(r.t) == round(2.0 / dt) + 1
    np.testing.assert_allclose(np.diff(r.t), dt, rtol=1e-9)


_MESSAGE = re.compile(r"goal (not )?reached: (\d+\.\d+) m (?:from it|away) at t = (\d+\.\d+) s "
                      r"\(tolerance ([\d.]+) m\)")


def _message_numbers(text):
    m = _MESSAGE.match(text)
    assert m, f"unexpected message {text!r}"
    return m[1] is None, float(m[2]), float(m[3]), float(m[4])


def test_field_message_says_the_goal_was_reached_with_distance_and_time(slaloms):
    r = slaloms[0]
    reached, d, t, tol = _message_numbers(field_message(r))
    assert reached and tol == GOAL_TOLERANCE
    # the numbers are the run's last sample's, to the message's rounding (1 mm, 10 ms)
    assert d == pytest.approx(r.extras["goal_distance"][-1], abs=5e-4) and d < GOAL_TOLERANCE
    assert t == pytest.approx(r.t[-1], abs=5e-3)


def test_field_message_says_an_undamped_run_did_not_reach_the_goal():
    r = potential_field(damping=0.0)  # no damping: the robot swings through the goal until the 20 s run out
    assert r.status == "ok" and r.extras["outcome"] == "timeout"
    text = field_message(r)
    reached, d, t, tol = _message_numbers(text)
    assert not reached and text.endswith("time ran out")
    assert d == pytest.approx(r.extras["goal_distance"][-1], abs=5e-4) and d > GOAL_TOLERANCE
    assert t == pytest.approx(20.0, abs=5e-3)
    # the tolerance decides: one wider than the distance left counts the same run as at the goal
    assert _message_numbers(field_message(r, tolerance=d + 0.01))[0]


def test_field_message_says_why_a_trapped_run_stopped():
    r = potential_field(**LOCAL_MINIMUM, duration=30.0)
    text = field_message(r)
    assert text.startswith("goal not reached") and "local minimum" in text


@pytest.mark.parametrize("tolerance", [0.0, -0.01, True, "0.01", float("nan")])
def test_field_message_refuses_a_bad_tolerance(slaloms, tolerance):
    with pytest.raises(ScaraValueError, match="tolerance"):
        field_message(slaloms[0], tolerance=tolerance)


def test_scripted_chase_moves_the_goal_around_its_circle_and_the_robot_lags_as_a_damped_mass_would():
    from scara.experiments.potentials import CHASE_CIRCLE, CHASE_MASS
    from scara.potentials import Goal

    centre, R, T = np.array(CHASE_CIRCLE["centre"]), CHASE_CIRCLE["radius"], CHASE_CIRCLE["period"]
    piece, D = 0.04, 20.0
    r = scripted_chase(piece=piece, damping=D)
    assert r["t"] == pytest.approx(piece * np.arange(1, 251))
    assert np.hypot(*(r["goal"] - centre).T) == pytest.approx(R, abs=1e-12)  # on the stated circle...
    angle = np.unwrap(np.arctan2(*(r["goal"] - centre).T[::-1]))
    assert np.diff(angle) == pytest.approx(2 * np.pi * piece / T)  # ...counter-clockwise at a steady speed
    assert not any(r["message"])
    # once the start's transient is over (half a lap), the point mass m runs behind the goal by the lag where
    # the goal's spring (k = height / spread^2 near its centre) pushes it along against the damping (D v) and
    # round the circle (m v^2 / R); holding the goal over each piece takes back v piece / 2 on average
    goal = Goal()
    v, k = 2 * np.pi * R / T, goal.height / goal.spread**2
    lag = np.hypot(D * v, CHASE_MASS * v**2 / R) / k - v * piece / 2
    steady = r["distance"][r["t"] >= T / 2]
    # 10 %: the estimate is linear (the well's stiffness at 3 cm is 0.1 % lower) and ignores the ripple of the
    # held goal, v piece = 6 mm over each piece, about a quarter of the lag
    assert steady.mean() == pytest.approx(lag, rel=0.1)
    assert steady.max() < 1.5 * lag


def test_scripted_chase_refuses_a_circle_outside_the_workspace():
    with pytest.raises(ScaraValueError, match="annulus"):
        scripted_chase(centre=(0.6, 0.6), radius=0.3)
    with pytest.raises(ScaraValueError, match="radius"):
        scripted_chase(radius=0.0)
