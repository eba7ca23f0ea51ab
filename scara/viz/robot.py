"""Drawing the SCARA with matplotlib: a 3D view, a top view, and the reach of the arm.

The drawing is simple line and marker art. Joint 1 sits at the origin; link 1 goes from there to
the elbow ``a1 (cos theta1, sin theta1)``, link 2 from the elbow to the wrist, both at a fixed drawing
height ``arm_height`` (the real arm's height is not part of the kinematic model, only ``d3`` is).
The quill hangs from the wrist down to the end-effector at ``(x, y, d3) = robot.fkine(q)[:3, 3]``,
and a short arrow along the end-effector frame's x axis shows the angle ``phi`` about ``z0``.

Every drawing function returns its artists in a dict, so that :func:`update_robot` can move the
same artists to a new configuration (one call per animation frame).
"""

import numpy as np

from . import style

__all__ = ["robot_geometry", "draw_robot", "draw_robot_top", "update_robot", "workspace_circle"]


def robot_geometry(robot, q, arm_height=0.8, frame_length=0.1, floor=0.0):
    """Key points of the drawn robot at one configuration.

    Parameters
    ----------
    robot : scara.Scara
    q : array_like, shape (4,)
        Joint positions ``[theta1, theta2, d3, theta4]`` (rad, rad, m, rad).
    arm_height : float
        Height at which links 1 and 2 are drawn, m.
    frame_length : float
        Length of the arrow along the end-effector's x axis, m.
    floor : float
        Height at which the base column starts, m.

    Returns
    -------
    dict of ndarray, each of shape (3,)
        ``base`` (the foot of the base column, at ``floor``), ``shoulder`` (joint 1 at arm height), ``elbow``, ``wrist``
        (both at arm height), ``ee`` (the end-effector position) and ``tip`` (the end of the
        x-axis arrow), m.
    """
    q = np.asarray(q, dtype=float)
    T = robot.fkine(q)
    ee = T[:3, 3]
    a1 = robot.params.a1
    return {
        "base": np.array([0.0, 0.0, floor]),
        "shoulder": np.array([0.0, 0.0, arm_height]),
        "elbow": np.array([a1 * np.cos(q[0]), a1 * np.sin(q[0]), arm_height]),
        "wrist": np.array([ee[0], ee[1], arm_height]),
        "ee": ee,
        "tip": ee + frame_length * T[:3, 0],
    }


def _columns(*points):
    return np.array(points).T


def _segments_3d(g):
    """Coordinates (3, k) of each drawn part, from :func:`robot_geometry`."""
    return {
        "base": _columns(g["base"], g["shoulder"]),
        "links": _columns(g["shoulder"], g["elbow"], g["wrist"]),
        "joints": _columns(g["shoulder"], g["elbow"], g["wrist"]),
        "quill": _columns(g["wrist"], g["ee"]),
        "ee": _columns(g["ee"]),
        "frame": _columns(g["ee"], g["tip"]),
    }


def _segments_top(g):
    """Coordinates (2, k) of each part seen from above (x-y)."""
    return {
        "links": _columns(g["shoulder"], g["elbow"], g["wrist"])[:2],
        "joints": _columns(g["shoulder"], g["elbow"], g["wrist"])[:2],
        "ee": _columns(g["ee"])[:2],
        "frame": _columns(g["ee"], g["tip"])[:2],
    }


def draw_robot(ax, robot, q, arm_height=0.8, floor=0.0, color=style.ROBOT_COLOR, quill_color="0.35", base_color="0.25",
               frame_color=style.ACCENT_COLOR, ee_color="k", frame_length=0.1, linewidth=4.0, alpha=1.0, zorder=5):
    """Draw the robot on a 3D axis.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
    robot : scara.Scara
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    arm_height : float
        Height of links 1 and 2 in the drawing, m (default 0.8 m, above the report's path).
    floor : float
        Height at which the base column starts, m (raise it to zoom a 3D view onto the workspace).
    color, quill_color, base_color, frame_color, ee_color : matplotlib colours
        Colours of the links, the quill, the base column, the x-axis arrow and the end-effector marker.
    frame_length : float
        Length of the x-axis arrow, m.
    linewidth : float
        Width of the links, points (the other parts scale with it).
    alpha : float
        Opacity of every part (e.g. 0.3 for a ghost of a past configuration).
    zorder : float

    Returns
    -------
    dict
        ``{"base", "links", "joints", "quill", "ee", "frame"}``: the ``Line3D`` artists, plus the
        drawing settings :func:`update_robot` needs.
    """
    parts = _segments_3d(robot_geometry(robot, q, arm_height, frame_length, floor))
    style = {
        "base": dict(color=base_color, lw=1.5 * linewidth, solid_capstyle="butt"),
        "links": dict(color=color, lw=linewidth, solid_capstyle="round"),
        "joints": dict(ls="none", marker="o", ms=1.6 * linewidth, mfc="w", mec=color, mew=1.5),
        "quill": dict(color=quill_color, lw=0.6 * linewidth),
        "ee": dict(ls="none", marker="o", ms=1.4 * linewidth, color=ee_color),
        "frame": dict(color=frame_color, lw=0.5 * linewidth),
    }
    artists = {}
    for name, xyz in parts.items():
        (artists[name],) = ax.plot(*xyz, alpha=alpha, zorder=zorder, **style[name])
    artists["_view"] = "3d"
    artists["_settings"] = dict(arm_height=arm_height, frame_length=frame_length, floor=floor)
    return artists


