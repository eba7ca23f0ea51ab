"""Robust control law (report section 6): the compiled law against a numpy reference, the Lyapunov
solution, the design helpers, bad gains."""

import numpy as np
import pytest
from states import random_states

from scara import Scara, ScaraParameters, ScaraValueError
from scara.control import robust
from scara.loop_interface import REF_Q, REF_QD, REF_QDD


def _lyapunov_kron(K_P, K_D, P):
    """Q of H^T Q + Q H = -P by the Kronecker form (independent of scipy's solver)."""
    H = np.block([[np.zeros((4, 4)), np.eye(4)], [-np.diag(K_P), -np.diag(K_D)]])
    M = np.kron(np.eye(8), H.T) + np.kron(H.T, np.eye(8))
    return H, np.linalg.solve(M, -P.reshape(-1, order="F")).reshape((8, 8), order="F")


def _reference_torque(robot, gains, q, qd, ref):
    """u = diag(B) y + diag(C) qd + g with the unit-vector w, written from the formula."""
    _, Q = _lyapunov_kron(np.array(gains.K_P), np.array(gains.K_D), np.diag(gains.P))
    e, ed = ref[REF_Q : REF_Q + 4] - q, ref[REF_QD : REF_QD + 4] - qd
    z = Q[4:, :] @ np.concatenate([e, ed])
    nz = np.linalg.norm(z)
    w = gains.rho * z / nz if nz >= gains.epsilon else gains.rho / gains.epsilon * z
    y = ref[REF_QDD : REF_QDD + 4] + np.array(gains.K_D) * ed + np.array(gains.K_P) * e + w
    return np.diag(robot.inertia(q)) * y + np.diag(robot.coriolis(q, qd)) * qd + robot.gravity(q)


@pytest.mark.parametrize("epsilon", [1e-6, 1e-3, 1e3])  # outside the layer, mixed, inside
def test_law_matches_numpy_reference(epsilon):
    robot = Scara()
    gains = robust.Gains(K_P=(90.0, 110.0, 100.0, 80.0), K_D=(19.0, 21.0, 20.0, 18.0), rho=7.0, epsilon=epsilon,
                         P=(1, 2, 1, 3, 1, 1, 2, 1))
    c = robust.controller(gains)
    q, qd, qdd = random_states(40, seed=61)
    rng = np.random.default_rng(62)
    work, tau, h = np.zeros(c.work_size), np.zeros(4), np.zeros(6)
    inside = 0
    for k in range(40):
        ref = np.zeros(24)
        ref[REF_Q : REF_Q + 4] = q[k] + rng.normal(0, 0.02, 4)
        ref[REF_QD : REF_QD + 4] = qd[k] + rng.normal(0, 0.05, 4)
        ref[REF_QDD : REF_QDD + 4] = qdd[k]
        robust.robust_law(0.0, 1e-3, q[k], qd[k], ref, h, c.gains, c.model, c.state0, work, tau)
        expected = _reference_torque(robot, gains, q[k], qd[k], ref)
        assert np.allclose(tau, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())
        inside += np.linalg.norm(work[44:48]) < epsilon
    assert inside == {1e-6: 0, 1e3: 40}.get(epsilon, inside)


def test_lyapunov_solution():
    gains = robust.Gains(K_P=(50.0, 100.0, 150.0, 200.0), K_D=(10.0, 20.0, 25.0, 30.0), P=(1, 2, 3, 4, 5, 6, 7, 8))
    H, P, Q = robust.lyapunov(gains)
    assert np.abs(H.T @ Q + Q @ H + P).max() < 1e-12 * np.abs(Q).max() * np.abs(H).max()
    assert np.allclose(Q, Q.T) and np.linalg.eigvalsh(Q)[0] > 0
    _, Qk = _lyapunov_kron(np.array(gains.K_P), np.array(gains.K_D), P)
    assert np.allclose(Q, Qk, rtol=1e-10, atol=1e-14)
    c = robust.controller(gains)  # D^T Q flattened into the gains
    assert np.array_equal(c.gains[robust.G_DTQ:].reshape(4, 8), Q[4:, :])


def test_per_joint_closed_form():
    """With diagonal gains each joint has its own 2x2 Lyapunov equation: q12 = p/(2 kp), q22 = (p + 2 q12)/(2 kd)."""
    _, _, Q = robust.lyapunov(robust.Gains(K_P=100.0, K_D=20.0, P=1.0))
    assert np.allclose(np.diag(Q[:4, 4:]), 1 / 200) and np.allclose(np.diag(Q[4:, 4:]), (1 + 2 / 200) / 40)
    _, _, Q = robust.lyapunov(robust.Gains())  # the default P: 100 on e, 1 on ed
    assert np.allclose(np.diag(Q[:4, 4:]), 0.5) and np.allclose(np.diag(Q[4:, 4:]), 0.05)


def test_error_bound_formula():
    g = robust.Gains()
    _, _, Q = robust.lyapunov(g)
    lq = np.linalg.eigvalsh(Q)
    eps = np.array([1e-4, 1e-2])
    assert np.allclose(robust.error_bound(eps, g), np.sqrt(lq[-1] / lq[0] * g.rho * eps / 2.0))
    assert robust.error_bound(1e-3, g, eta_max=g.rho / 2) == pytest.approx(robust.error_bound(1e-3, g) / 2)


def test_rho_bound_of_the_diagonal_model():
    """Neglecting b12 makes B^-1 B_hat reach eigenvalues far above 2: alpha >= spectral radius > 1, no rho is
    guaranteed by the textbook's condition. With the full model only the payload is unknown: alpha < 1."""
    from scara.sim import joint_reference

    _, ref = joint_reference(dt=1e-2)
    plant = ScaraParameters().with_payload(4.0)
    diag = robust.rho_bound(ref, plant)
    assert diag.radius > 1 and diag.alpha >= diag.radius and np.isinf(diag.rho_book)
    full = robust.rho_bound(ref, plant, diagonal=False)
    assert full.alpha < 1 and np.isfinite(full.rho_book) and full.rho_path < full.rho_book
    assert full.Phi == pytest.approx(4.0 * plant.g0, rel=0.05)  # the payload's weight dominates n - n_hat


def test_epsilon_min_formula():
    g = robust.Gains(rho=10.0, K_D=20.0, K_P=100.0, P=1.0)
    q22 = (1 + 2 / 200) / 40
    assert robust.epsilon_min(g, 1e-3) == pytest.approx(10.0 * q22 * 1e-3 / (2 - 20e-3))
    assert robust.epsilon_min(robust.Gains(K_D=3000.0), 1e-3) == np.inf


@pytest.mark.parametrize(
    "field, value",
    [("K_P", -1.0), ("K_D", float("nan")), ("K_D", (1.0, 2.0)), ("rho", 0.0), ("rho", float("inf")),
     ("epsilon", 0.0), ("epsilon", -1e-3), ("P", (1.0, 2.0, 3.0)), ("K_P", "big")],
)
def test_bad_gains_name_the_field(field, value):
    with pytest.raises(ScaraValueError, match=field):
        robust.Gains(**{field: value})


def test_bad_controller_arguments():
    with pytest.raises(ScaraValueError, match="gains"):
        robust.controller(gains={"K_P": 1.0})
    with pytest.raises(ScaraValueError, match="model"):
        robust.controller(model=np.zeros(27))
    with pytest.raises(ScaraValueError, match="epsilon"):
        robust.error_bound(0.0)
