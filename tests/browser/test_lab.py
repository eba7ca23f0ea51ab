"""The notebooks in a real JupyterLab: their MyST renders as on the book's pages (folded hints and solutions,
admonition boxes, figure links and citations as references, typeset math, no raw markup), and their live
widgets repaint: run each notebook, move a slider of every live widget, and see the figure change without
ever going blank; no request leaves 127.0.0.1. Not timed (the latencies are measured by
``benchmarks/bench_live.py``).

A JupyterLab server (``tests/browser/lab.py``) and a headless Chromium page serve the notebooks (the session
fixture ``lab_browser`` of ``conftest.py``, shared with the other JupyterLab tests of the process: one per
pytest-xdist worker). ``test_markdown_renders_as_myst`` reads the book build's executed copy of a notebook
(``_build/jupyter_execute``, when ``make book`` has written one with the same cells: its markdown outputs,
the errata, are there without running anything again), opened beside the notebook under test; without a
build it runs the notebook. ``test_live_widgets_repaint`` runs the notebook once for all its tests (the cells
that only render the static page's videos and static sliders left out: ``lab.media_cells``; the book build
runs those and the site's tests check them) and moves the sliders; a notebook without a live widget is not
run. ``conftest.py`` keeps the tests of one notebook together, in that order, on one worker; each
notebook's kernel is shut down before the next one opens. Notebook 08, which ``test_lab_force.py`` has just
run and left open, is checked on that run, not run again.
Needs ``/usr/bin/chromium``; the built book only for the executed copies.
``SCARA_LAB_ROOT`` points the server at another checkout (its notebooks, its ``scara`` on ``PYTHONPATH``).

The MyST renderer is ``jupyterlab-myst`` (pinned in ``requirements.txt``). It renders each markdown cell, and
resolves references among the markdown cells only: a figure, the output of a code cell, is referred to by a
link ``[Fig. 6.2](#fig-x)`` (``book/figure_links.py``), which it shows as a link; a ``{cite}`` role shows its
key as a citation it could not look up (no bibliography in Lab); a link to another notebook opens it in Lab.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import pytest
from lab import ROOT, LabBrowser, notebook_paths

pytestmark = pytest.mark.browser

LAB_ROOT = Path(os.environ.get("SCARA_LAB_ROOT", ROOT)).resolve()
NOTEBOOKS = notebook_paths(LAB_ROOT)
EXECUTED = LAB_ROOT / "_build" / "jupyter_execute" / "notebooks"
"""Where the book build writes the executed notebooks (``make book``)."""
DRAG = 0.25
"""Length of the drag, as a fraction of the slider's track."""

LIVE_CALL = re.compile(r"\b\w+_live\(")
"""A call that shows a live widget (as ``tests/test_notebook_conventions.py`` finds them)."""
DROPDOWN = re.compile(r"^[ \t]*:{3,}\{dropdown\}[ \t]*(.*)$", re.M)
ADMONITION = re.compile(r"^[ \t]*:{3,}\{(admonition|note|tip|warning|important|seealso)\}", re.M)
FIG_LINK = re.compile(r"\[(Fig\. [\d.]+)\]\(#([\w-]+)\)")
CITE = re.compile(r"\{cite(?::\w+)?\}`([^`]+)`")
RAW_MYST = re.compile(r"\{(?:numref|dropdown|cite|ref|doc|eq|admonition|note|figure)\}|^[ \t]*:::|`{3}\{", re.M)

# What the markdown cells show once rendered: for every markdown cell (in order) its rendered MyST element
# (``.myst``, null while the cell shows its source), and over them all: the <details> with their summary and
# whether they are open, the admonition boxes, the links, the citations, KaTeX's errors, and the text.
_JS_MYST = """(w) => {
  const cells = [...w.node.querySelectorAll('.jp-MarkdownCell')];
  const rendered = cells.map(c => c.querySelector('.jp-InputArea .myst'));
  const all = sel => rendered.flatMap(m => (m ? [...m.querySelectorAll(sel)] : []));
  const text = el => {
    const copy = el.cloneNode(true);
    copy.querySelectorAll('.katex').forEach(k => k.remove());  // its MathML holds the TeX source
    return copy.textContent;
  };
  return {
    cells: cells.length,
    unrendered: rendered.map((m, i) => (m ? -1 : i)).filter(i => i >= 0),
    details: all('details').map(d => {
      const body = d.querySelector('summary ~ *');  // rendered only while the <details> is open
      return {title: d.querySelector('summary').textContent.trim(), open: d.open,
              shown: body ? body.checkVisibility() : false};
    }),
    admonitions: all('aside.myst-admonition').length,
    links: all('a').map(a => ({href: a.getAttribute('href') || '', text: a.textContent.trim()})),
    citations: all('[title="Citation Not Found"], cite, .cite').map(c => c.textContent.trim()),
    unresolved: all('[title="Cross Reference Not Found"]').map(e => e.textContent.trim()),
    code: all('code').map(c => c.textContent),
    katexErrors: all('.katex-error').map(e => e.textContent).concat(
      [...w.node.querySelectorAll('.jp-OutputArea .katex-error')].map(e => e.textContent)),
    text: rendered.map(m => (m ? text(m) : '')),
    // Markdown a cell displays (the errata tables with their dropdowns): rendered by the same renderer
    outputs: [...w.node.querySelectorAll('.jp-OutputArea-output[data-mime-type="text/markdown"]')]
      .map(o => ({text: text(o), open: o.querySelectorAll('details[open]').length})),
  };
}"""


