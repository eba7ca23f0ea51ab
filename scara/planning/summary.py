"""Two numbers that summarise a planned trip: its fastest segment and its largest miss of a via point."""

__all__ = ["fastest_segment_speed", "largest_via_miss"]


def fastest_segment_speed(traj):
    """The largest nominal peak speed of a segment, ``max_j L_j s_j'_max``, m/s.

    Parameters
    ----------
    traj : scara.trajectory.Trajectory
        The planned trip; segment ``j`` of length ``L_j`` (m) follows its timing law's peak rate
        ``s_j'_max`` (1/s).

    Returns
    -------
    float
        The speed, m/s (0 for a trip of dwells).
    """
    return max((curve.length * law.peak_speed for curve, law in zip(traj.curves, traj.laws)), default=0.0)


def largest_via_miss(traj):
    """How close the trip passes its worst-served via point: the largest closest-approach distance, m.

    Parameters
    ----------
    traj : scara.trajectory.Trajectory
        The planned trip (its ``via`` maps each via point to its closest approach).

    Returns
    -------
    float
        The distance, m; 0 when the trip has no via point.
    """
    return max((v["distance"] for v in traj.via.values()), default=0.0)
