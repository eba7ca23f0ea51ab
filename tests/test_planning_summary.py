"""A planned trip's fastest segment and largest via miss (:mod:`scara.planning.summary`)."""

import numpy as np
import pytest

from scara.planning import PathPoint, plan
from scara.planning.summary import fastest_segment_speed, largest_via_miss
from scara.trajectory import report_trajectory


def test_fastest_segment_of_a_trapezoid_line():
    """0.6 m in 2 s with quarter ramps: the peak speed is L / (T (1 - 1/4)) = 0.4 m/s, as sampled."""
    pts = [PathPoint(0.0, (0.5, 0.0, 0.3)), PathPoint(2.0, (0.5, 0.6, 0.3)), PathPoint(4.0, (0.5, 0.6, 0.3))]
    traj = plan(pts, [0, 0])
    assert fastest_segment_speed(traj) == pytest.approx(0.6 / (2.0 * 0.75), rel=1e-12)
    speed = np.linalg.norm(traj.sample(np.linspace(0.0, 4.0, 4001)).v, axis=-1)
    assert speed.max() == pytest.approx(0.4, rel=1e-9)  # the cruise phase is sampled
    assert largest_via_miss(traj) == 0.0  # no via point


def test_report_trip_passes_near_its_via_points():
    """The via points are passed near, not through: a positive miss, centimetres at most."""
    traj = report_trajectory()
    miss = largest_via_miss(traj)
    assert 0.0 < miss < 0.05
    # the miss is a closest approach: no sample near that time comes nearer the worst via point (the path
    # passes through the same place at another time: point 6 is point 2)
    i = max(traj.via, key=lambda j: traj.via[j]["distance"])
    t_i = traj.via[i]["time"]
    p = traj.sample(np.linspace(t_i - 1.0, t_i + 1.0, 20001)).p
    # a 0.1 ms grid finds the minimum to (v dt / 2)^2 / (2 miss), about 1e-8 m at 0.4 m/s
    assert np.linalg.norm(p - traj.positions[i], axis=1).min() == pytest.approx(miss, rel=1e-5)
