"""The report's 30 s trajectory (Tables 1-3) and the planner's public names.

This is the planner's public import path: ``from scara.trajectory import plan, PathPoint, PathSegment,
Trajectory, PlanningError``. :mod:`scara.planning` is the implementation package behind it (timing
laws, curves, the planner).

The trip starts in Gragnano, climbs Vesuvio and Monte Somma, comes down to Castel dell'Ovo and ends in
Marechiaro. The report's speed-profile column (Table 3) was lost; the book uses the same trapezoid for
every segment, accelerating for the first quarter of the segment's time and decelerating for the last
quarter (``accel = decel = 0.25``), unless other fractions are passed.
"""

import math

import numpy as np

from .planning import PathPoint, PathSegment, PlanningError, Trajectory, TrajectorySample, Trapezoid, plan
from .validate import int_index, real_array, real_scalar, show

__all__ = [
    "report_points", "report_segments", "report_trajectory", "PLACES",
    "PathPoint", "PathSegment", "PlanningError", "Trajectory", "TrajectorySample", "Trapezoid", "plan",
]

PLACES = {0: "Gragnano", 3: "Vesuvio", 4: "Monte Somma", 7: "Castel dell'Ovo", 9: "Marechiaro"}
"""The book's labels of the trip's places, by point index (the report names them, not their points)."""

_S2 = math.sqrt(2.0)
_END = (0.75 * math.cos(0.8 * math.pi / 2) + 0.5, -0.75 * math.sin(0.8 * math.pi / 2) + 0.2, 0.51)

# (time s, [x, y, z] m, kind, advance %, phi rad) — report Table 1
_TABLE1 = (
    (0.0, (0.8 / _S2 + 0.2, 0.8 / _S2, 13 / 25), "path", 0.0, 0.0),
    (5.0, (1 / (2 * _S2) + 0.2, 1 / (2 * _S2), 0.5), "path", 0.0, math.pi / 4),
    (8.0, (0.7, 0.0, 0.5), "path", 0.0, math.pi / 3),
    (12.0, (9 / 20, 0.0, 13 / 20), "via", 30.0, math.pi / 6),
    (16.0, (8 / 25, 0.0, 31 / 50), "via", 30.0, 0.0),
    (19.0, (0.2, 0.0, 0.5), "path", 0.0, math.pi / 2),
    (22.0, (0.7, 0.0, 0.5), "via", 50.0, math.pi / 2),
    (24.0, (0.5, -0.1, 0.5), "path", 0.0, math.pi / 3),
    (27.0, (11 / 20, -2 / 5, 0.5), "via", 20.0, 0.0),
    (30.0, _END, "path", 0.0, 0.0),
)

# curvature, plane vector — report Tables 2 and 3 (z0 = [0, 0, 1])
_TABLE3 = (
    (-1, None), (-1, None), (0, None), (1 / 0.08, (0.0, 0.0, 1.0)), (0, None),
    (-1, None), (-1, None), (1 / 0.18, (0.0, 0.0, 1.0)), (1 / 0.12, (0.0, 0.0, 1.0)),
)


def _advances(advances):
    """Checked ``{point index: percent}``: indices of the report's via points, real percents."""
    if advances is None:
        return {}
    if not isinstance(advances, dict):
        raise PlanningError(f"advances must be a dict {{point index: percent}}, got {show(advances)}")
    via = tuple(i for i, row in enumerate(_TABLE1) if row[2] == "via")
    out = {}
    for key, value in advances.items():
        i = int_index(key, "advances key (a point index)", 0, len(_TABLE1) - 1)
        if i not in via:
            raise PlanningError(f"advances[{i}]: point {i} is a path point; only the via points {via} have an advance")
        out[i] = real_scalar(value, f"advances[{i}]", low=0.0, high=100.0, unit="%")
        if out[i] == 100.0:
            raise PlanningError(f"advances[{i}] must be in [0, 100) percent, got {value!r}")
    return out


def report_points(advances=None):
    """The report's point table (Table 1) as a list of :class:`PathPoint`.

    Parameters
    ----------
    advances : dict {int: float}, optional
        Replace the advance (percent, in ``[0, 100)``) of the given via points, by point index
        (3, 4, 6 or 8); another index is an error.

    Returns
    -------
    list of PathPoint
        The points of Table 1, in order.
    """
    advances = _advances(advances)
    rows = []
    for i, (t, p, kind, adv, phi) in enumerate(_TABLE1):
        rows.append(PathPoint(t, p, kind, float(advances.get(i, adv)), phi, PLACES.get(i, "")))
    return rows


def report_segments(accel=0.25, decel=0.25):
    """The report's segment table (Tables 2-3) as a list of :class:`PathSegment`.

    Parameters
    ----------
    accel, decel : float or sequence of 9 floats
        Acceleration and deceleration fractions of every segment (or of each).

    Returns
    -------
    list of PathSegment
        The segments of Tables 2-3, in order.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``decel`` or ``accel`` are not real arrays of their shapes and ranges.
    PlanningError
        If ``accel`` or ``decel`` is neither a number nor a sequence of 9 numbers.
    """
    n = len(_TABLE3)
    acc = real_array(accel, "accel")
    dec = real_array(decel, "decel")
    for name, a in (("accel", acc), ("decel", dec)):
        if a.shape not in ((), (n,)):
            raise PlanningError(f"{name} must be a number or a sequence of {n} numbers, got shape {a.shape}")
    acc = [float(v) for v in np.broadcast_to(acc, (n,))]
    dec = [float(v) for v in np.broadcast_to(dec, (n,))]
    return [PathSegment(k, plane, a, d) for (k, plane), a, d in zip(_TABLE3, acc, dec)]


def report_trajectory(accel=0.25, decel=0.25, advances=None, reach=(0.0, 1.0)):
    """The report's 30 s trajectory.

    Parameters
    ----------
    accel, decel : float or sequence of 9 floats
        Timing fractions (the report's values are lost; 0.25 each by default).
    advances : dict {int: float}, optional
        Via advances in percent by point index (report: 30 % at points 3 and 4, 50 % at 6, 20 % at 8).
    reach : (float, float) or None
        Workspace annulus to check, m (default: the book's robot, ``Scara().reach``).

    Returns
    -------
    Trajectory

    Examples
    --------
    >>> traj = report_trajectory()
    >>> traj.duration
    30.0
    """
    return plan(report_points(advances), report_segments(accel, decel), reach=reach)
