"""Figures of :mod:`scara.manipulability`: ellipsoids on the robot in 3D and from above, reciprocity, animations.

One pose's ellipsoids under sliders (the chapter's widgets) are in :mod:`scara.viz.pose_ellipsoids`.

The numbers come from :func:`scara.manipulability.ellipsoid`; this module only draws them, with the
geometry, scales and legends of :mod:`scara.viz.ellipses`. Colours come from
:data:`scara.viz.style.ELLIPSOID_COLORS` (colour-blind safe, none the robot's).
"""

import numpy as np

from ..manipulability import KINDS, ellipsoid
from . import style
from .ellipses import (
    COLORS,
    any_unbounded,
    draw_3d_ellipsoids,
    draw_top_ellipses,
    ellipsoids_at,
    equal_3d,
    label_axes_3d,
    legend_handles,
    merged_scales,
    pose_bounds,
    update_top_ellipses,
    video_font,
)

style.apply()

__all__ = [
    "REPORT_TIMES", "report_poses", "plot_ellipsoids_3d", "plot_ellipsoids_top", "plot_limiting_cases",
    "plot_reciprocity", "animate_ellipsoids",
]

REPORT_TIMES = (0.0, 5.0, 8.0, 12.0, 19.0, 24.0, 30.0)
"""Times (s) of the seven poses of the book's Figures 2 and 3: points 0, 1, 2, 3, 5, 7, 9 of the report's path."""


_LABEL_BOX = dict(boxstyle="round,pad=0.2", fc="w", ec="0.6", lw=0.6, alpha=0.9)


def _checked_times(times, n):
    from ..errors import ScaraValueError

    times = [float(t) for t in times]
    if len(times) != n:
        raise ScaraValueError(f"times: {len(times)} values for {n} poses")
    return times


def _pose_label(traj, t):
    """``"3: 12 s"`` for a pose at the time of the trajectory's point 3 (its point numbers), else ``"12 s"``."""
    if traj is not None:
        hit = np.flatnonzero(np.isclose(traj.times, t, rtol=0.0, atol=1e-9))
        if hit.size:
            return f"{int(hit[0])}: {t:g} s"
    return f"{t:g} s"


def report_poses(robot, traj, times=REPORT_TIMES):
    """Joint positions at given times of a trajectory, from the closed-form inverse kinematics.

    Parameters
    ----------
    robot : scara.Scara
    traj : scara.trajectory.Trajectory
        E.g. :func:`scara.trajectory.report_trajectory`.
    times : sequence of float
        Times, s (default :data:`REPORT_TIMES`).

    Returns
    -------
    q : ndarray, shape (len(times), 4)
        Joint positions (rad, rad, m, rad).
    """
    return robot.ikine(traj.sample(np.asarray(times, dtype=float)).x)


def _at_poses(robot, poses, kinds, scales, task):
    """Poses as ``(n, 4)``, their ellipsoids for ``task`` and the drawing scales with the defaults filled in."""
    q = np.atleast_2d(np.asarray(poses, float))
    return q, ellipsoids_at(robot, q, kinds, task), merged_scales(scales)


