"""Package-level guarantees: generated code is fresh, import stays light, compiled code agrees."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from states import random_states

import scara
import scara._generated
from scara import Scara, ScaraValueError, compiled

ROOT = pathlib.Path(scara.__file__).resolve().parent.parent


def test_generated_module_is_fresh():
    """Regenerating from the symbolic model reproduces the committed scara/_generated.py exactly."""
    from scara.symbolic import codegen

    assert codegen.TARGET.read_text() == codegen.generate(), "run: python -m scara.symbolic.codegen"


def test_import_scara_does_not_import_sympy_or_numba():
    code = ("import sys, scara; r = scara.Scara(); r.inertia([0, 0, 0, 0]); "
            "print(sorted(m for m in ('sympy', 'numba') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "[]"


def test_codegen_is_deterministic_across_hash_seeds():
    """A process with another hash seed generates the committed text too.

    :func:`test_generated_module_is_fresh` generates it in this process; one child with a different
    ``PYTHONHASHSEED`` (sets and dicts of symbols iterate in another order) must write the same file.
    """
    from scara.symbolic import codegen

    seed = "2" if os.environ.get("PYTHONHASHSEED") == "1" else "1"
    code = "from scara.symbolic import codegen; import sys; sys.stdout.write(codegen.generate())"
    env = dict(os.environ, PYTHONHASHSEED=seed)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env, cwd=ROOT)
    assert out.stdout == codegen.TARGET.read_text()


def test_compiled_functions_match_vectorised(robot):
    P = robot.P
    q, qd, qdd = random_states(20, seed=30)
    out44, out64, out4 = np.empty((4, 4)), np.empty((6, 4)), np.empty(4)
    for i in range(20):
        compiled.inertia(q[i], P, out44)
        assert np.allclose(out44, robot.inertia(q[i]), rtol=1e-14, atol=1e-14)
        compiled.coriolis(q[i], qd[i], P, out44)
        assert np.allclose(out44, robot.coriolis(q[i], qd[i]), rtol=1e-14, atol=1e-14)
        compiled.jacobian(q[i], P, out64)
        assert np.allclose(out64, robot.jacobian(q[i]), rtol=1e-14, atol=1e-14)
        compiled.gravity(q[i], P, out4)
        assert np.allclose(out4, robot.gravity(q[i]), rtol=1e-14, atol=1e-14)
        tau = robot.inverse_dynamics(q[i], qd[i], qdd[i])
        assert np.allclose(compiled.forward_dynamics(q[i], qd[i], tau, P), qdd[i], rtol=1e-10, atol=1e-10)


def test_solve_spd4_against_numpy():
    rng = np.random.default_rng(31)
    for _ in range(100):
        A = rng.normal(size=(4, 4))
        A = A @ A.T + 0.1 * np.eye(4)
        b = rng.normal(size=4)
        x = np.empty(4)
        assert compiled.solve_spd4(A, b, x)
        assert np.allclose(A @ x, b, rtol=0, atol=1e-10 * np.abs(b).max() * np.linalg.cond(A))
    assert not compiled.solve_spd4(-np.eye(4), np.ones(4), np.empty(4))


def test_compiled_forward_dynamics_refuses_a_massless_robot():
    """The kernels check nothing else, but a singular B is reported (ScaraParameters refuses one)."""
    P = Scara().P.copy()
    names = scara._generated.PARAMETER_NAMES
    for i, name in enumerate(names):
        if name[:3] in ("m_l", "I_l", "m_m", "I_m"):
            P[i] = 0.0
    with pytest.raises(ValueError, match="not positive definite"):
        compiled.forward_dynamics(np.zeros(4), np.zeros(4), np.zeros(4), P)
    with pytest.raises(ScaraValueError, match="not positive definite"):
        Scara().params.replace(m_l=(0, 0, 0, 0), I_l=(0, 0, 0, 0), m_m=(0, 0, 0, 0), I_m=(0, 0, 0, 0))
