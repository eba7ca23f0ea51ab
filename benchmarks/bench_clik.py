"""Timings of the CLIK kernel against a plain numpy loop doing the same work, measured in one run.

Run ``python benchmarks/bench_clik.py`` (about a minute). For the Jacobian-inverse algorithm on
the report's 30 s path at 1 kHz (30 001 steps) it prints:

* the compiled kernel (``scara.clik.run_clik``): ms per run, median of repeats;
* a peer: the same algorithm as a Python loop over numpy (``Scara.pose``, ``Scara.analytic_jacobian``
  on one state and ``np.linalg.solve``), on the first 3 s, scaled to 30 s;
* the ratio, and the largest joint difference between the two runs (they compute the same thing);
* numba's first compile of the kernel (fresh interpreter, empty ``NUMBA_CACHE_DIR``) and the cached
  load in a second interpreter.

Nothing is asserted: the machine may be noisy; the ratio is measured in one run.
"""

import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scara import Scara, experiments  # noqa: E402
from scara.clik import run_clik  # noqa: E402

REPEAT = 7
PEER_SECONDS = 3.0


def numpy_inverse_clik(robot, t, x_ref, xd_ref, q0, K):
    """The Jacobian-inverse CLIK written as a Python loop over numpy, explicit Euler."""
    q = q0.copy()
    out = np.empty((len(t), 4))
    dt = t[1] - t[0]
    for k in range(len(t)):
        out[k] = q
        e = x_ref[k] - robot.pose(q)
        qd = np.linalg.solve(robot.analytic_jacobian(q), xd_ref[k] + K * e)
        q = q + dt * qd
    return out


def timed(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def compile_times():
    code = (
        "import time; t0 = time.perf_counter(); from scara import experiments; "
        "experiments.clik(duration=0.01); print(time.perf_counter() - t0)"
    )
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        run = lambda: float(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,  # noqa: E731
                                           check=True, cwd=ROOT).stdout.strip())
        return run(), run()


def main():
    robot = Scara()
    t, x, xd, _ = experiments.reference(1e-3, 30.0)
    q0 = robot.ikine(x[0] - np.array(experiments.INITIAL_ERROR))
    K = 100.0
    run_clik(robot, t[:10], x[:10], xd[:10], q0=q0, K=K)  # compile or load once
    kernel_s, res = timed(lambda: run_clik(robot, t, x, xd, q0=q0, K=K), REPEAT)
    n_peer = int(PEER_SECONDS / 1e-3) + 1
    peer_s, q_peer = timed(lambda: numpy_inverse_clik(robot, t[:n_peer], x[:n_peer], xd[:n_peer], q0, K), 3)
    peer_full = peer_s * (len(t) - 1) / (n_peer - 1)
    diff = np.abs(q_peer - res.q[:n_peer]).max()
    first, cached = compile_times()
    print("CLIK, Jacobian inverse, report path 30 s at 1 kHz (30 001 steps)")
    print(f"  compiled kernel (run_clik)      {kernel_s * 1e3:9.2f} ms per run  "
          f"({kernel_s / len(t) * 1e6:.3f} µs per step)")
    print(f"  numpy Python loop (peer)        {peer_full * 1e3:9.2f} ms per run  "
          f"({peer_full / len(t) * 1e6:.1f} µs per step;"
          f" timed on {PEER_SECONDS:.0f} s, scaled)")
    print(f"  peer / kernel                   {peer_full / kernel_s:9.1f} x")
    print(f"  same result: max |q_peer - q_kernel| over the first {PEER_SECONDS:.0f} s = {diff:.2e} rad")
    print(f"  numba, empty cache: first experiments.clik call {first:.2f} s (compile); cache filled: {cached:.2f} s")


if __name__ == "__main__":
    main()
