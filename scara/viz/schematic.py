"""A labelled drawing of the SCARA, computed from the model (the book's stand-in for the report's Fig. 1).

:func:`robot_schematic` draws the arm at one configuration in two views: from above, with the base
frame, the link lengths ``a1``, ``a2`` and the angles ``theta1``, ``theta2``, ``theta4`` marked; and
from the side (the vertical plane through the base and the wrist), with the base column, the arm, the
quill, the stroke ``d3`` and gravity. The arm is drawn by :mod:`scara.viz.robot` from
``robot.fkine``, so the drawing follows the model's geometry.

The figure is 7 in wide at 100 dpi (700 px), shown at most at the book's 688 px column; every text
is at least :data:`MIN_FONT_PT` points, about 11 px on the page.
"""

import numpy as np

from .robot import draw_robot_top, robot_geometry

__all__ = ["DPI", "FIGSIZE", "MIN_FONT_PT", "robot_schematic"]

FIGSIZE = (7.0, 3.4)
"""Size of the figure, inches."""
DPI = 100
"""Resolution of the figure, dots per inch."""
MIN_FONT_PT = 9.0
"""Smallest font size used, points."""
LABEL_PT = 11.0

ARM_COLOR = "#4d4d4d"
ANGLE_COLOR = "#d55e00"  # vermilion (Okabe-Ito), told apart from the blue by colour-blind readers
LENGTH_COLOR = "#0072b2"  # blue (Okabe-Ito)
FRAME_COLOR = "black"


def _arc(ax, centre, radius, start, end, label, label_radius=None):
    """Angle mark from direction ``start`` to ``end`` (rad) about ``centre``, with an arrow head."""
    t = np.linspace(start, end, 40)
    x, y = centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t)
    ax.plot(x[:-1], y[:-1], color=ANGLE_COLOR, lw=1.3)
    ax.annotate(
        "",
        xy=(x[-1], y[-1]),
        xytext=(x[-4], y[-4]),
        arrowprops={"arrowstyle": "-|>", "color": ANGLE_COLOR, "lw": 1.3, "mutation_scale": 10},
    )
    mid = 0.5 * (start + end)
    r = label_radius if label_radius is not None else radius + 0.07
    ax.text(
        centre[0] + r * np.cos(mid),
        centre[1] + r * np.sin(mid),
        label,
        color=ANGLE_COLOR,
        fontsize=LABEL_PT,
        ha="center",
        va="center",
    )


def _dashed(ax, p, direction, length):
    ax.plot(
        [p[0], p[0] + length * np.cos(direction)],
        [p[1], p[1] + length * np.sin(direction)],
        color="0.55",
        lw=0.9,
        ls="--",
    )


def _length(ax, p0, p1, label, offset):
    """Dimension line parallel to p0-p1, shifted by ``offset`` (m) to its left, labelled at the middle."""
    p0, p1 = np.asarray(p0[:2]), np.asarray(p1[:2])
    d = (p1 - p0) / np.linalg.norm(p1 - p0)
    n = np.array([-d[1], d[0]])
    a, b = p0 + offset * n, p1 + offset * n
    ax.annotate("", xy=b, xytext=a, arrowprops={"arrowstyle": "<->", "color": LENGTH_COLOR, "lw": 1.1})
    m = 0.5 * (a + b) + 0.06 * np.sign(offset) * n
    ax.text(*m, label, color=LENGTH_COLOR, fontsize=LABEL_PT, ha="center", va="center")


def _axes_arrows(ax, origin, angle, names, length=0.16):
    for k, name in enumerate(names):
        a = angle + k * np.pi / 2
        tip = origin + length * np.array([np.cos(a), np.sin(a)])
        ax.annotate("", xy=tip, xytext=origin, arrowprops={"arrowstyle": "-|>", "color": FRAME_COLOR, "lw": 1.1})
        ax.text(
            *(origin + (length + 0.06) * np.array([np.cos(a), np.sin(a)])),
            name,
            fontsize=LABEL_PT - 1,
            ha="center",
            va="center",
        )


def robot_schematic(robot, q=(0.55, 0.9, 0.3, 0.7), arm_height=0.8):
    """Two labelled views of the SCARA at configuration ``q``: from above and from the side.

    Parameters
    ----------
    robot : scara.Scara
    q : array_like, shape (4,)
        Joint positions ``[theta1, theta2, d3, theta4]`` (rad, rad, m, rad); the default shows every
        angle clearly positive and the quill part-way up.
    arm_height : float
        Height at which links 1 and 2 are drawn in the side view, m (the model does not fix it).

    Returns
    -------
    matplotlib.figure.Figure
        Size :data:`FIGSIZE` at :data:`DPI`; no text below :data:`MIN_FONT_PT` points.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not four finite numbers.
    """
    import matplotlib.pyplot as plt

    from ..errors import ScaraValueError

    q = np.asarray(q, dtype=float)
    if q.shape != (4,) or not np.all(np.isfinite(q)):
        raise ScaraValueError(f"q must be four finite joint positions, got {q!r}")
    g = robot_geometry(robot, q, arm_height=arm_height)
    fig, (top, side) = plt.subplots(1, 2, figsize=FIGSIZE, dpi=DPI, gridspec_kw={"width_ratios": [1.25, 1]})
    _top_view(top, robot, q, g)
    _side_view(side, g, arm_height)
    fig.tight_layout()
    return fig


