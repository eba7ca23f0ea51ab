"""Live tuning in JupyterLab: input event to repainted figure, for every control of every live widget.

Starts JupyterLab on 127.0.0.1 (``tests/browser/lab.py``), opens each notebook in headless Chromium, runs
all its cells, finds its live widgets in the page (``.scara-live``, or the older ``VBox`` of sliders over an
``Output`` area) and drives every control of each, waiting for the figure to settle after each input:

* a slider: ``--moves`` drags of its handle (alternating directions, a fifth of the track each time);
* a dropdown: option after option, round the list from the value shown, until at least ``--moves`` changes
  are made and the default option is back (each option change is made);
* a checkbox: clicks, an even number of at least ``--moves`` (each toggle, both ways);
* toggle buttons: a click on the next button, round the list as for a dropdown;
* a play button: ``--moves`` clicks on its play button (none of the book's widgets has one today).

A control disabled by default (a slider that applies to another method) is enabled the way a reader
would: by the state of the widget's dropdown, toggle buttons or checkbox in which it was seen enabled
while those were driven; it is measured there, and the widget is set back to its default. The table says
which state enabled it.

The latency is that of ``tests/browser/lab.py``: from the input event (a slider's or a button's
``pointerup``, a dropdown's ``input`` event) to the frame that showed the last change of the figure,
once the kernel is idle and the figure still for 0.5 s. Per control: the median and maximum latency and
the 1-minute load average of the machine before and after its moves. Prints the table; ``--markdown``
writes it as markdown. Nothing is asserted.

    python benchmarks/bench_live.py                       # every notebook with a live widget, every control
    python benchmarks/bench_live.py --moves 7 --markdown /tmp/live.md notebooks/03_inverse_kinematics.ipynb
    python benchmarks/bench_live.py --root OTHER_CHECKOUT # another checkout (its scara on PYTHONPATH)
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "browser"))

import lab  # noqa: E402 - after the sys.path entry above

GOAL_MS = 300.0
STEP = 0.2
"""Length of each drag, as a fraction of the slider's track."""
KINDS = ("slider", "dropdown", "toggle", "checkbox", "play")
"""The kinds of control driven, in the order they are measured within a widget."""
LIVE_TAG = "skip-execution"
"""The tag of the notebooks' live cells (tests/test_notebook_conventions.py)."""


# ---------------------------------------------------------------------------------------------------------
# Pure parts (tests/test_bench_live.py)


def has_live_cell(notebook: dict) -> bool:
    """True if the notebook (its JSON) has a code cell tagged as live (``skip-execution``)."""
    return any(
        c.get("cell_type") == "code" and LIVE_TAG in c.get("metadata", {}).get("tags", [])
        for c in notebook.get("cells", [])
    )


def live_notebook_paths(root: Path) -> list[str]:
    """The notebooks under ``notebooks/`` of ``root`` that hold a live cell, relative to ``root``, sorted."""
    return [p for p in lab.notebook_paths(root) if has_live_cell(json.loads((root / p).read_text(encoding="utf-8")))]


_CALL = re.compile(r"([A-Za-z_]\w*)\s*\(")


def widget_name(source: str, cell: int) -> str:
    """The name of the function a live cell calls to show its widget (``vc.clik_live()`` -> ``clik_live``).

    The first call on the cell's last line of code; ``cell N`` when that line calls nothing.
    """
    lines = [ln.split("#", 1)[0].strip() for ln in source.splitlines()]
    lines = [ln for ln in lines if ln]
    match = _CALL.search(lines[-1]) if lines else None
    return match.group(1) if match else f"cell {cell}"


def change_plan(options: list, current, moves: int) -> list:
    """The values to select, one per change, for a control with discrete ``options`` showing ``current``.

    Round the list from ``current``: every option change is made, at least ``moves`` changes, and the
    last one brings back ``current`` (whole rounds).
    """
    options = list(options)
    if len(options) < 2:
        raise ValueError(f"options must hold at least two values, got {options!r}")
    if current not in options:
        raise ValueError(f"current must be one of the options {options!r}, got {current!r}")
    if isinstance(moves, bool) or not isinstance(moves, int) or moves < 1:
        raise ValueError(f"moves must be a positive integer, got {moves!r}")
    start = options.index(current)
    rounds = math.ceil(moves / len(options))
    return [options[(start + k) % len(options)] for k in range(1, rounds * len(options) + 1)]


