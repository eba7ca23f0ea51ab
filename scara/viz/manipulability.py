"""Figures of :mod:`scara.manipulability`: ellipsoids on the robot in 3D and from above, reciprocity, animations,
widgets.

The numbers come from :func:`scara.manipulability.ellipsoid`; this module only draws them. The three
kinds have different units, so each is drawn at its own scale: a semi-axis of length ``s`` (in the
kind's unit, per unit-norm joint vector) is drawn ``scales[kind] * s`` metres long, and every legend
says so. Colours come from :data:`scara.viz.style.ELLIPSOID_COLORS` (colour-blind safe, none the robot's).

Where the force ellipsoid is unbounded (at a singularity, where a semi-axis is ``inf``) the drawing
stops at ``clip`` metres from the centre along that axis, the axis is dotted and ends in an
``∞`` marker, and the legend names it "unbounded".
"""

import numpy as np

from ..manipulability import KINDS, ellipsoid
from . import style

style.apply()

__all__ = [
    "COLORS", "SCALES", "POSE_SCALES", "STATIC_SCALES", "UNITS", "REPORT_TIMES", "report_poses", "outline_2d",
    "surface_3d", "plot_ellipsoids_3d", "plot_ellipsoids_top", "plot_limiting_cases", "plot_reciprocity",
    "animate_ellipsoids", "pose_figure", "pose_live", "pose_static_slider",
]

COLORS = style.ELLIPSOID_COLORS
"""Colour of each kind of ellipsoid (:data:`scara.viz.style.ELLIPSOID_COLORS`; none is the robot's)."""

SCALES = {"velocity": 0.1, "force": 0.02, "dynamic": 0.5}
"""Default drawing scales, metres drawn per unit of each kind's semi-axis."""

UNITS = {"velocity": "m/s", "force": "N", "dynamic": "m/s²"}
"""Task-space unit of each kind's semi-axes (per unit-norm joint velocity or torque vector)."""

REPORT_TIMES = (0.0, 5.0, 8.0, 12.0, 19.0, 24.0, 30.0)
"""Times (s) of the seven poses of the book's Figures 2 and 3: points 0, 1, 2, 3, 5, 7, 9 of the report's path."""


def _scales(scales):
    out = dict(SCALES)
    out.update(scales or {})
    return out


def _label(kind, scale):
    return f"{kind} ×{scale:g} m per {UNITS[kind]}"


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


# ----------------------------------------------------------------------------- geometry of one drawing
def outline_2d(centre, axes, semi_axes, scale=1.0, clip=0.15, n=73):
    """Outline of a planar ellipse as drawn: its points and its principal axes, m.

    Parameters
    ----------
    centre : array_like, shape (2,)
        Centre, m.
    axes : array_like, shape (2, 2)
        Unit axis directions as columns.
    semi_axes : array_like, shape (2,)
        Semi-axis lengths in the kind's unit; ``inf`` for an unbounded axis.
    scale : float
        Metres drawn per unit of semi-axis.
    clip : float
        Drawn half-length of an unbounded axis, m.
    n : int
        Points on the outline (``n - 1`` divisible by 4 puts a point on every vertex).

    Returns
    -------
    curve : ndarray, shape (k, 2)
        The outline (a closed ellipse) or, with an unbounded axis, the two lines of the strip
        separated by a row of NaN.
    segments : list of ((2,) ndarray, (2,) ndarray, bool)
        For each axis, its two drawn ends and whether it is unbounded.
    """
    c, U, s = np.asarray(centre, float), np.asarray(axes, float), np.asarray(semi_axes, float)
    finite = np.isfinite(s)
    r = np.where(finite, s * scale, clip)
    segments = [(c - r[i] * U[:, i], c + r[i] * U[:, i], not finite[i]) for i in range(2)]
    if finite.all():
        a = np.linspace(0.0, 2.0 * np.pi, n)
        curve = c + (np.cos(a)[:, None] * r[0]) * U[:, 0] + (np.sin(a)[:, None] * r[1]) * U[:, 1]
    elif finite.any():
        i, j = int(np.argmax(~finite)), int(np.argmax(finite))
        t = np.array([-1.0, 1.0])[:, None] * clip * U[:, i]
        side = r[j] * U[:, j]
        curve = np.vstack([c + side + t, [[np.nan, np.nan]], c - side + t])
    else:
        curve = np.full((1, 2), np.nan)
    return curve, segments


