"""Impedance, direct force and parallel force/position control: the chapter's claims as numbers."""

import dataclasses

import numpy as np
import pytest

from scara import lti
from scara.control import force, impedance, parallel
from scara.errors import ScaraValueError
from scara.experiments import interaction as fc
from scara.loop_interface import REF_X
from scara.params import ScaraParameters
from scara.robot import Scara
from scara.sim import simulate
from scara.sim.contact import Plane

F_D = 40.0


def _crossing(t, f, level):
    """First time ``f`` reaches ``level``, linearly interpolated between samples."""
    k = int(np.argmax(f >= level))
    assert k > 0 and f[k] >= level
    return t[k - 1] + (level - f[k - 1]) / (f[k] - f[k - 1]) * (t[k] - t[k - 1])


def _rise_and_overshoot(t, f, final):
    return _crossing(t, f, 0.9 * final) - _crossing(t, f, 0.1 * final), 100.0 * (f.max() - final) / final


@pytest.fixture(scope="module")
def runs():
    return {
        "impedance": fc.impedance_control(duration=3.0),
        "position": fc.force_control("position", duration=5.0),
        "velocity": fc.force_control("velocity", duration=5.0),
        "position_payload": fc.force_control("position", payload=4.0, duration=5.0),
        "velocity_payload": fc.force_control("velocity", payload=4.0, duration=5.0),
    }


# --- impedance (Fig. 15) -----------------------------------------------------------------------------


def test_impedance_transient_matches_second_order_on_the_path(runs):
    """Fig. 15b: the first contact follows M_d s^2 + (K_D + D_e) s + K_P + K_e (rise time, overshoot within 10 %)."""
    r = runs["impedance"]
    pred = impedance.contact_step_info(Plane(), depth=0.01)  # the path starts 1 cm inside the plane
    f = r.extras["f_e"][:, 2]
    window = r.t < 0.6
    rise, overshoot = _rise_and_overshoot(r.t[window], f[window], pred["final"])
    assert rise == pytest.approx(pred["rise_time"], rel=0.10)
    assert overshoot == pytest.approx(pred["overshoot"], rel=0.10)
    assert 25 < pred["overshoot"] < 40  # the second-order behaviour is made visible on purpose


def test_impedance_step_on_a_held_reference_is_exactly_second_order():
    plane = fc.make_plane()
    x_d = fc.joint_reference(duration=0.01)[1][0, REF_X : REF_X + 4]
    r = fc.impedance_control(reference=fc.hold_reference(x_d, duration=2.0), duration=2.0)
    pred = impedance.contact_step_info(plane, depth=float(plane.penetration(x_d[:3])))
    f = r.extras["f_e"][:, 2]
    rise, overshoot = _rise_and_overshoot(r.t, f, pred["final"])
    assert rise == pytest.approx(pred["rise_time"], rel=0.02)
    assert overshoot == pytest.approx(pred["overshoot"], rel=0.02)
    # springs in series at rest: K_P K_e d / (K_P + K_e)
    assert f[-1] == pytest.approx(1000.0 * 5000.0 * 0.01 / 6000.0, rel=1e-3)


def test_impedance_tracks_the_free_directions(runs):
    """The plane is frictionless: x, y and phi follow the path exactly with an exact model."""
    e = runs["impedance"].e
    assert np.abs(e[:, [0, 1, 3]]).max() < 1e-4