def summarize(results: list[dict]) -> dict:
    """Statistics of one control's moves (each a dict of ``lab.LabBrowser.move``'s keys).

    Returns ``moves``, ``n`` (moves with a repaint), ``missed`` (no repaint, or not settled within the
    timeout), ``median``, ``max`` and ``first`` (median release to the first change), ms (NaN without a
    repaint), and ``blank`` (moves during which some frame showed no figure).
    """
    lat = [r["latency_ms"] for r in results if r["latency_ms"] is not None]
    first = [r["first_ms"] for r in results if r["first_ms"] is not None]
    nan = float("nan")
    return {
        "moves": len(results), "n": len(lat),
        "missed": sum(r["latency_ms"] is None or bool(r["timed_out"]) for r in results),
        "median": statistics.median(lat) if lat else nan, "max": max(lat) if lat else nan,
        "first": statistics.median(first) if first else nan,
        "blank": sum(r["blank_frames"] > 0 for r in results),
    }


COLUMNS = (  # key, heading, width, format
    ("notebook", "notebook", 26, "s"), ("widget", "widget", 15, "s"), ("control", "control", 22, "s"),
    ("kind", "kind", 8, "s"), ("moves", "moves", 5, "d"), ("median", "median ms", 9, ".0f"),
    ("max", "max ms", 7, ".0f"), ("load0", "load before", 11, ".2f"), ("load1", "load after", 10, ".2f"),
    ("note", "note", 0, "s"),
)


def _cell(row: dict, key: str, fmt: str) -> str:
    value = row.get(key, "")
    if fmt == "s":
        return str(value)
    if isinstance(value, float) and math.isnan(value):
        return "-"
    return format(value, fmt)


def row_note(row: dict) -> str:
    """What a row's numbers need said: how a control off by default was enabled, missed or blank moves."""
    parts = [row["enabled_by"]] if row.get("enabled_by") else []
    if row.get("missed"):
        parts.append(f"{row['missed']} of {row['moves']} without a settled repaint")
    if row.get("blank"):
        parts.append(f"{row['blank']} with a blank frame")
    return "; ".join(parts)


def format_table(rows: list[dict]) -> str:
    """The rows as a fixed-width text table (one line per control)."""
    rows = [{**r, "note": row_note(r)} for r in rows]
    lines = [" ".join(f"{h:<{w}}" if f == "s" else f"{h:>{w}}" for _, h, w, f in COLUMNS).rstrip()]
    lines.append("-" * len(lines[0]))
    for r in rows:
        lines.append(" ".join(
            f"{_cell(r, k, f)[:w] if w else _cell(r, k, f):<{w}}" if f == "s" else f"{_cell(r, k, f):>{w}}"
            for k, _, w, f in COLUMNS
        ).rstrip())
    return "\n".join(lines)


def markdown_table(rows: list[dict]) -> str:
    """The rows as a markdown (pipe) table, numbers right-aligned."""
    rows = [{**r, "note": row_note(r)} for r in rows]
    lines = ["| " + " | ".join(h for _, h, _, _ in COLUMNS) + " |",
             "|" + "|".join("---" if f == "s" else "---:" for _, _, _, f in COLUMNS) + "|"]
    for r in rows:
        cells = [_cell(r, k, f).replace("|", "\\|") for k, _, _, f in COLUMNS]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def over_goal(rows: list[dict], goal_ms: float = GOAL_MS) -> list[dict]:
    """The rows whose median is at or above ``goal_ms`` (or that never repainted), slowest first."""
    slow = [r for r in rows if not r["median"] < goal_ms]
    return sorted(slow, key=lambda r: -r["median"] if not math.isnan(r["median"]) else -math.inf)


# ---------------------------------------------------------------------------------------------------------
# The page

# The controls of live widget `index` (marked by lab's discovery), in page order: kind, label, the index
# among the controls of its kind (as the locators below count them), disabled, options and value.
_JS_CONTROLS = """(index) => {
  const box = window.__labNotebook.node.querySelector(`[data-lab-live="${index}"]`);
  const text = el => (el ? el.textContent.replace(/\u200b/g, '').trim() : '');  // ipywidgets' empty label: U+200B
  const label = el => text(el.querySelector('.widget-label')) || text(el.querySelector('.widget-label-basic'));
  const out = [];
  [...box.querySelectorAll('.widget-slider')].forEach((el, i) => out.push({kind: 'slider', i, label: label(el),
      disabled: !!el.querySelector('.noUi-target[disabled]')}));
  [...box.querySelectorAll('.widget-dropdown')].forEach((el, i) => { const s = el.querySelector('select');
      out.push({kind: 'dropdown', i, label: label(el), disabled: s.disabled,
                options: [...s.options].map(o => o.value), value: s.value}); });
  [...box.querySelectorAll('.widget-toggle-buttons')].forEach((el, i) => {
      const b = [...el.querySelectorAll('button')];
      const on = b.find(x => x.classList.contains('mod-active'));
      out.push({kind: 'toggle', i, label: label(el), disabled: b.every(x => x.disabled),
                options: b.map(x => x.textContent.trim()), value: on ? on.textContent.trim() : null}); });
  [...box.querySelectorAll('.widget-checkbox')].forEach((el, i) => { const c = el.querySelector('input');
      out.push({kind: 'checkbox', i, label: label(el), disabled: c.disabled, options: [false, true],
                value: c.checked}); });
  [...box.querySelectorAll('.widget-play')].forEach((el, i) => out.push({kind: 'play', i, label: label(el),
      disabled: !!el.querySelector('button[disabled]')}));
  return out;
}"""