def draw_robot_top(ax, robot, q, color=style.ROBOT_COLOR, frame_color=style.ACCENT_COLOR, ee_color="k",
                   frame_length=0.1, linewidth=4.0, alpha=1.0, zorder=5):
    """Draw the robot seen from above (x-y plane) on a 2D axis.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    robot : scara.Scara
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    color, frame_color, ee_color : matplotlib colours
        Colours of the links, the x-axis arrow and the end-effector marker.
    frame_length : float
        Length of the x-axis arrow, m.
    linewidth : float
        Width of the links, points.
    alpha : float
        Opacity of every part.
    zorder : float

    Returns
    -------
    dict
        ``{"links", "joints", "ee", "frame"}``: the ``Line2D`` artists, plus the drawing settings
        :func:`update_robot` needs.
    """
    parts = _segments_top(robot_geometry(robot, q, frame_length=frame_length))
    style = {
        "links": dict(color=color, lw=linewidth, solid_capstyle="round"),
        "joints": dict(ls="none", marker="o", ms=1.6 * linewidth, mfc="w", mec=color, mew=1.5),
        "ee": dict(ls="none", marker="o", ms=1.4 * linewidth, color=ee_color),
        "frame": dict(color=frame_color, lw=0.5 * linewidth),
    }
    artists = {}
    for name, xy in parts.items():
        (artists[name],) = ax.plot(*xy, alpha=alpha, zorder=zorder + (1 if name == "ee" else 0), **style[name])
    artists["_view"] = "top"
    artists["_settings"] = dict(arm_height=0.0, frame_length=frame_length, floor=0.0)
    return artists


def update_robot(artists, robot, q):
    """Move a drawn robot (from :func:`draw_robot` or :func:`draw_robot_top`) to configuration ``q``.

    Parameters
    ----------
    artists : dict
        As returned by the drawing function.
    robot : scara.Scara
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).

    Returns
    -------
    list
        The updated artists (for ``FuncAnimation(blit=True)``).
    """
    g = robot_geometry(robot, q, **artists["_settings"])
    if artists["_view"] == "3d":
        parts = _segments_3d(g)
        for name, xyz in parts.items():
            artists[name].set_data_3d(*xyz)
    else:
        parts = _segments_top(g)
        for name, xy in parts.items():
            artists[name].set_data(*xy)
    return [artists[name] for name in parts]


def workspace_circle(ax, robot, z=None, color="0.6", linestyle="--", linewidth=1.0, n=361, **kwargs):
    """Outline of the arm's horizontal reach, the annulus ``r_min <= sqrt(x^2 + y^2) <= r_max``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or Axes3D
    robot : scara.Scara
        Gives ``robot.reach = (r_min, r_max)``, m.
    z : float, optional
        On a 3D axis, the height at which to draw the outline, m (default 0).
    color, linestyle, linewidth : matplotlib line properties
    n : int
        Points per circle.
    **kwargs
        Passed on to ``ax.plot``.

    Returns
    -------
    list of Line2D or Line3D
        The outer circle, and the inner one when ``r_min > 0``.
    """
    angle = np.linspace(0.0, 2.0 * np.pi, n)
    three_d = hasattr(ax, "get_zlim")
    lines = []
    for r in robot.reach:
        if r <= 0:
            continue
        xy = [r * np.cos(angle), r * np.sin(angle)]
        if three_d:
            xy.append(np.full(n, 0.0 if z is None else z))
        (line,) = ax.plot(*xy, color=color, ls=linestyle, lw=linewidth, **kwargs)
        lines.append(line)
    return lines
