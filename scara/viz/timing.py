"""Figures of :mod:`scara.planning.timing`: the trapezoidal progress laws and the speeds they give.

* :func:`plot_speed_profiles`: each segment's speed profile against its nominal trapezoid;
* :func:`plot_kinematics`: position, velocity and acceleration of the end effector over the trip, the
  tightest turn (:func:`scara.planning.curvature.tightest_turn`) marked;
* :func:`speed_axis`: the speed ``|v(t)|`` on a given axis (used by the replanning widget).
"""

import numpy as np

from ..planning.curvature import tightest_turn
from ..trajectory import Trapezoid
from . import style

style.apply()

__all__ = ["plot_speed_profiles", "plot_kinematics", "speed_axis"]


def _trapezoid_vertices(law, scale):
    """The exact corners of a trapezoidal speed ``scale * s-dot``: times and speeds (4 each)."""
    ta, td = law.phase_times()
    v = scale * law.peak_speed
    return np.array([law.start, ta, td, law.end]), np.array([0.0, v, v, 0.0])


def plot_speed_profiles(traj, n=3000, figsize=style.figsize(0.62)):
    """Speed profile of every segment (the lost column of the report's Table 3) and the total speed.

    Two axes on one time axis. The upper one shows the speed each segment contributes,
    ``L_j s_j'(t)`` (m/s), one trapezoid per segment labelled with its number, over the segments'
    nominal intervals ``[t_j, t_{j+1}]`` shaded in turn. A segment leaving a via point starts early:
    its planned trapezoid is dotted, and the trapezoid it would have without the advance is drawn
    thin in grey. The lower axis shows the end-effector's speed ``|v(t)|``.

    Parameters
    ----------
    traj : Trajectory
    n : int
        Samples of ``|v(t)|``.
    figsize : (float, float)
        Inches.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes. Line gids of the upper one: ``"planned-<j>"`` and, after a via point,
        ``"nominal-<j>"`` (segment ``j`` numbered from 1); the lower one's line has the label
        ``"|v(t)|"``.
    """
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    fig, (ax, ax2) = plt.subplots(2, 1, figsize=figsize, sharex=True, layout="constrained",
                                  height_ratios=(1.15, 1.0))
    times = traj.times
    top = max(curve.length * law.peak_speed for curve, law in zip(traj.curves, traj.laws))
    for j, (seg, curve, law) in enumerate(zip(traj.segments, traj.curves, traj.laws)):
        t0, t1 = times[j], times[j + 1]
        ax.axvspan(t0, t1, color="0.93" if j % 2 else "0.86", zorder=0, lw=0)
        t, v = _trapezoid_vertices(law, curve.length)
        advanced = law.start < t0 - 1e-12
        if advanced:
            nominal = Trapezoid(start=t0, duration=t1 - t0, accel=seg["accel"], decel=seg["decel"])
            tn, vn = _trapezoid_vertices(nominal, curve.length)
            ax.plot(tn, vn, color="0.45", lw=0.9, gid=f"nominal-{j + 1}")
        ax.plot(t, v, color=style.ADVANCE_COLOR if advanced else style.PATH_COLOR, ls=":" if advanced else "-",
                lw=2.0 if advanced else 1.8, gid=f"planned-{j + 1}")
        ax.text(0.5 * (t0 + t1), v.max() + 0.04 * top, str(j + 1), ha="center", va="bottom", fontsize=style.FONT)
    ax.set_ylim(0, 1.3 * top)
    ax.set_ylabel("segment speed [m/s]")
    handles = [Line2D([], [], color=style.PATH_COLOR, lw=1.8, label="segment j (number above)"),
               Line2D([], [], color=style.ADVANCE_COLOR, ls=":", lw=2.0, label="after a via point, advanced"),
               Line2D([], [], color="0.45", lw=0.9, label="same without advance")]
    ax.legend(handles=handles, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncols=3, frameon=False,
              fontsize=style.SMALL_FONT, borderaxespad=0.2)
    t = np.linspace(traj.start, traj.duration, n)
    speed = np.linalg.norm(traj.sample(t).v, axis=-1)
    for tp in times:
        ax2.axvline(tp, color="0.8", lw=0.8, zorder=0)
    ax2.plot(t, speed, color="k", lw=1.5, label="|v(t)|")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("|v| [m/s]")
    ax2.set_ylim(0, 1.15 * speed.max())
    ax2.set_xlim(traj.start, traj.duration)
    ax2.set_xticks(times)
    ax2.set_xticklabels([f"{tp:g}" for tp in times])
    ax.tick_params(labelbottom=True)
    ax.set_xticks(times)
    ax.set_xticklabels([f"{tp:g}" for tp in times])
    for ax_ in (ax, ax2):
        ax_.grid(axis="y", alpha=0.3)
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
    axes[0, 0].legend(ncols=3, fontsize=style.SMALL_FONT, loc="lower left", bbox_to_anchor=(0.0, 1.0),
                      frameon=False, borderaxespad=0.2)
    turn = tightest_turn(traj)
    k = int(np.argmin(np.abs(t - turn["time"])))
    axes[2, 0].annotate(f"turn of radius {1e3 * turn['radius']:.0f} mm\nat t = {turn['time']:.2f} s",
                        (t[k], s.a[k, np.argmax(np.abs(s.a[k]))]), xytext=(-12, 4), textcoords="offset points",
                        ha="right", va="bottom", fontsize=style.SMALL_FONT)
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
