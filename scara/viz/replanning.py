"""The report's trip replanned under sliders: the timing fractions and via advances, as a figure, a live widget
and a precomputed slider of the corners.

The path and speed are drawn by :func:`scara.viz.trajectory.plot_path_top` and
:func:`scara.viz.timing.speed_axis`; the planning is :func:`scara.trajectory.report_trajectory`.
"""

import numpy as np

from ..errors import ScaraValueError
from ..planning.summary import fastest_segment_speed, largest_via_miss
from ..validate import real_scalar
from . import style
from .timing import speed_axis
from .trajectory import KIND_STYLE, plot_path_top, point_label, sample_times

style.apply()

__all__ = ["VIA_POINTS", "LIVE_SAMPLES", "FRACTION_STEP", "couple_fractions", "replan_figure", "replan_live",
           "advance_static_slider"]

VIA_POINTS = (3, 4, 6, 8)
"""Indices of the via points of the report's table."""

LIVE_SAMPLES = 400
"""Samples of the path and the speed in the live replanning figure (the static figures use 1500)."""

FRACTION_STEP = 0.05
"""Step of the live figure's acceleration and deceleration sliders (also their smallest value)."""

_SPEED_SLACK = 0.35
"""Largest unused fraction of the speed axis above the curve before the live view shrinks it."""

_SPEED_ROOM = 1.25
"""Top of the speed axis over the largest speed when it is set: room for the next moves."""


def _replan_view(traj, n=1500):
    """What the replanning figure shows of ``traj``: path (top view), speed, title."""
    t = sample_times(traj, n)
    s = traj.sample(t)
    worst, top = largest_via_miss(traj), fastest_segment_speed(traj)
    title = f"largest via miss {1e3 * worst:.1f} mm, fastest segment {top:.3f} m/s"
    return {"traj": traj, "t": t, "p": s.p, "speed": np.linalg.norm(s.v, axis=-1), "title": title}


def _draw_replan(fig, view):
    """Both panels, once; returns the artists :func:`_update_replan` changes."""
    a1, a2 = fig.subplots(1, 2, width_ratios=[1, 1.6])
    traj = view["traj"]
    plot_path_top(traj, ax=a1, labels=False, n=len(view["t"]))
    a1.legend().remove()
    speed_axis(a2, traj, n=len(view["t"]))
    arts = {"axes": (a1, a2), "path": a1.get_lines()[0], "speed": a2.get_lines()[0],
            "title": a2.set_title(view["title"], fontsize=style.SMALL_FONT)}
    a2.set_ylim(0.0, _SPEED_ROOM * float(view["speed"].max()))
    _update_replan(arts, view)
    return arts


def _update_replan(arts, view):
    """The new path, speed and title in place; the top view's window grows only if the path leaves it."""
    a1, a2 = arts["axes"]
    p = view["p"]
    arts["path"].set_data(p[:, 0], p[:, 1])
    arts["speed"].set_data(view["t"], view["speed"])
    arts["title"].set_text(view["title"])
    # the speed axis keeps its scale while the curve fits it well (a redraw of the frame costs a full draw)
    top, peak = a2.get_ylim()[1], float(view["speed"].max())
    if peak > top or peak < (1 - _SPEED_SLACK) * top:
        a2.set_ylim(0.0, _SPEED_ROOM * peak)
    (x0, x1), (y0, y1) = a1.get_xlim(), a1.get_ylim()
    lo, hi = p[:, :2].min(axis=0), p[:, :2].max(axis=0)
    if lo[0] < x0 or hi[0] > x1 or lo[1] < y0 or hi[1] > y1:
        margin = 0.08 * (hi - lo).max()
        a1.set_xlim(min(lo[0], 0, x0) - margin, max(hi[0], x1) + margin)
        a1.set_ylim(min(lo[1], y0) - margin, max(hi[1], y1) + margin)


