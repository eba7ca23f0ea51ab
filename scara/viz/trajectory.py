"""Figures of :mod:`scara.trajectory`: the path, its tables and the trip's animation.

The timing laws' figures are in :mod:`scara.viz.timing`, the circle substitution in :mod:`scara.viz.curves`,
the trip replanned under sliders (the chapter's widgets) in :mod:`scara.viz.replanning`.

Every helper takes a planned :class:`scara.trajectory.Trajectory` (or builds the report's one) and
returns a matplotlib ``Figure``, a Markdown string, an HTML video or an ipywidgets container, so a
notebook cell is one call.
"""

import math

import numpy as np

from . import style
from .ellipses import label_axes_3d, video_font
from .tables import markdown_table

style.apply()

__all__ = ["point_table", "segment_table", "plot_path_3d", "plot_path_top", "animate_trip"]

KIND_STYLE = {"path": dict(marker="o", ms=6, mfc="w", mec="k", mew=1.2),
              "via": dict(marker="D", ms=5, mfc=style.OKABE_ITO["orange"], mec="k", mew=0.8)}
"""Marker of each kind of point (``"path"``, ``"via"``), keyword arguments of ``Axes.plot``."""


def sample_times(traj, n):
    """``n`` evenly spaced times over ``traj``, from its start to its end, s.

    Parameters
    ----------
    traj : scara.trajectory.Trajectory
        The trajectory.
    n : int
        Number of times.

    Returns
    -------
    (n,) ndarray
        The times, s.
    """
    return np.linspace(traj.start, traj.duration, n)


def point_label(traj, i):
    """The label of point ``i`` in the figures: its index and its name if it has one.

    Parameters
    ----------
    traj : scara.trajectory.Trajectory
        The trajectory.
    i : int
        Index of the point.

    Returns
    -------
    str
        The label.
    """
    name = traj.points[i]["name"]
    return f"{i} {name}" if name else str(i)


def _groups(traj, dims):
    """Point indices grouped by (rounded) coordinates ``dims``, so coincident points share a label."""
    groups = {}
    for i, p in enumerate(traj.points):
        key = tuple(np.round(p["position"][list(dims)], 6))
        groups.setdefault(key, []).append(i)
    return list(groups.values())


def _group_label(traj, idx):
    named = [traj.points[i]["name"] for i in idx if traj.points[i]["name"]]
    return ", ".join(str(i) for i in idx) + (" " + ", ".join(named) if named else "")


def _plane_label(v):
    unit = {(1.0, 0.0, 0.0): "x₀", (0.0, 1.0, 0.0): "y₀", (0.0, 0.0, 1.0): "z₀"}
    key = tuple(float(c) for c in np.asarray(v, float) / np.linalg.norm(v))
    return unit.get(key, "[" + ", ".join(_fmt_number(c) for c in v) + "]")


def _fmt_number(x):
    return f"{x:.4f}".rstrip("0").rstrip(".") if x != 0 else "0"


# ----------------------------------------------------------------------------- tables
def point_table(traj):
    """Markdown table of the points (report Table 1) with the place names and rounded coordinates.

    Parameters
    ----------
    traj : Trajectory

    Returns
    -------
    str
        Columns: index, time (s), x, y, z (m), kind, advance (%), phi (rad and degrees), place.
    """
    header = ("#", "time [s]", "x [m]", "y [m]", "z [m]", "kind", "advance", "φ [rad]", "φ [°]", "place")
    rows = []
    for i, p in enumerate(traj.points):
        x, y, z = p["position"]
        adv = f"{p['advance']:g} %" if p["kind"] == "via" else "—"
        rows.append((i, f"{p['time']:g}", f"{x:.4f}", f"{y:.4f}", f"{z:.4f}", p["kind"], adv, f"{p['phi']:.4f}",
                     f"{math.degrees(p['phi']):g}", p["name"] or "—"))
    return markdown_table(header, rows)


