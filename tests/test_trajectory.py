"""The trajectory planner's guarantees, on the report's table and on random valid tables."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from scara import Scara
from scara.planning import PathPoint, PathSegment, PlanningError, Trapezoid, plan
from scara.trajectory import PLACES, report_points, report_segments, report_trajectory

DT = 1e-4


@pytest.fixture(scope="module")
def report():
    return report_trajectory()


# ----------------------------------------------------------------------------- timing law
@settings(max_examples=100, deadline=None)
@given(T=st.floats(0.1, 20), fa=st.floats(0.01, 0.99), frac=st.floats(0.01, 1.0))
def test_trapezoid_profile(T, fa, frac):
    fd = (1 - fa) * frac
    law = Trapezoid(start=1.0, duration=T, accel=fa, decel=fd)
    t = np.linspace(1.0, 1.0 + T, 20001)
    s, sd, sdd = law.evaluate(t)
    assert s[0] == 0 and s[-1] == 1 and sd[0] == 0 and abs(sd[-1]) < 1e-12 * law.peak_speed
    # speed integrates to the progress: the trapezoid rule is exact on each linear piece of the
    # speed and errs by at most (ramp acceleration) h^2 / 8 at each of the two kinks between nodes
    h = t[1] - t[0]
    kink = max(law.acceleration, law.deceleration) * h**2 / 8
    integral = np.concatenate([[0], np.cumsum(0.5 * (sd[1:] + sd[:-1]) * np.diff(t))])
    assert np.abs(integral - s).max() < 2 * kink + 1e-12
    ta, td = law.phase_times()
    inside = lambda lo, hi: (t > lo + 1e-9) & (t < hi - 1e-9)  # noqa: E731
    assert np.allclose(sdd[inside(1.0, ta)], law.acceleration)
    assert np.allclose(sdd[inside(ta, td)], 0.0)
    assert np.allclose(sdd[inside(td, 1.0 + T)], -law.deceleration)
    assert law.peak_speed == pytest.approx(1 / (T * (1 - (fa + fd) / 2)))
    # the sampled peak misses the true one by at most one step of the steeper ramp
    assert law.peak_speed - max(law.acceleration, law.deceleration) * h <= sd.max() <= law.peak_speed * (1 + 1e-9)  # round-off of t - start


# ----------------------------------------------------------------------------- report table
def test_report_table(report):
    assert report.duration == 30.0
    assert len(report.points) == 10 and len(report.segments) == 9
    assert [s["kind"] for s in report.segments] == ["spline", "spline", "line", "circle", "line",
                                                    "spline", "spline", "circle", "circle"]
    assert {i: report.points[i]["name"] for i in PLACES} == PLACES
    assert [i for i, p in enumerate(report.points) if p["kind"] == "via"] == [3, 4, 6, 8]
    end = report.points[-1]["position"]
    assert end == pytest.approx([0.75 * math.cos(0.4 * math.pi) + 0.5, -0.75 * math.sin(0.4 * math.pi) + 0.2, 0.51])


def _check_guarantees(traj):
    t = np.arange(traj.start, traj.duration + DT / 2, DT)
    s = traj.sample(t)
    # path points reached exactly at their times, at rest
    for p in traj.points:
        if p["kind"] == "path":
            at = traj.sample(p["time"])
            assert np.abs(at.p - p["position"]).max() < 1e-9
            assert np.abs(at.v).max() < 1e-9
            assert abs(float(at.phi) - p["phi"]) < 1e-12
    # position and velocity continuous: increments bounded by the next derivative's bound x dt
    # (1 % over the sampled maximum covers the peak between samples; a jump would be far larger)
    vmax, amax = np.abs(s.v).max(), np.abs(s.a).max()
    assert np.isfinite(amax)
    assert np.abs(np.diff(s.p, axis=0)).max() <= 1.01 * vmax * DT + 1e-15
    assert np.abs(np.diff(s.v, axis=0)).max() <= 1.01 * amax * DT + 1e-15
    # velocity is the derivative of position (central differences, O(dt^2 * jerk-free))
    fd = (s.p[2:] - s.p[:-2]) / (2 * DT)
    assert np.abs(fd - s.v[1:-1]).max() < amax * DT * 1.01 + 1e-9
    # via points: no sample of the two segments around one comes closer than the reported closest
    # approach, which is attained (the path may visit the same place at other times)
    for i, info in traj.via.items():
        target = traj.points[i]["position"]
        near = (t >= traj.laws[i - 1].start) & (t <= traj.laws[i].end)
        d = np.linalg.norm(s.p[near] - target, axis=1)
        assert d.min() >= info["distance"] - 1e-12
        assert np.linalg.norm(traj.sample(info["time"]).p - target) == pytest.approx(info["distance"], abs=1e-12)
    return t, s


def test_report_guarantees(report):
    t, s = _check_guarantees(report)
    q = Scara().ikine(s.x)  # every sample is reachable (raises otherwise)
    assert np.all(np.isfinite(q))
    assert set(report.via) == {3, 4, 6, 8}
    assert all(0 < v["distance"] < 0.05 for v in report.via.values())


def _alone(traj, j):
    """Times at which only segment j moves (no via overlap with its neighbours), inner margin 1e-6 s."""
    lo = traj.laws[j].start if j == 0 else max(traj.laws[j].start, traj.laws[j - 1].end)
    hi = traj.laws[j].end if j == len(traj.laws) - 1 else min(traj.laws[j].end, traj.laws[j + 1].start)
    return lo + 1e-6, hi - 1e-6


def test_report_each_segment_follows_its_trapezoid(report):
    """Outside via overlaps: speed = L * s-dot, tangential acceleration = L * s-ddot, and the
    distance travelled is the arc length."""
    for j, (curve, law) in enumerate(zip(report.curves, report.laws)):
        t = np.linspace(*_alone(report, j), 4001)
        s = report.sample(t)
        _, sd, sdd = law.evaluate(t)
        speed = np.linalg.norm(s.v, axis=1)
        assert np.abs(speed - curve.length * sd).max() < 1e-9
        tangent = s.v / np.maximum(speed, 1e-300)[:, None]
        tangential = (s.a * tangent).sum(axis=1)
        moving = speed > 1e-6
        assert np.abs(tangential[moving] - curve.length * sdd[moving]).max() < 1e-7
        if curve.kind == "circle":
            normal = np.linalg.norm(s.a - tangential[:, None] * tangent, axis=1)
            assert np.abs(normal[moving] - speed[moving] ** 2 / curve.radius).max() < 1e-7
        # the progress law integrates to the arc length over the whole segment
        tt = np.linspace(law.start, law.end, 200001)
        _, rate, _ = law.evaluate(tt)
        assert np.trapezoid(curve.length * rate, tt) == pytest.approx(curve.length, rel=1e-8)


def test_report_circles_radius_and_plane(report):
    for curve in report.curves:
        if curve.kind != "circle":
            continue
        sigma = np.linspace(0, curve.length, 501)
        p, _, _ = curve.evaluate(sigma)
        assert np.abs(np.linalg.norm(p - curve.centre, axis=1) - curve.radius).max() < 1e-12
        assert np.abs((p - curve.centre) @ curve.normal).max() < 1e-12
        assert np.abs(p[-1] - curve.p1).max() < 1e-12
        assert 0 < curve.angle <= math.pi + 1e-12  # the shorter arc
        # the book's plane rule: the normal is z0's component perpendicular to the chord
        chord = (curve.p1 - curve.p0) / np.linalg.norm(curve.p1 - curve.p0)
        z = np.array([0.0, 0.0, 1.0])
        expected = z - (z @ chord) * chord
        assert curve.normal == pytest.approx(expected / np.linalg.norm(expected), abs=1e-15)
    assert [round(1 / report.segments[j]["curvature"], 12) for j in (3, 7, 8)] == [0.08, 0.18, 0.12]


def test_circle_without_plane_uses_spline_midpoint():
    """Appendix B: the plane through the chord and the midpoint of the spline through all points."""
    pts = [PathPoint(0, (0.5, 0.0, 0.3)), PathPoint(2, (0.6, 0.3, 0.3)), PathPoint(4, (0.3, 0.5, 0.45)),
           PathPoint(6, (0.0, 0.6, 0.4))]
    traj = plan(pts, [0, PathSegment(1 / 0.2), 0])
    circle = traj.curves[1]
    from scara.planning.curves import spline_through

    spline, _ = spline_through(traj.positions, parameter=traj.times)
    mid = spline(3.0)
    assert abs((mid - circle.p0) @ circle.normal) < 1e-12  # the midpoint lies in the circle's plane
    # and the arc bulges towards it: the midpoint is on the side of the chord opposite the centre
    chord_mid = 0.5 * (circle.p0 + circle.p1)
    assert (mid - chord_mid) @ (circle.centre - chord_mid) < 0
    _check_guarantees(traj)


# ----------------------------------------------------------------------------- random tables
@st.composite
def tables(draw):
    n = draw(st.integers(2, 6))
    pts = []
    t = 0.0
    for i in range(n):
        r = draw(st.floats(0.3, 0.75))
        ang = draw(st.floats(-2.5, 2.5))
        z = draw(st.floats(0.1, 0.8))
        kind = "via" if 0 < i < n - 1 and draw(st.booleans()) else "path"
        adv = draw(st.floats(0.0, 60.0)) if kind == "via" else 0.0
        pts.append(PathPoint(t, (r * math.cos(ang), r * math.sin(ang), z), kind, adv, draw(st.floats(-3, 3))))
        t += draw(st.floats(0.5, 4.0))
    segs = []
    for j in range(n - 1):
        p0, p1 = np.array(pts[j].position), np.array(pts[j + 1].position)
        chord = np.linalg.norm(p1 - p0)
        assume(chord > 0.02)
        kind = draw(st.sampled_from(["line", "spline", "circle"]))
        curvature = {"line": 0.0, "spline": -1.0}.get(kind)
        plane = None
        if kind == "circle":
            curvature = 1 / (chord / 2 * draw(st.floats(1.0, 3.0)))
            plane = draw(st.sampled_from([None, (0.0, 0.0, 1.0), (1.0, 0.5, 0.2)]))
        fa = draw(st.floats(0.05, 0.6))
        fd = draw(st.floats(0.05, 1.0 - fa))
        segs.append(PathSegment(curvature, plane, fa, fd))
    return pts, segs


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(table=tables())
def test_random_tables_keep_the_guarantees(table):
    pts, segs = table
    try:
        traj = plan(pts, segs, reach=Scara().reach)
    except PlanningError as exc:  # some random tables are invalid by construction: skip those
        assume(not any(w in str(exc) for w in ("workspace", "defines no plane", "parallel to the chord",
                                               "before segments")))
        raise
    _, s = _check_guarantees(traj)
    assert np.all(np.isfinite(Scara().ikine(s.x)))  # every sample has a closed-form IK solution


# ----------------------------------------------------------------------------- bad input
def _points(n=3):
    return [PathPoint(2.0 * i, (0.5, 0.1 * i, 0.4)) for i in range(n)]


BAD = [
    # (points modifier, segments, expected message fragment)
    ("fewer than two points", lambda p: p[:1], [], "at least 2 points, got 1"),
    ("too few segments", lambda p: p, [0], "3 points need 2 segments"),
    ("too many segments", lambda p: p, [0, 0, 0], "3 points need 2 segments"),
    ("equal times", lambda p: [p[0], PathPoint(0.0, (0.5, 0.1, 0.4)), p[2]], [0, 0], r"points\[1\]\.time must be later"),
    ("decreasing times", lambda p: [p[0], p[1], PathPoint(1.0, (0.5, 0.2, 0.4))], [0, 0], r"points\[2\]\.time must be later"),
    ("NaN time", lambda p: [p[0], PathPoint(float("nan"), (0.5, 0.1, 0.4)), p[2]], [0, 0], r"points\[1\]\.time must be finite"),
    ("NaN coordinate", lambda p: [p[0], PathPoint(2.0, (0.5, float("nan"), 0.4)), p[2]], [0, 0], r"points\[1\]\.position must be finite"),
    ("two coordinates", lambda p: [p[0], PathPoint(2.0, (0.5, 0.1)), p[2]], [0, 0], r"points\[1\]\.position must have shape \(3,\), got shape \(2,\)"),
    ("text coordinate", lambda p: [p[0], PathPoint(2.0, ("a", 0, 0)), p[2]], [0, 0], r"points\[1\]\.position must contain real numbers, got \('a', 0, 0\)"),
    ("unknown kind", lambda p: [p[0], PathPoint(2.0, (0.5, 0.1, 0.4), "corner"), p[2]], [0, 0], r"points\[1\]\.kind must be 'path' or 'via'"),
    ("via first", lambda p: [PathPoint(0.0, (0.5, 0, 0.4), "via", 10), p[1], p[2]], [0, 0], r"points\[0\]\.kind: the first and the last"),
    ("via last", lambda p: [p[0], p[1], PathPoint(4.0, (0.5, 0.2, 0.4), "via", 10)], [0, 0], r"points\[2\]\.kind: the first and the last"),
    ("advance 100", lambda p: [p[0], PathPoint(2.0, (0.5, 0.1, 0.4), "via", 100), p[2]], [0, 0], r"points\[1\]\.advance must be in \[0, 100\)"),
    ("negative advance", lambda p: [p[0], PathPoint(2.0, (0.5, 0.1, 0.4), "via", -5), p[2]], [0, 0], r"points\[1\]\.advance must be in \[0, 100\)"),
    ("advance on a path point", lambda p: [p[0], PathPoint(2.0, (0.5, 0.1, 0.4), "path", 20), p[2]], [0, 0], r"points\[1\]\.advance must be 0 for a path point"),
    ("NaN angle", lambda p: [p[0], PathPoint(2.0, (0.5, 0.1, 0.4), phi=float("nan")), p[2]], [0, 0], r"points\[1\]\.phi must be finite"),
    ("unknown curvature", lambda p: p, [0, -2], r"segments\[1\]\.curvature must be -1 \(spline\), 0 \(line\) or 1/radius > 0, got -2"),
    ("NaN curvature", lambda p: p, [0, float("nan")], r"segments\[1\]\.curvature must be finite"),
    ("radius below half chord", lambda p: p, [0, 1 / 0.04], r"segments\[1\]\.curvature: radius 0\.04 m is shorter than half the chord"),
    ("accel + decel > 1", lambda p: p, [PathSegment(0, None, 0.6, 0.5), 0], r"segments\[0\]: accel \+ decel fractions must not exceed 1"),
    ("zero accel", lambda p: p, [PathSegment(0, None, 0.0, 0.5), 0], r"segments\[0\]\.accel fraction must be in \(0, 1\]"),
    ("decel above one", lambda p: p, [0, PathSegment(0, None, 0.2, 1.5)], r"segments\[1\]\.decel fraction must be in \(0, 1\]"),
    ("plane on a line", lambda p: p, [PathSegment(0, (0, 0, 1)), 0], r"segments\[0\]\.plane is only for circular segments"),
    ("zero plane vector", lambda p: p, [PathSegment(1 / 0.2, (0, 0, 0)), 0], r"segments\[0\]\.plane must be a non-zero vector"),
    ("plane along the chord", lambda p: p, [PathSegment(1 / 0.2, (0, 1, 0)), 0], r"segments\[0\]\.plane: plane vector .* is parallel to the chord"),
    ("circle between coincident points", lambda p: [p[0], PathPoint(2.0, (0.5, 0.0, 0.4)), p[2]], [1 / 0.2, 0], r"segments\[0\]: a circle needs distinct end points"),
    ("spline between coincident points", lambda p: [p[0], PathPoint(2.0, (0.5, 0.0, 0.4)), p[2]], [-1, -1], r"segments\[0\]: a spline needs distinct end points"),
    ("not a row", lambda p: [p[0], "row", p[2]], [0, 0], r"points\[1\] must be a PathPoint or a dict, got str"),
    ("unknown field", lambda p: [p[0], {"time": 2.0, "position": (0.5, 0.1, 0.4), "speed": 3}, p[2]], [0, 0], r"points\[1\]: .*unexpected keyword argument 'speed'"),
    ("bad segment row", lambda p: p, [0, "arc"], r"segments\[1\] must be a PathSegment, a dict or a curvature, got str"),
    ("outside the workspace", lambda p: [p[0], PathPoint(2.0, (0.95, 0.5, 0.4)), p[2]], [0, 0], r"segments\[0\] \(points\[0\] -> points\[1\]\) leaves the workspace"),
    ("advance before the previous segment", lambda p: [p[0], PathPoint(1.0, (0.5, 0.1, 0.4), "via", 90), PathPoint(20.0, (0.5, 0.2, 0.4))], [0, 0], r"points\[1\]\.advance: 90\.0 % makes segments\[1\] start"),
]


@pytest.mark.parametrize("name, make_points, segments, message", BAD, ids=[b[0] for b in BAD])
def test_bad_tables_raise_naming_row_and_field(name, make_points, segments, message):
    with pytest.raises(PlanningError, match=message):
        plan(make_points(_points()), segments, reach=Scara().reach)


def test_planning_error_is_a_value_error():
    assert issubclass(PlanningError, ValueError)
    assert len(BAD) >= 20


def test_report_tables_can_be_tuned():
    slow_start = report_trajectory(accel=[0.5] + [0.25] * 8, decel=0.25, advances={6: 10.0})
    assert slow_start.laws[0].accel == 0.5
    assert slow_start.via[6]["distance"] < report_trajectory().via[6]["distance"]  # less advance, closer pass
    with pytest.raises(PlanningError, match="sequence of 9"):
        report_segments(accel=[0.2, 0.3])
    assert len(report_points()) == 10
