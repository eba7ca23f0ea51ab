"""Figures, video and widgets of the robust-control chapter (report section 6).

The runs come from :mod:`scara.experiments.joint_control`, the bounds from :mod:`scara.control.robust`,
the shared time plots (path, error norm against a bound) from :mod:`scara.viz.timeseries`. Here:

* :func:`plot_torque_comparison`: joint torques of several runs, whole run and a close-up (report Fig. 12);
* :func:`plot_epsilon_tradeoff`: tracking error and chattering against ``epsilon``, one line per sample rate;
* :func:`animate_robust`: the robot tracking the path, joints coloured by torque (the report's video);
* :func:`epsilon_slider`: a precomputed slider over ``epsilon`` (works on the static page);
* :func:`robust_live`: ``epsilon``, ``rho``, ``K_P``, ``K_D`` and the payload, live (needs a kernel).
"""

import numpy as np

from .. import study
from ..constants import DT, PATH_DURATION, PAYLOAD
from ..control import robust as _robust
from ..errors import ScaraValueError, SimulationDiverged
from ..experiments import joint_control as _jc
from ..sim.metrics import capped_settle, chattering_power_fraction, torque_levels, tracking_summary
from . import style
from .blitting import steady_limits
from .timeseries import as_list, legend_above, result_colors, result_labels

style.apply()

__all__ = [
    "EPSILON_COLORS", "TORQUE_CMAP", "plot_torque_comparison", "plot_epsilon_tradeoff", "animate_robust",
    "epsilon_slider", "robust_live",
]

EPSILON_COLORS = (style.OKABE_ITO["vermillion"], style.OKABE_ITO["blue"])
"""Colours of a small (chattering) and a large (smooth) boundary layer, in that order."""

TORQUE_CMAP = "cividis"
"""Sequential colormap of the joints in :func:`animate_robust`: perceptually uniform and readable with the
common colour-vision deficiencies (the report's green-to-red is not)."""

_TORQUES = (r"$\tau_1$ [N m]", r"$\tau_2$ [N m]", r"$f_3$ [N]", r"$\tau_4$ [N m]")
_LIVE_POINTS = 3000  # samples per line of a live figure: keeps each redraw short
_ETA_STRIDE = 5  # the live message's max ||eta|| over every 5th sample: a fifth of the cost, same peak to a few %


def plot_torque_comparison(results, labels=None, window=(10.0, 10.25), joints=(0, 1, 2, 3), colors=None,
                           figsize=None):
    """Joint torques of several runs: the whole run (left) and a close-up where switching shows (right).

    Parameters
    ----------
    results : SimResult or list of SimResult
        Drawn in this order (put a chattering run first: the smooth one then lies on top).
    labels : list of str, optional
    window : (float, float)
        Time window of the close-up, s.
    joints : sequence of int
        Joints to draw, 0..3.
    colors : list of matplotlib colours, optional
        One per result (default :func:`scara.viz.timeseries.result_colors`).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes row by row, ``[whole, close-up]`` per joint; line ``i`` of each is ``results[i].tau[:, j]``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``window`` is not ``(start, end)`` with ``start < end``.
    """
    import matplotlib.pyplot as plt

    results = as_list(results)
    labels = result_labels(results, labels)
    colors = result_colors(results, colors)
    a, b = (float(w) for w in window)
    if not a < b:
        raise ScaraValueError(f"window must be (start, end) with start < end, s, got {window!r}")
    joints = list(joints)
    fig, axes = plt.subplots(len(joints), 2, figsize=figsize or style.figsize(0.17 * len(joints) + 0.1),
                             sharex="col", width_ratios=[1.6, 1], layout="constrained", squeeze=False)
    for row, j in zip(axes, joints):
        for r, lab, c in zip(results, labels, colors):
            row[0].plot(r.t, r.tau[:, j], color=c, lw=0.7, label=lab)
            k = (r.t >= a) & (r.t <= b)
            row[1].plot(r.t[k], r.tau[k, j], color=c, lw=1.0, drawstyle="steps-post", label=lab)
        row[0].set_ylabel(_TORQUES[j])
        for ax in row:
            ax.grid(True, alpha=0.3)
    axes[0, 0].set_title("whole run")
    axes[0, 1].set_title(f"close-up, {a:g} to {b:g} s")
    axes[0, 1].set_xlim(a, b)
    axes[0, 1].set_xticks([a, 0.5 * (a + b), b], [f"{v:g}" for v in (a, 0.5 * (a + b), b)])
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="outside upper center", ncols=len(results),
               fontsize=style.SMALL_FONT)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    return fig


