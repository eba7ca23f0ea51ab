"""The C control laws (scara/c/scara_laws.h) against the numba laws of scara.control.

Each C law transliterates its numba law operation for operation, and the library is compiled without
FMA contraction or fast-math, as numba compiles: the results should agree to round-off. A law's torque
is a sum of terms whose size is that of the step's largest torque (a component may cancel to nearly
zero, its round-off stays that of its terms), so the tolerance is 1e-12 relative to the largest torque
of the step, with a floor of 1e-12 N m (far below any actuator's resolution) for steps near rest. The
state (integrators in m, estimates in their parameters' units) is compared entry by entry, 1e-12
relative to the entry or to its initial value, whichever is larger.
"""

import pathlib
import re
import shutil
import subprocess

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara import ScaraParameters, native
from scara.constants import DT
from scara.control import (
    adaptive,
    c_laws,
    computed_torque,
    force,
    gravity_compensation,
    impedance,
    operational_space,
    parallel,
    pd_gravity,
    robust,
)
from scara.errors import ScaraValueError
from scara.loop_interface import REF_Q, REF_X, Controller

C_DIR = pathlib.Path(c_laws.__file__).resolve().parents[1] / "c"
HEADER = C_DIR / "scara_laws.h"
SCARA_OK, SCARA_ERR_NOT_FINITE, SCARA_ERR_SINGULAR = 0, 1, 3
RTOL = 1e-12

PAYLOAD_MODEL = ScaraParameters().with_payload(4.0)

CONTROLLERS = {
    "gravity_compensation": [gravity_compensation.controller(), gravity_compensation.controller(PAYLOAD_MODEL)],
    "pd_gravity": [pd_gravity.controller(),
                   pd_gravity.controller(pd_gravity.Gains(K_P=(900.0, 300.0, 2000.0, 1.0),
                                                          K_D=(90.0, 30.0, 200.0, 0.1)), PAYLOAD_MODEL)],
    "computed_torque": [computed_torque.controller(),
                        computed_torque.controller(computed_torque.Gains(K_P=900.0, K_D=(60.0, 50.0, 40.0, 30.0)),
                                                   PAYLOAD_MODEL)],
    "operational_space": [operational_space.controller(),
                          operational_space.controller(operational_space.Gains(K_P=(100.0, 200.0, 300.0, 50.0),
                                                                                K_D=(20.0, 25.0, 30.0, 10.0)))],
    "robust": [robust.controller(),
               robust.controller(robust.Gains(K_P=(50.0, 60.0, 70.0, 80.0), K_D=15.0, rho=2.0, epsilon=1e-4, P=1.0),
                                 PAYLOAD_MODEL)],
    "adaptive_base": [adaptive.controller(), adaptive.controller(adaptive.Gains.payload_only())],
    "adaptive_full": [adaptive.controller(parameters="full"),
                      adaptive.controller(adaptive.Gains(K_pi=3e4, Lambda=(5.0, 6.0, 7.0, 8.0)), parameters="full")],
    "impedance": [impedance.controller(),
                  impedance.controller(impedance.Gains(M_d=(5.0, 6.0, 7.0, 0.5), K_D=100.0,
                                                       K_P=(500.0, 600.0, 700.0, 20.0)))],
    "position_loop": [force.controller("position"),
                      force.controller("position", force.PositionLoopGains(k_I=0.0, K_P=9000.0),
                                       f_d=(1.0, -2.0, 30.0))],
    "velocity_loop": [force.controller("velocity"),
                      force.controller("velocity", force.VelocityLoopGains(K_F=1e-4, M_d=4.0), f_d=(3.0, 0.0, 20.0))],
    "parallel": [parallel.controller(), parallel.controller(f_d=(0.0, 5.0, 20.0), feedforward=True)],
}
"""Per C law: the book's controller first, then one with other gains (and, where it matters, another model)."""

TASK_SPACE = {"operational_space", "impedance", "position_loop", "velocity_loop", "parallel"}


@pytest.fixture(scope="module", autouse=True)
def lib():
    """The library, built once with ``make -C scara/c`` when it is missing or older than its sources."""
    try:
        return native.library()
    except native.NativeLibraryError:
        if shutil.which("make") is None or shutil.which("cc") is None:
            pytest.fail("the C library is not built and make or cc is missing: .ci/run installs gcc")
        native.build()
        return native.library()


