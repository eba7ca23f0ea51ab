"""Tests of the Markdown tables of the model notebook (scara.viz.tables)."""

import re

import pytest
import sympy as sp

from scara import ScaraParameters
from scara.symbolic import dynamics, report
from scara.symbolic.regressor import PI_NAMES, base_parameters
from scara.symbolic.symbols import a1, a2, m_m, q, qd
from scara.viz import tables


def _rows(markdown):
    """Body rows of a Markdown table, as lists of stripped cells."""
    lines = markdown.splitlines()
    assert lines[1].startswith("|---")
    return [[c.strip() for c in line.strip("|").split("|")] for line in lines[2:]]


@pytest.fixture(scope="module")
def model():
    return dynamics.model()


@pytest.fixture(scope="module")
def base():
    return base_parameters()


def test_latex_uses_book_notation():
    assert tables.latex(qd[0]) == r"\dot{\theta}_{1}"
    assert tables.latex(q[2]) == "d_{3}"
    assert tables.latex(m_m[2] * a1**2) == "a_{1}^{2} m_{m_3}"


def test_parameter_table_has_a_row_per_field():
    p = ScaraParameters()
    rows = _rows(tables.parameter_table(p))
    assert [r[0] for r in rows] == [f"`{name}`" for name in ScaraParameters.field_names()]
    assert all(len(r) == 5 and r[3] and r[4] for r in rows), "every field needs a unit and a meaning"
    by_name = {r[0].strip("`"): r for r in rows}
    assert by_name["a1"][2] == "0.5"
    assert by_name["m_l"][2] == "15, 10, 3, 1"
    assert by_name["k_r"][2] == "50, 50, 314.159, 20"  # ball screw, 20 mm lead: 2 pi / 0.02 rad/m
    assert "rad/m" in by_name["k_r"][3]


def test_parameter_table_follows_the_values():
    rows = _rows(tables.parameter_table(ScaraParameters(a1=0.4, m_m=(1, 2, 3, 4))))
    by_name = {r[0].strip("`"): r for r in rows}
    assert by_name["a1"][2] == "0.4"
    assert by_name["m_m"][2] == "1, 2, 3, 4"


def test_errata_table_inertia(model):
    rows = report.compare(report.INERTIA_EQ19, model["B"], "b")
    assert [r["entry"] for r in rows] == ["b11", "b12", "b21", "b22"]
    # b11: the report leaves out the stage motors' a2^2 and cos(theta2) terms
    m34 = m_m[2] + m_m[3]
    expected = -m34 * (a2**2 + 2 * a1 * a2 * sp.cos(q[1]))
    assert sp.simplify(rows[0]["difference"] - expected) == 0
    md = _rows(tables.errata_table(rows))
    assert [r[0] for r in md] == ["$b_{11}$", "$b_{12}$", "$b_{21}$", "$b_{22}$"]
    assert md[0][3] == "$" + tables.latex(rows[0]["difference"]) + "$"
    assert r"\cos{\left(\theta_{2} \right)}" in md[0][3] and "m_{m_3}" in md[0][3]


def test_errata_table_gravity_and_coriolis(model):
    assert report.compare(report.GRAVITY_EQ22, model["g"], "g") == []
    assert tables.errata_table([]) == "No entry differs."
    rows = report.compare(report.CORIOLIS_EQ21, model["C"], "c")
    assert [r["entry"] for r in rows] == ["c11", "c12", "c21", "c22"]


def test_errata_table_regressor_labels():
    row = {"entry": "y1,18", "i": 1, "j": 18, "printed": sp.Integer(2), "derived": sp.Integer(1),
           "difference": sp.Integer(1)}
    (cells,) = _rows(tables.errata_table([row]))
    assert cells == ["$y_{1,18}$", "$2$", "$1$", "$1$"]


def test_errata_cells_have_no_bare_pipe():
    row = {"entry": "b11", "i": 1, "j": 1, "printed": sp.Abs(a1), "derived": 0, "difference": sp.Abs(a1)}
    line = tables.errata_table([row]).splitlines()[2]
    assert line.count("|") == 5


def test_base_parameter_table(base):
    rows = _rows(tables.base_parameter_table(base))
    assert len(rows) == 8
    assert rows[0][0] == r"$\beta_{1}$"
    assert any("m_{l_3}" in r[2] and "m_{m_4}" in r[2] for r in rows), "the stage mass is a base parameter"


def test_identifiability_table(base):
    rows = _rows(tables.identifiability_table(base))
    assert len(rows) == 20
    assert all(r[3] for r in rows), "every parameter needs a reason"
    first = rows[0]
    assert re.search(r"m_{l_1}", first[0]) and first[1] == "not at all" and first[2] == "—"
    assert rows[5][1] == "individually"
    assert set(tables.PI_REASONS) == set(PI_NAMES)
