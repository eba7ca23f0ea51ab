"""Figures of the force-control chapter (report section 8): contact forces, the video, widgets, the drag.

Draws what :mod:`scara.experiments.interaction` returns; computes nothing a test should check. The
joints of the animations are coloured by the magnitude of their torque with ``cividis``, a sequential
colormap readable with the common colour-vision deficiencies (dark blue for little, yellow for much;
no green-to-red scale).
"""

import time

import numpy as np

from . import style
from .timeseries import as_list, result_colors, result_labels

__all__ = [
    "TORQUE_CMAP", "plot_contact_force", "plot_force_tracking", "plot_free_directions", "impedance_animation",
    "drag_animation", "impedance_live", "force_live", "stiffness_slider", "integral_gain_slider", "drag_live",
    "TipDragFigure",
]

TORQUE_CMAP = "cividis"
"""Colormap of the joints' torque magnitude (sequential, colour-blind safe)."""


def _fz(result):
    return result.extras["f_e"][:, 2]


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


def plot_force_tracking(results, labels=None, f_d=40.0, tlim=None, predictions=None, figsize=None):
    """Force along ``z0`` against its reference (report Figs. 16-18).

    Parameters
    ----------
    results : SimResult or list of SimResult
    labels : list of str, optional
    f_d : float
        The reference, N (a dotted line).
    tlim : (float, float), optional
        Time window, s.
    predictions : list of (t, f) or None, optional
        One linear prediction per result (dashed, black), or None.
    figsize : (float, float), optional
    """
    import matplotlib.pyplot as plt

    results = as_list(results)
    labels = result_labels(results, labels)
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.36), layout="constrained")
    ax.axhline(f_d, color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label=f"$f_d$ = {f_d:g} N")
    for i, (r, lab, c) in enumerate(zip(results, labels, result_colors(results))):
        ax.plot(r.t, _fz(r), color=c, label=lab)
        if predictions is not None and predictions[i] is not None:
            ax.plot(*predictions[i], "--", color=style.REFERENCE_COLOR, lw=0.9,
                    label="python-control step response" if i == 0 else None)
    ax.set(xlabel="t [s]", ylabel=r"$f_{e,z}$ [N]")
    if tlim is not None:
        ax.set_xlim(*tlim)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=style.SMALL_FONT, loc="lower right")
    return fig