def _ptr(a):
    return a.ctypes.data_as(native.DOUBLE_P) if a.size else None


def _call_c(name, t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """The raw C law (no validation): its status; ``state``, ``work``, ``tau`` written in place."""
    return c_laws.c_function(name)(t, dt, _ptr(q), _ptr(qd), _ptr(ref), _ptr(h), _ptr(gains), _ptr(model),
                                   _ptr(state), _ptr(work), _ptr(tau))


def _torque_close(tau_c, tau_n):
    scale = max(float(np.max(np.abs(tau_n))), 1.0)
    return np.all(np.abs(tau_c - tau_n) <= RTOL * scale)


def _state_close(s_c, s_n, s_0):
    scale = np.maximum(np.maximum(np.abs(s_n), np.abs(s_0)), 1.0 * (s_0 == 0))
    return np.all(np.abs(s_c - s_n) <= RTOL * scale)


def _cases():
    return [pytest.param(name, i, id=f"{name}-{'book' if i == 0 else 'other'}")
            for name, cs in CONTROLLERS.items() for i in range(len(cs))]


def test_registry_covers_every_law_and_the_header_sizes():
    """Every numba law has its C law; the header's sizes are the numba modules' (and the controllers')."""
    text = HEADER.read_text()
    assert set(c_laws.LAWS.values()) == set(CONTROLLERS) == set(c_laws.SIZES)
    for name, controllers in CONTROLLERS.items():
        sizes = tuple(int(re.search(rf"#define SCARA_{name.upper()}_N_{part} (\d+)", text).group(1))
                      for part in ("GAINS", "STATE", "WORK"))
        assert sizes == c_laws.SIZES[name], name
        assert re.search(rf"\bint scara_{name}_law\(", text), name
        for c in controllers:
            assert c_laws.c_law_name(c) == name and c_laws.has_c_law(c)
            assert (len(c.gains), len(c.state0), c.work_size) == sizes, name


def _draw_inputs(data, name, controller):
    f = st.floats
    angle = f(-np.pi, np.pi)
    theta2 = angle
    if name in TASK_SPACE:  # away from the elbow's singularity (tested on its own below)
        theta2 = angle.filter(lambda v: abs(np.sin(v)) > 0.05)
    q = np.array([data.draw(angle), data.draw(theta2), data.draw(f(0.0, 0.5)), data.draw(angle)])
    qd = np.array(data.draw(st.lists(f(-3.0, 3.0), min_size=4, max_size=4)))
    ref = np.array(data.draw(st.lists(f(-2.0, 2.0), min_size=24, max_size=24)))
    ref[8:12] *= 5.0  # accelerations up to 10 rad/s^2, m/s^2
    ref[20:24] *= 5.0
    h = np.array(data.draw(st.lists(f(-60.0, 60.0), min_size=3, max_size=3))
                 + data.draw(st.lists(f(-5.0, 5.0), min_size=3, max_size=3)))
    state = np.array(controller.state0, dtype=float)
    if name.startswith("adaptive"):  # an estimate within +-50 % of the model's
        state = state * np.array(data.draw(st.lists(f(0.5, 1.5), min_size=len(state), max_size=len(state))))
    elif name == "position_loop":  # not started yet, or started with an integral part
        started = data.draw(st.booleans())
        state = np.array([1.0 if started else 0.0] + data.draw(st.lists(f(-1.0, 1.0), min_size=4, max_size=4)))
    elif name == "parallel":
        state = np.array(data.draw(st.lists(f(-0.05, 0.05), min_size=4, max_size=4)))
    t = data.draw(f(0.0, 30.0))
    dt = data.draw(f(1e-4, 1e-2))
    return t, dt, q, qd, ref, h, state


@pytest.mark.parametrize(("name", "index"), _cases())
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
def test_one_step_equals_numba(name, index, data):
    """One step on random inputs in the law's domain: C torque and state equal numba's to round-off."""
    c = CONTROLLERS[name][index]
    t, dt, q, qd, ref, h, state = _draw_inputs(data, name, c)
    s_n, s_c = state.copy(), state.copy()
    tau_n, tau_c = np.zeros(4), np.zeros(4)
    c.law(t, dt, q, qd, ref, h, c.gains, c.model, s_n, np.zeros(c.work_size), tau_n)
    status = _call_c(name, t, dt, q, qd, ref, h, c.gains, c.model, s_c, np.zeros(c.work_size), tau_c)
    assert status == SCARA_OK
    assert np.all(np.isfinite(tau_n))
    assert _torque_close(tau_c, tau_n), (tau_c, tau_n)
    assert _state_close(s_c, s_n, c.state0)
    wrapped, new_state, wrapped_status = c_laws.step(c, t, q, qd, ref, h, state, dt=dt)
    assert wrapped_status == SCARA_OK
    assert np.array_equal(wrapped, tau_c) and np.array_equal(new_state, s_c)


@pytest.mark.parametrize("name", sorted(TASK_SPACE))
def test_singular_elbow_gives_nan_and_the_status(name):
    """At the stretched elbow (J_A singular) both laws give NaN torques; C says SCARA_ERR_SINGULAR."""
    c = CONTROLLERS[name][0]
    q, qd, ref, h = np.array([0.3, 0.0, 0.2, 0.1]), np.full(4, 0.1), np.zeros(24), np.zeros(6)
    tau_n, tau_c = np.zeros(4), np.zeros(4)
    s_n, s_c = c.state0.copy(), c.state0.copy()
    c.law(0.0, DT, q, qd, ref, h, c.gains, c.model, s_n, np.zeros(c.work_size), tau_n)
    status = _call_c(name, 0.0, DT, q, qd, ref, h, c.gains, c.model, s_c, np.zeros(c.work_size), tau_c)
    assert status == SCARA_ERR_SINGULAR
    assert np.all(np.isnan(tau_n)) and np.all(np.isnan(tau_c))
    assert np.array_equal(s_c, s_n)


@pytest.mark.parametrize("name", sorted(TASK_SPACE))
def test_near_the_singular_elbow(name):
    """|sin(theta2)| = 5e-4: operational space refuses (below its SINGULAR_SIN), the others still solve J_A
    (condition number near 10^4) and agree with numba to round-off."""
    c = CONTROLLERS[name][0]
    q, qd, ref = np.array([0.3, 5e-4, 0.2, 0.1]), np.full(4, 0.1), np.linspace(-1.0, 1.0, 24)
    h = np.array([1.0, -2.0, 30.0, 0.1, 0.2, 0.3])
    tau_n, tau_c = np.zeros(4), np.zeros(4)
    s_n, s_c = c.state0.copy(), c.state0.copy()
    c.law(0.0, DT, q, qd, ref, h, c.gains, c.model, s_n, np.zeros(c.work_size), tau_n)
    status = _call_c(name, 0.0, DT, q, qd, ref, h, c.gains, c.model, s_c, np.zeros(c.work_size), tau_c)
    if name == "operational_space":
        assert status == SCARA_ERR_SINGULAR and np.all(np.isnan(tau_n)) and np.all(np.isnan(tau_c))
    else:
        assert status == SCARA_OK and np.all(np.isfinite(tau_n))
        assert _torque_close(tau_c, tau_n), (tau_c, tau_n)
    assert _state_close(s_c, s_n, c.state0)


def _groups(c):
    """The array inputs a law checks, by name (valid values; t and dt are scalars, set apart)."""
    rng = np.random.default_rng(7)
    return {"q": np.array([0.4, 1.1, 0.2, -0.3]), "qd": rng.uniform(-1, 1, 4), "ref": rng.uniform(-1, 1, 24),
            "h": rng.uniform(-5, 5, 6), "gains": c.gains.copy(), "model": c.model.copy(), "state": c.state0.copy()}


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf], ids=["nan", "inf", "-inf"])
def test_not_finite_input_leaves_outputs_untouched(name, bad):
    """NaN or inf anywhere in t, dt, q, qd, ref, h, gains, model or state: SCARA_ERR_NOT_FINITE, nothing written."""
    c = CONTROLLERS[name][0]
    base = _groups(c)
    tau0, work0 = np.full(4, 1234.5), np.full(c.work_size, -6.5)

    def run(t, dt, arrays):
        tau, work, state = tau0.copy(), work0.copy(), arrays["state"].copy()
        status = _call_c(name, t, dt, arrays["q"], arrays["qd"], arrays["ref"], arrays["h"], arrays["gains"],
                         arrays["model"], state, work, tau)
        return status, tau, work, state

    status, tau, _, _ = run(0.5, DT, base)
    assert status == SCARA_OK and not np.array_equal(tau, tau0)  # the inputs as given run
    cases = [("t", bad, DT, base), ("dt", 0.5, bad, base)]
    for group, values in base.items():
        for i in range(values.size):
            arrays = {k: v.copy() for k, v in base.items()}
            arrays[group][i] = bad
            cases.append((f"{group}[{i}]", 0.5, DT, arrays))
    for label, t, dt, arrays in cases:
        status, tau, work, state = run(t, dt, arrays)
        assert status == SCARA_ERR_NOT_FINITE, label
        assert np.array_equal(tau, tau0) and np.array_equal(work, work0), label
        assert np.array_equal(state, arrays["state"], equal_nan=True), label


