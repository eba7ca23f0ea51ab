"""CLIK algorithms against their error dynamics, stability bounds and singular poses."""

import math
import re

import numpy as np
import pytest

from scara import Scara, ScaraValueError, SingularJacobianError, experiments
from scara.clik import (
    SimulationDiverged,
    error_dynamics,
    predicted_overshoot,
    run_clik,
    stability,
    transpose_gain_eigenvalue,
)
from scara.planning import PathPoint, plan

DT = 1e-3


@pytest.fixture(scope="module")
def robot():
    return Scara()


def test_inverse_error_follows_first_order_decay():
    """e_k = (1 - K dt)^k e_0 while the initial error dominates the discretisation error."""
    K = 100.0
    r = experiments.clik("inverse", K=K, duration=0.3)
    e0 = r.e[0]
    k = np.arange(len(r.t))
    predicted = np.outer((1 - K * DT) ** k, e0)
    # the reference's own discretisation error is ~ dt |xdd| / (2 K) < 1e-5 m; the transient's
    # nonlinearity (J changes during one step) adds O(dt^2 |qd|^2)
    assert np.abs(r.e - predicted).max() < 2e-5
    assert np.abs(r.e[-1]).max() < 1e-5 < np.abs(e0).min()


def test_inverse_tracks_to_below_ten_micrometres():
    r = experiments.clik("inverse", K=100.0)
    settled = r.t > 0.1  # (1 - 0.1)^100 * 0.03 m < 1e-6 m
    assert r.position_error[settled].max() < 1e-5
    assert np.abs(r.orientation_error[settled]).max() < 1e-5


@pytest.mark.parametrize("method", ["inverse", "pseudoinverse"])
def test_first_order_bound_separates_stable_from_divergent(method):
    assert stability(method, DT, K=np.full(4, 1900.0)).stable
    assert not stability(method, DT, K=np.full(4, 2100.0)).stable
    ok = experiments.clik(method, K=1900.0, duration=2.0)
    assert np.abs(ok.e[-1]).max() < 1e-5
    with pytest.raises(SimulationDiverged) as info:
        experiments.clik(method, K=2100.0, duration=2.0, check=False)
    assert 0 < info.value.time < 2.0
    assert len(info.value.result.t) < 2001
    with pytest.raises(ScaraValueError, match=r"stability bound.*0 < K dt < 2"):
        experiments.clik(method, K=2100.0, duration=2.0)


def test_transpose_bound_separates_stable_from_divergent(robot):
    t, x, _, _ = experiments.reference(DT, 30.0)
    lam = transpose_gain_eigenvalue(robot, x, np.ones(4), 4)  # lambda_max(J J^T) along the path
    K_max = 2.0 / (DT * lam)
    verdict = stability("transpose", DT, K=np.full(4, 0.95 * K_max), jjt_max=0.95 * K_max * lam)
    assert verdict.stable and verdict.spectral_radius <= 1.0
    verdict = stability("transpose", DT, K=np.full(4, 0.95 * K_max), jjt_max=0.95 * K_max * lam, jjt_min=50.0)
    assert verdict.spectral_radius < 1
    below = experiments.clik("transpose", K=0.95 * K_max)
    assert np.all(np.isfinite(below.e)) and np.abs(below.e[-1]).max() < 0.01
    with pytest.raises(SimulationDiverged):
        experiments.clik("transpose", K=1.3 * K_max, check=False)
    with pytest.raises(ScaraValueError, match="Jacobian transpose"):
        experiments.clik("transpose", K=1.3 * K_max)


def test_transpose_has_a_steady_error_on_a_moving_reference():
    """Without feedforward the transpose lags the reference by about v / (K lambda)."""
    inv, tr = experiments.clik("inverse"), experiments.clik("transpose")
    moving = inv.t > 1.0
    assert tr.position_error[moving].max() > 100 * inv.position_error[moving].max()


@pytest.mark.parametrize("K_D, dt", [(10.0, DT), (20.0, DT), (40.0, DT), (70.0, DT), (70.0, 1e-4)])
def test_second_order_overshoot_matches_damping_ratio(K_D, dt):
    """Continuous prediction within 10 %, where Euler's step is small against the decay: the
    explicit-Euler map's eigenvalues have modulus |1 + dt s| > exp(dt Re s), which adds overshoot
    (at zeta = 0.7 and dt = 1 ms, +23 %); the discrete map itself predicts it within 2 %."""
    K_P = 2500.0
    r = experiments.clik("second_order", K_P=K_P, K_D=K_D, duration=0.5, dt=dt)
    e = r.e[:, 0]
    overshoot = -e.min() / e[0]  # released from rest: e(0) = e0, ed(0) = 0
    zeta = K_D / (2 * np.sqrt(K_P))
    if zeta <= 0.4 or dt < DT:
        assert overshoot == pytest.approx(predicted_overshoot(K_P, K_D), rel=0.10)
    A = error_dynamics("second_order", dt, K_P=K_P, K_D=K_D)
    z = np.array([1.0, 0.0])
    traj = []
    for _ in range(len(e)):
        traj.append(z[0])
        z = A @ z
    assert overshoot == pytest.approx(-min(traj), rel=0.02)


