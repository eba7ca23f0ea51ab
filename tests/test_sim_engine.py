"""The simulation engine's numerics: RK4 order, energy, the compiled step against plain numpy, divergence."""

import numpy as np
import pytest
from numba import njit

from scara import Scara, ScaraParameters
from scara.control import computed_torque
from scara.errors import ScaraValueError, SimulationDiverged
from scara.loop_interface import LAW_SIG, REF_Q, REF_QD, REF_X, Controller
from scara.sim import ENV_SIG, Plant, joint_reference, simulate
from scara.sim import engine as _engine_module

Q0 = np.array([0.3, 1.2, 0.4, 0.1])
QD0 = np.array([1.5, -2.0, 0.3, 3.0])


@njit(LAW_SIG)
def zero_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    for i in range(4):
        tau[i] = 0.0


@njit(LAW_SIG)
def constant_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    for i in range(4):
        tau[i] = gains[i]


@njit(LAW_SIG)
def velocity_feedback_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """``tau = gains * qd``: positive gains feed energy in (negative damping)."""
    for i in range(4):
        tau[i] = gains[i] * qd[i]


@njit(LAW_SIG)
def nan_after_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    for i in range(4):
        tau[i] = np.nan if t >= gains[0] else 0.0


@njit(ENV_SIG)
def spring_environment(t, q, qd, x, xd, params, h):
    """A spring-damper pulling the end-effector to a point and its yaw to an angle."""
    k, c, kr = params[0], params[1], params[5]
    for i in range(3):
        h[i] = -k * (x[i] - params[2 + i]) - c * xd[i]
    h[3] = 0.0
    h[4] = 0.0
    h[5] = -kr * (x[3] - params[6])


def law(fn, gains=(0.0,), name="test"):
    return Controller(name, fn, np.array(gains, dtype=float), np.array(ScaraParameters().as_array()), np.zeros(0), 0)


def free_run(g0, dt, substeps, duration=1.0):
    plant = Plant(ScaraParameters(g0=g0))
    ref = joint_reference(dt=dt, duration=duration)
    return simulate(law(zero_law), plant, ref, dt=dt, substeps=substeps, duration=duration, q0=Q0, qd0=QD0)


def energy(robot, r):
    return robot.kinetic_energy(r.q, r.qd) + robot.potential_energy(r.q)


@pytest.mark.parametrize("g0", [0.0, 9.81])
def test_rk4_converges_at_fourth_order(g0):
    """Free robot (zero torque; with gravity the quill falls freely, still a smooth motion): the error
    against a 128-substep run falls ~16x per halving of the step."""
    dt = 0.02
    fine = free_run(g0, dt, 128)
    errors = []
    for s in (1, 2, 4, 8):
        r = free_run(g0, dt, s)
        errors.append(max(np.abs(r.q - fine.q).max(), np.abs(r.qd - fine.qd).max()))
    order = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((order > 3.5) & (order < 4.5)), (errors, order)


@pytest.mark.parametrize("g0", [0.0, 9.81])
def test_energy_is_conserved_to_rk4_accuracy(g0):
    """Total energy (potential_energy counts gravity) drifts like RK4's error, h^4: the drift measured at
    h = 20 ms predicts the drift at the default h = 1 ms; the latter stays below 4x the prediction
    plus the rounding of 1000 steps."""
    robot = Scara(ScaraParameters(g0=g0))
    coarse = free_run(g0, 0.02, 1)
    drift_coarse = np.abs(energy(robot, coarse) - energy(robot, coarse)[0]).max()
    fine = free_run(g0, 1e-3, 1)
    E = energy(robot, fine)
    drift = np.abs(E - E[0]).max()
    predicted = drift_coarse * (1e-3 / 0.02) ** 4
    rounding = 1000 * 4 * np.finfo(float).eps * abs(E[0])
    assert drift <= 4 * predicted + rounding, (drift, predicted, rounding)
    assert drift_coarse / abs(E[0]) < 1e-6


