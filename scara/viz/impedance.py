"""Figures of impedance control (report section 8.1): the contact force, the video, the live figure, a slider.

Draws what :mod:`scara.experiments.interaction` returns; computes nothing a test should check. The
joints of the animation are coloured by the magnitude of their torque with ``cividis``, a sequential
colormap readable with the common colour-vision deficiencies (dark blue for little, yellow for much;
no green-to-red scale).
"""

import numpy as np

from .. import study
from ..sim.metrics import torque_levels
from . import style
from .blitting import steady_limits
from .gain_sliders import decimate, gain_slider, impedance_sliders

__all__ = [
    "TORQUE_CMAP", "VIDEO_CONTROLS", "plot_contact_force", "impedance_animation", "impedance_live", "stiffness_slider",
]

TORQUE_CMAP = "cividis"
"""Colormap of the joints' torque magnitude (sequential, colour-blind safe)."""

VIDEO_CONTROLS = 0.13
"""Fraction of a video's height at its bottom left empty: the player's controls cover it while paused."""


def plot_contact_force(result, tlim=None, prediction=None, figsize=None):
    """Magnitude of the contact force over time (report Fig. 15).

    Parameters
    ----------
    result : SimResult
        With ``extras["f_e"]``.
    tlim : (float, float), optional
        Time window, s (Fig. 15b: the first 3 s).
    prediction : (t, f) arrays, optional
        A model's force to lay over it (dashed).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        One axes: ``|f_e|`` of each run over time.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.36), layout="constrained")
    ax.plot(result.t, np.linalg.norm(result.extras["f_e"], axis=1), color=style.CONTROLLER_COLORS["impedance"],
            label="simulation")
    if prediction is not None:
        ax.plot(*prediction, "--", color=style.REFERENCE_COLOR, lw=1.0, label="second-order prediction")
        ax.legend(fontsize=style.SMALL_FONT)
    ax.set(xlabel="t [s]", ylabel=r"$\|f_e\|$ [N]")
    if tlim is not None:
        ax.set_xlim(*tlim)
        inside = (result.t >= tlim[0]) & (result.t <= tlim[1])
        ax.set_ylim(-0.05 * _peak(result, inside), 1.1 * _peak(result, inside))
    ax.grid(True, alpha=0.3)
    return fig


def _peak(result, mask):
    return max(float(np.linalg.norm(result.extras["f_e"][mask], axis=1).max()), 1.0)


def _plane_patch(ax, plane, x0, x1, y0, y1):
    """The plane as a transparent quadrilateral over the rectangle ``[x0, x1] x [y0, y1]`` (``n_z`` != 0)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    p, n = np.asarray(plane.point), np.asarray(plane.normal)
    corners = []
    for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
        corners.append((x, y, p[2] - (n[0] * (x - p[0]) + n[1] * (y - p[1])) / n[2]))
    poly = Poly3DCollection([corners], alpha=0.18, facecolor=style.ACCENT_COLOR, edgecolor=style.ACCENT_COLOR)
    ax.add_collection3d(poly)
    return poly


def _joint_points(robot, q, arm_height=0.8):
    from .robot import robot_geometry

    g = robot_geometry(robot, q, arm_height=arm_height)
    return np.array([g["shoulder"], g["elbow"], g["wrist"], g["ee"]])


