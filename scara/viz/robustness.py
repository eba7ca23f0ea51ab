"""Figures of the robustness study: the joint-space controllers over many uncertain plants.

The rows come from :func:`scara.experiments.robustness.robustness_study`, the statistics from the same
module; this module only draws them:

* :func:`plot_error_cdf`: the distribution of the tracking error over the plants, against the specification;
* :func:`plot_torque_cdf`: the distribution of each joint's peak torque;
* :func:`plot_influence`: the rank correlation of each uncertain parameter with a metric;
* :func:`plot_worst`: the worst plant's run against the nominal plant's, error over time;
* :func:`uncertainty_table`: the stated uncertainty as a Markdown table.

A run that diverged counts as larger than any value: the curves of a distribution then end below 1.
"""

import numpy as np

from ..errors import ScaraValueError
from ..experiments.joint_control import FRICTION
from ..experiments.robustness import UNCERTAINTY
from ..robot import as_robot
from ..sim.metrics import position_error
from . import style
from .timeseries import legend_above

style.apply()

__all__ = [
    "COLORS", "LABELS", "LINESTYLES", "plot_error_cdf", "plot_torque_cdf", "plot_influence", "plot_worst",
    "uncertainty_table",
]

COLORS = {
    "computed_torque": style.OKABE_ITO["bluish_green"], "robust": style.CONTROLLER_COLORS["robust"],
    "adaptive": style.CONTROLLER_COLORS["adaptive"],
}
"""One colour per controller of the study (robust and adaptive in their chapters' colours)."""

LABELS = {"computed_torque": "computed torque", "robust": "robust", "adaptive": "adaptive"}
"""Legend name of each controller of the study."""

LINESTYLES = {"computed_torque": "-", "robust": "--", "adaptive": "-."}
"""One line style per controller, so that no distinction rests on colour alone."""

_TORQUES = (r"$|\tau_1|$ peak [N m]", r"$|\tau_2|$ peak [N m]", r"$|f_3|$ peak [N]", r"$|\tau_4|$ peak [N m]")
_FLOOR = 1e-7  # m: position errors below this are drawn here on the log axes


def _controllers(rows):
    for column in ("controller", "outcome"):
        if column not in getattr(rows, "columns", ()):
            raise ScaraValueError(f"rows must be the table of robustness_study, with a column {column!r}")
    names = list(dict.fromkeys(rows["controller"]))
    if not names:
        raise ScaraValueError("rows must hold at least one run, got an empty table")
    return names


def _values(rows, controller, metric):
    """The metric of a controller's runs, diverged runs as ``inf``."""
    if metric not in rows.columns:
        raise ScaraValueError(f"metric must be a column of rows, got {metric!r}")
    group = rows[rows["controller"] == controller]
    return np.where(group["outcome"] == "ok", group[metric].to_numpy(dtype=float), np.inf)


def _ecdf(ax, values, controller, scale=1.0, floor=None):
    """Step curve of the empirical distribution: the fraction of runs at or below each value."""
    v = np.sort(values) * scale
    p = np.arange(1, len(v) + 1) / len(v)
    finite = np.isfinite(v)
    if floor is not None:
        v = np.maximum(v, floor)
    ax.step(np.r_[v[finite][:1], v[finite]], np.r_[0.0, p[finite]], where="post", color=COLORS.get(controller),
            ls=LINESTYLES.get(controller, "-"), label=LABELS.get(controller, controller))


