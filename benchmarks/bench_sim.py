"""Timings of the simulation engine against Python loops doing the same work, measured in one run.

Run ``python benchmarks/bench_sim.py`` (one to two minutes). For a 30 s run at 1 kHz (30 001
samples, RK4 with the default substeps) it prints:

* every controller found in ``scara/control/`` whose module has a ``controller()`` factory, built with
  its defaults and run warm by :func:`scara.sim.simulate`: ms per run (median of repeats);
* the arithmetic bound: one ``@njit`` loop doing computed torque's run with direct calls only (pose
  and Jacobian, the law's inverse dynamics, ``4 * substeps`` forward dynamics of RK4), with no function
  pointer, no logging and no checks;
* two peers stepping computed torque and the same RK4 plant from a Python loop: over our numpy model
  (``Scara.inverse_dynamics``, ``Scara.forward_dynamics``) and over pinocchio (``crba`` plus the rotor
  coupling, ``nonLinearEffects``, ``np.linalg.solve``; ``benchmarks/_pin_scara.py``), each timed on
  the first 3 s and scaled, with their largest joint difference from the engine;
* the ratios, all measured in this run;
* the substeps convergence study (computed torque, 30 s at 1 kHz: state difference to 32 substeps);
* numba's first compile (fresh interpreter, empty ``NUMBA_CACHE_DIR``) and the cached load in a new
  interpreter, as wall time and as the process's CPU time (less sensitive to a loaded machine), with
  the engine's cache hits (the law comes in as a first-class function, so the
  engine compiled once serves every controller and every process).

Kernel timings are CPU time of the thread, smallest of repeats; nothing is asserted.
"""

import importlib
import os
import pathlib
import pkgutil
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from numba import njit  # noqa: E402

import scara.control as control_package  # noqa: E402
from scara import Scara, ScaraParameters  # noqa: E402
from scara import compiled as _c  # noqa: E402
from scara.control import computed_torque  # noqa: E402
from scara.loop_interface import REF_Q, REF_QD, REF_QDD  # noqa: E402
from scara.sim import SUBSTEPS, joint_reference, simulate  # noqa: E402
from scara.sim.step import pose_into  # noqa: E402

REPEAT = 7
PEER_SECONDS = 3.0
DT = 1e-3


def timed(fn, repeat):
    """Smallest CPU time of this thread over ``repeat`` calls (s) and the last result.

    CPU time (``time.thread_time``) rather than wall time: on a shared machine the wall clock also counts
    the time other processes held the core; the minimum drops the repeats slowed by cache evictions."""
    times = []
    for _ in range(repeat):
        t0 = time.thread_time()
        result = fn()
        times.append(time.thread_time() - t0)
    return min(times), result


def controllers():
    """``(name, Controller)`` for every module of ``scara.control`` with a ``controller()`` factory."""
    found = []
    for info in pkgutil.iter_modules(control_package.__path__):
        module = importlib.import_module(f"scara.control.{info.name}")
        factory = getattr(module, "controller", None)
        if callable(factory):
            found.append((info.name, factory()))
    return found


@njit(cache=True)
def arithmetic_bound(ref, P, gains, dt, substeps):
    """The arithmetic of computed torque's run and nothing else: per sample the pose and Jacobian, the law
    (inverse dynamics) and ``4 * substeps`` forward dynamics of RK4, all direct calls, with no function
    pointer, no logging and no checks. Serial, as any integrator is: each stage needs the one before."""
    n = ref.shape[0]
    T = np.empty((4, 4))
    J = np.empty((6, 4))
    B = np.empty((4, 4))
    C = np.empty((4, 4))
    g = np.empty(4)
    rhs = np.empty(4)
    x = np.empty(4)
    xd = np.empty(4)
    a = np.empty(4)
    tau = np.empty(4)
    qdd = np.zeros(4)
    q1 = np.empty(4)
    qd1 = np.empty(4)
    kq = np.zeros((4, 4))
    kv = np.zeros((4, 4))
    q = ref[0, REF_Q : REF_Q + 4].copy()
    qd = ref[0, REF_QD : REF_QD + 4].copy()
    h = dt / substeps
    s = 0.0
    for k in range(n):
        pose_into(q, qd, P, T, J, x, xd)
        for i in range(4):
            a[i] = (ref[k, REF_QDD + i] + gains[4 + i] * (ref[k, REF_QD + i] - qd[i])
                    + gains[i] * (ref[k, REF_Q + i] - q[i]))
        _c.inverse_dynamics_into(q, qd, a, P, B, C, g, tau)
        s += x[0]
        if k == n - 1:
            break
        for _ in range(substeps):
            for stage in range(4):
                c = 0.0 if stage == 0 else (0.5 * h if stage < 3 else h)
                for i in range(4):
                    q1[i] = q[i] + c * kq[stage - 1, i] if stage > 0 else q[i]
                    qd1[i] = qd[i] + c * kv[stage - 1, i] if stage > 0 else qd[i]
                    kq[stage, i] = qd1[i]
                _c.forward_dynamics_into(q1, qd1, tau, P, B, C, g, rhs, qdd)
                for i in range(4):
                    kv[stage, i] = qdd[i]
            for i in range(4):
                q[i] += h / 6 * (kq[0, i] + 2 * kq[1, i] + 2 * kq[2, i] + kq[3, i])
                qd[i] += h / 6 * (kv[0, i] + 2 * kv[1, i] + 2 * kv[2, i] + kv[3, i])
    return s, q