def surface_3d(centre, axes, semi_axes, scale=1.0, clip=0.15, n=13):
    """Surface of an ellipsoid as drawn, as three ``(n, n)`` grids ``X, Y, Z``, m.

    A flat ellipsoid (a zero semi-axis) is drawn as the flat ellipse it is; one unbounded semi-axis
    turns the surface into an elliptic cylinder, drawn ``clip`` metres either side of the centre.

    Parameters
    ----------
    centre : array_like, shape (3,)
    axes : array_like, shape (3, 3)
        Unit axis directions as columns.
    semi_axes : array_like, shape (3,)
        Semi-axis lengths in the kind's unit, ``inf`` where unbounded.
    scale, clip : float
        As in :func:`outline_2d`.
    n : int
        Grid size.
    """
    c, U, s = np.asarray(centre, float), np.asarray(axes, float), np.asarray(semi_axes, float)
    finite = np.isfinite(s)
    r = np.where(finite, s * scale, clip)
    u, v = np.meshgrid(np.linspace(0.0, 2.0 * np.pi, n), np.linspace(0.0, np.pi, n))
    if finite.all():
        unit = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1)
    elif finite.sum() == 2:
        i = int(np.argmax(~finite))
        j, k = [m for m in range(3) if m != i]
        unit = np.empty(u.shape + (3,))
        unit[..., i] = np.linspace(-1.0, 1.0, n)[:, None]
        unit[..., j], unit[..., k] = np.cos(u), np.sin(u)
    else:
        return tuple(np.full((n, n), np.nan) for _ in range(3))
    pts = c + np.einsum("ij,j,...j->...i", U, r, unit)
    return pts[..., 0], pts[..., 1], pts[..., 2]


# ----------------------------------------------------------------------------- drawing
def _top_data(e, k, kind, scale, clip, n=73):
    """Outline and axis segments of pose ``k`` of Ellipsoid ``e`` (task "xy") as Line2D data."""
    idx = (k,) if e.centre.ndim > 1 else ()
    curve, segs = outline_2d(e.centre[idx], e.axes[idx], e.semi_axes[idx], scale, clip, n)
    finite = [np.array([p0, p1]) for p0, p1, unb in segs if not unb]
    unbounded = [np.array([p0, p1]) for p0, p1, unb in segs if unb]

    def join(parts):
        if not parts:
            return np.full((1, 2), np.nan)
        return np.vstack([np.vstack([p, [[np.nan, np.nan]]]) for p in parts])[:-1]

    return curve, join(finite), join(unbounded)


def _draw_top_ellipses(ax, ells, k, scales, clip, n=73):
    """Draw the planar ellipses of pose ``k``; artists by kind.

    Line gids: ``"<kind>"``, ``"<kind>-axes"``, ``"<kind>-unbounded"``.
    """
    arts = {}
    for kind, e in ells.items():
        curve, fin, unb = _top_data(e, k, kind, scales[kind], clip, n)
        col = COLORS[kind]
        z = _ZORDER[kind]
        (a,) = ax.plot(*curve.T, color=col, lw=1.6, gid=kind, zorder=z)
        (b,) = ax.plot(*fin.T, color=col, lw=0.9, alpha=0.8, gid=f"{kind}-axes", zorder=z)
        (c,) = ax.plot(*unb.T, color=col, lw=1.0, ls=":", marker=r"$\infty$", ms=13, markevery=[0, -1],
                       gid=f"{kind}-unbounded", zorder=z)
        arts[kind] = (a, b, c)
    return arts