def _top_view(top, robot, q, g):
    """The view from above: the arm, the base and tool frames, the joint angles and the link lengths."""
    phi = q[0] + q[1] + q[3]
    draw_robot_top(top, robot, q, color=ARM_COLOR, frame_color=FRAME_COLOR, frame_length=0.0, linewidth=5.0)
    o, elbow, wrist = np.zeros(2), g["elbow"][:2], g["wrist"][:2]
    _axes_arrows(top, o, 0.0, ["$x_0$", "$y_0$"], length=0.22)
    _dashed(top, elbow, q[0], 0.3)
    _dashed(top, wrist, q[0] + q[1], 0.32)
    _arc(top, o, 0.36, 0.0, q[0], r"$\theta_1$", label_radius=0.46)
    _arc(top, elbow, 0.15, q[0], q[0] + q[1], r"$\theta_2$", label_radius=0.25)
    _arc(top, wrist, 0.22, q[0] + q[1], phi, r"$\theta_4$", label_radius=0.31)
    _axes_arrows(top, wrist, phi, ["$x_4$", "$y_4$"], length=0.16)
    _length(top, o, elbow, "$a_1$", 0.09)
    _length(top, elbow, wrist, "$a_2$", 0.09)
    top.set_title("seen from above", fontsize=LABEL_PT)
    top.set_aspect("equal")
    top.set_xlim(-0.3, 1.05)
    top.set_ylim(-0.15, 1.15)
    top.axis("off")


def _side_view(side, g, arm_height):
    """The vertical plane through the base axis and the wrist: column, arm, quill, ``d_3`` and gravity."""
    wrist = g["wrist"][:2]
    r_w = np.hypot(*wrist)
    z_ee = g["ee"][2]
    side.plot([0, 0], [0, arm_height], color="0.25", lw=7, solid_capstyle="butt")
    side.plot([0, r_w], [arm_height, arm_height], color=ARM_COLOR, lw=5, solid_capstyle="round")
    side.plot([r_w, r_w], [z_ee, arm_height + 0.08], color="0.35", lw=3)
    side.plot([0, r_w], [arm_height, arm_height], ls="none", marker="o", ms=7, mfc="w", mec=ARM_COLOR, mew=1.5)
    side.plot([r_w], [z_ee], "o", color="k", ms=6)
    side.plot([-0.2, r_w + 0.3], [0, 0], color="0.3", lw=1)
    side.annotate(
        "", xy=(-0.12, 0.3), xytext=(-0.12, 0.0), arrowprops={"arrowstyle": "-|>", "color": FRAME_COLOR, "lw": 1.1}
    )
    side.text(-0.12, 0.36, "$z_0$", fontsize=LABEL_PT - 1, ha="center", va="bottom")
    side.annotate(
        "",
        xy=(r_w + 0.14, z_ee),
        xytext=(r_w + 0.14, 0.0),
        arrowprops={"arrowstyle": "<->", "color": LENGTH_COLOR, "lw": 1.1},
    )
    side.text(r_w + 0.19, 0.5 * z_ee, "$d_3$", color=LENGTH_COLOR, fontsize=LABEL_PT, va="center")
    side.annotate(
        "", xy=(0.3 * r_w, 0.25), xytext=(0.3 * r_w, 0.55), arrowprops={"arrowstyle": "-|>", "color": "0.4", "lw": 1.1}
    )
    side.text(0.3 * r_w + 0.04, 0.4, "$g$", color="0.4", fontsize=LABEL_PT, va="center")
    side.text(r_w - 0.05, z_ee, "end-effector", fontsize=MIN_FONT_PT, ha="right", va="center")
    side.text(0.03, arm_height + 0.05, "joints 1, 2", fontsize=MIN_FONT_PT, ha="left", va="bottom")
    side.text(
        r_w - 0.03, arm_height + 0.1, "quill (joint 3)\nwrist (joint 4)", fontsize=MIN_FONT_PT, ha="right", va="bottom"
    )
    side.set_title("seen from the side", fontsize=LABEL_PT)
    side.set_aspect("equal")
    side.set_xlim(-0.25, r_w + 0.35)
    side.set_ylim(-0.05, arm_height + 0.35)
    side.axis("off")
