"""Every public function, method and class of the package has a complete numpydoc docstring.

Walks every public module of ``scara`` and takes each public name (not starting with ``_``) defined in that
module: functions (compiled ones through their Python source), classes, and the public methods,
class methods and static methods of those classes. Each docstring is parsed by numpydoc's
:mod:`numpydoc.docscrape` and checked against the code:

* every parameter of the signature is documented in ``Parameters`` with a type (``*args`` and
  ``**kwargs`` by name and meaning: their types are the receiving call's), and nothing is
  documented there that the signature lacks; a class documents its constructor's parameters (a
  dataclass its fields, in ``Parameters`` or ``Attributes``);
* a function whose body has a ``return <value>`` has a ``Returns`` section, one with a ``yield`` a
  ``Yields`` section;
* the ``Raises`` section names every exception class the body raises itself (``raise X(...)``), and
  :class:`~scara.errors.ScaraValueError` when the body calls a checker of :mod:`scara.validate`.

Only a function's own body counts (not the functions nested in it), read with :mod:`ast`. The
compiled kernels of :mod:`scara.compiled` and the generated module are exempt: their signatures are
the generated code's, documented once in the module's docstring.
"""

import ast
import builtins
import dataclasses
import importlib
import inspect
import pkgutil
import textwrap
import warnings

import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc

import scara
import scara.validate
from scara import loop_interface
from scara.errors import ScaraValueError

EXEMPT_MODULES = {"scara.compiled", "scara._generated"}


# ---------------------------------------------------------------------------------------------
# what is public


def _modules():
    names = ["scara"] + [m.name for m in pkgutil.walk_packages(scara.__path__, prefix="scara.")]
    out = []
    for n in sorted(names):
        if n in EXEMPT_MODULES or any(part.startswith("_") for part in n.split(".")):
            continue  # private modules (``scara._numba_cache``, ``scara.control._checks``) are not API
        try:
            out.append(importlib.import_module(n))
        except ImportError:  # an optional dependency (e.g. pinocchio) is missing
            continue
    return out


def _python_function(obj):
    """The Python function behind ``obj`` (a function or a numba dispatcher), else None."""
    if inspect.isfunction(obj):
        return obj
    py_func = getattr(obj, "py_func", None)
    return py_func if inspect.isfunction(py_func) else None


def _public_objects():
    """``(qualified name, kind, object)`` for every public function, class and method (each once)."""
    seen = set()
    for name, kind, obj in _walk():
        if id(obj) not in seen:
            seen.add(id(obj))
            yield name, kind, obj


def _walk():
    for module in _modules():
        for name, obj in sorted(vars(module).items()):
            if name.startswith("_"):
                continue
            func = _python_function(obj)
            if func is not None and func.__module__ == module.__name__:
                yield f"{module.__name__}.{name}", "function", func
            elif inspect.isclass(obj) and obj.__module__ == module.__name__:
                yield f"{module.__name__}.{name}", "class", obj
                for meth_name, meth in vars(obj).items():
                    if meth_name.startswith("_"):
                        continue
                    if isinstance(meth, (classmethod, staticmethod)):
                        meth = meth.__func__
                    func = _python_function(meth)
                    if func is not None:
                        yield f"{module.__name__}.{name}.{meth_name}", "method", func


# ---------------------------------------------------------------------------------------------
# what the code does, read from its syntax tree


def _own_nodes(func_node):
    """The nodes of a function's body, without those of the functions and classes nested in it."""
    nested = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)
    stack = [n for n in func_node.body if not isinstance(n, nested)]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(child for child in ast.iter_child_nodes(node) if not isinstance(child, nested))


def _function_node(func):
    try:
        source = textwrap.dedent(inspect.getsource(func))
    except (OSError, TypeError):
        return None
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name == func.__name__:
            return node
    return None


