"""Slotine-Li adaptive law (report section 7): the compiled law against numpy, its Euler update, the
design helpers, bad gains."""

import numpy as np
import pytest
from states import random_states

from scara import Scara, ScaraParameters, ScaraValueError
from scara.control import adaptive
from scara.loop_interface import REF_Q, REF_QD, REF_QDD


def _rows(n, seed):
    q, qd, qdd = random_states(n, seed=seed)
    rng = np.random.default_rng(seed + 1)
    ref = np.zeros((n, 24))
    ref[:, REF_Q : REF_Q + 4] = q + rng.normal(0, 0.02, (n, 4))
    ref[:, REF_QD : REF_QD + 4] = qd + rng.normal(0, 0.05, (n, 4))
    ref[:, REF_QDD : REF_QDD + 4] = qdd
    return q, qd, ref


@pytest.mark.parametrize("parameters", ["base", "full"])
def test_law_matches_numpy_reference(parameters):
    """tau = Y pi_hat + K_D sigma, pi_hat += dt K_pi^-1 Y^T sigma, with Y from the vectorised model code."""
    robot = Scara()
    n = adaptive.PARAMETERS[parameters]
    rng = np.random.default_rng(71)
    K_pi = tuple(rng.uniform(0.5, 2.0, n))
    gains = adaptive.Gains(K_D=(300.0, 120.0, 350.0, 0.3), Lambda=(8.0, 9.0, 10.0, 11.0), K_pi=K_pi)
    c = adaptive.controller(gains, parameters=parameters)
    law = adaptive.adaptive_law_base if parameters == "base" else adaptive.adaptive_law_full
    assert c.law is law
    q, qd, ref = _rows(30, 72)
    work, tau, dt = np.zeros(c.work_size), np.zeros(4), 1e-3
    state = c.state0 + rng.normal(0, 0.1, n)
    lam, kd = np.array(gains.Lambda), np.array(gains.K_D)
    for k in range(30):
        e, ed = ref[k, REF_Q : REF_Q + 4] - q[k], ref[k, REF_QD : REF_QD + 4] - qd[k]
        qd_r, qdd_r = ref[k, REF_QD : REF_QD + 4] + lam * e, ref[k, REF_QDD : REF_QDD + 4] + lam * ed
        sigma = ed + lam * e
        Y = (robot.regressor_base if parameters == "base" else robot.regressor)(q[k], qd[k], qd_r, qdd_r)
        expected_tau = Y @ state + kd * sigma
        expected_state = state + dt * (Y.T @ sigma) / np.array(K_pi)
        law(0.0, dt, q[k], qd[k], ref[k], np.zeros(6), c.gains, c.model, state, work, tau)
        assert np.allclose(tau, expected_tau, rtol=1e-12, atol=1e-12 * np.abs(expected_tau).max())
        assert np.allclose(state, expected_state, rtol=1e-12, atol=1e-15)


def test_exact_estimate_gives_the_inverse_dynamics():
    """With pi_hat the true parameters, Y pi_hat = B qdd_r + C qd_r + g (independent of the regressor)."""
    params = ScaraParameters().with_payload(3.0)
    robot = Scara(params)
    for parameters in ("base", "full"):
        c = adaptive.controller(model=params, parameters=parameters)
        q, qd, ref = _rows(10, 73)
        lam, kd = np.array(adaptive.Gains().Lambda), np.array(adaptive.Gains().K_D)
        for k in range(10):
            tau, state = np.zeros(4), c.state0.copy()
            c.law(0.0, 1e-3, q[k], qd[k], ref[k], np.zeros(6), c.gains, c.model, state, np.zeros(c.work_size), tau)
            e, ed = ref[k, REF_Q : REF_Q + 4] - q[k], ref[k, REF_QD : REF_QD + 4] - qd[k]
            qd_r, qdd_r = ref[k, REF_QD : REF_QD + 4] + lam * e, ref[k, REF_QDD : REF_QDD + 4] + lam * ed
            expected = robot.inertia(q[k]) @ qdd_r + robot.coriolis(q[k], qd[k]) @ qd_r + robot.gravity(q[k])
            expected += kd * (ed + lam * e)
            assert np.allclose(tau, expected, rtol=1e-11, atol=1e-11 * np.abs(expected).max())


def test_payload_only_freezes_the_others():
    g = adaptive.Gains.payload_only()
    kinv = adaptive.controller(g).gains[adaptive.G_KPI_INV:]
    i = adaptive.PAYLOAD_INDEX["base"]
    assert kinv[i] == 1 / adaptive.Gains.K_PI_PAYLOAD and np.count_nonzero(kinv) == 1
    assert adaptive._g.BASE_NAMES[i] == "m_l3 + m_l4 + m_m3 + m_m4"
    truth = adaptive.initial_estimate(ScaraParameters().with_payload(4.0)) - adaptive.initial_estimate()
    assert np.flatnonzero(truth).tolist() == [i] and truth[i] == pytest.approx(4.0)  # the payload moves only this one


def test_excitation_of_the_report_path():
    """The 8 base parameters are all excited along the path (positive eigenvalues); the full 20-vector has
    12 directions the path (any path) cannot excite."""
    from scara.sim import joint_reference

    _, ref = joint_reference(dt=1e-2)
    lb = adaptive.excitation(ref, 1e-2)
    lf = adaptive.excitation(ref, 1e-2, parameters="full")
    assert lb.shape == (8,) and lb[0] > 1e4 * np.finfo(float).eps * lb[-1]  # positive beyond round-off
    assert np.sum(lf < 1e-12 * lf[-1]) == 12 and lf[12] > 1e-10 * lf[-1]


def test_discrete_gain_bound():
    """The frozen-regressor bound is finite and scales with K_pi: c_max for K_pi/2 is half of c_max for K_pi."""
    from scara.sim import joint_reference

    _, ref = joint_reference(dt=1e-3, duration=30.0)
    g = adaptive.Gains.payload_only(K_pi=1.0)
    c1 = adaptive.adaptation_gain_limit(ref, 1e-3, g, samples=20)
    c2 = adaptive.adaptation_gain_limit(ref, 1e-3, adaptive.Gains.payload_only(K_pi=0.5), samples=20)
    assert 0 < c1 < 1e8 and c2 == pytest.approx(c1 / 2, rel=1e-6)
    too_fast = adaptive.Gains(K_D=(400.0, 100.0, 400.0, 20.0))  # joint 4: K_D dt / b44 > 2
    assert adaptive.adaptation_gain_limit(ref, 1e-3, too_fast, samples=20) == 0.0


@pytest.mark.parametrize(
    "field, value",
    [("K_D", -1.0), ("K_D", float("nan")), ("Lambda", (1.0, 2.0, 3.0)), ("Lambda", 0.0), ("K_pi", 0.0),
     ("K_pi", -2.0), ("K_pi", float("nan")), ("K_pi", (1.0, -1.0))],
)
def test_bad_gains_name_the_field(field, value):
    with pytest.raises(ScaraValueError, match=field):
        adaptive.Gains(**{field: value})


def test_bad_controller_arguments():
    with pytest.raises(ScaraValueError, match="K_pi"):
        adaptive.controller(adaptive.Gains(K_pi=(1.0,) * 8), parameters="full")
    with pytest.raises(ScaraValueError, match="parameters"):
        adaptive.controller(parameters="some")
    with pytest.raises(ScaraValueError, match="pi0"):
        adaptive.controller(pi0=np.zeros(3))
