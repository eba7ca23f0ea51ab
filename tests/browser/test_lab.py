"""The live widgets in a real JupyterLab: run each notebook, move a slider of every live widget, and see
the figure change without ever going blank; no request leaves 127.0.0.1. Not timed (the latencies are
measured by ``benchmarks/bench_live.py``).

One JupyterLab server (``tests/browser/lab.py``) and one headless Chromium serve every notebook (the
session fixture ``lab_browser`` of ``conftest.py``, shared with the other JupyterLab tests); each
notebook's kernel is shut down before the next one opens. Notebook 07, which ``test_lab_force.py`` has just
run and left open, is checked on that run, not run again.
Needs ``/usr/bin/chromium``; not the built book.
``SCARA_LAB_ROOT`` points the server at another checkout (its notebooks, its ``scara`` on ``PYTHONPATH``).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from lab import ROOT, LabBrowser, notebook_paths

pytestmark = pytest.mark.browser

LAB_ROOT = Path(os.environ.get("SCARA_LAB_ROOT", ROOT)).resolve()
NOTEBOOKS = notebook_paths(LAB_ROOT)
DRAG = 0.25
"""Length of the drag, as a fraction of the slider's track."""

_seen: dict[str, int] = {}


@pytest.mark.parametrize("path", NOTEBOOKS)
def test_live_widgets_repaint(lab_browser: LabBrowser, path: str):
    lab_browser.run_once(path)  # raises on a cell error or when the cells do not finish
    try:
        widgets = lab_browser.live_widgets()
        _seen[path] = len(widgets)
        if not widgets:
            pytest.skip(f"{path} has no live widget")
        legacy = [w["cell"] for w in widgets if w["kind"] != "contract"]
        assert not legacy, f"{path}: live widgets in cells {legacy} are not `scara-live` containers"
        lab_browser.wait_for_figures()  # raises when a live figure stays empty
        failures = []
        for w in widgets:
            enabled = [j for j, s in enumerate(w["sliders"]) if not s["disabled"]]
            if not enabled:
                failures.append(f"cell {w['cell']}: no enabled slider")
                continue
            j = enabled[0]
            direction = -1.0 if lab_browser.handle_position(w["index"], j) > 0.5 else 1.0
            r = lab_browser.move(w["index"], j, direction * DRAG)
            where = f"cell {w['cell']}, slider {w['sliders'][j]['label']!r}"
            if r["timed_out"] or not r["changes"]:
                failures.append(f"{where}: the figure did not change after the release ({r})")
            if r["blank_frames"]:
                failures.append(f"{where}: {r['blank_frames']} of {r['frames']} frames showed no figure")
            if r["message"] and "Traceback" in r["message"]:
                failures.append(f"{where}: a traceback in the message element: {r['message'][:200]}")
        assert not failures, f"{path}:\n" + "\n".join(failures)
    finally:
        lab_browser.shutdown_kernel()


def test_no_request_leaves_localhost(lab_browser: LabBrowser):
    """Runs after the notebooks: the page loaded JupyterLab and the notebooks, all from 127.0.0.1."""
    assert _seen, "no notebook was opened before this test"
    assert any(_seen.values()), f"no notebook shows a live widget: {_seen}"
    assert len(lab_browser.requests) > 50, "the request recorder saw almost nothing"
    external = lab_browser.external_requests()
    assert not external, "requests to hosts other than 127.0.0.1:\n" + "\n".join(external)
