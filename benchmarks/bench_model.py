"""Timings of the SCARA model: generated numpy code, numba kernels and pinocchio, measured in one run.

Run ``python benchmarks/bench_model.py`` (15-30 s). Prints microseconds per call (median over
repeats of ``timeit`` loops timed with ``time.perf_counter``) of the inertia matrix B, the Coriolis
matrix C, gravity g, the geometric Jacobian J and the forward dynamics, for

* numpy: the generated vectorised functions ``scara._generated.*_v`` on one state (for the forward
  dynamics ``Scara.forward_dynamics``, which also validates its input and calls ``np.linalg.solve``);
* python: the generated scalar functions ``scara._generated.*(q, ..., P, out)`` in plain Python;
* numba: ``scara.compiled.*`` called from Python with preallocated outputs (this includes numba's
  dispatch cost, a fraction of a microsecond), and ``forward_dynamics_into`` called N times inside one
  ``@njit`` function, the cost per step inside a compiled simulation;
* pinocchio: ``crba``, ``computeCoriolisMatrix``, ``computeGeneralizedGravity``,
  ``computeFrameJacobian`` (``LOCAL_WORLD_ALIGNED``) and ``aba`` called from Python on the same robot
  (``benchmarks/_pin_scara.py``);

then the import time of ``scara``, numba's first-compile and cached-load times, and one vectorised
call over 30 000 states against a Python loop. Nothing is asserted: the machine may be noisy.
"""

import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from numba import njit  # noqa: E402

try:
    import pinocchio as pin
except ImportError:
    sys.exit("this benchmark compares with pinocchio: install it first (pip install pin)")

from _pin_scara import END_EFFECTOR_FRAME, build_pinocchio_model  # noqa: E402

from scara import Scara, ScaraParameters, compiled  # noqa: E402
from scara import _generated as gen  # noqa: E402

REPEAT = 7
TARGET_LOOP_SECONDS = 0.02
N_INNER = 100_000
N_VECTOR = 30_000
N_SUBPROCESS = 5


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


@njit(cache=False)
def _simulation_like_loop(q, qd, tau, P, n):
    """``forward_dynamics_into`` ``n`` times on states that change each step; returns a checksum."""
    B = np.empty((4, 4))
    C = np.empty((4, 4))
    g = np.empty(4)
    rhs = np.empty(4)
    qdd = np.empty(4)
    x = q.copy()
    total = 0.0
    for k in range(n):
        x[1] = q[1] + 1e-6 * k  # B depends on theta2 only: vary it so nothing can be hoisted
        forward_ok = compiled.forward_dynamics_into(x, qd, tau, P, B, C, g, rhs, qdd)
        if forward_ok:
            total += qdd[0]
    return total


def njit_loop_us(q, qd, tau, P):
    _simulation_like_loop(q, qd, tau, P, 10)  # compile
    times = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        _simulation_like_loop(q, qd, tau, P, N_INNER)
        times.append(time.perf_counter() - t0)
    return statistics.median(times) / N_INNER * 1e6


def run_python(code, env=None):
    """Run ``code`` in a fresh interpreter (repo on the path) and return its stdout lines."""
    full_env = dict(os.environ)
    full_env["PYTHONPATH"] = str(ROOT) + os.pathsep + full_env.get("PYTHONPATH", "")
    full_env.update(env or {})
    out = subprocess.run(
        [sys.executable, "-c", code], env=full_env, cwd=ROOT, check=True, capture_output=True, text=True
    )
    return out.stdout.split()


IMPORT_CODE = """
import time
t0 = time.perf_counter()
import scara
t1 = time.perf_counter()
import sys
print(t1 - t0, 'sympy' in sys.modules, 'numba' in sys.modules)
"""

NUMPY_IMPORT_CODE = """
import time
t0 = time.perf_counter()
import numpy
print(time.perf_counter() - t0)
"""

COMPILE_CODE = """
import time
t0 = time.perf_counter()
from scara import compiled
t1 = time.perf_counter()
compiled.warm_up()
t2 = time.perf_counter()
print(t1 - t0, t2 - t1)
"""


