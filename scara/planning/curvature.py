"""Curvature along a planned path: where the end effector turns tightest.

An arm moving at speed ``|v|`` on a curve of radius ``rho`` needs the normal acceleration ``|v|^2 / rho``
on top of the tangential one; the radius of curvature of a sampled motion is ``|v|^3 / |v x a|``.
"""

import math

import numpy as np

from ..validate import int_index

__all__ = ["tightest_turn"]


def tightest_turn(traj, n=6001):
    """Where the path's acceleration is largest: time, ``|a|``, speed and radius of curvature there.

    Parameters
    ----------
    traj : scara.trajectory.Trajectory
        The planned trip.
    n : int
        Samples over the trip, evenly spaced from ``traj.start`` to ``traj.duration`` (at least 2).

    Returns
    -------
    dict
        ``time`` (s), ``acceleration`` (``|a|``, m/s²), ``speed`` (m/s), ``radius`` (m, the radius
        of curvature ``|v|^3 / |v x a|``, infinite on a straight stretch) and ``normal``
        (``|v|^2 / radius``, m/s²) at the sample of largest ``|a|``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``n`` is not an integer of at least 2.
    """
    n = int_index(n, "n", low=2)
    t = np.linspace(traj.start, traj.duration, n)
    s = traj.sample(t)
    k = int(np.argmax(np.linalg.norm(s.a, axis=-1)))
    v, a = s.v[k], s.a[k]
    speed = float(np.linalg.norm(v))
    cross = float(np.linalg.norm(np.cross(v, a)))
    radius = speed**3 / cross if cross > 0 else math.inf
    return {"time": float(t[k]), "acceleration": float(np.linalg.norm(a)), "speed": speed, "radius": radius,
            "normal": speed**2 / radius if math.isfinite(radius) else 0.0}