def test_passive_impedance_dissipates_energy():
    """Constant reference inside the plane, start on the surface with a sideways kick: V never grows and
    its drop equals the energy the dampers took, int xd K_D xd + D_e delta_dot^2 dt."""
    gains = impedance.Gains()
    plane = fc.make_plane()
    ref = fc.joint_reference(duration=0.01)[1]
    x_d = ref[0, REF_X : REF_X + 4] + np.array([0.0, 0.0, 0.02, 0.0])
    q0 = fc.surface_start(ref, plane)
    qd0 = fc.joint_rates(q0, [0.15, -0.1, 0.0, 0.3])
    r = fc.impedance_control(reference=fc.hold_reference(x_d, duration=3.0), duration=3.0, q0=q0, qd0=qd0)
    xd = np.einsum("nij,nj->ni", Scara().analytic_jacobian(r.q), r.qd)
    V = impedance.closed_loop_energy(gains, x_d, r.x, xd, plane)
    assert np.max(np.diff(V)) <= 1e-6 * V[0]
    g = gains.as_array()
    in_contact = r.extras["f_e"][:, 2] > 0
    p_diss = xd**2 @ g[4:8] + plane.damping * xd[:, 2] ** 2 * in_contact
    dissipated = np.sum(0.5 * (p_diss[1:] + p_diss[:-1]) * np.diff(r.t))
    assert V[0] - V[-1] == pytest.approx(dissipated, rel=0.01)
    # it ends in the springs' equilibrium: reference d = 3 cm deep, plane compressed K_P d / (K_P + K_e)
    d, K_P, K_e = 0.03, 1000.0, plane.stiffness
    delta = K_P * d / (K_P + K_e)
    assert V[-1] == pytest.approx(0.5 * K_P * (d - delta) ** 2 + 0.5 * K_e * delta**2, rel=1e-3)


# --- direct force control (Figs. 16-17) ----------------------------------------------------------------


@pytest.mark.parametrize("loop", ["position", "velocity"])
def test_direct_schemes_settle_at_40_newton(runs, loop):
    r = runs[loop]
    f = r.extras["f_e"]
    settled = r.t >= 2.0
    assert np.abs(f[settled, 2] - F_D).max() < 0.005 * F_D
    assert np.all(f[:, :2] == 0.0)


@pytest.mark.parametrize("loop", ["position", "velocity"])
def test_linear_step_response_matches_the_simulation(runs, loop):
    r = runs[loop]
    T = r.t[r.t <= 2.0]
    y = lti.step_response(force.closed_loop(Plane(), loop), T) * F_D
    f = r.extras["f_e"][: len(T), 2]
    assert np.max(np.abs(f - y)) < 0.01 * F_D


def test_pure_gain_in_the_position_loop_leaves_the_predicted_error():
    """C_F = k_F alone: f_e = f_d k_F K_e / (1 + k_F K_e); the PI's integral removes that error."""
    kF = 4e-4
    r = fc.force_control("position", k_F=kF, k_I=0.0, duration=3.0)
    K_e = fc.make_plane().stiffness
    assert r.extras["f_e"][-1, 2] == pytest.approx(F_D * kF * K_e / (1 + kF * K_e), rel=1e-3)
    closed = force.closed_loop(Plane(), "position", force.PositionLoopGains(k_F=kF, k_I=0.0))
    assert lti.dc_gain(closed) == pytest.approx(kF * K_e / (1 + kF * K_e), rel=1e-9)


def test_unknown_payload_integral_action_where(runs):
    """4 kg the model ignores: the position loop's PI keeps zero error, the velocity loop's P does not."""
    fp = runs["position_payload"].extras["f_e"][-1, 2]
    fv = runs["velocity_payload"].extras["f_e"][-1, 2]
    assert abs(fp - F_D) < 0.005 * F_D
    predicted = force.payload_force_error(4.0)
    assert F_D - fv == pytest.approx(predicted, rel=0.01)
    assert predicted > 0.2 * F_D


def test_design_helpers_give_the_default_gains():
    kF, kI = force.design_pi(Plane(damping=0.0))
    d = force.PositionLoopGains()
    assert d.k_F == pytest.approx(kF, rel=0.01) and d.k_I == pytest.approx(kI, rel=0.02)
    poles = force.closed_loop_poles(Plane(damping=0.0), "position", force.PositionLoopGains(k_F=kF, k_I=kI))
    assert np.allclose(poles, -800.0 / 30.0, atol=0.5)  # a triple root, split only by round-off
    assert force.VelocityLoopGains().K_F == pytest.approx(force.design_velocity_gain(Plane(damping=0.0)))
    poles = force.closed_loop_poles(Plane(damping=0.0), "velocity")
    assert np.allclose(poles, -40.0, atol=1e-3)
    assert np.all(force.closed_loop_poles(Plane(), "velocity").real < 0)


# --- footnote 2: what a force reference alone does to the free directions --------------------------------


