"""The motion-control chapter's claims as numbers: PD + gravity's Lyapunov function and LaSalle, the payload
offsets, computed torque's linear error dynamics (joint and operational space) and the sampled-time limit."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara import Scara, ScaraValueError
from scara.control import computed_torque, operational_space, pd_gravity, sampled_gains
from scara.errors import SimulationDiverged
from scara.experiments import FRICTION
from scara.experiments import motion_control as mc
from scara.lti import initial_response
from scara.sim import COULOMB_SPEED, Plant, joint_reference, simulate

DT = 1e-3


@pytest.fixture(scope="module")
def pd_run():
    """PD + gravity, exact gravity model, no friction, from rest to the default set point (3 s)."""
    return mc.set_point("pd_gravity", duration=3.0)


# ------------------------------------------------------------------ the sampled-time limit
@pytest.mark.parametrize("K_P, K_D, dt", [(400.0, 40.0, 1e-3), (9e5, 1900.0, 1e-3), (2.5e5, 300.0, 2e-3)])
def test_sampled_error_model_is_python_controls_c2d(K_P, K_D, dt):
    """The exact discrete model equals python-control's zero-order-hold c2d of the double integrator, with the
    loop closed by the held command, to round-off."""
    import control

    d = control.c2d(control.ss([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], np.eye(2), np.zeros((2, 1))), dt, "zoh")
    Phi = np.asarray(d.A) - np.asarray(d.B) @ np.array([[K_P, K_D]])
    m = sampled_gains.sampled_error_model(K_P, K_D, dt)
    np.testing.assert_allclose(m.A, Phi, rtol=1e-12, atol=1e-15)
    assert m.dt == dt and m.isdtime()
    rho = np.max(np.abs(np.linalg.eigvals(Phi)))
    assert sampled_gains.spectral_radius(K_P, K_D, dt) == pytest.approx(rho, rel=1e-12)


@pytest.mark.parametrize("zeta", [0.1, 0.3, 0.5, 0.7, 1.0, 2.0])
def test_max_stable_omega_is_where_the_spectral_radius_reaches_one(zeta):
    """The closed form: spectral radius < 1 just below the limit, > 1 just above (0.1 % either side)."""
    w = sampled_gains.max_stable_omega(zeta, DT)
    assert w == pytest.approx(min(1.0 / zeta, 4.0 * zeta) / DT)
    for f, stable in ((0.999, True), (1.001, False)):
        rho = sampled_gains.spectral_radius((f * w) ** 2, 2 * zeta * f * w, DT)
        assert (rho < 1.0) == stable, (f, rho)


@settings(max_examples=200, deadline=None)
@given(st.floats(1e-2, 1e7), st.floats(1e-2, 1e4), st.sampled_from([1e-4, 1e-3, 5e-3]))
def test_the_stability_region_is_jurys(K_P, K_D, dt):
    """Any gains (not only K_P = omega^2, K_D = 2 zeta omega): spectral radius < 1 exactly when K_D dt < 2 and
    K_P dt < 2 K_D (away from the boundary by 1e-6 relative, where round-off decides)."""
    a, b = K_P * dt, K_D * dt
    margin = min(abs(b - 2.0) / 2.0, abs(a - 2 * K_D) / (2 * K_D))
    if margin < 1e-6:
        return
    rho = sampled_gains.spectral_radius(K_P, K_D, dt)
    assert (rho < 1.0) == (b < 2.0 and a < 2 * K_D), (rho, a, b)


def _standing_reference(duration):
    """A reference at rest at the report path's start: q_d and x_d its first row's, no rates."""
    n = int(round(duration / DT)) + 1
    _, ref = joint_reference(DT, DT)
    ref = np.repeat(ref[:1], n, axis=0)
    for offset in (4, 8, 16, 20):  # qd_d, qdd_d, xd_d, xdd_d
        ref[:, offset : offset + 4] = 0.0
    return np.arange(n) * DT, ref


def _constant_run(omega_n, zeta, e0, duration):
    """Computed torque, exact model, standing reference at the path's start, released at rest from ``e0``."""
    t, ref = _standing_reference(duration)
    ctrl = computed_torque.controller(computed_torque.Gains(K_P=omega_n**2, K_D=2 * zeta * omega_n))
    return simulate(ctrl, Plant(), reference=(t, ref), duration=duration, q0=ref[0, :4] - e0, qd0=np.zeros(4))


