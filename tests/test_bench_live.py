"""The pure parts of ``benchmarks/bench_live.py``: which notebooks and cells are live, the plan of a discrete
control's changes, the statistics of a control's moves and the tables. No browser is started."""

import math
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
try:
    import bench_live as bl  # noqa: E402
finally:
    sys.path.pop(0)


def _move(latency, first=None, timed_out=False, blank=0):
    return {"latency_ms": latency, "first_ms": latency if first is None else first, "timed_out": timed_out,
            "blank_frames": blank, "changes": 0 if latency is None else 1}


def _row(**kw):
    row = {"notebook": "03_inverse_kinematics", "widget": "clik_live", "control": "K [1/s]", "kind": "slider",
           "load0": 0.5, "load1": 1.25, "enabled_by": "", **bl.summarize([_move(120.0), _move(180.0)])}
    row.update(kw)
    return row


# ----------------------------------------------------------------------------- notebooks and cells
def test_has_live_cell_needs_a_code_cell_tagged_live():
    live = {"cell_type": "code", "metadata": {"tags": ["remove-output", "skip-execution"]}, "source": "x()"}
    assert bl.has_live_cell({"cells": [{"cell_type": "markdown", "metadata": {}}, live]})
    assert not bl.has_live_cell({"cells": [{**live, "cell_type": "markdown"}]})
    assert not bl.has_live_cell({"cells": [{**live, "metadata": {"tags": ["remove-output"]}}]})
    assert not bl.has_live_cell({"cells": []})


def test_the_book_has_live_cells_in_chapters_01_to_09():
    paths = bl.live_notebook_paths(ROOT)
    assert [Path(p).name[:2] for p in paths] == [f"{k:02d}" for k in range(1, 10)]


@pytest.mark.parametrize("source, name", [
    ("vc.clik_live()", "clik_live"),
    ("import scara.viz.drag as vd\n\nbox = vd.drag_live()  # press and drag\n", "drag_live"),
    ("chase_live(piece=0.04)\n# a comment line\n", "chase_live"),
    ("box", "cell 7"),
    ("", "cell 7"),
])
def test_widget_name_is_the_call_on_the_last_line_of_code(source, name):
    assert bl.widget_name(source, 7) == name


# ----------------------------------------------------------------------------- discrete controls
def test_change_plan_makes_every_option_change_and_ends_at_the_default():
    options = ["inverse", "transpose", "pseudoinverse", "dls", "second_order"]
    plan = bl.change_plan(options, "transpose", 7)
    assert len(plan) == 10  # two whole rounds: at least 7 changes
    assert plan[:5] == ["pseudoinverse", "dls", "second_order", "inverse", "transpose"]
    assert plan[-1] == "transpose"
    assert all(plan.count(o) == 2 for o in options)
    assert all(a != b for a, b in zip(["transpose"] + plan, plan, strict=False))  # every step is a change


def test_change_plan_of_a_checkbox_toggles_both_ways_an_even_number_of_times():
    assert bl.change_plan([False, True], False, 7) == [True, False] * 4
    assert bl.change_plan([False, True], True, 1) == [False, True]


@pytest.mark.parametrize("options, current, moves, word", [
    (["a"], "a", 3, "options"),
    (["a", "b"], "c", 3, "current"),
    (["a", "b"], "a", 0, "moves"),
    (["a", "b"], "a", True, "moves"),
    (["a", "b"], "a", 2.0, "moves"),
])
def test_change_plan_refuses_bad_input_by_name(options, current, moves, word):
    with pytest.raises(ValueError, match=word):
        bl.change_plan(options, current, moves)


# ----------------------------------------------------------------------------- statistics
def test_summarize_counts_missed_moves_and_takes_the_median_of_the_repaints():
    s = bl.summarize([_move(100.0), _move(300.0, first=90.0), _move(200.0, timed_out=True, blank=2), _move(None)])
    assert (s["moves"], s["n"], s["missed"], s["blank"]) == (4, 3, 2, 1)
    assert s["median"] == pytest.approx(200.0, abs=1e-12)
    assert s["max"] == pytest.approx(300.0, abs=1e-12)
    assert s["first"] == pytest.approx(100.0, abs=1e-12)  # median of 100, 90, 200


def test_summarize_of_an_even_number_of_moves_averages_the_middle_two():
    s = bl.summarize([_move(v) for v in (400.0, 100.0, 250.0, 150.0)])
    assert s["median"] == pytest.approx(200.0, abs=1e-12)


