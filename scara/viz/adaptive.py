"""Figures of the adaptive-control chapter (report section 7, Figs. 13 and 14).

Every function takes results of :mod:`scara.experiments.joint_control` (or arrays computed from them) and
draws; the two widgets run the experiment themselves. Colours and sizes come from :mod:`scara.viz.style`,
the time plots from :mod:`scara.viz.timeseries`.

* :func:`plot_adaptation`: report Fig. 13, the estimates under two choices of ``K_pi``;
* :func:`plot_z_tracking`: report Fig. 14b, the height and its error at the start and over the path;
* :func:`plot_excitation`: the eigenvalues of ``int Y^T Y dt`` and the excitation of each base parameter;
* :func:`plot_payload_convergence`: the payload parameter's relative error for several payloads;
* :func:`comparison_table`: the joint-space controllers side by side (Markdown);
* :func:`payload_gain_slider` (static) and :func:`adaptive_live` (needs a kernel).
"""

import numpy as np

from ..constants import PATH_DURATION, PAYLOAD
from . import style
from . import timeseries as vts
from .blitting import steady_limits
from .tables import markdown_table

__all__ = [
    "BASE_LABELS", "plot_adaptation", "plot_z_tracking", "plot_excitation", "plot_payload_convergence",
    "comparison_table", "payload_gain_slider", "adaptive_live",
]

BASE_LABELS = (
    r"$\beta_1$ joint-1 inertia", r"$\beta_2$ link-2 inertia", r"$\beta_3 = m_{l2}\, l_2$", r"$\beta_4$ stage mass",
    r"$\beta_5 = I_{l4}$", r"$\beta_6 = I_{m2}$", r"$\beta_7 = I_{m3}$", r"$\beta_8 = I_{m4}$",
)
"""Short legend names of the 8 base parameters, in the order of ``scara._generated.BASE_NAMES``."""

_O = style.OKABE_ITO
_COLORS = [_O["blue"], _O["sky_blue"], _O["bluish_green"], style.CONTROLLER_COLORS["adaptive"], _O["black"],
           _O["orange"], _O["reddish_purple"], "0.5"]
"""One colour per base parameter (no yellow: it does not show on white)."""


def _stage_index():
    from ..control.adaptive import PAYLOAD_INDEX

    return PAYLOAD_INDEX["base"]


def plot_adaptation(equal, payload_only, truth, pi0, labels=BASE_LABELS, tlim=(0.0, 3.0), figsize=None):
    """Report Fig. 13: (a) every base estimate over its start under equal ``K_pi``; (b) the stage mass.

    Parameters
    ----------
    equal, payload_only : SimResult
        Adaptive runs with equal eigenvalues of ``K_pi`` and with only the stage mass adapting
        (``extras["pi_hat"]`` (N, 8)).
    truth, pi0 : (8,) arrays
        True base parameters (payload included) and the initial estimate (no payload).
    labels : sequence of 8 str
    tlim : (float, float)
        Time window of panel (b), s.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes ``[a, b]``: line ``j`` of (a) is ``equal.extras["pi_hat"][:, j] / pi0[j]``; (b) holds the stage
        mass of ``equal`` and ``payload_only`` (kg), then the true value.
    """
    import matplotlib.pyplot as plt

    i = _stage_index()
    fig, (a, b) = plt.subplots(1, 2, figsize=figsize or style.figsize(0.5), layout="constrained")
    ratio = equal.extras["pi_hat"] / np.asarray(pi0)[None, :]
    for j, lab in enumerate(labels):
        a.plot(equal.t, ratio[:, j], color=_COLORS[j % len(_COLORS)], lw=2.2 if j == i else 1.2, label=lab)
    a.set_yscale("log")
    a.set_ylim(0.5, 3e4)  # room above the curves for the legend
    a.set(xlabel="t [s]", ylabel=r"$\hat\beta_k(t) / \hat\beta_k(0)$", title=r"(a) equal eigenvalues of $K_\pi$")
    a.grid(True, which="major", alpha=0.3)
    a.legend(fontsize=style.SMALL_FONT, ncols=2, loc="upper left")
    colors = [style.OKABE_ITO["sky_blue"], style.CONTROLLER_COLORS["adaptive"]]
    vts.plot_estimates([equal, payload_only], i, truth=float(truth[i]), labels=["equal", "payload only"], ax=b,
                       ylabel=r"$\hat\beta_4$ stage mass [kg]", colors=colors)
    b.set_xlim(*tlim)
    b.set_title(r"(b) only $\beta_4$ adapts")
    b.legend(fontsize=style.SMALL_FONT, loc="center right")
    return fig


