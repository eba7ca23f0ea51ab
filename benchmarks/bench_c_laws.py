"""µs per control step of every C law (scara/c/scara_laws.h) against its numba law and the Python model.

Run ``make native && python benchmarks/bench_c_laws.py`` (two to four minutes; ``--steps N`` for fewer
C and numba steps, ``--python-steps N`` for the Python ones). For each law of
:data:`scara.control.c_laws.LAWS`, with the book's controller, the inputs are the rows of 2 s of its
chapter's run (``scara.sim.simulate`` of the experiment: the measured ``q``, ``qd``, ``h`` and the
reference row), cycled; the law's state evolves from step to step as in a run.

* C: ``scara_bench_law`` calls the law ``--steps`` times (default 10^6) through a function pointer and
  reads ``clock_gettime(CLOCK_MONOTONIC)`` just before and after each call, inside C;
* numba: the numba law called ``--steps`` times in an ``@njit`` loop, timed per call with the same clock
  (``scara_bench_clock_ns`` called from the loop through ctypes); numba may inline the law into the loop,
  which C's function pointer cannot;
* Python: one step written with :class:`scara.Scara`'s methods (``inertia``, ``coriolis``, ``regressor``,
  ``analytic_jacobian``..., numpy for the rest), ``--python-steps`` times (default 10^4), timed with
  ``time.perf_counter_ns``; its torques are compared with C's on the same inputs (column ``Py-C rel``,
  relative to the step's largest torque: a third check, numpy's products summing in another order).

Printed: median, 99.9th percentile and maximum per step, µs, and the ratios of the medians, all measured
in this run; the timer's own cost (an empty interval between the two clock reads, included in every
number) and the machine's 1-minute load before and after. The maximum of 10^6 steps on a shared machine
is set by the scheduler (a preempted step), not by the law. Nothing is asserted.
"""

import argparse
import ctypes
import datetime
import os
import pathlib
import platform
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from numba import njit  # noqa: E402

