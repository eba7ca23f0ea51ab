"""Every public function and method of the package documents each of its parameters (numpydoc).

Walks the ``__all__`` of every module of ``scara``; a parameter counts as documented when its name
appears in the docstring's ``Parameters`` section, alone or in a group (``dt, duration : float``).
The compiled kernels of :mod:`scara.compiled` and the generated module are exempt: their signatures
are the generated code's, documented once in the module's docstring.
"""

import importlib
import inspect
import pkgutil
import re

import pytest

import scara

EXEMPT_MODULES = {"scara.compiled", "scara._generated"}

KNOWN_GAPS: set[str] = set()
"""Public callables whose parameters are not documented yet; the test is a strict xfail for them, so
a fixed entry fails until it is removed from here."""


def _public_modules():
    names = ["scara"] + [m.name for m in pkgutil.walk_packages(scara.__path__, prefix="scara.")]
    out = []
    for n in sorted(names):
        if n in EXEMPT_MODULES or n.startswith("scara.symbolic"):
            continue
        try:
            module = importlib.import_module(n)
        except ImportError:  # an optional dependency (e.g. pinocchio) is missing
            continue
        if hasattr(module, "__all__"):
            out.append(module)
    return out


def _documented(doc):
    """Names listed in the ``Parameters`` section of a numpydoc docstring."""
    sections = "Returns|Yields|Raises|Attributes|Notes|Examples|See Also"
    m = re.search(rf"\n\s*Parameters\n\s*-+\n(.*?)(\n\s*({sections})\n\s*-+\n|\Z)", doc or "", re.S)
    if not m:
        return set()
    names = set()
    for line in m.group(1).splitlines():
        head = re.match(r"^\s{0,8}([*\w][\w, *]*?)\s*(:|$)", line)
        if head and not line.startswith(" " * 8):
            names.update(x.strip().lstrip("*") for x in head.group(1).split(","))
    return names


def _callables():
    seen = set()
    for module in _public_modules():
        for name in module.__all__:
            obj = getattr(module, name, None)
            if obj is None or id(obj) in seen:
                continue
            seen.add(id(obj))
            if inspect.isfunction(obj):
                yield f"{module.__name__}.{name}", obj
            elif inspect.isclass(obj):
                for meth_name, meth in vars(obj).items():
                    public = not meth_name.startswith("_") and obj.__module__.startswith("scara")
                    if inspect.isfunction(meth) and public:
                        yield f"{module.__name__}.{name}.{meth_name}", meth


CASES = sorted(_callables(), key=lambda c: c[0])
_PARAMS = [
    pytest.param(n, f, id=n, marks=pytest.mark.xfail(strict=True, reason="known gap")) if n in KNOWN_GAPS
    else pytest.param(n, f, id=n)
    for n, f in CASES
]


@pytest.mark.parametrize("name, func", _PARAMS)
def test_every_parameter_is_documented(name, func):
    params = [p for p in inspect.signature(func).parameters.values() if p.name not in ("self", "cls")]
    if not params:
        return
    documented = _documented(inspect.getdoc(func))
    missing = [p.name for p in params if p.name not in documented]
    assert not missing, f"{name}: parameters not in its docstring's Parameters section: {missing}"


def test_the_walk_finds_the_public_functions():
    names = {c[0] for c in CASES}
    assert {"scara.viz.widgets.live_figure", "scara.experiments.clik", "scara.clik.run_clik"} <= names