@pytest.mark.parametrize("zeta", [1.0, 0.3])
def test_the_engine_converges_below_the_limit_and_diverges_above(zeta):
    """At 0.95 x the limit the error decays like the spectral radius rho^k (envelope within 10 e0 rho^k, the
    transient's constant; plus round-off); at 1.05 x it grows until the engine stops the run, by rho(1.05 x)
    per sample. The engine's plant differs from the double integrator only through B and C changing within a
    sample while the law holds their values at t_k: a relative gain change of ``B(q_k+1)^-1 B(q_k) - I``, whose
    entries stay below 1e-3 in the converging run (asserted; a few 1e-3 in the diverging one before it stops),
    so the 5 % margin either side is far outside it; the measured growth (envelope over 10 samples, joint 3,
    whose inertia is constant) is within 1e-3 of rho."""
    e0 = np.full(4, 1e-3)
    w = sampled_gains.max_stable_omega(zeta, DT)
    rho = sampled_gains.spectral_radius((0.95 * w) ** 2, 2 * zeta * 0.95 * w, DT)
    r = _constant_run(0.95 * w, zeta, e0, 0.5)
    late = np.abs(r.joint_error[-50:]).max()
    assert late <= 10 * 1e-3 * rho ** (len(r.t) - 50) + 1e-12
    B = Scara().inertia(r.q)
    assert np.abs(np.linalg.solve(B[1:], B[:-1]) - np.eye(4)).max() <= 1e-3
    with pytest.raises(SimulationDiverged, match="diverged") as err:
        _constant_run(1.05 * w, zeta, e0, 0.5)
    e = np.abs(err.value.result.joint_error[:, 2])
    k, a, m = len(e), len(e) // 3, 10
    growth = (e[k - m :].max() / e[a : a + m].max()) ** (1.0 / (k - m - a))
    assert growth == pytest.approx(sampled_gains.spectral_radius((1.05 * w) ** 2, 2 * zeta * 1.05 * w, DT), rel=1e-3)


# ------------------------------------------------------------------ PD + gravity: Lyapunov and LaSalle
def test_energy_balance_of_pd_gravity_holds_to_the_hold_correction(pd_run):
    """V(t) - V(0) = -D(t) in continuous time. The held torque lags the law by dt/2 on average, which feeds back
    ``r1 = (dt/2) int qd^T K_P qd dt + (dt/4) qd^T K_D qd`` to first order in dt; the rest is of relative order
    omega dt = 2 % (asserted within 5 %). RK4's error (1e-13) and the trapezoid's (dt^2) are far below."""
    r = pd_run
    g = pd_gravity.Gains()
    V = pd_gravity.lyapunov(r.q, r.qd, r.q_d[0], g)
    D = pd_gravity.dissipation(r.t, r.qd, g)
    P = np.einsum("ni,i,ni->n", r.qd, np.array(g.K_P), r.qd)
    Q = np.einsum("ni,i,ni->n", r.qd, np.array(g.K_D), r.qd)
    r1 = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * DT)]) * DT / 2 + DT / 4 * Q
    residual = V - V[0] + D
    assert np.abs(residual - r1).max() <= 0.05 * np.abs(r1).max()
    assert np.abs(r1).max() <= 0.01 * D[-1]  # the balance itself holds to 1 % of the energy dissipated


def test_friction_only_adds_dissipation():
    """With the book's joint friction the balance gains the friction's work ``F = int qd^T tau_f dt``:
    V(t) - V(0) + D(t) + F(t) = r1 to the same 5 %. F (3.9 J here) is larger than that tolerance (0.15 J),
    so the balance sees it; the smooth Coulomb term has no stiction and the error still vanishes."""
    r = mc.set_point("pd_gravity", duration=3.0, friction=True)
    g = pd_gravity.Gains()
    V = pd_gravity.lyapunov(r.q, r.qd, r.q_d[0], g)
    D = pd_gravity.dissipation(r.t, r.qd, g)
    tau_f = np.array(FRICTION["viscous"]) * r.qd + np.array(FRICTION["coulomb"]) * np.tanh(r.qd / COULOMB_SPEED)
    pf = np.einsum("ni,ni->n", r.qd, tau_f)
    F = np.concatenate([[0.0], np.cumsum(0.5 * (pf[1:] + pf[:-1]) * DT)])
    P = np.einsum("ni,i,ni->n", r.qd, np.array(g.K_P), r.qd)
    Q = np.einsum("ni,i,ni->n", r.qd, np.array(g.K_D), r.qd)
    r1 = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * DT)]) * DT / 2 + DT / 4 * Q
    tolerance = 0.05 * np.abs(r1).max()
    assert np.abs(V - V[0] + D + F - r1).max() <= tolerance < F[-1]
    assert np.abs(r.joint_error[-1]).max() <= 1e-10


