"""Ellipses and ellipsoids as drawn on the robot: their geometry, their artists and their legend.

The three kinds have different units, so each is drawn at its own scale: a semi-axis of length ``s``
(in the kind's unit, per unit-norm joint vector) is drawn ``scales[kind] * s`` metres long, and every
legend says so. Where an ellipsoid is unbounded (the force ellipsoid at a singularity, a semi-axis
``inf``) the drawing stops at ``clip`` metres from the centre along that axis, the axis is dotted and
ends in an ``∞`` marker, and the legend names it "unbounded".
"""

import numpy as np

from ..manipulability import ellipsoid
from . import style

__all__ = ["COLORS", "SCALES", "UNITS", "outline_2d", "surface_3d"]

COLORS = style.ELLIPSOID_COLORS
"""Colour of each kind of ellipsoid (:data:`scara.viz.style.ELLIPSOID_COLORS`; none is the robot's)."""

SCALES = {"velocity": 0.15, "force": 0.03, "dynamic": 0.75}
"""Drawing scales, metres drawn per unit of each kind's semi-axis: one per kind for every figure of the
manipulability chapter (the largest finite semi-axes along the report's trip, about 1.07 m/s, 7.3 N and
0.21 m/s², are drawn 0.16 to 0.22 m long)."""

UNITS = {"velocity": "m/s", "force": "N", "dynamic": "m/s²"}
"""Task-space unit of each kind's semi-axes (per unit-norm joint velocity or torque vector)."""

def merged_scales(scales):
    """:data:`SCALES` updated with ``scales``.

    Parameters
    ----------
    scales : dict or None
        Kind -> metres drawn per unit of semi-axis; missing kinds keep :data:`SCALES`.

    Returns
    -------
    dict
        A scale for every kind.
    """
    out = dict(SCALES)
    out.update(scales or {})
    return out


def _label(kind, scale):
    return f"{kind} ×{scale:g} m per {UNITS[kind]}"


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

    Returns
    -------
    X, Y, Z : (n, n) ndarray
        The surface's grids, m.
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


