"""The chase of the artificial-potentials chapter: the robot follows a goal dragged with the mouse.

* :func:`chase_live`: press and drag the goal on the figure while a timer advances a
  :class:`~scara.experiments.potentials.Chase` (the report's phone-driven goal; needs a kernel and ipympl).
* :func:`chase_animation`: a scripted chase (:func:`scara.experiments.potentials.scripted_chase`) as a video,
  the live chase's stand-in on the static page.

The field's figures are in :mod:`scara.viz.potentials`, whose colours and obstacle circles this module shares.
"""

import numpy as np

from ..experiments import potentials as ep
from . import style
from .potentials import _LIM, GOAL_COLOR, _circle

style.apply()

__all__ = ["chase_live", "chase_animation"]


def _draw_chase(fig, chase):
    from .robot import draw_robot_top, workspace_circle

    robot = chase.robot
    ax = fig.subplots()
    workspace_circle(ax, robot, color="0.3")
    for o in chase.field.obstacles:
        ax.add_patch(_circle(o.position, o.spread))
    arts = {"ax": ax, "chase": chase}
    arts["spread"] = ax.add_patch(_spread_circle(chase))
    (arts["goal"],) = ax.plot(*chase.goal, marker="*", ms=16, color=GOAL_COLOR, mec="k", ls="none", zorder=8)
    (arts["trail"],) = ax.plot([], [], color=style.OKABE_ITO["sky_blue"], lw=1.2, zorder=6)
    arts["robot"] = draw_robot_top(ax, robot, chase.q, linewidth=3.0, frame_length=0.0)
    ax.set_aspect("equal")
    ax.set(xlim=(-_LIM, _LIM), ylim=(-_LIM, _LIM), xlabel="x [m]", ylabel="y [m]")
    arts["title"] = ax.set_title(_chase_title(chase), fontsize=style.SMALL_FONT)
    return arts


def _chase_title(chase):
    how = chase.model + (", DLS switch" if chase.model == "kinematic" and chase.dls else "")
    return f"press and drag the goal (the star); {how}, D = {chase.damping:g} N s/m"


def _spread_circle(chase):
    from matplotlib.patches import Circle

    return Circle(chase.goal, chase.field.goal.spread, fill=False, ec=GOAL_COLOR, ls=":", lw=1.2, zorder=5)


def _update_chase(arts, chase):
    from .robot import update_robot

    arts["chase"] = chase
    arts["trail"].set_data([], [])
    arts["goal"].set_data([chase.goal[0]], [chase.goal[1]])
    arts["spread"].center = chase.goal
    update_robot(arts["robot"], chase.robot, chase.q)
    arts["title"].set_text(_chase_title(chase))


def chase_live(piece=0.04, trail=2.0, idle=60.0):
    """Drag the goal with the mouse while the robot chases it in real time (needs a kernel and ipympl).

    The report moved the goal with a phone's gyroscope; here a press on the figure puts the goal there
    and dragging moves it. Every ``piece`` s of wall time a timer advances the
    :class:`~scara.experiments.potentials.Chase` by ``piece`` s of simulated time with the goal where
    the mouse left it, and moves the drawn robot. Controls: the model (``kinematic``: a point mass
    resolved through the Jacobian, or ``dynamic``: the robot pushed through ``J^T``), the DLS switch
    (kinematic only) and the damping (0: the undamped mass-spring of the report). A change of a
    control restarts the robot at rest where it is. The message line gives the goal, the
    end-effector and the simulated time; the timer stops after ``idle`` s without a mouse move.

    Parameters
    ----------
    piece : float
        Timer period and simulated time per tick, s.
    trail : float
        Length of the drawn trail, s.
    idle : float
        Seconds without a mouse move after which the timer stops (a press starts it again).

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.live_figure`, with ``box.state`` (the goal, the running flag,
        the ticks so far) for tests.
    """
    from .widgets import live_figure

    state = {"goal": (0.3, 0.6), "q": None, "down": False, "running": False, "ticks": 0, "last_move": 0.0,
             "trail": []}

    def compute(model, dls, damping):
        return ep.Chase(state["goal"], model=model, dls=dls, damping=damping, q0=state["q"])

    box = live_figure(compute, _draw_chase, _update_chase, _chase_controls(),
                      applies={"dls": lambda v: v["model"] == "kinematic"}, figsize=(5.2, 5.2))
    timer = box.figure.canvas.new_timer(interval=int(round(1000 * piece)))
    timer.add_callback(_ticker(box, state, timer, piece, trail, idle))
    _connect_mouse(box, state, timer)
    box.state, box.timer = state, timer
    return box


def _chase_controls():
    """The model, the DLS switch and the damping."""
    import ipywidgets as widgets

    kw = style.slider_layout()
    return {
        "model": widgets.Dropdown(options=list(ep.CHASE_MODELS), value="kinematic", description="model",
                                  style=style.SLIDER_STYLE),
        "dls": widgets.Checkbox(value=True, description="DLS switch near singularities"),
        "damping": widgets.FloatSlider(0.0, min=0.0, max=40.0, step=2.0, description="damping [N s/m]", **kw),
    }