def plot_epsilon_tradeoff(sweeps, epsilon_min=None, colors=None, figsize=None):
    """Tracking error and chattering against the boundary-layer width, one line per setting (sample rate).

    Parameters
    ----------
    sweeps : dict
        Label -> rows of :func:`scara.experiments.joint_control.robust_epsilon_sweep` (keys ``epsilon``,
        ``position_rms`` in m, ``total_variation`` in N m/s).
    epsilon_min : dict, optional
        Label -> the width below which the sampled law chatters (:func:`scara.control.robust.epsilon_min`),
        drawn as a dotted vertical line in the setting's colour.
    colors : list of matplotlib colours, optional
        One per sweep (default: the Okabe-Ito cycle).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes ``[position error RMS (mm), torque total variation]``; line ``i`` of each belongs to the
        ``i``-th sweep.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``sweeps`` is empty or ``colors`` does not hold one entry per sweep.
    """
    import matplotlib.pyplot as plt

    if not sweeps:
        raise ScaraValueError("sweeps must hold at least one labelled sweep")
    cycle = [style.OKABE_ITO[k] for k in ("blue", "vermillion", "bluish_green", "reddish_purple", "orange")]
    colors = list(colors) if colors is not None else [cycle[i % len(cycle)] for i in range(len(sweeps))]
    if len(colors) != len(sweeps):
        raise ScaraValueError(f"colors must hold one entry per sweep ({len(sweeps)}), got {len(colors)}")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=figsize or style.figsize(0.42), layout="constrained")
    markers = "osD^v"
    for i, ((label, rows), c) in enumerate(zip(sweeps.items(), colors)):
        eps = np.array([r["epsilon"] for r in rows])
        a1.loglog(eps, [1e3 * r["position_rms"] for r in rows], marker=markers[i % 5], ms=4, color=c, label=label)
        a2.loglog(eps, [r["total_variation"] for r in rows], marker=markers[i % 5], ms=4, color=c, label=label)
        if epsilon_min and label in epsilon_min:
            for ax in (a1, a2):
                ax.axvline(epsilon_min[label], color=c, ls=":", lw=1.2)
    a1.set_ylabel("position error RMS [mm]")
    a2.set_ylabel("torque variation [N m/s]")
    a1.set_title("tracking")
    a2.set_title("chattering")
    for ax in (a1, a2):
        ax.set_xlabel(r"$\epsilon$")
        ax.grid(True, which="major", alpha=0.3)
    a1.legend(fontsize=style.SMALL_FONT, loc="upper left")
    return fig


def _joint_points(robot, q, arm_height):
    """Where the four joints are drawn, (4, 3): shoulder, elbow, top of the quill, end-effector."""
    from .robot import robot_geometry

    g = robot_geometry(robot, q, arm_height=arm_height)
    return np.array([g["shoulder"], g["elbow"], g["wrist"], g["ee"]])


