"""The package's layers (DESIGN.md section 3): every import goes downward, sim and control stay apart,
no module imports itself through others, and nothing below ``scara.viz`` loads matplotlib.

The imports are read from the source with :mod:`ast` (module-level and function-level, absolute and
relative), so an import that only runs on some call counts as much as one at the top.
"""

import ast
import pathlib
import subprocess
import sys

import pytest

import scara

PACKAGE = pathlib.Path(scara.__file__).resolve().parent
ROOT = PACKAGE.parent

LAYERS = {
    "symbolic": 0,    # sympy: the model derived once; the code generator writes scara/_generated.py
    "core": 1,        # the numeric model: parameters, the robot, the generated and compiled kernels, checks
    "algorithms": 2,  # planning and kinematic algorithms
    "interface": 3,   # what the engine and the controllers share
    "sim": 4,         # the plant and the engine ...
    "control": 4,     # ... and the controllers: siblings, neither imports the other
    "study": 5,       # studies: many runs of an experiment on a Dask cluster
    "experiments": 6,
    "viz": 7,
}
"""Layer ranks, lowest first; a module imports only from its own rank or below."""

MODULES = {
    "scara.symbolic": "symbolic",
    "scara": "core", "scara.errors": "core", "scara.validate": "core", "scara._numba_cache": "core",
    "scara.smallmat": "core", "scara._generated": "core", "scara.compiled": "core", "scara.native": "core",
    "scara.params": "core",
    "scara.robot": "core", "scara.task_error": "core", "scara.lti": "core", "scara.constants": "core",
    "scara.loop": "core",
    "scara.course": "core",  # reads the course's own sources (toc, notebooks): standard library only
    "scara.planning": "algorithms", "scara.trajectory": "algorithms", "scara.manipulability": "algorithms",
    "scara.clik": "algorithms", "scara.potentials": "algorithms",
    "scara.loop_interface": "interface",
    "scara.sim": "sim", "scara.sim.c_engine": "sim",
    "scara.control": "control",
    "scara.control.c_laws": "control",  # the C laws through scara.native (core)
    "scara.study": "study",
    "scara.experiments": "experiments", "scara.experiments.motion_control": "experiments",
    "scara.experiments.c_controller": "experiments",  # the C chapter's runs, through scara.native and the C laws
    "scara.viz": "viz", "scara.viz.motion_control": "viz", "scara.viz.c_controller": "viz",
}
"""Where each module belongs: a module, or a package standing for every module in it."""

SIBLINGS = {frozenset({"sim", "control"})}
"""Layers of the same rank that must not import each other."""

IMPORTED_ONLY_BY = {"symbolic": {"symbolic", "viz"}}
"""Layers that only some may import: sympy runs at build time and, in viz, to typeset the model's tables."""

TOP_ONLY = ("matplotlib", "mpl_toolkits", "ipywidgets", "ipympl", "control")
"""Third-party packages only viz may import (python-control loads matplotlib.pyplot when imported)."""


def _module_name(path):
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts), path.name == "__init__.py"


def _sources():
    return {name: (path, is_pkg) for path in sorted(PACKAGE.rglob("*.py"))
            for name, is_pkg in [_module_name(path)]}


SOURCES = _sources()


def _imports(name, path, is_pkg, known):
    """``(imported, line)`` for every import in the module's source: scara modules by name, others by top package."""
    package = name if is_pkg else name.rpartition(".")[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - (node.level - 1)])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module
            for alias in node.names:
                candidate = f"{base}.{alias.name}"
                out.append((candidate if candidate in known else base, node.lineno))
    resolved = []
    for target, line in out:
        if target.split(".")[0] == "scara":
            while target not in known:  # `import scara.sim.engine.x`-style names resolve to the module
                target = target.rpartition(".")[0]
        resolved.append((target, line))
    return resolved


def _layer(name):
    """The layer of a module: its own entry, else its package's (the root ``scara`` stands only for itself)."""
    while name not in MODULES and "." in name:
        name = name.rpartition(".")[0]
        if name == "scara":
            return None
    return MODULES.get(name)


GRAPH = {name: _imports(name, path, is_pkg, SOURCES) for name, (path, is_pkg) in SOURCES.items()}


def _violations(graph):
    bad = []
    for name, imports in graph.items():
        mine = _layer(name)
        for target, line in imports:
            where = f"{name} (line {line}, layer {mine})"
            if target.split(".")[0] != "scara":
                if target.split(".")[0] in TOP_ONLY and mine != "viz":
                    bad.append(f"{where} imports {target}, which only viz may import")
                continue
            theirs = _layer(target)
            if mine is None or theirs is None:
                continue  # unplaced: test_every_module_has_a_layer names it
            if frozenset({mine, theirs}) in SIBLINGS:
                bad.append(f"{where} imports {target} (layer {theirs}): sim and control are siblings")
            elif LAYERS[theirs] > LAYERS[mine]:
                bad.append(f"{where} imports {target} from the higher layer {theirs}")
            elif theirs in IMPORTED_ONLY_BY and mine not in IMPORTED_ONLY_BY[theirs]:
                bad.append(f"{where} imports {target} (layer {theirs}), which only {IMPORTED_ONLY_BY[theirs]} may")
    return bad