def segment_table(traj):
    """Markdown table of the segments (report Table 3) as planned: kind, radius, fractions, timing.

    Parameters
    ----------
    traj : Trajectory

    Returns
    -------
    str
        Columns: segment number (1-based, as in the report), points, curvature code, kind, plane
        vector (``z₀`` for the base frame's z axis), length ``L`` (m), accel and decel fractions
        ``f_a``, ``f_d``, start and end of the timing law (s), top speed ``L * peak_speed`` (m/s).
    """
    header = ("#", "points", "code", "kind", "plane", "L [m]", "f_a", "f_d", "start [s]", "end [s]", "top [m/s]")
    rows = []
    for j, (seg, curve, law) in enumerate(zip(traj.segments, traj.curves, traj.laws)):
        k = seg["curvature"]
        code = "-1" if k == -1 else "0" if k == 0 else f"1/{1 / k:g}"
        plane = "—" if seg["plane"] is None else _plane_label(seg["plane"])
        rows.append((j + 1, f"{j} → {j + 1}", code, seg["kind"], plane, f"{curve.length:.3f}", f"{seg['accel']:g}",
                     f"{seg['decel']:g}", f"{law.start:g}", f"{law.end:g}", f"{curve.length * law.peak_speed:.3f}"))
    return markdown_table(header, rows)


# ----------------------------------------------------------------------------- path figures
def _mark_points(ax, traj, three_d, labels=True, dims=(0, 1), fontsize=style.SMALL_FONT, offset=(4, 4)):
    P = traj.positions
    for kind, marker in KIND_STYLE.items():
        idx = [i for i, p in enumerate(traj.points) if p["kind"] == kind]
        if not idx:
            continue
        coords = [P[idx, d] for d in ((0, 1, 2) if three_d else dims)]
        ax.plot(*coords, ls="none", label=f"{kind} point", zorder=6, **marker)
    if not labels:
        return
    groups = _groups(traj, (0, 1, 2) if three_d else dims)
    if three_d:
        # a label goes to the left of its point when a labelled point lies within 0.2 m,
        # or when the point is in the right third of the path's x-y extent
        xy = np.array([P[idx[0], :2] for idx in groups])
        lo, hi = P[:, :2].min(axis=0), P[:, :2].max(axis=0)
        for g, idx in enumerate(groups):
            near = [h for h in range(len(groups)) if h != g and np.linalg.norm(P[groups[h][0]] - P[idx[0]]) < 0.2]
            left = (bool(near) and g > min(near)) or (xy[g, 1] - lo[1] > 0.75 * (hi[1] - lo[1]))
            text = _group_label(traj, idx)
            ax.text(*P[idx[0]], text + "  " if left else "  " + text, fontsize=fontsize, zorder=10,
                    ha="right" if left else "left", va="bottom" if left else "center")
        return
    _label_points_2d(ax, traj, dims, fontsize, offset)


_CANDIDATES = ((1, 1, "left", "bottom"), (1, -1, "left", "top"), (-1, 1, "right", "bottom"),
               (-1, -1, "right", "top"), (0, 1.4, "center", "bottom"), (0, -1.4, "center", "top"),
               (1.4, 0, "left", "center"), (-1.4, 0, "right", "center"))
"""Places tried for a point's label: offset direction (x, y, in units of the offset) and alignment."""