def python_rk4(robot, q, qd, tau, h, substeps, viscous, coulomb, v_eps, env_params=None):
    """The same plant step written independently with numpy and ``Scara.forward_dynamics``."""

    def wrench(q, qd):
        if env_params is None:
            return np.zeros(6)
        k, c, px, py, pz, kr, phi0 = env_params
        x = robot.pose(q)
        J = robot.jacobian(q)
        v = J[:3] @ qd
        f = -k * (x[:3] - np.array([px, py, pz])) - c * v
        return np.concatenate([f, [0.0, 0.0, -kr * (x[3] - phi0)]])

    def f(q, qd):
        net = tau - viscous * qd - coulomb * np.tanh(qd / v_eps) + robot.jacobian(q).T @ wrench(q, qd)
        return qd, robot.forward_dynamics(q, qd, net)

    for _ in range(substeps):
        k1q, k1v = f(q, qd)
        k2q, k2v = f(q + h / 2 * k1q, qd + h / 2 * k1v)
        k3q, k3v = f(q + h / 2 * k2q, qd + h / 2 * k2v)
        k4q, k4v = f(q + h * k3q, qd + h * k3v)
        q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qd = qd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return q, qd


@pytest.mark.parametrize("with_env", [False, True])
def test_compiled_step_matches_plain_numpy(with_env):
    """One sample (3 RK4 substeps) with payload, viscous and Coulomb friction, a saturated joint and an
    environment spring: the engine's state after one sample equals an independent numpy RK4 to 1e-12."""
    dt, substeps = 2e-3, 3
    viscous = np.array([3.0, 1.5, 20.0, 0.01])
    coulomb = np.array([2.0, 1.0, 10.0, 0.005])
    v_eps = 0.5
    limit = np.array([np.inf, 4.0, np.inf, np.inf])
    tau_cmd = np.array([12.0, -9.0, 80.0, 0.03])
    env_params = np.array([2000.0, 30.0, 0.6, 0.2, 0.3, 5.0, 0.2]) if with_env else None
    plant = Plant(
        payload=4.0,
        viscous=viscous,
        coulomb=coulomb,
        coulomb_speed=v_eps,
        torque_limit=limit,
        **({"environment": spring_environment, "environment_params": env_params} if with_env else {}),
    )
    ref = joint_reference(dt=dt, duration=dt)
    r = simulate(law(constant_law, tau_cmd), plant, ref, dt=dt, substeps=substeps, duration=dt, q0=Q0, qd0=QD0)
    applied = np.clip(tau_cmd, -limit, limit)
    np.testing.assert_array_equal(r.tau[0], applied)
    q1, qd1 = python_rk4(Scara(plant.true_params), Q0, QD0, applied, dt / substeps, substeps, viscous, coulomb, v_eps,
                         env_params)
    np.testing.assert_allclose(r.q[1], q1, rtol=0, atol=1e-12)
    np.testing.assert_allclose(r.qd[1], qd1, rtol=0, atol=1e-12)
    if with_env:
        robot = Scara(plant.true_params)
        x = robot.pose(Q0)
        v = robot.jacobian(Q0)[:3] @ QD0
        f = -2000.0 * (x[:3] - env_params[2:5]) - 30.0 * v
        np.testing.assert_allclose(r.h[0], np.r_[f, 0.0, 0.0, -5.0 * (x[3] - 0.2)], rtol=1e-13, atol=1e-12)
        assert np.abs(r.h[0, :3]).max() > 10.0
    else:
        assert not r.h.any()
    np.testing.assert_allclose(r.x[0], Scara(plant.true_params).pose(Q0), atol=1e-14)


def test_default_initial_state_is_the_reference_start():
    ref = joint_reference(dt=1e-3, duration=0.01)
    r = simulate(computed_torque.controller(), reference=ref, duration=0.01)
    np.testing.assert_array_equal(r.q[0], ref[1][0, REF_Q : REF_Q + 4])
    np.testing.assert_array_equal(r.qd[0], ref[1][0, REF_QD : REF_QD + 4])
    np.testing.assert_array_equal(r.x_d, ref[1][:, REF_X : REF_X + 4])
    np.testing.assert_array_equal(r.q_d, ref[1][:, REF_Q : REF_Q + 4])
    assert r.t.shape == (11,) and r.tau.shape == (11, 4) and r.h.shape == (11, 6) and r.status == "ok"


