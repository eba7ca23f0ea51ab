"""Timings of the generated C model against the numba kernels, measured in one run.

Run ``python benchmarks/bench_c_model.py`` (about 30 s; builds ``scara/c/build/libscara.so`` with ``make -C
scara/c`` when it is out of date). Prints microseconds per call of the forward dynamics, the inertia matrix
B and the regressors (full, 4 x 20, and base, 4 x 8), for

* C loop: the library's function called N times by a C loop (``benchmarks/bench_c_model_loop.c``, compiled
  here with the library's flags and linked against it), per call: the cost inside a C controller;
* numba loop: the numba kernel called N times inside one ``@njit`` function, per call: the cost inside a
  compiled simulation;
* ctypes: the C function called once from Python through :mod:`ctypes` with pointers made beforehand (the
  ctypes call's overhead included: the column minus the C loop is that overhead);
* numba call: the numba kernel called once from Python with preallocated outputs (numba's dispatch included);
* wrapper: the checked :mod:`scara.native` wrapper (argument validation and a new array included).

Each figure is the median of 7 runs (loops of N calls, timed with ``time.perf_counter``). The loops step
every joint by 1e-6 per call, so that nothing depending on ``q`` can be hoisted out of them, and return
checksums; the C and
numba checksums are compared (the same floating-point operations give the same sums). Nothing is asserted:
the machine may be noisy.
"""

import ctypes
import datetime
import os
import pathlib
import platform
import statistics
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from numba import njit  # noqa: E402

from scara import ScaraParameters, compiled, native  # noqa: E402

REPEAT = 7
N_LOOP = 200_000
TARGET_LOOP_SECONDS = 0.02
CFLAGS = ["-std=c99", "-O2", "-fPIC", "-Wall", "-Wextra", "-Werror", "-pedantic", "-ffp-contract=off"]
D = native.DOUBLE_P


def per_call_us(fn, repeat=REPEAT):
    """Median over ``repeat`` timeit loops of ``fn()``, in µs per call; loop length set to ~20 ms."""
    timer = timeit.Timer(fn, timer=time.perf_counter)
    number = 1
    while True:
        elapsed = timer.timeit(number)
        if elapsed >= TARGET_LOOP_SECONDS / 4:
            break
        number *= 4
    number = max(1, int(number * TARGET_LOOP_SECONDS / elapsed))
    return statistics.median(timer.repeat(repeat, number)) / number * 1e6


def loop_us(run):
    """Median over REPEAT runs of ``run()`` (a loop of N_LOOP calls), µs per call, and the loop's checksum."""
    times, total = [], None
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        total = run()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) / N_LOOP * 1e6, total


def build_loops(directory):
    """Compile bench_c_model_loop.c against the library; returns the loaded shared object."""
    native.build()
    out = pathlib.Path(directory) / "libbench_c_model.so"
    build_dir = native.LIBRARY.parent
    cmd = ["cc", *CFLAGS, "-shared", "-I", str(native.C_DIR), str(ROOT / "benchmarks" / "bench_c_model_loop.c"),
           "-L", str(build_dir), f"-Wl,-rpath,{build_dir}", "-lscara", "-lm", "-o", str(out)]
    subprocess.run(cmd, check=True)
    lib = ctypes.CDLL(str(out))
    for name, n_vectors in (("forward_dynamics", 3), ("inertia", 1), ("regressor", 4), ("regressor_base", 4)):
        f = getattr(lib, f"bench_{name}")
        f.argtypes = [D] * (n_vectors + 1) + [ctypes.c_long]
        f.restype = ctypes.c_double
    return lib


@njit(cache=False)
def _numba_forward_dynamics(q, qd, tau, P, n):
    B, C, g, rhs, qdd = np.empty((4, 4)), np.empty((4, 4)), np.empty(4), np.empty(4), np.empty(4)
    x = q.copy()
    total = 0.0
    for k in range(n):
        for i in range(4):
            x[i] = q[i] + 1e-6 * k
        if compiled.forward_dynamics_into(x, qd, tau, P, B, C, g, rhs, qdd):
            total += qdd[0]
    return total


@njit(cache=False)
def _numba_inertia(q, P, n):
    B = np.empty((4, 4))
    x = q.copy()
    total = 0.0
    for k in range(n):
        for i in range(4):
            x[i] = q[i] + 1e-6 * k
        compiled.inertia(x, P, B)
        total += B[0, 1]
    return total


@njit(cache=False)
def _numba_regressor(q, qd, qd_r, qdd_r, P, n):
    Y = np.empty((4, 20))
    x = q.copy()
    total = 0.0
    for k in range(n):
        for i in range(4):
            x[i] = q[i] + 1e-6 * k
        compiled.regressor(x, qd, qd_r, qdd_r, P, Y)
        total += Y[1, 9]
    return total


@njit(cache=False)
def _numba_regressor_base(q, qd, qd_r, qdd_r, P, n):
    Y = np.empty((4, 8))
    x = q.copy()
    total = 0.0
    for k in range(n):
        for i in range(4):
            x[i] = q[i] + 1e-6 * k
        compiled.regressor_base(x, qd, qd_r, qdd_r, P, Y)
        total += Y[0, 0]
    return total