def test_second_order_critically_damped_has_no_overshoot():
    r = experiments.clik("second_order", K_P=2500.0, K_D=100.0, duration=1.0)
    e = r.e[:, 0] / r.e[0, 0]
    assert e.min() > -1e-3  # only the reference's discretisation error (~1e-6 m over 0.02 m) remains
    assert not stability("second_order", DT, K_P=np.full(4, 2500.0), K_D=np.full(4, 2100.0)).stable


def _through_the_base_axis():
    """A straight line through x = y = 0, where theta2 = pi (the arm folded back): singular."""
    pts = [PathPoint(0.0, (0.3, 0.1, 0.5)), PathPoint(4.0, (-0.3, -0.1, 0.5))]
    traj = plan(pts, [0])
    t = np.arange(0, 4.0 + DT / 2, DT)
    s = traj.sample(t)
    return t, s


def test_dls_stays_bounded_where_the_inverse_fails(robot):
    t, s = _through_the_base_axis()
    q0 = robot.ikine(s.x[0])
    # the sampled path hits x = y = 0 exactly at t = 2 s: the inverse cannot solve there
    with pytest.raises(SingularJacobianError):
        run_clik(robot, t, s.x, s.xd, method="inverse", q0=q0, K=100.0)
    r = run_clik(robot, t, s.x, s.xd, method="dls", q0=q0, K=100.0, damping=0.05)
    assert np.abs(r.qd).max() < 50.0  # rad/s: bounded through the singularity
    assert r.position_error[-1] < 0.02  # and back on the path after it


def test_near_singular_pass_blows_up_the_inverse_not_dls(robot):
    """1 mm beside the base axis the arm must swing theta1 by ~pi within a few milliseconds."""
    traj = plan([PathPoint(0.0, (0.3, 0.101, 0.5)), PathPoint(4.0, (-0.3, -0.099, 0.5))], [0])
    t = np.arange(0, 4.0 + DT / 2, DT)
    s = traj.sample(t)
    q0 = robot.ikine(s.x[0])
    inv = run_clik(robot, t, s.x, s.xd, method="inverse", q0=q0, K=100.0)
    dls = run_clik(robot, t, s.x, s.xd, method="dls", q0=q0, K=100.0, damping=0.05)
    assert np.abs(inv.qd).max() > 100.0
    assert np.abs(dls.qd).max() < 5.0
    assert dls.position_error.max() < 0.01


def test_singular_start_is_explained(robot):
    t, s = _through_the_base_axis()
    q_sing = np.array([0.0, np.pi, 0.5, 0.0])
    with pytest.raises(SingularJacobianError, match=r"singular at t = 0\.0000 s.*method='dls'"):
        run_clik(robot, t, s.x, s.xd, method="inverse", q0=q_sing, K=100.0)


def test_redundancy_null_space(robot):
    plain = experiments.redundancy()
    k_0 = experiments.redundancy(k_0=5.0)
    wrist = experiments.redundancy(k_c=5.0, theta4_pref=0.5)
    # w depends on theta2 only, whose motion the task fixes: the gradient has no null-space part
    assert np.abs(k_0.q - plain.q).max() < 1e-12
    assert np.abs(plain.qd[:, 3]).max() == 0.0  # minimum-norm solution never moves the wrist
    assert np.abs(wrist.q[:, 3] - plain.q[:, 3]).max() > 0.4
    assert abs(wrist.q[-1, 3] - 0.5) < 1e-6
    assert np.abs(wrist.x[:, :3] - plain.x[:, :3]).max() < 1e-6
    ratio_plain = robot.singular_value_ratio(plain.q, "xyz")
    assert np.abs(robot.singular_value_ratio(k_0.q, "xyz") - ratio_plain).max() < 1e-12


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"K": 0.0}, "K must be > 0, got 0.0"),
        ({"K": -5.0}, "K must be > 0, got -5.0"),
        ({"K": [1.0, 2.0]}, "K must be a number or 4 numbers"),
        ({"dt": 0.0}, "dt must be > 0 s, got 0.0"),
        ({"dt": -1e-3}, "dt must be > 0 s, got -0.001"),
        ({"duration": 45.0}, "duration must be > 0 and <= 30 s, got 45.0"),
        ({"method": "newton"}, "method must be one of"),
        ({"initial_error": (0.0, 0.0)}, r"initial_error must have shape \(4,\), got shape \(2,\)"),
        ({"method": "second_order", "K_P": float("nan")}, "K_P must be finite"),
        ({"method": "dls", "damping": -0.1}, "damping must be >= 0 m, got -0.1"),
    ],
)
def test_bad_clik_input(kwargs, message):
    with pytest.raises(ScaraValueError, match=message):
        experiments.clik(**{"duration": 1.0, **kwargs})