_ZORDER = {"dynamic": 6, "force": 7, "velocity": 8}  # above the robot; velocity on top where they overlap


def _update_top_ellipses(arts, ells, k, scales, clip, n=73):
    out = []
    for kind, e in ells.items():
        for line, data in zip(arts[kind], _top_data(e, k, kind, scales[kind], clip, n)):
            line.set_data(*data.T)
            line.set_markevery([0, -1] if np.isfinite(data).any() and len(data) > 1 else None)
            out.append(line)
    return out


def _draw_3d_ellipsoids(ax, ells, k, scales, clip, n=13):
    """Draw the ellipsoids of pose ``k`` as wireframes plus their principal axes; returns the artists."""
    arts = []
    for kind, e in ells.items():
        idx = (k,) if e.centre.ndim > 1 else ()
        c, U, s = e.centre[idx], e.axes[idx], e.semi_axes[idx]
        X, Y, Z = surface_3d(c, U, s, scales[kind], clip, n)
        arts.append(ax.plot_wireframe(X, Y, Z, color=COLORS[kind], lw=0.5, alpha=0.55))
        for i in range(3):
            bounded = np.isfinite(s[i])
            r = s[i] * scales[kind] if bounded else clip
            seg = np.array([c - r * U[:, i], c + r * U[:, i]]).T
            if bounded:
                (ln,) = ax.plot(*seg, color=COLORS[kind], lw=1.0)
            else:
                (ln,) = ax.plot(*seg, color=COLORS[kind], lw=1.2, ls=":", marker=r"$\infty$", ms=13)
            arts.append(ln)
    return arts


def _legend_handles(kinds, scales, unbounded=False, clip=0.15):
    from matplotlib.lines import Line2D

    hs = [Line2D([], [], color=COLORS[k], lw=1.6, label=_label(k, scales[k])) for k in kinds]
    if unbounded:
        hs.append(Line2D([], [], color=COLORS["force"], ls=":", marker=r"$\infty$", ms=13,
                         label=f"unbounded axis (drawn to ±{clip:g} m)"))
    return hs


def _any_unbounded(ells):
    return any(np.isinf(e.semi_axes).any() for e in ells.values())


def _ellipsoids(robot, q, kinds, task):
    return {k: ellipsoid(robot, q, k, task) for k in kinds}


def _equal_3d(ax, lo, hi):
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(np.asarray(hi) - np.asarray(lo))
    ax.set_xlabel("x [m]", fontsize=style.SMALL_FONT)
    ax.set_ylabel("y [m]", fontsize=style.SMALL_FONT)
    ax.set_zlabel("z [m]", fontsize=style.SMALL_FONT)
    ax.tick_params(labelsize=style.TICK_FONT)


def _bounds(robot, q, pad=0.2, floor=0.3, top=0.85):
    p = robot.fkine(q)[..., :3, 3].reshape(-1, 3)
    lo = np.array([min(p[:, 0].min(), 0.0) - pad, min(p[:, 1].min(), 0.0) - pad, floor])
    hi = np.array([p[:, 0].max() + pad, p[:, 1].max() + pad, top])
    return lo, hi


