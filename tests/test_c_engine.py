"""The C library in the closed loop: the C laws inside the numba engine, the whole loop in C, the 1 kHz example.

Every dynamic experiment of the robust, adaptive, force/impedance and potentials chapters (notebooks 06-09)
runs twice, once as the book runs it and once with every controller's law replaced by its C law
(:func:`scara.sim.c_engine.c_controller`, patched into the experiment modules' ``simulate``; the engine's
kernel is watched too, so that no run escapes the patch); the two runs agree to 1e-9 (rad, m; N m, N) over
the whole path. The C law performs the numba law's operations in the same order, so the runs agree to
rounding: 1e-9 leaves six orders of magnitude for round-off amplified along 30 s of closed loop, and a
wrong operation in a law shows far above it (a change of the robust law's epsilon by 1 %, from 1e-2 to
1.01e-2, moves its 30 s path by 6e-5 rad and its torque by 0.1 N m).

The sweeps run as in the notebooks, except the two that repeat one experiment many times (the
adaptation-gain bisection, 12 runs each, and the sampling-rate trade-off, 33 runs): they run with fewer
steps or values (noted at each) to keep the test's time near half a minute; the experiment and its laws
are the same.
"""

import fcntl
import math
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from scara import ScaraParameters, native, study
from scara.constants import PAYLOAD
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
from scara.errors import ScaraValueError, SimulationDiverged
from scara.experiments import interaction, joint_control
from scara.experiments import potentials as ep
from scara.loop_interface import LAW_SIG, REF_Q, REF_QD, REF_QDD, REF_X, Controller
from scara.sim import Plant, SimResult, c_engine, engine, joint_reference, simulate
from scara.sim.c_engine import c_controller, simulate_c
from scara.sim.contact import point_spring
from scara.sim.fields import field_plant
from scara.study import runner as study_runner

TOL = 1e-9
"""Largest difference of q (rad, m) and tau (N m, N) between a numba run and its C counterpart."""

C_DIR = str(native.C_DIR)


@pytest.fixture(scope="module", autouse=True)
def lib():
    """The library, built once with ``make -C scara/c`` when it is missing or older than its sources."""
    try:
        return native.library()
    except native.NativeLibraryError:
        native.build()
        return native.library()


def test_the_engine_knows_every_c_law_of_the_control_layer():
    """``scara.sim`` cannot import ``scara.control`` (siblings): its table of C laws names them; the same table."""
    names = {f"{law.py_func.__module__}.{law.py_func.__name__}": name for law, name in c_laws.LAWS.items()}
    assert names == c_engine.C_LAWS


def _leaves(value, path="result"):
    """``(path, array)`` of every numeric array or number in a result (SimResult, dict, list, tuple)."""
    if isinstance(value, SimResult):
        yield f"{path}.q", value.q
        yield f"{path}.tau", value.tau
        yield f"{path}.status", value.status
        return
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _leaves(v, f"{path}[{k!r}]")
        return
    if isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            yield from _leaves(v, f"{path}[{i}]")
        return
    if isinstance(value, str):
        yield path, value
        return
    a = np.asarray(value)
    if a.dtype.kind in "fiub":
        yield path, a.astype(float)


def _assert_same(numba_result, c_result):
    a, b = list(_leaves(numba_result)), list(_leaves(c_result))
    assert [p for p, _ in a] == [p for p, _ in b]
    assert any(not isinstance(x, str) for _, x in a), "the experiment returned no numbers"
    for (path, x), (_, y) in zip(a, b):
        if isinstance(x, str):
            assert x == y, path
            continue
        assert x.shape == y.shape, path
        both = np.isfinite(x) & np.isfinite(y)
        assert np.array_equal(np.isfinite(x), np.isfinite(y)), path
        scale = 1.0 if path.endswith((".q", ".tau")) else np.maximum(1.0, np.abs(x[both]))
        err = np.abs(x[both] - y[both]) / scale
        assert err.size == 0 or err.max() <= TOL, (path, float(err.max()))


