"""Every experiment on a second, clearly different SCARA: the result is of that robot, and the controller still works.

:data:`SECOND` has other link lengths (0.6 m and 0.45 m against 0.5 m and 0.5 m: its reach, 0.15 m to
1.05 m, still holds the report's path, 0.2 m to 0.95 m from the axis), other centres of mass and other
masses and inertias. Each test checks that

* the run is of that robot: its poses are ``SECOND``'s forward kinematics of its joints (to 1e-9), and
  its joints differ from the book's robot's run along the same task path;
* the controller still does its job there. Where the closed loop does not depend on the robot (CLIK's
  task error, task-space control with the exact model: impedance, force, parallel), the second robot's
  task errors and forces match the book robot's to the sampling's small differences; elsewhere they stay
  within a bound from the gains (the robust sweep's ``xi_bound``) or within 1.5 times the book robot's
  figure with the same gains (the model's errors scale with the masses, which differ by less than that).

Runs are 1-2 s to keep the file fast.
"""

import numpy as np
import pytest

from scara import Scara, ScaraParameters, experiments
from scara.clik import transpose_gain_eigenvalue
from scara.control import adaptive
from scara.experiments.potentials import energy_drift

SECOND = ScaraParameters(a1=0.6, a2=0.45, l1=0.3, l2=0.2, m_l=(20.0, 8.0, 2.5, 1.5), I_l=(0.6, 0.15, 0.004, 0.003),
                         m_m=(6.0, 2.5, 1.2, 0.8))
ROBOT = Scara(SECOND)
BOOK = Scara()
DURATION = 1.0
SAME_LOOP = 1e-4
"""Largest difference of task errors (m, rad) between the two robots where the closed loop is the same linear
system: the robot enters only through the torque held over each 1 ms sample, an effect below 1e-6 here."""


def is_second(result, book=None):
    """The run's poses are SECOND's forward kinematics of its joints, and its joints are not the book robot's."""
    pose = ROBOT.pose(result.q)
    assert np.abs(pose - result.x).max() < 1e-9
    assert np.abs(BOOK.pose(result.q)[:, :2] - result.x[:, :2]).max() > 1e-2  # not the book's kinematics
    if book is not None:
        assert np.abs(result.q - book.q).max() > 1e-2


def test_the_second_robot_is_different_and_reaches_the_path():
    r_min, r_max = ROBOT.reach
    t, x, _, _ = experiments.reference()
    r = np.hypot(x[:, 0], x[:, 1])
    assert r_min < r.min() and r.max() < r_max
    assert SECOND.a1 != BOOK.params.a1 and SECOND.m_l != BOOK.params.m_l


@pytest.mark.parametrize("method", ["inverse", "pseudoinverse", "dls", "transpose", "second_order"])
def test_clik_runs_the_robot_it_is_given(method):
    book = experiments.clik(method, duration=DURATION)
    run = experiments.clik(method, duration=DURATION, robot=SECOND)
    is_second(run, book)
    late = run.t > 0.5
    err, err_book = (np.abs(r.e[late]).max() for r in (run, book))
    assert err <= 1.5 * err_book
    if method not in ("transpose", "dls"):  # e' = -K e whatever the robot (J^-1 is exact): the same figure
        assert err == pytest.approx(err_book, rel=0.2)
    assert experiments.clik(method, duration=DURATION, robot=ROBOT).q == pytest.approx(run.q, abs=0)


def test_redundancy_moves_the_wrist_of_the_second_robot_as_the_discrete_law_says():
    """With the position task the wrist is the null space: theta4 - pref shrinks by exactly 1 - k_c dt a step."""
    run = experiments.redundancy(k_c=1.0, theta4_pref=0.5, duration=DURATION, robot=SECOND)
    is_second(run, experiments.redundancy(k_c=1.0, theta4_pref=0.5, duration=DURATION))
    err = run.q[:, 3] - 0.5
    assert err[1:] == pytest.approx(err[:-1] * (1 - 1.0 * 1e-3), rel=1e-9, abs=1e-13)


def test_the_transpose_bound_is_the_second_robots():
    _, x, _, _ = experiments.reference(duration=DURATION)
    J = ROBOT.analytic_jacobian(ROBOT.ikine(x))
    lam = np.linalg.eigvalsh(J @ np.swapaxes(J, -1, -2)).max()
    bound = experiments.transpose_gain_bound(duration=DURATION, robot=SECOND)
    assert bound == pytest.approx(2.0 / (1e-3 * lam), rel=1e-9)
    assert abs(bound - experiments.transpose_gain_bound(duration=DURATION)) > 1.0
    verdict = experiments.clik_verdict("transpose", duration=DURATION, robot=SECOND)
    assert verdict.stable
    assert transpose_gain_eigenvalue(ROBOT, x, np.full(4, 50.0), 4) == pytest.approx(50.0 * lam, rel=1e-9)


def test_line_past_axis_on_the_second_robot():
    book = experiments.line_past_axis(0.1, method="dls", duration=DURATION)
    run = experiments.line_past_axis(0.1, method="dls", duration=DURATION, robot=SECOND)
    is_second(run, book)
    assert np.abs(run.e[:, :3]).max() < 0.1  # damped least squares stays bounded near the axis


