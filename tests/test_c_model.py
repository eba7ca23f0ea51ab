"""The generated C model (scara/c/scara_model.[ch]) against the numba kernels, its status codes and its wrappers.

The C functions are printed from the same CSE of the same expressions as :mod:`scara._generated`, and
compiled without fast-math or FMA contraction, so they perform the kernels' floating-point operations in
the same order: the issue asks for 1e-12 relative, which is what these tests assert (on this machine the
results are in fact identical to the last bit, but nothing here relies on that).
"""

import ctypes
import pathlib
import re
import shutil
import subprocess

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara import ScaraParameters, ScaraValueError, compiled, native
from scara._generated import PARAMETER_NAMES
from scara.sim.engine import SPEED_LIMIT
from scara.symbolic import ccodegen

C_DIR = native.C_DIR
N_STATES = 10_000
RTOL = 1e-12
EPS = np.finfo(float).eps
BOOK_P = ScaraParameters().as_array()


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
    return a.ctypes.data_as(native.DOUBLE_P)


# -------------------------------------------------------------------------------------------------
# the committed files are the generator's output


def test_generated_c_files_are_fresh():
    """Regenerating from the symbolic model reproduces the committed scara_model.h and scara_model.c exactly."""
    for name, text in ccodegen.generate().items():
        assert (C_DIR / name).read_text() == text, f"{name} is stale: run python -m scara.symbolic.ccodegen"


def test_status_codes_match_the_header():
    header = (C_DIR / "scara_status.h").read_text()
    codes = {m[0]: int(m[1]) for m in re.findall(r"#define (SCARA_\w+) (\d+)", header)}
    assert codes == {name: value for value, name in native.STATUS.items()}


def test_header_constants_match_the_package():
    from scara import _generated as g

    header = (C_DIR / "scara_model.h").read_text()
    defines = {m[0]: int(m[1]) for m in re.findall(r"#define (SCARA_N_\w+) (\d+)", header)}
    assert defines == {"SCARA_N_PARAMS": len(g.PARAMETER_NAMES), "SCARA_N_DYN": len(g.PI_NAMES),
                       "SCARA_N_BASE": len(g.BASE_NAMES)}
    members = re.search(r"typedef struct scara_params \{ double ([^;]+); \} scara_params;", header)[1]
    assert tuple(m.strip() for m in members.split(",")) == g.PARAMETER_NAMES