def plot_z_tracking(results, labels, tlim=(0.0, 3.0), figsize=None):
    """Report Fig. 14b: the height at the start (desired against actual) and ``|z_d - z|`` over the whole run.

    Parameters
    ----------
    results : list of SimResult
        The first is the run whose height panel (a) shows against the desired one; panel (b) shows every run.
    labels : list of str
        One per result.
    tlim : (float, float)
        Window of panel (a), s.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes ``[a, b]``: (a) lines desired ``z_d``, then ``z`` of each result (mm); (b) line ``i`` is
        ``|z_d - z|`` of ``results[i]`` (m).
    """
    import matplotlib.pyplot as plt

    results = vts.as_list(results)
    labels = vts.result_labels(results, labels)
    colors = [style.CONTROLLER_COLORS["adaptive"], style.OKABE_ITO["sky_blue"], style.OKABE_ITO["orange"],
              style.OKABE_ITO["reddish_purple"]][:len(results)]
    fig, (a, b) = plt.subplots(1, 2, figsize=figsize or style.figsize(0.42), layout="constrained")
    k = (results[0].t >= tlim[0]) & (results[0].t <= tlim[1])
    r0 = results[0]
    a.plot(r0.t[k], 1e3 * r0.x_d[k, 2], color=style.DESIRED_COLOR, lw=2.5, alpha=0.7, label="desired")
    for r, lab, c in zip(results, labels, colors):
        kk = (r.t >= tlim[0]) & (r.t <= tlim[1])
        a.plot(r.t[kk], 1e3 * r.x[kk, 2], color=c, lw=1.1, label=lab)
    a.set(xlabel="t [s]", ylabel="z [mm]", title="(a) height at the start")
    a.legend(fontsize=style.SMALL_FONT, loc="best")
    for r, lab, c in zip(results, labels, colors):
        b.plot(r.t, np.maximum(np.abs(r.e[:, 2]), 1e-10), color=c, lw=1.0, label=lab)
    b.set_yscale("log")
    b.set(xlabel="t [s]", ylabel=r"$|z_d - z|$ [m]", title="(b) height error")
    for ax in (a, b):
        ax.grid(True, which="major", alpha=0.3)
    return fig


