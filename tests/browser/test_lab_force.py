"""Drag the robot's tip with the mouse in a real JupyterLab (notebook 07): the tip follows the hand.

Opens ``notebooks/08_impedance_force_control.ipynb`` in JupyterLab (``tests/browser/lab.py``), runs it, finds
the drag figure (class ``scara-drag``: a live figure and the ``scara-drag-tip`` line), and drags on its canvas with the
mouse: press, move, hold still, release. While held, the tip must settle where the two springs balance,
``(K_s hand + K_P rest) / (K_s + K_P)``, read from the figure's own text line; once released it must return
to rest. Needs ``/usr/bin/chromium``; not the built book.
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import numpy as np
import pytest
from lab import ROOT, LabBrowser, block_page, ghost_pixels, kernel_full_draw, save_pixels, wait_canvas_quiet

from scara.experiments.interaction import TipDrag

pytestmark = pytest.mark.browser

LAB_ROOT = Path(os.environ.get("SCARA_LAB_ROOT", ROOT)).resolve()
NOTEBOOK = "notebooks/08_impedance_force_control.ipynb"
_NUMBER = r"(-?\d+\.\d+)"
DRAG_CANVAS = ("[w for w in __import__('ipywidgets.widgets.widget', fromlist=['_instances'])._instances.values()"
               " if hasattr(w, 'drag_figure')][0].drag_figure.live.figure.canvas")
"""The drag figure's ipympl canvas, as a Python expression in the notebook's kernel."""
GHOST_LEVEL = 2
"""Largest difference of a channel (of 255) between the canvas and a full draw that is not a ghost. The browser
shows the PNG the kernel sent, decoded losslessly and copied 1:1 (device pixel ratio 1: the canvas is the figure's
size in pixels), so a canvas that shows what a full draw shows equals it exactly; 2 levels leave room for a
canvas's colour rounding, far below the 30 or more levels between the figure's colours and its white."""
GHOST_AREA = 16
"""Most pixels that may differ: a quarter of the smallest artist a drag can leave behind, the hand's dot (7 pt
at 96 dpi, 9.3 px across: 68 px); an arm, a band or a text line left behind is hundreds of pixels."""


def _state(page, box):
    """``(tip (2,), hand (2,) or None, t)`` from the drag figure's text line."""
    text = box.locator(".scara-drag-tip").inner_text()
    tip = re.search(rf"tip x = {_NUMBER} m, y = {_NUMBER} m", text)
    hand = re.search(rf"hand x = {_NUMBER} m, y = {_NUMBER} m", text)
    t = re.search(rf"t = {_NUMBER} s", text)
    assert tip and t, f"unexpected text in the drag line: {text!r}"
    return (np.array([float(tip[1]), float(tip[2])]), None if hand is None else np.array([float(hand[1]),
            float(hand[2])]), float(t[1]))


def _wait_settled(page, box, timeout=20.0):
    """The state once the simulated time has run on and the tip stopped moving (to 1 mm)."""
    deadline = time.monotonic() + timeout
    last = _state(page, box)
    while time.monotonic() < deadline:
        time.sleep(0.6)
        now = _state(page, box)
        if now[2] > last[2] + 0.3 and np.abs(now[0] - last[0]).max() < 1e-3:
            return now
        last = now
    raise AssertionError(f"the tip did not settle within {timeout} s: last state {last}")