def _rows(loops, q, qd, tau, qd_r, qdd_r, P):
    """Per quantity: (C loop, numba loop, ctypes call, numba call, wrapper) callables."""
    p = {name: a.ctypes.data_as(D) for name, a in (("q", q), ("qd", qd), ("tau", tau), ("qd_r", qd_r),
                                                   ("qdd_r", qdd_r), ("P", P))}
    B, Y, Yb, g, rhs, qdd = np.empty((4, 4)), np.empty((4, 20)), np.empty((4, 8)), np.empty(4), np.empty(4), np.empty(4)
    C = np.empty((4, 4))
    out = {k: a.ctypes.data_as(D) for k, a in (("B", B), ("Y", Y), ("Yb", Yb), ("qdd", qdd))}
    fd, inertia = native.function("scara_forward_dynamics"), native.function("scara_inertia")
    reg, reg_b = native.function("scara_regressor"), native.function("scara_regressor_base")
    state4 = (p["q"], p["qd"], p["qd_r"], p["qdd_r"], p["P"])
    return {
        "forward dynamics": (
            lambda: loops.bench_forward_dynamics(p["q"], p["qd"], p["tau"], p["P"], N_LOOP),
            lambda: _numba_forward_dynamics(q, qd, tau, P, N_LOOP),
            lambda: fd(p["q"], p["qd"], p["tau"], p["P"], out["qdd"]),
            lambda: compiled.forward_dynamics_into(q, qd, tau, P, B, C, g, rhs, qdd),
            lambda: native.forward_dynamics(q, qd, tau, P)),
        "inertia B": (
            lambda: loops.bench_inertia(p["q"], p["P"], N_LOOP),
            lambda: _numba_inertia(q, P, N_LOOP),
            lambda: inertia(p["q"], p["P"], out["B"]),
            lambda: compiled.inertia(q, P, B),
            lambda: native.inertia(q, P)),
        "regressor 4x20": (
            lambda: loops.bench_regressor(*state4, N_LOOP),
            lambda: _numba_regressor(q, qd, qd_r, qdd_r, P, N_LOOP),
            lambda: reg(*state4, out["Y"]),
            lambda: compiled.regressor(q, qd, qd_r, qdd_r, P, Y),
            lambda: native.regressor(q, qd, qd_r, qdd_r, P)),
        "regressor base 4x8": (
            lambda: loops.bench_regressor_base(*state4, N_LOOP),
            lambda: _numba_regressor_base(q, qd, qd_r, qdd_r, P, N_LOOP),
            lambda: reg_b(*state4, out["Yb"]),
            lambda: compiled.regressor_base(q, qd, qd_r, qdd_r, P, Yb),
            lambda: native.regressor_base(q, qd, qd_r, qdd_r, P)),
    }


def _compiler_version():
    run = subprocess.run(["cc", "--version"], capture_output=True, text=True)
    return run.stdout.splitlines()[0] if run.returncode == 0 else "unknown"


def main():
    """Print the table."""
    P = np.ascontiguousarray(ScaraParameters().as_array())
    rng = np.random.default_rng(0)
    q = np.array([0.3, 1.1, 0.4, -0.7])
    qd, qd_r = rng.uniform(-2.0, 2.0, 4), rng.uniform(-2.0, 2.0, 4)
    tau, qdd_r = rng.uniform(-20.0, 20.0, 4), rng.uniform(-5.0, 5.0, 4)
    compiled.warm_up(P)
    load_before = os.getloadavg()
    started = datetime.datetime.now(datetime.UTC)
    with tempfile.TemporaryDirectory(prefix="scara-bench-c-") as directory:
        loops = build_loops(directory)
        rows = _rows(loops, q, qd, tau, qd_r, qdd_r, P)
        for _, numba_loop, *_ in rows.values():
            numba_loop()  # compile the @njit loops before timing
        print(f"C model against numba, µs per call (median of {REPEAT}), {started:%Y-%m-%d %H:%M} UTC")
        print(f"Python {platform.python_version()}, {_compiler_version()}, os.cpu_count() = {os.cpu_count()}")
        print(f"C flags: {' '.join(CFLAGS)}; loops of {N_LOOP} calls")
        print()
        header = (f"{'quantity':<20}{'C loop':>8}{'numba loop':>12}{'numba/C':>9}{'ctypes':>8}{'numba call':>12}"
                  f"{'wrapper':>9}  checksums")
        print(header)
        print("-" * len(header))
        for name, (c_loop, numba_loop, c_call, numba_call, wrapper) in rows.items():
            t_c, sum_c = loop_us(c_loop)
            t_nb, sum_nb = loop_us(numba_loop)
            t_ct, t_nc, t_w = per_call_us(c_call), per_call_us(numba_call), per_call_us(wrapper)
            same = "equal" if sum_c == sum_nb else f"differ by {abs(sum_c - sum_nb):.1e}"
            print(f"{name:<20}{t_c:8.3f}{t_nb:12.3f}{t_nb / t_c:9.2f}{t_ct:8.2f}{t_nc:12.2f}{t_w:9.2f}  {same}")
    load_after = os.getloadavg()
    print()
    print("C loop: the library's function called by a C loop (benchmarks/bench_c_model_loop.c), per call;")
    print("numba loop: the numba kernel called inside one @njit loop, per call;")
    print("ctypes: one call from Python through ctypes, pointers prepared (ctypes overhead included);")
    print("numba call: the kernel called from Python with preallocated outputs (numba dispatch included);")
    print("wrapper: scara.native's checked wrapper (validation and a new array included).")
    print(f"1-min load average {load_before[0]:.2f} before, {load_after[0]:.2f} after")


if __name__ == "__main__":
    main()
