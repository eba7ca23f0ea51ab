"""The time plots every chapter uses, for any result with ``t``, ``q``, ``x`` and ``x_d``.

A result is a :class:`scara.clik.ClikResult` or a simulation result (``scara.sim``'s ``SimResult``,
which adds ``tau``, ``qd`` and ``extras``); the task error is ``x_d - x``. A run that stopped early
(the partial result of a diverged run) is drawn up to its last sample and its end marked.

* :func:`plot_path`: desired against actual path, top view and height;
* :func:`plot_path_3d`: the same path in 3-D;
* :func:`plot_errors`: position or orientation errors of several runs;
* :func:`plot_joints`: joint trajectories; :func:`plot_torques`: joint torques;
* :func:`plot_error_norm`: a norm over time (tracking error, uncertainty) against a bound;
* :func:`plot_poles`: poles of continuous models, eigenvalues of discrete ones with the unit circle;
* :func:`plot_estimates`: logged estimates (e.g. adapted parameters) over time against their true values.

Colours and sizes come from :mod:`scara.viz.style`.
"""

import numpy as np

from ..clik import DIVERGENCE_LIMIT
from ..loop import end_time
from . import style

style.apply()

__all__ = [
    "as_list", "result_labels", "result_colors", "diverged", "plot_path", "plot_path_3d", "plot_errors", "plot_joints",
    "plot_torques", "plot_poles", "plot_estimates", "legend_above", "plot_error_norm",
]

_AXES = ("x", "y", "z", "phi")
_JOINTS = (r"$\theta_1$ [rad]", r"$\theta_2$ [rad]", r"$d_3$ [m]", r"$\theta_4$ [rad]")
_TORQUES = (r"$\tau_1$ [N m]", r"$\tau_2$ [N m]", r"$f_3$ [N]", r"$\tau_4$ [N m]")


def as_list(results):
    """``results`` as a list (one result becomes a list of one).

    Parameters
    ----------
    results : result or list or tuple of results

    Returns
    -------
    list
    """
    return list(results) if isinstance(results, (list, tuple)) else [results]


def _name(result):
    return getattr(result, "method", None) or getattr(result, "controller", None) or "run"


def result_labels(results, labels):
    """Legend entries: ``labels`` checked against ``results``, or the methods' (controllers') names.

    Parameters
    ----------
    results : list of results
    labels : str or list of str or None
        One per result; ``None`` names each by its ``method`` (or ``controller``).

    Returns
    -------
    list of str

    Raises
    ------
    scara.errors.ScaraValueError
        If ``labels`` does not hold one entry per result.
    """
    if labels is None:
        return [_name(r).replace("_", " ") for r in results]
    labels = as_list(labels)
    if len(labels) != len(results):
        from ..errors import ScaraValueError

        raise ScaraValueError(f"labels must hold one entry per result ({len(results)}), got {len(labels)}")
    return labels


def result_colors(results, colors=None):
    """One colour per result: its method's or controller's for the first run of each, the cycle for repeats.

    Parameters
    ----------
    results : list of results
    colors : list of matplotlib colours, optional
        One per result, used as given (checked for length).

    Returns
    -------
    list of str

    Raises
    ------
    scara.errors.ScaraValueError
        If ``colors`` does not hold one entry per result.
    """
    if colors is not None:
        colors = as_list(colors)
        if len(colors) != len(results):
            from ..errors import ScaraValueError

            raise ScaraValueError(f"colors must hold one entry per result ({len(results)}), got {len(colors)}")
        return colors
    named = {**style.METHOD_COLORS, **style.CONTROLLER_COLORS}
    cycle = list(style.OKABE_ITO.values())
    seen, out = set(), []
    for i, r in enumerate(results):
        name = _name(r)
        fresh = name in named and name not in seen
        out.append(named[name] if fresh else cycle[(i + 1) % len(cycle)])
        seen.add(name)
    return out


def diverged(result):
    """True when the run stopped by diverging: its ``status`` says so, or its last task error is beyond the limit.

    Parameters
    ----------
    result : result with ``x`` and ``x_d`` (N, 4)

    Returns
    -------
    bool
    """
    if str(getattr(result, "status", "")).startswith("diverged"):  # a failure's partial result (scara.loop)
        return True
    m = 3 if getattr(result, "task", "xyzphi") == "xyz" else 4
    last = np.abs((result.x_d - result.x)[-1, :m])
    return bool(not np.all(np.isfinite(last)) or last.max() > DIVERGENCE_LIMIT)