class _Counting:
    """``simulate`` that counts its calls, optionally with the controller's law replaced by the C law."""

    def __init__(self, use_c):
        self.use_c = use_c
        self.calls = 0

    def __call__(self, controller, *args, **kwargs):
        self.calls += 1
        if self.use_c:
            controller = c_controller(controller)
            assert controller.law.py_func.__module__ == c_engine.__name__
        return simulate(controller, *args, **kwargs)


def _run(monkeypatch, experiment, use_c):
    """The experiment's result and how many runs it made, every run checked to reach the engine with the law asked."""
    sim = _Counting(use_c)
    kernel = engine._engine
    laws = []

    def counted_kernel(law, *args):
        laws.append(law.py_func.__module__)
        return kernel(law, *args)

    with monkeypatch.context() as m:
        # the sweeps go through the study runner: kept in this process, where the patches hold
        m.setattr(study_runner, "IN_PROCESS_SECONDS", math.inf)
        m.setattr(study_runner, "_warm_here", lambda warm: None)  # its engine runs would count as the study's
        m.delenv(study.ENV_SCHEDULER, raising=False)
        for module in (joint_control, interaction, ep):
            m.setattr(module, "simulate", sim)
        m.setattr(engine, "_engine", counted_kernel)
        try:
            result = experiment()
        except SimulationDiverged as err:  # a divergence must happen at the same time, after the same samples
            result = {"diverged_at": err.time, "partial": err.result}
    assert sim.calls and len(laws) == sim.calls  # no run went around the patched simulate
    assert all((module == c_engine.__name__) == use_c for module in laws)
    return result, sim.calls


def _hold():
    x_hold = joint_reference(duration=0.01)[1][0, REF_X : REF_X + 4]
    return interaction.hold_reference(x_hold, duration=3.0)


def _drag():
    drag = interaction.TipDrag()
    return [drag.step(p) for p in [(0.8, 0.4)] * 10 + [(0.5, 0.7)] * 10]


EXPERIMENTS = {
    # chapter 7, robust control (notebook 06)
    "robust": lambda: joint_control.robust_control(),
    "robust_epsilon": lambda: joint_control.robust_epsilon_sweep(epsilons=(1e-4, 1e-2)),
    "robust_rho": lambda: joint_control.robust_rho_sweep(rhos=(1.0, 2.0, 5.0, 10.0, 20.0, 50.0)),
    "robust_friction": lambda: joint_control.robust_control(friction=True),
    # the notebook's trade-off runs 11 epsilons at three rates: here 3 at each rate
    "robust_rates": lambda: [joint_control.robust_epsilon_sweep(np.logspace(-4.5, -1.0, 3), duration=10.0, dt=dt)
                             for dt in (2e-3, 1e-3, 5e-4)],
    # chapter 8, adaptive control (notebook 07)
    "adaptive": lambda: [joint_control.adaptive_control(K_pi=k, parameters=p)
                         for k in (None, "payload", np.inf) for p in ("base", "full")],
    "adaptive_payloads": lambda: joint_control.adaptive_payload_sweep(payloads=(0.0, 1.0, 4.0, 7.0)),
    "adaptive_short": lambda: [joint_control.adaptive_control(K_pi="payload", payload=m, duration=3.0)
                               for m in (0.0, 10.0)],
    "joint_space_comparison": lambda: joint_control.joint_space_comparison(payload=PAYLOAD),
    # the notebook bisects in 12 steps of 10 s runs: here 3 steps (the same runs, fewer of them)
    "adaptation_gain_bisection": lambda: [joint_control.adaptation_gain_bisection(K_pi=k, steps=3)
                                          for k in ("payload", None)],
    # chapter 9, impedance and force control (notebook 08)
    "impedance": lambda: interaction.impedance_control(),
    "impedance_hold": lambda: interaction.impedance_control(reference=_hold(), duration=3.0),
    "force": lambda: [interaction.force_control(loop) for loop in force.LOOPS],
    "force_payload": lambda: [interaction.force_control(loop, payload=PAYLOAD, duration=5.0) for loop in force.LOOPS],
    "force_drift": lambda: interaction.force_control("velocity", f_d=(2.0, 0.0, 40.0), check=False, duration=3.0),
    "parallel": lambda: [interaction.parallel_force_position(feedforward=f, project=p)
                         for f, p in ((False, True), (True, True), (False, False))],
    "tip_drag": _drag,
    "recorded_drag": lambda: interaction.recorded_drag(),
    # chapter 10, potentials (notebook 09)
    "slaloms": lambda: [ep.potential_field(**c) for c in ep.SLALOMS],
    "local_minimum": lambda: ep.potential_field(**ep.LOCAL_MINIMUM, duration=30.0),
    "undamped": lambda: [ep.potential_field(damping=0.0, stop=False, duration=10.0, substeps=s) for s in (1, 2)],
    "dynamic_chase": lambda: ep.scripted_chase(model="dynamic", laps=0.25),
}
"""Every dynamic experiment of notebooks 06-09, with the notebooks' arguments (except where noted)."""


