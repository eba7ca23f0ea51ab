"""Figures of the chapter on the C controller (:mod:`scara.experiments.c_controller`).

* :func:`plot_equality`: ``tau_C - tau_numba`` along each book run, against the tests' round-off bound;
* :func:`plot_step_times`: histograms of the time per step of each law, C against numba, medians marked.

The torque close-ups of the quantised and the slowly sampled runs are
:func:`scara.viz.robust.plot_torque_comparison`'s.
"""

import numpy as np

from . import style

style.apply()

__all__ = ["LAW_LABELS", "C_COLOR", "NUMBA_COLOR", "BOUND", "plot_equality", "plot_step_times"]

LAW_LABELS = {
    "computed_torque": "computed torque", "robust": "robust", "adaptive_base": "adaptive (base parameters)",
    "adaptive_full": "adaptive (20 parameters)", "parallel": "parallel force/position, plate",
    "impedance": "impedance", "position_loop": "force, inner position loop",
    "velocity_loop": "force, inner velocity loop", "pd_gravity": "PD + gravity",
    "operational_space": "operational space", "gravity_compensation": "gravity compensation",
}
"""Titles of the C laws, by C name."""

C_COLOR = style.OKABE_ITO["blue"]
"""Colour of the C law."""

NUMBA_COLOR = style.OKABE_ITO["orange"]
"""Colour of the numba law."""

BOUND = 1e-12
"""The tests' bound on ``|tau_C - tau_numba|``, relative to the run's largest torque."""

_JOINTS = ("joint 1", "joint 2", "joint 3", "joint 4")


def _grid(n, figsize, sharex):
    import matplotlib.pyplot as plt

    rows = (n + 1) // 2
    fig, axes = plt.subplots(rows, 2, figsize=figsize, sharex=sharex, layout="constrained", squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, axes.flat[:n]


def plot_equality(differences, t, figsize=None):
    """The torque difference C minus numba along each run, relative to its largest torque.

    One axes per law: the four joints' ``(tau_C - tau_numba) / max |tau|`` over time (zero where the two
    agree bit for bit) inside the band of the tests' bound :data:`BOUND` (shaded), and the largest
    absolute difference in N m written in the corner.

    Parameters
    ----------
    differences : dict
        ``name -> (difference (N, 4), scale)`` (:func:`scara.experiments.c_controller.torque_difference`):
        N m (N for joint 3) and the run's largest torque.
    t : dict or (N,) array_like
        Sample times, s: one array for every run or a dict by name.
    figsize : (float, float), optional
        Inches; default full width.

    Returns
    -------
    matplotlib.figure.Figure
        Axes titled with :data:`LAW_LABELS`; lines labelled ``"joint 1"`` ... ``"joint 4"``.
    """
    n = len(differences)
    fig, axes = _grid(n, figsize or style.figsize(0.27 * ((n + 1) // 2) + 0.1), sharex=True)
    for ax, (name, (diff, scale)) in zip(axes, differences.items()):
        times = np.asarray(t[name] if isinstance(t, dict) else t)
        ax.axhspan(-BOUND, BOUND, color="0.9", lw=0, zorder=0)
        for j in range(4):
            ax.plot(times, np.asarray(diff)[:, j] / scale, lw=1.0, label=_JOINTS[j])
        ax.set_ylim(-1.6 * BOUND, 1.6 * BOUND)
        ax.set_title(LAW_LABELS.get(name, name), fontsize=style.FONT)
        worst = float(np.abs(diff).max())
        shown = f"{worst:.1e}" if worst else "0"
        ax.text(0.02, 0.06, f"max |Δτ| = {shown} of {scale:.0f} N m", transform=ax.transAxes,
                fontsize=style.SMALL_FONT)
        ax.text(0.98, 0.94, "tests' bound (shaded)", transform=ax.transAxes, ha="right", va="top",
                fontsize=style.SMALL_FONT, color="0.35")
    for ax in axes[::2]:
        ax.set_ylabel(r"$\Delta\tau / \max|\tau|$")
    for ax in axes[-2:]:
        ax.set_xlabel("time [s]")
    axes[0].legend(loc="lower left", bbox_to_anchor=(0.0, 1.12), ncols=4, frameon=False, fontsize=style.SMALL_FONT)
    return fig


def plot_step_times(times, figsize=None, bins=60):
    """Histograms of the time per control step, the C law against the numba law, one axes per law.

    Parameters
    ----------
    times : dict
        ``name -> (C ns (n,), numba ns (m,))`` per step
        (:func:`scara.experiments.c_controller.c_step_times`, :func:`~scara.experiments.c_controller.numba_step_times`).
    figsize : (float, float), optional
        Inches; default full width.
    bins : int
        Bins from 0 to the 99.9th percentile of all the times (a slower step, a preempted one on a shared
        machine, is counted in the last bin).

    Returns
    -------
    matplotlib.figure.Figure
        Axes titled with :data:`LAW_LABELS`; the histograms labelled ``"C"`` and ``"numba"``, the medians
        (dashed lines) ``"C median"``, ``"numba median"``; x in µs, counts as a share of steps.
    """
    n = len(times)
    fig, axes = _grid(n, figsize or style.figsize(0.25 * ((n + 1) // 2) + 0.12), sharex=True)
    every = np.concatenate([np.concatenate(pair) for pair in times.values()]) * 1e-3
    edges = np.linspace(0.0, 1.05 * np.percentile(every, 99.9), bins + 1)
    for ax, (name, pair) in zip(axes, times.items()):
        for label, ns, color in zip(("C", "numba"), pair, (C_COLOR, NUMBA_COLOR)):
            us = np.clip(np.asarray(ns) * 1e-3, edges[0], edges[-1])
            ax.hist(us, bins=edges, weights=np.full(us.size, 100.0 / us.size), histtype="step", lw=1.4,
                    color=color, label=label)
            ax.axvline(np.median(us), color=color, ls="--", lw=1.0, label=f"{label} median")
        ax.set_xlim(edges[0], edges[-1])
        ax.set_title(LAW_LABELS.get(name, name), fontsize=style.FONT)
    for ax in axes[::2]:
        ax.set_ylabel("steps [%]")
    for ax in axes[-2:]:
        ax.set_xlabel("time per step [µs]")
    axes[0].legend(loc="lower left", bbox_to_anchor=(0.0, 1.12), ncols=4, frameon=False, fontsize=style.SMALL_FONT)
    return fig