def animate_robust(result, robot=None, seconds=10.0, fps=12, frames=None, figsize=(5.6, 4.2), cmap=TORQUE_CMAP,
                   bitrate=400, elev=30, azim=-55):
    """The robot tracking the path under a run, each joint coloured by its torque: an inline HTML5 video.

    A joint's colour is ``|tau_i(t)| / max_t |tau_i|`` (each joint on its own scale, the maximum taken after
    the start-up transient :data:`scara.experiments.joint_control.SETTLE`, clipped at 1) on the sequential
    colormap ``cmap``. The joints are drawn at the shoulder, the elbow, the top of the quill (joint 3) and
    the end-effector (joint 4); the travelled path over the faint desired path, a 0.2 m grid on the floor.

    Parameters
    ----------
    result : SimResult
    robot : scara.Scara, optional
        Default: the book's robot.
    seconds : float
        Length of the video, s (the run is played faster than real time when shorter).
    fps : int
        Frames per second.
    frames : int, optional
        Number of frames (default ``seconds * fps``; a handful keeps tests fast).
    figsize : (float, float)
        Inches; the video is ``figsize`` times :data:`scara.viz.style.DPI` pixels (the resolution every
        saved image of the book has).
    cmap : str
        A sequential matplotlib colormap.
    bitrate : int
        kbit/s (with ``seconds``, the size of the page).
    elev, azim : float
        View angles, degrees.

    Returns
    -------
    IPython.display.HTML
        A ``<video>`` tag with the H.264 video inline.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``frames`` is less than 2.
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from .. import Scara
    from .animation import to_html
    from .robot import update_robot

    robot = robot or Scara()
    frames = int(round(seconds * fps)) if frames is None else int(frames)
    if frames < 2:
        raise ScaraValueError(f"frames must be at least 2, got {frames!r}")
    k = np.round(np.linspace(0, len(result.t) - 1, frames)).astype(int)
    level = torque_levels(result, settle=_settle(result))
    colormap = plt.get_cmap(cmap)
    p, p_d = result.x[:, :3], result.x_d[:, :3]
    arm = max(0.8, float(p_d[:, 2].max()) + 0.1)
    floor = max(0.0, float(p_d[:, 2].min()) - 0.1)
    fig = plt.figure(figsize=figsize, dpi=style.DPI)
    ax = fig.add_axes([-0.08, -0.06, 0.9, 1.06], projection="3d")
    trail, bot, dots = _video_actors(ax, robot, result, arm, floor)
    _video_stage(ax, p_d, floor, arm, elev, azim)
    _torque_scale(fig, colormap)
    _video_key(fig, ax, p_d, floor)
    title = fig.text(0.45, 0.95, "", ha="center", fontsize=style.FONT)

    def frame(n):
        i = k[n]
        trail.set_data_3d(*p[: i + 1 : 10].T)
        moved = update_robot(bot, robot, result.q[i])
        pts = _joint_points(robot, result.q[i], arm)
        for j, dot in enumerate(dots):
            dot.set_data_3d(*pts[j : j + 1].T)
            dot.set_markerfacecolor(colormap(level[i, j]))
        title.set_text(f"t = {result.t[i]:5.2f} s")
        return [trail, title, *moved, *dots]

    anim = FuncAnimation(fig, frame, frames=frames, interval=1000 / fps, blit=False)
    return to_html(anim, fps=fps, bitrate=bitrate, fig=fig)


def _video_actors(ax, robot, result, arm, floor):
    """The faint desired path, the travelled trail, the arm and its four joint dots at the first sample."""
    from .robot import draw_robot

    ax.plot(*result.x_d[::20, :3].T, color=style.DESIRED_COLOR, lw=1.0, alpha=0.5)
    (trail,) = ax.plot(*result.x[:1, :3].T, color=style.OKABE_ITO["orange"], lw=1.8)
    bot = draw_robot(ax, robot, result.q[0], arm_height=arm, floor=floor, linewidth=3.0)
    bot["joints"].set_visible(False)
    pts = _joint_points(robot, result.q[0], arm)
    dots = [ax.plot(*pts[i:i + 1].T, ls="none", marker="o", ms=11, mec="k", mew=1.0, zorder=10)[0] for i in range(4)]
    return trail, bot, dots


def _video_stage(ax, p_d, floor, arm, elev, azim):
    """Limits and view of the video's 3D axes around the desired path, and a 0.2 m grid on the floor."""
    lo, hi = np.minimum(p_d.min(axis=0), 0.0) - 0.05, np.maximum(p_d.max(axis=0), 0.0) + 0.05
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(floor, arm + 0.05))
    ax.set_box_aspect((hi[0] - lo[0], hi[1] - lo[1], arm + 0.05 - floor), zoom=1.1)
    ax.set_axis_off()  # no panes and ticks to redraw in every frame: the floor grid gives the scale
    for v in np.arange(np.ceil(lo[0] * 5), np.floor(hi[0] * 5) + 1) / 5:
        ax.plot([v, v], [lo[1], hi[1]], [floor, floor], color="0.85", lw=0.6)
    for v in np.arange(np.ceil(lo[1] * 5), np.floor(hi[1] * 5) + 1) / 5:
        ax.plot([lo[0], hi[0]], [v, v], [floor, floor], color="0.85", lw=0.6)
    ax.view_init(elev=elev, azim=azim)