def plot_excitation(eig_base, eig_full, column_energy, labels=BASE_LABELS, floor=1e-12, figsize=None):
    """Persistency of excitation along the path: eigenvalues of ``int Y^T Y dt`` and its diagonal.

    Parameters
    ----------
    eig_base, eig_full : (8,) and (20,) arrays
        Eigenvalues (ascending) for the base parameters and the report's 20-vector
        (:func:`scara.control.adaptive.excitation`), parameter units squared times N^2 m^2 s.
    column_energy : (8,) array
        Diagonal of ``int Y^T Y dt`` for the base parameters: how strongly the path excites each one alone.
    labels : sequence of 8 str
    floor : float
        Eigenvalues below ``floor`` times the largest are round-off of an exact zero: drawn at that level,
        as open markers.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes ``[a, b]``: (a) lines base eigenvalues, full non-zero eigenvalues, full zero eigenvalues (at
        the floor); (b) one bar per base parameter.
    """
    import matplotlib.pyplot as plt

    eb, ef = np.asarray(eig_base, dtype=float), np.asarray(eig_full, dtype=float)
    fig, (a, b) = plt.subplots(1, 2, figsize=figsize or style.figsize(0.48), layout="constrained",
                               width_ratios=[1, 1.1])
    level = floor * ef.max()
    zero = ef < level
    kb, kf = np.arange(1, eb.size + 1), np.arange(1, ef.size + 1)
    a.plot(kb + ef.size - eb.size, eb, "o", color=style.CONTROLLER_COLORS["adaptive"], ms=7, label="8 base")
    a.plot(kf[~zero], ef[~zero], "x", color=style.OKABE_ITO["blue"], ms=7, mew=1.5, label="report's 20")
    a.plot(kf[zero], np.full(zero.sum(), level), "v", mfc="none", color=style.OKABE_ITO["blue"], ms=7,
           label=f"zero (drawn at {floor:.0e} max)")
    a.set_yscale("log")
    a.set(xlabel="eigenvalue number (ascending)", ylabel=r"eigenvalue of $\int Y^T Y\,dt$",
          title="(a) eigenvalues along the path")
    a.legend(fontsize=style.SMALL_FONT, loc="center left")
    ce = np.asarray(column_energy, dtype=float)
    y = np.arange(ce.size)[::-1]
    b.barh(y, ce, color=[style.CONTROLLER_COLORS["adaptive"] if j == _stage_index() else "0.6" for j in range(ce.size)])
    b.set_xscale("log")
    b.set_yticks(y, labels)
    b.set(xlabel=r"$(\int Y^T Y\,dt)_{kk}$", title="(b) excitation of each base parameter")
    for ax in (a, b):
        ax.grid(True, which="major", alpha=0.3)
    return fig