def plot_error_cdf(rows, spec=1e-3, metric="position_max", figsize=None):
    """The fraction of plants on which each controller's tracking error stays below a value (log x).

    Parameters
    ----------
    rows : pandas.DataFrame
        The rows of :func:`scara.experiments.robustness.robustness_study`.
    spec : float
        The specification, m, drawn as a vertical line (default 1 mm).
    metric : str
        The error metric, m (default ``"position_max"``: the largest position error after the first second).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        One axis: line ``i`` is the ``i``-th controller's empirical distribution, in mm.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``rows`` is not the study's table or lacks ``metric``.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.42), layout="constrained")
    for c in _controllers(rows):
        _ecdf(ax, _values(rows, c, metric), c, scale=1e3, floor=1e3 * _FLOOR)
    ax.set_xscale("log")
    ax.axvline(1e3 * spec, color=style.REFERENCE_COLOR, lw=1.0, ls=":", label=f"specification {1e3 * spec:g} mm")
    ax.set_ylim(0.0, 1.02)
    what = "largest" if metric.endswith("_max") else "RMS"
    ax.set_xlabel(f"{what} position error after the first second [mm]")
    ax.set_ylabel("fraction of plants")
    ax.grid(True, which="both", alpha=0.3)
    legend_above(fig, ax, ncol=4)
    return fig


def plot_torque_cdf(rows, figsize=None):
    """The distribution of each joint's peak torque over the plants, one panel per joint.

    Parameters
    ----------
    rows : pandas.DataFrame
        The rows of :func:`scara.experiments.robustness.robustness_study`, with the metrics
        ``torque_peak_1`` .. ``torque_peak_4`` (N m, N for joint 3).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        Four axes, joints 1 to 4; line ``i`` of each is the ``i``-th controller's distribution.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``rows`` is not the study's table or lacks a per-joint peak torque.
    """
    import matplotlib.pyplot as plt

    names = _controllers(rows)
    fig, axes = plt.subplots(1, 4, figsize=figsize or style.figsize(0.36), sharey=True, layout="constrained")
    for j, ax in enumerate(axes):
        for c in names:
            _ecdf(ax, _values(rows, c, f"torque_peak_{j + 1}"), c)
        ax.set_xlabel(_TORQUES[j])
        ax.grid(True, alpha=0.3)
        ax.locator_params(axis="x", nbins=3)
    axes[0].set_ylabel("fraction of plants")
    axes[0].set_ylim(0.0, 1.02)
    legend_above(fig, axes[0], ncol=3)
    return fig


def plot_influence(influence, figsize=None):
    """Spearman's rank correlation of each uncertain parameter with a metric: bars per parameter and controller.

    Parameters
    ----------
    influence : pandas.DataFrame
        The table of :func:`scara.experiments.robustness.parameter_influence` (``controller``,
        ``parameter``, ``rho``).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        One axis; the parameters from top to bottom by their largest ``|rho|`` over the controllers, one
        bar per controller (in the table's order) for each.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``influence`` lacks a column of :func:`~scara.experiments.robustness.parameter_influence`'s table.
    """
    import matplotlib.pyplot as plt

    for column in ("controller", "parameter", "rho"):
        if column not in getattr(influence, "columns", ()):
            raise ScaraValueError(f"influence must be the table of parameter_influence, with a column {column!r}")
    table = influence.pivot(index="parameter", columns="controller", values="rho")
    names = list(dict.fromkeys(influence["controller"]))
    order = table.abs().max(axis=1).fillna(0.0).sort_values().index
    table = table.loc[order, names].fillna(0.0)
    n, k = len(table), len(names)
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.12 + 0.035 * n), layout="constrained")
    y = np.arange(n)
    h = 0.8 / k
    for i, c in enumerate(names):
        ax.barh(y + (i - (k - 1) / 2) * h, table[c].to_numpy(), height=h, color=COLORS.get(c),
                label=LABELS.get(c, c), hatch=("", "//", "..")[i % 3], edgecolor="white", lw=0.3)
    ax.set_yticks(y, [_parameter_label(p) for p in table.index])
    ax.axvline(0.0, color=style.REFERENCE_COLOR, lw=0.8)
    ax.set_xlim(-1.0, 1.0)
    ax.set_xlabel(r"Spearman's rank correlation $\rho$ with the metric")
    ax.grid(True, axis="x", alpha=0.3)
    legend_above(fig, ax, ncol=k)
    return fig


def _parameter_label(name):
    kind, _, joint = name.rpartition("_")
    labels = {"m_scale": f"mass of link {joint}", "I_scale": f"inertia of link {joint}",
              "viscous": f"viscous friction, joint {joint}", "coulomb": f"Coulomb friction, joint {joint}"}
    return labels.get(kind, name)


def plot_worst(worst, nominal, controller, labels=("worst plant", "nominal plant"), spec=1e-3, settle=1.0,
               figsize=None):
    """The worst plant's run against the nominal plant's: position error over time (log y).

    Parameters
    ----------
    worst, nominal : SimResult
        The two runs of the same controller (e.g. :func:`scara.experiments.robustness.rerun` of
        :func:`~scara.experiments.robustness.worst_plant`'s row, and
        :func:`~scara.experiments.robustness.uncertain_run` with the defaults).
    controller : str
        The controller's name (its colour and legend).
    labels : (str, str)
        Legend names of the two runs.
    spec : float
        The specification, m, drawn as a horizontal line (default 1 mm).
    settle : float
        The start-up time the study's error metrics leave out, s, shaded (default 1 s).
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        One axis: line 0 is ``worst``'s ``|p_d - p|`` (mm), line 1 ``nominal``'s, line 2 the specification;
        the axis stops at 0.1 um.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``labels`` does not hold two names.
    """
    import matplotlib.pyplot as plt

    if isinstance(labels, str) or len(labels) != 2:
        raise ScaraValueError(f"labels must hold two names (worst, nominal), got {labels!r}")
    fig, ax = plt.subplots(figsize=figsize or style.figsize(0.4), layout="constrained")
    name = LABELS.get(controller, controller)
    for r, lab, color, lw in ((worst, labels[0], COLORS.get(controller), 1.2),
                              (nominal, labels[1], style.DESIRED_COLOR, 1.6)):
        ax.semilogy(r.t, 1e3 * np.maximum(position_error(r), 1e-3 * _FLOOR), color=color, lw=lw,
                    label=f"{name}, {lab}")
    ax.axhline(1e3 * spec, color=style.REFERENCE_COLOR, lw=1.0, ls=":", label=f"specification {1e3 * spec:g} mm")
    ax.axvspan(0.0, settle, color="0.9", zorder=0, label="not measured")
    ax.set_xlim(0.0, max(worst.t[-1], nominal.t[-1]))
    ax.set_ylim(bottom=1e3 * _FLOOR)  # 0.1 um: below it the error is the integration's and the sampling's
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$|p_d - p|$ [mm]")
    ax.grid(True, which="major", alpha=0.3)
    legend_above(fig, ax, ncol=4)
    return fig


def _nominal(name, params):
    kind, _, joint = name.rpartition("_")
    if name == "payload":
        return "0"
    i = int(joint) - 1
    if kind == "m_scale":
        return f"1 (of {params.m_l[i]:g} kg)"
    if kind == "I_scale":
        return f"1 (of {params.I_l[i]:g} kg m²)"
    return f"0 (the chapter's friction: {FRICTION[kind][i]:g})"


def uncertainty_table(robot=None):
    """The stated uncertainty (:data:`scara.experiments.robustness.UNCERTAINTY`) as a Markdown table.

    Parameters
    ----------
    robot : Scara or ScaraParameters, optional
        The nominal robot whose link masses and inertias the factors multiply (default the book's).

    Returns
    -------
    str
        One row per parameter: its keyword, the quantity it sets, its distribution, its unit and the
        value the controllers' model holds (for the factors, 1 of the nominal mass or inertia).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``robot`` is not a Scara, a ScaraParameters or None.
    """
    params = as_robot(robot).params
    lines = ["| keyword | quantity | distribution | unit | the model's value |", "| --- | --- | --- | --- | --- |"]
    for name, u in UNCERTAINTY.items():
        unit = "–" if u.unit == "1" else u.unit
        lines.append(f"| `{name}` | {u.description}, ${u.symbol}$ | $U({u.low:g}, {u.high:g})$ | {unit} | "
                     f"{_nominal(name, params)} |")
    return "\n".join(lines)
