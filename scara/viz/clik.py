"""Figures and widgets of the closed-loop inverse kinematics and redundancy chapters.

The runs come from :mod:`scara.experiments`; the analysis (verdicts, error models, overshoot) from
:mod:`scara.clik`; the time plots shared by every chapter from :mod:`scara.viz.timeseries`. Here:

* :func:`plot_error_prediction`: the simulated error of one coordinate against the python-control
  models of its error dynamics, continuous and discrete (report Figs. 8 and 9);
* :func:`plot_singular_value_ratio`: ``sigma_min / sigma_max`` along the path (report Fig. 10);
* :func:`clik_figure`, :func:`redundancy_figure`: one run at a glance;
* :func:`clik_live`, :func:`redundancy_live`: live tuning (need a kernel);
* :func:`transpose_gain_slider`, :func:`damping_slider`, :func:`wrist_gain_slider`: precomputed
  sliders that work on the static page.
"""

import numpy as np

from .. import experiments
from ..clik import METHODS, damping_ratio, error_responses
from ..errors import ScaraValueError
from . import style
from .timeseries import as_list, diverged, result_labels

style.apply()

__all__ = [
    "plot_error_prediction", "plot_singular_value_ratio", "clik_figure", "clik_live", "redundancy_figure",
    "redundancy_live", "transpose_gain_slider", "damping_slider", "wrist_gain_slider",
]

_AXES = ("x", "y", "z", "phi")
_UNITS = ("m", "m", "m", "rad")
_FLOOR = 1e-12  # log axes: errors below this are drawn at it
_LIVE_POINTS = 3000  # samples per line of a live figure (a 30 s run has 30 001): keeps each redraw short


def _new_figure(figsize):
    import matplotlib.pyplot as plt

    return plt.figure(figsize=figsize, layout="constrained")


def plot_error_prediction(result, axis=0, tmax=0.6, figsize=None):
    """One coordinate's simulated error against its python-control models (report Figs. 8 and 9).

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
        Lines in order: simulated, continuous model, discrete model.
    """
    t, e, yc, yd = error_responses(result, axis, tmax)
    fig = _new_figure(figsize or style.figsize(0.42))
    ax = fig.add_subplot()
    ax.plot(t, e, color=style.METHOD_COLORS.get(result.method, "k"), lw=2.4, alpha=0.7, label="simulated CLIK")
    ax.plot(t, yc, color=style.REFERENCE_COLOR, lw=1.0, label="continuous model")
    ax.plot(t, yd, color=style.ACCENT_COLOR, lw=1.2, ls="--", label=f"Euler map, dt = {1e3 * result.dt:g} ms")
    ax.axhline(0.0, color="0.6", lw=0.6)
    g = result.gains
    if result.method == "second_order":
        kp, kd = float(g["KP"][axis]), float(g["KD"][axis])
        title = rf"$K_P$ = {kp:g}, $K_D$ = {kd:g}: $\zeta$ = {float(damping_ratio(kp, kd)):.3g}"
    else:
        title = f"K = {float(g['K'][axis]):g} 1/s"
    ax.set_title(f"{result.method.replace('_', ' ')}, error in {_AXES[axis]}: {title}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"$e_{{{_AXES[axis]}}}$ [{_UNITS[axis]}]".replace("{phi}", r"{\varphi}"))
    ax.legend(fontsize=style.SMALL_FONT)
    return fig


def plot_singular_value_ratio(results, labels=None, robot=None, task=None, figsize=None):
    """``sigma_min / sigma_max`` of the task Jacobian along the runs (report Fig. 10).

    Parameters
    ----------
    results : ClikResult or list of ClikResult
    labels : list of str, optional
    robot : Scara, optional
    task : {"xyz", "xyzphi"}, optional
        Which Jacobian (default: each result's task).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Line ``i`` is ``robot.singular_value_ratio(results[i].q, task)``; later lines are dashed so
        that coincident curves stay visible.
    """
    import matplotlib.pyplot as plt

    from ..robot import Scara

    robot = robot or Scara()
    results = as_list(results)
    labels = result_labels(results, labels)
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.42), layout="constrained")
    for i, (r, lab) in enumerate(zip(results, labels)):
        ratio = robot.singular_value_ratio(r.q, task or r.task)
        ax.plot(r.t, ratio, lw=2.5 if i == 0 else 1.2, ls="-" if i == 0 else (0, (4, 3)), alpha=0.6 if i == 0 else 1,
                label=lab)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\sigma_{\min} / \sigma_{\max}$")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=style.SMALL_FONT)
    return fig