def main():
    params = ScaraParameters()
    robot = Scara(params)
    P = np.ascontiguousarray(params.as_array())
    rng = np.random.default_rng(0)
    q = np.array([0.3, 1.1, 0.4, -0.7])
    qd = rng.uniform(-2.0, 2.0, 4)
    tau = rng.uniform(-20.0, 20.0, 4)

    compiled.warm_up(P)
    B, C, J = np.empty((4, 4)), np.empty((4, 4)), np.empty((6, 4))
    g, rhs, qdd = np.empty(4), np.empty(4), np.empty(4)

    rows = ["B", "C", "g", "J", "forward dynamics"]
    numpy_calls = {
        "B": lambda: gen.inertia_v(q, P),
        "C": lambda: gen.coriolis_v(q, qd, P),
        "g": lambda: gen.gravity_v(q, P),
        "J": lambda: gen.jacobian_v(q, P),
        "forward dynamics": lambda: robot.forward_dynamics(q, qd, tau),
    }
    scalar_calls = {
        "B": lambda: gen.inertia(q, P, B),
        "C": lambda: gen.coriolis(q, qd, P, C),
        "g": lambda: gen.gravity(q, P, g),
        "J": lambda: gen.jacobian(q, P, J),
    }
    numba_calls = {
        "B": lambda: compiled.inertia(q, P, B),
        "C": lambda: compiled.coriolis(q, qd, P, C),
        "g": lambda: compiled.gravity(q, P, g),
        "J": lambda: compiled.jacobian(q, P, J),
        "forward dynamics": lambda: compiled.forward_dynamics_into(q, qd, tau, P, B, C, g, rhs, qdd),
    }
    model = build_pinocchio_model(params)
    data = model.createData()
    frame = model.getFrameId(END_EFFECTOR_FRAME)
    pin_calls = {
        "B": lambda: pin.crba(model, data, q),
        "C": lambda: pin.computeCoriolisMatrix(model, data, q, qd),
        "g": lambda: pin.computeGeneralizedGravity(model, data, q),
        "J": lambda: pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED),
        "forward dynamics": lambda: pin.aba(model, data, q, qd, tau),
    }

    print(f"SCARA model timings, µs per call (median of {REPEAT} timeit loops), Python {sys.version.split()[0]}")
    print(f"pinocchio {pin.__version__}; os.cpu_count() = {os.cpu_count()}")
    print()
    header = f"{'quantity':<18}{'numpy':>9}{'python':>9}{'numba':>9}{'pinocchio':>11}{'numpy/pin':>11}{'numba/pin':>11}"
    print(header)
    print("-" * len(header))
    results = {}
    for name in rows:
        t_np = per_call_us(numpy_calls[name])
        t_nb = per_call_us(numba_calls[name])
        t_pin = per_call_us(pin_calls[name])
        results[name] = (t_np, t_nb, t_pin)
        python = f"{per_call_us(scalar_calls[name]):9.2f}" if name in scalar_calls else f"{'-':>9}"
        print(f"{name:<18}{t_np:9.2f}{python}{t_nb:9.2f}{t_pin:11.2f}{t_np / t_pin:11.2f}{t_nb / t_pin:11.2f}")
    t_loop = njit_loop_us(q, qd, tau, P)
    t_aba = results["forward dynamics"][2]
    print(f"{'fwd dyn, in @njit':<18}{'':>18}{t_loop:9.3f}{t_aba:11.2f}{'':>11}{t_loop / t_aba:11.3f}")
    print()
    print("numpy: scara._generated.*_v on one state (forward dynamics: Scara.forward_dynamics);")
    print("python: the generated scalar functions scara._generated.*(q, ..., P, out), plain Python;")
    print("numba: scara.compiled.* called from Python with preallocated outputs (includes numba's dispatch);")
    print(f"'in @njit': forward_dynamics_into called {N_INNER} times inside one @njit loop, per call;")
    print("pinocchio: crba, computeCoriolisMatrix, computeGeneralizedGravity, computeFrameJacobian")
    print("(LOCAL_WORLD_ALIGNED), aba, called from Python.")
    print()
    print("Target: our compiled forward dynamics within 2x of pinocchio's aba per call.")
    for label, t in (
        ("inside a compiled loop (@njit) vs pin.aba from Python", t_loop),
        ("numba from Python vs pin.aba from Python", results["forward dynamics"][1]),
    ):
        ratio = t / t_aba
        verdict = "met" if ratio <= 2.0 else "NOT met"
        print(f"  {label}: {t:.3f} / {t_aba:.2f} µs = {ratio:.3f}x -> {verdict}")
    print()

    numpy_import, imports = [], []
    for _ in range(N_SUBPROCESS):  # interleaved, so that drifting machine load hits both alike
        numpy_import.append(run_python(NUMPY_IMPORT_CODE))
        imports.append(run_python(IMPORT_CODE))
    t_numpy = statistics.median(float(r[0]) for r in numpy_import) * 1e3
    t_import = statistics.median(float(r[0]) for r in imports) * 1e3
    sympy_loaded = any(r[1] == "True" for r in imports)
    numba_loaded = any(r[2] == "True" for r in imports)
    print(f"import scara (fresh interpreter, median of {N_SUBPROCESS}): {t_import:.1f} ms; "
          f"imports sympy: {sympy_loaded}; imports numba: {numba_loaded}")
    print(f"  (import numpy alone, same way: {t_numpy:.1f} ms)")

    with tempfile.TemporaryDirectory(prefix="scara-numba-cache-") as cache:
        env = {"NUMBA_CACHE_DIR": cache}
        first = [float(x) for x in run_python(COMPILE_CODE, env)]
        cached = [float(x) for x in run_python(COMPILE_CODE, env)]
    print(f"numba, empty cache:  import scara.compiled {first[0]:.2f} s + warm_up() {first[1]:.2f} s (compile)")
    print(f"numba, cache filled: import scara.compiled {cached[0]:.2f} s + warm_up() {cached[1]:.2f} s (load)")
    print()

    states = rng.uniform(-np.pi, np.pi, (N_VECTOR, 4))
    states[:, 2] = rng.uniform(0.1, 0.8, N_VECTOR)
    robot.inertia(states)
    t_vec = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        robot.inertia(states)
        t_vec.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    for state in states:
        robot.inertia(state)
    t_loop = (time.perf_counter() - t0) / N_VECTOR * 1e6
    t_vec = statistics.median(t_vec) / N_VECTOR * 1e6
    print(f"Scara.inertia over {N_VECTOR} states: one vectorised call {t_vec:.3f} µs/state, "
          f"Python loop {t_loop:.2f} µs/state ({t_loop / t_vec:.0f}x)")


if __name__ == "__main__":
    main()