def test_lyapunov_function_never_increases_beyond_the_hold_excess(pd_run):
    """Per sample, V_{k+1} - V_k = -dt qd^T K_D qd - (dt^2 / 2) qd^T K_D qdd + (dt^2 / 2) qd^T K_P qd + O(dt^3);
    maximised over qd this is at most ``(dt^3 / 16) qdd^T K_D qdd`` (the K_P term, omega dt / 4 = 0.5 % of the
    damping, is absorbed; 25 % margin for the higher orders), plus round-off of V (1e-12 V(0))."""
    r = pd_run
    g = pd_gravity.Gains()
    V = pd_gravity.lyapunov(r.q, r.qd, r.q_d[0], g)
    qdd = np.diff(r.qd, axis=0) / DT
    excess = DT**3 / 16 * np.einsum("ni,i,ni->n", qdd, np.array(g.K_D), qdd)
    assert np.all(np.diff(V) <= 1.25 * excess + 1e-12 * V[0])
    assert V[-1] <= 1e-12 * V[0]


def test_lasalle_set_point_error_vanishes_with_exact_gravity(pd_run):
    """With an exact gravity model the set-point error goes to zero (LaSalle): after 3 s, 45 time constants of
    the slowest pole (-14.9 rad/s, joint 1 taken alone at the goal), nothing is left above round-off."""
    e = pd_run.joint_error
    assert np.abs(e[0]).max() == pytest.approx(0.5)
    assert np.abs(e[-1]).max() <= 1e-10
    assert np.abs(pd_run.qd[-1]).max() <= 1e-9


# ------------------------------------------------------------------ the unknown payload
@pytest.mark.parametrize("controller", ["pd_gravity", "computed_torque"])
def test_payload_offset_matches_the_engines_settled_error(controller):
    """Standing at the set point with 4 kg the model does not know, the height sags to the formula. The
    transient decays like exp(-13.6 t) for both laws (poles -13.6 +- 9.3j: B_33 K_D / (B_33 + m_p) / 2 and
    K_D,3 / (B_33 + m_p) / 2), amplitude at most 2 e_ss; after 2 s that is 2 e_ss exp(-27) ~ 4e-12 e_ss.
    Computed torque's formula neglects B_13 = B_23 = 6.3e-3 kg m (the rotor of motor 3), a relative 2.2e-6:
    the height is asserted to 1e-5 relative."""
    goal = mc.start_configuration()
    r = mc.set_point(controller, q_start=goal, q_goal=goal, payload=4.0, duration=2.0)
    predicted = mc.payload_offset(controller, 4.0)
    assert r.joint_error[-1, 2] == pytest.approx(predicted, rel=1e-5)
    assert predicted == pytest.approx(0.0115, rel=0.01)  # the 11.5 mm of the chapters
    others = np.abs(r.joint_error[-1, [0, 1, 3]])
    if controller == "pd_gravity":  # gravity acts on joint 3 alone: the others return to the goal once the
        assert others.max() <= 1e-9  # sag's transient, felt through B_13 and B_23, has decayed (exp(-20) after 2 s)
    else:  # B K_P e = [0, 0, m_p g0, 0] in full, through the rotor coupling B_13, B_23
        robot = Scara()
        w = np.array([0.0, 0.0, 4.0 * robot.params.g0, 0.0])
        full = np.linalg.solve(robot.inertia(goal), w) / computed_torque.Gains().K_P[2]
        np.testing.assert_allclose(r.joint_error[-1], full, rtol=1e-4)
        assert full[2] * robot.inertia(goal)[2, 2] / (w[2] / computed_torque.Gains().K_P[2]) - 1 < 3e-6