def plot_payload_convergence(results, truths, labels, figsize=None):
    """Relative error of the stage-mass estimate over time, one line per payload.

    Parameters
    ----------
    results : list of SimResult
        Adaptive runs (payload-only ``K_pi``), one per payload.
    truths : list of float
        True stage mass of each run, kg.
    labels : list of str
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        One axis; line ``i`` is ``|beta4_hat - truth_i| / truth_i`` of ``results[i]``, then the 2 % level.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.4), layout="constrained")
    for r, m, lab, c in zip(results, truths, labels, _COLORS):
        vts.plot_estimates(r, _stage_index(), truth=float(m), labels=[lab], relative=True, ax=ax, colors=[c],
                           ylabel=r"$|\hat\beta_4 - \beta_4| / \beta_4$")
    ax.axhline(0.02, color=style.REFERENCE_COLOR, ls="--", lw=1.0, label="2 %")
    ax.legend(fontsize=style.SMALL_FONT, loc="upper right")
    return fig


def _mm(v):
    return f"{1e3 * v:.3g}"


def comparison_table(rows):
    """The joint-space controllers side by side, as a Markdown table.

    Parameters
    ----------
    rows : list of dict
        From :func:`scara.experiments.joint_control.joint_space_comparison`.

    Returns
    -------
    str
        Columns: controller, friction, position error RMS and max (mm), torque RMS of joints 1, 2, 4
        (N m) and force RMS of joint 3 (N), chattering (largest share of torque power above 50 Hz, %).
    """
    header = ["controller", "friction", "error RMS [mm]", "max [mm]", "τ1 / τ2 / τ4 RMS [N m]", "f3 RMS [N]",
              "chattering [%]"]
    body = [[r["controller"], "on" if r["friction"] else "off", _mm(r["position_rms"]), _mm(r["position_max"]),
             " / ".join(f"{r['torque_rms'][j]:.3g}" for j in (0, 1, 3)), f"{r['torque_rms'][2]:.4g}",
             f"{100 * r['chattering']:.2g}"] for r in rows]
    return markdown_table(header, body)


def _payload_run(K_pi, payload, duration, K_D=None, Lambda=None, others=None):
    """A run with ``K_pi`` on the stage mass (``others``: the other seven, ``None`` frozen); ``(result, message)``."""
    from ..control.adaptive import PAYLOAD_INDEX, Gains
    from ..errors import SimulationDiverged
    from ..experiments.joint_control import adaptive_control

    k = np.asarray(Gains.payload_only(K_pi=K_pi).K_pi, dtype=float)
    if others is not None:
        k = np.where(np.arange(k.size) == PAYLOAD_INDEX["base"], k, others)
    try:
        return adaptive_control(K_pi=tuple(k), K_D=K_D, Lambda=Lambda, payload=payload, duration=duration), None
    except SimulationDiverged as exc:
        return exc.result, f"diverged at t = {exc.time:.3f} s"


def _truth(payload):
    from ..control.adaptive import initial_estimate
    from ..params import ScaraParameters

    return float(initial_estimate(ScaraParameters().with_payload(payload))[_stage_index()])


def payload_gain_slider(gains=(3e-4, 1e-3, 3e-3, 1e-2, 5e-2, 0.3, 1.0, 10.0), payload=PAYLOAD, duration=3.0,
                        dpi=None):
    """Static slider over the stage-mass entry of ``K_pi`` (the others frozen): estimate and height error.

    Parameters
    ----------
    gains : sequence of float
        ``K_pi`` entries of the stage mass, N m/kg^2 (the book's default is
        ``scara.control.adaptive.Gains.K_PI_PAYLOAD``).
    payload : float
        kg.
    duration : float
        Length of each run, s (the estimate settles in the first seconds).
    dpi : int, optional

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.static_slider`.
    """
    import matplotlib.pyplot as plt

    from .widgets import static_slider

    truth = _truth(payload)

    def draw(k):
        r, msg = _payload_run(k, payload, duration)
        fig, (a, b) = plt.subplots(1, 2, figsize=style.figsize(0.36), layout="constrained")
        vts.plot_estimates(r, _stage_index(), truth=truth, labels=["estimate"], ax=a, ylabel=r"$\hat\beta_4$ [kg]",
                           colors=[style.CONTROLLER_COLORS["adaptive"]])
        a.set_ylim(truth - 6.0, truth + 6.0)
        a.legend(fontsize=style.SMALL_FONT, loc="upper right", ncols=2)
        b.plot(r.t, np.maximum(np.abs(r.e[:, 2]), 1e-10), color=style.CONTROLLER_COLORS["adaptive"], lw=1.0)
        b.set_yscale("log")
        b.set_ylim(1e-10, 1e-1)
        b.set(xlabel="t [s]", ylabel=r"$|z_d - z|$ [m]")
        b.grid(True, which="major", alpha=0.3)
        est = r.extras["pi_hat"][-1, _stage_index()]
        note = msg or f"estimate at {r.t[-1]:.0f} s: {est:.4g} kg (true {truth:.4g} kg)"
        fig.suptitle(rf"$K_\pi$ entry {k:.0e}: {note}", fontsize=style.FONT)
        return fig

    return static_slider(list(gains), draw, description="K_pi of the stage mass", fmt="{:.0e}", dpi=dpi,
                         initial=list(gains).index(5e-2) if 5e-2 in gains else 0)


_LIVE_LABEL_X = -0.22
"""Position of the live figure's y labels, axes fraction (about 60 px left of each axis)."""


def _draw_live(fig, r):
    a, b = fig.subplots(1, 2)
    c = style.CONTROLLER_COLORS["adaptive"]
    arts = {"est": a.plot([], [], color=c, lw=1.2, label="estimate")[0],
            "truth": a.axhline(0.0, color=style.REFERENCE_COLOR, ls="--", lw=1.0, label="true value"),
            "err": b.semilogy([], [], color=c, lw=0.9)[0], "axes": (a, b)}
    a.set(xlabel="t [s]", ylabel=r"$\hat\beta_4$ stage mass [kg]")
    a.legend(fontsize=style.SMALL_FONT, loc="lower right")
    b.set(xlabel="t [s]", ylabel=r"$|z_d - z|$ [m]")
    for ax in (a, b):
        ax.grid(True, which="major", alpha=0.3)
        # The live figure is laid out once (scara.viz.widgets.LiveFigure): each y label is placed where
        # tick labels of six characters (a diverging estimate's "-20000", "10^-11") leave it room, so
        # a later run's wider tick labels neither push it out of the figure nor run into it.
        ax.yaxis.set_label_coords(_LIVE_LABEL_X, 0.5)
    # plain numbers, no offset or multiplier above the axis (the fixed layout has no room for it)
    a.ticklabel_format(axis="y", style="plain", useOffset=False)
    _update_live(arts, r)
    return arts


def _update_live(arts, r):
    k = slice(None, None, max(1, len(r.t) // style.LIVE_POINTS))
    t, est = r.t[k], r.extras["pi_hat"][k, _stage_index()]
    err = np.maximum(np.abs(r.e[k, 2]), 1e-10)
    arts["est"].set_data(t, est)
    truth = r.payload_truth
    arts["truth"].set_ydata([truth, truth])
    arts["err"].set_data(t, err)
    a, b = arts["axes"]
    # views kept while the curves fit them (the frame is then not redrawn: the update blits)
    for ax in (a, b):
        steady_limits(ax, 0.0, max(float(r.t[-1]), 1e-3), axis="x", slack=0.0, pad=0.0)
    lo, hi = min(float(est.min()), truth), max(float(est.max()), truth)
    steady_limits(a, lo - 0.5, hi + 0.5)
    steady_limits(b, float(err.min()), float(err.max()), slack=0.5, pad=0.5)


class _Run:
    """A result with the true stage mass of its payload attached (for the live figure's truth line)."""

    def __init__(self, result, truth):
        self.t, self.e, self.extras, self.payload_truth = result.t, result.e, result.extras, truth


def adaptive_live(duration=PATH_DURATION):
    """Live adaptive control (needs a kernel): ``K_pi`` of the stage mass and the others, ``K_D``, ``Lambda``, payload.

    ``K_D`` is a factor on the book's default (per joint, :class:`scara.control.adaptive.Gains`); the other
    seven parameters adapt only when their box is ticked. The message line gives the final estimate and
    the position error, or when the run diverged.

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

    from ..control.adaptive import Gains
    from ..sim import error_stats
    from .widgets import live_figure

    default = Gains()
    kw = style.slider_layout()
    controls = {
        "K_pi": widgets.FloatLogSlider(value=Gains.K_PI_PAYLOAD, base=10, min=-4, max=1, step=0.25,
                                       description="K_pi stage mass", readout_format=".1e", **kw),
        "adapt_others": widgets.Checkbox(value=False, description="adapt the other seven"),
        "K_pi_others": widgets.FloatLogSlider(value=float(default.K_pi), base=10, min=3, max=8, step=0.25,
                                              description="K_pi others", readout_format=".1e", **kw),
        "KD_scale": widgets.FloatLogSlider(value=1.0, base=10, min=-0.6, max=0.6, step=0.05,
                                           description="K_D factor", **kw),
        "Lambda": widgets.FloatSlider(value=float(default.Lambda[0]), min=1.0, max=40.0, step=1.0,
                                      description="Λ [1/s]", **kw),
        "payload": widgets.FloatSlider(value=4.0, min=0.0, max=10.0, step=0.5, description="payload [kg]", **kw),
    }

    def compute(K_pi, adapt_others, K_pi_others, KD_scale, Lambda, payload):
        r, msg = _payload_run(K_pi, payload, duration, K_D=tuple(KD_scale * np.asarray(default.K_D)), Lambda=Lambda,
                              others=K_pi_others if adapt_others else None)
        truth = _truth(payload)
        if msg is None:
            est = r.extras["pi_hat"][-1, _stage_index()]
            settle = min(1.0, 0.5 * float(r.t[-1]))
            rms = error_stats(r, settle)["position_rms"]
            msg = (f"final estimate {est:.4g} kg (true {truth:.4g} kg); position error RMS after {settle:.2g} s: "
                   f"{1e3 * rms:.3g} mm")
        return _Run(r, truth), msg

    return live_figure(compute, _draw_live, _update_live, controls,
                       applies={"K_pi_others": lambda v: v["adapt_others"]})
