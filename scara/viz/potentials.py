"""Figures, animations and widgets of the artificial-potentials chapter (:mod:`scara.experiments.potentials`).

* :func:`plot_field`: the field's contours, goal and obstacles in the workspace;
* :func:`plot_run`: a run on its field, and its distance to the goal and gradient over time;
* :func:`plot_energy`: kinetic, field and total energy of a run;
* :func:`animate_run`: the robot moving in its field (in place of the report's videos);
* :func:`goal_slider`: a precomputed slider over goal positions (works on the static page);
* :func:`field_live`: the goal's and obstacles' spreads and heights, live.

The chase of a goal dragged with the mouse is in :mod:`scara.viz.chase`.
"""

import numpy as np

from ..experiments import potentials as ep
from ..robot import Scara
from . import style

style.apply()

__all__ = ["plot_field", "plot_run", "plot_energy", "animate_run", "goal_slider", "field_live"]

GOAL_COLOR = style.OKABE_ITO["bluish_green"]
OBSTACLE_COLOR = style.OKABE_ITO["vermillion"]
_LIM = 1.08  # half width of the top view, m
_LIVE_GRID = 81  # samples per side of the live field (its contours half as long to compute as on 161)


def _field_of(result):
    F = np.asarray(result.extras["field"])
    n = int(F[0])
    rows = F[1:].reshape(n, 4)
    goal = ep.Goal(tuple(rows[0, :2]), rows[0, 2], -rows[0, 3])
    return ep.Field(goal, tuple(ep.Obstacle(tuple(r[:2]), r[2], r[3]) for r in rows[1:]))


def plot_field(ax, fld, robot=None, levels=16, points=161):
    """Draw ``fld`` on a top-view axis: ``U`` (J) shaded with contour lines, the goal, obstacles at one spread.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    fld : scara.potentials.Field
    robot : scara.Scara, optional
        Its reach is outlined (default ``Scara()``).
    levels : int
        Number of contour lines (0: the shaded image alone, quick to redraw).
    points : int
        Samples of ``U`` per side of the ``2.16 m`` square drawn (fewer: quicker contours).

    Returns
    -------
    dict
        ``{"image", "contour", "goal", "obstacles"}`` (``contour`` None without lines).
    """
    from .robot import workspace_circle

    workspace_circle(ax, robot or Scara(), color="0.3")
    ax.set_aspect("equal")
    ax.set(xlim=(-_LIM, _LIM), ylim=(-_LIM, _LIM), xlabel="x [m]", ylabel="y [m]")
    return _field_artists(ax, fld, levels, points)


def _field_artists(ax, fld, levels, points):
    g = np.linspace(-_LIM, _LIM, points)
    X, Y = np.meshgrid(g, g)
    U = fld.potential(np.stack([X, Y], axis=-1))
    extent = (-_LIM, _LIM, -_LIM, _LIM)
    arts = {"image": ax.imshow(U, extent=extent, origin="lower", cmap="cividis", alpha=0.85, zorder=0)}
    arts["contour"] = ax.contour(X, Y, U, levels, colors="k", linewidths=0.4, alpha=0.4, zorder=1) if levels else None
    (arts["goal"],) = ax.plot(*fld.goal.position, marker="*", ms=14, color=GOAL_COLOR, mec="k", ls="none", zorder=8)
    arts["obstacles"] = [ax.add_patch(_circle(o.position, o.spread)) for o in fld.obstacles]
    return arts


def _circle(centre, radius):
    from matplotlib.patches import Circle

    return Circle(centre, radius, fill=False, ec=OBSTACLE_COLOR, lw=1.5, zorder=6)


