"""Figures and widgets of :mod:`scara.clik`, the closed-loop inverse kinematics chapter.

The runs come from :mod:`scara.experiments`; the analysis (verdicts, error models, overshoot) from
:mod:`scara.clik`; the time plots shared by every chapter from :mod:`scara.viz.timeseries`. Here:

* :func:`plot_error_prediction`: the simulated error of one coordinate against the linear
  models of its error dynamics, continuous and discrete;
* :func:`plot_second_order_errors`: the same for the position (a) and the orientation (b) error
  (report Figs. 8 and 9);
* :func:`plot_model_responses`: linear error models released from an initial error;
* :func:`plot_joint_speed`: one joint's speed of several runs (the singularity of the folded arm);
* :func:`clik_figure`: one run at a glance;
* :func:`clik_live`: live tuning (needs a kernel);
* :func:`transpose_gain_slider`, :func:`damping_slider`: precomputed sliders that work on the static page.

The redundancy chapter's figures are in :mod:`scara.viz.redundancy`.
"""

import numpy as np

from .. import experiments, study
from ..clik import METHODS, damping_ratio, error_responses
from ..constants import DT, PATH_DURATION
from ..errors import ScaraValueError
from ..loop import end_time
from . import style
from .blitting import steady_limits
from .timeseries import diverged, legend_above, result_colors, result_labels

style.apply()

__all__ = [
    "plot_error_prediction", "plot_second_order_errors", "plot_model_responses", "plot_joint_speed", "clik_figure",
    "clik_live", "verdict_text", "transpose_gain_slider", "damping_slider",
]

_AXES = ("x", "y", "z", "phi")
_UNITS = ("m", "m", "m", "rad")
_FLOOR = 1e-12  # log axes: errors below this are drawn at it


def _new_figure(figsize):
    import matplotlib.pyplot as plt

    return plt.figure(figsize=figsize, layout="constrained")


def _draw_prediction(ax, result, axis, tmax, labels=True):
    """Simulated error of one coordinate, its continuous and its Euler model on ``ax``; the title's gains."""
    t, e, yc, yd = error_responses(result, axis, tmax)
    lab = (lambda s: s) if labels else (lambda s: "_" + s)
    ax.plot(t, e, color=style.METHOD_COLORS.get(result.method, "k"), lw=2.4, alpha=0.7, label=lab("simulated CLIK"))
    ax.plot(t, yc, color=style.REFERENCE_COLOR, lw=1.0, label=lab("continuous model"))
    ax.plot(t, yd, color=style.ACCENT_COLOR, lw=1.2, ls="--", label=lab(f"Euler map, dt = {1e3 * result.dt:g} ms"))
    ax.axhline(0.0, color="0.6", lw=0.6)
    g = result.gains
    if result.method == "second_order":
        kp, kd = float(g["K_P"][axis]), float(g["K_D"][axis])
        gains = rf"$K_P$ = {kp:g}, $K_D$ = {kd:g}: $\zeta$ = {float(damping_ratio(kp, kd)):.3g}"
    else:
        gains = f"K = {float(g['K'][axis]):g} 1/s"
    ax.set_ylabel(f"$e_{{{_AXES[axis]}}}$ [{_UNITS[axis]}]".replace("{phi}", r"{\varphi}"))
    return gains


def plot_error_prediction(result, axis=0, tmax=0.6, figsize=None):
    """One coordinate's simulated error against its linear models (report Figs. 8 and 9).

    The continuous model is ``error_system(method, ..., dt=None)`` (``ed = -K e``, or
    ``ed' + K_D ed + K_P e = 0``), the discrete one the Euler map ``error_system(..., dt=result.dt)``;
    both are released from the run's initial error (:func:`scara.clik.error_responses`).

    Parameters
    ----------
    result : ClikResult
        A run of ``"second_order"``, ``"inverse"``, ``"pseudoinverse"`` or ``"dls"``.
    axis : int
        Task coordinate, 0..3 for ``x, y, z, phi``.
    tmax : float
        Length of the window, s.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Lines in order: simulated, continuous model, discrete model; the legend above the axis.
    """
    fig = _new_figure(figsize or style.figsize(0.45))
    ax = fig.add_subplot()
    gains = _draw_prediction(ax, result, axis, tmax)
    ax.set_title(f"{result.method.replace('_', ' ')}, error in {_AXES[axis]}: {gains}")
    ax.set_xlabel("t [s]")
    legend_above(fig, ax)
    return fig


