"""The joint reference: closed-form inverse kinematics of the report's path and its exact derivatives."""

import numpy as np
import pytest

from scara import ScaraValueError
from scara.loop_interface import REF_Q, REF_QD, REF_QDD, REF_X, REF_XD, REF_XDD
from scara.sim import joint_reference

DT = 1e-3


@pytest.fixture(scope="module")
def reference():
    return joint_reference(dt=DT, duration=30.0)


@pytest.fixture(scope="module")
def switches(traj):
    """Times where a timing law changes phase: there the task acceleration (and qdd_d) jumps."""
    return np.array(sorted({s for law in traj.laws for s in (law.start, *law.phase_times(), law.end)}))


def _away_from(t, switches, width):
    mask = np.ones(len(t), bool)
    for s in switches:
        mask &= np.abs(t - s) > width
    return mask


def test_rows_hold_the_task_reference_and_its_inverse_kinematics(reference, traj, robot):
    t, ref = reference
    s = traj.sample(t)
    assert ref.shape == (30001, 24) and t[-1] == pytest.approx(30.0)
    np.testing.assert_array_equal(ref[:, REF_X : REF_X + 4], s.x)
    np.testing.assert_array_equal(ref[:, REF_XD : REF_XD + 4], s.xd)
    np.testing.assert_array_equal(ref[:, REF_XDD : REF_XDD + 4], s.xdd)
    q = ref[:, REF_Q : REF_Q + 4]
    pose = robot.pose(q)
    pose[:, 3] = np.angle(np.exp(1j * (pose[:, 3] - s.x[:, 3]))) + s.x[:, 3]  # compare yaw modulo 2 pi
    np.testing.assert_allclose(pose, s.x, atol=1e-12)
    # the analytic Jacobian maps the joint rates and accelerations back onto the task's
    xd = np.einsum("nij,nj->ni", robot.analytic_jacobian(q), ref[:, REF_QD : REF_QD + 4])
    np.testing.assert_allclose(xd, s.xd, atol=1e-12)


def test_joint_reference_is_continuous(reference):
    """Revolute joints are unwrapped: no 2 pi jumps between samples (speeds stay below 2 rad/s)."""
    t, ref = reference
    assert np.abs(np.diff(ref[:, REF_Q : REF_Q + 4], axis=0)).max() < 2.0 * DT


def test_velocity_is_the_derivative_of_the_position(reference, switches):
    """Central differences of q_d match qd_d to O(dt^2 q''' / 6) away from the acceleration jumps.

    At a jump of qdd by D, the central difference is off by dt D / 4 instead; those samples are left out.
    The third-derivative scale comes from differences of the exact qdd_d (away from the jumps).
    """
    t, ref = reference
    q, qd, qdd = (ref[:, o : o + 4] for o in (REF_Q, REF_QD, REF_QDD))
    mid = _away_from(t[1:-1], switches, 1.5 * DT)
    fd = (q[2:] - q[:-2]) / (2 * DT)
    jerk = np.abs((qdd[2:] - qdd[:-2]) / (2 * DT))[mid].max(axis=0)
    rounding = 4 * np.finfo(float).eps * np.abs(q).max(axis=0) / DT
    tol = 1.5 * DT**2 * jerk / 6 + rounding
    err = np.abs(fd - qd[1:-1])[mid].max(axis=0)
    assert np.all(err <= tol), (err, tol)
    assert np.all(err > 0.01 * tol)  # the tolerance is not loose by orders of magnitude


def test_acceleration_is_the_derivative_of_the_velocity(reference, switches):
    """Central differences of qd_d match qdd_d to O(dt^2 q'''' / 6), q'''' from second differences of qdd_d."""
    t, ref = reference
    qd, qdd = (ref[:, o : o + 4] for o in (REF_QD, REF_QDD))
    mid = _away_from(t[1:-1], switches, 2.5 * DT)
    fd = (qd[2:] - qd[:-2]) / (2 * DT)
    snap = np.abs((qdd[2:] - 2 * qdd[1:-1] + qdd[:-2]) / DT**2)[mid].max(axis=0)
    rounding = 4 * np.finfo(float).eps * np.abs(qd).max(axis=0) / DT
    tol = 1.5 * DT**2 * snap / 6 + rounding
    err = np.abs(fd - qdd[1:-1])[mid].max(axis=0)
    assert np.all(err <= tol), (err, tol)


def test_acceleration_jumps_only_at_phase_switches(reference, switches):
    """Away from the timing laws' phase switches, qdd_d changes by O(dt) per sample."""
    t, ref = reference
    qdd = ref[:, REF_QDD : REF_QDD + 4]
    steps = np.abs(np.diff(qdd, axis=0))
    mid = _away_from(0.5 * (t[1:] + t[:-1]), switches, 1.5 * DT)
    assert steps[mid].max() < 0.1 * steps[~mid].max()


def test_a_shorter_reference_is_the_head_of_the_longer(reference):
    t, ref = joint_reference(dt=DT, duration=2.0)
    np.testing.assert_array_equal(ref, reference[1][: len(t)])


@pytest.mark.parametrize(
    "kwargs, word",
    [({"dt": 0.0}, "dt"), ({"dt": -1e-3}, "dt"), ({"dt": "x"}, "dt"), ({"duration": 31.0}, "duration"),
     ({"duration": 0.0}, "duration"), ({"elbow": 2}, "elbow"), ({"trajectory": object()}, "trajectory"),
     ({"dt": 1e-6}, "samples")],
)
def test_bad_arguments_are_named(kwargs, word):
    with pytest.raises(ScaraValueError, match=word):
        joint_reference(**kwargs)
