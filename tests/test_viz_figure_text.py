"""Figure text is legible at the width the figure is shown: no text under about 9 px on the page.

The book's content column is 688 px wide; a figure of ``w`` inches at ``dpi`` is drawn ``w * dpi`` px
wide and shown at ``min(w * dpi, 688)`` px, so a font of ``s`` points appears at
``s * dpi / 72 * min(1, 688 / (w * dpi))`` px. Each figure function listed in ``FIGURES`` is called
with its defaults and every visible text of the figure (titles, labels, tick labels, annotations) is
measured that way.
"""

import matplotlib

matplotlib.use("Agg")

from dataclasses import replace

import matplotlib.pyplot as plt
import pytest
from matplotlib.text import Text

from scara import Scara, clik, experiments
from scara.trajectory import PathPoint, PathSegment, report_points, report_segments, report_trajectory
from scara.viz import clik as vc
from scara.viz import curves, manipulability, pose_ellipsoids, replanning, schematic, style, timing, trajectory
from scara.viz import redundancy as vr
from scara.viz import timeseries as vts

COLUMN_PX = 688
MIN_TEXT_PX = 9.0


def _runs():
    """Short runs (1 s) of the CLIK and redundancy chapters, computed once."""
    if not _RUNS:
        _RUNS["inverse"] = experiments.clik("inverse", duration=1.0)
        _RUNS["transpose"] = experiments.clik("transpose", duration=1.0)
        _RUNS["under"] = experiments.clik("second_order", K_P=2500.0, K_D=20.0, duration=0.7)
        _RUNS["plain"] = experiments.redundancy(duration=1.0)
        _RUNS["wrist"] = experiments.redundancy(k_c=1.0, theta4_pref=0.5, duration=1.0)
        _RUNS["line"] = experiments.line_past_axis(1e-3, "dls", duration=1.0)
    return _RUNS


_RUNS = {}


def _SYSTEMS():
    return [clik.error_system("inverse", K=100.0), clik.error_system("second_order", K_P=2500.0, K_D=20.0),
            clik.error_system("inverse", K=1900.0, dt=1e-3)]

def _poses():
    robot, traj = Scara(), report_trajectory()
    return robot, traj, manipulability.report_poses(robot, traj)


def _slider_frame(make_slider, value_index):
    """The figure a precomputed slider draws for one of its values, at the resolution it is saved with."""
    from scara.viz import widgets

    captured = {}

    def capture(values, draw, dpi=None, **kwargs):
        captured.update(values=list(values), draw=draw, dpi=dpi)

    original = widgets.static_slider
    widgets.static_slider = capture
    try:
        make_slider()
    finally:
        widgets.static_slider = original
    fig = captured["draw"](captured["values"][value_index])
    assert fig.dpi == (captured["dpi"] or 96), "a slider frame is drawn at the dpi it is saved with"
    return fig


def _appendix_b():
    segments = report_segments()
    segments[7] = replace(segments[7], plane=None)
    return curves.plot_circle_substitution(report_points(), segments)