def plot_ellipsoids_3d(robot, poses, kinds=KINDS, scales=None, clip=0.15, traj=None, arm_height=0.8,
                       floor=0.3, elev=50, azim=-100, figsize=style.figsize(0.8), ax=None, robot_alpha=0.45,
                       times=None):
    """The manipulability ellipsoids of the positional Jacobian drawn on the robot at several poses (3D).

    Parameters
    ----------
    robot : scara.Scara
    poses : array_like, shape (k, 4) or (4,)
        Joint positions (rad, rad, m, rad).
    kinds : sequence of {"velocity", "force", "dynamic"}
    scales : dict, optional
        Metres drawn per unit of semi-axis for each kind; missing kinds take :data:`~scara.viz.ellipses.SCALES`
        (velocity 0.15 m per m/s, force 0.03 m per N, dynamic 0.75 m per m/s², all per unit-norm
        joint vector).
    clip : float
        Drawn half-length of an unbounded force axis, m.
    traj : Trajectory, optional
        If given, its path is drawn faintly.
    arm_height, floor : float
        Height of the drawn arm and of the bottom of the view, m.
    elev, azim : float
        Camera angles, degrees.
    figsize : (float, float)
        Inches.
    ax : Axes3D, optional
        Draw there instead of a new figure.
    robot_alpha : float
        Opacity of the drawn robots.
    times : sequence of float, optional
        Time of each pose, s; each pose is then labelled ``"<t> s"`` above its end-effector, preceded by the
        number of the trajectory's point at that time, if one is (``"3: 12 s"``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from .robot import draw_robot

    q, ells, scales = _at_poses(robot, poses, kinds, scales, "xyz")
    own_figure = ax is None
    if own_figure:
        fig = plt.figure(figsize=figsize)
        ax = fig.add_subplot(projection="3d")
    fig = ax.figure
    if traj is not None:
        path = traj.sample(np.linspace(traj.start, traj.duration, 800)).p
        ax.plot(*path.T, color="0.5", lw=0.8, alpha=0.6)
    for k in range(len(q)):
        draw_robot(ax, robot, q[k], arm_height=arm_height, floor=floor, linewidth=2.0, alpha=robot_alpha,
                   frame_length=0.05)
        draw_3d_ellipsoids(ax, ells, k, scales, clip)
    if times is not None:
        ee = robot.fkine(q)[:, :3, 3]
        for p, t in zip(ee, _checked_times(times, len(q))):
            ax.text(p[0], p[1], p[2] + 0.13, _pose_label(traj, t), ha="center", va="bottom",
                    fontsize=style.SMALL_FONT, zorder=20, bbox=_LABEL_BOX)
    lo, hi = pose_bounds(robot, q, floor=floor, top=arm_height + 0.05)
    equal_3d(ax, lo, hi, zoom=1.12 if own_figure else 1.0)  # a 3-D axes alone leaves wide margins
    ax.view_init(elev=elev, azim=azim)
    handles = legend_handles(kinds, scales, any_unbounded(ells), clip)
    if own_figure:  # above the axes, clear of the ticks
        fig.legend(handles=handles, fontsize=style.SMALL_FONT, loc="upper center", ncols=len(handles), frameon=False)
    else:
        ax.legend(handles=handles, fontsize=style.SMALL_FONT, loc="upper left")
    return fig


def plot_ellipsoids_top(robot, poses, kinds=KINDS, scales=None, clip=0.15, traj=None, workspace=True,
                        figsize=(6.2, 6.2), ax=None, xlim=None, ylim=None, robot_alpha=0.4, times=None):
    """The same ellipsoids seen from above: the ellipses of the planar (``task="xy"``) Jacobian.

    The SCARA's planar Jacobian rows are those of the two-link planar arm, so these are that arm's
    ellipses. Line gids: ``"<kind>"`` (outline), ``"<kind>-axes"`` (principal axes),
    ``"<kind>-unbounded"`` (unbounded force axis).

    Parameters
    ----------
    robot : scara.Scara
    poses : array_like, shape (k, 4) or (4,)
        Joint positions (rad, rad, m, rad).
    kinds : sequence of {"velocity", "force", "dynamic"}
        Ellipsoids drawn.
    scales : dict, optional
        Metres drawn per unit of semi-axis for each kind (missing kinds: :data:`~scara.viz.ellipses.SCALES`).
    clip : float
        Drawn half-length of an unbounded force axis, m.
    traj : Trajectory, optional
        If given, its path is drawn faintly.
    workspace : bool
        Draw the reach circle(s).
    figsize : (float, float)
    ax : matplotlib.axes.Axes, optional
    xlim, ylim : (float, float), optional
        View limits, m (default: the poses with a margin).
    robot_alpha : float
        Opacity of the drawn robots.
    times : sequence of float, optional
        Time of each pose, s; each pose is then labelled ``"<t> s"`` beside its end-effector, on the
        side away from the base, preceded by the number of the trajectory's point at that time, if one is.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from .robot import draw_robot_top, workspace_circle

    q, ells, scales = _at_poses(robot, poses, kinds, scales, "xy")
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    fig = ax.figure
    if workspace:
        workspace_circle(ax, robot)
    if traj is not None:
        path = traj.sample(np.linspace(traj.start, traj.duration, 800)).p
        ax.plot(*path[:, :2].T, color="0.5", lw=0.8, alpha=0.6)
    for k in range(len(q)):
        draw_robot_top(ax, robot, q[k], linewidth=2.0, alpha=robot_alpha, frame_length=0.05)
        draw_top_ellipses(ax, ells, k, scales, clip)
    if times is not None:
        ee = robot.fkine(q)[:, :2, 3]
        for p, t in zip(ee, _checked_times(times, len(q))):
            out = p / max(np.linalg.norm(p), 1e-9)
            ax.annotate(_pose_label(traj, t), p, xytext=tuple(30 * out), textcoords="offset points", ha="center",
                        va="center", fontsize=style.SMALL_FONT, zorder=20, bbox=_LABEL_BOX)
    ax.set_aspect("equal")
    if xlim is None or ylim is None:
        lo, hi = pose_bounds(robot, q, pad=0.25)
        xlim = xlim or (lo[0], hi[0])
        ylim = ylim or (lo[1], hi[1])
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    handles = legend_handles(kinds, scales, any_unbounded(ells), clip)
    ax.legend(handles=handles, fontsize=style.SMALL_FONT, loc="upper left")
    return fig