@pytest.mark.parametrize("loop", ["position", "velocity"])
def test_free_directions_stand_still_while_the_path_moves(runs, loop):
    r = runs[loop]
    assert np.abs(r.x[:, :2] - r.x[0, :2]).max() < 1e-6
    path = fc.force_control(loop, duration=30.0)
    assert np.abs(path.x[:, :2] - path.x[0, :2]).max() < 1e-6
    assert np.abs(path.e[:, :2]).max() > 0.4  # it never follows the path in the plane


def test_force_along_the_plane_makes_the_velocity_loop_drift():
    """A tangential f_d (refused by default) meets no resistance: x drifts at K_P K_F f_x / K_D."""
    with pytest.raises(ScaraValueError, match="along the plane"):
        fc.force_control("velocity", f_d=(2.0, 0.0, 40.0))
    r = fc.force_control("velocity", f_d=(2.0, 0.0, 40.0), check=False, duration=3.0)
    g = force.VelocityLoopGains()
    speed = np.polyfit(r.t[r.t > 1.0], r.x[r.t > 1.0, 0], 1)[0]
    assert speed == pytest.approx(g.K_P * g.K_F * 2.0 / g.K_D, rel=0.01)
    # the PI of the position loop integrates it: x_F, hence x, ramps too, at k_I f_x
    r = fc.force_control("position", f_d=(2.0, 0.0, 40.0), check=False, duration=3.0)
    speed = np.polyfit(r.t[r.t > 1.0], r.x[r.t > 1.0, 0], 1)[0]
    assert speed == pytest.approx(force.PositionLoopGains().k_I * 2.0, rel=0.01)


def test_unknown_payload_makes_the_velocity_loop_drift_along_the_plate():
    """With 4 kg the model ignores, the velocity loop slides along the frictionless plate at a steady rate.

    No tangential force acts (the plate has no friction and f_d has no tangential part): the cause is the
    task acceleration the core asks for to hold the weight, ``a = J_A B^-1 m_p g0 e_3``, which has parts
    along the plate because ``B`` couples joint 3 with joints 1 and 2; the velocity loop meets them with its
    damping alone, at ``xd = -M_d a / K_D``. The prediction neglects terms quadratic in the drift speed
    (1e-4 m/s) and is averaged over the drift's own slow change of configuration: 1e-3 relative covers both.
    """
    r = fc.force_control("velocity", payload=4.0, duration=30.0)
    assert np.abs(r.extras["f_e"][:, :2]).max() == 0.0
    moved = np.linalg.norm(r.x[-1, :2] - r.x[0, :2])
    assert 1.5e-3 < moved < 2.5e-3  # about 2 mm in 30 s
    late = r.t >= 5.0
    rate = np.polyfit(r.t[late], r.x[late], 1)[0]
    predicted = np.mean([force.payload_drift(q, 4.0) for q in r.q[late][::500]], axis=0)
    free = [0, 1, 3]
    assert rate[free] == pytest.approx(predicted[free], rel=1e-3)
    assert abs(rate[2]) < 1e-9 and predicted[2] == 0.0
    # the position loop meets the same a with its spring: a steady offset -M_d a / K_P from the start
    p = fc.force_control("position", payload=4.0, duration=5.0)
    g = force.PositionLoopGains()
    offset = -g.M_d * force.payload_task_acceleration(p.q[-1], 4.0) / g.K_P
    assert (p.x[-1] - p.x[0])[free] == pytest.approx(offset[free], rel=1e-4)
    assert np.abs(p.x[-1, :2] - p.x[0, :2]).max() < 5e-6