def test_payload_offset_in_operational_space():
    """Computed torque in operational space sags by the same height (z = d3): its formula is joint space's."""
    t, ref = _standing_reference(2.0)
    r = simulate(operational_space.controller(), Plant(payload=4.0), reference=(t, ref), duration=2.0)
    predicted = mc.payload_offset("operational_space", 4.0)
    assert predicted == mc.payload_offset("computed_torque", 4.0)
    assert r.e[-1, 2] == pytest.approx(predicted, rel=1e-5)


# ------------------------------------------------------------------ computed torque: the error response
def _hold_correction(omega_n, zeta, t, e0):
    """First-order effect of the hold: the staircase command lags the continuous one by (t - t_k) < dt, on
    average dt / 2, so the difference d obeys d'' + K_D d' + K_P d = -(dt/2) u' with u = e'' and
    e''' = K_D K_P e + (K_D^2 - K_P) e' (from the homogeneous error ODE)."""
    K_P, K_D = omega_n**2, 2 * zeta * omega_n
    from scara.lti import StateModel

    A = np.array([[0, 1, 0, 0], [-K_P, -K_D, -DT / 2 * K_D * K_P, -DT / 2 * (K_D**2 - K_P)],
                  [0, 0, 0, 1], [0, 0, -K_P, -K_D]], dtype=float)
    m = StateModel(A, np.array([[1.0, 0, 0, 0]]))
    return np.stack([initial_response(m, t, [0.0, 0.0, e, 0.0]) for e in e0], axis=1)


@pytest.mark.parametrize("space", ["joint", "operational"])
@pytest.mark.parametrize("omega_n, zeta", [(20.0, 1.0), (50.0, 0.5)])
def test_error_response_matches_the_linear_prediction(space, omega_n, zeta):
    """The error follows the continuous prediction up to the hold's first-order correction d (its peak is
    0.19 omega_n dt |e0| at zeta = 1, 0.30 at zeta = 0.5: 0.4 % of e0 at the defaults; asserted: the error is
    within omega_n dt |e0| / 2 of the prediction). What is left after the correction is of relative order
    omega_n dt = 2-5 % of d (the next order in dt) plus the plant's change within a sample (below 1e-3 of
    the gains); asserted within 10 % of d."""
    r, predicted = mc.error_response(omega_n=omega_n, zeta=zeta, duration=0.5, space=space)
    e = r.joint_error if space == "joint" else r.e
    e0 = np.array(mc.ERROR_JOINT if space == "joint" else mc.ERROR_TASK)
    np.testing.assert_allclose(predicted[0], e0)
    np.testing.assert_allclose(e[0], e0, atol=1e-12)
    d = _hold_correction(omega_n, zeta, r.t, e0)
    scale = np.abs(e0)
    assert np.all(np.abs(e - predicted).max(axis=0) <= omega_n * DT / 2 * scale)
    assert np.all(np.abs(e - predicted - d).max(axis=0) <= 0.1 * np.abs(d).max(axis=0))


def test_operational_space_axes_are_decoupled():
    """An initial error on the x axis alone: x follows its own second-order response, y, z and phi stay at
    their goal to the hold's and the nonlinear terms' order (below 1e-3 of the x error)."""
    e0 = (0.02, 0.0, 0.0, 0.0)
    r, predicted = mc.error_response(e0=e0, duration=0.5, space="operational")
    assert np.abs(r.e[:, 1:]).max() <= 1e-3 * 0.02
    assert np.abs(r.e[:, 0] - predicted[:, 0]).max() <= 20.0 * DT / 2 * 0.02


def test_operational_space_error_poles_are_the_double_pole():
    np.testing.assert_allclose(operational_space.error_poles(), -20.0, atol=1e-6)
    poles = operational_space.error_poles(operational_space.Gains(K_P=(400.0, 100.0, 400.0, 400.0), K_D=40.0))
    np.testing.assert_allclose(np.sort(poles[1].real), [-20 - np.sqrt(300), -20 + np.sqrt(300)])


