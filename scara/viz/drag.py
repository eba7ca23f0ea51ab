"""Drag the robot's tip (beyond the report's section 8): the live figure and its recorded animation.

:class:`TipDragFigure` simulates :class:`scara.experiments.interaction.TipDrag` while the mouse holds the
tip in a live figure (Jupyter with ipympl); :func:`drag_animation` shows a recorded drag on the static
page. Computes nothing a test should check.
"""

import time

import numpy as np

from ..control.tether import tethered_response
from ..errors import SimulationDiverged
from . import style
from .gain_sliders import impedance_sliders
from .impedance import VIDEO_CONTROLS

__all__ = ["drag_animation", "drag_live", "TipDragFigure"]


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

    Returns
    -------
    IPython.display.HTML
        A ``<video>`` tag with the video inline.
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from ..robot import Scara
    from .animation import to_html
    from .robot import draw_robot_top, update_robot

    robot = Scara()
    t = record["t"]
    frames = np.searchsorted(t, np.arange(t[0], t[-1], 1.0 / fps))
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.65, 6.0), layout="constrained")
    fig.get_layout_engine().set(rect=(0, VIDEO_CONTROLS, 1, 1 - VIDEO_CONTROLS))
    _top_axes(ax, robot)
    ax.plot(*rest[:2], "+", color=style.REFERENCE_COLOR, ms=10, label="rest pose")
    (trail,) = ax.plot([], [], color=style.CONTROLLER_COLORS["impedance"], lw=1.0, label="tip")
    (band,) = ax.plot([], [], color=style.OKABE_ITO["vermillion"], lw=1.0, ls="--", label="band (spring)")
    (hand,) = ax.plot([], [], "o", color=style.OKABE_ITO["vermillion"], ms=7, label="hand")
    arm = draw_robot_top(ax, robot, record["q"][0])
    # beside the top view, not in it: inside, the arm passed under it
    ax.legend(fontsize=style.SMALL_FONT, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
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


class TipDragFigure:
    """Drag the tip with the mouse in a live figure (Jupyter with ipympl); sliders change the impedance.

    Press anywhere in the top view: a rubber band (:class:`~scara.experiments.interaction.TipDrag`'s
    spring) ties the tip to the pointer while the robot under impedance control is simulated, a chunk for
    the wall-clock time since the last one; release, and the impedance brings the tip back to rest (the
    simulation stops once the robot has been at rest for :attr:`REST_TIME`).
    ``widget`` holds the live figure (class ``scara-live``) and, below it, the tip's position, the hand's
    and the band's force in an HTML line of class ``scara-drag-tip`` (the whole: class ``scara-drag``). A
    diverged simulation (too little damping for the inertia, or too much for the 1 ms step) puts the robot
    back at rest and says so in the figure's message line.

    The band's force is capped at ``max_force``. Held still, the tip settles where the band and the
    impedance balance, ``(K_s hand + K_P rest) / (K_s + K_P)``, only while the band's force there,
    ``K_s K_P / (K_s + K_P) |hand - rest|``, stays under the cap; beyond it the tip stops at
    ``max_force / K_P`` from rest. At the book's gains (``K_P`` = 1000 N/m, ``K_s`` = 2000 N/m) the default
    300 N keeps the balance for a hand up to 45 cm from the rest pose (the 150 N of
    :class:`~scara.experiments.interaction.TipDrag` only up to 22.5 cm: the tip could not be pulled more than
    15 cm away).

    Parameters
    ----------
    interval : float
        Period of the simulation timer, s.
    max_force : float
        Cap of the band's force, N, > 0.
    """

    REST_SPEED = 1e-4
    """Joint speed (rad/s, m/s) under which the released robot counts as at rest."""
    REST_TIME = 1.5
    """Simulated time (s) the released robot stays at rest before the timer stops (the kernel idles)."""

    def __init__(self, interval=0.04, max_force=300.0):
        import ipywidgets as widgets

        from ..experiments import interaction as fc
        from ..robot import Scara
        from .widgets import live_figure

        self.drag = fc.TipDrag(chunk=interval, max_force=max_force)
        self.band_force = 0.0
        self.robot = Scara()
        self.interval = float(interval)
        controls = impedance_sliders(K_P_min=50.0)
        self.tip_text = widgets.HTML(value="")
        self.tip_text.add_class("scara-drag-tip")
        self.live = live_figure(self._compute, self._draw, self._update, controls, figsize=(style.WIDTH, 4.8),
                                title="drag the tip: press, move, release")
        self.widget = widgets.VBox([self.live, self.tip_text])
        self.widget.add_class("scara-drag")
        canvas = self.live.figure.canvas
        self._held = None
        self._last = None
        self._still_since = None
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

        # the top view and, beside it, a column for the gains' text (inside the top view it ran past the axes)
        ax, side = fig.subplots(1, 2, width_ratios=[1.7, 1])
        _top_axes(ax, self.robot)
        ax.plot(*drag.rest[:2], "+", color=style.REFERENCE_COLOR, ms=10)
        self._arm = draw_robot_top(ax, self.robot, drag.q)
        (self._band,) = ax.plot([], [], color=style.OKABE_ITO["vermillion"], lw=1.0, ls="--")
        (self._hand,) = ax.plot([], [], "o", color=style.OKABE_ITO["vermillion"], ms=7)
        side.set_axis_off()
        self._gains = side.text(0.0, 1.0, "", transform=side.transAxes, va="top", ha="left",
                                fontsize=style.SMALL_FONT, linespacing=1.6)
        self._ax = ax
        self._update(ax, drag)
        return ax

    def _update(self, artists, drag):
        g = drag.gains.as_array()
        held = tethered_response(M_d=g[0], K_D=g[4], K_P=g[8], spring=drag.spring)
        self._gains.set_text(f"M_d = {g[0]:.4g} kg\nK_D = {g[4]:.4g} N s/m\nK_P = {g[8]:.4g} N/m\n\n"
                             f"held by the band\n(K_s = {drag.spring:.4g} N/m):\n"
                             f"omega_n = {held['omega_n']:.1f} rad/s\nzeta = {held['zeta']:.2f}\n"
                             f"the tip goes {held['share']:.0%}\nof the way to the hand")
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
        if h is None:
            hand = "released"
        else:
            capped = " (at its cap)" if self.band_force >= self.drag.max_force * (1 - 1e-9) else ""
            hand = f"hand x = {h[0]:.3f} m, y = {h[1]:.3f} m; band {self.band_force:.0f} N{capped}"
        self.tip_text.value = f"tip x = {x[0]:.3f} m, y = {x[1]:.3f} m; {hand}; t = {self.drag.t:.2f} s"

    def _advance(self):
        now = time.monotonic()
        span = self.interval if self._last is None else min(max(now - self._last, self.drag.dt * 2), 0.2)
        self._last = now
        try:
            r = self.drag.step(self._held, duration=span)
        except SimulationDiverged as exc:
            self._timer.stop()
            self._held = self._last = None
            self.drag.reset()
            self.band_force = 0.0
            self.live.live._say(f"{exc}; back at rest (more damping K_D, or a larger M_d)")
        else:
            self.band_force = float(np.linalg.norm(r.h[-1, :3]))
        self._redraw()
        self.live.live.refresh()  # the view never changes: only the arm, the band and the hand are redrawn

    def _press(self, event):
        if event.inaxes is not self._ax or event.xdata is None:
            return
        self._held = (event.xdata, event.ydata)
        self._last = None
        self._advance()
        self._timer.start()

    def _motion(self, event):
        if self._held is not None and event.inaxes is self._ax and event.xdata is not None:
            self._held = (event.xdata, event.ydata)

    def _release(self, event):
        self._held = None

    def _tick(self):
        self._advance()
        if self._held is not None or np.abs(self.drag.qd).max() >= self.REST_SPEED:
            self._still_since = None
            return
        if self._still_since is None:
            self._still_since = self.drag.t
        elif self.drag.t - self._still_since >= self.REST_TIME:
            self._timer.stop()
            self._last = self._still_since = None


def drag_live(interval=0.04, max_force=300.0):
    """The drag-the-tip live figure (:class:`TipDragFigure`); returns its widget.

    Parameters
    ----------
    interval : float
        Period of the simulation timer, s.
    max_force : float
        Cap of the band's force, N.

    Returns
    -------
    ipywidgets.VBox
        The live figure's widget.
    """
    fig = TipDragFigure(interval, max_force)
    fig.widget.drag_figure = fig
    return fig.widget