@pytest.mark.parametrize("name", sorted(EXPERIMENTS))
def test_c_law_in_numba_engine_reproduces_experiment(monkeypatch, name):
    numba_result, n_numba = _run(monkeypatch, EXPERIMENTS[name], use_c=False)
    c_result, n_c = _run(monkeypatch, EXPERIMENTS[name], use_c=True)
    assert n_numba > 0 and n_c == n_numba
    _assert_same(numba_result, c_result)


def _adaptive(parameters):
    return adaptive.controller(adaptive.Gains(), None, parameters)


def _max_diff(a, b):
    return max(float(np.abs(a.q - b.q).max()), float(np.abs(a.tau - b.tau).max()))


@pytest.mark.parametrize("make", [computed_torque.controller, robust.controller, lambda: _adaptive("base"),
                                  lambda: _adaptive("full"), pd_gravity.controller, operational_space.controller],
                         ids=["computed_torque", "robust", "adaptive_base", "adaptive_full", "pd_gravity",
                              "operational_space"])
def test_whole_loop_in_c_reproduces_the_30_s_run(make):
    ctrl, plant = make(), Plant(payload=PAYLOAD)
    a = simulate(ctrl, plant)
    b = simulate_c(ctrl, plant)
    assert len(b) == len(a) == 30001 and b.status == "ok"
    assert _max_diff(a, b) <= TOL
    for key in ("x", "qd", "h"):
        assert np.abs(getattr(a, key) - getattr(b, key)).max() <= TOL, key
    for key, value in a.extras.items():
        assert np.abs(value - b.extras[key]).max() <= TOL * max(1.0, np.abs(value).max()), key
    # the tracking itself is not trivial: the payload moves the path by millimetres
    assert np.abs(a.q_d - a.q).max() > 1e-4


def test_whole_loop_in_c_with_friction_and_torque_limits():
    ctrl = computed_torque.controller()
    plant = Plant(payload=PAYLOAD, **joint_control.FRICTION, torque_limit=(3.0, 1.2, 200.0, 0.008))
    for substeps in (1, 3):
        a = simulate(ctrl, plant, duration=10.0, substeps=substeps)
        b = simulate_c(ctrl, plant, duration=10.0, substeps=substeps)
        assert np.any(np.abs(a.tau) == plant.limits)  # the limits act (peaks of 5.7, 1.6 and 0.011 N m without)
        assert _max_diff(a, b) <= TOL


def test_whole_loop_in_c_dragged_by_a_spring():
    rest = joint_reference(duration=0.01)[1][0, REF_X : REF_X + 4]
    ref = interaction.hold_reference(rest, duration=3.0)
    plant = Plant(environment=point_spring, environment_params=(0.8, 0.4, 0.5, 2000.0, 150.0))
    ctrl = impedance.controller(impedance.Gains(), ScaraParameters())
    a = simulate(ctrl, plant, reference=ref, duration=3.0)
    b = simulate_c(ctrl, plant, reference=ref, duration=3.0)
    assert np.abs(a.x[-1, :2] - rest[:2]).max() > 0.01  # the spring pulled the tip away from rest
    assert _max_diff(a, b) <= TOL