def _position_error(r):
    return np.linalg.norm((r.x_d - r.x)[:, :3], axis=1)


# ----------------------------------------------------------------------------- paths and errors
def plot_path(results, labels=None, reference=None, pad=0.15, figsize=None, colors=None, error_panel=False):
    """Desired against actual end-effector path: top view ``x-y`` and height ``z(t)`` (report Fig. 5).

    Where the paths coincide at the figure's scale, ``error_panel`` adds their distance below the
    height, on its own (logarithmic, millimetre) scale.

    Parameters
    ----------
    results : ClikResult or list of ClikResult
        Runs to overlay (a diverged run's partial ``exc.result`` is drawn up to its last sample,
        marked with a cross).
    labels : list of str, optional
        Legend entries, one per result (default: the method names).
    reference : (N, 4) array, optional
        The whole desired path ``x_d`` (default: the first result's ``x_d``); useful when the first
        result stopped early.
    pad : float
        Margin around the desired path, m; an actual path that leaves it is clipped by the axes.
    figsize : (float, float), optional
        Inches (default a full-column figure).
    colors : list of matplotlib colours, optional
        One per result (default :func:`result_colors`).
    error_panel : bool
        Add a third axis under the height: each result's position error ``|p_d - p|`` (its own
        ``x_d`` against its ``x``), mm, on a logarithmic scale.

    Returns
    -------
    matplotlib.figure.Figure
        Axes ``[top view, z(t)]`` (``[top view, z(t), error(t)]`` with ``error_panel``); the desired
        path is the first line of the top view and of the height, line ``i`` of the error axis
        belongs to ``results[i]``.
    """
    import matplotlib.pyplot as plt

    results = as_list(results)
    labels = result_labels(results, labels)
    x_d = results[0].x_d if reference is None else np.asarray(reference)
    t_d = results[0].t[0] + np.arange(len(x_d)) * (results[0].t[1] - results[0].t[0])
    if error_panel:
        fig, a1, a2, a3 = _path_axes_with_error(figsize or style.figsize(0.6))
    else:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=figsize or style.figsize(0.42), width_ratios=[1, 1.5],
                                     layout="constrained")
    a1.plot(x_d[:, 0], x_d[:, 1], color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label="desired")
    a2.plot(t_d, x_d[:, 2], color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label="desired")
    for r, lab, c in zip(results, labels, result_colors(results, colors)):
        a1.plot(r.x[:, 0], r.x[:, 1], color=c, lw=1.0, label=lab)
        a2.plot(r.t, r.x[:, 2], color=c, lw=1.0, label=lab)
        if diverged(r):
            t_end = end_time(r)
            a2.plot(t_end, np.clip(r.x[-1, 2], x_d[:, 2].min() - pad, x_d[:, 2].max() + pad), "x", color=c, ms=9,
                    mew=2)
            a2.annotate(f"diverged at {t_end:.3f} s", (t_end, x_d[:, 2].max() + 0.6 * pad), color=c,
                        fontsize=style.SMALL_FONT, xytext=(6, 0), textcoords="offset points")
    lo, hi = x_d[:, :3].min(axis=0) - pad, x_d[:, :3].max(axis=0) + pad
    a1.set_xlim(lo[0], hi[0])
    a1.set_ylim(lo[1], hi[1])
    a1.set_aspect("equal")
    a1.set_xlabel("x [m]")
    a1.set_ylabel("y [m]")
    a1.set_title("top view")
    a2.set_ylim(lo[2], hi[2])
    a2.set_xlabel("t [s]")
    a2.set_ylabel("z [m]")
    a2.set_title("height")
    a2.legend(fontsize=style.SMALL_FONT, loc="upper right" if error_panel else "lower right")
    if error_panel:
        a2.set_xlabel("")
        _draw_path_error(a3, results, colors)
    return fig


