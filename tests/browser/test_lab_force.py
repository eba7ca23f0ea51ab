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
from lab import ROOT, LabBrowser

from scara.experiments.interaction import TipDrag

pytestmark = pytest.mark.browser

LAB_ROOT = Path(os.environ.get("SCARA_LAB_ROOT", ROOT)).resolve()
NOTEBOOK = "notebooks/08_impedance_force_control.ipynb"
_NUMBER = r"(-?\d+\.\d+)"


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
    lab_browser.open_and_run(NOTEBOOK, timeout=600.0)  # a fresh run: the book's gains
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
        page.mouse.move(x0 + 0.15 * bb["width"], y0 - 0.1 * bb["height"], steps=12)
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