def _rk4(f, q, qd, h):
    k1q, k1v = qd, f(q, qd)
    k2q, k2v = qd + h / 2 * k1v, f(q + h / 2 * k1q, qd + h / 2 * k1v)
    k3q, k3v = qd + h / 2 * k2v, f(q + h / 2 * k2q, qd + h / 2 * k2v)
    k4q, k4v = qd + h * k3v, f(q + h * k3q, qd + h * k3v)
    return q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q), qd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)


def numpy_loop(robot, ref, n, gains):
    """Computed torque and the RK4 plant (one substep) stepped from Python over ``Scara``'s numpy model."""
    kp, kd = gains[:4], gains[4:]
    q, qd = ref[0, REF_Q : REF_Q + 4].copy(), ref[0, REF_QD : REF_QD + 4].copy()
    out = np.empty((n, 4))
    taus = np.empty((n, 4))
    for k in range(n):
        out[k] = q
        r = ref[k]
        a = r[REF_QDD : REF_QDD + 4] + kd * (r[REF_QD : REF_QD + 4] - qd) + kp * (r[REF_Q : REF_Q + 4] - q)
        tau = robot.inverse_dynamics(q, qd, a)
        taus[k] = tau
        q, qd = _rk4(lambda q, qd, tau=tau: robot.forward_dynamics(q, qd, tau), q, qd, DT)
    return out, taus


def pinocchio_loop(ref, n, gains):
    """The same loop over pinocchio: ``B = crba + K`` (rotor coupling), ``C qd + g = nonLinearEffects``."""
    import pinocchio as pin
    from _pin_scara import build_pinocchio_model, rotor_coupling

    params = ScaraParameters()
    model = build_pinocchio_model(params)
    data = model.createData()
    K = rotor_coupling(params)
    kp, kd = gains[:4], gains[4:]

    def inertia(q):
        M = pin.crba(model, data, q)  # pinocchio fills the upper triangle only
        return np.triu(M) + np.triu(M, 1).T + K

    def fd(q, qd, tau):
        return np.linalg.solve(inertia(q), tau - pin.nonLinearEffects(model, data, q, qd))

    q, qd = ref[0, REF_Q : REF_Q + 4].copy(), ref[0, REF_QD : REF_QD + 4].copy()
    out = np.empty((n, 4))
    taus = np.empty((n, 4))
    for k in range(n):
        out[k] = q
        r = ref[k]
        a = r[REF_QDD : REF_QDD + 4] + kd * (r[REF_QD : REF_QD + 4] - qd) + kp * (r[REF_Q : REF_Q + 4] - q)
        tau = inertia(q) @ a + pin.nonLinearEffects(model, data, q, qd)
        taus[k] = tau
        q, qd = _rk4(lambda q, qd, tau=tau: fd(q, qd, tau), q, qd, DT)
    return out, taus