def _video_key(fig, ax, p_d, floor, bar=0.2):
    """The video's legend (every line and the joint dots) and a ``bar`` m scale bar on the floor."""
    from matplotlib.lines import Line2D

    lo = np.minimum(p_d.min(axis=0), 0.0) - 0.05
    x0, y0 = np.ceil(lo[0] * 5) / 5, np.ceil(lo[1] * 5) / 5  # on a grid line, at the floor's near corner
    ax.plot([x0, x0 + bar], [y0, y0], [floor, floor], color=style.REFERENCE_COLOR, lw=2.5, solid_capstyle="butt")
    ax.text(x0 + bar / 2, y0 - 0.04, floor, f"{bar:g} m", ha="center", va="top", fontsize=style.SMALL_FONT)
    handles = [
        Line2D([], [], color=style.DESIRED_COLOR, lw=1.0, alpha=0.5, label="desired path"),
        Line2D([], [], color=style.OKABE_ITO["orange"], lw=1.8, label="travelled path"),
        Line2D([], [], color=style.ROBOT_COLOR, lw=3.0, label="arm"),
        Line2D([], [], color=style.ACCENT_COLOR, lw=1.5, label="end-effector x axis"),
        Line2D([], [], ls="none", marker="o", ms=8, mfc="0.6", mec="k", label="joint, coloured by torque"),
        Line2D([], [], color="0.85", lw=0.6, label=f"floor grid, {bar:g} m"),
    ]
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.01, 0.99), fontsize=style.SMALL_FONT,
               frameon=False)


def _torque_scale(fig, colormap):
    """The colour scale as an image with three labels: a colorbar's axis would be laid out in every frame."""
    cax = fig.add_axes([0.86, 0.15, 0.03, 0.65])
    cax.imshow(np.linspace(0.0, 1.0, 256)[:, None], cmap=colormap, aspect="auto", origin="lower")
    cax.set_axis_off()
    for v in (0.0, 0.5, 1.0):
        fig.text(0.9, 0.15 + 0.65 * v, f"{v:g}", va="center", fontsize=style.TICK_FONT)
    fig.text(0.975, 0.475, r"$|\tau_i|\ /\ \max\ |\tau_i|$", rotation=90, va="center", ha="center",
             fontsize=style.SMALL_FONT)


def _settle(r):
    """The start-up time left out of a run's summary: :data:`scara.experiments.joint_control.SETTLE`, at most
    half the run."""
    return capped_settle(r, _jc.SETTLE)


def _run_summary(r):
    return tracking_summary(r, settle=_settle(r))


def epsilon_slider(epsilons=(1e-4, 3e-4, 1e-3, 2e-3, 3e-3, 1e-2, 3e-2, 1e-1), duration=10.0, dt=DT, joint=0,
                   dpi=None):
    """A precomputed slider over ``epsilon``: error and torque of each run; works on a static page.

    Parameters
    ----------
    epsilons : sequence of float
        Boundary-layer widths (8 to 10 keep the page light).
    duration, dt : float
        Length and controller period of each run, s.
    joint : int
        Whose torque is drawn, 0..3.
    dpi : int, optional
        Resolution of the images.

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.static_slider`; each image shows the position error norm and the
        torque of ``joint`` over the run, on the same axes for every value (the torque's limits from the
        samples after the start-up transient).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``joint`` is not 0, 1, 2 or 3.
    """
    import matplotlib.pyplot as plt

    from .widgets import static_slider

    if joint not in (0, 1, 2, 3):
        raise ScaraValueError(f"joint must be 0, 1, 2 or 3, got {joint!r}")
    # the runs through the study runner (on the book build's cluster, or in this process when short)
    runs = dict(zip(epsilons, study.run_many(_jc.robust_control, [{"epsilon": float(e)} for e in epsilons],
                                             fixed={"duration": duration, "dt": dt})))
    tau = np.concatenate([r.tau[r.t >= r.t[0] + _settle(r), joint] for r in runs.values()])
    span = float(np.ptp(tau)) or 1.0
    tlim = (float(tau.min()) - 0.05 * span, float(tau.max()) + 0.05 * span)

    def draw(eps):
        r = runs[eps]
        rms, tv = _run_summary(r)
        fig, (a1, a2) = plt.subplots(1, 2, figsize=style.figsize(0.36), layout="constrained")
        a1.semilogy(r.t, np.maximum(r.position_error, 1e-7), color=style.CONTROLLER_COLORS["robust"], lw=0.9)
        a1.set(ylim=(1e-5, 0.2), xlabel="t [s]", ylabel=r"$\|p_d - p\|$ [m]")
        a2.plot(r.t, r.tau[:, joint], color=style.OKABE_ITO["vermillion"], lw=0.6)
        a2.set(ylim=tlim, xlabel="t [s]", ylabel=_TORQUES[joint])
        for ax in (a1, a2):
            ax.grid(True, alpha=0.3)
        fig.suptitle(f"ε = {eps:.0e}: position error RMS {1e3 * rms:.2f} mm, torque variation {tv:,.0f} N m/s",
                     fontsize=style.FONT)
        return fig

    return static_slider(list(epsilons), draw, description="ε", fmt="{:.0e}", dpi=dpi)