def replan_figure(accel=0.25, decel=0.25, advances=None):
    """Top view and speed ``|v(t)|`` of the report's trip replanned with other timing (one figure).

    Parameters
    ----------
    accel, decel : float
        Acceleration and deceleration fractions of every segment.
    advances : dict {int: float}, optional
        Via advances in percent by point index.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    scara.trajectory.PlanningError
        For invalid values (the message names the field).
    """
    import matplotlib.pyplot as plt

    from ..trajectory import report_trajectory

    fig = plt.figure(figsize=style.figsize(0.42), layout="constrained")
    _draw_replan(fig, _replan_view(report_trajectory(accel, decel, advances)))
    return fig


def _fraction_limit(other, step=FRACTION_STEP):
    """Largest fraction on the slider grid of ``step`` that leaves ``other + fraction <= 1``."""
    return round(step * np.floor((1.0 - other) / step + 1e-9), 10)


def couple_fractions(accel, decel, step=FRACTION_STEP):
    """Tie the ranges of two fraction sliders so that ``accel.value + decel.value <= 1`` always holds.

    Each slider's maximum becomes ``1 - `` the other's value (on the grid of ``step``), now and on every
    change of the other, so no pair the planner refuses (:class:`scara.planning.timing.Trapezoid`: the
    fractions sum to at most 1) can be selected.

    Parameters
    ----------
    accel, decel : ipywidgets.FloatSlider
        The acceleration and deceleration fraction sliders; their values must already sum to at most 1,
        and their minimum is at least ``step``.
    step : float
        The sliders' step (> 0).

    Returns
    -------
    None

    Raises
    ------
    scara.errors.ScaraValueError
        If ``step`` is not a number in (0, 0.5], or the sliders' values sum to more than 1.
    """
    step = real_scalar(step, "step", positive=True, high=0.5)
    if accel.value + decel.value > 1 + 1e-9:
        raise ScaraValueError(
            f"accel.value + decel.value must not exceed 1, got {accel.value!r} + {decel.value!r}"
        )

    def tie(source, target):
        def changed(change):
            target.max = _fraction_limit(change["new"], step)

        source.observe(changed, names="value")
        target.max = _fraction_limit(source.value, step)

    tie(accel, decel)
    tie(decel, accel)


def replan_live():
    """Live replanning of the report's trip (needs a running kernel).

    Sliders for the acceleration and deceleration fractions (applied to every segment) and for
    the advances of the via points 3, 4, 6 and 8; every change replans and updates the top view
    and the speed in place. Invalid combinations (e.g. ``accel + decel > 1``, or an advance that makes a
    segment start before the previous one) show the planner's message and keep the last figure.
    The live view samples the path and the speed at :data:`LIVE_SAMPLES` times (the book's figures
    at 1500).

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.live_figure`.
    """
    import ipywidgets as widgets

    from ..trajectory import report_points, report_trajectory
    from .widgets import live_figure

    kw = style.slider_layout()
    fractions = dict(min=FRACTION_STEP, max=1.0 - FRACTION_STEP, step=FRACTION_STEP)
    controls = {
        "accel": widgets.FloatSlider(0.25, description="accel fraction", **fractions, **kw),
        "decel": widgets.FloatSlider(0.25, description="decel fraction", **fractions, **kw),
    }
    couple_fractions(controls["accel"], controls["decel"])
    for i in VIA_POINTS:
        adv = report_points()[i].advance
        controls[f"adv{i}"] = widgets.FloatSlider(adv, min=0.0, max=95.0, step=5.0, description=f"advance {i} [%]",
                                                  **kw)

    def compute(accel, decel, **adv):
        traj = report_trajectory(accel, decel, {int(k[3:]): v for k, v in adv.items()})
        return _replan_view(traj, LIVE_SAMPLES)

    return live_figure(compute, _draw_replan, _update_replan, controls, figsize=style.figsize(0.42))