def test_payload_drift_comes_from_the_screw_rotor_coupling():
    """Without motor 3's rotor inertia (b_13 = b_23 = I_m3 k_r3 = 0) the payload no longer drifts the tip."""
    params = ScaraParameters()
    no_rotor = dataclasses.replace(params, I_m=(params.I_m[0], params.I_m[1], 0.0, params.I_m[3]))
    B = Scara(params).inertia(np.zeros(4))
    assert B[0, 2] == pytest.approx(params.I_m[2] * params.k_r[2]) and B[0, 2] > 0
    r = fc.force_control("velocity", payload=4.0, duration=10.0, robot=no_rotor)
    assert np.abs(r.x[:, [0, 1, 3]] - r.x[0, [0, 1, 3]]).max() < 1e-9
    assert np.abs(force.payload_drift(r.q[-1], 4.0, model=no_rotor)).max() < 1e-15
    assert np.abs(force.payload_drift(r.q[-1], 0.0)).max() == 0.0
    with pytest.raises(ScaraValueError, match="payload"):
        force.payload_drift(r.q[-1], -1.0)
    with pytest.raises(ScaraValueError, match="payload"):
        force.payload_task_acceleration(r.q[-1], True)
    with pytest.raises(ScaraValueError, match="q"):
        force.payload_drift((0.0, 1.0, 0.2), 4.0)


# --- parallel force/position control (Figs. 18-19) -----------------------------------------------------


@pytest.mark.parametrize("feedforward, max_error", [(False, 0.02), (True, 1e-4)])
def test_parallel_keeps_40_newton_and_tracks_the_path(feedforward, max_error):
    r = fc.parallel_force_position(feedforward=feedforward)
    f = r.extras["f_e"][:, 2]
    assert np.abs(f[r.t >= 2.0] - F_D).max() < 0.005 * F_D
    e_plane = np.linalg.norm(r.e[:, :2], axis=1)
    assert e_plane.max() < max_error
    if not feedforward:
        # a position loop lags a moving path by about K_D / K_P times its speed
        g = force.PositionLoopGains()
        speed = np.linalg.norm(r.extras["x_I"][:, :2] * 0 + np.gradient(r.x_d[:, :2], r.t, axis=0), axis=1)
        lag = e_plane[r.t > 2.0] / np.maximum(speed[r.t > 2.0], 1e-9)
        moving = speed[r.t > 2.0] > 0.05
        assert np.median(lag[moving]) == pytest.approx(g.K_D / g.K_P, rel=0.1)


def test_parallel_on_the_unprojected_path_fights_its_climb():
    """Asked to follow the path's 13.7 cm climb into the plane, the integrator lags by max|zd_d| / k_I."""
    r = fc.parallel_force_position(project=False)
    f = r.extras["f_e"][:, 2]
    zd = np.abs(r.x_d[:, 2] - np.roll(r.x_d[:, 2], 1))[1:].max() / r.dt
    assert np.abs(f[r.t >= 2.0] - F_D).max() == pytest.approx(zd / force.PositionLoopGains().k_I, rel=0.03)


# --- bad input --------------------------------------------------------------------------------------------


def test_bad_input_is_refused_with_names():
    with pytest.raises(ScaraValueError, match="K_e"):
        fc.impedance_control(K_e=0.0, duration=0.01)
    with pytest.raises(ScaraValueError, match=r"M_d\[2\].*singular"):
        fc.impedance_control(M_d=(10.0, 10.0, 0.0, 10.0), duration=0.01)
    with pytest.raises(ScaraValueError, match=r"M_d\[0\]"):
        force.controller("velocity", force.VelocityLoopGains(M_d=0.0))
    with pytest.raises(ScaraValueError, match="pulls away"):
        fc.force_control("position", f_d=(0.0, 0.0, -40.0))
    with pytest.raises(ScaraValueError, match="along the plane"):
        fc.parallel_force_position(f_d=(0.0, 3.0, 40.0))
    with pytest.raises(ScaraValueError, match="loop"):
        fc.force_control("torque")
    with pytest.raises(ScaraValueError, match="K_F"):
        fc.force_control("position", K_F=1e-4)
    with pytest.raises(ScaraValueError, match="k_I"):
        force.PositionLoopGains(k_I=-1.0).as_array()
    with pytest.raises(ScaraValueError, match="f_d"):
        force.controller("position", f_d=(1.0, 2.0))
    with pytest.raises(ScaraValueError, match="gains"):
        parallel.controller(gains=force.PositionLoopGains())


def test_controllers_run_in_the_engine_without_an_environment():
    """In free space the direct schemes see no force: the velocity loop moves towards f_d and keeps going."""
    c = force.controller("velocity")
    r = simulate(c, duration=0.5)
    g = force.VelocityLoopGains()
    assert r.qd[-1, 2] == pytest.approx(g.K_P * g.K_F * F_D / g.K_D, rel=0.01)


