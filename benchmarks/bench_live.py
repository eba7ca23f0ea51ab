"""Live tuning in JupyterLab: slider release to repainted figure, for every live widget of every notebook.

Starts JupyterLab on 127.0.0.1 (``tests/browser/lab.py``), opens each notebook in headless Chromium, runs
all its cells, finds its live widgets in the page (``.scara-live``, or the older ``VBox`` of sliders over an
``Output`` area), and drags each enabled slider ``--moves`` times (alternating directions, a fifth of the
track each time, waiting for the figure to settle after each release). Prints the median and maximum
latency per widget and slider and their ratio to the 300 ms goal. Nothing is asserted.

    python benchmarks/bench_live.py                       # the notebooks of this repository
    python benchmarks/bench_live.py --root OTHER_CHECKOUT # another checkout (its scara on PYTHONPATH)
"""

from __future__ import annotations

import argparse
import os
import platform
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


def _commit(root: Path) -> str:
    try:
        out = subprocess.run(
            ["git", "-C", str(root), "log", "-1", "--format=%h %s"], capture_output=True, text=True, check=False
        )
        return out.stdout.strip() or "?"
    except OSError:
        return "?"


def bench_notebook(browser: lab.LabBrowser, path: str, moves: int) -> list[dict]:
    """One row per (widget, slider): the latencies of ``moves`` drags."""
    run_s = browser.open_and_run(path)
    rows = []
    widgets = browser.live_widgets()
    browser.wait_for_figures()
    print(f"{path}: ran all cells in {run_s:.1f} s, {len(widgets)} live widget(s)", flush=True)
    for w in widgets:
        for j, s in enumerate(w["sliders"]):
            if s["disabled"]:
                continue
            direction = -1.0 if browser.handle_position(w["index"], j) > 0.5 else 1.0
            results = []
            for _ in range(moves):
                results.append(browser.move(w["index"], j, direction * STEP))
                direction = -direction
            lat = [r["latency_ms"] for r in results if r["latency_ms"] is not None]
            rows.append({
                "notebook": Path(path).stem, "cell": w["cell"], "kind": w["kind"], "slider": s["label"],
                "n": len(lat), "missed": sum(r["latency_ms"] is None or r["timed_out"] for r in results),
                "median": statistics.median(lat) if lat else float("nan"), "max": max(lat, default=float("nan")),
                "first": statistics.median(r["first_ms"] for r in results if r["first_ms"] is not None)
                if lat else float("nan"),
                "blank": sum(r["blank_frames"] > 0 for r in results),
                "changes": max((r["changes"] for r in results), default=0),
            })
    browser.shutdown_kernel()
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=ROOT, help="checkout whose notebooks and scara are used")
    parser.add_argument("--moves", type=int, default=9, help="drags per slider (7-11)")
    parser.add_argument("notebooks", nargs="*", help="notebook paths relative to --root (default: all)")
    args = parser.parse_args(argv)
    root = args.root.resolve()
    paths = args.notebooks or lab.notebook_paths(root)
    t0 = time.monotonic()
    load0 = os.getloadavg()[0]
    rows = []
    with lab.LabServer(root_dir=root) as server, lab.LabBrowser(server) as browser:
        for path in paths:
            rows += bench_notebook(browser, path, args.moves)
        external = browser.external_requests()

    print()
    print(f"Live tuning in JupyterLab, slider release -> repainted figure, {args.moves} drags per slider")
    print(f"checkout {root} at {_commit(root)}")
    print(f"Python {platform.python_version()}, os.cpu_count() = {os.cpu_count()}, headless {lab.CHROMIUM}")
    print()
    header = (f"{'notebook':<24} {'cell':>4} {'kind':<8} {'slider':<26} {'n':>2} {'median ms':>9} {'max ms':>8}"
              f" {'median/300':>10} {'1st ms':>7} {'blank':>5}")
    print(header)
    print("-" * len(header))
    for r in rows:
        print(
            f"{r['notebook']:<24} {r['cell']:>4} {r['kind']:<8} {r['slider'][:26]:<26} {r['n']:>2} {r['median']:>9.0f}"
            f" {r['max']:>8.0f} {r['median'] / GOAL_MS:>10.2f} {r['first']:>7.0f} {r['blank']:>5}"
        )
    print()
    print("median/max: release to the frame that showed the figure of the released value (the last change")
    print("before the kernel was idle and the figure still for 0.5 s); 1st: release to the first change;")
    print("blank: moves during which some frame showed no figure; kind: contract (.scara-live, ipympl")
    print("canvas) or legacy (Output area with a PNG).")
    met = [r for r in rows if r["median"] < GOAL_MS]
    print(f"goal median < {GOAL_MS:.0f} ms: {len(met)} of {len(rows)} sliders")
    missed = sum(r["missed"] for r in rows)
    if missed:
        print(f"moves without a settled repaint within the timeout: {missed}")
    print(f"requests not to 127.0.0.1 (aborted): {external or 'none'}")
    load1 = os.getloadavg()[0]
    print(f"total {time.monotonic() - t0:.0f} s; 1-min load average {load0:.1f} at the start, {load1:.1f} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