def _markdown(path: str) -> list[str]:
    cells = json.loads((LAB_ROOT / path).read_text(encoding="utf-8"))["cells"]
    return ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]


def _shows_live_widgets(path: str) -> bool:
    cells = json.loads((LAB_ROOT / path).read_text(encoding="utf-8"))["cells"]
    return any(LIVE_CALL.search("".join(c["source"])) for c in cells if c["cell_type"] == "code")


def executed_copy(path: str) -> str | None:
    """The book build's executed copy of notebook ``path`` (relative to the Lab root), if there is one with
    the same cells' sources as the notebook (so the markdown checked is the notebook's), else None."""
    copy = EXECUTED / Path(path).relative_to("notebooks")
    try:
        theirs = json.loads(copy.read_text(encoding="utf-8"))["cells"]
    except (OSError, ValueError):
        return None
    ours = json.loads((LAB_ROOT / path).read_text(encoding="utf-8"))["cells"]
    same = [(c["cell_type"], "".join(c["source"])) for c in ours] == \
        [(c["cell_type"], "".join(c["source"])) for c in theirs]
    return copy.relative_to(LAB_ROOT).as_posix() if same else None


@pytest.mark.parametrize("path", NOTEBOOKS)
def test_markdown_renders_as_myst(lab_browser: LabBrowser, path: str):
    """Every hint and solution a folded <details>, every admonition a box, every figure link a link reading
    "Fig. N.M" and every citation a citation element (no role as code or as text), markdown outputs (the
    errata) rendered with their dropdowns folded, math typeset without error, and no request off the
    machine."""
    source = _markdown(path)
    expected = [title.strip() for text in source for title in DROPDOWN.findall(text)]
    if not expected:
        pytest.skip(f"{path} has no exercises (no dropdown)")
    executed = executed_copy(path)
    if executed is not None:  # the book build's run: its markdown outputs, nothing run again
        r = lab_browser.view(executed, _JS_MYST)
    else:
        lab_browser.run_once(path)  # runs it for its markdown outputs; the repaint test that follows uses the run
        r = lab_browser.page.evaluate(f"() => ({_JS_MYST})(window.__labNotebook)")
    assert r["cells"] == len(source), f"{r['cells']} markdown cells shown, {len(source)} in the notebook"
    assert not r["unrendered"], f"markdown cells {r['unrendered']} show their source, not MyST"
    failures = []
    titles = [d["title"] for d in r["details"]]
    if titles != expected:
        failures.append(f"dropdowns {titles}, expected {expected} (hints and solutions as <details>)")
    shown = [d["title"] for d in r["details"] if d["open"] or d["shown"]]
    if shown:
        failures.append(f"dropdowns shown open: {shown}")
    admonitions = sum(len(ADMONITION.findall(text)) for text in source)
    if r["admonitions"] != admonitions:
        failures.append(f"{r['admonitions']} admonition boxes, {admonitions} admonitions in the source")
    links = {(link["href"], link["text"]) for link in r["links"]}
    missing = [f"[{text}](#{label})" for md in source for text, label in FIG_LINK.findall(md)
               if (f"#{label}", text) not in links]
    if missing:
        failures.append(f"figure links not shown as links: {missing}")
    cited = [key for md in source for key in CITE.findall(md)]
    if sorted(r["citations"]) != sorted(cited):
        failures.append(f"citation elements {r['citations']}, citations {cited} in the source")
    if r["unresolved"]:
        failures.append(f"unresolved cross-references: {r['unresolved']}")
    as_code = [c for c in r["code"] if RAW_MYST.search(c) or c in cited]
    if as_code:
        failures.append(f"roles or directives shown as code: {as_code[:5]}")
    raw = sorted({m for text in r["text"] for m in RAW_MYST.findall(text)})
    if raw:
        failures.append(f"raw MyST markup in the rendered text: {raw}")
    raw_out = sorted({m for o in r["outputs"] for m in RAW_MYST.findall(o["text"])})
    if raw_out:
        failures.append(f"raw MyST markup in markdown outputs: {raw_out}")
    if any(o["open"] for o in r["outputs"]):
        failures.append("dropdowns of markdown outputs (errata) shown open")
    if r["katexErrors"]:
        failures.append(f"math that KaTeX could not typeset: {r['katexErrors'][:5]}")
    external = lab_browser.external_requests()
    if external:
        failures.append("requests to hosts other than 127.0.0.1: " + ", ".join(external))
    assert not failures, f"{path}:\n" + "\n".join(failures)


@pytest.mark.parametrize("path", NOTEBOOKS)
def test_live_widgets_repaint(lab_browser: LabBrowser, path: str):
    if not _shows_live_widgets(path):
        pytest.skip(f"{path} has no live widget")
    lab_browser.run_once(path, live_only=True)  # the cells its widgets need; raises on a cell error or timeout
    try:
        widgets = lab_browser.live_widgets()
        assert widgets, f"{path} calls a *_live function, but no live widget is shown"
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
        assert len(lab_browser.requests) > 50, "the request recorder saw almost nothing"
        external = lab_browser.external_requests()
        assert not external, "requests to hosts other than 127.0.0.1:\n" + "\n".join(external)
        assert not failures, f"{path}:\n" + "\n".join(failures)
    finally:
        lab_browser.shutdown_kernel()