# A dropdown changes with no pointer: its `input` event stamps the move's start, as `pointerup` does.
_JS_INPUT_STAMP = """() => {
  if (window.__benchInput) return;
  window.__benchInput = true;
  window.addEventListener('input', () => {
    const m = window.__labMove;
    if (m && m.release === null) m.release = performance.now();
  }, true);
}"""

_SELECTORS = {"dropdown": ".widget-dropdown select", "toggle": ".widget-toggle-buttons",
              "checkbox": ".widget-checkbox input", "play": ".widget-play"}


def controls(browser: lab.LabBrowser, widget: int) -> list[dict]:
    """The controls of live widget ``widget`` (index of ``browser.live_widgets()``), in page order."""
    return browser.page.evaluate(_JS_CONTROLS, widget)


def _key(c: dict) -> tuple:
    return c["kind"], c["i"]


def act(browser: lab.LabBrowser, widget: int, control: dict, value, timeout_ms: float) -> dict:
    """Set a dropdown, toggle buttons or checkbox of live widget ``widget`` to ``value`` as a reader would
    (or press a play button) and wait until the figure has settled; the keys of ``LabBrowser.move``."""
    page = browser.page
    dialogs = page.locator(".jp-Dialog").all_inner_texts()
    if dialogs:
        raise RuntimeError(f"a dialog covers the page: {dialogs}")
    kind = control["kind"]
    el = page.locator(f'[data-lab-live="{widget}"] {_SELECTORS[kind]}').nth(control["i"])
    el.scroll_into_view_if_needed()
    page.evaluate(_JS_INPUT_STAMP)
    page.evaluate(lab._JS_ARM, [widget, lab.QUIET_MS, timeout_ms])  # the harness's frame sampler
    if kind == "dropdown":
        el.select_option(str(value))
    elif kind == "toggle":
        el.locator("button", has_text=re.compile(rf"^\s*{re.escape(str(value))}\s*$")).click()
    elif kind == "checkbox":
        if bool(el.is_checked()) == bool(value):
            raise RuntimeError(f"{control['label']}: already {value}")
        el.click()
    else:
        el.locator("button").first.click()
    page.wait_for_function("() => window.__labMove && window.__labMove.done", timeout=timeout_ms + 10_000,
                           polling=100)
    st = page.evaluate("() => window.__labMove")
    if st["release"] is None:
        raise RuntimeError(f"widget {widget} {kind} {control['label']!r}: the input event was not seen")

    def since(t):
        return None if t is None else t - st["release"]

    return {"latency_ms": since(st["last"]), "first_ms": since(st["first"]), "changes": st["changes"],
            "blank_frames": st["blankFrames"], "timed_out": st["timedOut"]}


def _enabled_now(browser, widget, seen, state):
    """Record ``state`` (a (control, value) pair) as enabling every control enabled now, if none yet."""
    for c in controls(browser, widget):
        if not c["disabled"]:
            seen.setdefault(_key(c), state)


def drive(browser, widget, control, moves, timeout_ms, seen=None) -> list[dict]:
    """All the moves of one control; records in ``seen`` the states of discrete controls it passes."""
    if control["kind"] == "slider":
        j = control["i"]
        direction = -1.0 if browser.handle_position(widget, j) > 0.5 else 1.0
        results = []
        for _ in range(moves):
            results.append(browser.move(widget, j, direction * STEP, timeout_ms=timeout_ms))
            direction = -direction
        return results
    if control["kind"] == "play":
        return [act(browser, widget, control, None, timeout_ms) for _ in range(moves)]
    results = []
    for value in change_plan(control["options"], control["value"], moves):
        results.append(act(browser, widget, control, value, timeout_ms))
        if seen is not None:
            _enabled_now(browser, widget, seen, (control, value))
    return results