def _overlap(a, b):
    """Area shared by two display-space boxes ``(x0, y0, x1, y1)``, pixels squared."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return max(w, 0.0) * max(h, 0.0)


def _label_points_2d(ax, traj, dims, fontsize, offset):
    """Label each group of coincident points, each label where it covers no other label and no marker.

    The axes' limits and aspect must be final. For each group in turn (left to right) the places of
    :data:`_CANDIDATES` are tried; the first one whose box (with a small margin) overlaps no label
    placed so far, no point or circle-centre marker and stays inside the axes wins; if none is free,
    the one with the least overlap. Returns the annotations.
    """
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    ax.apply_aspect()
    to_px = ax.transData.transform
    P = traj.positions
    groups = _groups(traj, dims)
    anchors = np.array([P[idx[0], list(dims)] for idx in groups])
    marks = [*anchors, *(c[list(dims)] for _, c in _centres(traj))]
    r = 4.0 * fig.dpi / 72  # half-size of a marker, px
    blocked = [(x - r, y - r, x + r, y + r) for x, y in to_px(np.array(marks))]
    frame = ax.get_window_extent(renderer).extents
    placed, out = [], []
    for g in np.argsort(anchors[:, 0], kind="stable"):
        best = None
        for dx, dy, ha, va in _CANDIDATES:
            ann = ax.annotate(_group_label(traj, groups[g]), anchors[g], xytext=(dx * offset[0], dy * offset[1]),
                              textcoords="offset points", fontsize=fontsize, zorder=10, ha=ha, va=va,
                              bbox=dict(boxstyle="round,pad=0.15", fc="w", ec="none", alpha=0.75))
            box = ann.get_window_extent(renderer).extents
            m = 1.0
            box = (box[0] - m, box[1] - m, box[2] + m, box[3] + m)
            inside = box[0] >= frame[0] and box[1] >= frame[1] and box[2] <= frame[2] and box[3] <= frame[3]
            cost = sum(_overlap(box, b) for b in placed + blocked) + (0.0 if inside else 1e6)
            if best is None or cost < best[0]:
                if best is not None:
                    best[1].remove()
                best = (cost, ann, box)
            else:
                ann.remove()
            if cost == 0:
                break
        placed.append(best[2])
        out.append(best[1])
    return out


def _centres(traj):
    return [(j, c.centre) for j, c in enumerate(traj.curves) if c.kind == "circle"]


def plot_path_3d(traj, robot=None, q=None, n=1500, elev=30, azim=-40, figsize=(7, 5.5), labels=True, ax=None):
    """The path in 3D (report Fig. 4): the curve, its points by kind with labels, the circles' centres.

    Parameters
    ----------
    traj : Trajectory
    robot : scara.Scara, optional
        With ``q``, also draw the robot.
    q : array_like, shape (4,), optional
        Joint positions for the robot.
    n : int
        Samples of the path.
    elev, azim : float
        View angles, degrees.
    figsize : (float, float)
        Inches.
    labels : bool
        Label the points with their index and place name.
    ax : Axes3D, optional
        Draw into this axis instead of a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    if ax is None:
        fig = plt.figure(figsize=figsize)
        ax = fig.add_subplot(projection="3d")
    fig = ax.figure
    p = traj.sample(sample_times(traj, n)).p
    ax.plot(*p.T, color=style.PATH_COLOR, lw=1.8, label="path", gid="path")
    _mark_points(ax, traj, three_d=True, labels=labels)
    for k, (j, c) in enumerate(_centres(traj)):
        ax.plot(*c, ls="none", marker="x", color=style.CENTRE_COLOR, ms=6, label="circle centre" if k == 0 else None)
        left = k % 2 == 1  # neighbouring centres' labels on opposite sides
        ax.text(*c, f"C{j + 1} " if left else f" C{j + 1}", fontsize=style.SMALL_FONT, color=style.CENTRE_COLOR,
                ha="right" if left else "left", va="top")
    if robot is not None and q is not None:
        draw_args = dict(arm_height=max(0.8, p[:, 2].max() + 0.1))
        from .robot import draw_robot

        draw_robot(ax, robot, q, **draw_args)
        lo, hi = np.minimum(p.min(axis=0), 0.0), np.maximum(p.max(axis=0), 0.0)
        ax.set_xlim(lo[0] - 0.05, hi[0] + 0.05)
        ax.set_ylim(lo[1] - 0.05, hi[1] + 0.05)
        ax.set_zlim(0, draw_args["arm_height"] + 0.05)
        ax.set_box_aspect((hi[0] - lo[0] + 0.1, hi[1] - lo[1] + 0.1, 0.85))
    else:
        lo, hi = p.min(axis=0), p.max(axis=0)
        span = hi - lo
        ax.set_box_aspect((span[0], span[1], max(span[2], 0.35 * max(span[:2]))), zoom=1.15)
    label_axes_3d(ax, fontsize=style.FONT)
    ax.zaxis.set_major_locator(MaxNLocator(4))
    ax.view_init(elev=elev, azim=azim)
    ax.legend(loc="upper left", fontsize=style.SMALL_FONT)
    return fig