@pytest.mark.parametrize("header", ["scara_status.h", "scara_model.h"])
def test_header_compiles_as_cpp(header):
    cxx = shutil.which("g++")
    if cxx is None:
        pytest.skip("g++ is not installed: the C++ check of the headers needs a C++ compiler")
    run = subprocess.run([cxx, "-fsyntax-only", "-Wall", "-Wextra", "-Werror", "-pedantic", "-x", "c++",
                          str(C_DIR / header)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


CPP_PROGRAM = r"""
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include "scara_model.h"

int main(int argc, char **argv)
{
    double values[SCARA_N_PARAMS], q[4] = {0.3, 0.7, 0.2, -0.4}, qd[4] = {1.0, -2.0, 0.5, 3.0};
    double tau[4] = {5.0, 1.0, 60.0, 0.1}, qdd[4];
    for (int i = 0; i < SCARA_N_PARAMS && i + 1 < argc; ++i) {
        values[i] = std::strtod(argv[i + 1], nullptr);
    }
    scara_params P;
    std::memcpy(&P, values, sizeof P);
    int status = scara_forward_dynamics(q, qd, tau, &P, qdd);
    std::printf("%d %.17g %.17g %.17g %.17g\n", status, qdd[0], qdd[1], qdd[2], qdd[3]);
    return 0;
}
"""


def test_cpp_program_links_and_calls_the_library(tmp_path):
    """A C++ program includes scara_model.h, links libscara.so and gets the numba kernel's forward dynamics."""
    cxx = shutil.which("g++")
    if cxx is None:
        pytest.skip("g++ is not installed: the C++ check of the library needs a C++ compiler")
    source, program = tmp_path / "main.cpp", tmp_path / "main"
    source.write_text(CPP_PROGRAM)
    build = native.LIBRARY.parent
    command = [cxx, "-std=c++11", "-Wall", "-Wextra", "-Werror", "-I", str(C_DIR), str(source), "-L", str(build),
               f"-Wl,-rpath,{build}", "-lscara", "-o", str(program)]
    run = subprocess.run(command, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    out = subprocess.run([str(program), *map(repr, BOOK_P.tolist())], capture_output=True, text=True, check=True)
    status, *qdd = out.stdout.split()
    q, qd, tau = np.array([0.3, 0.7, 0.2, -0.4]), np.array([1.0, -2.0, 0.5, 3.0]), np.array([5.0, 1.0, 60.0, 0.1])
    assert int(status) == native.OK
    assert _close(np.array([float(v) for v in qdd]), compiled.forward_dynamics(q, qd, tau, BOOK_P), 0.0)


# -------------------------------------------------------------------------------------------------
# the model functions against the numba kernels

# name: (number of joint vectors before P, output shape)
FUNCTIONS = {
    "fkine": (1, (4, 4)), "jacobian": (1, (6, 4)), "analytic_jacobian": (1, (4, 4)),
    "analytic_jacobian_dot": (2, (4, 4)), "inertia": (1, (4, 4)), "coriolis": (2, (4, 4)), "gravity": (1, (4,)),
    "kinetic_energy": (2, (1,)), "potential_energy": (1, (1,)), "regressor": (4, (4, 20)),
    "regressor_base": (4, (4, 8)), "dynamic_parameters": (0, (20,)), "base_parameters": (0, (8,)),
}


def _states(n, seed):
    """``n`` states beyond the workspace and the engine's speed limit, a fifth of them at each singular pose.

    Angles in [-2 pi, 2 pi] (every branch of sin and cos, twice), the stroke d3 in [-1, 2] m (beyond
    both ends), speeds up to the engine's ``SPEED_LIMIT`` per joint, reference rates likewise and
    accelerations up to 500 (rad, m)/s^2. Theta2 is 0 in a fifth of the states (arm stretched) and
    pi (folded) in another fifth; the parameters are the book's robot scaled entry by entry by a random
    factor in [0.5, 2] (so that an entry read from the wrong member of scara_params shows).
    """
    rng = np.random.default_rng(seed)
    q = rng.uniform(-2 * np.pi, 2 * np.pi, (n, 4))
    q[:, 2] = rng.uniform(-1.0, 2.0, n)
    q[: n // 5, 1] = 0.0
    q[n // 5: 2 * n // 5, 1] = np.pi
    limit = np.array(SPEED_LIMIT)
    qd = rng.uniform(-1, 1, (n, 4)) * limit
    qd_r = rng.uniform(-1, 1, (n, 4)) * limit
    qdd_r = rng.uniform(-500.0, 500.0, (n, 4))
    P = BOOK_P * rng.uniform(0.5, 2.0, (n, BOOK_P.size))
    return q, qd, qd_r, qdd_r, P


def _close(c_out, numba_out, floor):
    """Norm-wise relative error within RTOL, with an absolute floor for outputs whose norm is 0 by structure."""
    return np.linalg.norm(c_out - numba_out) <= RTOL * np.linalg.norm(numba_out) + floor


# Absolute floor of the comparison, per function: RTOL times the norm of its output for the book's robot at a
# generic state (q = [0.3, 0.7, 0.2, -0.4], unit rates). It matters only where the whole output is 0 by
# structure (C(q, 0), dJ_A/dt at qd = 0, a regressor row of a joint whose rates are all 0): there both codes
# sum terms that cancel exactly or are each 0, and any round-off is of the order of eps times the terms'
# own size, i.e. far below RTOL times the output's typical size. Elsewhere the relative term dominates.
def _floors():
    q = np.array([0.3, 0.7, 0.2, -0.4])
    rates = np.ones(4)
    out = {}
    for name, (n, shape) in FUNCTIONS.items():
        buf = np.empty(shape)
        getattr(compiled, name)(*([q, rates, rates, rates][:n]), BOOK_P, buf)
        out[name] = RTOL * np.linalg.norm(buf)
    return out


FLOORS = _floors()


def _compare(name, args, P, floor):
    n, shape = FUNCTIONS[name]
    expected, got = np.empty(shape), np.empty(shape)
    getattr(compiled, name)(*args[:n], P, expected)
    native.function(f"scara_{name}")(*[_ptr(a) for a in args[:n]], _ptr(P), _ptr(got))
    return _close(got, expected, floor), np.abs(got - expected).max()


@pytest.mark.parametrize("name", list(FUNCTIONS))
def test_model_function_equals_numba_kernel(name):
    q, qd, qd_r, qdd_r, P = _states(N_STATES, seed=1800 + list(FUNCTIONS).index(name))
    bad = []
    for i in range(N_STATES):
        ok, diff = _compare(name, (q[i], qd[i], qd_r[i], qdd_r[i]), P[i], FLOORS[name])
        if not ok:
            bad.append((i, diff))
    assert not bad, f"{name}: {len(bad)} of {N_STATES} states beyond {RTOL} relative, first {bad[:3]}"


def _joint_vector(scale):
    x = st.floats(-scale, scale, allow_nan=False, allow_infinity=False)
    return st.tuples(x, x, x, x).map(np.array)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(q=_joint_vector(4 * np.pi), qd=_joint_vector(50.0), qd_r=_joint_vector(50.0), qdd_r=_joint_vector(500.0),
       scale=st.lists(st.floats(0.5, 2.0), min_size=BOOK_P.size, max_size=BOOK_P.size).map(np.array))
def test_every_model_function_equals_numba_on_drawn_states(q, qd, qd_r, qdd_r, scale):
    P = BOOK_P * scale
    for name in FUNCTIONS:
        ok, diff = _compare(name, (q, qd, qd_r, qdd_r), P, FLOORS[name])
        assert ok, f"{name}: max difference {diff}"


def _hand_written_cases(n, seed):
    q, qd, _, qdd, P = _states(n, seed)
    tau = np.random.default_rng(seed + 1).uniform(-200.0, 200.0, (n, 4))
    return q, qd, qdd, tau, P


def test_forward_dynamics_equals_numba():
    q, qd, _, tau, P = _hand_written_cases(N_STATES, seed=1850)
    fd = native.function("scara_forward_dynamics")
    got = np.empty(4)
    for i in range(N_STATES):
        expected = compiled.forward_dynamics(q[i], qd[i], tau[i], P[i])
        assert fd(_ptr(q[i]), _ptr(qd[i]), _ptr(tau[i]), _ptr(P[i]), _ptr(got)) == native.OK
        assert _close(got, expected, 0.0), (i, got, expected)


def test_inverse_dynamics_coriolis_qd_and_task_pose_equal_numba():
    q, qd, qdd, _, P = _hand_written_cases(N_STATES, seed=1851)
    B, C, g = np.empty((4, 4)), np.empty((4, 4)), np.empty(4)
    tau, cqd, x, T = np.empty(4), np.empty(4), np.empty(4), np.empty((4, 4))
    got_tau, got_cqd, got_x = np.empty(4), np.empty(4), np.empty(4)
    for i in range(N_STATES):
        compiled.inverse_dynamics_into(q[i], qd[i], qdd[i], P[i], B, C, g, tau)
        native.function("scara_inverse_dynamics")(_ptr(q[i]), _ptr(qd[i]), _ptr(qdd[i]), _ptr(P[i]), _ptr(got_tau))
        assert _close(got_tau, tau, 0.0), (i, got_tau, tau)
        compiled.coriolis(q[i], qd[i], P[i], C)
        for r in range(4):  # the C loop's order: s = 0; s += C[r, j] qd[j]
            s = 0.0
            for j in range(4):
                s += C[r, j] * qd[i, j]
            cqd[r] = s
        native.function("scara_coriolis_qd")(_ptr(q[i]), _ptr(qd[i]), _ptr(P[i]), _ptr(got_cqd))
        assert _close(got_cqd, cqd, FLOORS["coriolis"]), (i, got_cqd, cqd)
        compiled.task_pose(q[i], P[i], T, x)
        native.function("scara_task_pose")(_ptr(q[i]), _ptr(P[i]), _ptr(got_x))
        assert _close(got_x, x, 0.0), (i, got_x, x)


def test_inverse_of_forward_dynamics_is_tau():
    """``ID(q, qd, FD(q, qd, tau)) = tau`` to the backward error of the Cholesky solve.

    The solve returns the exact solution of ``(B + dB) qdd = rhs`` with ``|dB| <= 5 n eps ||B||`` for
    n = 4 (Cholesky's backward error, ``|| |L| |L^T| || <= n ||B||``), so ``B qdd = rhs - dB qdd``; the
    sums of ``rhs`` and of the inverse dynamics add a few eps of ``|tau|``, ``|C qd|``, ``|g|``. Hence
    ``|ID(FD(tau)) - tau| <= ~30 eps (||B|| ||qdd|| + ||tau|| + ||C qd|| + ||g||)``; 64 eps is asserted.
    """
    q, qd, _, tau, P = _hand_written_cases(N_STATES, seed=1852)
    qdd, back, B, cqd, g = np.empty(4), np.empty(4), np.empty((4, 4)), np.empty(4), np.empty(4)
    worst = 0.0
    for i in range(N_STATES):
        args = (_ptr(q[i]), _ptr(qd[i]))
        assert native.function("scara_forward_dynamics")(*args, _ptr(tau[i]), _ptr(P[i]), _ptr(qdd)) == native.OK
        native.function("scara_inverse_dynamics")(*args, _ptr(qdd), _ptr(P[i]), _ptr(back))
        native.function("scara_inertia")(_ptr(q[i]), _ptr(P[i]), _ptr(B))
        native.function("scara_coriolis_qd")(*args, _ptr(P[i]), _ptr(cqd))
        native.function("scara_gravity")(_ptr(q[i]), _ptr(P[i]), _ptr(g))
        scale = (np.linalg.norm(B, 2) * np.linalg.norm(qdd) + np.linalg.norm(tau[i]) + np.linalg.norm(cqd)
                 + np.linalg.norm(g))
        worst = max(worst, np.linalg.norm(back - tau[i]) / scale)
    assert worst <= 64 * EPS, f"worst backward error {worst / EPS:.1f} eps"


def test_solve_spd4_equals_numba():
    from scara.smallmat import solve_spd4

    rng = np.random.default_rng(1853)
    got, expected = np.empty(4), np.empty(4)
    for _ in range(1000):
        M = rng.normal(size=(4, 4))
        A = np.ascontiguousarray(M @ M.T + 1e-3 * np.eye(4))
        b = rng.normal(size=4)
        assert solve_spd4(A, b, expected)
        assert native.function("scara_solve_spd4")(_ptr(A), _ptr(b), _ptr(got)) == native.OK
        assert _close(got, expected, 0.0)


# -------------------------------------------------------------------------------------------------
# status codes on the C side

SENTINEL = 1234.5


@pytest.mark.parametrize("argument", ["q", "qd", "tau", "P"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_forward_dynamics_refuses_non_finite_input(argument, bad):
    args = {"q": np.array([0.3, 0.7, 0.2, -0.4]), "qd": np.ones(4), "tau": np.full(4, 2.0), "P": BOOK_P.copy()}
    for index in (0, args[argument].size - 1):
        a = {k: v.copy() for k, v in args.items()}
        a[argument][index] = bad
        qdd = np.full(4, SENTINEL)
        status = native.function("scara_forward_dynamics")(_ptr(a["q"]), _ptr(a["qd"]), _ptr(a["tau"]), _ptr(a["P"]),
                                                           _ptr(qdd))
        assert status == native.ERR_NOT_FINITE
        assert np.all(qdd == SENTINEL), "qdd must be left untouched"


@pytest.mark.parametrize("zeroed", ["every mass and inertia", "the wrist's inertia"])
def test_forward_dynamics_reports_an_inertia_that_is_not_positive_definite(zeroed):
    P = BOOK_P.copy()
    if zeroed == "every mass and inertia":
        P[PARAMETER_NAMES.index("m_l1"):PARAMETER_NAMES.index("I_m4") + 1] = 0.0
    else:  # B[3, 3] = I_l4 + I_m4 k_r4^2 = 0 and its row is I_l4 + I_m4 k_r4 = 0: B singular
        P[PARAMETER_NAMES.index("I_l4")] = 0.0
        P[PARAMETER_NAMES.index("I_m4")] = 0.0
    qdd = np.full(4, SENTINEL)
    q, qd, tau = np.array([0.3, 0.7, 0.2, -0.4]), np.ones(4), np.ones(4)
    status = native.function("scara_forward_dynamics")(_ptr(q), _ptr(qd), _ptr(tau), _ptr(P), _ptr(qdd))
    assert status == native.ERR_INERTIA
    assert np.all(qdd == SENTINEL)
    with pytest.raises(ScaraValueError, match="params: the inertia matrix"):
        native.forward_dynamics(q, qd, tau, P)


@pytest.mark.parametrize("case", ["indefinite", "nan pivot", "nan below the diagonal"])
def test_solve_spd4_reports_a_matrix_that_is_not_positive_definite(case):
    A = np.eye(4)
    if case == "indefinite":
        A[2, 2] = -1.0
    elif case == "nan pivot":
        A[0, 0] = np.nan
    else:
        A[3, 1] = np.nan
    x = np.full(4, SENTINEL)
    assert native.function("scara_solve_spd4")(_ptr(A), _ptr(np.ones(4)), _ptr(x)) == native.ERR_INERTIA
    assert np.all(x == SENTINEL)


# -------------------------------------------------------------------------------------------------
# the Python wrappers

WRAPPERS = {  # name: its joint-vector arguments (before params)
    "fkine": ("q",), "task_pose": ("q",), "jacobian": ("q",), "analytic_jacobian": ("q",),
    "analytic_jacobian_dot": ("q", "qd"), "inertia": ("q",), "coriolis": ("q", "qd"), "coriolis_qd": ("q", "qd"),
    "gravity": ("q",), "kinetic_energy": ("q", "qd"), "potential_energy": ("q",),
    "regressor": ("q", "qd", "qd_r", "qdd_r"), "regressor_base": ("q", "qd", "qd_r", "qdd_r"),
    "dynamic_parameters": (), "base_parameters": (), "inverse_dynamics": ("q", "qd", "qdd"),
    "forward_dynamics": ("q", "qd", "tau"),
}
GOOD = {"q": [0.3, 0.7, 0.2, -0.4], "qd": [1.0, -2.0, 0.5, 3.0], "qd_r": [0.5, 0.5, 0.1, 0.2],
        "qdd_r": [1.0, 2.0, 3.0, 4.0], "qdd": [1.0, 2.0, 3.0, 4.0], "tau": [5.0, 1.0, 60.0, 0.1]}


def test_wrappers_equal_the_robot(robot):
    """The checked wrappers return new arrays equal to :class:`scara.Scara`'s NumPy evaluation of the model."""
    q, qd, qd_r, qdd_r, tau = (np.array(GOOD[k]) for k in ("q", "qd", "qd_r", "qdd_r", "tau"))
    expected = {
        "fkine": robot.fkine(q), "task_pose": robot.pose(q), "jacobian": robot.jacobian(q),
        "analytic_jacobian": robot.analytic_jacobian(q), "analytic_jacobian_dot": robot.analytic_jacobian_dot(q, qd),
        "inertia": robot.inertia(q), "coriolis": robot.coriolis(q, qd), "coriolis_qd": robot.coriolis(q, qd) @ qd,
        "gravity": robot.gravity(q), "kinetic_energy": robot.kinetic_energy(q, qd),
        "potential_energy": robot.potential_energy(q), "regressor": robot.regressor(q, qd, qd_r, qdd_r),
        "regressor_base": robot.regressor_base(q, qd, qd_r, qdd_r), "dynamic_parameters": robot.dynamic_parameters(),
        "base_parameters": robot.base_parameters(), "inverse_dynamics": robot.inverse_dynamics(q, qd, qdd_r),
        "forward_dynamics": robot.forward_dynamics(q, qd, tau),
    }
    for name, args in WRAPPERS.items():
        values = [GOOD[a] for a in args]
        for params in (robot, robot.params, robot.P, list(robot.P)):
            got = getattr(native, name)(*values, params)
            # NumPy's matrix products and LU solve sum in other orders than the generated code: a few eps of
            # the output's size, for the forward dynamics times cond(B(q)) = 2.6e3 here (so up to ~1e-12)
            assert np.allclose(got, expected[name], rtol=1e-12, atol=1e-12 * np.abs(expected[name]).max()), name


BAD_VALUES = [([0.0, np.nan, 0.0, 0.0], "must be finite"), ([0.0, 0.0, np.inf, 0.0], "must be finite"),
              ([0.0, 0.0, 0.0], "shape"), ([[0.0] * 4], "shape"), ([True, 0.0, 0.0, 0.0], "bools"),
              ("0000", "real numbers"), (None, "real numbers")]


def _bad_params(bad, message):
    """A parameter array with the fault of the joint vector ``bad`` (a non-finite entry, a wrong length, a bool)."""
    if message == "must be finite":
        P = BOOK_P.copy()
        P[PARAMETER_NAMES.index("m_l1")] = bad[1] if np.isnan(bad[1]) else bad[2]
        return P
    if message == "shape":
        return BOOK_P[:-1] if len(bad) == 3 else BOOK_P[None, :]
    if message == "bools":
        return [True] + list(BOOK_P[1:])
    return bad


@pytest.mark.parametrize("bad, message", BAD_VALUES)
@pytest.mark.parametrize("name", list(WRAPPERS))
def test_wrappers_refuse_bad_arguments_naming_them(name, bad, message):
    arguments = list(WRAPPERS[name]) + ["params"]
    for target in arguments:
        values = [GOOD[a] for a in WRAPPERS[name]] + [BOOK_P]
        values[arguments.index(target)] = _bad_params(bad, message) if target == "params" else bad
        with pytest.raises(ScaraValueError, match=rf"^{target} .*{message}"):
            getattr(native, name)(*values)


def test_pointer_refuses_arrays_it_would_have_to_copy():
    for bad, what in [(np.zeros(4, dtype=np.float32), "float32"), (np.zeros((4, 2))[:, 0], "C-contiguous False"),
                      ([0.0] * 4, "list")]:
        with pytest.raises(ScaraValueError, match=f"^buffer must be a float64 C-contiguous ndarray, got .*{what}"):
            native.pointer(bad, "buffer")


def test_declare_refuses_other_names_and_conflicting_types():
    with pytest.raises(ScaraValueError, match="^name must be a C symbol"):
        native.declare("fkine", (native.DOUBLE_P,))
    with pytest.raises(ScaraValueError, match="already declared with other types"):
        native.declare("scara_fkine", (native.DOUBLE_P,), ctypes.c_int)
    assert native.declare("scara_fkine", (native.DOUBLE_P,) * 3) == "scara_fkine"  # the same types again: fine
    with pytest.raises(ScaraValueError, match="is not declared"):
        native.function("scara_no_such_function")


def test_missing_library_says_how_to_build_it(monkeypatch, tmp_path):
    monkeypatch.setenv("SCARA_NATIVE_LIB", str(tmp_path / "libscara.so"))
    native.library.cache_clear()
    try:
        with pytest.raises(native.NativeLibraryError, match="does not exist: run `make native`"):
            native.library()
    finally:
        monkeypatch.delenv("SCARA_NATIVE_LIB")
        native.library.cache_clear()
    assert pathlib.Path(native.library()._name) == native.LIBRARY