def _resolve(expr, namespace):
    """The object an expression of names and attributes (``a.b.c``) refers to, else None."""
    if isinstance(expr, ast.Name):
        return namespace.get(expr.id, getattr(builtins, expr.id, None))
    if isinstance(expr, ast.Attribute):
        base = _resolve(expr.value, namespace)
        return getattr(base, expr.attr, None) if base is not None else None
    return None


def _local_imports(node, func):
    """Names a function imports in its own body (``from ..errors import ScaraValueError``), resolved."""
    package = func.__module__.rpartition(".")[0]
    out = {}
    for n in _own_nodes(node):
        if isinstance(n, ast.ImportFrom):
            try:
                module = importlib.import_module("." * n.level + (n.module or ""), package if n.level else None)
            except ImportError:
                continue
            for alias in n.names:
                value = getattr(module, alias.name, None)
                if value is None:
                    try:
                        value = importlib.import_module(f"{module.__name__}.{alias.name}")
                    except ImportError:
                        continue
                out[alias.asname or alias.name] = value
        elif isinstance(n, ast.Import):
            for alias in n.names:
                try:
                    importlib.import_module(alias.name)
                except ImportError:
                    continue
                out[alias.asname or alias.name.split(".")[0]] = importlib.import_module(alias.name.split(".")[0])
    return out


def _raising_validate_checks():
    """Names of the functions of :mod:`scara.validate` that can raise (directly or via a helper)."""
    tree = ast.parse(inspect.getsource(scara.validate))
    defs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    calls = {name: {c.func.id for c in ast.walk(node) if isinstance(c, ast.Call) and isinstance(c.func, ast.Name)}
             for name, node in defs.items()}
    raising = {name for name, node in defs.items() if any(isinstance(n, ast.Raise) for n in ast.walk(node))}
    grown = True
    while grown:
        more = {name for name in defs if name not in raising and calls[name] & raising}
        raising |= more
        grown = bool(more)
    return {getattr(scara.validate, name) for name in raising if not name.startswith("_")}


_CHECKS = _raising_validate_checks()


def _behaviour(func):
    """What a function's own body does: ``(returns a value, yields, exception classes raised, validates)``."""
    node = _function_node(func)
    if node is None:
        return False, False, set(), False
    namespace = {**func.__globals__, **_local_imports(node, func)}
    returns = yields = validates = False
    raised = set()
    for n in _own_nodes(node):
        if isinstance(n, ast.Return) and n.value is not None:
            returns |= not (isinstance(n.value, ast.Constant) and n.value.value is None)
        elif isinstance(n, (ast.Yield, ast.YieldFrom)):
            yields = True
        elif isinstance(n, ast.Raise) and n.exc is not None:
            target = n.exc.func if isinstance(n.exc, ast.Call) else n.exc
            exc = _resolve(target, namespace)
            if inspect.isclass(exc) and issubclass(exc, BaseException):
                raised.add(exc.__name__)
        elif isinstance(n, ast.Call):
            validates |= any(_resolve(n.func, namespace) is check for check in _CHECKS)
    return returns, yields, raised, validates


# ---------------------------------------------------------------------------------------------
# the checks


def _names(section):
    """Names of a numpydoc parameter list, groups (``dt, duration : float``) split."""
    return [(n.strip().lstrip("*"), p) for p in section for n in p.name.split(",") if n.strip()]


def _exception_names(section):
    """Exception classes a ``Raises`` section names (``scara.errors.X`` counts as ``X``)."""
    out = set()
    for p in section:
        for text in (p.type, p.name):
            out.update(x.strip().split(".")[-1].strip("`~:!") for x in text.split(",") if x.strip())
    return out


def _signature_params(func, drop_first):
    params = list(inspect.signature(func).parameters.values())
    if drop_first and params:
        params = params[1:]
    return [p.name for p in params]


def _variadic(func):
    """``*args`` and ``**kwargs`` names: documented by name and meaning, their type is the call's."""
    kinds = (inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD)
    return {p.name for p in inspect.signature(func).parameters.values() if p.kind in kinds}