from scara import Scara, native  # noqa: E402
from scara.constants import DT  # noqa: E402
from scara.control import (  # noqa: E402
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
from scara.loop_interface import REF_Q, REF_QD, REF_QDD, REF_X, REF_XD, REF_XDD  # noqa: E402

RUN_SECONDS = 2.0
P = native.DOUBLE_P
_CLOCK = native.function("scara_bench_clock_ns")


# --- the inputs: 2 s of each chapter's run ---------------------------------------------------------

def chapter_run(name):
    """``(controller, t, q, qd, ref, h)`` rows of 2 s of the run of ``name``'s chapter experiment."""
    from scara import experiments
    from scara.experiments import interaction
    from scara.sim import joint_reference

    D = RUN_SECONDS
    reference = joint_reference(DT, D)
    if name == "gravity_compensation":
        ctrl, r = gravity_compensation.controller(), experiments.potential_field(duration=D, stop=False)
        return ctrl, r.t, r.q, r.qd, np.zeros((len(r.t), 24)), r.h
    if name in ("pd_gravity", "computed_torque", "operational_space"):
        module = {"pd_gravity": pd_gravity, "computed_torque": computed_torque, "operational_space": operational_space}
        ctrl, r = module[name].controller(), experiments.path_tracking(name, duration=D)
    elif name == "robust":
        ctrl, r = robust.controller(), experiments.robust_control(duration=D)
    elif name.startswith("adaptive"):
        parameters = name.split("_")[1]
        ctrl = adaptive.controller(parameters=parameters)
        r = experiments.adaptive_control(parameters=parameters, duration=D)
    elif name == "impedance":
        ctrl, r = impedance.controller(), experiments.impedance_control(duration=D, reference=reference)
    elif name in ("position_loop", "velocity_loop"):
        loop = name.split("_")[0]
        ctrl, r = force.controller(loop), experiments.force_control(loop, duration=D, reference=reference)
    else:
        reference = interaction.projected_reference(interaction.make_plane(), DT, D)
        ctrl, r = parallel.controller(), experiments.parallel_force_position(duration=D, reference=reference)
    return ctrl, r.t, r.q, r.qd, np.ascontiguousarray(reference[1][: len(r.t)]), r.h


# --- C and numba loops ------------------------------------------------------------------------------

def c_times(name, ctrl, rows, steps):
    """Per-step ns of the C law over ``steps`` calls (``name=None``: the empty timer interval)."""
    t, q, qd, ref, h = (np.array(a, dtype=float) for a in rows)  # writable C-contiguous copies
    law = c_laws.LAW_POINTER() if name is None else ctypes.cast(c_laws.c_function(name), c_laws.LAW_POINTER)
    state, work, tau, times = ctrl.state0.copy(), np.zeros(ctrl.work_size), np.zeros(4), np.empty(steps)
    gains, model = np.ascontiguousarray(ctrl.gains), np.ascontiguousarray(ctrl.model)
    ptr = [a.ctypes.data_as(P) if a.size else None for a in (t, q, qd, ref, h, gains, model, state, work, tau, times)]
    status = native.function("scara_bench_law")(law, steps, len(t), DT, *ptr)
    native.check_status(status, f"scara_{name}_law")
    return times


@njit
def _numba_loop(law, steps, dt, t, q, qd, ref, h, gains, model, state, work, tau, times):
    m = t.shape[0]
    for k in range(steps):
        r = k % m
        t0 = _CLOCK()
        law(t[r], dt, q[r], qd[r], ref[r], h[r], gains, model, state, work, tau)
        t1 = _CLOCK()
        times[k] = t1 - t0


@njit
def _empty_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    pass


def numba_times(ctrl, rows, steps, law=None):
    """Per-step ns of the numba law called from an ``@njit`` loop (compiled on a short first run)."""
    t, q, qd, ref, h = (np.array(a, dtype=float) for a in rows)  # writable C-contiguous copies
    law = ctrl.law if law is None else law
    times = np.empty(steps)
    for n in (10, steps):
        state, work, tau = ctrl.state0.copy(), np.zeros(ctrl.work_size), np.zeros(4)
        _numba_loop(law, n, DT, t, q, qd, ref, h, ctrl.gains, ctrl.model, state, work, tau, times)
    return times


# --- the Python model: one step of each law with Scara's methods -------------------------------------

def _task_state(robot, q, qd):
    T = robot.fkine(q)
    x = np.array([T[0, 3], T[1, 3], T[2, 3], q[0] + q[1] + q[3]])
    return x, robot.analytic_jacobian(q) @ qd


def _task_torque(robot, q, qd, a, h):
    y = np.linalg.solve(robot.analytic_jacobian(q), a - robot.analytic_jacobian_dot(q, qd) @ qd)
    return robot.inverse_dynamics(q, qd, y) - robot.jacobian(q).T @ h


def _h_A(h):
    return -np.array([h[0], h[1], h[2], h[5]])


def _py_joint(name, robot, g, q, qd, ref, state, dt):
    e, ed = ref[REF_Q:REF_Q + 4] - q, ref[REF_QD:REF_QD + 4] - qd
    if name == "gravity_compensation":
        return robot.gravity(q)
    if name == "pd_gravity":
        return g[:4] * e + g[4:8] * ed + robot.gravity(q)
    if name == "computed_torque":
        return robot.inverse_dynamics(q, qd, ref[REF_QDD:REF_QDD + 4] + g[4:8] * ed + g[:4] * e)
    if name == "robust":
        z = g[10:].reshape(4, 8) @ np.concatenate([e, ed])
        nz = np.linalg.norm(z)
        w = g[8] * z / nz if nz >= g[9] else g[8] / g[9] * z
        y = ref[REF_QDD:REF_QDD + 4] + g[4:8] * ed + g[:4] * e + w
        return np.diag(robot.inertia(q)) * y + np.diag(robot.coriolis(q, qd)) * qd + robot.gravity(q)
    lam = g[4:8]
    regressor = robot.regressor_base if name == "adaptive_base" else robot.regressor
    Y = regressor(q, qd, ref[REF_QD:REF_QD + 4] + lam * e, ref[REF_QDD:REF_QDD + 4] + lam * ed)
    sigma = ed + lam * e
    tau = Y @ state + g[:4] * sigma
    state += dt * g[8:] * (Y.T @ sigma)
    return tau


def _py_task(name, robot, g, q, qd, ref, h, state, dt):
    x, xd = _task_state(robot, q, qd)
    xt, xdt, xdd = ref[REF_X:REF_X + 4] - x, ref[REF_XD:REF_XD + 4] - xd, ref[REF_XDD:REF_XDD + 4]
    M, KD, KP = g[:4], g[4:8], g[8:12]
    if name == "operational_space":
        return _task_torque(robot, q, qd, xdd + g[4:8] * xdt + g[:4] * xt, h)
    if name == "impedance":
        return _task_torque(robot, q, qd, xdd + (KD * xdt + KP * xt - _h_A(h)) / M, h)
    if name == "velocity_loop":
        xF = g[12:16] * (np.append(g[16:19], 0.0) - _h_A(h))
        return _task_torque(robot, q, qd, (-KD * xd + KP * xF) / M, h)
    ef = np.append(g[20:23], 0.0) - _h_A(h)
    if name == "position_loop":
        if state[0] == 0.0:
            state[:] = 1.0, *x
        a = (-KD * xd + KP * (state[1:] + g[12:16] * ef - x)) / M
        state[1:] += g[16:20] * ef * dt
    else:
        ff = g[23]
        a = ff * xdd + (KD * (ff * ref[REF_XD:REF_XD + 4] - xd) + KP * (xt + state + g[12:16] * ef)) / M
        state += g[16:20] * ef * dt
    return _task_torque(robot, q, qd, a, h)


def python_step(name, robot, ctrl, t, dt, q, qd, ref, h, state):
    """One step of ``name`` through ``robot``'s Python methods; ``state`` updated in place; the torque (4,)."""
    if name in ("operational_space", "impedance", "position_loop", "velocity_loop", "parallel"):
        return _py_task(name, robot, ctrl.gains, q, qd, ref, h, state, dt)
    return _py_joint(name, robot, ctrl.gains, q, qd, ref, state, dt)


def python_times(name, ctrl, rows, steps):
    """Per-step ns of :func:`python_step`, and its largest torque difference from C's, relative."""
    robot = Scara()  # the book's controllers believe the book's robot
    t, q, qd, ref, h = rows
    state_py, state_c = ctrl.state0.copy(), ctrl.state0.copy()
    times, worst = np.empty(steps), 0.0
    for k in range(steps):
        r = k % len(t)
        t0 = time.perf_counter_ns()
        tau = python_step(name, robot, ctrl, t[r], DT, q[r], qd[r], ref[r], h[r], state_py)
        times[k] = time.perf_counter_ns() - t0
        tau_c, state_c, _ = c_laws.step(ctrl, t[r], q[r], qd[r], ref[r], h[r], state_c)
        worst = max(worst, float(np.max(np.abs(tau - tau_c)) / max(np.max(np.abs(tau_c)), 1.0)))
    return times, worst


# --- the table ---------------------------------------------------------------------------------------

def _stats(ns):
    us = np.asarray(ns) / 1e3
    return float(np.median(us)), float(np.percentile(us, 99.9)), float(us.max())


def measure(steps, python_steps):
    """Rows ``(law, C stats, numba stats, Python stats, Python vs C difference)`` and the timer floors."""
    rows, first = [], None
    for name in c_laws.SIZES:
        ctrl, *inputs = chapter_run(name)
        first = first or (ctrl, inputs)
        c = _stats(c_times(name, ctrl, inputs, steps))
        nb = _stats(numba_times(ctrl, inputs, steps))
        py_ns, worst = python_times(name, ctrl, inputs, python_steps)
        rows.append((name, c, nb, _stats(py_ns), worst))
        print(f"  {name}: C {c[0]:.3f} µs, numba {nb[0]:.3f} µs, Python {rows[-1][3][0]:.1f} µs", flush=True)
    ctrl, inputs = first
    floors = (_stats(c_times(None, ctrl, inputs, steps)), _stats(numba_times(ctrl, inputs, steps, _empty_law)))
    return rows, floors


def table(rows, floors, steps, python_steps):
    """The printed table (plain text, also what benchmarks/README.md holds)."""
    head = (f"{'law':22s} {'C med':>7s} {'p99.9':>7s} {'max':>8s} {'numba med':>9s} {'p99.9':>7s} {'max':>8s}"
            f" {'Python med':>10s} {'max':>8s} {'numba/C':>8s} {'Py/C':>6s} {'Py-C rel':>9s}")
    lines = [f"µs per control step: C and numba over {steps} steps, Python over {python_steps}", head, "-" * len(head)]
    for name, c, nb, py, worst in rows:
        lines.append(f"{name:22s} {c[0]:7.3f} {c[1]:7.3f} {c[2]:8.1f} {nb[0]:9.3f} {nb[1]:7.3f} {nb[2]:8.1f}"
                     f" {py[0]:10.1f} {py[2]:8.1f} {nb[0] / c[0]:8.2f} {py[0] / c[0]:6.0f} {worst:9.1e}")
    (c, nb) = floors
    lines.append(f"{'(empty: timer only)':22s} {c[0]:7.3f} {c[1]:7.3f} {c[2]:8.1f}"
                 f" {nb[0]:9.3f} {nb[1]:7.3f} {nb[2]:8.1f}")
    return "\n".join(lines)


def main(argv=None):
    """Measure and print the table.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (default ``sys.argv[1:]``).
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=10**6, help="C and numba steps per law (default 10^6)")
    parser.add_argument("--python-steps", type=int, default=10**4, help="Python steps per law (default 10^4)")
    args = parser.parse_args(argv)
    load0 = os.getloadavg()[0]
    print(f"{datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC, Python {platform.python_version()},"
          f" {platform.processor() or platform.machine()}, os.cpu_count() = {os.cpu_count()}, load {load0:.2f}")
    rows, floors = measure(args.steps, args.python_steps)
    print(table(rows, floors, args.steps, args.python_steps))
    print(f"1-minute load average: {load0:.2f} before, {os.getloadavg()[0]:.2f} after")


if __name__ == "__main__":
    main()