def test_one_substep_is_converged_at_one_kilohertz():
    """The default SUBSTEPS = 1: against 16 substeps the state differs by far less than the ZOH error."""
    ref = joint_reference(dt=1e-3, duration=5.0)
    one = simulate(computed_torque.controller(), reference=ref, duration=5.0, substeps=1)
    many = simulate(computed_torque.controller(), reference=ref, duration=5.0, substeps=16)
    assert _engine_module.SUBSTEPS == 1
    assert np.abs(one.q - many.q).max() < 1e-6 * np.abs(one.joint_error).max()


def test_negative_damping_diverges_at_the_predicted_time():
    """``tau_3 = c qd_3`` on the free robot: the quill's speed grows like ``exp(c (B^-1)_33 t)`` until it
    crosses the speed limit; the run stops there with the partial result."""
    c = 40.0
    plant = Plant(ScaraParameters(g0=0.0))
    qd0 = np.array([0.0, 0.0, 0.01, 0.0])
    limit = 1.0
    rate = c * np.linalg.inv(Scara(plant.params).inertia(Q0))[2, 2]
    predicted = np.log(limit / qd0[2]) / rate
    with pytest.raises(SimulationDiverged, match="speed") as info:
        simulate(law(velocity_feedback_law, (0.0, 0.0, c, 0.0), "unstable"), plant, dt=1e-3, duration=5.0, q0=Q0,
                 qd0=qd0, speed_limit=(10.0, 10.0, limit, 10.0))
    err = info.value
    assert err.time == pytest.approx(predicted, rel=0.01, abs=2e-3)
    partial = err.result
    assert partial.t[-1] < err.time and len(partial.t) == round(err.time / 1e-3)
    assert np.abs(partial.qd[:, 2]).max() <= limit and np.all(np.isfinite(partial.q))
    assert "diverged" in partial.status and partial.controller == "unstable"


def test_non_finite_torque_stops_the_run():
    with pytest.raises(SimulationDiverged, match="non-finite torque") as info:
        simulate(law(nan_after_law, (0.25,)), duration=1.0)
    assert info.value.time == pytest.approx(0.25)
    assert len(info.value.result.t) == 250


def test_huge_gains_diverge_and_are_caught():
    """Computed torque with K_D dt far beyond 2 (the sampled loop's bound): the error explodes."""
    c = computed_torque.controller(computed_torque.Gains(K_P=1e7, K_D=1e4))
    with pytest.raises(SimulationDiverged) as info:
        simulate(c, duration=2.0, q0=joint_reference(duration=1.0)[1][0, :4] + 1e-3)
    assert 0 < info.value.time < 0.1
    assert np.all(np.isfinite(info.value.result.q))


def test_changing_gains_never_recompiles():
    ref = joint_reference(dt=1e-3, duration=0.05)
    for kp in (100.0, 400.0, 1600.0):
        gains = computed_torque.Gains(K_P=kp, K_D=2 * kp**0.5)
        simulate(computed_torque.controller(gains), reference=ref, duration=0.05)
    simulate(law(zero_law), Plant(payload=3.0, viscous=1.0), reference=ref, duration=0.05)
    assert len(_engine_module._engine.signatures) == 1
    assert len(computed_torque.computed_torque_law.signatures) == 1


def test_warm_up_runs_the_controllers_it_is_given():
    """The engine's warm-up knows no controller: it runs those passed, once each, in the one engine."""
    from scara.control import pd_gravity
    from scara.sim import warm_up

    assert warm_up([computed_torque.controller(), pd_gravity.controller()]) == 2
    assert warm_up([]) == 0
    assert len(_engine_module._engine.signatures) == 1
    with pytest.raises(ScaraValueError, match="controllers must be an iterable"):
        warm_up(3)
    with pytest.raises(ScaraValueError, match="controller must be a scara.loop_interface.Controller, got str"):
        warm_up([computed_torque.controller(), "robust"])


def test_the_books_joint_controllers_are_kept_by_the_experiments():
    """The list the notebooks' warm-up runs in the engine: every law of the motion-control and joint-space chapters."""
    from scara.experiments.warmup import joint_controllers

    names = [c.name for c in joint_controllers()]
    assert names == ["computed_torque", "operational_space", "pd_gravity", "robust", "adaptive_base", "adaptive_full"]