def test_scripted_drag_moves_the_tip(lab_browser: LabBrowser):
    lab_browser.open_and_run(NOTEBOOK, timeout=600.0, live_only=True)  # a fresh run: the book's gains
    page = lab_browser.page
    passed = False
    try:
        box = page.locator(".scara-drag")
        assert box.count() == 1, "notebook 07 must show one drag figure"
        box.scroll_into_view_if_needed()
        rest, hand, _ = _state(page, box)
        assert hand is None
        figure = box.locator(".scara-live-figure canvas").last
        bb = figure.bounding_box()
        x0, y0 = bb["x"] + 0.45 * bb["width"], bb["y"] + 0.55 * bb["height"]
        page.mouse.move(x0, y0)
        page.mouse.down()
        page.mouse.move(x0 + 0.1 * bb["width"], y0 - 0.1 * bb["height"], steps=12)  # within the top view
        held = _wait_settled(page, box)  # the mouse button is still down
        tip, hand, _ = held
        assert hand is not None, "pressing on the figure must grab the tip"
        drag = TipDrag()
        expected = (drag.spring * hand + 1000.0 * drag.rest[:2]) / (drag.spring + 1000.0)
        assert np.linalg.norm(tip - rest) > 0.05, f"the tip did not follow the hand: {rest} -> {tip}"
        assert np.abs(tip - expected).max() < 0.005, f"held at {hand}, the tip sits at {tip}, not {expected}"
        page.mouse.up()
        back, hand, _ = _wait_settled(page, box)
        assert hand is None
        assert np.abs(back - drag.rest[:2]).max() < 0.005, f"released, the tip stays at {back}"
        assert not lab_browser.external_requests()
        passed = True
    finally:
        if not passed:  # the repaint test of test_lab.py then runs the notebook afresh
            page.mouse.up()
            lab_browser.shutdown_kernel()


def test_drag_leaves_no_ghost(lab_browser: LabBrowser, tmp_path):
    """After a drag, its release and a slider move, the canvas shows what a full draw of the figure shows.

    While the tip is dragged the page is kept busy for 300 ms at a time (:func:`lab.block_page`), as JupyterLab
    is while it lays out or paints: the images the kernel sends meanwhile arrive together, and the browser paints
    only the last (ipympl's front end replaces an image still decoding). On an idle page that happens only now
    and then; the ghosts it left were seen in 4 of 4 runs of a reader's JupyterLab.
    """
    lab_browser.run_once(NOTEBOOK, timeout=600.0, live_only=True)  # the run of the test above, when it passed
    page = lab_browser.page
    try:
        box = page.locator(".scara-drag")
        box.scroll_into_view_if_needed()
        bb = box.locator(".scara-live-figure canvas").last.bounding_box()
        page.mouse.move(bb["x"] + 0.45 * bb["width"], bb["y"] + 0.55 * bb["height"])
        page.mouse.down()
        # the arm sweeps back and forth within the top view (the left 0.11-0.6 of the figure)
        for fx, fy in [(0.55, 0.45), (0.3, 0.3), (0.58, 0.6), (0.4, 0.4)]:
            page.mouse.move(bb["x"] + fx * bb["width"], bb["y"] + fy * bb["height"], steps=8)
            block_page(lab_browser, 300.0)
            time.sleep(0.3)
        page.mouse.up()
        _wait_settled(page, box)
        lab_browser.live_widgets()  # marks the live figures (data-lab-live)
        index = int(box.locator(".scara-live").get_attribute("data-lab-live"))
        moved = lab_browser.move(index, 1, -0.3)  # K_D down: the gains' text line is repainted
        assert moved["changes"] and not moved["timed_out"], moved
        figure = ".scara-drag .scara-live-figure"
        shown = wait_canvas_quiet(lab_browser, figure)
        drawn = kernel_full_draw(lab_browser, DRAG_CANVAS)
        ghosts, where = ghost_pixels(shown, drawn, GHOST_LEVEL)
        if ghosts > GHOST_AREA:
            save_pixels(shown, tmp_path / "canvas.png")
            save_pixels(drawn, tmp_path / "full_draw.png")
        assert ghosts <= GHOST_AREA, f"{ghosts} pixels differ from a full draw in {where} (x0, y0, x1, y1); {tmp_path}"
        after = wait_canvas_quiet(lab_browser, figure)  # the full draw, sent whole, is what the canvas shows
        assert ghost_pixels(after, drawn, GHOST_LEVEL)[0] == 0
    except BaseException:
        page.mouse.up()
        lab_browser.shutdown_kernel()
        raise