def plot_limiting_cases(robot, theta1=0.3, d3=0.5, kinds=("velocity", "force"), scales=None, clip=0.25,
                        figsize=style.figsize(0.84, width=6.4)):
    """The arm stretched (``theta2 = 0``) and folded (``theta2 = pi``): 3D (top row) and top views.

    Parameters
    ----------
    robot : scara.Scara
    theta1, d3 : float
        Joint 1 angle (rad) and joint 3 position (m) of both poses.
    kinds : sequence of str
    scales : dict, optional
        Metres drawn per unit of semi-axis for each kind; missing kinds take :data:`~scara.viz.ellipses.SCALES` (the
        chapter's one scale per kind).
    clip : float
        Drawn half-length of the unbounded force axis, m.
    figsize : (float, float)

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    scales = merged_scales(scales)
    fig = plt.figure(figsize=figsize)
    for col, (theta2, name) in enumerate(((0.0, "stretched, θ2 = 0"), (np.pi, "folded, θ2 = π"))):
        q = np.array([theta1, theta2, d3, 0.0])
        ax = fig.add_subplot(2, 2, col + 1, projection="3d")
        plot_ellipsoids_3d(robot, q, kinds, scales, clip, ax=ax, elev=30, azim=-60, robot_alpha=1.0)
        handles = ax.get_legend().legend_handles
        ax.get_legend().remove()
        p = robot.fkine(q)[:3, 3]
        lo = np.array([min(p[0], 0) - 0.35, min(p[1], 0) - 0.35, 0.2])
        hi = np.array([max(p[0], 0.5) + 0.35, max(p[1], 0.2) + 0.35, 0.85])
        equal_3d(ax, lo, hi)
        ax.set_title(name, fontsize=style.FONT)
        ax2 = fig.add_subplot(2, 2, col + 3)
        plot_ellipsoids_top(robot, q, kinds, scales, clip, ax=ax2, workspace=False, robot_alpha=1.0,
                            xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]))
        ax2.get_legend().remove()
        ax2.set_title(name + " (top view)", fontsize=style.FONT)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=style.SMALL_FONT, frameon=False)
    return fig


def plot_reciprocity(robot, q, task="xyz", figsize=(6.5, 3.8)):
    """Semi-axes of the velocity and force ellipsoids per principal axis, and their product.

    Parameters
    ----------
    robot : scara.Scara
    q : array_like, shape (4,)
        One pose (rad, rad, m, rad).
    task : {"xy", "xyz"}
    figsize : (float, float)

    Returns
    -------
    matplotlib.figure.Figure
        Bars of ``sigma_i`` (velocity, m/s) and ``1/sigma_i`` (force, N) on a log scale, with
        their product (black diamonds, 1 on every axis) and each number written on its bar.
    """
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    v = ellipsoid(robot, q, "velocity", task)
    f = ellipsoid(robot, q, "force", task)
    sv, sf = v.semi_axes, f.semi_axes[::-1]  # force axes reordered to match the velocity axes
    prod = sv * sf
    m = len(sv)
    x = np.arange(m)
    fig, ax = plt.subplots(figsize=figsize)
    bv = ax.bar(x - 0.2, sv, 0.38, color=COLORS["velocity"], label="velocity σ_i [m/s]")
    bf = ax.bar(x + 0.2, sf, 0.38, color=COLORS["force"], label="force 1/σ_i [N]")
    ax.plot(x, prod, "kD", label="product")
    for bars, vals in ((bv, sv), (bf, sf)):
        for b, val in zip(bars, vals):
            ax.text(b.get_x() + b.get_width() / 2, val, f"{val:.4g}", ha="center", va="bottom",
                    fontsize=style.SMALL_FONT)
    ax.set_yscale("log")
    from matplotlib.ticker import FormatStrFormatter

    ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
    ax.yaxis.set_minor_formatter(FormatStrFormatter("%g"))
    ax.tick_params(axis="y", which="both", labelsize=style.TICK_FONT)
    ticks = [f"axis {i + 1}\n[{', '.join(f'{c:+.2f}' for c in v.axes[:, i])}]" for i in range(m)]
    ax.set_xticks(x, ticks, fontsize=style.SMALL_FONT)
    ax.yaxis.set_minor_formatter(NullFormatter())  # the minor ticks' labels would crowd the axis
    ax.set_ylabel("semi-axis (per unit-norm joint vector)")
    ax.set_ylim(min(sv.min(), sf.min()) / 2, max(sv.max(), sf.max()) * 3)
    qq = np.asarray(q, float)
    ax.set_title(f"θ1 = {qq[0]:.3f}, θ2 = {qq[1]:.3f} rad: velocity × force = 1 on each axis", fontsize=style.FONT)
    ax.legend(fontsize=style.SMALL_FONT, loc="upper left")
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------- animation
def animate_ellipsoids(robot, traj, view="3d", kinds=KINDS, scales=None, seconds=10.0, fps=15, frames=None,
                       clip=0.15, figsize=(5.2, 4.4), dpi=80, bitrate=400):
    """The ellipsoids transforming while the robot follows a trajectory: an inline HTML5 video.

    Joint positions come from ``robot.ikine(traj.sample(t).x)`` at ``frames`` evenly spaced times
    (the trip is played faster than real time).

    Parameters
    ----------
    robot : scara.Scara
    traj : Trajectory
    view : {"3d", "top"}
    kinds : sequence of {"velocity", "force", "dynamic"}
        Ellipsoids drawn.
    scales : dict, optional
        Metres drawn per unit of semi-axis for each kind (missing kinds: :data:`~scara.viz.ellipses.SCALES`).
    clip : float
        Drawn half-length of an unbounded force axis, m.
    seconds : float
        Length of the video, s.
    fps : int
        Frames per second.
    frames : int, optional
        Number of frames (default ``seconds * fps``; a few keep tests fast).
    figsize : (float, float)
        Inches; with ``dpi`` the pixel size.
    dpi : int
    bitrate : int
        kbit/s.

    Returns
    -------
    IPython.display.HTML
        A ``<video>`` tag with the H.264 data inline.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``view`` is not ``'3d'`` or ``'top'``.
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from ..errors import ScaraValueError
    from .animation import to_html

    if view not in ("3d", "top"):
        raise ScaraValueError(f"view must be '3d' or 'top', got {view!r}")
    scales = merged_scales(scales)
    frames = int(round(seconds * fps)) if frames is None else int(frames)
    t = np.linspace(traj.start, traj.duration, frames)
    q = robot.ikine(traj.sample(t).x)
    path = traj.sample(np.linspace(traj.start, traj.duration, 800)).p
    fig = plt.figure(figsize=figsize, dpi=dpi)
    font = video_font(dpi)
    title = fig.text(0.5, 0.965, "", ha="center", va="top", fontsize=font)
    scene = _video_scene_3d if view == "3d" else _video_scene_top
    draw_frame = scene(fig, robot, q, path, kinds, scales, clip, font)

    def frame(k):
        title.set_text(f"t = {t[k]:5.2f} s")
        return [title, *draw_frame(k)]

    anim = FuncAnimation(fig, frame, frames=frames, interval=1000 / fps, blit=False)
    return to_html(anim, fps=fps, bitrate=bitrate)