def _corner_window(traj, i, half):
    """The coordinate pair (of x, y, z) that shows the corner at via point ``i`` best, and its window."""
    lo, hi = traj.laws[i - 1].start, traj.laws[i].end
    p = traj.sample(np.linspace(lo, hi, 400)).p
    centre = traj.points[i]["position"]
    near = p[np.linalg.norm(p - centre, axis=1) < half]
    spread = np.ptp(near, axis=0)
    drop = int(np.argmin(spread))
    dims = [d for d in range(3) if d != drop]
    return dims, centre


def advance_static_slider(values=tuple(np.linspace(0.0, 70.0, 8)), half=0.05, dpi=style.DPI):
    """A precomputed slider over the via advance, applied to all four via points; works on a static page.

    For each value the report's trip is replanned and one figure drawn: a close-up of each via
    point's corner (2 x 2 panels), in the coordinate plane that shows it best, with the path as
    planned (blue), the path without advance (grey) and the closest approach
    ``traj.via[i]["distance"]`` in the panel's title; the legend sits below the panels.

    Parameters
    ----------
    values : sequence of float
        Advances in percent (at least 2).
    half : float
        Half-width of each close-up window, m.
    dpi : int
        Resolution of the images.

    Returns
    -------
    ipywidgets.VBox
        ``children == (slider, stack)`` from :func:`scara.viz.widgets.static_slider`.
    """
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    from ..trajectory import report_trajectory
    from .widgets import static_slider

    sharp = report_trajectory(advances={i: 0.0 for i in VIA_POINTS})
    windows = {i: _corner_window(sharp, i, half) for i in VIA_POINTS}
    t_sharp = np.linspace(sharp.start, sharp.duration, 4000)
    p_sharp = sharp.sample(t_sharp).p

    def draw(value):
        traj = report_trajectory(advances={i: float(value) for i in VIA_POINTS})
        p = traj.sample(t_sharp).p
        fig, axes = plt.subplots(2, 2, figsize=style.figsize(0.82), layout="constrained", dpi=dpi)
        for ax, i in zip(axes.flat, VIA_POINTS):
            dims, centre = windows[i]
            ax.plot(p_sharp[:, dims[0]], p_sharp[:, dims[1]], color="0.6", lw=1.0, label="no advance")
            ax.plot(p[:, dims[0]], p[:, dims[1]], color=style.PATH_COLOR, lw=2.0, label="planned")
            ax.plot(centre[dims[0]], centre[dims[1]], ls="none", label="via point", **KIND_STYLE["via"])
            info = traj.via[i]
            near = traj.sample(info["time"]).p
            ax.plot([centre[dims[0]], near[dims[0]]], [centre[dims[1]], near[dims[1]]], color=style.ADVANCE_COLOR,
                    lw=1.2, label="closest approach")
            ax.set_xlim(centre[dims[0]] - half, centre[dims[0]] + half)
            ax.set_ylim(centre[dims[1]] - half, centre[dims[1]] + half)
            ax.set_aspect("equal")
            ax.set_xlabel(f"{'xyz'[dims[0]]} [m]")
            ax.set_ylabel(f"{'xyz'[dims[1]]} [m]")
            ax.xaxis.set_major_locator(MaxNLocator(4))
            ax.yaxis.set_major_locator(MaxNLocator(4))
            ax.grid(alpha=0.3)
            ax.set_title(f"point {point_label(traj, i)}: closest {1e3 * info['distance']:.1f} mm", fontsize=style.FONT)
        # the legend outside the panels, below them: it covers no data
        fig.legend(*axes.flat[0].get_legend_handles_labels(), loc="outside lower center", ncols=4,
                   fontsize=style.SMALL_FONT, frameon=False)
        fig.suptitle(f"advance {value:g} % at points 3, 4, 6, 8", fontsize=style.FONT)
        return fig

    return static_slider(values, draw, description="advance [%]", fmt="{:.0f}", dpi=dpi)