def plot_ellipsoids_3d(robot, poses, kinds=KINDS, scales=None, clip=0.15, traj=None, arm_height=0.8,
                       floor=0.3, elev=28, azim=-120, figsize=style.figsize(0.8), ax=None, robot_alpha=0.45):
    """The manipulability ellipsoids of the positional Jacobian drawn on the robot at several poses (3D).

    Parameters
    ----------
    robot : scara.Scara
    poses : array_like, shape (k, 4) or (4,)
        Joint positions (rad, rad, m, rad).
    kinds : sequence of {"velocity", "force", "dynamic"}
    scales : dict, optional
        Metres drawn per unit of semi-axis for each kind; missing kinds take :data:`SCALES`
        (velocity 0.1 m per m/s, force 0.02 m per N, dynamic 0.5 m per m/s², all per unit-norm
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

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from .robot import draw_robot

    scales = _scales(scales)
    q = np.atleast_2d(np.asarray(poses, float))
    if ax is None:
        fig = plt.figure(figsize=figsize)
        ax = fig.add_subplot(projection="3d")
    fig = ax.figure
    ells = _ellipsoids(robot, q, kinds, "xyz")
    if traj is not None:
        path = traj.sample(np.linspace(traj.start, traj.duration, 800)).p
        ax.plot(*path.T, color="0.5", lw=0.8, alpha=0.6)
    for k in range(len(q)):
        draw_robot(ax, robot, q[k], arm_height=arm_height, floor=floor, linewidth=2.0, alpha=robot_alpha,
                   frame_length=0.05)
        _draw_3d_ellipsoids(ax, ells, k, scales, clip)
    lo, hi = _bounds(robot, q, floor=floor, top=arm_height + 0.05)
    _equal_3d(ax, lo, hi)
    ax.view_init(elev=elev, azim=azim)
    handles = _legend_handles(kinds, scales, _any_unbounded(ells), clip)
    ax.legend(handles=handles, fontsize=style.SMALL_FONT, loc="upper left")
    return fig


def plot_ellipsoids_top(robot, poses, kinds=KINDS, scales=None, clip=0.15, traj=None, workspace=True,
                        figsize=(7, 7), ax=None, xlim=None, ylim=None, robot_alpha=0.4):
    """The same ellipsoids seen from above: the ellipses of the planar (``task="xy"``) Jacobian.

    The SCARA's planar Jacobian rows are those of the two-link planar arm, so these are that arm's
    ellipses. Line gids: ``"<kind>"`` (outline), ``"<kind>-axes"`` (principal axes),
    ``"<kind>-unbounded"`` (unbounded force axis).

    Parameters
    ----------
    robot : scara.Scara
    poses : array_like, shape (k, 4) or (4,)
        Joint positions (rad, rad, m, rad).
    kinds, scales, clip, traj
        As in :func:`plot_ellipsoids_3d`.
    workspace : bool
        Draw the reach circle(s).
    figsize : (float, float)
    ax : matplotlib.axes.Axes, optional
    xlim, ylim : (float, float), optional
        View limits, m (default: the poses with a margin).
    robot_alpha : float
        Opacity of the drawn robots.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from .robot import draw_robot_top, workspace_circle

    scales = _scales(scales)
    q = np.atleast_2d(np.asarray(poses, float))
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    fig = ax.figure
    ells = _ellipsoids(robot, q, kinds, "xy")
    if workspace:
        workspace_circle(ax, robot)
    if traj is not None:
        path = traj.sample(np.linspace(traj.start, traj.duration, 800)).p
        ax.plot(*path[:, :2].T, color="0.5", lw=0.8, alpha=0.6)
    for k in range(len(q)):
        draw_robot_top(ax, robot, q[k], linewidth=2.0, alpha=robot_alpha, frame_length=0.05)
        _draw_top_ellipses(ax, ells, k, scales, clip)
    ax.set_aspect("equal")
    if xlim is None or ylim is None:
        lo, hi = _bounds(robot, q, pad=0.25)
        xlim = xlim or (lo[0], hi[0])
        ylim = ylim or (lo[1], hi[1])
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    handles = _legend_handles(kinds, scales, _any_unbounded(ells), clip)
    ax.legend(handles=handles, fontsize=style.SMALL_FONT, loc="upper left")
    return fig