def plot_free_directions(results, labels=None, figsize=None):
    """``x(t)`` and ``y(t)`` of force-controlled runs against the path (report footnote 2).

    Parameters
    ----------
    results : SimResult or list of SimResult
    labels : list of str, optional
    figsize : (float, float), optional
    """
    import matplotlib.pyplot as plt

    results = as_list(results)
    labels = result_labels(results, labels)
    fig, axes = plt.subplots(1, 2, figsize=figsize or style.figsize(0.32), layout="constrained", sharex=True)
    for k, ax in enumerate(axes):
        ax.plot(results[0].t, results[0].x_d[:, k], color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label="path")
        for r, lab, c in zip(results, labels, result_colors(results)):
            ax.plot(r.t, r.x[:, k], color=c, label=lab)
        ax.set(xlabel="t [s]", ylabel=f"{'xy'[k]} [m]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=style.SMALL_FONT)
    return fig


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
    tau = np.abs(result.tau) / np.maximum(np.abs(result.tau).max(axis=0), 1e-12)
    f = np.linalg.norm(result.extras["f_e"], axis=1)
    fig = plt.figure(figsize=figsize or style.figsize(0.45), layout="constrained")
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    af = fig.add_subplot(1, 2, 2)
    thin = slice(None, None, max(1, len(result.t) // 600))
    ax.plot(*result.x_d[thin, :3].T, color=style.DESIRED_COLOR, lw=1.5)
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
    af.plot(result.t[thin], f[thin], color=style.DESIRED_COLOR, lw=1.0)
    (line,) = af.plot([], [], color=style.CONTROLLER_COLORS["impedance"])
    af.set(xlabel="t [s]", ylabel=r"$\|f_e\|$ [N]", xlim=(0, result.t[-1]), ylim=(0, 1.1 * max(f.max(), 1.0)))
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


def _top_axes(ax, robot):
    from .robot import workspace_circle

    workspace_circle(ax, robot)
    ax.set(xlim=(-0.2, 1.05), ylim=(-0.3, 1.0), xlabel="x [m]", ylabel="y [m]", aspect="equal")


def drag_animation(record, rest, fps=20, figsize=None):
    """A recorded drag of the tip as a video (the static page's stand-in for :func:`drag_live`).

    Parameters
    ----------
    record : dict
        From :func:`scara.experiments.interaction.recorded_drag`.
    rest : 4 floats
        The rest pose held by the impedance, m and rad.
    fps : int
    figsize : (float, float), optional
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from ..robot import Scara
    from .animation import to_html
    from .robot import draw_robot_top, update_robot

    robot = Scara()
    t = record["t"]
    frames = np.searchsorted(t, np.arange(t[0], t[-1], 1.0 / fps))
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.7, 4.8), layout="constrained")
    _top_axes(ax, robot)
    ax.plot(*rest[:2], "+", color=style.REFERENCE_COLOR, ms=10, label="rest pose")
    (trail,) = ax.plot([], [], color=style.CONTROLLER_COLORS["impedance"], lw=1.0, label="tip")
    (band,) = ax.plot([], [], color=style.OKABE_ITO["vermillion"], lw=1.0, ls="--")
    (hand,) = ax.plot([], [], "o", color=style.OKABE_ITO["vermillion"], ms=7, label="hand")
    arm = draw_robot_top(ax, robot, record["q"][0])
    ax.legend(fontsize=style.SMALL_FONT, loc="lower left")
    text = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=style.SMALL_FONT)
    fig.canvas.draw()
    fig.set_layout_engine("none")

    def frame(k):
        update_robot(arm, robot, record["q"][k])
        trail.set_data(record["x"][: k + 1, 0], record["x"][: k + 1, 1])
        h = record["hand"][k]
        held = np.all(np.isfinite(h))
        hand.set_data([h[0]] if held else [], [h[1]] if held else [])
        band.set_data([h[0], record["x"][k, 0]] if held else [], [h[1], record["x"][k, 1]] if held else [])
        text.set_text(f"t = {t[k]:.1f} s, |f| = {np.linalg.norm(record['f'][k]):.0f} N")
        return []

    anim = FuncAnimation(fig, frame, frames=frames, interval=1000 / fps, blit=False)
    return to_html(anim, fps=fps, fig=fig)


def _slider(kind, description, value, lo, hi, step=None):
    import ipywidgets as widgets

    kw = style.slider_layout()
    if kind == "log":
        return widgets.FloatLogSlider(value=value, min=np.log10(lo), max=np.log10(hi), description=description,
                                      readout_format=".3g", **kw)
    return widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=description, readout_format=".3f",
                               **kw)


def _decimate(t, y):
    k = max(1, len(t) // style.LIVE_POINTS)
    return t[::k], y[::k]


def impedance_live(duration=30.0):
    """Live impedance control along the path: ``M_d``, ``K_D``, ``K_P``, the plane's stiffness and height.

    Parameters
    ----------
    duration : float
        Simulated time, s.
    """
    from ..control import impedance
    from ..experiments import interaction as fc
    from .widgets import live_figure

    g, p = impedance.Gains(), fc.make_plane()
    controls = {
        "M_d": _slider("log", "M_d [kg]", g.M_d, 1.0, 100.0), "K_D": _slider("log", "K_D [N s/m]", g.K_D, 10.0, 3000.0),
        "K_P": _slider("log", "K_P [N/m]", g.K_P, 100.0, 20000.0),
        "K_e": _slider("log", "K_e [N/m]", p.stiffness, 500.0, 100000.0),
        "height": _slider("lin", "plane z [m]", p.point[2], 0.45, 0.66, 0.005),
    }

    def compute(M_d, K_D, K_P, K_e, height):
        point = (p.point[0], p.point[1], height)
        r = fc.impedance_control(M_d=M_d, K_D=K_D, K_P=K_P, K_e=K_e, plane_point=point, duration=duration)
        return _decimate(r.t, np.linalg.norm(r.extras["f_e"], axis=1))

    def draw(fig, res):
        ax = fig.subplots()
        (line,) = ax.plot(*res, color=style.CONTROLLER_COLORS["impedance"])
        ax.set(xlabel="t [s]", ylabel=r"$\|f_e\|$ [N]")
        ax.grid(True, alpha=0.3)
        return ax, line

    def update(artists, res):
        ax, line = artists
        line.set_data(*res)
        ax.set_ylim(0, 1.1 * max(res[1].max(), 1.0))

    return live_figure(compute, draw, update, controls, title="impedance control: contact force")


def force_live(duration=3.0):
    """Live direct force control: the inner loop, ``C_F`` (PI or gain) and the plane's stiffness.

    Parameters
    ----------
    duration : float
        Simulated time, s.
    """
    import ipywidgets as widgets

    from ..control import force
    from ..experiments import interaction as fc
    from .widgets import live_figure

    pg, vg, p = force.PositionLoopGains(), force.VelocityLoopGains(), fc.make_plane()
    controls = {
        "loop": widgets.ToggleButtons(options=list(force.LOOPS), value="position", description="inner loop"),
        "k_F": _slider("log", "k_F [m/N]", pg.k_F, 1e-6, 1e-3),
        "k_I": _slider("log", "k_I [m/(N s)]", pg.k_I, 1e-5, 1e-1),
        "K_F": _slider("log", "K_F [m/N]", vg.K_F, 1e-5, 2e-3),
        "K_e": _slider("log", "K_e [N/m]", p.stiffness, 500.0, 100000.0),
        "payload": _slider("lin", "payload [kg]", 0.0, 0.0, 8.0, 0.5),
    }
    applies = {"k_F": lambda v: v["loop"] == "position", "k_I": lambda v: v["loop"] == "position",
               "K_F": lambda v: v["loop"] == "velocity"}

    def compute(loop, k_F, k_I, K_F, K_e, payload):
        gains = dict(k_F=k_F, k_I=k_I) if loop == "position" else dict(K_F=K_F)
        r = fc.force_control(loop, K_e=K_e, payload=payload, duration=duration, **gains)
        cls = force.PositionLoopGains if loop == "position" else force.VelocityLoopGains
        pred = force.predicted_force(r.t, loop, cls(**gains), fc.make_plane(K_e=K_e))
        return _decimate(r.t, _fz(r)), _decimate(r.t, pred)

    def draw(fig, res):
        ax = fig.subplots()
        ax.axhline(40.0, color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label="$f_d$")
        (line,) = ax.plot(*res[0], color=style.CONTROLLER_COLORS["force"], label="simulation")
        (pred,) = ax.plot(*res[1], "--", color=style.REFERENCE_COLOR, lw=0.9, label="linear model (no payload)")
        ax.set(xlabel="t [s]", ylabel=r"$f_{e,z}$ [N]")
        ax.legend(fontsize=style.SMALL_FONT, loc="lower right")
        ax.grid(True, alpha=0.3)
        return ax, line, pred

    def update(artists, res):
        ax, line, pred = artists
        line.set_data(*res[0])
        pred.set_data(*res[1])
        ax.set_ylim(0, 1.1 * max(res[0][1].max(), res[1][1].max(), 45.0))

    return live_figure(compute, draw, update, controls, applies=applies, title="direct force control")


def stiffness_slider(values=(1000.0, 2000.0, 5000.0, 10000.0, 20000.0, 50000.0), duration=1.0):
    """Static slider over the plane's stiffness: the first contact under impedance control, with its model.

    Parameters
    ----------
    values : sequence of float
        Stiffnesses ``K_e``, N/m.
    duration : float
        Time shown, s.
    """
    from ..control import impedance
    from ..experiments import interaction as fc
    from .widgets import static_slider

    def draw(K_e):
        r = fc.impedance_control(K_e=K_e, duration=duration)
        pred = impedance.predicted_contact_force(r.t, plane=fc.make_plane(K_e=K_e))
        fig = plot_contact_force(r, prediction=(r.t, pred))
        fig.axes[0].set_ylim(0, 14.0)
        fig.axes[0].set_title(f"$K_e$ = {K_e:g} N/m")
        return fig

    return static_slider(values, draw, description="K_e [N/m]", fmt="{:g}")


def integral_gain_slider(values=(0.0, 3e-4, 1e-3, 2.4e-3, 5e-3, 1e-2), duration=3.0):
    """Static slider over the PI's integral gain ``k_I`` of the inner-position-loop scheme.

    Parameters
    ----------
    values : sequence of float
        ``k_I``, m/(N s).
    duration : float
        Time shown, s.
    """
    from ..control import force
    from ..experiments import interaction as fc
    from .widgets import static_slider

    def draw(k_I):
        r = fc.force_control("position", k_I=k_I, duration=duration)
        pred = force.predicted_force(r.t, "position", force.PositionLoopGains(k_I=k_I))
        fig = plot_force_tracking(r, labels=["inner position loop"], predictions=[(r.t, pred)])
        fig.axes[0].set_ylim(0, 60.0)
        fig.axes[0].set_title(f"$k_I$ = {k_I:g} m/(N s)")
        return fig

    return static_slider(values, draw, description="k_I [m/(N s)]", fmt="{:g}")


class TipDragFigure:
    """Drag the tip with the mouse in a live figure (Jupyter with ipympl); sliders change the impedance.

    Press anywhere in the top view: a rubber band (:class:`~scara.experiments.interaction.TipDrag`'s
    spring) ties the tip to the pointer while the robot under impedance control is simulated, a chunk for
    the wall-clock time since the last one; release, and the impedance brings the tip back to rest.
    ``widget`` holds the live figure (class ``scara-live``) and, below it, the tip's position in an HTML line
    of class ``scara-drag-tip`` (the whole: class ``scara-drag``).

    Parameters
    ----------
    interval : float
        Period of the simulation timer, s.
    """

    def __init__(self, interval=0.04):
        import ipywidgets as widgets

        from ..control import impedance
        from ..experiments import interaction as fc
        from ..robot import Scara
        from .widgets import live_figure

        self.drag = fc.TipDrag(chunk=interval)
        self.robot = Scara()
        self.interval = float(interval)
        g = impedance.Gains()
        controls = {
            "M_d": _slider("log", "M_d [kg]", g.M_d, 1.0, 100.0), "K_D": _slider("log", "K_D [N s/m]", g.K_D, 10, 3000),
            "K_P": _slider("log", "K_P [N/m]", g.K_P, 50.0, 20000.0),
        }
        self.tip_text = widgets.HTML(value="")
        self.tip_text.add_class("scara-drag-tip")
        self.live = live_figure(self._compute, self._draw, self._update, controls, figsize=(5.0, 4.4),
                                title="drag the tip: press, move, release")
        self.widget = widgets.VBox([self.live, self.tip_text])
        self.widget.add_class("scara-drag")
        canvas = self.live.figure.canvas
        self._held = None
        self._last = None
        canvas.mpl_connect("button_press_event", self._press)
        canvas.mpl_connect("motion_notify_event", self._motion)
        canvas.mpl_connect("button_release_event", self._release)
        self._timer = canvas.new_timer(interval=int(1000 * self.interval))
        self._timer.add_callback(self._tick)
        self._show()

    def _compute(self, M_d, K_D, K_P):
        self.drag.set_gains(M_d=M_d, K_D=K_D, K_P=K_P)
        return self.drag

    def _draw(self, fig, drag):
        from .robot import draw_robot_top

        ax = fig.subplots()
        _top_axes(ax, self.robot)
        ax.plot(*drag.rest[:2], "+", color=style.REFERENCE_COLOR, ms=10)
        self._arm = draw_robot_top(ax, self.robot, drag.q)
        (self._band,) = ax.plot([], [], color=style.OKABE_ITO["vermillion"], lw=1.0, ls="--")
        (self._hand,) = ax.plot([], [], "o", color=style.OKABE_ITO["vermillion"], ms=7)
        self._gains = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", fontsize=style.SMALL_FONT)
        self._ax = ax
        self._update(ax, drag)
        return ax

    def _update(self, artists, drag):
        g = drag.gains.as_array()
        K = g[8] + drag.spring
        zeta = g[4] / (2 * np.sqrt(g[0] * K))
        self._gains.set_text(f"M_d = {g[0]:.3g} kg, K_D = {g[4]:.3g} N s/m, K_P = {g[8]:.3g} N/m\n"
                             f"held: omega_n = {np.sqrt(K / g[0]):.1f} rad/s, zeta = {zeta:.2f}, "
                             f"tip goes {drag.spring / K:.0%} of the way")
        self._redraw()

    def _redraw(self):
        from .robot import update_robot

        update_robot(self._arm, self.robot, self.drag.q)
        tip = self.drag.tip
        h = self.drag.target
        self._hand.set_data(([h[0]], [h[1]]) if h is not None else ([], []))
        self._band.set_data(([h[0], tip[0]], [h[1], tip[1]]) if h is not None else ([], []))
        self._show()

    def _show(self):
        x, h = self.drag.tip, self.drag.target
        hand = "released" if h is None else f"hand x = {h[0]:.3f} m, y = {h[1]:.3f} m"
        self.tip_text.value = f"tip x = {x[0]:.3f} m, y = {x[1]:.3f} m; {hand}; t = {self.drag.t:.2f} s"

    def _advance(self):
        now = time.monotonic()
        span = self.interval if self._last is None else min(max(now - self._last, self.drag.dt * 2), 0.2)
        self._last = now
        self.drag.step(self._held, duration=span)
        self._redraw()
        self.live.figure.canvas.draw_idle()

    def _press(self, event):
        if event.inaxes is not self._ax or event.xdata is None:
            return
        self._held = (event.xdata, event.ydata)
        self._last = None
        self._advance()
        self._timer.start()

    def _motion(self, event):
        if self._held is not None and event.xdata is not None:
            self._held = (event.xdata, event.ydata)

    def _release(self, event):
        self._held = None

    def _tick(self):
        self._advance()
        if self._held is None and np.abs(self.drag.qd).max() < 1e-4:
            self._timer.stop()
            self._last = None


def drag_live(interval=0.04):
    """The drag-the-tip live figure (:class:`TipDragFigure`); returns its widget.

    Parameters
    ----------
    interval : float
        Period of the simulation timer, s.
    """
    fig = TipDragFigure(interval)
    fig.widget.drag_figure = fig
    return fig.widget