def _path_axes_with_error(figsize):
    """A figure with the top view on the left and, on the right, the height over the path error."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplot_mosaic([["top", "z"], ["top", "err"]], figsize=figsize, width_ratios=[1, 1.5],
                                   layout="constrained")
    axes["err"].sharex(axes["z"])
    axes["z"].tick_params(labelbottom=False)
    return fig, axes["top"], axes["z"], axes["err"]


def _draw_path_error(ax, results, colors):
    """The position error norm of each result, mm, log scale, on ``ax`` (the height's time axis)."""
    for r, c in zip(results, result_colors(results, colors)):
        ax.semilogy(r.t, 1e3 * _position_error(r), color=c, lw=1.0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\|p_d - p\|$ [mm]")
    ax.set_title("distance to the desired path")
    ax.grid(True, which="major", alpha=0.3)


def legend_above(fig, ax, **kw):
    """The legend of ``ax``'s labelled lines, above every axis of ``fig``, where it covers no curve.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure with constrained layout (it makes room for the legend).
    ax : matplotlib.axes.Axes
        The axis whose labelled artists the legend lists.
    **kw
        More ``Figure.legend`` keywords (e.g. ``ncol``).

    Returns
    -------
    matplotlib.legend.Legend
    """
    handles, labels = ax.get_legend_handles_labels()
    kw = {"loc": "outside upper center", "ncol": min(len(labels), 3) or 1, "fontsize": style.SMALL_FONT,
          "frameon": False, **kw}
    return fig.legend(handles, labels, **kw)


def plot_errors(results, labels=None, kind="position", log=True, per_axis=False, tlim=None, figsize=None,
                floor=None):
    """Errors of several CLIK runs (report Figs. 6 and 7).

    Parameters
    ----------
    results : ClikResult or list of ClikResult
    labels : list of str, optional
        Legend entries (default: the method names).
    kind : {"position", "orientation"}
        ``"position"``: the norm ``|p_d - p|`` (``result.position_error``), m, or with ``per_axis``
        its three components; ``"orientation"``: ``phi_d - phi`` (``result.orientation_error``), rad.
    log : bool
        Logarithmic error axis (absolute values are drawn).
    per_axis : bool
        Position only: one panel per coordinate ``x, y, z`` instead of the norm.
    tlim : (float, float), optional
        Time window, s (a close-up such as report Fig. 6b).
    figsize : (float, float), optional
    floor : float, optional
        Log axes only: errors below it (round-off, e.g. ``1e-16`` where the Euler step is exact) are
        drawn at ``floor``, which is the bottom of the axis and is marked; m or rad.

    Returns
    -------
    matplotlib.figure.Figure
        One axis (or three with ``per_axis``); line ``i`` of an axis belongs to ``results[i]`` (its
        data clipped at ``floor`` when given). The legend is above the axes (:func:`legend_above`).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``kind`` is not ``'position'`` or ``'orientation'``.
    """
    import matplotlib.pyplot as plt

    from ..errors import ScaraValueError

    if kind not in ("position", "orientation"):
        raise ScaraValueError(f"kind must be 'position' or 'orientation', got {kind!r}")
    results = as_list(results)
    labels = result_labels(results, labels)
    panels = [0, 1, 2] if (per_axis and kind == "position") else [None]
    figsize = figsize or (style.figsize(0.3 * len(panels) + 0.15 if len(panels) > 1 else 0.45))
    fig, axes = plt.subplots(len(panels), 1, figsize=figsize, sharex=True, layout="constrained", squeeze=False)
    for ax, p in zip(axes[:, 0], panels):
        if kind == "orientation":
            name, unit = r"\varphi_d - \varphi", "rad"
        elif p is None:
            name, unit = r"\|p_d - p\|", "m"
        else:
            name, unit = f"e_{_AXES[p]}", "m"
        for r, lab, c in zip(results, labels, result_colors(results)):
            e = r.x_d - r.x
            y = e[:, 3] if kind == "orientation" else (_position_error(r) if p is None else e[:, p])
            y = np.abs(y) if log else y
            if log and floor is not None:
                y = np.maximum(y, floor)
            ax.plot(r.t, y, color=c, lw=1.0, label=lab)
            if diverged(r):
                ax.axvline(end_time(r), color=c, ls=":", lw=1.0)
        absolute = log and (p is not None or kind == "orientation")
        ax.set_ylabel(f"$|{name}|$ [{unit}]" if absolute else f"${name}$ [{unit}]")
        if log:
            ax.set_yscale("log")
            if floor is not None:
                ax.set_ylim(bottom=floor / 50.0)
                ax.axhline(floor, color="0.5", ls=":", lw=0.8)
                ax.annotate(f"errors below {floor:.0e} (round-off) drawn at it", (1.0, floor),
                            xycoords=("axes fraction", "data"), xytext=(-4, -3), textcoords="offset points",
                            ha="right", va="top",
                            fontsize=style.SMALL_FONT, color="0.35")
        ax.grid(True, which="major", alpha=0.3)
        if tlim is not None:
            ax.set_xlim(*tlim)
    legend_above(fig, axes[0, 0])
    axes[-1, 0].set_xlabel("t [s]")
    return fig


def _per_joint(times, data, results, labels, joints, ylabels, figsize):
    """One panel per joint, line ``i`` of each = ``data[i][:, joint]`` over ``times[i]`` (first run wide and light)."""
    import matplotlib.pyplot as plt

    labels = result_labels(results, labels)
    joints = list(joints)
    fig, axes = plt.subplots(len(joints), 1, figsize=figsize or style.figsize(0.22 * len(joints) + 0.1), sharex=True,
                             layout="constrained", squeeze=False)
    for ax, j in zip(axes[:, 0], joints):
        for i, (t, y, lab, c) in enumerate(zip(times, data, labels, result_colors(results))):
            ax.plot(t, y[:, j], color=c, lw=2.5 if i == 0 else 1.2, alpha=0.6 if i == 0 else 1, label=lab)
        ax.set_ylabel(ylabels[j])
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=style.SMALL_FONT)
    axes[-1, 0].set_xlabel("t [s]")
    return fig


def plot_joints(results, labels=None, joints=(0, 1, 2, 3), figsize=None):
    """Joint trajectories of several runs, one panel per joint.

    Parameters
    ----------
    results : ClikResult or list of ClikResult
    labels : list of str, optional
    joints : sequence of int
        Which joints, 0..3 for ``theta1, theta2, d3, theta4``.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axis ``j`` holds line ``i`` = ``results[i].q[:, joints[j]]``.
    """
    results = as_list(results)
    return _per_joint([r.t for r in results], [r.q for r in results], results, labels, joints, _JOINTS, figsize)


def plot_poles(systems, labels=None, figsize=None, colors=None, markers=None):
    """Poles of linear models: continuous ones in the s-plane, discrete ones with the unit circle.

    Parameters
    ----------
    systems : scara.lti.StateModel or list of them (or anything with ``poles()`` and ``isdtime()``,
        such as python-control's models)
        E.g. from :func:`scara.clik.error_system`; continuous (``dt == 0``) and discrete systems may
        be mixed, each kind gets its own axis.
    labels : list of str, optional
        Legend entries, one per system.
    figsize : (float, float), optional
    colors : list of matplotlib colours, optional
        One per system, e.g. one per method from :data:`scara.viz.style.METHOD_COLORS` (default: the
        colour cycle in the order of ``systems``, so no two systems share a colour).
    markers : list of str, optional
        One matplotlib marker per system (default: a different one for each system, across both
        axes).

    Returns
    -------
    matplotlib.figure.Figure
        Axes in order s-plane (if any continuous system), z-plane (if any discrete one); system
        ``i`` of a kind is that axis's ``i``-th marker line, its points ``sys.poles()``.
    """
    import matplotlib.pyplot as plt

    systems = as_list(systems)
    labels = labels or [f"system {i + 1}" for i in range(len(systems))]
    kinds = [bool(s.isdtime()) for s in systems]
    planes = [k for k in (False, True) if k in kinds]
    fig, axes = plt.subplots(1, len(planes), figsize=figsize or style.figsize(0.5 if len(planes) > 1 else 0.6),
                             layout="constrained", squeeze=False)
    cycle = plt.rcParams["axes.prop_cycle"].by_key().get("color", ["k"])
    colors = list(colors) if colors is not None else [cycle[i % len(cycle)] for i in range(len(systems))]
    markers = list(markers) if markers is not None else ["ox^sdv<>p*"[i % 10] for i in range(len(systems))]
    for ax, discrete in zip(axes[0], planes):
        if discrete:
            th = np.linspace(0, 2 * np.pi, 400)
            ax.plot(np.cos(th), np.sin(th), color="0.5", lw=0.8, label="_unit circle")
            ax.set_title("discrete eigenvalues (z-plane)")
            ax.set_xlabel("Re z")
            ax.set_ylabel("Im z")
        else:
            ax.set_title("continuous poles (s-plane)")
            ax.set_xlabel("Re s [1/s]")
            ax.set_ylabel("Im s [1/s]")
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.axvline(0.0, color="0.7", lw=0.6)
        for s, lab, k, c, m in zip(systems, labels, kinds, colors, markers):
            if k != discrete:
                continue
            p = np.atleast_1d(s.poles())
            ax.plot(p.real, p.imag, ls="none", marker=m, color=c, ms=8, mfc="none", mew=1.6, label=lab)
        if discrete:
            ax.set_aspect("equal", adjustable="datalim")
        # below the axis, where it covers no marker and no part of the unit circle
        ax.legend(fontsize=style.SMALL_FONT, loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)
    return fig


def plot_torques(results, labels=None, joints=(0, 1, 2, 3), figsize=None):
    """Joint torques (and the prismatic joint's force) of several simulation runs, one panel per joint.

    Parameters
    ----------
    results : result or list of results
        Each with ``t`` (N,) and ``tau`` (N, 4), N m (N for ``d3``).
    labels : list of str, optional
    joints : sequence of int
        Which joints, 0..3.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Axis ``j`` holds line ``i`` = ``results[i].tau[:, joints[j]]``.

    Raises
    ------
    scara.errors.ScaraValueError
        If a result carries no joint torques ``tau``.
    """
    from ..errors import ScaraValueError

    results = as_list(results)
    if any(getattr(r, "tau", None) is None for r in results):
        raise ScaraValueError("results must carry joint torques tau (a simulation result), got one without")
    return _per_joint([r.t for r in results], [r.tau for r in results], results, labels, joints, _TORQUES, figsize)


def plot_path_3d(results, labels=None, figsize=None, elev=30, azim=-40):
    """Desired against actual end-effector path in 3-D.

    Parameters
    ----------
    results : result or list of results
    labels : list of str, optional
    figsize : (float, float), optional
    elev, azim : float
        View angles, degrees.

    Returns
    -------
    matplotlib.figure.Figure
        One 3-D axis; its first line is the desired path, line ``i + 1`` is ``results[i]``'s.
    """
    import matplotlib.pyplot as plt

    results = as_list(results)
    labels = result_labels(results, labels)
    fig = plt.figure(figsize=figsize or style.figsize(0.75, width=0.8 * style.WIDTH), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    x_d = results[0].x_d
    ax.plot(*x_d[:, :3].T, color=style.DESIRED_COLOR, lw=2.5, alpha=0.6, label="desired")
    for r, lab, c in zip(results, labels, result_colors(results)):
        ax.plot(*r.x[:, :3].T, color=c, lw=1.0, label=lab)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.view_init(elev=elev, azim=azim)
    ax.legend(fontsize=style.SMALL_FONT, loc="upper left")
    return fig


def plot_estimates(results, index, truth=None, labels=None, key="pi_hat", relative=False, log=False, ylabel=None,
                   ax=None, figsize=None, colors=None):
    """One logged estimate of several runs over time, against its true value (a dashed line).

    Parameters
    ----------
    results : result or list of results
        Each with ``t`` (N,) and ``extras[key]`` (N, n).
    index : int
        Which column of ``extras[key]`` to draw.
    truth : float, optional
        The true value (drawn dashed; with ``relative`` the curves are ``|estimate - truth| / |truth|``).
    labels : list of str, optional
    key : str
        Name of the logged array in ``result.extras``.
    relative : bool
        Draw the relative error to ``truth`` (needs ``truth``), on a log axis.
    log : bool
        Logarithmic value axis.
    ylabel : str, optional
    ax : matplotlib.axes.Axes, optional
        Draw into this axis (default: a new full-column figure).
    figsize : (float, float), optional
    colors : list of matplotlib colours, optional
        One per result (default :func:`result_colors`).

    Returns
    -------
    matplotlib.figure.Figure
        Line ``i`` of the axis is ``results[i]``'s estimate (or its relative error); the truth line follows.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``colors`` does not hold one entry per result, ``index`` names no column of the estimate,
        or ``relative`` is asked with a zero truth.
    """
    import matplotlib.pyplot as plt

    from ..errors import ScaraValueError

    results = as_list(results)
    labels = result_labels(results, labels)
    colors = list(colors) if colors is not None else result_colors(results)
    if len(colors) != len(results):
        raise ScaraValueError(f"colors must hold one entry per result ({len(results)}), got {len(colors)}")
    for r in results:
        est = getattr(r, "extras", {}).get(key)
        if est is None or np.ndim(est) != 2 or not 0 <= index < np.shape(est)[1]:
            raise ScaraValueError(f"index must name a column of extras[{key!r}] of every result, got {index!r}")
    if relative and (truth is None or truth == 0):
        raise ScaraValueError(f"relative needs a non-zero truth, got {truth!r}")
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize or style.figsize(0.4), layout="constrained")
    fig = ax.figure
    for r, lab, c in zip(results, labels, colors):
        y = np.asarray(r.extras[key][:, index], dtype=float)
        if relative:
            y = np.maximum(np.abs(y - truth) / abs(truth), 1e-12)
        ax.plot(r.t, y, color=c, lw=1.2, label=lab)
    if truth is not None and not relative:
        ax.axhline(truth, color=style.REFERENCE_COLOR, ls="--", lw=1.0, label="true value")
    if relative or log:
        ax.set_yscale("log")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel or ("relative error" if relative else f"{key}[{index}]"))
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=style.SMALL_FONT)
    return fig


