"""The whole closed loop in C against the numba engine, measured in one run, and the 1 kHz loop's jitter.

Run ``python benchmarks/bench_c_loop.py [seconds]`` after ``make -C scara/c`` (about a minute; the real-time
example runs ``seconds``, default 5 s). It prints, for a 30 s run at 1 kHz (30 001 samples) of each controller
(computed torque, robust and adaptive with the report's unknown 4 kg; impedance and parallel force/position
against the plane of the force chapter):

* the numba engine (:func:`scara.sim.simulate`), the numba engine with the C law inside
  (:func:`scara.sim.c_engine.c_controller`) and the whole loop in C (:func:`scara.sim.c_engine.simulate_c`):
  ms per run, the call from Python with its checks; then the bare loops (the engine's kernel and
  ``scara_simulate`` called on prepared arrays), and the ratio numba / C of each;
* the largest difference of ``q`` (rad, m) and ``tau`` (N m, N) between the numba run and the C run;
* the C law inside the numba engine: the first call's compile (once per process and law: not cached).

Then it builds ``scara/c/build/rt_loop`` (``make -C scara/c rt``) and runs it: the 1 kHz loop's wake-up jitter
(median, p99 and max of ``|actual - nominal|``), the control sample's and the plant step's times, the missed
deadlines. Kernel timings are the thread's CPU time, smallest of 7 repeats; the jitter is wall time on a shared
machine (the scheduler's, not the loop's). Nothing is asserted.
"""

import os
import pathlib
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scara import ScaraParameters, native  # noqa: E402
from scara.constants import PAYLOAD  # noqa: E402
from scara.control import adaptive, computed_torque, force, impedance, parallel, robust  # noqa: E402
from scara.experiments import interaction  # noqa: E402
from scara.sim import Plant, engine, joint_reference, simulate  # noqa: E402
from scara.sim.c_engine import _environment, c_controller, c_law_name, run_c, simulate_c  # noqa: E402

REPEAT = 7


def timed(fn, repeat=REPEAT):
    """Smallest CPU time of this thread over ``repeat`` calls (s) and the last result."""
    times = []
    for _ in range(repeat):
        t0 = time.thread_time()
        result = fn()
        times.append(time.thread_time() - t0)
    return min(times), result


def cases():
    """``(label, controller, plant, reference, q0)`` of the runs timed."""
    ref = joint_reference()
    plane = interaction.make_plane()
    q0 = interaction.surface_start(ref[1], plane)
    plate = interaction.contact_plant(plane)
    f_d = (0.0, 0.0, 40.0)
    loaded = Plant(payload=PAYLOAD)
    return [
        ("computed_torque", computed_torque.controller(), loaded, ref, None),
        ("robust", robust.controller(), loaded, ref, None),
        ("adaptive_base", adaptive.controller(adaptive.Gains(), None, "base"), loaded, ref, None),
        ("adaptive_full", adaptive.controller(adaptive.Gains(), None, "full"), loaded, ref, None),
        ("impedance, plate", impedance.controller(impedance.Gains(), ScaraParameters()), plate, ref, q0),
        ("parallel, plate", parallel.controller(parallel.Gains(force.PositionLoopGains()), f_d), plate,
         interaction.projected_reference(plane), q0),
    ]


def bare_loops(ctrl, plant, ref, q0):
    """The numba kernel and ``scara_simulate`` on prepared arrays: ``(numba s, C s)``."""
    run = engine.prepare(ctrl, plant, ref, 1e-3, 1, 30.0, q0, None, engine.SPEED_LIMIT)
    p = run.plant
    args = (np.array(p.viscous), np.array(p.coulomb), p.coulomb_speed, np.array(p.limits),
            np.array(p.environment_params), run.speed_limit)

    def numba_loop():
        return engine._engine(ctrl.law, p.environment, p.has_environment, run.ref, run.dt, 1, run.q0, run.qd0,
                              run.gains, run.model, run.state.copy(), run.work, run.P, *args, *run.out.values())

    law, env = c_law_name(ctrl), _environment(p)

    def c_loop():
        return run_c(law, run.gains, run.model, run.state.copy(), run.work, p, env, args[4], run.ref, run.dt, 1,
                     run.q0, run.qd0, run.speed_limit, {**run.out, "P": run.P})

    return timed(numba_loop)[0], timed(c_loop)[0]


def loop_table():
    print("Closed loop, 30 s at 1 kHz (30001 samples), RK4 1 substep; ms per run (thread CPU time, min of 7)")
    print(f"{'controller':18s} {'numba':>8s} {'C law in':>9s} {'all C':>8s} {'numba/C':>8s}  "
          f"{'bare numba':>10s} {'bare C':>8s} {'numba/C':>8s}  {'max |dq|, |dtau|':>18s}  {'C law compile':>13s}")
    for case in cases():
        print(row(*case))


def row(label, ctrl, plant, ref, q0):
    """One line of the table: the three ways, the bare loops, the agreement and the C law's compile."""
    t_numba, a = timed(lambda: simulate(ctrl, plant, reference=ref, q0=q0))
    t0 = time.perf_counter()
    cc = c_controller(ctrl)
    simulate(cc, plant, reference=ref, q0=q0, duration=0.002)
    compile_s = time.perf_counter() - t0
    t_cin, _ = timed(lambda: simulate(cc, plant, reference=ref, q0=q0))
    t_c, b = timed(lambda: simulate_c(ctrl, plant, reference=ref, q0=q0))
    bare_numba, bare_c = bare_loops(ctrl, plant, ref, q0)
    dq, dtau = np.abs(a.q - b.q).max(), np.abs(a.tau - b.tau).max()
    return (f"{label:18s} {1e3 * t_numba:8.2f} {1e3 * t_cin:9.2f} {1e3 * t_c:8.2f} {t_numba / t_c:8.2f}  "
            f"{1e3 * bare_numba:10.2f} {1e3 * bare_c:8.2f} {bare_numba / bare_c:8.2f}  "
            f"{dq:8.1e}, {dtau:8.1e}  {compile_s:11.2f} s")


def rt_table(seconds):
    subprocess.run(["make", "-s", "-C", str(native.C_DIR), "rt"], check=True)
    exe = os.path.join(native.C_DIR, "build", "rt_loop")
    load = os.getloadavg()[0]
    out = subprocess.run([exe, str(seconds)], check=True, capture_output=True, text=True).stdout
    print(f"\nrt_loop {seconds:g} s at 1 kHz (computed torque, generated plant, 4 kg unknown payload); "
          f"1-min load {load:.2f} -> {os.getloadavg()[0]:.2f}")
    print(out.rstrip())


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 5.0
    print(f"Python {sys.version.split()[0]}; os.cpu_count() = {os.cpu_count()}; 1-min load {os.getloadavg()[0]:.2f}")
    loop_table()
    rt_table(seconds)


if __name__ == "__main__":
    main()