@pytest.mark.parametrize("theta2", [0.0, 5e-4, -5e-4, np.pi])
def test_operational_space_stops_at_a_singular_jacobian(theta2):
    """Started with the elbow straight or folded, or within SINGULAR_SIN of it, the law returns NaN torques and
    the engine stops at once with the loop's status, instead of commanding unbounded torques."""
    t, ref = joint_reference(DT, 0.1)
    q0 = ref[0, :4].copy()
    q0[1] = theta2
    with pytest.raises(SimulationDiverged, match="non-finite torque") as err:
        simulate(operational_space.controller(), reference=(t, ref), duration=0.1, q0=q0)
    assert err.value.time == 0.0


def test_path_tracking_in_operational_space_matches_joint_space():
    """On the report's path with an exact model both computed-torque laws track to the hold's accuracy (a few
    um) and agree; PD + gravity lags by more (its error is driven by B qdd_d + C qd)."""
    rows = {c: np.abs(mc.path_tracking(c, duration=5.0).e[:, :3]).max() for c in mc.PATH_CONTROLLERS}
    assert rows["operational_space"] <= 2e-5 and rows["computed_torque"] <= 2e-5
    assert rows["pd_gravity"] > 5 * rows["computed_torque"]


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize("call, match", [
    (lambda: sampled_gains.sampled_error_model(-1.0, 40.0, DT), "K_P"),
    (lambda: sampled_gains.spectral_radius(400.0, True, DT), "K_D"),
    (lambda: sampled_gains.max_stable_omega(1.0, "0.001"), "dt"),
    (lambda: sampled_gains.max_stable_omega(0.0, DT), "zeta"),
    (lambda: operational_space.Gains(K_P=(1.0, 2.0)), "K_P"),
    (lambda: operational_space.Gains(K_D=0.0), "K_D"),
    (lambda: operational_space.controller(computed_torque.Gains()), "gains"),
    (lambda: operational_space.error_poles("fast"), "gains"),
    (lambda: pd_gravity.lyapunov(np.zeros((3, 4)), np.zeros((2, 4)), np.zeros(4)), "q and qd"),
    (lambda: pd_gravity.lyapunov(np.zeros(4), np.zeros(4), np.zeros(3)), "q_goal"),
    (lambda: pd_gravity.lyapunov(np.zeros(4), np.zeros(4), np.zeros(4), params="book"), "params"),
    (lambda: pd_gravity.dissipation([0.0, 0.0], np.zeros((2, 4))), "t must be increasing"),
    (lambda: pd_gravity.dissipation([0.0, 1.0], np.zeros((3, 4))), "qd"),
    (lambda: mc.set_point("robust"), "controller"),
    (lambda: mc.set_point(q_start=(0.0, 1.0)), "q_start"),
    (lambda: mc.set_point(q_goal="home"), "q_goal"),
    (lambda: mc.set_point(payload=-1.0), "payload"),
    (lambda: mc.set_point(friction=1), "friction"),
    (lambda: mc.set_point(duration=0.0105), "duration"),
    (lambda: mc.set_point(gains=operational_space.Gains()), "gains"),
    (lambda: mc.path_tracking("pid"), "controller"),
    (lambda: mc.set_point("computed_torque", gains=computed_torque.Gains(K_P=1e6, K_D=400.0)), "K_P.*unstable"),
    (lambda: mc.path_tracking("operational_space", gains=operational_space.Gains(K_D=2500.0)), "K_D.*unstable"),
    (lambda: sampled_gains.continuous_error_model(400.0, "40"), "K_D"),
    (lambda: mc.start_configuration(robot=1.0), "robot"),
    (lambda: mc.path_tracking(duration=31.0), "duration"),
    (lambda: mc.error_response(omega_n=1000.0), "omega_n"),
    (lambda: mc.error_response(zeta=-1.0), "zeta"),
    (lambda: mc.error_response(e0=(0.1, 0.1)), "e0"),
    (lambda: mc.error_response(space="task"), "space"),
    (lambda: mc.error_response(dt=0.0), "dt"),
    (lambda: mc.payload_offset("robust"), "controller"),
    (lambda: mc.payload_offset("pd_gravity", payload="4"), "payload"),
    (lambda: mc.set_point(robot="scara"), "robot"),
])
def test_bad_input_is_refused_naming_the_argument(call, match):
    with pytest.raises(ScaraValueError, match=match):
        call()