def _cycles(graph):
    """Strongly connected components with more than one module (or a module importing itself), Tarjan."""
    index, low, stack, on, found = {}, {}, [], set(), []
    edges = {m: sorted({t for t, _ in imps if t in graph}) for m, imps in graph.items()}

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in edges[v]:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_every_module_has_a_layer():
    missing = sorted(name for name in SOURCES if _layer(name) is None)
    assert not missing, f"modules not placed in tests/test_layers.py MODULES (give each a layer): {missing}"
    assert set(MODULES.values()) <= set(LAYERS)


def test_imports_go_downward_and_sim_and_control_stay_apart():
    bad = _violations(GRAPH)
    assert not bad, "imports against the layers (DESIGN.md section 3):\n" + "\n".join(bad)


def test_no_import_cycle():
    cycles = _cycles(GRAPH)
    assert not cycles, f"modules importing each other (directly or through others): {cycles}"


def test_the_checks_catch_what_they_are_for():
    """Each rule fires on a graph that breaks it (the real graph with one import added)."""
    def added(module, target):
        g = {k: list(v) for k, v in GRAPH.items()}
        g[module].append((target, 1))
        return g

    assert not _violations(GRAPH) and not _cycles(GRAPH)  # so what follows comes from the one import added
    assert _layer("scara.new_module") is None and _layer("scara.sim.new_module") == "sim"
    upward = _violations(added("scara.robot", "scara.clik"))
    assert upward == ["scara.robot (line 1, layer core) imports scara.clik from the higher layer algorithms"]
    sibling = _violations(added("scara.control.force", "scara.sim.contact"))
    assert sibling == ["scara.control.force (line 1, layer control) imports scara.sim.contact (layer sim): "
                       "sim and control are siblings"]
    assert _violations(added("scara.sim.engine", "matplotlib.pyplot"))[0].endswith("which only viz may import")
    assert _violations(added("scara.clik", "scara.symbolic.symbols"))
    assert _cycles(added("scara.params", "scara.robot")) == [["scara.params", "scara.robot"]]
    assert _cycles(added("scara.errors", "scara.errors")) == [["scara.errors"]]


def test_relative_and_function_level_imports_are_read():
    imports = dict(GRAPH["scara.experiments.warmup"])
    assert "scara.sim" in imports  # `from .. import sim` inside warm_up()
    assert "scara.experiments.potentials" in imports  # `from . import potentials`
    assert "scara.loop_interface" in dict(GRAPH["scara.sim.engine"])  # `from ..loop_interface import ...`


LIGHT = r"""
import importlib, pkgutil, sys
import numpy as np
import scara, scara.sim, scara.control, scara.experiments
for pkg in (scara.sim, scara.control, scara.experiments):
    for m in pkgutil.iter_modules(pkg.__path__, prefix=pkg.__name__ + "."):
        importlib.import_module(m.name)
from scara.control import force, impedance
from scara.sim.contact import Plane
plane, t = Plane(), np.linspace(0.0, 0.5, 501)
for loop in force.LOOPS:
    force.normal_loop(plane, loop)
    force.closed_loop_poles(plane, loop)
    force.predicted_force(t, plane, loop)
force.design_pi(plane), force.design_velocity_gain(plane), force.payload_force_error(4.0)
impedance.normal_force_tf(plane), impedance.contact_step_info(plane), impedance.predicted_contact_force(t, plane)
from scara import clik, lti
for m in (clik.error_system("second_order", K_P=2500.0, K_D=20.0), clik.error_system("inverse", K=1900.0, dt=1e-3)):
    m.poles(), lti.initial_response(m, np.arange(11) * 1e-3, [0.02] + [0.0] * (m.nstates - 1))
print(sorted(m for m in ("matplotlib", "matplotlib.pyplot", "ipywidgets", "control") if m in sys.modules))
"""


def test_lower_layers_load_neither_matplotlib_nor_widgets():
    """A fresh process importing every module below viz and running the linear models loads no plotting."""
    out = subprocess.run([sys.executable, "-c", LIGHT], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize("name", ["scara.sim", "scara.control"])
def test_sim_and_control_import_apart(name):
    """Each sibling imports without the other (a fresh process)."""
    other = "scara.control" if name == "scara.sim" else "scara.sim"
    code = f"import sys, {name}; print({other!r} in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"