def plot_limiting_cases(robot, theta1=0.3, d3=0.5, kinds=("velocity", "force"), scales=None, clip=0.25,
                        figsize=style.figsize(0.77)):
    """The arm stretched (``theta2 = 0``) and folded (``theta2 = pi``): 3D (top row) and top views.

    Parameters
    ----------
    robot : scara.Scara
    theta1, d3 : float
        Joint 1 angle (rad) and joint 3 position (m) of both poses.
    kinds : sequence of str
    scales : dict, optional
        Default here: velocity 0.2 m per m/s, force 0.1 m per N, dynamic 1 m per m/s².
    clip : float
        Drawn half-length of the unbounded force axis, m.
    figsize : (float, float)

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    scales = {"velocity": 0.2, "force": 0.1, "dynamic": 1.0, **(scales or {})}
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
        _equal_3d(ax, lo, hi)
        ax.set_title(name, fontsize=style.FONT)
        ax2 = fig.add_subplot(2, 2, col + 3)
        plot_ellipsoids_top(robot, q, kinds, scales, clip, ax=ax2, workspace=False, robot_alpha=1.0,
                            xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]))
        ax2.get_legend().remove()
        ax2.set_title(name + " (top view)", fontsize=style.FONT)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=style.FONT)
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
    ax.set_ylabel("semi-axis (per unit-norm joint vector)")
    ax.set_ylim(min(sv.min(), sf.min()) / 2, max(sv.max(), sf.max()) * 3)
    qq = np.asarray(q, float)
    ax.set_title(f"θ1 = {qq[0]:.3f}, θ2 = {qq[1]:.3f} rad: velocity × force = 1 on each axis", fontsize=style.FONT)
    ax.legend(fontsize=style.SMALL_FONT, loc="upper left")
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------- animation
def animate_ellipsoids(robot, traj, view="3d", kinds=KINDS, scales=None, seconds=10.0, fps=15, frames=None,
                       clip=0.15, figsize=(5, 4), dpi=80, bitrate=400):
    """The ellipsoids transforming while the robot follows a trajectory: an inline HTML5 video.

    Joint positions come from ``robot.ikine(traj.sample(t).x)`` at ``frames`` evenly spaced times
    (the trip is played faster than real time).

    Parameters
    ----------
    robot : scara.Scara
    traj : Trajectory
    view : {"3d", "top"}
    kinds, scales, clip
        As in :func:`plot_ellipsoids_3d`.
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
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from ..errors import ScaraValueError
    from .animation import to_html
    from .robot import draw_robot, draw_robot_top, update_robot, workspace_circle

    if view not in ("3d", "top"):
        raise ScaraValueError(f"view must be '3d' or 'top', got {view!r}")
    scales = _scales(scales)
    frames = int(round(seconds * fps)) if frames is None else int(frames)
    t = np.linspace(traj.start, traj.duration, frames)
    q = robot.ikine(traj.sample(t).x)
    path = traj.sample(np.linspace(traj.start, traj.duration, 800)).p
    fig = plt.figure(figsize=figsize, dpi=dpi)
    title = fig.text(0.5, 0.965, "", ha="center", fontsize=style.SMALL_FONT)
    if view == "3d":
        ells = _ellipsoids(robot, q, kinds, "xyz")
        ax = fig.add_axes([0.0, 0.0, 1.0, 0.93], projection="3d")
        ax.plot(*path.T, color="0.5", lw=0.8, alpha=0.6)
        bot = draw_robot(ax, robot, q[0], arm_height=0.8, floor=0.3, linewidth=2.5, frame_length=0.05)
        lo, hi = _bounds(robot, q, pad=0.15, floor=0.3, top=0.85)
        _equal_3d(ax, lo, hi)
        ax.view_init(elev=28, azim=-120)
        ax.locator_params(nbins=4)  # fewer ticks: drawing the axes dominates the time per frame
        ax.legend(handles=_legend_handles(kinds, scales), fontsize=style.SMALL_FONT, loc="upper left")
        state = {"arts": _draw_3d_ellipsoids(ax, ells, 0, scales, clip)}

        def frame(k):
            for a in state["arts"]:
                a.remove()
            state["arts"] = _draw_3d_ellipsoids(ax, ells, k, scales, clip)
            title.set_text(f"t = {t[k]:5.2f} s")
            return [title, *update_robot(bot, robot, q[k]), *state["arts"]]

    else:
        ells = _ellipsoids(robot, q, kinds, "xy")
        ax = fig.add_axes([0.1, 0.08, 0.88, 0.84])
        workspace_circle(ax, robot)
        ax.plot(*path[:, :2].T, color="0.5", lw=0.8, alpha=0.6)
        bot = draw_robot_top(ax, robot, q[0], linewidth=2.5, frame_length=0.05)
        arts = _draw_top_ellipses(ax, ells, 0, scales, clip)
        lo, hi = _bounds(robot, q, pad=0.2)
        ax.set_aspect("equal")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_xlabel("x [m]", fontsize=style.SMALL_FONT)
        ax.set_ylabel("y [m]", fontsize=style.SMALL_FONT)
        ax.tick_params(labelsize=style.TICK_FONT)
        ax.locator_params(nbins=5)
        ax.grid(alpha=0.3)
        ax.legend(handles=_legend_handles(kinds, scales), fontsize=style.SMALL_FONT, loc="upper left")

        def frame(k):
            title.set_text(f"t = {t[k]:5.2f} s")
            return [title, *update_robot(bot, robot, q[k]), *_update_top_ellipses(arts, ells, k, scales, clip)]

    anim = FuncAnimation(fig, frame, frames=frames, interval=1000 / fps, blit=False)
    return to_html(anim, fps=fps, bitrate=bitrate)