def test_free_space_is_the_c_no_environment():
    ctrl = computed_torque.controller()
    _, ref = joint_reference(duration=1.0)
    runs = []
    for env in (None, "scara_no_environment"):
        out = _buffers(ctrl, len(ref))
        runs.append((c_engine.run_c("computed_torque", ctrl.gains, ctrl.model, np.zeros(0), np.zeros(40), Plant(),
                                    env, np.zeros(0), ref, 1e-3, 1, ref[0, :4].copy(), np.zeros(4),
                                    np.full(4, 50.0), out), out))
    assert runs[0][0] == runs[1][0] == (0, len(ref), 0)
    assert np.array_equal(runs[0][1]["q"], runs[1][1]["q"]) and np.all(runs[1][1]["h"] == 0.0)


@pytest.mark.parametrize("run", ["impedance", "force_position", "parallel"])
def test_whole_loop_in_c_against_the_plate(run):
    plane = interaction.make_plane()
    ref = joint_reference()
    q0 = interaction.surface_start(ref[1], plane)
    ctrl = {"impedance": lambda: impedance.controller(impedance.Gains(), ScaraParameters()),
            "force_position": lambda: force.controller("position", force.PositionLoopGains(), (0.0, 0.0, 40.0)),
            "parallel": lambda: parallel.controller(parallel.Gains(force.PositionLoopGains()), (0.0, 0.0, 40.0))}[run]()
    plant = interaction.contact_plant(plane)
    a = simulate(ctrl, plant, reference=ref, q0=q0)
    b = simulate_c(ctrl, plant, reference=ref, q0=q0)
    assert np.abs(a.h).max() > 10.0  # in contact, tens of newtons
    assert _max_diff(a, b) <= TOL
    assert np.abs(a.h - b.h).max() <= 1e3 * TOL  # N: the plane's 5000 N/m times the path's 1e-9 m


def test_whole_loop_in_c_in_a_potential_field():
    fld = ep.make_field(ep.SLALOMS[0]["goal"], ep.SLALOMS[0]["obstacles"])
    plant = field_plant(fld, ep.DAMPING)
    ctrl = gravity_compensation.controller(plant.true_params)
    n = 5001
    ref = (np.arange(n) * 1e-3, np.zeros((n, 24)))
    q0 = np.array([0.3, 1.2, 0.1, 0.0])
    a = simulate(ctrl, plant, reference=ref, duration=5.0, q0=q0, qd0=np.zeros(4))
    b = simulate_c(ctrl, plant, reference=ref, duration=5.0, q0=q0, qd0=np.zeros(4))
    assert np.abs(a.x[-1, :2] - a.x[0, :2]).max() > 0.05  # the field moved the arm
    assert _max_diff(a, b) <= TOL


def test_divergence_stops_both_at_the_same_sample():
    ctrl, limit = computed_torque.controller(), (50.0, 50.0, 10.0, 0.05)  # the wrist turns faster within 30 s
    with pytest.raises(SimulationDiverged) as a:
        simulate(ctrl, speed_limit=limit)
    with pytest.raises(SimulationDiverged) as b:
        simulate_c(ctrl, speed_limit=limit)
    assert a.value.time == b.value.time
    assert a.value.result.status == b.value.result.status
    assert len(a.value.result) == len(b.value.result) > 0
    assert _max_diff(a.value.result, b.value.result) <= TOL


def _buffers(ctrl, n):
    out = {"q": np.zeros((n, 4)), "qd": np.zeros((n, 4)), "tau": np.zeros((n, 4)), "x": np.zeros((n, 4)),
           "h": np.zeros((n, 6)), "state": np.zeros((n, len(ctrl.state0))), "P": ScaraParameters().as_array()}
    return out


