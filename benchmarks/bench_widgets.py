"""Python-side latency of every live widget of the notebooks, without a browser or a kernel.

Run ``MPLBACKEND=Agg python benchmarks/bench_widgets.py`` (about a minute). For each live widget it
moves one control several times from Python and prints, median and largest:

* *move*: from setting the control's ``value`` to the repaint returning (compute, the in-place update
  of the artists, the message, and for a blit the redrawn artists and the difference image ipympl
  sends), with no event loop, so every move runs at once;
* *render*: for a move that could not blit (an axes changed its limits), what the browser's request for
  the new image then costs in the kernel: ``canvas.draw()`` and the PNG difference image;
* *blitted*: how many of the moves repainted by blitting (:class:`scara.viz.blitting.Blitter`).

The browser-measured latency (slider release to repainted figure in JupyterLab) is measured by
``benchmarks/bench_live.py``. Nothing is asserted: the machine may be noisy.
"""

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from scara import experiments  # noqa: E402
from scara.viz import clik as vc  # noqa: E402
from scara.viz import pose_ellipsoids as vp  # noqa: E402
from scara.viz import redundancy as vr  # noqa: E402
from scara.viz import replanning as vrp  # noqa: E402


def measure(box, moves):
    live = box.live
    refresh = live.refresh
    stamps, blitted = [], []

    def timed_refresh():
        blitted.append(refresh())
        stamps.append(time.perf_counter())
        return blitted[-1]

    live.refresh = timed_refresh
    # the first image, as the browser's request makes it: saves the frame the blits restore
    live.canvas.draw()
    move, render = [], []
    for name, value in moves:
        t0 = time.perf_counter()
        live.controls[name].value = value
        move.append(1e3 * (stamps[-1] - t0))
        if not blitted[-1]:  # a full image: what the browser's request then costs in the kernel
            t0 = time.perf_counter()
            live.canvas.draw()
            live.canvas.get_diff_image()
            render.append(1e3 * (time.perf_counter() - t0))
    full = f"render {statistics.median(render):6.1f} ms (max {max(render):6.1f})" if render else "render  none"
    return (f"move {statistics.median(move):6.1f} ms (max {max(move):6.1f}), {full}, "
            f"blitted {sum(blitted)} of {len(blitted)}")


def main():
    experiments.warm_up()
    second = vc.clik_live()
    second.controls["method"].value = "second_order"
    cases = [
        ("clik_live, transpose K", vc.clik_live(), [("K", v) for v in (50.0, 80.0, 120.0, 200.0, 300.0)]),
        ("clik_live, second-order ζ", second, [("zeta", v) for v in (0.3, 0.5, 0.7, 1.2, 1.5)]),
        ("redundancy_live, k_c/θ4", vr.redundancy_live(),
         [("k_c", 2.0), ("theta4_pref", 0.3), ("k_c", 0.5), ("theta4_pref", -0.4), ("k_c", 3.0)]),
        ("pose_live, θ2", vp.pose_live(), [("theta2", v) for v in (0.5, 1.0, 1.5, 2.0, 2.5)]),
        ("replan_live, accel", vrp.replan_live(), [("accel", v) for v in (0.2, 0.3, 0.35, 0.4, 0.15)]),
    ]
    print("Live widgets, Python side (median and largest of 5 moves)")
    for name, box, moves in cases:
        print(f"  {name:28s} {measure(box, moves)}")


if __name__ == "__main__":
    main()
