"""The tightest turn of a planned path (:mod:`scara.planning.curvature`)."""

import numpy as np
import pytest

from scara.errors import ScaraValueError
from scara.planning.curvature import tightest_turn
from scara.trajectory import report_trajectory


@pytest.fixture(scope="module")
def traj():
    return report_trajectory()


def test_tightest_turn_is_the_bend_at_point_6(traj):
    """The acceleration peak of the trip: |a|^2 = (v^2 / rho)^2 + a_t^2 at the sample, near via point 6."""
    turn = tightest_turn(traj)
    assert abs(turn["time"] - traj.via[6]["time"]) < 0.1
    s = traj.sample(turn["time"])
    a_t = float(s.v @ s.a) / turn["speed"]
    assert turn["acceleration"] ** 2 == pytest.approx(turn["normal"] ** 2 + a_t**2, rel=1e-9)
    # the radius from central differences of the sampled positions (an independent second method)
    h = 1e-4
    p = traj.sample(turn["time"] + np.array([-h, 0.0, h])).p
    d1, d2 = (p[2] - p[0]) / (2 * h), (p[2] - 2 * p[1] + p[0]) / h**2
    assert np.linalg.norm(d1) ** 3 / np.linalg.norm(np.cross(d1, d2)) == pytest.approx(turn["radius"], rel=1e-3)
    assert turn["radius"] < 0.05  # a tight bend, far under the arcs' radii of 0.08 to 0.18 m


@pytest.mark.parametrize("n", [1, 2.5, True, "100"])
def test_tightest_turn_refuses_a_bad_sample_count(traj, n):
    with pytest.raises(ScaraValueError, match="^n must be"):
        tightest_turn(traj, n=n)
