"""Dynamics against independent checks: SPD inertia, skew symmetry, energy and power balance."""

import numpy as np
import pytest
from hypothesis import given, settings
from scipy.integrate import solve_ivp
from states import joint_positions, joint_rates, parameter_sets, random_states

from scara import Scara, ScaraParameters, ScaraValueError

H = 1e-6


@settings(max_examples=50, deadline=None)
@given(params=parameter_sets(), q=joint_positions)
def test_inertia_symmetric_positive_definite(params, q):
    B = Scara(params).inertia(q)
    assert np.array_equal(B, B.T)
    assert np.linalg.eigvalsh(B).min() > 0


def test_inertia_positive_definite_over_many_states(robot):
    q, _, _ = random_states(2000, seed=10)
    eig = np.linalg.eigvalsh(robot.inertia(q))
    assert eig.min() > 1e-3  # smallest eigenvalue is the wrist's I_l4 + I_m4 k_r4^2 scale (kg m^2)


@settings(max_examples=50, deadline=None)
@given(params=parameter_sets(), q=joint_positions, qd=joint_rates)
def test_bdot_minus_2c_is_skew_symmetric(params, q, qd):
    robot = Scara(params)
    Bdot = (robot.inertia(q + H * qd) - robot.inertia(q - H * qd)) / (2 * H)
    N = Bdot - 2 * robot.coriolis(q, qd)
    scale = np.abs(robot.inertia(q)).max() * (1 + np.abs(qd).max())
    # central-difference error of Bdot ~ h^2 scale; round-off ~ eps scale / h ~ 2e-10 scale
    assert np.abs(N + N.T).max() < 1e-8 * scale


@settings(max_examples=50, deadline=None)
@given(params=parameter_sets(), q=joint_positions, qd=joint_rates, tau=joint_rates)
def test_power_balance(params, q, qd, tau):
    """dE/dt = qd . tau along the motion the forward dynamics gives (E from the energy functions)."""
    robot = Scara(params)
    tau = 10 * tau
    qdd = robot.forward_dynamics(q, qd, tau)

    def energy(s):
        return robot.kinetic_energy(q + s * qd, qd + s * qdd) + robot.potential_energy(q + s * qd)

    dE = (energy(H) - energy(-H)) / (2 * H)
    scale = abs(qd @ tau) + robot.kinetic_energy(q, qd) * (1 + np.abs(qd).max()) + np.abs(qd * robot.gravity(q)).sum()
    assert dE == pytest.approx(qd @ tau, abs=1e-7 * max(scale, 1.0))


def test_energy_matches_inertia(robot):
    q, qd, _ = random_states(100, seed=11)
    T = robot.kinetic_energy(q, qd)
    assert np.abs(T - 0.5 * np.einsum("ni,nij,nj->n", qd, robot.inertia(q), qd)).max() < 1e-12 * T.max()


def _free_motion(params, duration, q0, qd0):
    robot = Scara(params)

    def rhs(t, x):
        return np.concatenate([x[4:], robot.forward_dynamics(x[:4], x[4:], np.zeros(4))])

    sol = solve_ivp(rhs, (0, duration), np.concatenate([q0, qd0]), method="DOP853", rtol=1e-12, atol=1e-12,
                    dense_output=False, t_eval=np.linspace(0, duration, 501))
    assert sol.success
    q, qd = sol.y[:4].T, sol.y[4:].T
    return robot.kinetic_energy(q, qd), robot.potential_energy(q), qd


@pytest.mark.parametrize("g0", [9.81, 0.0])
def test_energy_conserved_in_free_motion(g0):
    """tau = 0 for 5 s: T + U stays constant to 1e-8 of the energy exchanged."""
    params = ScaraParameters(g0=g0)
    T, U, qd = _free_motion(params, 5.0, np.array([0.3, 1.2, 0.5, -0.4]), np.array([1.5, -2.0, 0.3, 3.0]))
    E = T + U
    scale = T.max() + np.ptp(U)  # energy in play; T + U itself has an arbitrary zero
    assert np.ptp(qd[:, 1]) > 0.5  # the arm's coupling really moves energy between the joints
    assert np.abs(E - E[0]).max() / scale < 1e-8


def test_inverse_forward_dynamics_round_trip(robot):
    q, qd, qdd = random_states(300, seed=12)
    tau = robot.inverse_dynamics(q, qd, qdd)
    assert np.abs(robot.forward_dynamics(q, qd, tau) - qdd).max() < 1e-10


def test_gravity_only_on_the_vertical_axis(robot):
    q, _, _ = random_states(50, seed=13)
    p = robot.params
    g = robot.gravity(q)
    assert np.all(g[:, [0, 1, 3]] == 0)
    assert g[:, 2] == pytest.approx(np.full(50, (p.m_l[2] + p.m_l[3] + p.m_m[2] + p.m_m[3]) * p.g0))


def test_payload_adds_to_the_stage():
    base = Scara()
    loaded = Scara(base.params.with_payload(4.0))
    q = np.array([0.1, 0.9, 0.5, 0.0])
    assert loaded.gravity(q)[2] - base.gravity(q)[2] == pytest.approx(4.0 * 9.81)
    assert loaded.inertia(q)[2, 2] - base.inertia(q)[2, 2] == pytest.approx(4.0)
    a1, a2 = base.params.a1, base.params.a2
    expected = 4.0 * (a1**2 + a2**2 + 2 * a1 * a2 * np.cos(0.9))
    assert loaded.inertia(q)[0, 0] - base.inertia(q)[0, 0] == pytest.approx(expected)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"a1": -0.5}, r"a1 must be >= 0.001 and <= 100 m, got -0.5"),
        ({"a2": float("nan")}, "a2 must be finite"),
        ({"g0": -9.81}, "g0 must be >= 0"),
        ({"m_l": (1.0, 2.0, 3.0)}, r"m_l must have shape \(4,\), got shape \(3,\)"),
        ({"I_m": (1.0, -2.0, 3.0, 4.0)}, r"I_m must be >= 0 .*entry \(1,\) is -2.0"),
        ({"k_r": (1.0, 0.0, 3.0, 4.0)}, r"k_r \(gear ratios\) must be non-zero"),
        ({"m_m": 5.0}, r"m_m must have shape \(4,\), got shape \(\)"),
        ({"l1": "long"}, "l1 must be a real number, got 'long'"),
        ({"m_l": "1234"}, "m_l must be an array of real numbers, got '1234'"),
    ],
)
def test_bad_parameters_name_the_field(kwargs, message):
    with pytest.raises(ScaraValueError, match=message):
        ScaraParameters(**kwargs)


def test_bad_state_names_the_argument(robot):
    with pytest.raises(ScaraValueError, match=r"qd must have shape \(\.\.\., 4\), got shape \(3,\)"):
        robot.coriolis(np.zeros(4), np.zeros(3))
    with pytest.raises(ScaraValueError, match=r"tau must be finite, got inf"):
        robot.forward_dynamics(np.zeros(4), np.zeros(4), [0, np.inf, 0, 0])
    with pytest.raises(ScaraValueError, match="params must be a ScaraParameters"):
        Scara({"a1": 0.5})
    with pytest.raises(ScaraValueError, match="payload must be >= 0 and <= 1e\\+06 kg, got -1"):
        robot.params.with_payload(-1)
