"""Figures and widgets of the motion-control chapter: PD with gravity compensation and inverse dynamics.

The runs come from :mod:`scara.experiments.motion_control`, the Lyapunov function, the predictions and
the sampled-time limit from :mod:`scara.control`; this module only draws them:

* :func:`plot_lyapunov`: ``V(t)`` of a set-point run and its energy balance against the dissipated energy;
* :func:`plot_prediction`: simulated error against the linear error dynamics' prediction, and the difference;
* :func:`plot_spectral_radius`: the sampled error model's spectral radius against ``omega_n dt``;
* :func:`plot_height_error`: the vertical error along the path, with the predicted payload sag;
* :func:`payload_slider`: a precomputed slider over the payload (works on the static page);
* :func:`motion_live`: ``K_P``, ``K_D`` and the payload, live (needs a kernel).
"""

import functools

import numpy as np

from .. import study
from ..constants import DT, PATH_DURATION, PAYLOAD
from ..errors import ScaraValueError, SimulationDiverged
from . import style
from .blitting import steady_limits
from .timeseries import legend_above

style.apply()

__all__ = [
    "COLORS", "LABELS", "plot_lyapunov", "plot_prediction", "plot_spectral_radius", "plot_height_error",
    "payload_slider", "LIVE_DURATION", "motion_live",
]

COLORS = {
    "pd_gravity": style.OKABE_ITO["orange"], "computed_torque": style.OKABE_ITO["blue"],
    "operational_space": style.OKABE_ITO["reddish_purple"],
}
"""One colour per controller of the chapter (Okabe-Ito)."""

LABELS = {
    "pd_gravity": "PD + gravity", "computed_torque": "computed torque",
    "operational_space": "operational space",
}
"""Legend name of each controller of the chapter."""

_LIVE_POINTS = 1000  # samples per line of a live figure (3 per pixel of a panel): keeps each redraw short
_SAG_FLOOR = 1e-7  # m: exact zeros of a log axis are drawn here
_ERROR_CEIL = 1.0  # m: top of the live error axis (fixed, so a gain move repaints the curves only)
_ROUND_OFF = 1e-26  # V below this fraction of V(0) is the round-off of its terms (q to 1e-14) and not drawn


def _check_same_length(t, named):
    n = len(t)
    for name, a in named.items():
        if len(a) != n:
            raise ScaraValueError(f"{name} must hold one value per sample of t ({n}), got {len(a)}")


def plot_lyapunov(t, V, dissipated, figsize=None):
    """A set-point run's Lyapunov function and its energy balance.

    Parameters
    ----------
    t : (N,) array
        Sample times, s.
    V : (N,) array
        ``V = qd^T B qd / 2 + e^T K_P e / 2`` at each sample, J (> 0 except at the goal).
    dissipated : (N,) array
        Energy taken out by the derivative term since ``t[0]``, ``int qd^T K_D qd dt``, J.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axes ``[V (log), balance]``: the first holds ``V`` (values below ``1e-26 V(0)``, round-off, left
        out as NaN); the second ``V(0) - V`` (solid) and
        ``dissipated`` (dashed), which coincide when the derivative term is the only loss.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``V`` or ``dissipated`` does not hold one value per sample of ``t``.
    """
    import matplotlib.pyplot as plt

    t, V, dissipated = (np.asarray(a, dtype=float) for a in (t, V, dissipated))
    _check_same_length(t, {"V": V, "dissipated": dissipated})
    fig, (a1, a2) = plt.subplots(1, 2, figsize=figsize or style.figsize(0.38), layout="constrained")
    shown = np.where(V > _ROUND_OFF * V[0], V, np.nan)  # below it, V is the round-off of its terms
    a1.semilogy(t, shown, color=COLORS["pd_gravity"], lw=1.2)
    a1.set(xlabel="t [s]", ylabel="$V$ [J]", title="Lyapunov function", xlim=(t[0], t[-1]))
    a2.plot(t, V[0] - V, color=COLORS["pd_gravity"], lw=2.2, alpha=0.6, label="$V(0) - V(t)$")
    a2.plot(t, dissipated, color="k", lw=1.0, ls="--", label=r"$\int \dot q^T K_D \dot q\, dt$")
    a2.set(xlabel="t [s]", ylabel="energy [J]", title="energy balance")
    a2.legend(fontsize=style.SMALL_FONT, loc="lower right")
    for ax in (a1, a2):
        ax.grid(True, alpha=0.3)
    return fig