def _video_handles(kinds, scales):
    """Legend entries of an ellipsoid video: every kind at its scale, and the trip's path."""
    from matplotlib.lines import Line2D

    return [*legend_handles(kinds, scales), Line2D([], [], color="0.5", lw=0.8, label="path of the trip")]


def _video_scene_3d(fig, robot, q, path, kinds, scales, clip, font):
    """The 3D scene of :func:`animate_ellipsoids`; returns ``frame(k)``, the artists it changes."""
    from matplotlib.ticker import MaxNLocator

    from .robot import draw_robot, update_robot

    ells = ellipsoids_at(robot, q, kinds, "xyz")
    ax = fig.add_axes([0.0, 0.05, 1.0, 0.76], projection="3d")
    ax.plot(*path.T, color="0.5", lw=0.8, alpha=0.6)
    bot = draw_robot(ax, robot, q[0], arm_height=0.8, floor=0.3, linewidth=2.5, frame_length=0.05)
    lo, hi = pose_bounds(robot, q, pad=0.15, floor=0.3, top=0.85)
    equal_3d(ax, lo, hi, zoom=1.05)
    label_axes_3d(ax, fontsize=font, ticks=font, labelpad=4.0)
    ax.view_init(elev=28, azim=-120)
    ax.locator_params(nbins=4)  # fewer ticks: drawing the axes dominates the time per frame
    ax.zaxis.set_major_locator(MaxNLocator(2))
    fig.legend(handles=_video_handles(kinds, scales), fontsize=font, loc="upper center", ncols=2, frameon=False,
               bbox_to_anchor=(0.5, 0.93))
    state = {"arts": draw_3d_ellipsoids(ax, ells, 0, scales, clip)}

    def frame(k):
        for a in state["arts"]:
            a.remove()
        state["arts"] = draw_3d_ellipsoids(ax, ells, k, scales, clip)
        return [*update_robot(bot, robot, q[k]), *state["arts"]]

    return frame