@pytest.mark.parametrize("where", [("ref", (5, 0)), ("gains", (0,))])
def test_a_law_reporting_a_non_finite_input_stops_the_c_run(where):
    ctrl = computed_torque.controller()
    _, ref = joint_reference(duration=0.02)
    ref = ref.copy()
    gains = ctrl.gains.copy()
    target, index = where
    (ref if target == "ref" else gains)[index] = np.nan
    out = _buffers(ctrl, len(ref))
    status, samples, cause = c_engine.run_c("computed_torque", gains, ctrl.model, np.zeros(0), np.zeros(40), Plant(),
                                            None, np.zeros(0), ref, 1e-3, 1, ref[0, :4].copy(), np.zeros(4),
                                            np.full(4, 50.0), out)
    assert c_engine.C_STATUS[status] == "SCARA_ERR_NOT_FINITE"
    assert cause == 3  # SCARA_SIM_LAW_FAILED
    assert samples == (5 if target == "ref" else 0)
    assert np.all(out["q"][samples:] == 0.0) and np.all(np.isfinite(out["q"][:samples]))


def test_the_numba_wrapper_turns_a_c_failure_into_a_non_finite_torque():
    ctrl = c_controller(computed_torque.controller())
    _, ref = joint_reference(duration=0.01)
    q = ref[0, :4].copy()
    tau = np.zeros(4)
    args = (ref[0].copy(), np.zeros(6), ctrl.gains, ctrl.model, np.zeros(0), np.zeros(40), tau)
    ctrl.law(0.0, 1e-3, q, np.zeros(4), *args)
    expected = np.zeros(4)
    computed_torque.controller().law(0.0, 1e-3, q, np.zeros(4), *args[:-1], expected)
    assert np.all(np.isfinite(tau)) and np.array_equal(tau, expected)
    q[1] = np.nan  # scara_computed_torque_law returns SCARA_ERR_NOT_FINITE and leaves tau alone
    ctrl.law(0.0, 1e-3, q, np.zeros(4), *args)
    assert np.all(np.isnan(tau))


def test_a_singular_c_law_stops_both_engines_as_the_numba_law():
    ctrl = operational_space.controller()
    q0 = np.array([0.3, 0.0, 0.1, 0.0])  # theta2 = 0: the arm stretched, J_A singular
    runs = []
    for run in (lambda: simulate(ctrl, q0=q0), lambda: simulate(c_controller(ctrl), q0=q0),
                lambda: simulate_c(ctrl, q0=q0)):
        with pytest.raises(SimulationDiverged) as err:
            run()
        runs.append(err.value)
    assert [e.time for e in runs] == [0.0] * 3 and [len(e.result) for e in runs] == [0] * 3
    assert runs[0].result.status == runs[1].result.status == runs[2].result.status
    assert "SCARA_ERR_SINGULAR" in str(runs[2])


def _bad_law_controller():
    from numba import njit

    @njit(LAW_SIG)
    def other_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
        for i in range(4):
            tau[i] = 0.0

    return Controller("other", other_law, np.zeros(0), np.array(ScaraParameters().as_array()), np.zeros(0), 0)


@pytest.mark.parametrize("kwargs, match", [
    ({"dt": 0.0}, "dt"), ({"dt": True}, "dt"), ({"duration": "30"}, "duration"), ({"substeps": 0}, "substeps"),
    ({"substeps": 1.5}, "substeps"), ({"q0": (0.0, 0.0)}, "q0"), ({"qd0": (np.nan, 0, 0, 0)}, "qd0"),
    ({"speed_limit": -1.0}, "speed_limit"), ({"plant": "robot"}, "plant"), ({"reference": (1, 2)}, "reference"),
    ({"duration": 40.0}, "duration"), ({"controller": "computed torque"}, "controller"),
    ({"controller": "bad_law"}, "controller.law"),
    ({"controller": "short_gains"}, "gains"),
    ({"plant": "spring_env"}, "plant.environment"),
])
def test_simulate_c_refuses_bad_arguments(kwargs, match):
    args = {"controller": computed_torque.controller(), "duration": 0.01, **kwargs}
    if args["controller"] == "bad_law":
        args["controller"] = _bad_law_controller()
    elif args["controller"] == "short_gains":
        c = computed_torque.controller()
        args["controller"] = Controller(c.name, c.law, c.gains[:4], c.model, c.state0, c.work_size)
    if args.get("plant") == "spring_env":
        from test_sim_engine import spring_environment
        args["plant"] = Plant(environment=spring_environment, environment_params=np.zeros(7))
    with pytest.raises(ScaraValueError, match=re.escape(match)):
        simulate_c(**args)