def plot_second_order_errors(result, axes=(0, 3), tmax=0.6, figsize=None):
    """Position and orientation errors of a run against their models, panels (a) and (b) (report Figs. 8, 9).

    Parameters
    ----------
    result : ClikResult
        As for :func:`plot_error_prediction`.
    axes : (int, int)
        The task coordinates of panels (a) and (b) (default ``x`` and ``phi``).
    tmax : float
        Length of the window, s.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Two stacked axes sharing ``t``; each holds the simulated, continuous-model and Euler-model
        lines of its coordinate, in that order; one legend above both.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``axes`` does not name two task coordinates.
    """
    import matplotlib.pyplot as plt

    if len(axes) != 2:
        raise ScaraValueError(f"axes must name two task coordinates, got {axes!r}")
    fig, (a, b) = plt.subplots(2, 1, figsize=figsize or style.figsize(0.62), sharex=True, layout="constrained")
    for panel, ax, axis, first in (("a", a, axes[0], True), ("b", b, axes[1], False)):
        gains = _draw_prediction(ax, result, axis, tmax, labels=first)
        kind = "orientation" if axis == 3 else "position"
        ax.set_title(f"({panel}) {kind} error in {_AXES[axis]}".replace(" phi", r" $\varphi$")
                     + (f"; {gains}" if first else ""), loc="left")
        ax.grid(True, alpha=0.3)
    b.set_xlabel("t [s]")
    legend_above(fig, a)
    return fig


def plot_model_responses(systems, labels, e0=0.02, tmax=0.6, dt=DT, figsize=None):
    """Responses of error models (:func:`scara.clik.error_system`) to an initial error ``e0`` (no input).

    Parameters
    ----------
    systems : list of scara.lti.StateModel
        Continuous models from :func:`scara.clik.error_system`; a second-order model starts at
        ``(e0, 0)``.
    labels : list of str
        One per system.
    e0 : float
        Initial error, m.
    tmax, dt : float
        Window and sample time of the plot, s.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Line ``i`` is ``scara.lti.initial_response(systems[i], t, [e0, 0, ...])``.
    """
    import matplotlib.pyplot as plt

    from ..lti import initial_response

    labels = result_labels(list(systems), labels)
    t = np.arange(0.0, tmax + 0.5 * dt, dt)
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.42), layout="constrained")
    for s, lab in zip(systems, labels):
        x0 = [e0] + [0.0] * (s.nstates - 1)
        ax.plot(t, initial_response(s, t, x0), label=lab)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set(xlabel="t [s]", ylabel="e [m]")
    ax.grid(True, alpha=0.3)
    legend_above(fig, ax)
    return fig


def plot_joint_speed(results, joint=0, floor=1e-3, title=None, figsize=None):
    """``|qd_joint|`` of several runs on a log axis, clipped at ``floor``.

    Parameters
    ----------
    results : list of ClikResult
    joint : int
        Joint 0..3.
    floor : float
        Speeds below it (the rest at the start and the end of a rest-to-rest motion) are drawn at
        it, the bottom of the axis; rad/s (m/s for ``d3``).
    title : str, optional
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Line ``i`` is ``max(|results[i].qd[:, joint]|, floor)``.
    """
    import matplotlib.pyplot as plt

    results = list(results)
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.4), layout="constrained")
    for r, lab, c in zip(results, result_labels(results, None), result_colors(results)):
        ax.semilogy(r.t, np.maximum(np.abs(r.qd[:, joint]), floor), color=c, label=lab)
    ax.set_ylim(bottom=floor)
    names = (r"\dot\theta_1", r"\dot\theta_2", r"\dot d_3", r"\dot\theta_4")
    ax.set(xlabel="t [s]", ylabel=f"$|{names[joint]}|$ [{'m/s' if joint == 2 else 'rad/s'}]")
    if title:
        ax.set_title(title)
    ax.grid(True, alpha=0.3)
    legend_above(fig, ax)
    return fig


