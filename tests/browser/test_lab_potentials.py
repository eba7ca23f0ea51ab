"""The chase of ``09_potentials`` in a real JupyterLab: a scripted mouse drag moves the goal and the robot follows.

One JupyterLab server and one headless Chromium (``tests/browser/lab.py``); the notebook runs whole, then the
test raises the chase's damping (so that the robot settles instead of swinging), drags the goal twice on the
ipympl canvas and reads the figure's message line, which gives the goal, the end-effector and the
simulated time. Needs ``/usr/bin/chromium``.
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import pytest
from lab import ROOT, LabBrowser, block_page, ghost_pixels, kernel_full_draw, kernel_run, save_pixels, wait_canvas_quiet

pytestmark = pytest.mark.browser

LAB_ROOT = Path(os.environ.get("SCARA_LAB_ROOT", ROOT)).resolve()
NOTEBOOK = "notebooks/09_potentials.ipynb"
MESSAGE = re.compile(
    r"goal \((?P<gx>-?[\d.]+), (?P<gy>-?[\d.]+)\) m; end-effector \((?P<x>-?[\d.]+), (?P<y>-?[\d.]+)\) m; "
    r"(?P<d>[\d.]+) m apart; t = (?P<t>[\d.]+) s"
)
CHASE_BOX = ("[w for w in __import__('ipywidgets.widgets.widget', fromlist=['_instances'])._instances.values()"
             " if hasattr(w, 'timer') and hasattr(w, 'state')][0]")
"""The chase's widget (``scara.viz.chase.chase_live``), as a Python expression in the notebook's kernel."""
GHOST_LEVEL = 2
"""Largest difference of a channel (of 255) between the canvas and a full draw that is not a ghost (as in
``test_lab_force.py``: the canvas shows the kernel's PNG 1:1 and losslessly, so it is exact)."""
GHOST_AREA = 30
"""Most pixels that may differ: a quarter of the smallest artist the chase can leave behind, its goal's star
(16 pt at 96 dpi, 21 px across: about 120 px of ink); an arm or a title left behind is hundreds of pixels."""
START_GOAL = (0.3, 0.6)
"""The chase's first goal (``scara.viz.chase.chase_live``)."""


def _read(box) -> dict:
    text = box.locator(".scara-live-message").inner_text()
    m = MESSAGE.search(text)
    return {k: float(v) for k, v in m.groupdict().items()} if m else {}


def _wait(box, condition, timeout: float = 30.0) -> dict:
    deadline = time.monotonic() + timeout
    last = {}
    while time.monotonic() < deadline:
        last = _read(box)
        if last and condition(last):
            return last
        time.sleep(0.2)
    raise AssertionError(f"the chase's message never met the condition; last read {last}")


def _drag(page, canvas_box, start, end, steps=12):
    """Press at ``start``, move to ``end`` and release; points as fractions of the canvas (x right, y down)."""
    x0 = canvas_box["x"] + start[0] * canvas_box["width"]
    y0 = canvas_box["y"] + start[1] * canvas_box["height"]
    x1 = canvas_box["x"] + end[0] * canvas_box["width"]
    y1 = canvas_box["y"] + end[1] * canvas_box["height"]
    page.mouse.move(x0, y0)
    page.mouse.down()
    page.mouse.move(x1, y1, steps=steps)
    page.mouse.up()


def test_drag_moves_the_goal_and_the_robot_follows(lab_browser: LabBrowser, tmp_path):
    browser = lab_browser
    browser.open_and_run(NOTEBOOK, timeout=600.0, live_only=True)  # a fresh run: the chase starts at its first goal
    try:
        browser.wait_for_figures()
        chase = [w for w in browser.live_widgets() if [s["label"] for s in w["sliders"]] == ["damping [N s/m]"]]
        assert len(chase) == 1, f"one chase figure expected, found {browser.live_widgets()}"
        index = chase[0]["index"]
        page = browser.page
        box = page.locator(f'[data-lab-live="{index}"]')
        assert "DLS switch" in box.inner_text()
        r = browser.move(index, 0, 1.0)  # damping to the top of its range: the robot settles
        assert r["changes"] and not r["timed_out"], r
        canvas = box.locator(".scara-live-figure canvas").last
        canvas.scroll_into_view_if_needed()
        area = canvas.bounding_box()

        _drag(page, area, (0.45, 0.5), (0.7, 0.3))  # right and up
        first = _wait(box, lambda m: m["t"] > 0.5)
        assert (first["gx"], first["gy"]) != START_GOAL
        settled = _wait(box, lambda m: m["d"] < 0.03 and m["t"] > first["t"] + 1.0)
        assert abs(settled["x"] - settled["gx"]) < 0.03 and abs(settled["y"] - settled["gy"]) < 0.03

        _drag(page, area, (0.7, 0.3), (0.4, 0.75))  # left and down: the goal follows the mouse
        moved = _wait(box, lambda m: abs(m["gx"] - settled["gx"]) > 0.1)
        assert moved["gx"] < settled["gx"] - 0.1 and moved["gy"] < settled["gy"] - 0.1
        assert moved["d"] > 0.1  # the robot is left behind for a moment...
        t_move, wall = moved["t"], time.monotonic()
        # ...and catches up (the mouse's last moves may still be arriving when the first new goal is read)
        again = _wait(box, lambda m: m["d"] < 0.03 and m["t"] > t_move + 0.5)
        assert again["gx"] < settled["gx"] - 0.1 and again["gy"] < settled["gy"] - 0.1
        assert again["t"] - t_move <= 1.5 * (time.monotonic() - wall) + 0.5  # no faster than real time
        assert "Traceback" not in box.inner_text()

        # no ghost: after a move of the damping (the title changes) and a drag on a busy page (as in
        # test_lab_force.py: the images sent meanwhile arrive together, the browser paints the last), the timer
        # stopped, the canvas shows what a full draw shows
        stop = f"{CHASE_BOX}.timer.stop(); {CHASE_BOX}.state['running'] = False"
        kernel_run(browser, stop)  # the robot still sways about the goal: the move would never settle
        wait_canvas_quiet(browser, f'[data-lab-live="{index}"] .scara-live-figure')
        r = browser.move(index, 0, -0.5)
        assert r["changes"] and not r["timed_out"], r
        page.mouse.move(area["x"] + 0.4 * area["width"], area["y"] + 0.75 * area["height"])
        page.mouse.down()
        for fx, fy in [(0.6, 0.4), (0.3, 0.3), (0.65, 0.6)]:
            page.mouse.move(area["x"] + fx * area["width"], area["y"] + fy * area["height"], steps=8)
            block_page(browser, 300.0)
            time.sleep(0.3)
        page.mouse.up()
        assert "D = 40" not in kernel_run(browser, f"print({CHASE_BOX}.live.artists['title'].get_text())")
        kernel_run(browser, stop)
        figure = f'[data-lab-live="{index}"] .scara-live-figure'
        shown = wait_canvas_quiet(browser, figure)
        drawn = kernel_full_draw(browser, f"{CHASE_BOX}.figure.canvas")
        ghosts, where = ghost_pixels(shown, drawn, GHOST_LEVEL)
        if ghosts > GHOST_AREA:
            save_pixels(shown, tmp_path / "canvas.png")
            save_pixels(drawn, tmp_path / "full_draw.png")
        assert ghosts <= GHOST_AREA, f"{ghosts} pixels differ from a full draw in {where} (x0, y0, x1, y1); {tmp_path}"
        assert ghost_pixels(wait_canvas_quiet(browser, figure), drawn, GHOST_LEVEL)[0] == 0
    finally:
        # always: the chase is left settled at its goal, where a move of its damping slider need not repaint,
        # so the repaint test of test_lab.py runs the notebook afresh
        browser.shutdown_kernel()
    assert not browser.external_requests()