def _parameter_problems(params, documented, where="", variadic=()):
    problems = []
    doc_names = dict(_names(documented))
    missing = [p for p in params if p not in doc_names]
    if missing:
        problems.append(f"parameters not documented{where}: {missing}")
    untyped = [n for n, p in doc_names.items() if n in params and n not in variadic and not p.type.strip()]
    if untyped:
        problems.append(f"parameters documented without a type{where}: {untyped}")
    extra = [n for n in doc_names if n not in params]
    if extra:
        problems.append(f"documented parameters that the signature lacks{where}: {extra}")
    return problems


_INTERFACE_DOC = inspect.getdoc(loop_interface)
_INTERFACE_ARGS = {
    "LAW_SIG": ("t", "dt", "q", "qd", "ref", "h", "gains", "model", "state", "work", "tau"),
    "ENV_SIG": ("t", "q", "qd", "x", "xd", "params", "h"),
}


def _interface_of(func, params):
    """``"LAW_SIG"`` or ``"ENV_SIG"`` when ``func`` is a control law or an environment that says so.

    Their arguments are documented once, in the tables of :mod:`scara.loop_interface`; a law's docstring
    names the signature instead of repeating them.
    """
    doc = inspect.getdoc(func) or ""
    for name, args in _INTERFACE_ARGS.items():
        if tuple(params) == args and f"scara.loop_interface.{name}" in doc:
            return name
    return None