def plot_prediction(panels, figsize=None):
    """Simulated errors against the prediction of the linear error dynamics, and the difference.

    Parameters
    ----------
    panels : dict
        Title -> ``(t, simulated, predicted, names, unit)``: times (N,) in s; simulated and predicted
        errors, (N, k) arrays in ``unit``; ``names``, k legend entries (LaTeX allowed). One column each.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Two rows of axes: on top, per column, line ``2 i`` is component ``i`` simulated and ``2 i + 1``
        its prediction (dashed black); below (``difference``), line ``i`` is ``simulated - predicted`` of
        component ``i``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``panels`` is empty, or a panel's arrays or names do not agree in shape.
    """
    import matplotlib.pyplot as plt

    if not panels:
        raise ScaraValueError("panels must hold at least one titled panel")
    fig, axes = plt.subplots(2, len(panels), figsize=figsize or style.figsize(0.5), sharex="col",
                             layout="constrained", squeeze=False, height_ratios=[1.6, 1])
    colors = list(style.XYZ_COLORS) + [style.OKABE_ITO["reddish_purple"]]
    for col, (title, (t, sim, pred, names, unit)) in enumerate(panels.items()):
        sim, pred = np.atleast_2d(np.asarray(sim, float).T).T, np.atleast_2d(np.asarray(pred, float).T).T
        if sim.shape != pred.shape or sim.shape[0] != len(t) or sim.shape[1] != len(names):
            raise ScaraValueError(f"panel {title!r}: simulated {sim.shape} and predicted {pred.shape} must both "
                                  f"be ({len(t)}, {len(names)}) (samples, names)")
        top, bottom = axes[:, col]
        for i, name in enumerate(names):
            c = colors[i % len(colors)]
            top.plot(t, sim[:, i], color=c, lw=2.2, alpha=0.7, label=name)
            top.plot(t, pred[:, i], color="k", lw=0.9, ls="--", label="predicted" if i == len(names) - 1 else None)
            bottom.plot(t, sim[:, i] - pred[:, i], color=c, lw=1.0, label=name)
        top.set(title=title, ylabel=f"error [{unit}]")
        bottom.set(xlabel="t [s]", ylabel=f"difference [{unit}]")
        for ax in (top, bottom):
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        top.legend(fontsize=style.SMALL_FONT, loc="upper right", ncols=2)
        for ax in (top, bottom):
            ax.grid(True, alpha=0.3)
    return fig