FIGURES = {
    "robot_schematic": lambda: schematic.robot_schematic(Scara()),
    # chapter 4, closed-loop inverse kinematics (the sizes the notebook and its static sliders use)
    "plot_path": lambda: vts.plot_path(_runs()["transpose"], labels=["transpose, K = 500 1/s"]),
    "plot_path_error_panel": lambda: vts.plot_path(_runs()["transpose"], labels=["transpose"], error_panel=True),
    "plot_errors": lambda: vts.plot_errors([_runs()["inverse"], _runs()["transpose"]]),
    "plot_errors_floor": lambda: vts.plot_errors([_runs()["inverse"], _runs()["transpose"]], kind="orientation",
                                                 floor=1e-12),
    "plot_errors_per_axis": lambda: vts.plot_errors([_runs()["inverse"], _runs()["transpose"]], per_axis=True,
                                                    log=False, tlim=(0, 0.5)),
    "plot_errors_slider_size": lambda: vts.plot_errors(_runs()["transpose"], figsize=style.figsize(0.4)),
    "plot_poles": lambda: vts.plot_poles(_SYSTEMS(), ["inverse K = 100", "2nd order", "inverse K dt = 1.9"]),
    "plot_model_responses": lambda: vc.plot_model_responses(_SYSTEMS()[:2], ["first order", "second order"]),
    "plot_error_prediction": lambda: vc.plot_error_prediction(_runs()["under"], figsize=style.figsize(0.4)),
    "plot_second_order_errors": lambda: vc.plot_second_order_errors(_runs()["under"]),
    "plot_joint_speed": lambda: vc.plot_joint_speed([_runs()["line"]], title="line passing the base axis"),
    "clik_figure": lambda: vc.clik_figure(_runs()["inverse"]),
    # chapter 5, redundancy
    "plot_singular_value_ratio": lambda: vr.plot_singular_value_ratio([_runs()["plain"], _runs()["wrist"]]),
    "plot_joints": lambda: vts.plot_joints([_runs()["plain"], _runs()["wrist"]]),
    "redundancy_figure": lambda: vr.redundancy_figure(_runs()["plain"], _runs()["wrist"], 0.5,
                                                      figsize=style.figsize(0.55)),
    # chapters 2 and 3, manipulability and trajectory planning
    "ellipsoids_3d": lambda: (lambda r, t, q: manipulability.plot_ellipsoids_3d(
        r, q, traj=t, times=manipulability.REPORT_TIMES))(*_poses()),
    "ellipsoids_top": lambda: (lambda r, t, q: manipulability.plot_ellipsoids_top(
        r, q, traj=t, times=manipulability.REPORT_TIMES))(*_poses()),
    "reciprocity": lambda: (lambda r, t, q: manipulability.plot_reciprocity(r, q[3]))(*_poses()),
    "limiting_cases": lambda: manipulability.plot_limiting_cases(Scara(), theta1=0.3),
    "pose_static_slider": lambda: _slider_frame(lambda: pose_ellipsoids.pose_static_slider(Scara()), 4),
    "path_3d": lambda: trajectory.plot_path_3d(report_trajectory()),
    "path_top": lambda: trajectory.plot_path_top(report_trajectory(), Scara(), figsize=(5.5, 6)),
    "speed_profiles": lambda: timing.plot_speed_profiles(report_trajectory()),
    "kinematics": lambda: timing.plot_kinematics(report_trajectory()),
    "advance_static_slider": lambda: _slider_frame(lambda: replanning.advance_static_slider(values=(0.0, 70.0)), 1),
    "circle_substitution": lambda: curves.plot_circle_substitution(
        [PathPoint(0, (0.5, 0.0, 0.3)), PathPoint(2, (0.6, 0.3, 0.3)), PathPoint(4, (0.3, 0.5, 0.45)),
         PathPoint(6, (0.0, 0.6, 0.4))], [0, PathSegment(1 / 0.2), 0]),
    "circle_substitution_report": _appendix_b,
}
"""Figure functions checked here, by name; each returns a matplotlib figure (a precomputed slider's
frame at the resolution the slider saves it with)."""


def shown_font_px(fig, fontsize_pt):
    width_px = fig.get_figwidth() * fig.dpi
    return fontsize_pt * fig.dpi / 72.0 * min(1.0, COLUMN_PX / width_px)


def small_texts(fig):
    """(number of visible texts, sorted list of (text, px) of those under MIN_TEXT_PX)."""
    fig.canvas.draw()
    texts = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    small = {
        (t.get_text(), round(shown_font_px(fig, t.get_fontsize()), 1))
        for t in texts
        if shown_font_px(fig, t.get_fontsize()) < MIN_TEXT_PX
    }
    return len(texts), sorted(small)


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_no_text_under_9_px_at_the_shown_width(name):
    fig = FIGURES[name]()
    try:
        n_texts, small = small_texts(fig)
        assert n_texts > 0, f"{name} draws no text"
        assert not small, f"{name}: texts under {MIN_TEXT_PX} px at the shown width: {small}"
    finally:
        plt.close(fig)


def test_schematic_size_is_the_documented_one():
    fig = schematic.robot_schematic(Scara())
    try:
        assert tuple(fig.get_size_inches()) == pytest.approx(schematic.FIGSIZE)
        assert fig.dpi == schematic.DPI
        # at the documented size, the smallest font the module promises is legible
        assert shown_font_px(fig, schematic.MIN_FONT_PT) >= MIN_TEXT_PX
    finally:
        plt.close(fig)


def test_the_measure_catches_small_text():
    """The check can fail: a 7 pt label on a 10 in figure at 100 dpi is 6.7 px at 688 px."""
    fig, ax = plt.subplots(figsize=(10, 3), dpi=100)
    try:
        ax.set_xlabel("time, s", fontsize=12)
        ax.set_title("tiny", fontsize=7)
        ax.tick_params(labelsize=12)
        assert small_texts(fig)[1] == [("tiny", 6.7)]
    finally:
        plt.close(fig)