def compile_times():
    code = (
        "import time; t0 = time.perf_counter(); from scara.sim import simulate, joint_reference, engine; "
        "from scara.control import computed_torque; t1 = time.perf_counter(); "
        "simulate(computed_torque.controller(), reference=joint_reference(duration=0.01), duration=0.01); "
        "t2 = time.perf_counter(); s = engine._engine.stats; "
        "print(t1 - t0, t2 - t1, sum(s.cache_hits.values()), sum(s.cache_misses.values()))"
    )
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)

        def run():
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True,
                                 cwd=ROOT).stdout.split()
            wall = time.perf_counter() - t0
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            return float(out[0]), float(out[1]), int(out[2]), int(out[3]), wall, cpu

        return run(), run()


def main():
    t, ref = joint_reference(dt=DT, duration=30.0)
    ref = np.array(ref)
    P = np.array(ScaraParameters().as_array())
    found = controllers()
    for _, c in found:
        simulate(c, reference=(t, ref), duration=0.01)  # compile or load once
    rows = []
    for name, c in found:
        seconds, _ = timed(lambda c=c: simulate(c, reference=(t, ref)), REPEAT)
        rows.append((name, seconds))
    ct = computed_torque.controller()
    arithmetic_bound(ref[:10], P, ct.gains, DT, SUBSTEPS)
    bound_s, (_, q_bound) = timed(lambda: arithmetic_bound(ref, P, ct.gains, DT, SUBSTEPS), REPEAT)
    ct_s, ct_run = timed(lambda: simulate(ct, reference=(t, ref)), REPEAT)

    n_peer = int(PEER_SECONDS / DT) + 1
    numpy_s, (q_numpy, tau_numpy) = timed(lambda: numpy_loop(Scara(), ref, n_peer, ct.gains), 3)
    scale = (len(t) - 1) / (n_peer - 1)

    def differences(q, tau):
        return np.abs(q - ct_run.q[:n_peer]).max(), np.abs(tau - ct_run.tau[:n_peer]).max()

    peers = [("numpy model, Python loop", numpy_s * scale, *differences(q_numpy, tau_numpy))]
    try:
        pin_s, (q_pin, tau_pin) = timed(lambda: pinocchio_loop(ref, n_peer, ct.gains), 3)
        peers.append(("pinocchio, Python loop", pin_s * scale, *differences(q_pin, tau_pin)))
    except ImportError:
        print("(pinocchio not installed: its peer is skipped)")

    study = {s: simulate(ct, reference=(t, ref), substeps=s) for s in (1, 2, 4, 32)}
    cold, warm = compile_times()

    print(f"Simulation engine: report path 30 s at 1 kHz ({len(t)} samples), RK4 with {SUBSTEPS} substep(s)")
    for name, seconds in rows:
        print(f"  {name:28s} {seconds * 1e3:9.2f} ms per run  ({seconds / len(t) * 1e6:.3f} µs per sample)")
    print(f"  {'arithmetic bound':28s} {bound_s * 1e3:9.2f} ms per run  (computed torque's arithmetic, direct calls;"
          f" final |q - q_engine| = {np.abs(q_bound - ct_run.q[-1]).max():.1e})")
    print(f"  computed torque / arithmetic bound {ct_s / bound_s:6.2f} x")
    for name, seconds, dq, dtau in peers:
        print(f"  {name:28s} {seconds * 1e3:9.1f} ms per run  (timed on {PEER_SECONDS:.0f} s, scaled)"
              f"  peer / engine {seconds / ct_s:7.1f} x")
        print(f"  {'':28s} same run: max |q_peer - q_engine| = {dq:.1e} rad, max |tau_peer - tau_engine| = {dtau:.1e}")
    ref_q = study[32].q
    zoh = np.abs(study[1].joint_error).max()
    print("  substeps study (computed torque, 30 s, 1 kHz): max |q - q(32 substeps)|, against the ZOH tracking"
          f" error {zoh:.2e}")
    for s in (1, 2, 4):
        print(f"    substeps = {s}: {np.abs(study[s].q - ref_q).max():.2e}")
    print("  fresh interpreter: import scara.sim + first simulate (wall s); whole process (wall s, CPU s)")
    for label, (imp, run, hits, miss, wall, cpu) in (("empty cache (compile)", cold), ("cache filled (load)", warm)):
        print(f"    {label:22s} {imp:6.2f} + {run:5.2f} s;  process {wall:6.2f} s wall, {cpu:6.2f} s CPU;"
              f"  engine cache hits {hits}, misses {miss}")


if __name__ == "__main__":
    main()