def test_summarize_without_a_repaint_gives_nan_not_zero():
    s = bl.summarize([_move(None), _move(None)])
    assert (s["moves"], s["n"], s["missed"]) == (2, 0, 2)
    assert math.isnan(s["median"]) and math.isnan(s["max"]) and math.isnan(s["first"])
    assert math.isnan(bl.summarize([])["median"])


# ----------------------------------------------------------------------------- tables
def test_markdown_table_has_one_cell_per_column_on_every_line():
    rows = [_row(), _row(control="a|b", kind="dropdown", moves=10),
            _row(control="ζ", enabled_by="off by default; enabled by method = second_order"),
            _row(**bl.summarize([_move(None)]))]
    lines = bl.markdown_table(rows).splitlines()
    assert len(lines) == 2 + len(rows)
    cells = [re.split(r"(?<!\\)\|", ln)[1:-1] for ln in lines]
    assert all(len(c) == len(bl.COLUMNS) for c in cells)
    head = [c.strip() for c in cells[0]]
    assert head[:7] == ["notebook", "widget", "control", "kind", "moves", "median ms", "max ms"]
    assert [c.strip() for c in cells[3]][2:7] == ["a\\|b", "dropdown", "10", "150", "180"]
    first = [c.strip() for c in cells[2 + 0]]
    assert first[7:9] == ["0.50", "1.25"]  # the load before and after, as measured
    assert "enabled by method = second_order" in cells[4][-1]
    assert [c.strip() for c in cells[5]][5:7] == ["-", "-"]
    assert "1 of 1 without a settled repaint" in cells[5][-1]


def test_text_table_right_aligns_numbers_under_their_headings():
    text = bl.format_table([_row(), _row(control="a much longer control label than fits", max=1234.4)])
    head, rule, *body = text.splitlines()
    assert set(rule) == {"-"}
    end = head.index("max ms") + len("max ms")
    assert [ln[end - 4:end] for ln in body] == [" 180", "1234"]
    assert all(ln.index("slider") == head.index("kind") for ln in body)  # a long label is cut to its column


def test_over_goal_lists_the_slow_and_the_never_repainted_slowest_first():
    rows = [_row(control="fast", median=120.0), _row(control="at", median=300.0),
            _row(control="slow", median=480.0), _row(control="none", median=float("nan"))]
    assert [r["control"] for r in bl.over_goal(rows)] == ["none", "slow", "at"]
    assert [r["control"] for r in bl.over_goal(rows, goal_ms=100.0)] == ["none", "slow", "at", "fast"]


def test_markdown_report_states_the_date_the_command_and_the_load():
    rows = [_row(load0=2.5, load1=3.0), _row(control="Δt [ms]", median=320.0, load0=3.0, load1=4.75)]
    meta = {"date": "2026-12-20 02:10 UTC", "load0": 2.25, "load1": 5.0, "moves": 7, "external": [],
            "command": "python benchmarks/bench_live.py --moves 7", "commit": "abc1234 a subject", "seconds": 812.0,
            "windowing": "JupyterLab's default (contentVisibility)"}
    text = bl.markdown_report(rows, meta)
    head, blank, para = text.splitlines()[:3]
    assert head == "### Every control (2026-12-20 02:10 UTC, 1-min load 2.25 → 5.00)"
    assert blank == ""
    assert "`python benchmarks/bench_live.py --moves 7` at abc1234," in para
    assert "notebook windowing JupyterLab's default (contentVisibility);" in para
    assert "1-min load 2.50-4.75 over the controls' moves" in para
    assert "1 of 2 controls under the 300 ms median" in para
    assert "not to 127.0.0.1: none" in para
    assert text.count("| 03_inverse_kinematics |") == 2


def test_markdown_report_names_the_notebooks_not_measured():
    meta = {"date": "2026-12-20 02:10 UTC", "load0": 2.0, "load1": 2.0, "moves": 7, "external": [],
            "command": "python benchmarks/bench_live.py", "commit": "abc1234", "seconds": 10.0, "partial": True,
            "windowing": "'none'",
            "failed": {"notebooks/02_trajectory.ipynb": "TimeoutError: cells still running after 600 s"}}
    para = bl.markdown_report([_row()], meta).splitlines()[2]
    assert para.endswith("total 10 s. Run not finished: the notebooks measured so far. Not measured: "
                         "notebooks/02_trajectory.ipynb (TimeoutError: cells still running after 600 s).")


def test_lab_server_refuses_an_unknown_windowing_mode():
    with pytest.raises(ValueError, match=r"windowing must be one of .* got 'virtual'"):
        bl.lab.LabServer(windowing="virtual")
