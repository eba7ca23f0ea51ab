"""Long expressions broken into display lines that fit the column (scara.viz.equations, scara.viz.errata)."""

import pytest
import sympy as sp

from scara.errors import ScaraValueError
from scara.viz.equations import equation, matrix_equations, visible_length
from scara.viz.errata import errata_markdown

x, y, z = sp.symbols("x y z")


def _lines(tex):
    return [line for line in tex.split("\\\\")]


def test_visible_length_counts_drawn_characters():
    assert visible_length(r"\theta_{1}") == 2
    assert visible_length(r"\cos{\left(x \right)}") == 6  # "cos(x)"
    assert visible_length("m_{l_2}") == 3


def test_short_expression_stays_on_one_line():
    assert equation("f", x + y) == "f = x + y"


def test_long_sum_is_broken_within_the_budget_and_keeps_every_term():
    terms = [sp.Symbol(f"a_{{{k}}}") * sp.cos(x) ** k for k in range(1, 25)]
    tex = equation("f", sp.Add(*terms), width=40)
    lines = _lines(tex)
    assert tex.startswith(r"\begin{aligned}") and len(lines) > 3
    assert all(
        visible_length(line.replace(r"\begin{aligned}", "").replace(r"\end{aligned}", "")) <= 40 for line in lines
    )
    # every term appears exactly once
    assert all(tex.count(f"a_{{{k}}}") == 1 for k in range(1, 25))


def test_a_product_with_a_long_sum_is_opened_between_big_parentheses():
    inner = sp.Add(*[sp.Symbol(f"b_{{{k}}}") * y**2 for k in range(1, 20)])
    tex = equation("g", z * inner, width=30)
    assert r"\Big(" in tex and r"\Big)" in tex and len(_lines(tex)) > 2


def test_wide_matrix_names_its_long_entries():
    long = sp.Add(*[sp.Symbol(f"c_{{{k}}}") * sp.sin(x) for k in range(12)])
    out = matrix_equations("M", sp.Matrix([[long, 0], [1, long + 1]]), entry="m", width=50)
    assert "m_{11}" in out[0] and "m_{22}" in out[0]
    assert out[1].startswith(r"\begin{aligned}") or out[1].startswith("m_{11} =")
    assert len(out) == 3


def test_narrow_matrix_is_one_equation():
    assert matrix_equations("M", sp.eye(2)) == [r"M = \left[\begin{matrix}1 & 0\\0 & 1\end{matrix}\right]"]


@pytest.mark.parametrize("width", [0, 5, 12.5, "60"])
def test_bad_width_is_refused(width):
    with pytest.raises(ScaraValueError, match="width"):
        equation("f", x, width=width)


def test_errata_needs_a_reason_for_every_entry():
    row = {"entry": "b11", "printed": 2 * x, "derived": x, "difference": x}
    with pytest.raises(ScaraValueError, match="b11"):
        errata_markdown([row], {})
    md = errata_markdown([row], {"b11": "a reason"})
    assert "| $b_{11}$ | $x$ | a reason |" in md and ":::{dropdown} $b_{11}$" in md