def _good_args(c):
    return {"t": 0.0, "q": np.zeros(4), "qd": np.zeros(4), "ref": np.zeros(24), "h": np.zeros(6), "state": c.state0,
            "dt": DT}


BAD_ARGUMENTS = [
    ("t", np.nan), ("t", True), ("t", "0.1"), ("t", np.zeros(1)),
    ("dt", 0.0), ("dt", -1e-3), ("dt", np.inf), ("dt", False),
    ("q", np.zeros(3)), ("q", [0.0, np.nan, 0.0, 0.0]), ("q", [True, False, True, False]), ("q", "0000"),
    ("qd", np.zeros((1, 4))), ("qd", [0.0, 0.0, np.inf, 0.0]),
    ("ref", np.zeros(23)), ("ref", np.full(24, np.nan)),
    ("h", np.zeros(3)), ("h", [0.0, 0.0, 0.0, 0.0, 0.0, -np.inf]),
    ("state", np.zeros(7)), ("state", np.full(8, np.nan)),
]


@pytest.mark.parametrize(("argument", "value"), BAD_ARGUMENTS, ids=[f"{a}-{v!r}"[:40] for a, v in BAD_ARGUMENTS])
def test_step_refuses_bad_arguments_by_name(argument, value):
    """The wrapper checks shapes against the law's sizes, finiteness, bools and strings, naming the argument."""
    c = CONTROLLERS["adaptive_base"][0]  # a law with a state of 8
    args = _good_args(c)
    args[argument] = value
    with pytest.raises(ScaraValueError, match=rf"^{argument}\b"):
        c_laws.step(c, **args)


