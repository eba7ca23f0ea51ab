"""The contract of the three loops (:mod:`scara.loop`): CLIK, the simulation engine, the kinematic planner."""

import numpy as np
import pytest

from scara import Scara, experiments, loop
from scara.clik import DIVERGENCE_LIMIT, ClikResult, run_clik
from scara.control import computed_torque
from scara.errors import SimulationDiverged, SingularJacobianError
from scara.potentials import Field, Goal, KinematicResult, run_kinematic
from scara.sim import SimResult, simulate

DT = 1e-3
CORE = ("t", "q", "qd", "x", "x_d", "e")


def _check_partial(err, kind, dt=DT):
    """The partial result holds exactly the samples before the failure time, of the finished run's type."""
    r = err.result
    assert isinstance(r, kind) and isinstance(r, loop.LoopResult)
    k = round(err.time / dt)
    assert err.time == pytest.approx(k * dt, abs=1e-12)  # a sample time
    assert len(r) == k and all(len(getattr(r, name)) == k for name in CORE)
    np.testing.assert_allclose(r.t, np.arange(k) * dt, atol=1e-12)
    if k:
        assert r.t[-1] == pytest.approx(err.time - dt, abs=1e-12) and np.all(r.t < err.time)
        assert np.all(np.isfinite(r.q)) and np.all(np.isfinite(r.x))
    assert loop.end_time(r) == pytest.approx(err.time, abs=1e-12)
    what = "singular" if isinstance(err, SingularJacobianError) else "diverged"
    assert r.status == f"{what} at t = {err.time:.4f} s: " + r.status.partition(": ")[2]
    assert r.status.partition(": ")[2] in loop.REASONS.values()


def test_clik_divergence_carries_the_samples_before_the_crossing():
    """K dt = 2.1 > 2: the error grows by |1 - K dt| = 1.1 a step until it passes the 10 m limit."""
    with pytest.raises(SimulationDiverged) as info:
        experiments.clik("inverse", K=2100.0, duration=2.0, check=False)
    _check_partial(info.value, ClikResult)
    r = info.value.result
    assert 10 < len(r) < 2001
    assert np.abs(r.e).max() <= DIVERGENCE_LIMIT  # the first sample beyond the limit is the failure, not logged
    assert np.abs(r.e[-1]).max() > DIVERGENCE_LIMIT / 1.1**2  # the growth ratio is 1.1 a step: close to it


def test_clik_singularity_carries_time_and_partial_result():
    robot = Scara()
    t = np.arange(50) * DT
    x = np.tile(robot.pose([0.0, np.pi, 0.5, 0.0]), (50, 1))  # folded arm: J has no inverse
    with pytest.raises(SingularJacobianError) as info:
        run_clik(robot, t, x, np.zeros_like(x), q0=[0.0, np.pi, 0.5, 0.0])
    assert info.value.time == 0.0
    _check_partial(info.value, ClikResult)


def test_engine_speed_limit_carries_the_samples_before():
    """Started 0.1 rad off the path, computed torque accelerates joint 1: it passes 0.5 rad/s within 0.2 s."""
    q0 = np.array([0.1, 0.0, 0.0, 0.0]) + simulate(computed_torque.controller(), duration=DT).q_d[0]
    with pytest.raises(SimulationDiverged, match="speed limit") as info:
        simulate(computed_torque.controller(), duration=1.0, q0=q0, speed_limit=0.5)
    _check_partial(info.value, SimResult)
    r = info.value.result
    assert 0 < info.value.time < 0.2
    assert np.abs(r.qd).max() <= 0.5 and np.abs(r.qd[-1]).max() > 0.4  # below the limit, close to it


def test_kinematic_overflow_raises_with_the_samples_before():
    """A gain of 1e308 (m/s)/N overflows the first step: the state is inf at the second sample."""
    robot = Scara()
    with pytest.raises(SimulationDiverged, match="non-finite") as info:
        run_kinematic(Field(Goal((-0.6, 0.0))), robot.ikine([0.6, 0.0, 0.5, 0.0]), robot.P, gain=1e308)
    assert info.value.time == pytest.approx(DT)
    _check_partial(info.value, KinematicResult)


def test_kinematic_singularity_raises_with_the_samples_before():
    robot = Scara()
    with pytest.raises(SingularJacobianError, match="method='dls'") as info:
        run_kinematic(Field(Goal((-0.6, 0.1))), [0.0, np.pi, 0.5, 0.0], robot.P, method="inverse")
    _check_partial(info.value, KinematicResult)


def test_finished_runs_share_the_core_fields():
    robot = Scara()
    runs = [experiments.clik(duration=0.05), simulate(computed_torque.controller(), duration=0.05),
            run_kinematic(Field(Goal((-0.6, 0.1))), robot.ikine([0.6, 0.0, 0.5, 0.0]), robot.P, duration=0.05)]
    for r in runs:
        assert isinstance(r, loop.LoopResult) and r.status == "ok" and r.dt == DT and len(r) == 51
        for name in CORE:
            assert getattr(r, name).shape == ((51,) if name == "t" else (51, 4))
        np.testing.assert_allclose(r.e, r.x_d - r.x)


def test_status_codes_are_distinct_and_every_failure_has_a_reason():
    codes = [getattr(loop, n) for n in loop.__all__ if n.startswith("STATUS_")]
    assert len(set(codes)) == len(codes) and loop.STATUS_OK == 0
    assert set(loop.REASONS) == set(codes) - {loop.STATUS_OK}
    assert type(loop.failure(loop.STATUS_SINGULAR, 0.0, None, "m")) is SingularJacobianError
    for code in set(codes) - {loop.STATUS_OK, loop.STATUS_SINGULAR}:
        assert type(loop.failure(code, 0.0, None, "m")) is SimulationDiverged


def test_warm_up_leaves_each_loop_kernel_one_specialisation():
    """After warm_up the experiments call the kernels with the types it compiled: no second specialisation
    (read-only cached references, a default argument of another layout or an int for a float would add one)."""
    from scara import clik, potentials
    from scara.sim import engine

    experiments.warm_up()
    experiments.clik(duration=0.05)
    experiments.clik("second_order", duration=0.05)
    experiments.redundancy(k_0=1.0, k_c=1.0, duration=0.05)
    experiments.line_past_axis(0.05, "dls", duration=0.05)
    experiments.potential_kinematic(duration=0.05)
    experiments.potential_kinematic(duration=0.05, order=2, method="inverse")
    experiments.robust_control(duration=0.05)
    experiments.set_point(duration=0.05)
    experiments.path_tracking("operational_space", duration=0.05)
    experiments.error_response(duration=0.05, space="operational")
    for kernel in (clik._clik_kernel, potentials._kinematic_kernel, engine._engine):
        assert len(kernel.signatures) == 1, kernel.signatures
