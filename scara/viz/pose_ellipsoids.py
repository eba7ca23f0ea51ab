"""One pose's manipulability ellipsoids, in 3D and from above, with their semi-axes: a figure, a live widget
and a precomputed slider.

The numbers come from :func:`scara.manipulability.ellipsoid`; the geometry, scales and legends from
:mod:`scara.viz.ellipses`; the views over many poses and the animations are in
:mod:`scara.viz.manipulability`.
"""

import numpy as np

from ..manipulability import KINDS, ellipsoid
from . import style
from .ellipses import (
    any_unbounded,
    draw_3d_ellipsoids,
    draw_top_ellipses,
    ellipsoids_at,
    equal_3d,
    legend_handles,
    merged_scales,
    update_top_ellipses,
)
from .manipulability import plot_ellipsoids_top

style.apply()

__all__ = ["POSE_SCALES", "STATIC_SCALES", "pose_figure", "pose_live", "pose_static_slider"]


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
"""Drawing scales of the single-pose views (the whole workspace is shown, so larger than
:data:`~scara.viz.ellipses.SCALES`)."""


def _draw_pose(fig, pose):
    """The robot and its ellipsoids in 3D (left) and from above (right); returns the artists to update."""
    from .robot import draw_robot, draw_robot_top, workspace_circle

    robot, q, kinds, scales, clip = pose
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    lim = 1.2
    equal_3d(ax3, (-lim, -lim, 0.0), (lim, lim, 1.0))
    ax3.locator_params(nbins=4)  # fewer ticks: the 3D axes dominate a redraw
    workspace_circle(ax2, robot)
    ax2.set(xlim=(-lim, lim), ylim=(-lim, lim), xlabel="x [m]", ylabel="y [m]")
    ax2.set_aspect("equal")
    ax2.grid(alpha=0.3)
    ells = ellipsoids_at(robot, q[None], kinds, "xy")
    arts = {
        "axes": (ax3, ax2), "title": fig.suptitle("", fontsize=style.SMALL_FONT), "surfaces": [],
        "robot3": draw_robot(ax3, robot, q, arm_height=0.8, floor=0.0, linewidth=2.5, frame_length=0.05),
        "robot2": draw_robot_top(ax2, robot, q, linewidth=2.5, frame_length=0.05),
        "top": draw_top_ellipses(ax2, ells, 0, scales, clip),
    }
    _update_pose(arts, pose)
    return arts


def _update_pose(arts, pose):
    """Move the robots, redraw the 3D wireframes, update the top-view ellipses, legend and title in place."""
    from .robot import update_robot

    robot, q, kinds, scales, clip = pose
    ax3, ax2 = arts["axes"]
    update_robot(arts["robot3"], robot, q)
    update_robot(arts["robot2"], robot, q)
    for a in arts["surfaces"]:
        a.remove()
    ells3 = ellipsoids_at(robot, q[None], kinds, "xyz")
    arts["surfaces"] = draw_3d_ellipsoids(ax3, ells3, 0, scales, clip)
    ells = ellipsoids_at(robot, q[None], kinds, "xy")
    update_top_ellipses(arts["top"], ells, 0, scales, clip)
    handles = legend_handles(kinds, scales, any_unbounded(ells), clip)
    ax2.legend(handles=handles, fontsize=style.SMALL_FONT, loc="lower left")
    arts["title"].set_text("semi-axes, 3D (per unit-norm joint vector):  " + _semi_axes_text(robot, q, kinds, "xyz"))


def pose_figure(robot, q, kinds=KINDS, scales=None, clip=0.25, figsize=None):
    """One pose: the three ellipsoids in 3D (left) and from above (right), semi-axes in the title.

    Parameters
    ----------
    robot : scara.Scara
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    kinds : sequence of {"velocity", "force", "dynamic"}
        Ellipsoids drawn.
    clip : float
        Drawn half-length of an unbounded force axis, m.
    scales : dict, optional
        Drawing scales; missing kinds take :data:`POSE_SCALES`.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=figsize or style.figsize(0.5), layout="constrained")
    _draw_pose(fig, (robot, np.asarray(q, float), kinds, merged_scales({**POSE_SCALES, **(scales or {})}), clip))
    return fig


def pose_live(robot=None, kinds=KINDS, scales=None, clip=0.25):
    """Live widget: sliders for ``theta1``, ``theta2`` (rad) and ``d3`` (m) redraw :func:`pose_figure`'s views.

    Needs a running kernel (use :func:`pose_static_slider` on a static page).

    Parameters
    ----------
    robot : scara.Scara, optional
        Default: the book's robot.
    kinds : sequence of {"velocity", "force", "dynamic"}
        Ellipsoids drawn.
    clip : float
        Drawn half-length of an unbounded force axis, m.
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
    scales = merged_scales({**POSE_SCALES, **(scales or {})})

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
                       scales=None, clip=0.25, dpi=style.DPI, initial=4):
    """Precomputed slider over ``theta2``: the top view of the three ellipses, semi-axes in the title.

    Works on a static page (images in an ipywidgets ``Stack`` linked in the browser).

    Parameters
    ----------
    robot : scara.Scara, optional
    values : sequence of float
        Values of ``theta2``, rad (default 9 from 0, stretched, to pi, folded).
    theta1, d3 : float
        The fixed joint positions, rad and m.
    kinds : sequence of {"velocity", "force", "dynamic"}
        Ellipsoids drawn.
    clip : float
        Drawn half-length of an unbounded force axis, m.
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
        fig, ax = plt.subplots(figsize=(5.5, 5.2), dpi=dpi)
        q = [theta1, theta2, d3, 0.0]
        plot_ellipsoids_top(robot, q, kinds, scales, clip, ax=ax, xlim=xlim, ylim=ylim, robot_alpha=1.0)
        semi = _semi_axes_text(robot, q, kinds)
        ax.set_title(f"θ2 = {np.degrees(theta2):.1f}°, semi-axes\n{semi}", fontsize=style.FONT)
        return fig

    # the slider shows degrees; draw() receives the value in radians
    labels = [f"{np.degrees(v):.1f}" for v in values]
    by_label = dict(zip(labels, values))
    return static_slider(labels, lambda lab: draw(by_label[lab]), description="θ2 [deg]", dpi=dpi, initial=initial)
