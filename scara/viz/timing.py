"""Figures of :mod:`scara.planning.timing`: the trapezoidal progress laws and the speeds they give.

* :func:`plot_speed_profiles`: each segment's speed profile against its nominal trapezoid;
* :func:`plot_kinematics`: position, velocity and acceleration of the end effector over the trip;
* :func:`speed_axis`: the speed ``|v(t)|`` on a given axis (used by the replanning widget).
"""

import math

import numpy as np

from ..trajectory import Trapezoid
from . import style

style.apply()

__all__ = ["plot_speed_profiles", "plot_kinematics", "speed_axis"]


def _trapezoid_vertices(law, scale):
    """The exact corners of a trapezoidal speed ``scale * s-dot``: times and speeds (4 each)."""
    ta, td = law.phase_times()
    v = scale * law.peak_speed
    return np.array([law.start, ta, td, law.end]), np.array([0.0, v, v, 0.0])


def plot_speed_profiles(traj, n=3000, ncols=3, figsize=None):
    """Speed profile of every segment (the lost column of the report's Table 3) and the total speed.

    One small axis per segment shows the speed that segment contributes, ``L_j s_j'(t)`` (m/s,
    the line labelled ``"planned"``), with the segment's nominal interval ``[t_j, t_{j+1}]``
    shaded. When the segment leaves a via point it starts early: the planned trapezoid is drawn
    dotted in red, and the trapezoid it would have without the advance is drawn thin in grey.
    The last, wide axis shows the end-effector's speed ``|v(t)|``.

    Parameters
    ----------
    traj : Trajectory
    n : int
        Samples of ``|v(t)|``.
    ncols : int
        Segment axes per row.
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
        ``len(traj.segments) + 1`` axes; the total is the last one.
    """
    import matplotlib.pyplot as plt

    m = len(traj.segments)
    nrows = math.ceil(m / ncols)
    figsize = figsize or style.figsize((1.9 * nrows + 2.4) / (3.2 * ncols))
    fig = plt.figure(figsize=figsize, layout="constrained")
    grid = fig.add_gridspec(nrows + 1, ncols, height_ratios=[1] * nrows + [1.3])
    times = traj.times
    for j, (seg, curve, law) in enumerate(zip(traj.segments, traj.curves, traj.laws)):
        ax = fig.add_subplot(grid[j // ncols, j % ncols])
        t0, t1 = times[j], times[j + 1]
        ax.axvspan(t0, t1, color="0.9", zorder=0)
        t, v = _trapezoid_vertices(law, curve.length)
        advanced = law.start < t0 - 1e-12
        if advanced:
            nominal = Trapezoid(start=t0, duration=t1 - t0, accel=seg["accel"], decel=seg["decel"])
            tn, vn = _trapezoid_vertices(nominal, curve.length)
            ax.plot(tn, vn, color="0.5", lw=1.0, label="without advance")
            ax.plot(t, v, color=style.ADVANCE_COLOR, ls=":", lw=2.0, label="planned")
            ax.legend(fontsize=style.SMALL_FONT, loc="lower center")
            top = max(v.max(), vn.max())
        else:
            top = v.max()
            ax.plot(t, v, color=style.PATH_COLOR, lw=1.8, label="planned")
        ax.set_title(f"segment {j + 1} ({seg['kind']}, L = {curve.length:.3f} m)", fontsize=style.SMALL_FONT)
        ax.set_xlim(min(law.start, t0) - 0.3, t1 + 0.3)
        ax.set_ylim(0, 1.15 * top)
        ax.tick_params(labelsize=style.TICK_FONT)
        if j % ncols == 0:
            ax.set_ylabel("m/s", fontsize=style.SMALL_FONT)
    ax = fig.add_subplot(grid[nrows, :])
    t = np.linspace(traj.start, traj.duration, n)
    speed = np.linalg.norm(traj.sample(t).v, axis=-1)
    for tp in times:
        ax.axvline(tp, color="0.8", lw=0.8, zorder=0)
    ax.plot(t, speed, color="k", lw=1.5, label="|v(t)|")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|v| [m/s]")
    ax.set_title("end-effector speed |v(t)|: near a via point the two segments' velocities add as vectors",
                 fontsize=style.FONT)
    ax.set_xlim(traj.start, traj.duration)
    ax.set_ylim(bottom=0)
    return fig


def plot_kinematics(traj, n=3000, figsize=style.figsize(0.7)):
    """Position, velocity and acceleration against time, and the angle ``phi`` with its derivatives.

    Parameters
    ----------
    traj : Trajectory
    n : int
        Samples.
    figsize : (float, float)

    Returns
    -------
    matplotlib.figure.Figure
        3 x 2 axes: ``p, v, a`` components (x, y, z) on the left, ``phi, phi', phi''`` on the
        right; the points' times as vertical lines.
    """
    import matplotlib.pyplot as plt

    t = np.linspace(traj.start, traj.duration, n)
    s = traj.sample(t)
    fig, axes = plt.subplots(3, 2, figsize=figsize, sharex=True, layout="constrained")
    left = ((s.p, "p [m]"), (s.v, "v [m/s]"), (s.a, "a [m/s²]"))
    right = ((s.phi, "φ [rad]"), (s.phid, "φ' [rad/s]"), (s.phidd, "φ'' [rad/s²]"))
    for (data, name), ax in zip(left, axes[:, 0]):
        for k, (c, axis) in enumerate(zip(style.XYZ_COLORS, "xyz")):
            ax.plot(t, data[:, k], color=c, lw=1.3, label=axis)
        ax.set_ylabel(name)
    axes[0, 0].legend(ncols=3, fontsize=style.SMALL_FONT, loc="upper right")
    for (data, name), ax in zip(right, axes[:, 1]):
        ax.plot(t, data, color=style.OKABE_ITO["reddish_purple"], lw=1.3)
        ax.set_ylabel(name)
    for ax in axes.ravel():
        for tp in traj.times:
            ax.axvline(tp, color="0.8", lw=0.8, zorder=0)
        ax.grid(alpha=0.25)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes[0, 0].set_xlim(traj.start, traj.duration)
    return fig


def speed_axis(ax, traj, n=1500):
    """The end-effector speed ``|v(t)|`` of ``traj`` on ``ax``, the points' times as light vertical lines.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    traj : scara.trajectory.Trajectory
    n : int
        Number of samples.
    """
    t = np.linspace(traj.start, traj.duration, n)
    ax.plot(t, np.linalg.norm(traj.sample(t).v, axis=-1), color="k", lw=1.3)
    for tp in traj.times:
        ax.axvline(tp, color="0.8", lw=0.8, zorder=0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|v| [m/s]")
    ax.set_xlim(traj.start, traj.duration)
    ax.set_ylim(bottom=0)