def _measure(browser, base, widget_info, control, moves, timeout_ms, seen=None, enabled_by="") -> dict:
    load0 = os.getloadavg()[0]
    error = ""
    try:
        results = drive(browser, widget_info["index"], control, moves, timeout_ms, seen)
    except Exception as exc:  # one control that cannot be driven must not lose the others' numbers
        results, error = [], f"not driven: {type(exc).__name__}: {str(exc).splitlines()[0][:120]}"
    load1 = os.getloadavg()[0]
    row = {**base, "control": control["label"], "kind": control["kind"], "load0": load0, "load1": load1,
           "enabled_by": "; ".join(x for x in (enabled_by, error) if x), **summarize(results)}
    print(f"  {row['widget']} {row['control']} ({row['kind']}): median {row['median']:.0f} ms, max {row['max']:.0f}"
          f" ms, {row['moves']} moves, load {load0:.2f} -> {load1:.2f}" + (f"; {enabled_by}" if enabled_by else ""),
          flush=True)
    return row


def bench_widget(browser: lab.LabBrowser, notebook: str, w: dict, moves: int, timeout_ms: float) -> list[dict]:
    """One row per control of live widget ``w``: those enabled by default, then those enabled by another's
    state (set, measured, set back to the default)."""
    source = browser.page.evaluate(
        "(i) => { const m = window.__labNotebook.content.widgets[i].model;"
        " return m.sharedModel ? m.sharedModel.getSource() : m.value.text; }", w["cell"])
    base = {"notebook": notebook, "cell": w["cell"], "widget": widget_name(source, w["cell"]), "wkind": w["kind"]}
    default = controls(browser, w["index"])
    order = sorted(default, key=lambda c: KINDS.index(c["kind"]))
    seen = {}
    rows = [_measure(browser, base, w, c, moves, timeout_ms, seen) for c in order if not c["disabled"]]
    for c in order:
        if not c["disabled"]:
            continue
        state = seen.get(_key(c))
        if state is None:
            rows.append({**base, "control": c["label"], "kind": c["kind"], "load0": os.getloadavg()[0],
                         "load1": os.getloadavg()[0], "enabled_by": "disabled in every state tried",
                         **summarize([])})
            continue
        switch, value = state
        act(browser, w["index"], switch, value, timeout_ms)
        now = {_key(x): x for x in controls(browser, w["index"])}[_key(c)]
        how = f"off by default; enabled by {switch['label'] or switch['kind']} = {value}"
        rows.append(_measure(browser, base, w, now, moves, timeout_ms, enabled_by=how))
        act(browser, w["index"], switch, switch["value"], timeout_ms)
    return rows


def bench_notebook(browser: lab.LabBrowser, path: str, moves: int, timeout_ms: float, run_timeout: float = 600.0
                   ) -> list[dict]:
    """One row per control of every live widget of the notebook ``path`` (its cells given ``run_timeout`` s)."""
    run_s = browser.open_and_run(path, timeout=run_timeout)
    widgets = browser.live_widgets()
    browser.wait_for_figures()
    print(f"{path}: ran all cells in {run_s:.1f} s, {len(widgets)} live widget(s)", flush=True)
    rows = []
    for w in widgets:
        rows += bench_widget(browser, Path(path).stem, w, moves, timeout_ms)
    browser.shutdown_kernel()
    return rows


# ---------------------------------------------------------------------------------------------------------


def _commit(root: Path) -> str:
    try:
        out = subprocess.run(
            ["git", "-C", str(root), "log", "-1", "--format=%h %s"], capture_output=True, text=True, check=False
        )
        return out.stdout.strip() or "?"
    except OSError:
        return "?"


def report(rows: list[dict], meta: dict) -> str:
    """The text printed after the run: the table, what its columns mean, the goal and the machine."""
    met = [r for r in rows if r["median"] < GOAL_MS]
    slow = over_goal(rows)
    lines = [
        f"Live controls in JupyterLab, input event -> repainted figure, {meta['moves']} moves per control",
        f"checkout {meta['root']} at {meta['commit']}; {meta['date']}; notebook windowing {meta['windowing']}",
        f"Python {platform.python_version()}, os.cpu_count() = {os.cpu_count()}, headless {lab.CHROMIUM}",
        "", format_table(rows), "",
        "median/max: input event (slider or button pointerup, dropdown input) to the frame that showed the",
        "figure of the new value (the last change before the kernel was idle and the figure still for 0.5 s);",
        "load: 1-minute load average before and after the control's moves.",
        f"goal median < {GOAL_MS:.0f} ms: {len(met)} of {len(rows)} controls",
    ]
    lines += [f"  over: {r['notebook']} {r['widget']} {r['control']} ({r['kind']}) {r['median']:.0f} ms"
              for r in slow]
    lines += [f"not measured: {p}: {why}" for p, why in (meta.get("failed") or {}).items()]
    lines.append(f"requests not to 127.0.0.1 (aborted): {meta['external'] or 'none'}")
    lines.append(f"total {meta['seconds']:.0f} s; 1-min load average {meta['load0']:.2f} at the start, "
                 f"{meta['load1']:.2f} at the end")
    return "\n".join(lines)