# ----------------------------------------------------------------------------- widgets
def _fmt_semi(x):
    """A semi-axis for a title: ``∞`` when unbounded, ``0`` at round-off level (a flat ellipsoid)."""
    if np.isinf(x):
        return "∞"
    return "0" if abs(x) < 1e-9 else f"{x:.3g}"


def _semi_axes_text(robot, q, kinds, task="xy"):
    parts = []
    for kind in kinds:
        s = ellipsoid(robot, q, kind, task).semi_axes
        parts.append(f"{kind[0]}: " + ", ".join(_fmt_semi(x) for x in s))
    return "   ".join(parts)


POSE_SCALES = {"velocity": 0.25, "force": 0.05, "dynamic": 1.2}
"""Drawing scales of the single-pose views (the whole workspace is shown, so larger than :data:`SCALES`)."""


def _draw_pose(fig, pose):
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    arts = {"axes": (ax3, ax2), "title": fig.suptitle("", fontsize=style.SMALL_FONT)}
    _update_pose(arts, pose)
    return arts


def _update_pose(arts, pose):
    """Redraw both views on their axes (the figure and its canvas stay)."""
    robot, q, kinds, scales, clip = pose
    ax3, ax2 = arts["axes"]
    ax3.cla()
    ax2.cla()
    plot_ellipsoids_3d(robot, q, kinds, scales, clip, ax=ax3, floor=0.0, robot_alpha=1.0)
    lim = 1.2
    _equal_3d(ax3, (-lim, -lim, 0.0), (lim, lim, 1.0))
    ax3.get_legend().remove()
    plot_ellipsoids_top(robot, q, kinds, scales, clip, ax=ax2, xlim=(-lim, lim), ylim=(-lim, lim), robot_alpha=1.0)
    ax2.legend(fontsize=style.SMALL_FONT, loc="lower left", handles=ax2.get_legend().legend_handles)
    arts["title"].set_text("semi-axes, 3D (per unit-norm joint vector):  " + _semi_axes_text(robot, q, kinds, "xyz"))