# --- dragging the tip (beyond the report) -----------------------------------------------------------------


def test_tip_drag_settles_between_the_springs_and_chunks_add_up():
    drag = fc.TipDrag()
    rest = drag.rest.copy()
    hand = np.array([0.8, 0.4])
    chunks = [drag.step(hand) for _ in range(50)]  # 2 s
    K_s, K_P = drag.spring, 1000.0
    assert drag.tip[:2] == pytest.approx((K_s * hand + K_P * rest[:2]) / (K_s + K_P), abs=1e-5)
    assert drag.tip[2:] == pytest.approx(rest[2:], abs=1e-6)
    # one 2 s run with the same spring gives the same states: chunking is exact
    from scara.sim import Plant
    from scara.sim.contact import point_spring

    plant = Plant(environment=point_spring, environment_params=np.r_[hand, rest[2], K_s, drag.max_force])
    ref = fc.hold_reference(rest, duration=2.0)
    whole = simulate(impedance.controller(), plant, reference=ref, duration=2.0, q0=Scara().ikine(rest))
    assert np.abs(whole.q[-1] - chunks[-1].q[-1]).max() < 1e-9
    assert chunks[-1].t[-1] == pytest.approx(2.0)
    # released, the impedance brings the tip back to rest
    for _ in range(75):
        drag.step(None)
    assert drag.tip[:2] == pytest.approx(rest[:2], abs=1e-5)


def test_tip_drag_chunks_of_any_wall_clock_length_run_whole_samples():
    """A live figure steps by the wall-clock time since its last tick: any span runs, rounded to samples."""
    spans = (0.0537, 0.0004, 0.2, 0.04)
    drag = fc.TipDrag()
    for span in spans:
        t0 = drag.t
        r = drag.step((0.8, 0.4), duration=span)
        whole = max(1, round(span / drag.dt)) * drag.dt
        assert drag.t - t0 == pytest.approx(whole, abs=1e-12)
        assert r.t[-1] == pytest.approx(drag.t, abs=1e-12)
    with pytest.raises(ScaraValueError, match="duration"):
        drag.step((0.8, 0.4), duration=-0.01)


def test_tip_drag_gains_and_limits():
    soft, stiff = fc.TipDrag(K_P=300.0), fc.TipDrag()
    for d in (soft, stiff):
        for _ in range(50):
            d.step((0.8, 0.4))
    assert np.linalg.norm(soft.tip[:2] - (0.8, 0.4)) < np.linalg.norm(stiff.tip[:2] - (0.8, 0.4))
    stiff.set_gains(K_P=300.0)
    for _ in range(50):
        stiff.step((0.8, 0.4))
    assert stiff.tip[:3] == pytest.approx(soft.tip[:3], abs=1e-5)
    # the hand's point is kept inside the workspace, away from the stretched-arm singularity
    assert np.hypot(*stiff.clip((3.0, 0.0))[:2]) == pytest.approx(fc.TipDrag.REACH[1])
    with pytest.raises(ScaraValueError, match="target"):
        stiff.step((np.nan, 0.0))
    with pytest.raises(ScaraValueError, match="spring"):
        fc.TipDrag(spring=0.0)
    rec = fc.recorded_drag()
    assert np.isnan(rec["hand"][-1]).all() and np.isfinite(rec["hand"][0]).all()
    assert len(rec["t"]) == len(rec["x"]) and np.all(np.diff(rec["t"]) > 0)


def test_prediction_helpers_agree_with_the_transfer_functions(runs):
    t = runs["position"].t[:1001]
    f = force.predicted_force(t, Plane(), "velocity")
    assert f[-1] == pytest.approx(F_D, rel=1e-3) and f[0] == pytest.approx(0.0, abs=1e-9)
    g = impedance.predicted_contact_force(t, Plane())
    info = impedance.contact_step_info(Plane())
    assert g.max() == pytest.approx(info["final"] * (1 + info["overshoot"] / 100), rel=1e-3)