def _tick_message(chase, x):
    """The message line after a tick: goal, end-effector (last row of ``x``), their distance, the time."""
    d = float(np.hypot(*(x[-1, :2] - chase.goal)))
    text = (f"goal ({chase.goal[0]:.3f}, {chase.goal[1]:.3f}) m; end-effector ({x[-1, 0]:.3f}, "
            f"{x[-1, 1]:.3f}) m; {d:.3f} m apart; t = {chase.t:.2f} s")
    return text + (f"; {chase.message}" if chase.message else "")


def _ticker(box, state, timer, piece, trail, idle):
    """The timer's callback: advance the chase by ``piece`` s, redraw arm, trail and goal, stop when idle."""
    import html
    import time

    from .robot import update_robot

    arts = box.live.artists

    def tick():
        chase = arts["chase"]
        x = chase.step(state["goal"], piece)
        state["ticks"] += 1
        state["q"] = chase.q.copy()
        state["trail"] = (state["trail"] + [x[:, :2]])[-int(round(trail / piece)):]
        path = np.concatenate(state["trail"])
        arts["trail"].set_data(path[:, 0], path[:, 1])
        arts["goal"].set_data([chase.goal[0]], [chase.goal[1]])
        arts["spread"].center = chase.goal
        update_robot(arts["robot"], chase.robot, chase.q)
        box.message.value = f"<span>{html.escape(_tick_message(chase, x))}</span>"
        box.live.refresh()  # the view is fixed: a blit of the arm, trail and goal
        if time.monotonic() - state["last_move"] > idle:
            timer.stop()
            state["running"] = False

    return tick


def _connect_mouse(box, state, timer):
    """A press puts the goal under the mouse and starts the timer; dragging moves the goal."""
    import time

    arts, canvas = box.live.artists, box.figure.canvas

    def move(event, press=False):
        if press:
            state["down"] = True
        if not state["down"] or event.inaxes is not arts["ax"] or event.xdata is None:
            return
        state["goal"] = (float(event.xdata), float(event.ydata))
        state["last_move"] = time.monotonic()
        if not state["running"]:
            state["running"] = True
            timer.start()

    canvas.mpl_connect("button_press_event", lambda e: move(e, press=True))
    canvas.mpl_connect("motion_notify_event", move)
    canvas.mpl_connect("button_release_event", lambda e: state.update(down=False))


def chase_animation(record, fps=20, figsize=None):
    """A recorded chase as a video: the goal moved by a script, the robot after it (top view).

    Parameters
    ----------
    record : dict
        From :func:`scara.experiments.potentials.scripted_chase` (``t``, ``goal``, ``x``, ``q``,
        ``distance``).
    fps : int
        Frames per second; one frame per recorded piece when the pieces are ``1 / fps`` s long.
    figsize : (float, float), optional
        Inches.

    Returns
    -------
    IPython.display.HTML
        A ``<video>`` tag with the video inline.
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from ..robot import Scara
    from .animation import to_html
    from .impedance import VIDEO_CONTROLS
    from .robot import draw_robot_top, update_robot, workspace_circle

    robot = Scara()
    t, goal, x = record["t"], record["goal"], record["x"]
    frames = np.unique(np.searchsorted(t, np.arange(t[0], t[-1] + 0.5 / fps, 1.0 / fps)).clip(0, len(t) - 1))
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.6, 6.0), layout="constrained")
    fig.get_layout_engine().set(rect=(0, VIDEO_CONTROLS, 1, 1 - VIDEO_CONTROLS))
    workspace_circle(ax, robot, color="0.3")
    ax.plot(goal[:, 0], goal[:, 1], color=GOAL_COLOR, lw=0.8, ls=":", label="the goal's path")
    (trail,) = ax.plot([], [], color=style.OKABE_ITO["sky_blue"], lw=1.2, label="end-effector")
    (star,) = ax.plot([], [], marker="*", ms=14, color=GOAL_COLOR, mec="k", ls="none", zorder=8, label="goal")
    arm = draw_robot_top(ax, robot, record["q"][0], linewidth=3.0, frame_length=0.0)
    ax.set_aspect("equal")
    ax.set(xlim=(-0.3, 1.05), ylim=(-0.3, 1.05), xlabel="x [m]", ylabel="y [m]")
    ax.legend(fontsize=style.SMALL_FONT, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    text = fig.text(0.99, VIDEO_CONTROLS + 0.02, "", ha="right", va="bottom", fontsize=style.SMALL_FONT)
    fig.canvas.draw()
    fig.set_layout_engine("none")

    def frame(k):
        update_robot(arm, robot, record["q"][k])
        trail.set_data(x[: k + 1, 0], x[: k + 1, 1])
        star.set_data([goal[k, 0]], [goal[k, 1]])
        text.set_text(f"t = {t[k]:.1f} s\n{record['distance'][k] * 100:.1f} cm behind the goal")
        return []

    anim = FuncAnimation(fig, frame, frames=frames, interval=1000 / fps, blit=False)
    return to_html(anim, fps=fps, bitrate=400, fig=fig)  # 10 s: about 0.5 MB on the page