def _video_scene_top(fig, robot, q, path, kinds, scales, clip, font):
    """The top view of :func:`animate_ellipsoids`; returns ``frame(k)``, the artists it changes.

    The legend sits under the axes, clear of the arm.
    """
    from .robot import draw_robot_top, update_robot, workspace_circle

    ells = ellipsoids_at(robot, q, kinds, "xy")
    ax = fig.add_axes([0.14, 0.24, 0.84, 0.69])
    workspace_circle(ax, robot)
    ax.plot(*path[:, :2].T, color="0.5", lw=0.8, alpha=0.6)
    bot = draw_robot_top(ax, robot, q[0], linewidth=2.5, frame_length=0.05)
    arts = draw_top_ellipses(ax, ells, 0, scales, clip)
    lo, hi = pose_bounds(robot, q, pad=0.2)
    ax.set_aspect("equal")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel("x [m]", fontsize=font)
    ax.set_ylabel("y [m]", fontsize=font)
    ax.tick_params(labelsize=font)
    ax.locator_params(nbins=4)
    ax.grid(alpha=0.3)
    fig.legend(handles=_video_handles(kinds, scales), fontsize=font, loc="lower center", ncols=2, frameon=False,
               bbox_to_anchor=(0.5, 0.0))

    def frame(k):
        return [*update_robot(bot, robot, q[k]), *update_top_ellipses(arts, ells, k, scales, clip)]

    return frame