@pytest.mark.parametrize("experiment", ["robust_control", "adaptive_control"])
def test_joint_space_controllers_track_on_the_second_robot(experiment):
    book = getattr(experiments, experiment)(duration=DURATION)
    run = getattr(experiments, experiment)(duration=DURATION, robot=SECOND)
    is_second(run, book)
    late = run.t > 0.5
    assert np.abs(run.e[late, :3]).max() <= 1.5 * np.abs(book.e[late, :3]).max()
    xi = experiments.tracking_error_norm(run, robot=SECOND)
    assert xi[0] < 1e-12  # it started on the second robot's joint reference
    assert experiments.tracking_error_norm(run)[0] > 0.1  # the book robot's joints are elsewhere


def test_the_comparison_runs_the_second_robot():
    book = {r["controller"]: r for r in experiments.joint_space_comparison(duration=2.0, friction=(False,))}
    rows = experiments.joint_space_comparison(duration=2.0, friction=(False,), robot=SECOND)
    for row in rows:
        assert row["position_max"] <= 1.5 * book[row["controller"]]["position_max"] + 1e-9
    exact = next(r for r in rows if r["controller"].startswith("computed torque"))
    assert exact["position_max"] < 1e-6  # the exact model of the second robot with its payload: no error


def test_the_robust_sweep_stays_within_its_bound_on_the_second_robot():
    rows = experiments.robust_epsilon_sweep((1e-3, 1e-2), duration=2.0, robot=SECOND)
    book = experiments.robust_epsilon_sweep((1e-3, 1e-2), duration=2.0)
    for row, b in zip(rows, book):
        assert row["xi_max"] <= row["xi_bound"]
        assert row["xi_max"] != b["xi_max"]
    rho = experiments.robust_rho_sweep((10.0,), duration=2.0, robot=SECOND)[0]
    assert rho["xi_max"] <= rho["xi_bound"]


def test_the_payload_estimate_is_the_second_robots():
    row = experiments.adaptive_payload_sweep((4.0,), duration=2.0, robot=SECOND)[0]
    i = adaptive.PAYLOAD_INDEX["base"]
    truth = adaptive.initial_estimate(SECOND.with_payload(4.0))[i]
    assert row["truth"] == pytest.approx(truth, rel=1e-12)
    assert row["truth"] != pytest.approx(adaptive.initial_estimate(ScaraParameters().with_payload(4.0))[i])
    assert row["relative_error"] < 0.02  # the book's payload-only gain settles within 2 % in about 0.5 s


def test_the_bisection_runs_the_second_robot():
    out = experiments.adaptation_gain_bisection(K_pi="payload", duration=0.5, steps=1, robot=SECOND)
    book = experiments.adaptation_gain_bisection(K_pi="payload", duration=0.5, steps=1)
    assert 0 < out["c_sim"] < out["c_unstable"]
    assert out["c_lin"] != book["c_lin"]


@pytest.mark.parametrize("experiment, kwargs", [
    ("impedance_control", {}),
    ("force_control", {"loop": "position"}),
    ("force_control", {"loop": "velocity"}),
    ("parallel_force_position", {}),
])
def test_interaction_control_is_the_same_closed_loop_on_the_second_robot(experiment, kwargs):
    """Task-space control with the exact model makes the task dynamics the robot's no more: the same errors and
    forces, on a robot whose joints move otherwise."""
    book = getattr(experiments, experiment)(duration=DURATION, **kwargs)
    run = getattr(experiments, experiment)(duration=DURATION, robot=SECOND, **kwargs)
    is_second(run, book)
    assert np.abs(run.e - book.e).max() < SAME_LOOP
    assert np.abs(run.extras["f_e"] - book.extras["f_e"]).max() < 5000.0 * SAME_LOOP  # K_e times the depth
    if experiment != "impedance_control":
        assert run.extras["f_e"][-1, 2] == pytest.approx(40.0, abs=0.05)


def test_the_drag_moves_the_second_robot():
    book, drag = experiments.TipDrag(), experiments.TipDrag(robot=SECOND)
    for d in (book, drag):
        for _ in range(5):
            r = d.step((0.8, 0.4))
    is_second(r)
    assert drag.tip == pytest.approx(book.tip, abs=SAME_LOOP)
    assert np.abs(drag.q - book.q).max() > 1e-2


def test_potential_field_on_the_second_robot_conserves_energy():
    book = experiments.potential_field(duration=2.0, damping=0.0)
    run = experiments.potential_field(duration=2.0, damping=0.0, robot=SECOND)
    is_second(run, book)
    assert energy_drift(run) < 1e-9  # RK4 at 1 ms with 4 substeps: no damping, no loss


def test_the_kinematic_field_runs_the_second_robot():
    book = experiments.potential_kinematic(duration=2.0)
    run = experiments.potential_kinematic(duration=2.0, robot=SECOND)
    is_second(run, book)
    d = [np.hypot(*(r.x[-1, :2] - (-0.5, 0.55))) for r in (run, book)]
    assert d[0] < np.hypot(0.8 + 0.5, -0.4 - 0.55)  # it moved towards the goal
    chase = experiments.Chase(robot=SECOND)
    x = chase.step((0.3, 0.6), 0.2)
    assert np.abs(ROBOT.pose(chase.q) - x[-1]).max() < 1e-9
