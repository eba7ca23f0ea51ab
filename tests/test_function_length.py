"""No function of the package runs past 80 lines: a longer one is split into named pieces.

The generated model (``scara/_generated.py``) is exempt: it is written by
``python -m scara.symbolic.codegen`` and read by no one.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "scara"
LIMIT = 80
"""Most lines a function (its decorators excluded, its docstring included) may span."""


def _functions(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            yield node.name, node.lineno, node.end_lineno - node.lineno + 1


MODULES = sorted(p for p in PACKAGE.rglob("*.py") if p.name != "_generated.py")


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE.parent)))
def test_functions_fit_in_eighty_lines(path):
    long = [f"{name} (line {line}): {n} lines" for name, line, n in _functions(path) if n > LIMIT]
    assert not long, f"{path.relative_to(PACKAGE.parent)}: functions over {LIMIT} lines, split them: {long}"


def test_the_check_sees_a_long_function(tmp_path):
    planted = tmp_path / "planted.py"
    planted.write_text("def f():\n" + "    x = 1\n" * LIMIT + "    return x\n", encoding="utf-8")
    assert [n for _, _, n in _functions(planted)] == [LIMIT + 2]