def _draw_live(fig, r):
    a1, a2 = fig.subplots(1, 2)
    arts = {"err": a1.semilogy([], [], color=style.CONTROLLER_COLORS["robust"], lw=0.9)[0], "axes": (a1, a2)}
    a1.set(xlabel="t [s]", ylabel=r"$\|p_d - p\|$ [m]")
    names = (r"$\tau_1$", r"$\tau_2$", r"$f_3/10$", r"$\tau_4$")
    arts["tau"] = [a2.plot([], [], lw=0.7, label=lab)[0] for lab in names]
    a2.set(xlabel="t [s]", ylabel="torque [N m], force / 10 [N]")
    for ax in (a1, a2):
        ax.grid(True, alpha=0.3)
    _update_live(arts, r)
    legend_above(fig, a2, ncol=4)  # inside, it would cover the vertical force (its level follows the payload)
    return arts


def _update_live(arts, r):
    k = slice(None, None, max(1, len(r.t) // _LIVE_POINTS))
    t = r.t[k]
    err = np.maximum(r.position_error[k], 1e-7)
    arts["err"].set_data(t, err)
    tau = r.tau[k] * np.array([1.0, 1.0, 0.1, 1.0])
    for line, y in zip(arts["tau"], tau.T):
        line.set_data(t, y)
    a1, a2 = arts["axes"]
    # views kept while the curves fit them (the frame is then not redrawn: the update blits)
    for ax in (a1, a2):
        steady_limits(ax, 0.0, max(float(r.t[-1]), 1e-3), axis="x", slack=0.0, pad=0.0)
    steady_limits(a1, float(err.min()), float(err.max()), slack=0.5, pad=0.5)
    steady_limits(a2, float(tau.min()), float(tau.max()))


def robust_live(duration=PATH_DURATION):
    """Live robust control (needs a kernel): ``epsilon``, ``rho``, ``K_P``, ``K_D`` and the payload.

    Each change re-runs :func:`scara.experiments.joint_control.robust_control` on the report's path; the
    message line gives the position error and the chattering (share of torque power above 50 Hz), both after
    the start-up transient, and the largest ``||eta||`` of the run (over every fifth sample) against ``rho``.
    A diverging run shows its partial result.

    Parameters
    ----------
    duration : float
        Length of each run, s (at most 30).

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.live_figure`.
    """
    import ipywidgets as widgets

    from ..params import ScaraParameters
    from .widgets import live_figure

    g = _robust.Gains()
    kw = style.slider_layout()
    controls = {
        "epsilon": widgets.FloatLogSlider(g.epsilon, base=10, min=-5, max=-1, step=0.1, description="ε", **kw),
        "rho": widgets.FloatLogSlider(g.rho, base=10, min=-1, max=2, step=0.1, description="ρ", **kw),
        "K_P": widgets.FloatLogSlider(float(g.K_P[0]), base=10, min=1, max=3.5, step=0.1, description="K_P [1/s²]",
                                     **kw),
        "K_D": widgets.FloatLogSlider(float(g.K_D[0]), base=10, min=0, max=2.5, step=0.1, description="K_D [1/s]",
                                     **kw),
        "payload": widgets.FloatSlider(PAYLOAD, min=0.0, max=10.0, step=0.5, description="payload [kg]", **kw),
    }

    def compute(epsilon, rho, K_P, K_D, payload):
        try:
            r, note = _jc.robust_control(epsilon=epsilon, rho=rho, K_P=K_P, K_D=K_D, payload=payload,
                                         duration=duration), None
        except SimulationDiverged as exc:
            if exc.result is None or len(exc.result.t) < 4:
                raise
            r, note = exc.result, f"diverged at t = {exc.time:.3f} s; partial run shown"
        rms, _ = _run_summary(r)
        chat = float(np.max(chattering_power_fraction(r, settle=_settle(r))))
        k = slice(None, None, _ETA_STRIDE)
        eta = float(_robust.eta_norm(r.q[k], r.qd[k], r.tau[k], ScaraParameters().with_payload(payload)).max())
        text = (f"position error RMS {1e3 * rms:.2f} mm; torque power above 50 Hz {100 * chat:.1f} %; "
                f"max ||η|| = {eta:.3g} against ρ = {rho:.3g}")
        return r, text + (f". {note}" if note else "")

    return live_figure(compute, _draw_live, _update_live, controls, figsize=style.figsize(0.36))