# ----------------------------------------------------------------------------- one run at a glance
def _draw_clik(fig, result):
    """Top view, position error and orientation error of one run; returns the artists to update."""
    a1, a2, a3 = fig.subplots(1, 3, width_ratios=[1, 1.3, 1.3])
    x_d = result.x_d
    k = slice(None, None, max(1, len(x_d) // _LIVE_POINTS))
    a1.plot(x_d[k, 0], x_d[k, 1], color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label="desired")
    lo, hi = x_d[:, :2].min(axis=0) - 0.15, x_d[:, :2].max(axis=0) + 0.15
    a1.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="x [m]", ylabel="y [m]")
    a1.set_aspect("equal")
    arts = {"path": a1.plot([], [], lw=1.0, label="actual")[0], "axes": (a2, a3), "end": []}
    a1.legend(fontsize=style.SMALL_FONT, loc="lower left")
    arts["pos"] = a2.semilogy([], [], lw=1.0)[0]
    arts["ori"] = a3.semilogy([], [], lw=1.0)[0]
    a2.set_ylabel(r"$\|p_d - p\|$ [m]")
    a3.set_ylabel(r"$|\varphi_d - \varphi|$ [rad]")
    for ax in (a2, a3):
        ax.set_xlabel("t [s]")
        ax.grid(True, alpha=0.3)
        arts["end"].append(ax.axvline(0.0, color="k", ls=":", lw=1.0, visible=False))
    _update_clik(arts, result)
    return arts


def _update_clik(arts, result):
    c = style.METHOD_COLORS.get(result.method, "k")
    k = slice(None, None, max(1, len(result.t) // _LIVE_POINTS))
    t, x, e = result.t[k], result.x[k], (result.x_d - result.x)[k]
    arts["path"].set_data(x[:, 0], x[:, 1])
    arts["pos"].set_data(t, np.maximum(np.linalg.norm(e[:, :3], axis=1), _FLOOR))
    arts["ori"].set_data(t, np.maximum(np.abs(e[:, 3]), _FLOOR))
    stopped = diverged(result)
    arts["t_end"] = max(arts.get("t_end", 0.0), float(result.t[-1]))
    for line in (arts["path"], arts["pos"], arts["ori"]):
        line.set_color(c)
    for line, ax in zip(arts["end"], arts["axes"]):
        line.set_xdata([result.t[-1]] * 2)
        line.set_visible(bool(stopped))
        ax.set_xlim(result.t[0], arts["t_end"])
        y = line.axes.get_lines()[0].get_ydata()
        ax.set_ylim(max(_FLOOR, 0.5 * float(np.min(y))), 2.0 * float(np.max(y)))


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


def clik_live(duration=30.0):
    """Live CLIK tuning (needs a kernel): method, gains and step.

    Controls: the method; ``K`` (first-order methods only); ``zeta`` and ``omega_n`` (second order
    only: ``K_P = omega_n^2``, ``K_D = 2 zeta omega_n``); the step ``dt``. Controls that do not apply
    to the method are disabled. Before each run the discrete stability bound
    (:func:`scara.experiments.clik_verdict`) goes to the message line; the run then goes ahead with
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
    omega0 = float(np.sqrt(book["second_order"]["KP"]))
    zeta0 = float(damping_ratio(book["second_order"]["KP"], book["second_order"]["KD"]))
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
        KP, KD = _second_order_gains(zeta, omega_n)
        gains = {"KP": KP, "KD": KD} if method == "second_order" else {"K": K}
        verdict = experiments.clik_verdict(method, dt=dt, duration=duration, **gains)
        text = ("stable: " if verdict.stable else "WARNING, unstable: ") + verdict.message
        result, note = experiments.run_or_partial(experiments.clik, method, dt=dt, duration=duration, check=False,
                                                  **gains)
        if result is None:
            raise ScaraValueError(f"{text}. {note}")
        return result, text + (f". {note}" if note else "")

    second = {"zeta": True, "omega_n": True, "K": False}
    applies = {name: (lambda v, s=s: (v["method"] == "second_order") == s) for name, s in second.items()}
    return live_figure(compute, _draw_clik, _update_clik, controls, applies=applies, figsize=style.figsize(0.36))


# ----------------------------------------------------------------------------- redundancy
def _draw_redundancy(fig, runs):
    base, run, theta4_pref, robot = runs
    a1, a2 = fig.subplots(2, 1, sharex=True)
    k = slice(None, None, max(1, len(base.t) // _LIVE_POINTS))
    a1.plot(base.t[k], base.q[k, 3], color=style.DESIRED_COLOR, lw=2.5, alpha=0.7, label="no secondary task")
    a2.plot(base.t[k], robot.singular_value_ratio(base.q[k], "xyz"), color=style.DESIRED_COLOR, lw=2.5)
    c = style.METHOD_COLORS["pseudoinverse"]
    arts = {
        "q4": a1.plot([], [], color=c, lw=1.2, label="with secondary task")[0],
        "pref": a1.axhline(0.0, color=c, ls=":", lw=1.0, label=r"$\theta_{4,pref}$"),
        "ratio": a2.plot([], [], color=c, lw=1.2, ls="--")[0],
        "title": a1.set_title("", fontsize=style.SMALL_FONT), "axes": (a1, a2), "robot": robot, "base": base,
    }
    a1.set_ylabel(r"$\theta_4$ [rad]")
    a1.legend(fontsize=style.SMALL_FONT, loc="upper right")
    a2.set_ylabel(r"$\sigma_{\min}/\sigma_{\max}$ of $J_P$")
    a2.set_xlabel("t [s]")
    _update_redundancy(arts, runs)
    return arts


def _update_redundancy(arts, runs):
    base, run, theta4_pref, robot = runs
    k = slice(None, None, max(1, len(run.t) // _LIVE_POINTS))
    arts["q4"].set_data(run.t[k], run.q[k, 3])
    arts["pref"].set_ydata([theta4_pref] * 2)
    arts["pref"].set_visible(bool(run.gains["kc"][3] > 0))
    arts["ratio"].set_data(run.t[k], robot.singular_value_ratio(run.q[k], "xyz"))
    dq = np.abs(run.q - base.q).max(axis=0)
    dp = np.linalg.norm(run.x[:, :3] - base.x[:, :3], axis=1).max()
    arts["title"].set_text(f"max |Δθ1|, |Δθ2|, |Δd3|, |Δθ4| = {', '.join(f'{v:.2g}' for v in dq)}; "
                           f"max end-effector difference {dp:.2g} m")
    for ax in arts["axes"]:
        ax.relim()
        ax.autoscale_view()


def redundancy_figure(base, run, theta4_pref=0.0, robot=None, figsize=None):
    """A null-space run against the plain minimum-norm run.

    Parameters
    ----------
    base, run : ClikResult
        From :func:`scara.experiments.redundancy` without and with secondary objectives.
    theta4_pref : float
        Preferred wrist angle of ``run``, rad (drawn when its ``kc`` is positive).
    robot : Scara, optional
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Top: ``theta4(t)`` of both runs; bottom: ``sigma_min / sigma_max`` of both; the title gives
        the largest joint and end-effector differences.
    """
    from ..robot import Scara

    fig = _new_figure(figsize or style.figsize(0.6))
    _draw_redundancy(fig, (base, run, theta4_pref, robot or Scara()))
    return fig


def redundancy_live(k0=5.0, kc=1.0, theta4_pref=0.5, duration=30.0):
    """Live null-space tuning (needs a kernel): ``k0``, the wrist gain ``kc`` and ``theta4_pref``.

    Parameters
    ----------
    k0, kc, theta4_pref : float
        Initial values of the controls (see :func:`scara.experiments.redundancy`).
    duration : float
        Length of the runs, s.

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.live_figure`.
    """
    import ipywidgets as widgets

    from ..robot import Scara
    from .widgets import live_figure

    robot = Scara()
    base = experiments.redundancy(duration=duration, robot=robot)
    kw = style.slider_layout()
    controls = {
        "k0": widgets.FloatSlider(k0, min=0.0, max=50.0, step=1.0, description="k0", **kw),
        "kc": widgets.FloatSlider(kc, min=0.0, max=10.0, step=0.1, description="kc [1/s]", **kw),
        "theta4_pref": widgets.FloatSlider(theta4_pref, min=-3.0, max=3.0, step=0.1, description="θ4 pref [rad]", **kw),
    }

    def compute(k0, kc, theta4_pref):
        run = experiments.redundancy(k0=k0, kc=kc, theta4_pref=theta4_pref, duration=duration, robot=robot)
        return base, run, theta4_pref, robot

    return live_figure(compute, _draw_redundancy, _update_redundancy, controls,
                       applies={"theta4_pref": lambda v: v["kc"] > 0}, figsize=style.figsize(0.6))


# ----------------------------------------------------------------------------- static sliders
def transpose_gain_slider(fractions=(0.2, 0.4, 0.6, 0.8, 0.95, 1.02, 1.1, 1.3), dt=1e-3, duration=5.0, dpi=None):
    """A precomputed slider over the transpose gain, up to and beyond its bound; works on a static page.

    Parameters
    ----------
    fractions : sequence of float
        Gains as fractions of :func:`scara.experiments.transpose_gain_bound` (at most 10 keeps the page light).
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
        ax.legend(fontsize=style.SMALL_FONT, loc="upper right",
                  labels=["position error norm [m]", "|orientation error| [rad]"])
        state = "stable" if verdict.stable else "beyond the bound"
        stop = f"; {note.split(';')[0]}" if note else ""
        ax.set_title(f"K = {K:.0f} 1/s = {K / bound:.2f} x bound ({state}){stop}")
        return fig

    values = [f * bound for f in fractions]
    return static_slider(values, draw, description="transpose K [1/s]", fmt="{:.0f}", dpi=dpi)


def damping_slider(zetas=(0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0), KP=None, dt=1e-3, tmax=0.6, dpi=None):
    """A precomputed slider over the second order's damping ratio; works on a static page.

    Parameters
    ----------
    zetas : sequence of float
        Damping ratios, ``K_D = 2 zeta sqrt(K_P)`` (at most 10 keeps the page light).
    KP : float, optional
        Proportional gain, 1/s^2 (default :data:`scara.experiments.BOOK_GAINS`).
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

    KP = experiments.BOOK_GAINS["second_order"]["KP"] if KP is None else KP

    def draw(zeta):
        r = experiments.clik("second_order", KP=KP, KD=2.0 * zeta * np.sqrt(KP), dt=dt, duration=tmax + dt)
        return plot_error_prediction(r, axis=0, tmax=tmax, figsize=style.figsize(0.4))

    return static_slider(zetas, draw, description="ζ", fmt="{:.2g}", dpi=dpi)


def wrist_gain_slider(gains=(0.0, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0), theta4_pref=0.5, dpi=None):
    """A precomputed slider over the wrist task's gain ``kc``; works on a static page.

    Parameters
    ----------
    gains : sequence of float
        Values of ``kc``, 1/s (at most 10 keeps the page light).
    theta4_pref : float
        Preferred wrist angle, rad.
    dpi : int, optional
        Resolution of the images.

    Returns
    -------
    ipywidgets.VBox
        ``children == (slider, stack)`` of :func:`redundancy_figure` images.
    """
    from ..robot import Scara
    from .widgets import static_slider

    robot = Scara()
    base = experiments.redundancy(robot=robot)

    def draw(kc):
        run = experiments.redundancy(kc=kc, theta4_pref=theta4_pref, robot=robot)
        return redundancy_figure(base, run, theta4_pref, robot, figsize=style.figsize(0.55))

    return static_slider(gains, draw, description="kc [1/s]", fmt="{:g}", dpi=dpi)