def test_bad_run_clik_input(robot):
    t, s = _through_the_base_axis()
    with pytest.raises(ScaraValueError, match="needs the square task"):
        run_clik(robot, t, s.x, s.xd, method="inverse", task="xyz")
    with pytest.raises(ScaraValueError, match="only method 'pseudoinverse' uses them"):
        run_clik(robot, t, s.x, s.xd, method="dls", k_0=1.0)
    with pytest.raises(ScaraValueError, match="uniformly increasing"):
        run_clik(robot, t[::-1], s.x, s.xd)
    with pytest.raises(ScaraValueError, match=r"x_ref must have shape \(4001, 4\)"):
        run_clik(robot, t, s.x[:10], s.xd)


@pytest.mark.parametrize("method", ["dls", "second_order"])
def test_gains_left_none_are_the_books_table(robot, method):
    """One default per gain: run_clik's None is BOOK_GAINS, and the run equals one with the table's numbers."""
    from scara.clik import BOOK_GAINS, book_gains

    assert experiments.BOOK_GAINS is BOOK_GAINS
    gains = book_gains(method)
    assert {k: gains[k] for k in BOOK_GAINS[method]} == BOOK_GAINS[method]
    assert gains == {"K": BOOK_GAINS["inverse"]["K"], "K_P": BOOK_GAINS["second_order"]["K_P"],
                     "K_D": BOOK_GAINS["second_order"]["K_D"], "damping": BOOK_GAINS["dls"]["damping"]}
    t, x, xd, xdd = experiments.reference(DT, 0.2)
    q0 = robot.ikine(x[0] - np.array(experiments.INITIAL_ERROR))
    implicit = run_clik(robot, t, x, xd, xdd, method=method, q0=q0)
    explicit = run_clik(robot, t, x, xd, xdd, method=method, q0=q0, **gains)
    np.testing.assert_array_equal(implicit.q, explicit.q)
    assert book_gains(method, K=7.0)["K"] == 7.0
    with pytest.raises(ScaraValueError, match="Kp"):
        book_gains(method, Kp=1.0)


def _printed_radius(message):
    """The spectral radius as the message prints it, and its stated relation to 1."""
    m = re.search(r"error map (\d+\.\d+)(?: \((1 - rho|rho - 1) = ([\d.e+-]+)\))?", message)
    return float(m.group(1)), m.group(2), None if m.group(3) is None else float(m.group(3))


@pytest.mark.parametrize("zeta, omega_n, rho", [
    (1.0, 50.0, 0.95),                      # critically damped: double eigenvalue 1 - omega_n dt
    (0.05, 50.0, math.sqrt(0.9975)),        # complex pair, |z|^2 = det A = 1 - dt K_D + dt^2 K_P
    (0.05, 99.9, math.sqrt(1 - 1e-3 * 9.99 + 1e-6 * 99.9**2)),  # 1 - rho = 5e-6: printed with its digits
])
def test_second_order_message_shows_a_stable_radius_below_one(zeta, omega_n, rho):
    s = stability("second_order", DT, K_P=[omega_n**2] * 4, K_D=[2 * zeta * omega_n] * 4)
    assert s.stable and not s.marginal
    assert s.spectral_radius == pytest.approx(rho, abs=1e-12)
    printed, relation, gap = _printed_radius(s.message)
    assert printed < 1.0 and s.message.endswith("< 1, stable")
    if relation is not None:
        assert relation == "1 - rho" and gap == pytest.approx(1 - rho, rel=0.01)


def test_second_order_message_is_marginal_on_the_unit_circle():
    # zeta = 0.05, omega_n = 100 rad/s, dt = 1 ms: det A = 1 - 0.01 + 0.01 = 1, the pair on |z| = 1
    s = stability("second_order", DT, K_P=[1e4] * 4, K_D=[10.0] * 4)
    assert not s.stable and s.marginal
    assert s.spectral_radius == pytest.approx(1.0, abs=1e-13)
    assert "marginal at this precision" in s.message and "< 1" not in s.message and "stable" not in s.message


def test_second_order_message_shows_an_unstable_radius_above_one():
    # zeta = 0.05, omega_n = 105 rad/s: |z|^2 = 1 - 0.0105 + 0.011025 = 1.000525
    s = stability("second_order", DT, K_P=[105.0**2] * 4, K_D=[10.5] * 4)
    assert not s.stable and not s.marginal
    assert s.spectral_radius == pytest.approx(math.sqrt(1.000525), abs=1e-12)
    printed, relation, gap = _printed_radius(s.message)
    assert printed > 1.0 and relation == "rho - 1" and gap == pytest.approx(math.sqrt(1.000525) - 1, rel=0.01)
    assert "> 1: unstable" in s.message
    far = stability("second_order", DT, K_P=[300.0**2] * 4, K_D=[30.0] * 4)
    assert _printed_radius(far.message)[0] > 1.0 and "> 1: unstable" in far.message
