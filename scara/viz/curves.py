"""Figures of :mod:`scara.planning.curves`: how a circle without a plane vector is laid (report Appendix B)."""

import math

import numpy as np

from ..errors import ScaraValueError
from . import style

style.apply()

__all__ = ["plot_circle_substitution"]


def plot_circle_substitution(points, segments, segment=None, n=400, figsize=style.figsize(0.55), title=None):
    """How a circle without a plane vector is placed (report Appendix B, Fig. 20).

    The planner fits a cubic spline through all the points (parameterised by time), takes its
    point at the middle of the circle's time interval, and lays the circle of the given radius in
    the plane through the circle's two ends and that midpoint, bulging towards it. The left panel
    shows this in 3D (the spline through all points dashed, the planned path, the midpoint, the
    plane's normal at the centre, the replacing circle dotted in full); the right panel looks at
    the circle's plane face-on (coordinates along ``e1`` and ``e2``), where the radius is drawn.

    Parameters
    ----------
    points, segments : lists
        A table for :func:`scara.planning.plan() <scara.trajectory.plan>`.
    segment : int, optional
        Index of the circular segment to show; default the first circle without a plane vector.
    n : int
        Samples per curve.
    figsize : (float, float)
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the 3D view and the circle's plane face-on.

    Raises
    ------
    scara.errors.ScaraValueError
        If the table has no circle without a plane vector, or ``segment`` is not a circle.
    """
    import matplotlib.pyplot as plt

    g = _substitution(points, segments, segment, n)
    c = g["circle"]
    fig = plt.figure(figsize=figsize, layout="constrained")
    fig.get_layout_engine().set(wspace=0.12)
    grid = fig.add_gridspec(1, 2, width_ratios=(1.1, 1.0))
    ax = fig.add_subplot(grid[0], projection="3d")
    _draw_space(ax, g)
    ax2 = fig.add_subplot(grid[1])
    _draw_plane(ax2, g)
    handles = [h for a in (ax, ax2) for h in a.get_legend_handles_labels()[0]]
    fig.legend(handles=handles, loc="outside lower center", ncols=4, fontsize=style.SMALL_FONT)
    tilt = math.degrees(math.acos(min(1.0, abs(c.normal[2]))))
    fig.suptitle(title or f"segment {g['segment'] + 1}: radius {c.radius:g} m, plane tilted {tilt:.1f}° from "
                 "horizontal", fontsize=style.FONT)
    return fig


def _substitution(points, segments, segment, n):
    """What the figure draws: the planned trip, the circle, the spline through all points and its midpoint."""
    from ..planning import plan
    from ..planning.curves import spline_through

    traj = plan(points, segments)
    if segment is None:
        free = [j for j, s in enumerate(traj.segments) if s["kind"] == "circle" and s["plane"] is None]
        if not free:
            raise ScaraValueError("the table has no circular segment without a plane vector")
        segment = free[0]
    c = traj.curves[segment]
    if c.kind != "circle":
        raise ScaraValueError(f"segments[{segment}] is a {c.kind}, not a circle")
    times = traj.times
    spline, _ = spline_through(traj.positions, parameter=times)
    ang = np.linspace(0, 2 * np.pi, n)
    return {
        "segment": segment, "circle": c, "points": traj.positions,
        "spline": spline(np.linspace(times[0], times[-1], n)),
        "mid": spline(0.5 * (times[segment] + times[segment + 1])),
        "path": traj.sample(np.linspace(traj.start, traj.duration, n)).p,
        "full": c.centre + c.radius * (np.cos(ang)[:, None] * c.e1 + np.sin(ang)[:, None] * c.e2),
        "arc": c.evaluate(np.linspace(0, c.length, n))[0],
    }