def pose_figure(robot, q, kinds=KINDS, scales=None, clip=0.25, figsize=None):
    """One pose: the three ellipsoids in 3D (left) and from above (right), semi-axes in the title.

    Parameters
    ----------
    robot : scara.Scara
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    kinds, clip
        As in :func:`plot_ellipsoids_3d`.
    scales : dict, optional
        Drawing scales; missing kinds take :data:`POSE_SCALES`.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=figsize or style.figsize(0.5), layout="constrained")
    _draw_pose(fig, (robot, np.asarray(q, float), kinds, {**POSE_SCALES, **(scales or {})}, clip))
    return fig


def pose_live(robot=None, kinds=KINDS, scales=None, clip=0.25):
    """Live widget: sliders for ``theta1``, ``theta2`` (rad) and ``d3`` (m) redraw :func:`pose_figure`'s views.

    Needs a running kernel (use :func:`pose_static_slider` on a static page).

    Parameters
    ----------
    robot : scara.Scara, optional
        Default: the book's robot.
    kinds, clip
        As in :func:`plot_ellipsoids_3d`.
    scales : dict, optional
        Drawing scales; missing kinds take :data:`POSE_SCALES`.

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.live_figure`.
    """
    import ipywidgets as widgets

    from .. import Scara
    from .widgets import live_figure

    robot = robot or Scara()
    scales = {**POSE_SCALES, **(scales or {})}

    def slider(desc, lo, hi, value, step):
        return widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=desc, readout_format=".2f",
                                   **style.slider_layout())

    controls = {
        "theta1": slider("θ1 [rad]", -np.pi, np.pi, -0.6, 0.05),
        "theta2": slider("θ2 [rad]", -np.pi, np.pi, 1.6, 0.05),
        "d3": slider("d3 [m]", 0.3, 0.7, 0.5, 0.01),
    }

    def compute(theta1, theta2, d3):
        return robot, np.array([theta1, theta2, d3, 0.0]), kinds, scales, clip

    return live_figure(compute, _draw_pose, _update_pose, controls, figsize=style.figsize(0.5))


STATIC_SCALES = {"velocity": 0.2, "force": 0.03, "dynamic": 1.0}
"""Drawing scales of :func:`pose_static_slider`, m per unit of semi-axis."""


def pose_static_slider(robot=None, values=tuple(np.linspace(0.0, np.pi, 9)), theta1=-0.6, d3=0.5, kinds=KINDS,
                       scales=None, clip=0.25, dpi=72, initial=4):
    """Precomputed slider over ``theta2``: the top view of the three ellipses, semi-axes in the title.

    Works on a static page (images in an ipywidgets ``Stack`` linked in the browser).

    Parameters
    ----------
    robot : scara.Scara, optional
    values : sequence of float
        Values of ``theta2``, rad (default 9 from 0, stretched, to pi, folded).
    theta1, d3 : float
        The fixed joint positions, rad and m.
    kinds, clip
        As in :func:`plot_ellipsoids_top`.
    scales : dict, optional
        Drawing scales; missing kinds take :data:`STATIC_SCALES`.
    dpi : int
        Resolution of the images.
    initial : int
        Index of the value shown first.

    Returns
    -------
    ipywidgets.VBox
        ``children == (slider, stack)``, see :func:`scara.viz.widgets.static_slider`.
    """
    import matplotlib.pyplot as plt

    from .. import Scara
    from .widgets import static_slider

    robot = robot or Scara()
    scales = {**STATIC_SCALES, **(scales or {})}
    values = [float(v) for v in values]
    qs = np.array([[theta1, v, d3, 0.0] for v in values])
    p = robot.fkine(qs)[:, :2, 3]
    pad = 0.4
    xlim = (min(p[:, 0].min(), 0.0) - pad, max(p[:, 0].max(), 0.0) + pad)
    ylim = (min(p[:, 1].min(), 0.0) - pad, max(p[:, 1].max(), 0.0) + pad)

    def draw(theta2):
        fig, ax = plt.subplots(figsize=(5.5, 5.2))
        q = [theta1, theta2, d3, 0.0]
        plot_ellipsoids_top(robot, q, kinds, scales, clip, ax=ax, xlim=xlim, ylim=ylim, robot_alpha=1.0)
        semi = _semi_axes_text(robot, q, kinds)
        ax.set_title(f"θ2 = {np.degrees(theta2):.1f}°, semi-axes\n{semi}", fontsize=style.FONT)
        return fig

    # the slider shows degrees; draw() receives the value in radians
    labels = [f"{np.degrees(v):.1f}" for v in values]
    by_label = dict(zip(labels, values))
    return static_slider(labels, lambda lab: draw(by_label[lab]), description="θ2 [deg]", dpi=dpi, initial=initial)