def plot_path_top(traj, robot=None, q=None, n=1500, workspace=True, xlim=None, ylim=None, figsize=(6, 6),
                  labels=True, ax=None):
    """The path seen from above (x-y), with the reach outline, the points and their labels.

    Parameters
    ----------
    traj : Trajectory
    robot : scara.Scara, optional
        For the reach outline (default: the book's robot) and, with ``q``, the arm itself.
    q : array_like, shape (4,), optional
        Joint positions for drawing the arm.
    n : int
        Samples of the path: the line ``gid="path"`` holds ``traj.sample(t).p[:, :2]`` for
        ``t = linspace(traj.start, traj.duration, n)``.
    workspace : bool
        Draw the outer reach circle ``robot.reach[1]`` (and the base at the origin).
    xlim, ylim : (float, float), optional
        Window, m (for close-ups); default: the path with a margin.
    figsize : (float, float)
    labels : bool
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from .robot import draw_robot_top, workspace_circle

    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    fig = ax.figure
    p = traj.sample(sample_times(traj, n)).p
    ax.plot(p[:, 0], p[:, 1], color=style.PATH_COLOR, lw=1.8, label="path", gid="path")
    _mark_points(ax, traj, three_d=False, labels=False)
    for k, (_, c) in enumerate(_centres(traj)):
        ax.plot(c[0], c[1], ls="none", marker="x", color=style.CENTRE_COLOR, ms=6,
                label="circle centre" if k == 0 else None)
    if robot is None and (workspace or q is not None):
        from .. import Scara

        robot = Scara()
    if workspace:
        workspace_circle(ax, robot, label="reach")
        ax.plot(0, 0, marker="s", color="0.25", ms=7, ls="none", label="base (joint 1)")
    if q is not None:
        draw_robot_top(ax, robot, q, alpha=0.8)
    ax.set_aspect("equal")
    if xlim is None and ylim is None:
        lo, hi = p[:, :2].min(axis=0), p[:, :2].max(axis=0)
        margin = 0.08 * (hi - lo).max()
        ax.set_xlim(min(lo[0], 0) - margin, hi[0] + margin)
        ax.set_ylim(lo[1] - margin, hi[1] + margin)
    else:
        if xlim is not None:
            ax.set_xlim(xlim)
        if ylim is not None:
            ax.set_ylim(ylim)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    if labels:  # once the window is final: each label where it covers no other label or marker
        _label_points_2d(ax, traj, (0, 1), style.SMALL_FONT, (4, 4))
    ax.legend(loc="best", fontsize=style.SMALL_FONT)
    return fig


# ----------------------------------------------------------------------------- animation
def _mark_places_3d(ax, traj, font):
    """The named places as orange dots with their names; returns ``(texts, positions)`` for :func:`_turn_names`."""
    named = [idx for idx in _groups(traj, (0, 1, 2)) if any(traj.points[i]["name"] for i in idx)]
    where = np.array([traj.points[idx[0]]["position"] for idx in named])
    texts = []
    for g, idx in enumerate(named):
        ax.plot(*where[g], ls="none", marker="o", ms=4, color=style.OKABE_ITO["orange"],
                label="named place" if g == 0 else None)
        text = ", ".join(traj.points[i]["name"] for i in idx if traj.points[i]["name"])
        texts.append(ax.text(*where[g], text, fontsize=font, va="bottom", zorder=10))
    return texts, where


def _turn_names(ax, texts, where):
    """Put each name on the side of its point towards the middle of the view, as the camera sees it.

    A name in the right part of the picture goes to the left of its point (clear of the tick labels at the
    right edge); of two places closer than 0.2 m, the later name takes the side the other one leaves.
    """
    from mpl_toolkits.mplot3d import proj3d

    x, _, _ = proj3d.proj_transform(*where.T, ax.get_proj())
    lo, hi = x.min(), x.max()
    sides = []
    for g, t in enumerate(texts):
        left = x[g] > lo + 0.6 * (hi - lo)
        near = [h for h in range(g) if np.linalg.norm(where[h] - where[g]) < 0.2]
        if near:
            left = not sides[near[-1]]
        sides.append(left)
        name = t.get_text().strip()
        t.set_text(name + " " if left else " " + name)
        t.set_horizontalalignment("right" if left else "left")


def animate_trip(traj, robot=None, seconds=13.0, fps=15, frames=None, figsize=(5.6, 4.4), dpi=80, azim=(-150, -20),
                 elev=(40, 20, 55), bitrate=500):
    """The trip seen from a moving bird's-eye view: an inline HTML5 video (the report's video).

    The camera turns slowly about the vertical (``azim``) and rises and dips (``elev``) while the
    robot follows the path; the travelled part of the path is drawn as a trail over the faint
    whole path, and the places are labelled.

    Parameters
    ----------
    traj : Trajectory
    robot : scara.Scara, optional
        Default: the book's robot.
    seconds : float
        Length of the video, s (the trip is played faster than real time).
    fps : int
        Frames per second of the video.
    frames : int, optional
        Number of frames; default ``seconds * fps`` (a handful keeps tests fast).
    figsize : (float, float)
        Inches; with ``dpi`` sets the video's pixel size.
    dpi : int
    azim : (float, float)
        Camera azimuth at the start and the end, degrees.
    elev : (float, float, float)
        Camera elevation at the start, the middle and the end, degrees.
    bitrate : int
        kbit/s.

    Returns
    -------
    IPython.display.HTML
        A ``<video>`` tag with the H.264 video inline.
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation
    from matplotlib.ticker import MaxNLocator

    from .. import Scara
    from .animation import to_html
    from .robot import draw_robot, update_robot

    robot = robot or Scara()
    frames = int(round(seconds * fps)) if frames is None else int(frames)
    t = np.linspace(traj.start, traj.duration, frames)
    s = traj.sample(t)
    q = robot.ikine(s.x)
    dense = traj.sample(np.linspace(traj.start, traj.duration, 1200)).p
    arm = max(0.8, float(dense[:, 2].max()) + 0.1)
    fig = plt.figure(figsize=figsize, dpi=dpi)
    font = video_font(dpi)
    ax = fig.add_axes([0.0, 0.03, 1.0, 0.85], projection="3d")
    ax.plot(*dense.T, color=style.PATH_COLOR, lw=0.8, alpha=0.3, label="path")
    (trail,) = ax.plot(*s.p[:1].T, color=style.PATH_COLOR, lw=2.0, label="travelled")
    names = _mark_places_3d(ax, traj, font)
    floor = max(0.0, dense[:, 2].min() - 0.1)
    bot = draw_robot(ax, robot, q[0], arm_height=arm, floor=floor, linewidth=3.0)
    lo, hi = np.minimum(dense.min(axis=0), 0.0) - 0.05, np.maximum(dense.max(axis=0), 0.0) + 0.05
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(floor, arm + 0.05))
    ax.set_box_aspect((hi[0] - lo[0], hi[1] - lo[1], arm + 0.05 - floor), zoom=0.95)
    label_axes_3d(ax, fontsize=font, ticks=font, labelpad=4.0)
    ax.locator_params(nbins=4)
    ax.zaxis.set_major_locator(MaxNLocator(2))  # seen from low, the z ticks sit beside the y ticks
    fig.legend(*ax.get_legend_handles_labels(), loc="upper left", fontsize=font, frameon=False, ncols=3)
    title = fig.text(0.98, 0.9, "", ha="right", va="top", fontsize=font)
    u = np.linspace(0.0, 1.0, frames)
    az = azim[0] + (azim[1] - azim[0]) * u
    el = np.interp(u, [0.0, 0.5, 1.0], elev)

    def frame(k):
        trail.set_data_3d(*s.p[: k + 1].T)
        moved = update_robot(bot, robot, q[k])
        ax.view_init(elev=el[k], azim=az[k])
        _turn_names(ax, *names)
        title.set_text(f"t = {t[k]:5.2f} s")
        return [trail, title, *moved, *names[0]]

    anim = FuncAnimation(fig, frame, frames=frames, interval=1000 / fps, blit=False)
    return to_html(anim, fps=fps, bitrate=bitrate)