def plot_spectral_radius(omega_dt, radii, limits=None, figsize=None):
    """Spectral radius of the sampled error model against ``omega_n dt``, one line per damping.

    Parameters
    ----------
    omega_dt : (M,) array
        ``omega_n dt``, the natural frequency times the sample period (dimensionless).
    radii : dict
        Label (e.g. ``"ζ = 1"``) -> (M,) spectral radii at ``omega_dt``.
    limits : dict, optional
        Label -> the ``omega_n dt`` where the radius reaches 1, drawn as a dotted line in the label's colour.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        One axis: line ``i`` is the ``i``-th entry of ``radii``, then the unit level (grey) and the limits.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``radii`` is empty or one of its entries does not hold one value per ``omega_dt``.
    """
    import matplotlib.pyplot as plt

    if not radii:
        raise ScaraValueError("radii must hold at least one labelled curve")
    omega_dt = np.asarray(omega_dt, dtype=float)
    _check_same_length(omega_dt, {f"radii[{k!r}]": np.asarray(v) for k, v in radii.items()})
    cycle = [style.OKABE_ITO[k] for k in ("blue", "vermillion", "bluish_green", "reddish_purple", "orange")]
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.45), layout="constrained")
    colors = {label: cycle[i % len(cycle)] for i, label in enumerate(radii)}
    for label, r in radii.items():
        ax.plot(omega_dt, r, color=colors[label], lw=1.4, label=label)
    ax.axhline(1.0, color="0.5", lw=0.9)
    for label, w in (limits or {}).items():
        if label in colors:
            ax.axvline(w, color=colors[label], ls=":", lw=1.2)
    ax.set(xlabel=r"$\omega_n\,\Delta t$", ylabel="spectral radius of the sampled error model")
    ax.set_ylim(0.0, max(1.6, min(3.0, float(np.nanmax([np.nanmax(r) for r in radii.values()])))))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=style.SMALL_FONT, loc="upper left")
    return fig


def _height_axes(ax, results, labels, offsets):
    """Draw ``z_d - z`` in mm of each run, and its predicted offset (dashed, same colour)."""
    lines = []
    for r, lab, off in zip(results, labels, offsets):
        c = COLORS.get(r.controller, "k")
        lines.append(ax.plot(r.t, 1e3 * (r.x_d[:, 2] - r.x[:, 2]), color=c, lw=1.1, label=lab)[0])
        if off is not None:
            lines.append(ax.axhline(1e3 * off, color=c, ls="--", lw=0.9))
    ax.set(xlabel="t [s]", ylabel=r"$z_d - z$ [mm]")
    ax.grid(True, alpha=0.3)
    return lines


def plot_height_error(results, offsets=None, labels=None, figsize=None):
    """The vertical error ``z_d - z`` of runs along the path, each with its predicted steady offset.

    Parameters
    ----------
    results : list of SimResult
        Runs of the chapter's controllers; the colour is the controller's (:data:`COLORS`).
    offsets : list of float or None, optional
        One per run: the predicted offset (e.g.
        :func:`scara.experiments.motion_control.payload_offset`), m; ``None`` draws none.
    labels : list of str, optional
        Default the controllers' names (:data:`LABELS`).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        One axis; each run's line ``1e3 (z_d - z)`` in mm, followed by its offset's dashed line if given.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``offsets`` or ``labels`` does not hold one entry per run.
    """
    import matplotlib.pyplot as plt

    results = list(results)
    offsets = [None] * len(results) if offsets is None else list(offsets)
    labels = [LABELS.get(r.controller, r.controller) for r in results] if labels is None else list(labels)
    if len(offsets) != len(results) or len(labels) != len(results):
        raise ScaraValueError(f"offsets and labels must hold one entry per run ({len(results)}), got "
                              f"{len(offsets)} and {len(labels)}")
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.4), layout="constrained")
    _height_axes(ax, results, labels, offsets)
    legend_above(fig, ax)
    return fig


def _gains(controller, K_P, K_D):
    """The chapter's gains of ``controller``: the book's when ``K_P`` is None, else as in :func:`motion_live`."""
    from ..control import computed_torque as _ct
    from ..control import pd_gravity as _pd

    if controller == "pd_gravity":
        return _pd.Gains() if K_P is None else _pd_gains_like(K_P, K_D)
    return _ct.Gains() if K_P is None else _ct.Gains(K_P=K_P, K_D=K_D)