# ----------------------------------------------------------------------------- one run at a glance
def _draw_clik(fig, result):
    """Top view, position error and orientation error of one run; returns the artists to update."""
    from matplotlib.ticker import LogLocator

    a1, a2, a3 = fig.subplots(1, 3, width_ratios=[1, 1.3, 1.3])
    x_d = result.x_d
    k = slice(None, None, max(1, len(x_d) // style.LIVE_POINTS))
    a1.plot(x_d[k, 0], x_d[k, 1], color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label="desired")
    lo, hi = x_d[:, :2].min(axis=0) - 0.15, x_d[:, :2].max(axis=0) + 0.15
    a1.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="x [m]", ylabel="y [m]")
    a1.set_aspect("equal")
    arts = {"path": a1.plot([], [], lw=1.0, label="actual")[0], "axes": (a2, a3), "end": []}
    arts["pos"] = a2.semilogy([], [], lw=1.0)[0]
    arts["ori"] = a3.semilogy([], [], lw=1.0)[0]
    a2.set_ylabel(r"$\|p_d - p\|$ [m]")
    a3.set_ylabel(r"$|\varphi_d - \varphi|$ [rad]")
    for ax in (a2, a3):
        ax.set_xlabel("t [s]")
        ax.grid(True, alpha=0.3)
        ax.yaxis.set_major_locator(LogLocator(numticks=5))  # few ticks: each costs a log transform per redraw
        ax.minorticks_off()
        arts["end"].append(ax.axvline(0.0, color="k", ls=":", lw=1.0, visible=False))
    _update_clik(arts, result)
    a1.legend(fontsize=style.SMALL_FONT, loc="lower left")  # after the update: "actual" in the method's colour
    return arts


def _update_clik(arts, result):
    c = style.METHOD_COLORS.get(result.method, "k")
    k = slice(None, None, max(1, len(result.t) // style.LIVE_POINTS))
    t, x, e = result.t[k], result.x[k], (result.x_d - result.x)[k]
    arts["path"].set_data(x[:, 0], x[:, 1])
    arts["pos"].set_data(t, np.maximum(np.linalg.norm(e[:, :3], axis=1), _FLOOR))
    arts["ori"].set_data(t, np.maximum(np.abs(e[:, 3]), _FLOOR))
    stopped = diverged(result)
    arts["t_end"] = max(arts.get("t_end", 0.0), end_time(result))
    for line in (arts["path"], arts["pos"], arts["ori"]):
        line.set_color(c)
    for line, ax in zip(arts["end"], arts["axes"]):
        line.set_xdata([end_time(result)] * 2)
        line.set_visible(bool(stopped))
        ax.set_xlim(result.t[0], arts["t_end"])
        y = line.axes.get_lines()[0].get_ydata()
        # a view twice the data's decades, kept while the curve stays inside: a gain change of a few
        # times moves the curve within the view, which a reader compares against (and it blits)
        steady_limits(ax, max(_FLOOR, float(np.min(y))), float(np.max(y)), slack=0.5, pad=0.5)


def clik_figure(result, figsize=None):
    """One run at a glance: top-view path, position error and orientation error.

    Parameters
    ----------
    result : ClikResult
        A whole run or the partial result of a diverged one.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = _new_figure(figsize or style.figsize(0.36))
    _draw_clik(fig, result)
    return fig


def _second_order_gains(zeta, omega_n):
    return omega_n**2, 2.0 * zeta * omega_n


def verdict_text(verdict):
    """The live figure's message line for a stability verdict: "stable", "marginal" or "unstable", then why.

    Parameters
    ----------
    verdict : scara.clik.Stability
        From :func:`scara.experiments.inverse_kinematics.clik_verdict`.

    Returns
    -------
    str
    """
    if verdict.stable:
        return "stable: " + verdict.message
    return ("WARNING, marginal: " if verdict.marginal else "WARNING, unstable: ") + verdict.message


def clik_live(duration=PATH_DURATION):
    """Live CLIK tuning (needs a kernel): method, gains and step.

    Controls: the method; ``K`` (first-order methods only); ``zeta`` and ``omega_n`` (second order
    only: ``K_P = omega_n^2``, ``K_D = 2 zeta omega_n``); the step ``dt``. Controls that do not apply
    to the method are disabled. Before each run the discrete stability bound
    (:func:`scara.experiments.clik_verdict() <scara.experiments.inverse_kinematics.clik_verdict>`) goes to the message
    line; the run then goes ahead with
    ``check=False``, and a diverging run shows its partial result and the time it diverged.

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

    from .widgets import live_figure

    book = experiments.BOOK_GAINS
    omega0 = float(np.sqrt(book["second_order"]["K_P"]))
    zeta0 = float(damping_ratio(book["second_order"]["K_P"], book["second_order"]["K_D"]))
    kw = style.slider_layout()
    controls = {
        "method": widgets.Dropdown(options=list(METHODS), value="transpose", description="method",
                                   style=style.SLIDER_STYLE),
        "K": widgets.FloatLogSlider(book["transpose"]["K"], base=10, min=0, max=3.3, step=0.05,
                                    description="K [1/s]", **kw),
        "zeta": widgets.FloatSlider(zeta0, min=0.05, max=2.0, step=0.05, description="ζ", **kw),
        "omega_n": widgets.FloatSlider(omega0, min=5.0, max=300.0, step=5.0, description="ω_n [rad/s]", **kw),
        "dt_ms": widgets.SelectionSlider(options=[0.5, 1.0, 2.0, 5.0, 10.0], value=1.0, description="Δt [ms]", **kw),
    }

    def compute(method, K, zeta, omega_n, dt_ms):
        dt = dt_ms * 1e-3
        K_P, K_D = _second_order_gains(zeta, omega_n)
        gains = {"K_P": K_P, "K_D": K_D} if method == "second_order" else {"K": K}
        verdict = experiments.clik_verdict(method, dt=dt, duration=duration, **gains)
        text = verdict_text(verdict)
        result, note = experiments.run_or_partial(experiments.clik, method, dt=dt, duration=duration, check=False,
                                                  **gains)
        if result is None:
            raise ScaraValueError(f"{text}. {note}")
        return result, text + (f". {note}" if note else "")

    second = {"zeta": True, "omega_n": True, "K": False}
    applies = {name: (lambda v, s=s: (v["method"] == "second_order") == s) for name, s in second.items()}
    return live_figure(compute, _draw_clik, _update_clik, controls, applies=applies, figsize=style.figsize(0.36))


# ----------------------------------------------------------------------------- static sliders
def transpose_gain_slider(fractions=(0.2, 0.4, 0.6, 0.8, 0.95, 1.02, 1.1, 1.3), dt=DT, duration=5.0, dpi=None):
    """A precomputed slider over the transpose gain, up to and beyond its bound; works on a static page.

    Parameters
    ----------
    fractions : sequence of float
        Gains as fractions of
        :func:`scara.experiments.transpose_gain_bound() <scara.experiments.inverse_kinematics.transpose_gain_bound>`
        (at most 10 keeps the page light).
    dt, duration : float
        Step and length of each run, s.
    dpi : int, optional
        Resolution of the images.

    Returns
    -------
    ipywidgets.VBox
        ``children == (slider, stack)``; each image shows the position and orientation errors, the
        verdict of the bound in the title.
    """
    from .timeseries import plot_errors
    from .widgets import static_slider

    bound = experiments.transpose_gain_bound(dt)

    def draw(K):
        verdict = experiments.clik_verdict("transpose", K=K, dt=dt)
        result, note = experiments.run_or_partial(experiments.clik, "transpose", K=K, dt=dt, duration=duration,
                                                  check=False)
        fig = plot_errors(result, kind="position", log=True, figsize=style.figsize(0.4))
        ax = fig.axes[0]
        ax.semilogy(result.t, np.abs(result.orientation_error), color="0.4", lw=0.8)
        ax.set_ylabel("error [m] / [rad]")
        ax.set_ylim(1e-5, 50)
        ax.set_xlim(0, duration)
        ax.lines[0].set_label("position error norm [m]")
        ax.lines[-1].set_label("|orientation error| [rad]")
        fig.legends.clear()
        legend_above(fig, ax)
        state = "stable" if verdict.stable else "beyond the bound"
        stop = f"\n{note.split(';')[0]}" if note else ""  # a second line: the title stays within the axes
        ax.set_title(f"K = {K:.0f} 1/s = {K / bound:.2f} x bound ({state}){stop}")
        return fig

    values = [f * bound for f in fractions]
    return static_slider(values, draw, description="transpose K [1/s]", fmt="{:.0f}", dpi=dpi)


def damping_slider(zetas=(0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0), K_P=None, dt=DT, tmax=0.6, dpi=None):
    """A precomputed slider over the second order's damping ratio; works on a static page.

    Parameters
    ----------
    zetas : sequence of float
        Damping ratios, ``K_D = 2 zeta sqrt(K_P)`` (at most 10 keeps the page light).
    K_P : float, optional
        Proportional gain, 1/s^2 (default :data:`scara.experiments.BOOK_GAINS <scara.clik.BOOK_GAINS>`).
    dt, tmax : float
        Step and window, s.
    dpi : int, optional
        Resolution of the images.

    Returns
    -------
    ipywidgets.VBox
        ``children == (slider, stack)``; each image is :func:`plot_error_prediction` of the ``x``
        error.
    """
    from .widgets import static_slider

    K_P = experiments.BOOK_GAINS["second_order"]["K_P"] if K_P is None else K_P

    table = [{"K_D": float(2.0 * zeta * np.sqrt(K_P))} for zeta in zetas]
    runs = dict(zip(zetas, study.run_many(experiments.clik, table, fixed={"method": "second_order", "K_P": K_P,
                                                                          "dt": dt, "duration": tmax + dt})))

    def draw(zeta):
        return plot_error_prediction(runs[zeta], axis=0, tmax=tmax, figsize=style.figsize(0.4))

    return static_slider(zetas, draw, description="ζ", fmt="{:.2g}", dpi=dpi)