def plot_error_norm(results, norms=None, bounds=None, labels=None, ylabel=None, log=True, bound_label="bound",
                    ylim=None, figsize=None, colors=None, legend_loc="best"):
    """A norm over time for several runs, each against its bound (a dashed line in the run's colour).

    Parameters
    ----------
    results : result or list of results
        Each with ``t`` (N,).
    norms : list of (N,) arrays, optional
        One per result, e.g. ``||[e; ed]||`` or ``||eta||`` (default: the position error ``||p_d - p||``, m).
    bounds : list of float or None, optional
        One per result: a level the norm should stay under (``None``: no line).
    labels : list of str, optional
    ylabel : str, optional
        Default: the position error's.
    log : bool
        Logarithmic axis.
    bound_label : str or list of str
        Legend entry of the bounds: one string for the first bound only (keeps the legend short), or one
        per result.
    ylim : (float, float), optional
        Limits of the norm axis (e.g. to keep an exact zero at ``t = 0`` from stretching a log axis).
    figsize : (float, float), optional
    colors : list of matplotlib colours, optional
        One per result (default :func:`result_colors`).
    legend_loc : str
        Where the legend goes (a matplotlib ``loc``).

    Returns
    -------
    matplotlib.figure.Figure
        One axis; line ``i`` is ``norms[i]`` against ``results[i].t``, the bounds follow as horizontal lines.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``norms`` or ``bounds`` do not hold one entry per result, or a norm is not finite with the
        shape of its result's ``t``.
    """
    import matplotlib.pyplot as plt

    from ..errors import ScaraValueError

    results = as_list(results)
    labels = result_labels(results, labels)
    norms = [_position_error(r) for r in results] if norms is None else [np.asarray(n, dtype=float) for n in norms]
    bounds = [None] * len(results) if bounds is None else list(bounds)
    if len(norms) != len(results) or len(bounds) != len(results):
        raise ScaraValueError(f"norms and bounds must hold one entry per result ({len(results)}), got "
                              f"{len(norms)} and {len(bounds)}")
    for r, n in zip(results, norms):
        if n.shape != np.shape(r.t) or not np.all(np.isfinite(n)):
            raise ScaraValueError(f"each norm must be finite with the shape of its result's t {np.shape(r.t)}, "
                                  f"got {n.shape}")
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.4), layout="constrained")
    colors = result_colors(results, colors)
    for r, n, lab, c in zip(results, norms, labels, colors):
        ax.plot(r.t, np.maximum(n, 1e-12) if log else n, color=c, lw=1.0, label=lab)
    names = as_list(bound_label) if isinstance(bound_label, (list, tuple)) else [bound_label] + ["_bound"] * len(bounds)
    drawn = 0
    for b, c in zip(bounds, colors):
        if b is not None:
            ax.axhline(float(b), color=c, ls="--", lw=1.2, label=names[min(drawn, len(names) - 1)])
            drawn += 1
    if log:
        ax.set_yscale("log")
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel or r"$\|p_d - p\|$ [m]")
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=style.SMALL_FONT, loc=legend_loc)
    return fig