def test_step_refuses_controllers_without_a_c_law():
    c = CONTROLLERS["computed_torque"][0]
    args = _good_args(c)
    with pytest.raises(ScaraValueError, match="controller must be a"):
        c_laws.step("computed_torque", **args)
    other = Controller("mine", robust.lyapunov, c.gains, c.model, c.state0, c.work_size)
    assert not c_laws.has_c_law(other) and not c_laws.has_c_law(None)
    with pytest.raises(ScaraValueError, match="'mine' has no C law"):
        c_laws.step(other, **args)
    bad_gains = Controller(c.name, c.law, c.gains[:7], c.model, c.state0, c.work_size)
    with pytest.raises(ScaraValueError, match=r"^controller\.gains"):
        c_laws.step(bad_gains, **args)
    with pytest.raises(ScaraValueError, match="name must be one of"):
        c_laws.c_function("pd")


def test_step_leaves_the_given_state_alone():
    c = CONTROLLERS["parallel"][0]
    state = np.zeros(4)
    _, new_state, _ = c_laws.step(c, 0.0, np.array([0.4, 1.1, 0.2, -0.3]), np.zeros(4), np.zeros(24),
                                  np.array([0.0, 0.0, -10.0, 0.0, 0.0, 0.0]), state)
    assert np.all(state == 0.0) and new_state[2] != 0.0  # the force error integrated along z


