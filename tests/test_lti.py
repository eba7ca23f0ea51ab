"""The book's linear models (scara.lti, numpy and scipy only) against closed forms and python-control."""

import numpy as np
import pytest

from scara import clik, lti
from scara.control import force, impedance
from scara.errors import ScaraValueError
from scara.sim.contact import Plane

PLANES = [Plane(), Plane(damping=0.0), Plane(stiffness=20000.0, damping=50.0),
          Plane(normal=(1, 0, 0), point=(0.5, 0, 0))]


def test_second_order_step_matches_its_closed_form():
    """4 / (s^2 + 2 s + 4): omega_n = 2 rad/s, zeta = 0.5; the samples are exact, so to round-off."""
    sys = lti.feedback([4.0], [1.0, 2.0, 0.0])
    assert sys.den.tolist() == [1.0, 2.0, 4.0] and lti.dc_gain(sys) == 1.0
    t = np.linspace(0.0, 6.0, 6001)
    wn, zeta = 2.0, 0.5
    wd = wn * np.sqrt(1 - zeta**2)
    exact = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t))
    assert np.max(np.abs(lti.step_response(sys, t) - exact)) < 1e-12
    info = lti.step_info(sys, t)
    peak_time = np.pi / wd
    assert info["peak_time"] == pytest.approx(peak_time, abs=1e-3)  # the sample nearest the peak
    assert info["overshoot"] == pytest.approx(100 * np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2)), rel=1e-6)


def test_cancel_removes_a_common_root_and_keeps_the_rest():
    sys = lti.cancel([2.0, 0.0], [1.0, 3.0, 0.0])  # 2 s / (s (s + 3)) = 2 / (s + 3)
    assert sys.num.tolist() == [2.0] and sys.den.tolist() == pytest.approx([1.0, 3.0], abs=1e-15)
    kept = lti.cancel([1.0, 1.0], [1.0, 3.0, 0.0])
    assert kept.num.tolist() == [1.0, 1.0] and kept.den.tolist() == [1.0, 3.0, 0.0]


def _control_closed_loop(plane, loop, gains):
    """The normal force loop built with python-control's own algebra, ``minreal(feedback(L, 1))``."""
    import control

    i = impedance.normal_axis(plane)
    g = force._loop_gains(loop, gains).as_array()[i::4]
    env = control.tf([plane.damping, plane.stiffness], [1.0])
    s = control.tf("s")
    if loop == "position":
        M, KD, KP, kF, kI = g
        L = (kF + kI / s) * KP * env / (M * s**2 + KD * s + KP)
    else:
        M, KD, KP, KF = g
        L = KF * KP * env / (s * (M * s + KD))
    return control.minreal(control.feedback(L, 1), verbose=False)


@pytest.mark.parametrize("plane", PLANES)
@pytest.mark.parametrize("loop, gains", [
    ("position", None), ("velocity", None), ("position", force.PositionLoopGains(k_I=0.0)),
    ("position", force.PositionLoopGains(M_d=4.0, K_D=300.0, K_P=9000.0, k_F=1e-4, k_I=5e-3)),
    ("velocity", force.VelocityLoopGains(K_F=5e-5)),
])
def test_force_loop_agrees_with_python_control(plane, loop, gains):
    """Poles and step response of the closed force loop equal python-control's to round-off."""
    import control

    ref = _control_closed_loop(plane, loop, gains)
    poles = force.closed_loop_poles(plane, loop, gains)
    assert np.allclose(poles, np.sort_complex(ref.poles()), rtol=1e-9, atol=0)
    t = np.linspace(0.0, 1.0, 2001)
    y = force.predicted_force(t, plane, loop, gains, f_d=40.0)
    y_ref = np.asarray(control.step_response(ref * 40.0, t).outputs).ravel()
    assert np.max(np.abs(y - y_ref)) < 1e-9 * 40.0


