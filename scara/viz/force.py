"""Figures of direct force control and parallel force/position control (report sections 8.2 to 8.4).

Force against its reference, the free directions, the live figure of the direct schemes and the slider
of the PI's integral gain. Draws what :mod:`scara.experiments.interaction` returns; computes nothing a
test should check. The impedance's figures are in :mod:`scara.viz.impedance`, the drag of the tip in
:mod:`scara.viz.drag`.
"""

from .. import study
from ..constants import F_D
from ..errors import ScaraValueError
from . import style
from .blitting import steady_limits
from .gain_sliders import decimate, gain_slider
from .timeseries import as_list, legend_above, result_colors, result_labels

__all__ = ["plot_force_tracking", "plot_free_directions", "force_live", "integral_gain_slider"]


def _fz(result):
    return result.extras["f_e"][:, 2]


def plot_force_tracking(results, labels=None, f_d=F_D[2], tlim=None, predictions=None, figsize=None,
                        difference=False):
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
    difference : bool
        Add a panel below with each later run's force minus the first run's, N, on its own scale (where
        the curves coincide at the force's scale). Needs two runs or more sampled at the same times.

    Returns
    -------
    matplotlib.figure.Figure
        One axes: each run's force along ``z0`` and the reference; with ``difference``, a second axes
        below it, sharing the time axis.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``difference`` is asked for fewer than two runs or for runs with different times.
    """
    import matplotlib.pyplot as plt

    results = as_list(results)
    labels = result_labels(results, labels)
    if difference:
        _check_difference(results)
        fig, (ax, ad) = plt.subplots(2, 1, sharex=True, height_ratios=[1.6, 1],
                                     figsize=figsize or style.figsize(0.5), layout="constrained")
    else:
        fig, ax = plt.subplots(figsize=figsize or style.figsize(0.36), layout="constrained")
    ax.axhline(f_d, color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label=f"$f_d$ = {f_d:g} N")
    for i, (r, lab, c) in enumerate(zip(results, labels, result_colors(results))):
        ax.plot(r.t, _fz(r), color=c, label=lab)
        if predictions is not None and predictions[i] is not None:
            ax.plot(*predictions[i], "--", color=style.REFERENCE_COLOR, lw=0.9,
                    label="linear model step response" if i == 0 else None)
    ax.set(xlabel="" if difference else "t [s]", ylabel=r"$f_{e,z}$ [N]")
    if tlim is not None:
        ax.set_xlim(*tlim)
    ax.grid(True, alpha=0.3)
    legend_above(fig, ax)  # inside, it would cover a force that settles low (k_I = 0)
    if difference:
        base = _fz(results[0])
        for r, c in zip(results[1:], result_colors(results)[1:]):
            ad.plot(r.t, _fz(r) - base, color=c)
        ad.axhline(0.0, color="0.5", lw=0.8)
        ad.set(xlabel="t [s]", ylabel=r"$\Delta f_{e,z}$ [N]")
        ad.set_title(f"minus the force of: {labels[0]}", fontsize=style.SMALL_FONT, loc="left")
        ad.grid(True, alpha=0.3)
    return fig


def _check_difference(results):
    import numpy as np

    if len(results) < 2:
        raise ScaraValueError(f"difference needs two runs or more, got {len(results)}")
    t0 = results[0].t
    for r in results[1:]:
        if r.t.shape != t0.shape or not np.allclose(r.t, t0):
            raise ScaraValueError("difference needs runs sampled at the same times, got runs whose times differ")


def plot_free_directions(results, labels=None, figsize=None):
    """``x(t)`` and ``y(t)`` of force-controlled runs against the path (report footnote 2).

    Parameters
    ----------
    results : SimResult or list of SimResult
    labels : list of str, optional
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes of ``x(t)`` and ``y(t)``.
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


def force_live(duration=3.0):
    """Live direct force control: the inner loop, ``C_F`` (PI or gain) and the plane's stiffness.

    Parameters
    ----------
    duration : float
        Simulated time, s.

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.live_figure`.
    """
    import ipywidgets as widgets

    from ..control import force
    from ..experiments import interaction as fc
    from .widgets import live_figure

    pg, vg, p = force.PositionLoopGains(), force.VelocityLoopGains(), fc.make_plane()
    controls = {
        "loop": widgets.ToggleButtons(options=list(force.LOOPS), value="position", description="inner loop"),
        "k_F": gain_slider("log", "k_F [m/N]", pg.k_F, 1e-6, 1e-3),
        "k_I": gain_slider("log", "k_I [m/(N s)]", pg.k_I, 1e-5, 1e-1),
        "K_F": gain_slider("log", "K_F [m/N]", vg.K_F, 1e-5, 2e-3),
        "K_e": gain_slider("log", "K_e [N/m]", p.stiffness, 500.0, 100000.0),
        "payload": gain_slider("lin", "payload [kg]", 0.0, 0.0, 8.0, 0.5),
    }
    applies = {"k_F": lambda v: v["loop"] == "position", "k_I": lambda v: v["loop"] == "position",
               "K_F": lambda v: v["loop"] == "velocity"}

    def compute(loop, k_F, k_I, K_F, K_e, payload):
        gains = dict(k_F=k_F, k_I=k_I) if loop == "position" else dict(K_F=K_F)
        r = fc.force_control(loop, K_e=K_e, payload=payload, duration=duration, **gains)
        cls = force.PositionLoopGains if loop == "position" else force.VelocityLoopGains
        pred = force.predicted_force(r.t, fc.make_plane(K_e=K_e), loop, cls(**gains))
        return decimate(r.t, _fz(r)), decimate(r.t, pred)

    def draw(fig, res):
        ax = fig.subplots()
        ax.axhline(F_D[2], color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label="$f_d$")
        (line,) = ax.plot(*res[0], color=style.CONTROLLER_COLORS["force"], label="simulation")
        (pred,) = ax.plot(*res[1], "--", color=style.REFERENCE_COLOR, lw=0.9, label="linear model (no payload)")
        ax.set(xlabel="t [s]", ylabel=r"$f_{e,z}$ [N]")
        ax.legend(fontsize=style.SMALL_FONT, loc="lower right")
        ax.grid(True, alpha=0.3)
        update((ax, line, pred), res)  # the first view is the one later runs keep
        return ax, line, pred

    def update(artists, res):
        ax, line, pred = artists
        line.set_data(*res[0])
        pred.set_data(*res[1])
        # the view kept while the curves fill half of it (a blit, and a scale to compare against)
        steady_limits(ax, 0.0, max(float(res[0][1].max()), float(res[1][1].max()), 45.0), slack=0.5)

    return live_figure(compute, draw, update, controls, applies=applies, title="direct force control")


def integral_gain_slider(values=(0.0, 3e-4, 1e-3, 2.4e-3, 5e-3, 1e-2), duration=3.0):
    """Static slider over the PI's integral gain ``k_I`` of the inner-position-loop scheme.

    Parameters
    ----------
    values : sequence of float
        ``k_I``, m/(N s).
    duration : float
        Time shown, s.

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.static_slider`.
    """
    from ..control import force
    from ..experiments import interaction as fc
    from .widgets import static_slider

    runs = dict(zip(values, study.run_many(fc.force_control, [{"k_I": float(k)} for k in values],
                                           fixed={"loop": "position", "duration": duration})))

    def draw(k_I):
        r = runs[k_I]
        pred = force.predicted_force(r.t, fc.make_plane(), "position", force.PositionLoopGains(k_I=k_I))
        fig = plot_force_tracking(r, labels=["inner position loop"], predictions=[(r.t, pred)])
        fig.axes[0].set_ylim(0, 60.0)
        fig.axes[0].set_title(f"$k_I$ = {k_I:g} m/(N s)")
        return fig

    return static_slider(values, draw, description="k_I [m/(N s)]", fmt="{:g}")