@pytest.mark.skipif(shutil.which("g++") is None, reason="no C++ compiler on this machine")
def test_header_compiles_as_cpp():
    run = subprocess.run(["g++", "-fsyntax-only", "-Wall", "-Wextra", "-pedantic", "-x", "c++", f"-I{C_DIR}",
                          str(HEADER)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


# ---------------------------------------------------------------------------------------------------
# Step after step along real runs: each chapter's experiment simulated by the numba engine; at every
# sample both laws get the measured q, qd, h that run logged and the reference row it used, each keeps
# its own state, and torques and states are compared at every step.

REPLAY_DURATION = 2.0
"""Seconds of each run replayed (2001 samples at 1 kHz)."""


def _joint_run(run, **kwargs):
    from scara.sim import joint_reference

    result = run(duration=REPLAY_DURATION, **kwargs)
    return result, joint_reference(DT, REPLAY_DURATION)[1]


def _contact_run(run, project=False, **kwargs):
    from scara.experiments import interaction
    from scara.sim import joint_reference

    plane = interaction.make_plane()
    if project:
        reference = interaction.projected_reference(plane, DT, REPLAY_DURATION)
    else:
        reference = joint_reference(DT, REPLAY_DURATION)
    return run(duration=REPLAY_DURATION, reference=reference, **kwargs), reference[1]


def _field_run():
    from scara import experiments

    result = experiments.potential_field(duration=REPLAY_DURATION, stop=False)
    return result, np.zeros((len(result.t), 24))  # gravity compensation reads no reference


def _replay_case(name):
    """``(controller, result, ref rows)`` of the chapter's experiment run by the numba engine."""
    from scara import experiments

    if name == "gravity_compensation":
        return gravity_compensation.controller(), *_field_run()
    if name in ("pd_gravity", "computed_torque", "operational_space"):
        ctrl = {"pd_gravity": pd_gravity, "computed_torque": computed_torque,
                "operational_space": operational_space}[name].controller()
        return ctrl, *_joint_run(experiments.path_tracking, controller=name)
    if name == "robust":
        return robust.controller(), *_joint_run(experiments.robust_control)
    if name.startswith("adaptive"):
        parameters = name.split("_")[1]
        ctrl = adaptive.controller(parameters=parameters)
        return ctrl, *_joint_run(experiments.adaptive_control, parameters=parameters)
    if name == "impedance":
        return impedance.controller(), *_contact_run(experiments.impedance_control)
    if name in ("position_loop", "velocity_loop"):
        loop = name.split("_")[0]
        return force.controller(loop), *_contact_run(experiments.force_control, loop=loop)
    return parallel.controller(), *_contact_run(experiments.parallel_force_position, project=True)


def _logged_state(name, result):
    if name.startswith("adaptive"):
        return result.extras["pi_hat"], slice(None)
    if name in ("position_loop", "parallel"):
        return result.extras["x_I"], slice(1, 5) if name == "position_loop" else slice(None)
    return None, None


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_step_after_step_along_the_chapter_run(name):
    """Torque and state of the C law equal the numba law's at every sample of 2 s of the chapter's run."""
    c, result, ref = _replay_case(name)
    n = len(result.t)
    assert n == round(REPLAY_DURATION / DT) + 1
    if name != "gravity_compensation":  # the reference replayed is the one the run followed
        assert np.array_equal(result.q_d, ref[:n, REF_Q:REF_Q + 4])
        assert np.array_equal(result.x_d, ref[:n, REF_X:REF_X + 4])
    logged, part = _logged_state(name, result)
    s_n, s_c = c.state0.copy(), c.state0.copy()
    w_n, w_c = np.zeros(c.work_size), np.zeros(c.work_size)
    tau_n, tau_c = np.zeros(4), np.zeros(4)
    for k in range(n):
        q, qd, h, row = (np.array(a[k], dtype=float) for a in (result.q, result.qd, result.h, ref))
        t = k * DT
        c.law(t, DT, q, qd, row, h, c.gains, c.model, s_n, w_n, tau_n)
        assert _call_c(name, t, DT, q, qd, row, h, c.gains, c.model, s_c, w_c, tau_c) == SCARA_OK
        assert np.array_equal(tau_n, result.tau[k]), k  # the numba law replayed is the run's
        if logged is not None:
            assert np.array_equal(s_n[part], logged[k]), k
        assert _torque_close(tau_c, tau_n), (k, tau_c, tau_n)
        assert _state_close(s_c, s_n, c.state0), (k, s_c, s_n)
    assert np.ptp(result.q, axis=0).max() > 1e-3  # the robot moved: the comparison covered varying inputs