def plot_run(result, title=None, figsize=None):
    """A run of :func:`scara.experiments.potentials.potential_field`: its path on the field, and over time
    its distance to the goal (m) and the gradient's norm (N).

    Parameters
    ----------
    result : SimResult
    title : str, optional
        Title of the top view (default the run's outcome).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes ``[top view, distance, gradient]``.
    """
    import matplotlib.pyplot as plt

    from .robot import draw_robot_top

    robot = Scara()
    fig = plt.figure(figsize=figsize or style.figsize(0.5), layout="constrained")
    top, right = fig.subfigures(1, 2, width_ratios=[1, 1.2])
    ax = top.subplots()
    plot_field(ax, _field_of(result), robot)
    ax.plot(result.x[:, 0], result.x[:, 1], color=style.PATH_COLOR, lw=1.6, zorder=7)
    draw_robot_top(ax, robot, result.q[0], alpha=0.35, linewidth=3.0, frame_length=0.0)
    draw_robot_top(ax, robot, result.q[-1], linewidth=3.0, frame_length=0.0)
    ax.set_title(title or _outcome(result), fontsize=style.SMALL_FONT)
    a1, a2 = right.subplots(2, 1, sharex=True)
    a1.plot(result.t, result.extras["goal_distance"], color=style.PATH_COLOR)
    a1.axhline(ep.GOAL_TOLERANCE, color="0.5", ls=":", lw=1)
    a1.set_yscale("log")
    a1.set_ylabel("to the goal [m]")
    a2.plot(result.t, result.extras["gradient_norm"], color=style.OKABE_ITO["orange"])
    a2.set_yscale("log")
    a2.set_ylabel(r"$|\nabla U|$ [N]")
    a2.set_xlabel("t [s]")
    return fig


def _outcome(result):
    o = result.extras["outcome"]
    t = result.t[-1]
    d = result.extras["goal_distance"][-1]
    if o == "goal":
        return f"goal reached at t = {t:.2f} s"
    if o == "local_minimum":
        return f"local minimum detected at t = {t:.2f} s, {d:.2f} m from the goal"
    return f"t = {t:.1f} s, {d:.3f} m from the goal"


def plot_energy(result, figsize=None):
    """Kinetic ``T``, field ``U`` (and gravity's ``m g z`` when felt) and total energy of a run, J.

    Parameters
    ----------
    result : SimResult
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes ``[energies, E - E(0)]``.
    """
    import matplotlib.pyplot as plt

    e = result.extras
    fig, (a1, a2) = plt.subplots(1, 2, figsize=figsize or style.figsize(0.36), layout="constrained")
    a1.plot(result.t, e["kinetic"], label="kinetic T")
    a1.plot(result.t, e["potential"], label="field U")
    if np.any(e["gravity_energy"]):
        a1.plot(result.t, e["gravity_energy"] - e["gravity_energy"][0], label="gravity m g (z - z0)")
    a1.plot(result.t, e["energy"], color="k", label="total E")
    a1.set_xlabel("t [s]")
    a1.set_ylabel("energy [J]")
    a1.legend(fontsize=style.SMALL_FONT, loc="best")
    a2.plot(result.t, e["energy"] - e["energy"][0], color="k")
    a2.set_xlabel("t [s]")
    a2.set_ylabel("E - E(0) [J]")
    a2.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    return fig