def _draw_space(ax, g):
    """The left panel: spline, path, circle, midpoint, centre and normal in 3D, the points numbered."""
    from matplotlib.ticker import MaxNLocator

    c, sp, full = g["circle"], g["spline"], g["full"]
    ax.plot(*sp.T, color="0.45", ls="--", lw=1.2, label="spline through all points")
    ax.plot(*g["path"].T, color=style.PATH_COLOR, lw=1.0, alpha=0.6, label="planned path")
    ax.plot(*full.T, color=style.CENTRE_COLOR, ls=":", lw=1.0)
    ax.plot(*g["arc"].T, color=style.CENTRE_COLOR, lw=2.5, label="circle replacing the spline")
    ax.plot(*g["mid"], ls="none", marker="*", color=style.OKABE_ITO["vermillion"], ms=11, label="spline midpoint")
    ax.plot(*c.centre, ls="none", marker="x", color=style.CENTRE_COLOR, ms=7, label="centre")
    tip = c.centre + 0.6 * c.radius * c.normal
    ax.plot(*np.array([c.centre, tip]).T, color=style.OKABE_ITO["reddish_purple"], lw=2, label="plane normal")
    P = g["points"]
    ax.plot(*P.T, ls="none", marker="o", mfc="w", mec="k", ms=5)
    shared = {}
    for i, pt in enumerate(P):  # coincident points share one label ("2, 6")
        shared.setdefault(tuple(np.round(pt, 6)), []).append(str(i))
    for key, names in shared.items():
        ax.text(*key, " " + ", ".join(names), fontsize=style.SMALL_FONT)
    span = np.ptp(np.vstack([sp, full]), axis=0)
    ax.set_box_aspect(np.maximum(span, 0.25 * span.max()))
    ax.set_xlabel("x [m]", fontsize=style.SMALL_FONT)
    ax.set_ylabel("y [m]", fontsize=style.SMALL_FONT)
    ax.set_zlabel("z [m]", fontsize=style.SMALL_FONT, labelpad=6)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(3))
    ax.tick_params(labelsize=style.TICK_FONT)


def _draw_plane(ax2, g):
    """The right panel: the circle's plane face-on (along ``e1``, ``e2`` from the centre), the radius drawn."""
    c, P, segment = g["circle"], g["points"], g["segment"]

    def plane(xyz):
        r = np.asarray(xyz) - c.centre
        return r @ c.e1, r @ c.e2

    ax2.plot(*plane(g["spline"]), color="0.45", ls="--", lw=1.2)
    ax2.plot(*plane(g["full"]), color=style.CENTRE_COLOR, ls=":", lw=1.0)
    ax2.plot(*plane(g["arc"]), color=style.CENTRE_COLOR, lw=2.5)
    ax2.plot(*plane(np.array([c.p0, c.p1])), color="0.3", lw=0.8, label="chord")
    ax2.plot(*plane(g["mid"]), ls="none", marker="*", color=style.OKABE_ITO["vermillion"], ms=12)
    ax2.plot(0, 0, ls="none", marker="x", color=style.CENTRE_COLOR, ms=8)
    ax2.plot([0, np.cos(c.angle / 2) * c.radius], [0, np.sin(c.angle / 2) * c.radius], color=style.CENTRE_COLOR, lw=1)
    ax2.annotate(f"ρ = {c.radius:g} m", (0.3 * np.cos(c.angle / 2) * c.radius, 0.3 * np.sin(c.angle / 2) * c.radius),
                 xytext=(-6, 0), textcoords="offset points", fontsize=style.SMALL_FONT, color=style.CENTRE_COLOR,
                 ha="right")
    for i in (segment, segment + 1):
        ax2.plot(*plane(P[i]), ls="none", marker="o", mfc="w", mec="k", ms=6)
        ax2.annotate(f"{i}", plane(P[i]), xytext=(4, 4), textcoords="offset points", fontsize=style.SMALL_FONT)
    ax2.set_aspect("equal")
    ax2.set_xlim(-1.6 * c.radius, 1.6 * c.radius)
    ax2.set_ylim(-1.3 * c.radius, 1.3 * c.radius)
    ax2.set_xlabel("along e1 [m]", fontsize=style.SMALL_FONT)
    ax2.set_ylabel("along e2 [m]", fontsize=style.SMALL_FONT)
    ax2.tick_params(labelsize=style.TICK_FONT)
    ax2.set_title("projected on the circle's plane", fontsize=style.FONT)
    ax2.grid(alpha=0.3)