def markdown_report(rows: list[dict], meta: dict) -> str:
    """The markdown of a run for ``benchmarks/README.md``: heading, command, load, table, goal."""
    met = sum(r["median"] < GOAL_MS for r in rows)
    loads = [x for r in rows for x in (r["load0"], r["load1"])] or [meta["load0"]]
    return "\n".join([
        f"### Every control ({meta['date']}, 1-min load {meta['load0']:.2f} → {meta['load1']:.2f})", "",
        f"`{meta['command']}` at {meta['commit'].split()[0]}, headless Chromium, notebook windowing "
        f"{meta['windowing']}; {meta['moves']} moves per "
        f"control; 1-min load {min(loads):.2f}-{max(loads):.2f} over the controls' moves; {met} of {len(rows)} "
        f"controls under the {GOAL_MS:.0f} ms median; requests not to 127.0.0.1: {meta['external'] or 'none'}; "
        f"total {meta['seconds']:.0f} s." + _failures(meta), "",
        markdown_table(rows), "",
    ])


def _failures(meta: dict) -> str:
    failed = meta.get("failed") or {}
    done = " Run not finished: the notebooks measured so far." if meta.get("partial") else ""
    return done + "".join(f" Not measured: {p} ({why})." for p, why in failed.items())


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=ROOT, help="checkout whose notebooks and scara are used")
    parser.add_argument("--moves", type=int, default=7, help="moves per control (7-11; discrete controls: "
                        "whole rounds of their options, at least this many)")
    parser.add_argument("--timeout", type=float, default=20.0, help="seconds a move may take to settle")
    parser.add_argument("--run-timeout", type=float, default=600.0, help="seconds a notebook's cells may take")
    parser.add_argument("--markdown", type=Path, help="also write the table as markdown to this file (rewritten "
                        "after each notebook)")
    parser.add_argument("--windowing", default="default", choices=["default", *(m for m in lab.WINDOWING_MODES if m)],
                        help="JupyterLab's notebook windowing mode: 'default' keeps JupyterLab's own "
                             "(contentVisibility, what a reader gets); the browser tests use 'none'")
    parser.add_argument("notebooks", nargs="*", help="notebook paths relative to --root (default: every one "
                        "with a live cell)")
    args = parser.parse_args(argv)
    if args.moves < 1:
        parser.error(f"--moves must be at least 1, got {args.moves}")
    root = args.root.resolve()
    paths = args.notebooks or live_notebook_paths(root)
    t0 = time.monotonic()
    meta = {"moves": args.moves, "root": root, "commit": _commit(root), "load0": os.getloadavg()[0],
            "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"), "failed": {},
            "command": "python benchmarks/bench_live.py " + " ".join(argv if argv is not None else sys.argv[1:])}
    rows = []
    windowing = None if args.windowing == "default" else args.windowing
    meta["windowing"] = "JupyterLab's default (contentVisibility)" if windowing is None else f"'{windowing}'"
    with lab.LabServer(root_dir=root, windowing=windowing) as server, lab.LabBrowser(server) as browser:
        for k, path in enumerate(paths):
            try:
                rows += bench_notebook(browser, path, args.moves, 1000.0 * args.timeout, args.run_timeout)
            except Exception as exc:  # the other notebooks are still measured
                meta["failed"][path] = f"{type(exc).__name__}: {str(exc).splitlines()[0][:200]}"
                print(f"{path}: not measured: {meta['failed'][path]}", flush=True)
                browser.shutdown_kernel()
            rows.sort(key=lambda r: r["notebook"])  # stable: the page order within a notebook
            meta.update(external=browser.external_requests(), seconds=time.monotonic() - t0,
                        load1=os.getloadavg()[0], partial=k + 1 < len(paths))
            if args.markdown:
                args.markdown.write_text(markdown_report(rows, meta), encoding="utf-8")
    print()
    print(report(rows, meta))
    if args.markdown:
        print(f"markdown: {args.markdown}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