def animate_run(result, seconds=6.0, fps=12, figsize=(5.8, 4.0), dpi=80, bitrate=300):
    """The robot moving in its field with its trail: an inline HTML5 video (played faster than real time).

    Beside the top view: a legend of its lines and markers, the colour bar of the potential ``U`` (J) and,
    in the view (which has no axes), a scale bar of 0.5 m.

    Parameters
    ----------
    result : SimResult
    seconds : float
        Length of the video, s.
    fps : int
    figsize : (float, float)
        Inches (with ``dpi`` the pixel size; small keeps the page light).
    dpi : int
    bitrate : int
        kbit/s.

    Returns
    -------
    IPython.display.HTML
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from .animation import to_html
    from .robot import draw_robot_top, update_robot

    robot = Scara()
    frames = max(2, int(round(seconds * fps)))
    k = np.linspace(0, len(result.t) - 1, frames).round().astype(int)
    fig = plt.figure(figsize=figsize, dpi=dpi)
    side = 4.0 / figsize[0]  # the top view keeps a 4 in square; the column on its right holds legend and bar
    ax = fig.add_axes([0.02 * side, 0.02, 0.96 * side, 0.9])
    field = plot_field(ax, _field_of(result), robot, levels=0)
    ax.set_axis_off()  # texts dominate the time per frame; the scale bar gives the scale
    (trail,) = ax.plot([], [], color=style.OKABE_ITO["sky_blue"], lw=1.4, zorder=7, label="end-effector")
    bot = draw_robot_top(ax, robot, result.q[0], linewidth=3.0, frame_length=0.0)
    title = ax.set_title("", fontsize=style.SMALL_FONT)
    _video_key(fig, ax, field, side)

    def frame(i):
        j = k[i]
        trail.set_data(result.x[: j + 1, 0], result.x[: j + 1, 1])
        title.set_text(f"t = {result.t[j]:5.2f} s" + (f"   {_outcome(result)}" if i == frames - 1 else ""))
        return [trail, title, *update_robot(bot, robot, result.q[j])]

    anim = FuncAnimation(fig, frame, frames=frames, interval=1000 / fps, blit=False)
    return to_html(anim, fps=fps, bitrate=bitrate)


def _video_key(fig, ax, field, side, font=10.0):
    """Legend, colour bar of ``U`` and a 0.5 m scale bar for :func:`animate_run` (text of ``font`` pt: 11 px at
    the video's 80 dpi)."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=style.OKABE_ITO["sky_blue"], lw=1.4, label="end-effector"),
               Line2D([], [], ls="none", marker="*", ms=12, color=GOAL_COLOR, mec="k", label="goal"),
               Line2D([], [], ls="none", marker="o", ms=12, mfc="none", mec=OBSTACLE_COLOR, mew=1.5,
                      label="obstacle")]
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(side, 0.93), fontsize=font, frameon=False,
               handlelength=1.5)
    cax = fig.add_axes([side + 0.02, 0.08, 0.035, 0.45])
    bar = fig.colorbar(field["image"], cax=cax)
    bar.set_label("U [J]", fontsize=font)
    cax.tick_params(labelsize=font)
    x0, y0 = -_LIM + 0.1, -_LIM + 0.1
    ax.plot([x0, x0 + 0.5], [y0, y0], color="k", lw=2.5, solid_capstyle="butt", zorder=9)
    ax.text(x0 + 0.25, y0 + 0.04, "0.5 m", ha="center", va="bottom", fontsize=font, zorder=9)


def goal_slider(goals=None, config=0, dpi=None):
    """A precomputed slider over goal positions in one obstacle configuration; works on a static page.

    Parameters
    ----------
    goals : sequence of (x, y), optional
        Goals, m (default 8 on an arc of radius 0.75 m from 120 to 300 degrees, clear of the obstacles).
    config : int
        Which of :data:`scara.experiments.potentials.SLALOMS` gives the start and the obstacles.
    dpi : int, optional

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.static_slider`.
    """
    from .widgets import static_slider

    if goals is None:
        a = np.radians(np.linspace(120.0, 300.0, 8))
        goals = [(round(0.75 * np.cos(x), 3), round(0.75 * np.sin(x), 3)) for x in a]
    c = ep.SLALOMS[config]
    labels = [f"({x:.2f}, {y:.2f})" for x, y in goals]
    by_label = dict(zip(labels, goals))

    def draw(label):
        r = ep.potential_field(goal=by_label[label], obstacles=c["obstacles"], start=c["start"])
        return plot_run(r)

    return static_slider(labels, draw, description="goal (x, y) [m]", dpi=dpi)