def draw_top_ellipses(ax, ells, k, scales, clip, n=73):
    """Draw the planar ellipses of pose ``k``; artists by kind.

    Line gids: ``"<kind>"``, ``"<kind>-axes"``, ``"<kind>-unbounded"``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        A top view.
    ells : dict
        Kind -> :class:`scara.manipulability.Ellipsoid`, from :func:`ellipsoids_at` (a stack of poses).
    k : int
        Index of the pose drawn.
    scales : dict
        Metres drawn per unit of semi-axis for each kind.
    clip : float
        Drawn half-length of an unbounded axis, m.
    n : int
        Points of each outline.

    Returns
    -------
    dict
        Kind -> the artists drawn for it.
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


def update_top_ellipses(arts, ells, k, scales, clip, n=73):
    """Move the ellipses drawn by :func:`draw_top_ellipses` to pose ``k``.

    Parameters
    ----------
    arts : dict
        What :func:`draw_top_ellipses` returned.
    ells : dict
        Kind -> :class:`scara.manipulability.Ellipsoid`, from :func:`ellipsoids_at` (a stack of poses).
    k : int
        Index of the pose drawn.
    scales : dict
        Metres drawn per unit of semi-axis for each kind.
    clip : float
        Drawn half-length of an unbounded axis, m.
    n : int
        Points of each outline.

    Returns
    -------
    list
        The lines changed.
    """
    out = []
    for kind, e in ells.items():
        for line, data in zip(arts[kind], _top_data(e, k, kind, scales[kind], clip, n)):
            line.set_data(*data.T)
            line.set_markevery([0, -1] if np.isfinite(data).any() and len(data) > 1 else None)
            out.append(line)
    return out


def draw_3d_ellipsoids(ax, ells, k, scales, clip, n=13):
    """Draw the ellipsoids of pose ``k`` as wireframes plus their principal axes; returns the artists.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        A 3D axes.
    ells : dict
        Kind -> :class:`scara.manipulability.Ellipsoid`, from :func:`ellipsoids_at` (a stack of poses).
    k : int
        Index of the pose drawn.
    scales : dict
        Metres drawn per unit of semi-axis for each kind.
    clip : float
        Drawn half-length of an unbounded axis, m.
    n : int
        Grid lines of each wireframe, per direction.

    Returns
    -------
    list
        The artists drawn.
    """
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


def legend_handles(kinds, scales, unbounded=False, clip=0.15):
    """Legend entries of the ellipsoid kinds, with their drawing scales.

    Parameters
    ----------
    kinds : sequence of str
        Kinds drawn.
    scales : dict
        Metres drawn per unit of semi-axis for each kind.
    unbounded : bool
        Add an entry for an unbounded axis.
    clip : float
        Drawn half-length of an unbounded axis, m (in that entry's label).

    Returns
    -------
    list of matplotlib.lines.Line2D
        The handles.
    """
    from matplotlib.lines import Line2D

    hs = [Line2D([], [], color=COLORS[k], lw=1.6, label=_label(k, scales[k])) for k in kinds]
    if unbounded:
        hs.append(Line2D([], [], color=COLORS["force"], ls=":", marker=r"$\infty$", ms=13,
                         label=f"unbounded axis (drawn to ±{clip:g} m)"))
    return hs


def any_unbounded(ells):
    """Whether any of the ellipsoids has an unbounded semi-axis.

    Parameters
    ----------
    ells : dict
        Kind -> :class:`scara.manipulability.Ellipsoid`.

    Returns
    -------
    bool
        True if a semi-axis is infinite.
    """
    return any(np.isinf(e.semi_axes).any() for e in ells.values())


def ellipsoids_at(robot, q, kinds, task):
    """The ellipsoids of each kind at the poses ``q`` (:func:`scara.manipulability.ellipsoid`).

    Parameters
    ----------
    robot : scara.Scara
        The robot.
    q : array_like, (4,) or (k, 4)
        Joint positions, rad and m.
    kinds : sequence of str
        Kinds wanted.
    task : {"xyz", "xy"}
        Task of the Jacobian.

    Returns
    -------
    dict
        Kind -> :class:`scara.manipulability.Ellipsoid`.
    """
    return {k: ellipsoid(robot, q, k, task) for k in kinds}


def equal_3d(ax, lo, hi, zoom=1.0):
    """Limits ``lo`` to ``hi`` on a 3D axes with equal scales, labelled in metres.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        The axes.
    lo, hi : (3,) array_like
        Lower and upper corners of the view, m.
    zoom : float
        Box zoom.
    """
    from matplotlib.ticker import MaxNLocator

    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(np.asarray(hi) - np.asarray(lo), zoom=zoom)
    label_axes_3d(ax)
    ax.zaxis.set_major_locator(MaxNLocator(3))  # a short vertical axis: few ticks, none overlapping


def label_axes_3d(ax, fontsize=None, labelpad=7.0, ticks=None):
    """Label a 3D axes ``x [m]``, ``y [m]``, ``z [m]``, every label read upright and set off its ticks.

    mplot3d turns the z label with its axis, so from some views it reads upside down ("[m] z"); here
    it stays at 90 degrees, read bottom to top like any vertical label. The labels sit ``labelpad``
    points beyond the tick labels.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        The axes.
    fontsize : float, optional
        Labels' size, pt (default :data:`scara.viz.style.SMALL_FONT`).
    labelpad : float
        Gap between tick labels and axis label, pt.
    ticks : float, optional
        Tick labels' size, pt (default :data:`scara.viz.style.TICK_FONT`).
    """
    fontsize = style.SMALL_FONT if fontsize is None else fontsize
    ax.set_xlabel("x [m]", fontsize=fontsize, labelpad=labelpad)
    ax.set_ylabel("y [m]", fontsize=fontsize, labelpad=labelpad)
    ax.zaxis.set_rotate_label(False)
    ax.set_zlabel("z [m]", fontsize=fontsize, labelpad=labelpad, rotation=90)
    ax.tick_params(labelsize=style.TICK_FONT if ticks is None else ticks, pad=1.0)


def pose_bounds(robot, q, pad=0.2, floor=0.3, top=0.85):
    """Corners of a view holding the base and every end-effector position of the poses ``q``.

    Parameters
    ----------
    robot : scara.Scara
        The robot.
    q : array_like, (..., 4)
        Joint positions, rad and m.
    pad : float
        Margin around the points in x and y, m.
    floor, top : float
        Bottom and top of the view, m.

    Returns
    -------
    lo, hi : (3,) ndarray
        Lower and upper corners, m.
    """
    p = robot.fkine(q)[..., :3, 3].reshape(-1, 3)
    lo = np.array([min(p[:, 0].min(), 0.0) - pad, min(p[:, 1].min(), 0.0) - pad, floor])
    hi = np.array([p[:, 0].max() + pad, p[:, 1].max() + pad, top])
    return lo, hi


def video_font(dpi):
    """Font size (pt) of a video's text: the book's small font, or larger so that it shows at 11 px.

    A video is shown at its own pixel size, so ``f`` pt at ``dpi`` show ``f * dpi / 72`` px.

    Parameters
    ----------
    dpi : float
        The video's resolution, dots per inch.

    Returns
    -------
    float
        Points.
    """
    return max(style.SMALL_FONT, 11.0 * 72.0 / float(dpi))
