"""Figures and widgets of the redundancy chapter: position-only CLIK with null-space objectives.

* :func:`plot_singular_value_ratio`: ``sigma_min / sigma_max`` along the path (report Fig. 10);
* :func:`redundancy_figure`: a null-space run against the plain minimum-norm run;
* :func:`redundancy_live`: live tuning of ``k_0``, ``k_c`` and ``theta4_pref`` (needs a kernel);
* :func:`wrist_gain_slider`: a precomputed slider over ``k_c`` that works on the static page.
"""

import numpy as np
from matplotlib.ticker import FormatStrFormatter

from .. import experiments, study
from ..constants import PATH_DURATION
from ..sim.metrics import run_deviation
from . import style
from .blitting import steady_limits
from .timeseries import as_list, legend_above, result_labels

style.apply()

__all__ = ["plot_singular_value_ratio", "redundancy_figure", "redundancy_live", "wrist_gain_slider"]


def _new_figure(figsize):
    import matplotlib.pyplot as plt

    return plt.figure(figsize=figsize, layout="constrained")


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
    legend_above(fig, ax)
    return fig


def _draw_redundancy(fig, runs):
    base, run, theta4_pref, robot = runs
    a1, a2 = fig.subplots(2, 1, sharex=True)
    k = slice(None, None, max(1, len(base.t) // style.LIVE_POINTS))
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
    legend_above(fig, a1)
    a2.set_ylabel(r"$\sigma_{\min}/\sigma_{\max}$ of $J_P$")
    a2.set_xlabel("t [s]")
    a2.set_xlim(base.t[0], base.t[-1])
    # the layout is computed once: tick labels of one width and labels at a fixed place keep the
    # axis labels inside the figure whatever range a later run needs
    for ax in (a1, a2):
        ax.yaxis.set_major_formatter(FormatStrFormatter("%.2f"))
        ax.yaxis.set_label_coords(-0.1, 0.5)
    _update_redundancy(arts, runs)
    return arts


def _update_redundancy(arts, runs):
    base, run, theta4_pref, robot = runs
    k = slice(None, None, max(1, len(run.t) // style.LIVE_POINTS))
    arts["q4"].set_data(run.t[k], run.q[k, 3])
    arts["pref"].set_ydata([theta4_pref] * 2)
    arts["pref"].set_visible(bool(run.gains["k_c"][3] > 0))
    arts["ratio"].set_data(run.t[k], robot.singular_value_ratio(run.q[k], "xyz"))
    dq, dp = run_deviation(run, base)
    arts["title"].set_text(f"max |Δθ1|, |Δθ2|, |Δd3|, |Δθ4| = {', '.join(f'{v:.2g}' for v in dq)}; "
                           f"max end-effector difference {dp:.2g} m")
    for ax, fixed in zip(arts["axes"], (arts.get("theta4_range"), None)):
        if fixed is None:
            y = np.concatenate([line.get_ydata() for line in ax.get_lines() if line.get_visible()])
            steady_limits(ax, float(y.min()), float(y.max()))


def redundancy_figure(base, run, theta4_pref=0.0, robot=None, figsize=None):
    """A null-space run against the plain minimum-norm run.

    Parameters
    ----------
    base, run : ClikResult
        From :func:`scara.experiments.redundancy() <scara.experiments.inverse_kinematics.redundancy>` without and with
        secondary objectives.
    theta4_pref : float
        Preferred wrist angle of ``run``, rad (drawn when its ``k_c`` is positive).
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


def redundancy_live(k_0=5.0, k_c=1.0, theta4_pref=0.5, duration=PATH_DURATION):
    """Live null-space tuning (needs a kernel): the wrist gain ``k_c`` and ``theta4_pref``.

    The manipulability gain ``k_0`` is not a control: with the position task the null space of ``J_P``
    is the wrist axis, along which the manipulability gradient is zero, so ``k_0`` cannot change the
    figure (the chapter shows this to round-off); it is kept at its given value.

    Parameters
    ----------
    k_0 : float
        Manipulability-gradient gain of every run (see
        :func:`scara.experiments.redundancy() <scara.experiments.inverse_kinematics.redundancy>`).
    k_c, theta4_pref : float
        Initial values of the controls: wrist gain, 1/s, and preferred wrist angle, rad.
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
        "k_c": widgets.FloatSlider(k_c, min=0.0, max=10.0, step=0.1, description="k_c [1/s]", **kw),
        "theta4_pref": widgets.FloatSlider(theta4_pref, min=-3.0, max=3.0, step=0.1, description="θ4 pref [rad]", **kw),
    }

    def compute(k_c, theta4_pref):
        run = experiments.redundancy(k_0=k_0, k_c=k_c, theta4_pref=theta4_pref, duration=duration, robot=robot)
        return base, run, theta4_pref, robot

    box = live_figure(compute, _draw_redundancy, _update_redundancy, controls,
                      applies={"theta4_pref": lambda v: v["k_c"] > 0}, figsize=style.figsize(0.6))
    # the wrist panel keeps the preferred angle's whole range: the curve and the target move in one frame
    pref = controls["theta4_pref"]
    lo, hi = min(pref.min, float(base.q[:, 3].min())), max(pref.max, float(base.q[:, 3].max()))
    box.live.artists["theta4_range"] = (lo - 0.1, hi + 0.1)
    wrist = box.live.artists["axes"][0]
    wrist.set_ylim(lo - 0.1, hi + 0.1)
    wrist.yaxis.set_major_formatter(FormatStrFormatter("%.1f"))
    return box


def wrist_gain_slider(gains=(0.0, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0), theta4_pref=0.5, dpi=None):
    """A precomputed slider over the wrist task's gain ``k_c``; works on a static page.

    Parameters
    ----------
    gains : sequence of float
        Values of ``k_c``, 1/s (at most 10 keeps the page light).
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

    runs = dict(zip(gains, study.run_many(experiments.redundancy, [{"k_c": float(k)} for k in gains],
                                          fixed={"theta4_pref": theta4_pref, "robot": robot})))

    def draw(k_c):
        run = runs[k_c]
        return redundancy_figure(base, run, theta4_pref, robot, figsize=style.figsize(0.55))

    return static_slider(gains, draw, description="k_c [1/s]", fmt="{:g}", dpi=dpi)