def _live_samples(result):
    """Every k-th sample and the last: at most about :data:`scara.viz.style.LIVE_POINTS` per line."""
    return np.unique(np.r_[np.arange(0, len(result.t), max(1, len(result.t) // style.LIVE_POINTS)), len(result.t) - 1])


def _draw_live(fig, result):
    from matplotlib.ticker import NullLocator

    from .robot import draw_robot_top

    robot = Scara()
    ax, ad = fig.subplots(1, 2, width_ratios=[1, 1.3])
    arts = {"ax": ax, "field": plot_field(ax, _field_of(result), robot, points=_LIVE_GRID)}
    k = _live_samples(result)
    (arts["path"],) = ax.plot(result.x[k, 0], result.x[k, 1], color=style.PATH_COLOR, lw=1.6, zorder=7)
    arts["robot"] = draw_robot_top(ax, robot, result.q[-1], linewidth=3.0, frame_length=0.0)
    (arts["dist"],) = ad.semilogy(result.t[k], result.extras["goal_distance"][k], color=style.PATH_COLOR)
    ad.axhline(ep.GOAL_TOLERANCE, color="0.5", ls=":", lw=1)
    ad.set(xlabel="t [s]", ylabel="to the goal [m]", ylim=(1e-3, 3.0), xlim=(0, 20))
    # fewer tick labels than matplotlib's choice: text is most of the time of a redraw
    ax.set(xticks=[-1, -0.5, 0, 0.5, 1], yticks=[-1, -0.5, 0, 0.5, 1])
    ad.set_xticks([0, 5, 10, 15, 20])
    ad.yaxis.set_minor_locator(NullLocator())
    arts["title"] = ax.set_title(_outcome(result), fontsize=style.SMALL_FONT)
    return arts


def _update_live(arts, result):
    from .robot import update_robot

    for a in [arts["field"]["image"], arts["field"]["contour"], arts["field"]["goal"], *arts["field"]["obstacles"]]:
        if a is not None:
            a.remove()
    arts["field"] = _field_artists(arts["ax"], _field_of(result), 16, _LIVE_GRID)
    k = _live_samples(result)
    arts["path"].set_data(result.x[k, 0], result.x[k, 1])
    update_robot(arts["robot"], Scara(), result.q[-1])
    arts["dist"].set_data(result.t[k], result.extras["goal_distance"][k])
    arts["title"].set_text(_outcome(result))


def field_live(config=0):
    """Live sliders for the goal's and the obstacles' spreads and heights, and the damping (needs a kernel).

    Parameters
    ----------
    config : int
        Which of :data:`scara.experiments.potentials.SLALOMS` to run.

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.live_figure`.
    """
    import ipywidgets as widgets

    from .widgets import live_figure

    c = ep.SLALOMS[config]
    g0 = ep.Goal()
    kw = style.slider_layout()
    # ranges within which nearly every combination gives a valid field (an obstacle spread wider than
    # x1.3 moves the goal's minimum off it and the field is refused, the message line says why)
    controls = {
        "goal_spread": widgets.FloatSlider(g0.spread, min=0.2, max=1.0, step=0.05, description="goal spread [m]", **kw),
        "goal_height": widgets.FloatSlider(g0.height, min=20.0, max=100.0, step=5.0, description="goal depth [J]",
                                           **kw),
        "obstacle_spread": widgets.FloatSlider(1.0, min=0.5, max=1.3, step=0.1, description="obstacle spreads ×",
                                               **kw),
        "obstacle_height": widgets.FloatSlider(1.0, min=0.2, max=1.5, step=0.1, description="obstacle heights ×",
                                               **kw),
        "damping": widgets.FloatSlider(ep.DAMPING, min=0.0, max=80.0, step=5.0, description="damping [N s/m]", **kw),
    }

    def compute(goal_spread, goal_height, obstacle_spread, obstacle_height, damping):
        obstacles = [(x, y, s * obstacle_spread, h * obstacle_height) for x, y, s, h in c["obstacles"]]
        r = ep.potential_field(goal=c["goal"], obstacles=obstacles, start=c["start"], goal_spread=goal_spread,
                               goal_height=goal_height, damping=damping, dt=2e-3)
        return r, ep.field_message(r)

    return live_figure(compute, _draw_live, _update_live, controls, figsize=style.figsize(0.45))
