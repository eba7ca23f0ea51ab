"""Closed-loop claims of the joint-control chapter (report sections 6 and 7), measured on the engine."""

import numpy as np
import pytest

from scara import ScaraParameters, ScaraValueError
from scara._generated import PI_NAMES
from scara.control import adaptive, robust
from scara.experiments import joint_control as jc
from scara.sim import joint_reference

PLANT = ScaraParameters().with_payload(4.0)


def test_robust_stays_within_the_theoretical_bound():
    """4 kg payload, diagonal model: ||eta|| <= rho holds along the run (the theorem's hypothesis) and
    ||xi|| stays below the ultimate bound for the chosen epsilon (xi(0) = 0), from the start."""
    g = robust.Gains()
    r = jc.robust_control()
    assert r.status == "ok" and len(r.t) == 30001
    eta = robust.eta_norm(r.q, r.qd, r.tau, PLANT)
    assert eta.max() <= g.rho
    xi = jc.tracking_error_norm(r)
    assert xi.max() <= robust.error_bound(g.epsilon, g)
    assert xi.max() <= robust.error_bound(g.epsilon, g, eta_max=eta.max())  # the tighter bound too


def test_robust_epsilon_trade_off():
    """Wider layer: larger position error, less chattering. Below epsilon_min the sampled law switches at
    the sample rate (almost all torque power above 50 Hz); above it the torque is smooth."""
    eps = (3e-4, 3e-3, 1e-2, 3e-2)
    rows = jc.robust_epsilon_sweep(eps)
    err = [row["position_rms"] for row in rows]
    chat = [row["chattering"] for row in rows]
    assert all(a < b for a, b in zip(err, err[1:])), err
    assert all(a > b for a, b in zip(chat, chat[1:])), chat
    assert chat[0] > 0.9 and max(chat[1:]) < 0.01
    assert all(row["xi_max_all"] <= row["xi_bound"] for row in rows)
    radius = robust.rho_bound(joint_reference(dt=1e-2)[1], PLANT).radius  # B^-1 B_hat's worst eigenvalue - 1
    assert eps[0] < robust.epsilon_min(robust.Gains(), 1e-3, gain_ratio=1 + radius) < eps[1]


def test_rho_hypothesis_is_met_from_five():
    """The run's sup ||eta|| (about 5 m/s^2: mostly the payload's weight over the joint-3 inertia) is
    below rho = 5 and above rho = 4; with rho below it the error is larger but still bounded."""
    rows = {row["rho"]: row for row in jc.robust_rho_sweep((1.0, 4.0, 5.0), duration=30.0)}
    assert rows[5.0]["eta_max"] <= 5.0 and rows[4.0]["eta_max"] > 4.0
    assert rows[1.0]["position_rms"] > rows[4.0]["position_rms"] > rows[5.0]["position_rms"]


@pytest.mark.parametrize("payload", [1.0, 4.0, 7.0])
def test_adaptive_payload_parameter_converges(payload):
    """Only the vertical-stage mass adapts: it reaches m_l3 + m_l4 + m_m3 + m_m4 + payload within 2 %."""
    (row,) = jc.adaptive_payload_sweep((payload,))
    assert row["truth"] == pytest.approx(6.5 + payload)
    assert row["relative_error"] < 0.02
    assert row["position_rms"] < 1e-4  # m, against about 1 cm without adaptation (PD + gravity)


def test_adaptive_equal_gains_spread_over_the_rotor_inertias():
    """Equal eigenvalues (the stable default): the estimate moves into the rotor inertias, whose regressor
    columns carry k_r^2, the payload mass hardly moves, and the z error is no smaller than without adaptation."""
    r = jc.adaptive_control()
    frozen = jc.adaptive_control(K_pi=np.inf)
    pi0, pi_end = r.extras["pi_hat"][0], r.extras["pi_hat"][-1]
    truth = adaptive.initial_estimate(PLANT)
    i = adaptive.PAYLOAD_INDEX["base"]
    assert abs(pi_end[i] - pi0[i]) < 0.01 * (truth[i] - pi0[i])
    assert pi_end[6] > 10 * truth[6]  # I_m3, the ball screw's rotor
    ez, ez0 = np.abs(r.q_d - r.q)[-5000:, 2].max(), np.abs(frozen.q_d - frozen.q)[-5000:, 2].max()
    assert ez > 0.95 * ez0 and ez0 > 5e-3


def test_full_parameters_non_identifiable_directions():
    """On the report's 20 parameters: those with an identically zero regressor column never move; the four
    stage masses share one column and move together."""
    r = jc.adaptive_control(parameters="full", duration=5.0)
    pi = r.extras["pi_hat"]
    _, ref = joint_reference(dt=1e-2)
    Y = adaptive._regressor_on_path(ref, ScaraParameters().as_array(), "full")
    still = np.flatnonzero(np.all(Y == 0, axis=(0, 1)))
    assert [PI_NAMES[i] for i in still] == ["m_l1", "m_l1*l1", "m_l3*l3", "m_l4*l4", "m_m1"]
    assert np.array_equal(pi[-1, still], pi[0, still])
    assert np.all(pi[-1, np.setdiff1d(np.arange(20), still)] != pi[0, np.setdiff1d(np.arange(20), still)])
    moves = pi[-1] - pi[0]
    stage = [PI_NAMES.index(n) for n in ("m_l3", "m_l4", "m_m3", "m_m4")]
    assert moves[stage[0]] > 0 and np.allclose(moves[stage], moves[stage[0]], rtol=1e-9)


def test_adaptation_gain_limit_against_simulation():
    """Payload-only gains: the frozen-regressor discrete bound predicts the simulated limit within 10 %.
    Equal gains: it overestimates the stable range over ten times (the growing rotor-inertia estimate
    raises the loop gain, which the linearisation leaves out)."""
    p = jc.adaptation_gain_bisection(K_pi="payload", duration=5.0, steps=6)
    assert p["c_sim"] < p["c_unstable"] and p["c_unstable"] / p["c_sim"] < 1.1
    assert p["c_lin"] == pytest.approx(p["c_sim"], rel=0.1)
    e = jc.adaptation_gain_bisection(K_pi=1.0, duration=10.0, steps=2)
    assert e["c_lin"] > 10 * e["c_unstable"]


def test_comparison_table():
    rows = jc.joint_space_comparison(friction=(False,))
    by = {row["controller"]: row for row in rows}
    assert set(by) == {"PD + gravity", "computed torque (exact)", "robust", "adaptive"}
    err = [by[k]["position_rms"] for k in ("computed torque (exact)", "adaptive", "robust", "PD + gravity")]
    assert all(a < b for a, b in zip(err, err[1:])), err
    assert all(len(row["torque_rms"]) == 4 and row["chattering"] < 0.01 for row in rows)


def test_bad_arguments():
    with pytest.raises(ScaraValueError, match="friction"):
        jc.robust_control(friction="yes", duration=0.01)
    with pytest.raises(ScaraValueError, match="K_pi"):
        jc.adaptive_control(K_pi="all", duration=0.01)
    with pytest.raises(ScaraValueError, match="epsilon"):
        jc.robust_control(epsilon=0.0, duration=0.01)
    with pytest.raises(ScaraValueError, match="K_pi"):
        jc.adaptive_control(K_pi=-1.0, duration=0.01)