def test_c_controller_refuses_a_law_without_c_version():
    with pytest.raises(ScaraValueError, match="no C version"):
        c_controller(_bad_law_controller())


# ---------------------------------------------------------------------------------------------------------
# The real-time example

QUINTIC = (np.array([0.0, 0.5, 0.0, 0.0]), np.array([0.8, 1.5, 0.1, 0.5]))
"""``q_a``, ``q_b`` of rt_loop.c's reference."""


def _quintic(seconds, dt=1e-3):
    n = int(round(seconds / dt)) + 1
    t = np.arange(n) * dt
    u = t / seconds
    s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
    ds = 30.0 * u * u * (1.0 - 2.0 * u + u * u) / seconds
    dds = 60.0 * u * (1.0 - 3.0 * u + 2.0 * u * u) / seconds**2
    qa, qb = QUINTIC
    ref = np.zeros((n, 24))
    ref[:, REF_Q : REF_Q + 4] = qa + (qb - qa) * s[:, None]
    ref[:, REF_QD : REF_QD + 4] = (qb - qa) * ds[:, None]
    ref[:, REF_QDD : REF_QDD + 4] = (qb - qa) * dds[:, None]
    return t, ref


def _parse(text):
    lines = {}
    for line in text.strip().splitlines():
        key, *values = line.split()
        lines[key] = values
    return lines


def test_rt_loop_builds_runs_and_tracks_as_the_engine():
    os.makedirs(os.path.join(C_DIR, "build"), exist_ok=True)
    with open(os.path.join(C_DIR, "build", ".lock"), "w") as lock:  # the lock of scara.native.build
        fcntl.flock(lock, fcntl.LOCK_EX)
        subprocess.run(["make", "-s", "-C", C_DIR, "rt"], check=True, capture_output=True)
    done = subprocess.run([os.path.join(C_DIR, "build", "rt_loop"), "1", "4"], check=True, capture_output=True,
                          text=True, timeout=60)
    out = _parse(done.stdout)
    assert int(out["samples"][0]) == 1001
    for key in ("jitter_median_p99_max_us", "control_step_median_p99_max_us", "plant_step_median_p99_max_us"):
        median, p99, worst = (float(v) for v in out[key])
        assert 0.0 <= median <= p99 <= worst and math.isfinite(worst)
    assert int(out["missed_deadlines"][0]) >= 0
    err = np.array([float(v) for v in out["max_abs_error"]])
    final = np.array([float(v) for v in out["final_q"]])
    r = simulate(computed_torque.controller(), Plant(payload=4.0), reference=_quintic(1.0), duration=1.0)
    assert np.abs(err - np.abs(r.q_d - r.q).max(axis=0)).max() <= TOL
    assert np.abs(final - r.q[-1]).max() <= TOL
    assert err[2] > 1e-3  # the unknown 4 kg pulls the vertical joint by millimetres: a real tracking error


@pytest.mark.skipif(shutil.which("g++") is None, reason="no C++ compiler on this machine (.ci/run installs gcc only)")
def test_the_simulation_header_is_valid_cpp():
    done = subprocess.run(["g++", "-std=c++11", "-fsyntax-only", "-Wall", "-Wextra", "-Werror", "-pedantic", "-x",
                           "c++", os.path.join(C_DIR, "scara_sim.h")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