def impedance_animation(result, plane, every=0.4, fps=8, figsize=None):
    """The robot on the path under impedance control with the plane and the contact force (report's video).

    Parameters
    ----------
    result : SimResult
        An :func:`~scara.experiments.interaction.impedance_control` run.
    plane : scara.sim.contact.Plane
    every : float
        Time between frames, s.
    fps : int
        Frames per second of the video.
    figsize : (float, float), optional

    Returns
    -------
    IPython.display.HTML
        The video (:func:`scara.viz.animation.to_html`).
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from ..robot import Scara
    from .animation import to_html
    from .robot import draw_robot, update_robot

    robot = Scara()
    step = max(1, int(round(every / result.dt)))
    frames = np.arange(0, len(result.t), step)
    tau = torque_levels(result)
    f = np.linalg.norm(result.extras["f_e"], axis=1)
    fig = plt.figure(figsize=figsize or style.figsize(0.6), layout="constrained")
    fig.get_layout_engine().set(rect=(0, VIDEO_CONTROLS, 1, 1 - VIDEO_CONTROLS))
    grid = fig.add_gridspec(1, 2, width_ratios=[1.7, 1])  # the robot's panel the larger: it is the video
    ax = fig.add_subplot(grid[0], projection="3d")
    af = fig.add_subplot(grid[1])
    thin = slice(None, None, max(1, len(result.t) // 600))
    ax.plot(*result.x_d[thin, :3].T, color=style.DESIRED_COLOR, lw=1.5, label="path $x_d$")
    _plane_patch(ax, plane, 0.1, 0.9, -0.6, 0.7)
    arm = draw_robot(ax, robot, result.q[0], floor=0.3)
    arm["joints"].set_visible(False)  # the torque-coloured markers below take their place
    pts = _joint_points(robot, result.q[0])
    joints = ax.scatter(*pts.T, c=tau[0], cmap=TORQUE_CMAP, vmin=0, vmax=1, s=90, depthshade=False, zorder=10,
                        edgecolors=style.ROBOT_COLOR)
    fig.colorbar(joints, ax=ax, shrink=0.5, location="bottom", pad=0.02,
                 label=r"joint torque $|\tau_i| / \max_t|\tau_i|$")
    ax.set(xlim=(0, 0.9), ylim=(-0.6, 0.7), zlim=(0.3, 0.9), xlabel="x [m]", ylabel="y [m]", zlabel="z [m]",
           xticks=(0, 0.4, 0.8), yticks=(-0.5, 0, 0.5), zticks=(0.4, 0.6, 0.8))  # few labels: faster frames
    ax.view_init(elev=18, azim=-60)
    ax.legend(loc="upper left", fontsize=style.SMALL_FONT, frameon=False)
    af.plot(result.t[thin], f[thin], color="0.7", lw=1.0, label="the whole run")
    (line,) = af.plot([], [], color=style.CONTROLLER_COLORS["impedance"], label="up to now")
    af.set(xlabel="t [s]", ylabel=r"$\|f_e\|$ [N]", xlim=(0, result.t[-1]), ylim=(0, 1.25 * max(f.max(), 1.0)))
    af.legend(loc="upper right", fontsize=style.SMALL_FONT, frameon=False)
    fig.canvas.draw()
    fig.set_layout_engine("none")  # laid out once; the frames keep it

    def frame(k):
        update_robot(arm, robot, result.q[k])
        p = _joint_points(robot, result.q[k])
        joints._offsets3d = (p[:, 0], p[:, 1], p[:, 2])
        joints.set_array(tau[k])
        line.set_data(result.t[: k + 1 : thin.step], f[: k + 1 : thin.step])
        return []

    anim = FuncAnimation(fig, frame, frames=frames, interval=1000 / fps, blit=False)
    return to_html(anim, fps=fps, fig=fig)


def impedance_live(duration=20.0):
    """Live impedance control along the path: ``M_d``, ``K_D``, ``K_P``, the plane's stiffness and height.

    Parameters
    ----------
    duration : float
        Simulated time, s (the path's two contacts with the book's plate fall in its first 20 s; the
        last 10 s of the 30 s path are free motion, whose simulation would only delay each repaint).

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.live_figure`.
    """
    from ..experiments import interaction as fc
    from .widgets import live_figure

    p = fc.make_plane()
    controls = {
        **impedance_sliders(K_P_min=100.0),
        "K_e": gain_slider("log", "K_e [N/m]", p.stiffness, 500.0, 100000.0),
        "height": gain_slider("lin", "plane z [m]", p.point[2], 0.45, 0.66, 0.005),
    }

    def compute(M_d, K_D, K_P, K_e, height):
        point = (p.point[0], p.point[1], height)
        r = fc.impedance_control(M_d=M_d, K_D=K_D, K_P=K_P, K_e=K_e, plane_point=point, duration=duration)
        return decimate(r.t, np.linalg.norm(r.extras["f_e"], axis=1))

    def draw(fig, res):
        ax = fig.subplots()
        (line,) = ax.plot(*res, color=style.CONTROLLER_COLORS["impedance"])
        ax.set(xlabel="t [s]", ylabel=r"$\|f_e\|$ [N]")
        ax.grid(True, alpha=0.3)
        update((ax, line), res)  # the first view is the one later runs keep
        return ax, line

    def update(artists, res):
        ax, line = artists
        line.set_data(*res)
        # the view kept while the curve fills half of it (a blit, and a scale to compare against)
        steady_limits(ax, 0.0, max(float(res[1].max()), 1.0), slack=0.5)

    return live_figure(compute, draw, update, controls, title="impedance control: contact force")


def stiffness_slider(values=(1000.0, 2000.0, 5000.0, 10000.0, 20000.0, 50000.0), duration=1.0):
    """Static slider over the plane's stiffness: the first contact under impedance control, with its model.

    Parameters
    ----------
    values : sequence of float
        Stiffnesses ``K_e``, N/m.
    duration : float
        Time shown, s.

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.static_slider`.
    """
    from ..control import impedance
    from ..experiments import interaction as fc
    from .widgets import static_slider

    runs = dict(zip(values, study.run_many(fc.impedance_control, [{"K_e": float(k)} for k in values],
                                           fixed={"duration": duration})))

    def draw(K_e):
        r = runs[K_e]
        pred = impedance.predicted_contact_force(r.t, plane=fc.make_plane(K_e=K_e))
        fig = plot_contact_force(r, prediction=(r.t, pred))
        fig.axes[0].set_ylim(0, 14.0)
        fig.axes[0].set_title(f"$K_e$ = {K_e:g} N/m")
        return fig

    return static_slider(values, draw, description="K_e [N/m]", fmt="{:g}")