def _tracking_pair(payload, K_P=None, K_D=None, duration=PATH_DURATION, dt=DT, partial=False):
    """PD + gravity and computed torque on the path with one payload, and their predicted sags (m).

    With ``partial``, a run that diverges is kept up to where it did, and the second value also holds
    one note per diverged run."""
    from ..experiments import motion_control as _mc

    names = ("pd_gravity", "computed_torque")
    gains = [_gains(name, K_P, K_D) for name in names]

    def run(name, g):
        return _mc.path_tracking(controller=name, gains=g, payload=payload, duration=duration, dt=dt)

    # the engine releases the GIL: the two runs share the machine's cores
    futures = [_pool().submit(run, name, g) for name, g in zip(names, gains)]
    runs, offsets, notes = [], [], []
    for name, g, future in zip(names, gains, futures):
        try:
            runs.append(future.result())
        except SimulationDiverged as exc:
            if not partial or exc.result is None or len(exc.result.t) < 2:
                raise
            runs.append(exc.result)
            notes.append(f"{LABELS[name]} diverged at t = {exc.time:.3f} s (partial run shown)")
        offsets.append(_mc.payload_offset(name, payload=payload, gains=g))
    return (runs, offsets, notes) if partial else (runs, offsets)


def _tracking_pairs(payloads, duration, dt):
    """``{payload: (runs, offsets)}`` of :func:`_tracking_pair` with the book's gains, the runs of every payload
    through the study runner (on the book build's cluster, or in this process when short)."""
    from ..experiments import motion_control as _mc

    names = ("pd_gravity", "computed_torque")
    table = [{"controller": name, "payload": float(m)} for m in payloads for name in names]
    results = iter(study.run_many(_mc.path_tracking, table, fixed={"duration": duration, "dt": dt}))
    return {m: ([next(results) for _ in names], [_mc.payload_offset(name, payload=m) for name in names])
            for m in payloads}


@functools.lru_cache(maxsize=1)
def _pool():
    """Two worker threads for the pair of runs (made once)."""
    from concurrent.futures import ThreadPoolExecutor

    return ThreadPoolExecutor(max_workers=2, thread_name_prefix="scara-motion")


def _two_figures(x):
    """``x`` rounded to two significant figures, as the book's PD + gravity defaults are."""
    return np.array([float(f"{v:.2g}") for v in np.ravel(x)])


@functools.lru_cache(maxsize=1)
def _start_inertia():
    """Diagonal of the book's robot's ``B`` at the report path's start (kg m^2, kg), computed once."""
    from .. import Scara
    from ..experiments import motion_control as _mc

    return tuple(np.diag(Scara().inertia(_mc.start_configuration())))


def _pd_gains_like(K_P, K_D):
    """PD + gravity gains ``B_ii K_P``, ``B_ii K_D`` (``B`` at the path's start, rounded to two figures):
    computed torque's error dynamics for each joint treated alone, the rule of the book's defaults."""
    from ..control import pd_gravity as _pd

    b = np.array(_start_inertia())
    return _pd.Gains(K_P=tuple(_two_figures(b * K_P)), K_D=tuple(_two_figures(b * K_D)))


def payload_slider(payloads=(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0), duration=PATH_DURATION, dt=DT, dpi=None):
    """A precomputed slider over the unknown payload: the height error of both controllers along the path.

    It opens on the payload closest to the book's :data:`scara.constants.PAYLOAD`.

    Parameters
    ----------
    payloads : sequence of float
        Payloads, kg (8 to 10 keep the page light).
    duration, dt : float
        Length and controller period of each run, s.
    dpi : int, optional
        Resolution of the images.

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.static_slider`; each image shows ``z_d - z`` of PD + gravity and
        computed torque (book gains, models without payload) and their predicted sags, on the same axes
        for every payload.
    """
    import matplotlib.pyplot as plt

    from .widgets import static_slider

    runs = _tracking_pairs(payloads, duration, dt)
    z = np.concatenate([1e3 * (r.x_d[:, 2] - r.x[:, 2]) for rs, _ in runs.values() for r in rs])
    span = float(np.ptp(z)) or 1.0
    zlim = (float(z.min()) - 0.05 * span, float(z.max()) + 0.1 * span)

    def draw(m):
        rs, offs = runs[m]
        fig, ax = plt.subplots(figsize=style.figsize(0.36), layout="constrained")
        _height_axes(ax, rs, [LABELS[r.controller] for r in rs], offs)
        ax.set_ylim(*zlim)
        ax.legend(fontsize=style.SMALL_FONT, loc="upper left", ncols=2)
        fig.suptitle(f"payload {m:g} kg: predicted sag {1e3 * offs[0]:.1f} mm (PD + gravity), "
                     f"{1e3 * offs[1]:.1f} mm (computed torque)", fontsize=style.FONT)
        return fig

    # opens on the book's payload when the sweep holds it
    initial = min(range(len(payloads)), key=lambda i: abs(payloads[i] - PAYLOAD))
    return static_slider(list(payloads), draw, description="payload [kg]", fmt="{:g}", dpi=dpi, initial=initial)