def function_problems(func, is_method=False):
    """Everything missing or wrong in a function's numpydoc docstring, as sentences."""
    if not inspect.getdoc(func):
        return ["no docstring"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpydoc warns of unknown sections: they are mistakes here
        try:
            doc = FunctionDoc(func)
        except Exception as exc:  # numpydoc refuses a malformed docstring
            return [f"numpydoc cannot parse the docstring: {exc}"]
    drop_first = is_method and next(iter(inspect.signature(func).parameters), None) in ("self", "cls")
    params = _signature_params(func, drop_first)
    interface = _interface_of(func, params)
    if interface is not None:  # a law or an environment: its arguments are the interface's table
        problems = [f"argument {a!r} is not in scara.loop_interface's table of {interface}"
                    for a in params if f"``{a}``" not in _INTERFACE_DOC and f"``{a}," not in _INTERFACE_DOC
                    and f", {a}``" not in _INTERFACE_DOC]
    else:
        problems = _parameter_problems(params, doc["Parameters"] + doc["Other Parameters"], variadic=_variadic(func))
    returns, yields, raised, validates = _behaviour(func)
    if returns and not doc["Returns"]:
        problems.append("returns a value but has no Returns section")
    if yields and not doc["Yields"]:
        problems.append("yields but has no Yields section")
    named = _exception_names(doc["Raises"])
    if validates:
        raised.add(ScaraValueError.__name__)
    unnamed = sorted(raised - named)
    if unnamed:
        problems.append(f"Raises section does not name {unnamed}")
    return problems


def class_problems(cls):
    """What a class's docstring lacks: its constructor's parameters (a dataclass's fields)."""
    if not inspect.getdoc(cls):
        return ["no docstring"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            doc = ClassDoc(cls, config={"show_class_members": False})
        except Exception as exc:
            return [f"numpydoc cannot parse the docstring: {exc}"]
    documented = doc["Parameters"] + doc["Other Parameters"]
    if dataclasses.is_dataclass(cls):
        fields = [f.name for f in dataclasses.fields(cls) if f.init]
        return _parameter_problems(fields, documented + doc["Attributes"], " (dataclass fields)")[:2] + [
            p for p in _parameter_problems(fields, documented, "") if p.startswith("documented parameters")]
    if "__init__" in vars(cls) and _python_function(vars(cls)["__init__"]) is not None:
        init = vars(cls)["__init__"]
        init_doc = inspect.getdoc(init)
        if init_doc and init_doc != inspect.getdoc(cls):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                documented = documented + FunctionDoc(init)["Parameters"]
        return _parameter_problems(_signature_params(init, True), documented, " (constructor)")
    return []


KNOWN_GAPS: set[str] = set()
"""Public objects whose docstrings are not complete yet; the test is a strict xfail for them, so a
fixed entry fails until it is removed from here."""

CASES = sorted(_public_objects(), key=lambda c: c[0])
_PARAMS = [
    pytest.param(*c, id=c[0], marks=pytest.mark.xfail(strict=True, reason="known gap")) if c[0] in KNOWN_GAPS
    else pytest.param(*c, id=c[0])
    for c in CASES
]


@pytest.mark.parametrize("name, kind, obj", _PARAMS)
def test_numpydoc_docstring_is_complete(name, kind, obj):
    problems = class_problems(obj) if kind == "class" else function_problems(obj, is_method=kind == "method")
    assert not problems, f"{name}: " + "; ".join(problems)


def test_the_walk_finds_the_public_functions():
    names = {c[0]: c[1] for c in CASES}
    expected = {
        "scara.viz.widgets.live_figure": "function",  # a function
        "scara.experiments.inverse_kinematics.clik": "function",  # found where it is defined
        "scara.clik.run_clik": "function",
        "scara.robot.Scara": "class",
        "scara.robot.Scara.fkine": "method",  # a method
        "scara.params.ScaraParameters": "class",  # a dataclass
    }
    assert {n: names.get(n) for n in expected} == expected
    assert not any(n.split(".")[-1].startswith("_") for n in names)
    assert len(CASES) > 300


# ---------------------------------------------------------------------------------------------
# the checks find what they are meant to find


def _planted_defects(x, y, z=1.0):
    """A function whose docstring lacks what its body needs.

    Parameters
    ----------
    x : float
        A value.
    y
        A value without a type.
    w : float
        A parameter the signature lacks.
    """
    if x < 0:
        raise KeyError(x)
    scara.validate.real_scalar(y, "y")
    return x + y + z


def _complete(x, y=1.0):
    """A function whose docstring is complete.

    Parameters
    ----------
    x, y : float
        Values.

    Returns
    -------
    float
        Their sum.

    Raises
    ------
    scara.errors.ScaraValueError
        When ``x`` is not a real number.
    KeyError
        When ``x`` is negative.
    """
    if x < 0:
        raise KeyError(x)

    def inner():
        raise RuntimeError  # a nested function's raise is not the outer function's

    return scara.validate.real_scalar(x, "x") + y


@dataclasses.dataclass
class _PlantedData:
    """A dataclass with a field left out.

    Attributes
    ----------
    a : float
        Documented.
    """

    a: float
    b: float


def test_the_checks_find_planted_defects():
    problems = " | ".join(function_problems(_planted_defects))
    for part in ("not documented: ['z']", "without a type: ['y']", "signature lacks: ['w']",
                 "no Returns section", "'KeyError'", "'ScaraValueError'"):
        assert part in problems
    assert function_problems(_complete) == []
    assert class_problems(_PlantedData) == ["parameters not documented (dataclass fields): ['b']"]


def _law_naming_its_signature(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """A law whose arguments are those of :data:`scara.loop_interface.LAW_SIG`."""


def _law_naming_nothing(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """A law that documents none of its arguments."""


def test_a_law_is_documented_by_the_interface_only_when_it_says_so():
    assert _interface_of(_law_naming_its_signature, _signature_params(_law_naming_its_signature, False)) == "LAW_SIG"
    assert function_problems(_law_naming_its_signature) == []
    assert "not documented" in " ".join(function_problems(_law_naming_nothing))
    for args in _INTERFACE_ARGS.values():  # the interface's tables do list every argument
        assert all(f"``{a}``" in _INTERFACE_DOC or f"``{a}," in _INTERFACE_DOC or f", {a}``" in _INTERFACE_DOC
                   for a in args)