@pytest.mark.parametrize("plane, gains", [
    (PLANES[0], None), (PLANES[1], None), (PLANES[2], impedance.Gains(M_d=5.0, K_D=400.0, K_P=3000.0)),
    (PLANES[3], None),
])
def test_impedance_contact_model_agrees_with_python_control(plane, gains):
    import control

    i = impedance.normal_axis(plane)
    g = (gains or impedance.Gains()).as_array()
    M, KD, KP = g[i], g[4 + i], g[8 + i]
    ref = control.tf([KP * plane.damping, KP * plane.stiffness], [M, KD + plane.damping, KP + plane.stiffness])
    depth = 0.02
    info = impedance.contact_step_info(plane, gains, depth=depth)
    wn = np.sqrt(ref.den[0][0][2] / ref.den[0][0][0])
    T = np.linspace(0.0, 40.0 / wn, 40001)
    expect = control.step_info(ref * depth, T=T, SettlingTimeThreshold=0.02, RiseTimeLimits=(0.1, 0.9))
    assert info["rise_time"] == expect["RiseTime"] and info["peak_time"] == expect["PeakTime"]  # same samples
    assert info["overshoot"] == pytest.approx(expect["Overshoot"], rel=1e-9, abs=1e-12)
    assert info["final"] == pytest.approx(float(control.dcgain(ref)) * depth, rel=1e-12)
    t = np.linspace(0.0, 1.0, 1001)
    y_ref = np.asarray(control.step_response(ref * depth, t).outputs).ravel()
    assert np.max(np.abs(impedance.predicted_contact_force(t, plane, gains, depth) - y_ref)) < 1e-9 * info["final"]


@pytest.mark.parametrize("call, name", [
    (lambda: lti.step_response(lti.feedback([1.0], [1.0, 0.0]), [0.1, 0.2, 0.3]), "t must"),
    (lambda: lti.step_response(lti.feedback([1.0], [1.0, 0.0]), [0.0, 0.1, 0.3]), "evenly spaced"),
    (lambda: lti.transfer_function([1.0, 0.0, 0.0], [1.0, 1.0]), "improper"),
    (lambda: lti.transfer_function([1.0], [0.0, 0.0]), "den must"),
    (lambda: lti.transfer_function(["1"], [1.0]), "num"),
    (lambda: force.design_pi(None), "plane must"),
    (lambda: impedance.normal_force_tf(type("Wall", (), {"normal": (1.0, 0.0, 0.0)})()), "plane must have a stiffness"),
    (lambda: force.closed_loop_poles(Plane(normal=(1, 1, 0)), "position"), "normal along"),
    (lambda: force.predicted_force(np.linspace(0, 1, 11), Plane(), f_d="40"), "f_d"),
    (lambda: impedance.contact_step_info(Plane(), depth=True), "depth"),
    (lambda: force.design_pi(Plane(), M_d=0.0), "M_d"),
])
def test_bad_input_is_refused_by_name(call, name):
    with pytest.raises(ScaraValueError, match=name):
        call()


@pytest.mark.parametrize("args", [
    dict(method="inverse", K=100.0), dict(method="second_order", K_P=2500.0, K_D=20.0),
    dict(method="inverse", K=1900.0, dt=1e-3), dict(method="second_order", K_P=2500.0, K_D=20.0, dt=1e-3),
    dict(method="transpose", K=50.0, JJt=0.3, dt=1e-3),
])
def test_error_models_agree_with_python_control(args):
    """The CLIK error models: poles and released responses equal python-control's state-space ones."""
    import control

    m = clik.error_system(**args)
    ref = control.ss(m.A, m.B, m.C, m.D, m.dt)
    assert m.isdtime() == bool(ref.isdtime()) and m.nstates == ref.nstates
    assert np.allclose(np.sort_complex(m.poles()), np.sort_complex(ref.poles()), rtol=1e-12, atol=0)
    t = np.arange(601) * 1e-3
    x0 = [0.02] + [0.0] * (m.nstates - 1)
    y_ref = np.asarray(control.initial_response(ref, T=t, X0=x0).outputs).ravel()
    assert np.max(np.abs(lti.initial_response(m, t, x0) - y_ref)) < 1e-12 * 0.02


def test_initial_response_matches_closed_forms():
    t = np.linspace(0.0, 0.1, 101)
    first = lti.initial_response(lti.StateModel([[-30.0]]), t, [2.0])
    assert np.max(np.abs(first - 2.0 * np.exp(-30.0 * t))) < 1e-13
    euler = lti.initial_response(lti.StateModel([[0.97]], dt=1e-3), t, [2.0])
    assert np.max(np.abs(euler - 2.0 * 0.97 ** np.arange(101))) < 1e-13
    with pytest.raises(ScaraValueError, match="sample time"):
        lti.initial_response(lti.StateModel([[0.97]], dt=1e-2), t, [2.0])
    with pytest.raises(ScaraValueError, match="A must"):
        lti.StateModel([[1.0, 2.0]])
    with pytest.raises(ScaraValueError, match="dt"):
        lti.StateModel([[1.0]], dt=True)