def _draw_live(fig, pair):
    a1, a2 = fig.subplots(1, 2)
    a1.set(yscale="log", ylim=(_SAG_FLOOR, _ERROR_CEIL))
    a2.set(yscale="log", ylim=(1e3 * _SAG_FLOOR, 1e3 * _ERROR_CEIL))
    arts = {"axes": (a1, a2), "err": [], "z": [], "sag": []}
    for name in ("pd_gravity", "computed_torque"):
        c = COLORS[name]
        arts["err"].append(a1.plot([], [], color=c, lw=0.9, label=LABELS[name])[0])
        arts["z"].append(a2.plot([], [], color=c, lw=0.9)[0])
        arts["sag"].append(a2.axhline(1e3 * _SAG_FLOOR, color=c, ls="--", lw=0.8))
    a1.set(xlabel="t [s]", ylabel=r"$\|p_d - p\|$ [m]")
    a2.set(xlabel="t [s]", ylabel=r"$|z_d - z|$ [mm]")
    a2.set_title("dashed: predicted sag", fontsize=style.SMALL_FONT, loc="right")
    for ax in (a1, a2):
        ax.grid(True, alpha=0.3)
    _update_live(arts, pair)
    legend_above(fig, a1, ncol=2)
    return arts


def _update_live(arts, pair):
    runs, offsets = pair
    a1, a2 = arts["axes"]
    tmax = 1e-3
    for r, off, le, lz, ls in zip(runs, offsets, arts["err"], arts["z"], arts["sag"]):
        k = slice(None, None, max(1, len(r.t) // _LIVE_POINTS))
        t = r.t[k]
        e = np.clip(np.linalg.norm((r.x_d - r.x)[k, :3], axis=1), _SAG_FLOOR, _ERROR_CEIL)
        z = np.clip(np.abs(r.x_d[k, 2] - r.x[k, 2]), _SAG_FLOOR, _ERROR_CEIL)
        le.set_data(t, e)
        lz.set_data(t, 1e3 * z)
        ls.set_ydata([1e3 * max(abs(off), _SAG_FLOOR)] * 2)
        ls.set_visible(abs(off) >= _SAG_FLOOR)  # no payload, no sag to predict
        tmax = max(tmax, float(r.t[-1]))
    for ax in (a1, a2):
        steady_limits(ax, 0.0, tmax, axis="x", slack=0.0, pad=0.0)
    # both log axes are fixed (the height's in mm), so a move repaints the curves only: every update
    # of a run that did not diverge blits (no full redraw)
    a1.set_ylim(_SAG_FLOOR, _ERROR_CEIL)
    a2.set_ylim(1e3 * _SAG_FLOOR, 1e3 * _ERROR_CEIL)


def _radius_text(rho, digits=4):
    """The spectral radius ``rho`` with ``digits`` decimals, or, when those would round it to 1, with the
    decimals that show its side of 1 and ``1 - rho``."""
    gap = 1.0 - rho
    if abs(gap) >= 0.5 * 10.0 ** -digits:
        return f"{rho:.{digits}f}"
    if abs(gap) < 1e-12:
        return f"{rho:.12f} (1 to round-off)"
    shown = max(digits, int(np.ceil(-np.log10(abs(gap)))) + 2)
    return f"{rho:.{shown}f} (1 - ρ = {gap:.1e})"


def _live_compute(K_P, K_D, payload, duration):
    """Both runs of the live figure (a diverged one up to where it did) and the message line."""
    from ..control import sampled_gains as _sl

    rho = float(_sl.spectral_radius(K_P, K_D, DT))
    omega, zeta = np.sqrt(K_P), K_D / (2 * np.sqrt(K_P))
    if rho >= 1.0:
        raise ScaraValueError(f"not run: K_P = {K_P:.3g} 1/s², K_D = {K_D:.3g} 1/s (ω_n = {omega:.3g} rad/s, "
                              f"ζ = {zeta:.2f}) are unstable at 1 kHz, the sampled spectral radius is "
                              f"{_radius_text(rho, 3)} "
                              f"(stable when K_D Δt < 2 and K_P Δt < 2 K_D)")
    runs, offsets, notes = _tracking_pair(payload, K_P, K_D, duration=duration, partial=True)
    rms = [float(np.sqrt(np.mean(np.sum((r.x_d - r.x)[:, :3] ** 2, axis=1)))) for r in runs]
    text = (f"ω_n = {omega:.3g} rad/s, ζ = {zeta:.2f}; sampled spectral radius {_radius_text(rho)}; "
            f"position error RMS: PD + gravity {1e3 * rms[0]:.3g} mm, computed torque {1e3 * rms[1]:.3g} mm")
    return (runs, offsets), "; ".join([text, *notes])


LIVE_DURATION = 10.0
"""Length of each live run, s: the first 10 s of the report's path hold its first accelerations and the
stage's first move (8 to 11 s), at a third of the whole path's cost."""


def motion_live(duration=LIVE_DURATION):
    """Live PD + gravity and computed torque on the path (needs a kernel): ``K_P``, ``K_D`` and the payload.

    ``K_P`` (1/s²) and ``K_D`` (1/s) are computed torque's error-dynamics gains; PD + gravity runs with
    ``B_ii K_P`` and ``B_ii K_D`` per joint (``B`` at the path's start, rounded to two significant figures
    as the book's defaults are), the same error dynamics for each joint treated alone. Both controllers
    believe the robot without payload. The message line gives ``omega_n``, ``zeta``, the spectral radius
    of the sampled error model at 1 kHz and both position errors;
    gains whose radius is 1 or more are refused before running (the message says why, the figure keeps
    the last run), and a run that diverges anyway (PD + gravity, whose normalised gains change along the
    path) is shown up to where it did.

    Parameters
    ----------
    duration : float
        Length of each run from the path's start, s (at most 30); default :data:`LIVE_DURATION`.

    Returns
    -------
    ipywidgets.VBox
        From :func:`scara.viz.widgets.live_figure`.
    """
    import ipywidgets as widgets

    from ..control import computed_torque as _ct
    from .widgets import live_figure

    g = _ct.Gains()
    kw = style.slider_layout()
    controls = {
        "K_P": widgets.FloatLogSlider(float(np.ravel(g.K_P)[0]), base=10, min=1, max=6, step=0.1,
                                     description="K_P [1/s²]", **kw),
        "K_D": widgets.FloatLogSlider(float(np.ravel(g.K_D)[0]), base=10, min=0, max=3.5, step=0.1,
                                     description="K_D [1/s]", **kw),
        "payload": widgets.FloatSlider(PAYLOAD, min=0.0, max=10.0, step=0.5, description="payload [kg]", **kw),
    }

    def compute(K_P, K_D, payload):
        return _live_compute(K_P, K_D, payload, duration)

    return live_figure(compute, _draw_live, _update_live, controls, figsize=style.figsize(0.36))
