"""The trajectory planner: a declarative path table in, a sampled trajectory out.

A table is a list of points and, between consecutive points, a list of segments.

* Each **point** has a time, a position ``[x, y, z]`` in the base frame, a kind and an orientation
  (the angle ``phi`` of the end-effector about ``z0``). A *path* point is reached exactly at its
  time, at rest. A *via* point is passed near: the segment that leaves it starts early by its
  ``advance`` (a percentage of that segment's nominal duration) and keeps its nominal end time, so
  it superposes on the end of the segment arriving at the via point and the corner is rounded with
  a continuous velocity.
* Each **segment** has a curvature code (report Table 2): ``-1`` spline (a natural cubic spline
  through the points of consecutive spline segments, continuous second derivative), ``0`` straight
  line, ``1/rho`` circular arc of radius ``rho``, with an optional plane vector (see
  :func:`scara.planning.curves.circle_through`); and the acceleration and deceleration fractions of
  its trapezoidal timing law.

The end-effector position is the superposition of the segments' displacements,
``p(t) = p_0 + sum_j [c_j(L_j s_j(t)) - c_j(0)]``, where ``c_j`` is segment j's curve by arc length,
``L_j`` its length and ``s_j`` its timing law; the orientation is ``phi(t) = phi_0 + sum_j
(phi_j - phi_{j-1}) s_j(t)``.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from ..errors import ScaraValueError
from ..validate import real_array, real_scalar
from .curves import Circle, Line, SplinePiece, circle_through, spline_runs, spline_through
from .timing import Trapezoid

__all__ = ["PathPoint", "PathSegment", "Trajectory", "TrajectorySample", "PlanningError", "plan", "check_reach"]

POINT_KINDS = ("path", "via")


class PlanningError(ScaraValueError):
    """An invalid path table; the message names the row and the field."""


@dataclass(frozen=True)
class PathPoint:
    """One row of the point table (report Table 1).

    Parameters
    ----------
    time : float
        When the point is reached (path) or passed (via), s; ``|time| <= 1e5``
        (:data:`~scara.planning.planner.TIME_MAX`),
        at least 1 ms (:data:`~scara.planning.planner.DURATION_MIN`) after the previous point.
    position : (3,) tuple of float
        ``[x, y, z]`` in the base frame, m, each within 100 m of the base (:data:`~scara.planning.planner.COORD_MAX`).
    kind : {"path", "via"}
    advance : float
        For a via point, how early the next segment starts, in percent of its nominal duration,
        in ``[0, 100)``; 0 for a path point.
    phi : float
        End-effector angle about ``z0``, rad, ``|phi| <= 1000`` (kept as given, never wrapped).
    name : str
        Optional label for figures (e.g. a place on the report's trip).
    """

    time: float
    position: tuple
    kind: str = "path"
    advance: float = 0.0
    phi: float = 0.0
    name: str = ""


@dataclass(frozen=True)
class PathSegment:
    """One row of the segment table (report Tables 2 and 3).

    Parameters
    ----------
    curvature : float
        ``-1`` spline, ``0`` straight line, ``1/rho > 0`` circle of radius ``rho`` (m), with
        ``1/rho >= 1e-3`` 1/m (:data:`~scara.planning.planner.CURVATURE_MIN`; smaller curvatures are refused: use 0).
    plane : (3,) tuple of float or None
        For a circle: the plane vector (the plane through the chord whose normal is closest to it;
        the arc turns counter-clockwise about that normal). ``None``: the plane through the ends and
        the midpoint of the spline through all points (report Appendix B).
    accel, decel : float
        Fractions of the segment's duration spent accelerating and decelerating, in ``(0, 1]``,
        ``accel + decel <= 1``.
    """

    curvature: float
    plane: tuple = None
    accel: float = 0.25
    decel: float = 0.25

    @property
    def kind(self):
        """``"spline"``, ``"line"`` or ``"circle"``."""
        if self.curvature == -1:
            return "spline"
        if self.curvature == 0:
            return "line"
        return "circle"


@dataclass(frozen=True)
class TrajectorySample:
    """Samples of a trajectory at times ``t`` (shape ``S``).

    Attributes
    ----------
    t : ndarray, S
        Times, s.
    p, v, a : ndarray, S + (3,)
        Position (m), velocity (m/s), acceleration (m/s^2) in the base frame.
    phi, phid, phidd : ndarray, S
        Angle about ``z0`` (rad) and its first two derivatives.
    """

    t: np.ndarray
    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    phi: np.ndarray
    phid: np.ndarray
    phidd: np.ndarray

    @property
    def x(self):
        """Task coordinates ``[x, y, z, phi]``, ``S + (4,)``."""
        return np.concatenate([self.p, self.phi[..., None]], axis=-1)

    @property
    def xd(self):
        """Task velocity ``[vx, vy, vz, phid]``, ``S + (4,)``."""
        return np.concatenate([self.v, self.phid[..., None]], axis=-1)

    @property
    def xdd(self):
        """Task acceleration, ``S + (4,)``."""
        return np.concatenate([self.a, self.phidd[..., None]], axis=-1)


CURVATURE_MIN = 1e-3
"""Smallest circle curvature accepted, 1/m (radius at most 1 km); use 0 for a straight line.

Over a chord ``c`` an arc of radius ``rho`` departs from the line by its sagitta ``~ c^2 / (8 rho)``:
at ``rho = 1`` km and the robot's chords (< 2 m) that is under 0.5 mm, while a centre ``1/k`` metres
away loses positions to round-off (``~ 1e-16 / k`` m): a curvature of ``1e-12`` quantises the path
to 0.1 mm."""
TIME_MAX = 1e5
"""Largest ``|time|`` of a point, s (about 28 h)."""
DURATION_MIN = 1e-3
"""Shortest time between consecutive points, s (below any controller's sample period)."""
COORD_MAX = 100.0
"""Largest ``|x|``, ``|y|``, ``|z|`` of a point or a plane vector's entry, m."""
PHI_MAX = 1e3
"""Largest ``|phi|`` of a point, rad."""


def _number(value, where, **bounds):
    try:
        return real_scalar(value, where, **bounds)
    except ScaraValueError as exc:
        raise PlanningError(str(exc)) from None


def _vector(value, where):
    try:
        return real_array(value, where, shape=(3,), low=-COORD_MAX, high=COORD_MAX)
    except ScaraValueError as exc:
        raise PlanningError(str(exc)) from None


def check_reach(reach, name="reach"):
    """``reach`` as ``(r_min, r_max)`` floats, m: finite, ``0 <= r_min < r_max <= 200``; else PlanningError.

    Parameters
    ----------
    reach : (float, float)
        The annulus of horizontal distances from the base axis, m.
    name : str
        The argument's name in the error message.

    Returns
    -------
    (float, float)
        ``(r_min, r_max)``, m.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``reach`` is not a real array of its shape and range.
    PlanningError
        If ``reach`` is not two finite numbers with ``0 <= r_min < r_max <= 200`` m.
    """
    try:
        r = real_array(reach, name, shape=(2,), nonnegative=True, high=2 * COORD_MAX, unit="m")
    except ScaraValueError as exc:
        raise PlanningError(str(exc)) from None
    if not r[0] < r[1]:
        raise PlanningError(f"{name} must be (r_min, r_max) with r_min < r_max, got {reach!r}")
    return float(r[0]), float(r[1])


def _as_point(row, i):
    if isinstance(row, PathPoint):
        return row
    if isinstance(row, dict):
        try:
            return PathPoint(**row)
        except TypeError as exc:
            raise PlanningError(f"points[{i}]: {exc}") from None
    raise PlanningError(f"points[{i}] must be a PathPoint or a dict, got {type(row).__name__}")


def _as_segment(row, j):
    if isinstance(row, PathSegment):
        return row
    if isinstance(row, dict):
        try:
            return PathSegment(**row)
        except TypeError as exc:
            raise PlanningError(f"segments[{j}]: {exc}") from None
    if isinstance(row, (int, float, np.integer, np.floating)) and not isinstance(row, (bool, np.bool_)):
        return PathSegment(curvature=row)
    raise PlanningError(f"segments[{j}] must be a PathSegment, a dict or a curvature, got {type(row).__name__}")


def _validate(points, segments):
    """Checked copies of the two tables with numbers as floats and positions as arrays."""
    if not isinstance(points, (list, tuple)) or not isinstance(segments, (list, tuple)):
        raise PlanningError("points and segments must be lists")
    points = [_as_point(r, i) for i, r in enumerate(points)]
    segments = [_as_segment(r, j) for j, r in enumerate(segments)]
    if len(points) < 2:
        raise PlanningError(f"a path needs at least 2 points, got {len(points)}")
    if len(segments) != len(points) - 1:
        raise PlanningError(
            f"{len(points)} points need {len(points) - 1} segments (one between each pair), got {len(segments)}"
        )
    checked = []
    for i, pt in enumerate(points):
        time = _number(pt.time, f"points[{i}].time", low=-TIME_MAX, high=TIME_MAX, unit="s")
        pos = _vector(pt.position, f"points[{i}].position")
        if not isinstance(pt.kind, str) or pt.kind not in POINT_KINDS:
            raise PlanningError(f"points[{i}].kind must be 'path' or 'via', got {pt.kind!r}")
        adv = _number(pt.advance, f"points[{i}].advance")
        phi = _number(pt.phi, f"points[{i}].phi", low=-PHI_MAX, high=PHI_MAX, unit="rad")
        if not isinstance(pt.name, str):
            raise PlanningError(f"points[{i}].name must be a str, got {pt.name!r}")
        if pt.kind == "via":
            if i == 0 or i == len(points) - 1:
                raise PlanningError(f"points[{i}].kind: the first and the last point must be path points, got 'via'")
            if not 0 <= adv < 100:
                raise PlanningError(f"points[{i}].advance must be in [0, 100) percent, got {adv!r}")
        elif adv != 0:
            raise PlanningError(f"points[{i}].advance must be 0 for a path point, got {adv!r}")
        if i > 0 and not time > checked[-1]["time"]:
            raise PlanningError(
                f"points[{i}].time must be later than points[{i - 1}].time ({checked[-1]['time']!r}), got {time!r}"
            )
        if i > 0 and time - checked[-1]["time"] < DURATION_MIN:
            raise PlanningError(
                f"points[{i}].time must be at least {DURATION_MIN:g} s after points[{i - 1}].time "
                f"({checked[-1]['time']!r}), got {time!r}"
            )
        checked.append(dict(time=time, position=pos, kind=pt.kind, advance=adv, phi=phi, name=str(pt.name)))
    segs = []
    for j, sg in enumerate(segments):
        k = _number(sg.curvature, f"segments[{j}].curvature")
        if not (k == -1 or k >= 0):
            raise PlanningError(f"segments[{j}].curvature must be -1 (spline), 0 (line) or 1/radius > 0, got {k!r}")
        if 0 < k < CURVATURE_MIN:
            raise PlanningError(
                f"segments[{j}].curvature {k!r} 1/m is below {CURVATURE_MIN:g} 1/m (a radius above "
                f"{1 / CURVATURE_MIN:g} m): use 0 for a straight line"
            )
        accel = _number(sg.accel, f"segments[{j}].accel")
        decel = _number(sg.decel, f"segments[{j}].decel")
        for name, f in (("accel", accel), ("decel", decel)):
            if not 0 < f <= 1:
                raise PlanningError(f"segments[{j}].{name} fraction must be in (0, 1], got {f!r}")
        if accel + decel > 1 + 1e-12:
            raise PlanningError(f"segments[{j}]: accel + decel fractions must not exceed 1, got {accel!r} + {decel!r}")
        plane = None
        if sg.plane is not None:
            if k <= 0:
                raise PlanningError(
                    f"segments[{j}].plane is only for circular segments (curvature 1/radius > 0), got curvature {k!r}"
                )
            plane = _vector(sg.plane, f"segments[{j}].plane")
            if np.linalg.norm(plane) == 0:
                raise PlanningError(f"segments[{j}].plane must be a non-zero vector, got {sg.plane!r}")
        p0, p1 = checked[j]["position"], checked[j + 1]["position"]
        chord = float(np.linalg.norm(p1 - p0))
        if k != 0 and chord == 0:
            raise PlanningError(
                f"segments[{j}]: a {sg.kind} needs distinct end points, but points[{j}] and points[{j + 1}] coincide"
            )
        if k > 0 and 1 / k < chord / 2 * (1 - 1e-12):
            raise PlanningError(
                f"segments[{j}].curvature: radius {1 / k!r} m is shorter than half the chord ({chord / 2!r} m) "
                f"between points[{j}] and points[{j + 1}]"
            )
        segs.append(dict(curvature=k, kind=sg.kind, plane=plane, accel=accel, decel=decel))
    return checked, segs


def _build_curves(points, segs):
    positions = np.array([p["position"] for p in points])
    curves = [None] * len(segs)
    for first, last in spline_runs([s["kind"] for s in segs]):
        spline, knots = spline_through(positions[first : last + 2])
        for j in range(first, last + 1):
            curves[j] = SplinePiece(spline, knots[j - first], knots[j - first + 1])
    global_spline = None
    for j, s in enumerate(segs):
        p0, p1 = positions[j], positions[j + 1]
        if s["kind"] == "line":
            curves[j] = Line(p0, p1)
        elif s["kind"] == "circle":
            hint = None
            if s["plane"] is None:
                if global_spline is None:
                    times = np.array([p["time"] for p in points])
                    global_spline, _ = spline_through(positions, parameter=times)
                hint = global_spline(0.5 * (points[j]["time"] + points[j + 1]["time"]))
            try:
                normal = circle_through(p0, p1, 1 / s["curvature"], s["plane"], hint)
            except ValueError as exc:
                raise PlanningError(f"segments[{j}].plane: {exc}") from None
            curves[j] = Circle(p0, p1, 1 / s["curvature"], normal)
    return curves


def _build_laws(points, segs):
    laws = []
    for j, s in enumerate(segs):
        t0, t1 = points[j]["time"], points[j + 1]["time"]
        early = points[j]["advance"] / 100 * (t1 - t0)
        start = t0 - early
        if j > 0 and start < laws[-1].start:
            raise PlanningError(
                f"points[{j}].advance: {points[j]['advance']!r} % makes segments[{j}] start at {start!r} s, "
                f"before segments[{j - 1}] starts ({laws[-1].start!r} s)"
            )
        laws.append(Trapezoid(start=start, duration=t1 - start, accel=s["accel"], decel=s["decel"]))
    return laws


class Trajectory:
    """A planned end-effector trajectory; build it with :func:`plan`.

    Parameters
    ----------
    points, segments : list of dict
        The validated tables.
    curves : list
        Segment geometries, one per segment.
    laws : list of Trapezoid
        Segment timing laws, with via advances applied.

    Attributes
    ----------
    points, segments : list of dict
        The validated tables.
    curves : list
        Segment geometries (:class:`~scara.planning.curves.Line`, ``Circle``, ``SplinePiece``).
    laws : list of Trapezoid
        Segment timing laws (progress 0 -> 1), with via advances applied.
    duration : float
        Time of the last point, s (the trajectory starts at the first point's time).
    """

    def __init__(self, points, segments, curves, laws):
        self.points = points
        self.segments = segments
        self.curves = curves
        self.laws = laws
        self.start = points[0]["time"]
        self.duration = points[-1]["time"]
        self._phi = np.array([p["phi"] for p in points])
        self.via = {i: self._closest_approach(i) for i, p in enumerate(points) if p["kind"] == "via"}

    @property
    def lengths(self):
        """Arc length of each segment, m, ``(n_segments,)``."""
        return np.array([c.length for c in self.curves])

    @property
    def times(self):
        """Times of the points, s."""
        return np.array([p["time"] for p in self.points])

    @property
    def positions(self):
        """Positions of the points, m, ``(n_points, 3)``."""
        return np.array([p["position"] for p in self.points])

    def sample(self, t):
        """Position, velocity, acceleration and orientation at times ``t`` (scalar or array, s).

        Before the first point's time and after the last one the end-effector rests at its ends
        (any finite time is accepted).

        Parameters
        ----------
        t : float or array_like
            Times, s (any shape, finite).

        Returns
        -------
        TrajectorySample

        Raises
        ------
        scara.errors.ScaraValueError
            If ``t`` is not a real array of its shape and range.
        """
        t = real_array(t, "t", unit="s")
        p = np.broadcast_to(self.points[0]["position"], t.shape + (3,)).copy()
        v = np.zeros(t.shape + (3,))
        a = np.zeros(t.shape + (3,))
        phi = np.full(t.shape, self._phi[0])
        phid = np.zeros(t.shape)
        phidd = np.zeros(t.shape)
        for j, (curve, law) in enumerate(zip(self.curves, self.laws)):
            s, sd, sdd = law.evaluate(t)
            dphi = self._phi[j + 1] - self._phi[j]
            phi += dphi * s
            phid += dphi * sd
            phidd += dphi * sdd
            done = s >= 1.0
            p[done] += curve.p1 - curve.p0
            moving = (s > 0.0) & ~done
            if not np.any(moving):
                continue
            L = curve.length
            pt, tangent, curv = curve.evaluate(L * s[moving])
            p[moving] += pt - curve.p0
            sdm, sddm = sd[moving][..., None], sdd[moving][..., None]
            v[moving] += tangent * (L * sdm)
            a[moving] += curv * (L * sdm) ** 2 + tangent * (L * sddm)
        return TrajectorySample(t=t, p=p, v=v, a=a, phi=phi, phid=phid, phidd=phidd)

    def segment_at(self, t):
        """Index of the segment whose nominal interval holds time ``t`` (float), for error messages.

        Parameters
        ----------
        t : float
            Time, s.

        Returns
        -------
        int
            The segment index.
        """
        return int(np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.segments) - 1))

    def _closest_approach(self, i):
        """Closest approach to via point ``i``: ``{"distance": m, "time": s}``."""
        target = self.points[i]["position"]
        lo, hi = self.laws[i].start, self.laws[i - 1].end  # the two segments overlap here
        if hi <= lo:  # no overlap (zero advance): the point is reached at its time
            d = float(np.linalg.norm(self.sample(self.points[i]["time"]).p - target))
            return {"distance": d, "time": self.points[i]["time"]}
        grid = np.linspace(lo, hi, 401)
        dist = np.linalg.norm(self.sample(grid).p - target, axis=-1)
        k = int(np.argmin(dist))
        a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        res = minimize_scalar(lambda x: float(np.linalg.norm(self.sample(x).p - target)), bounds=(a, b),
                              method="bounded", options={"xatol": 1e-10})
        if res.fun < dist[k]:
            return {"distance": float(res.fun), "time": float(res.x)}
        return {"distance": float(dist[k]), "time": float(grid[k])}

    def _windows(self):
        """Time windows between consecutive starts and ends of the segments' timing laws, with the
        indices of the segments moving in each."""
        edges = sorted({law.start for law in self.laws} | {law.end for law in self.laws})
        out = []
        for a, b in zip(edges[:-1], edges[1:]):
            mid = 0.5 * (a + b)
            moving = [j for j, law in enumerate(self.laws) if law.start < mid < law.end]
            if moving:
                out.append((a, b, moving))
        return out

    def _radius(self, t):
        return np.linalg.norm(self.sample(t).p[..., :2], axis=-1)

    def _extremes(self, windows, n=64, rounds=5):
        """Smallest and largest horizontal distance over each window ``(a, b)``: ``n`` samples per
        window, then ``rounds`` of ``n`` samples around the extreme one (the bracket shrinks by
        ``n / 2`` each round), all windows in one vectorised call per round.

        Returns a list of ``((r_min, t_min), (r_max, t_max))``.
        """
        a = np.array([w[0] for w in windows])
        b = np.array([w[1] for w in windows])
        lo, hi = np.repeat(a, 2), np.repeat(b, 2)  # rows 2i: minimum of window i, 2i + 1: maximum
        sign = np.tile([1.0, -1.0], len(windows))
        best_r, best_t = np.full(len(lo), np.inf), np.zeros(len(lo))
        for _ in range(rounds + 1):
            grid = lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, n + 1)
            r = sign[:, None] * self._radius(grid)
            k = np.argmin(r, axis=1)
            rows = np.arange(len(lo))
            better = r[rows, k] < best_r
            best_r = np.where(better, r[rows, k], best_r)
            best_t = np.where(better, grid[rows, k], best_t)
            step = (hi - lo) / n
            lo, hi = np.maximum(grid[rows, k] - step, lo), np.minimum(grid[rows, k] + step, hi)
        best_r = sign * best_r
        return [((float(best_r[2 * i]), float(best_t[2 * i])), (float(best_r[2 * i + 1]), float(best_t[2 * i + 1])))
                for i in range(len(windows))]

    def _pieces(self):
        """Horizontal-distance extremes piece by piece, in time order: a list of
        ``(segment, (r_min, t_min), (r_max, t_max))``, one per point and per time window."""
        pieces = []
        for i, p in enumerate(self.points):  # every point is a position held at rest or passed
            r = float(np.linalg.norm(p["position"][:2]))
            pieces.append((max(i - 1, 0), (r, p["time"]), (r, p["time"])))
        sampled = []
        for a, b, moving in self._windows():
            if len(moving) == 1 and self.curves[moving[0]].kind == "line":
                law, line = self.laws[moving[0]], self.curves[moving[0]]
                s_a, s_b = (float(law.evaluate(x)[0]) for x in (a, b))
                pa, pb = (line.p0 + line.length * s * line.direction for s in (s_a, s_b))
                d = (pb - pa)[:2]
                u = 0.0 if d @ d == 0 else float(np.clip(-(pa[:2] @ d) / (d @ d), 0.0, 1.0))
                r_near = float(np.linalg.norm(pa[:2] + u * d))
                ra, rb = float(np.linalg.norm(pa[:2])), float(np.linalg.norm(pb[:2]))
                # the time of the nearest point is interpolated (for messages only)
                pieces.append((moving[0], (r_near, a + u * (b - a)), max((ra, a), (rb, b))))
            else:
                sampled.append((a, b, moving[0]))
        if sampled:
            for (_, _, j), (w_lo, w_hi) in zip(sampled, self._extremes([w[:2] for w in sampled])):
                pieces.append((j, w_lo, w_hi))
        return sorted(pieces, key=lambda piece: min(piece[1][1], piece[2][1]))

    def radius_range(self):
        """Smallest and largest horizontal distance from the base axis along the whole trajectory.

        The cost is bounded per segment, independent of the duration: the trajectory splits into
        windows between the starts and ends of the segments' timing laws (at most ``2 n - 1``).
        Where a single straight segment moves, the extremes follow in closed form (the closest
        point of the chord's horizontal projection to the axis, and the farther end); elsewhere
        (circles, spline pieces, and via blends where two segments superpose) 64 samples per window
        and five rounds of 64 samples around the extreme one locate them to ``1e-8`` of the
        window's length.

        Returns
        -------
        ((r_min, t_min), (r_max, t_max)) : floats, m and s
        """
        pieces = self._pieces()
        return min(p[1] for p in pieces), max(p[2] for p in pieces)

    def check_workspace(self, reach):
        """Raise :class:`PlanningError` naming the segment if the end-effector leaves the annulus ``reach``.

        Parameters
        ----------
        reach : (float, float)
            Reachable horizontal distances from the base axis ``(r_min, r_max)``, m (finite,
            ``0 <= r_min < r_max``).

        Raises
        ------
        PlanningError
            Naming the segment, if the end-effector leaves the annulus.

        Notes
        -----
        The extremes come from :meth:`radius_range`'s pieces (a cost bounded per segment, not per
        time step); the first piece in time that leaves the annulus is reported.
        """
        reach = check_reach(reach)
        for j, (r_lo, t_lo), (r_hi, t_hi) in self._pieces():
            for r, t in ((r_hi, t_hi), (r_lo, t_lo)):
                if r > reach[1] * (1 + 1e-12) or r < reach[0] * (1 - 1e-12):
                    raise PlanningError(
                        f"segments[{j}] (points[{j}] -> points[{j + 1}]) leaves the workspace: at t = {t:.4f} s "
                        f"the end-effector is {r:.4f} m from the base axis, outside [{reach[0]:.4g}, {reach[1]:.4g}] m"
                    )


def plan(points, segments, reach=None):
    """Plan a trajectory from a point table and a segment table.

    Parameters
    ----------
    points : list of PathPoint or dict
        At least two; times strictly increasing; the first and last are path points.
    segments : list of PathSegment, dict or float
        ``len(points) - 1`` segments (a bare number is a curvature with default timing fractions).
    reach : (float, float), optional
        Workspace annulus ``(r_min, r_max)`` in m (finite, ``0 <= r_min < r_max``) the whole path
        must stay in (e.g. ``Scara().reach``; see :meth:`Trajectory.check_workspace`); ``None``
        skips the check.

    Returns
    -------
    Trajectory

    Raises
    ------
    PlanningError
        For an invalid table, naming the row and the field.

    Examples
    --------
    >>> points = [PathPoint(0.0, (0.5, 0.0, 0.3)),
    ...           PathPoint(2.0, (0.7, 0.2, 0.3), phi=1.0)]
    >>> traj = plan(points, [0])
    >>> s = traj.sample(2.0)
    >>> s.p.round(12).tolist(), float(s.phi)
    ([0.7, 0.2, 0.3], 1.0)
    """
    if reach is not None:
        reach = check_reach(reach)
    pts, segs = _validate(points, segments)
    curves = _build_curves(pts, segs)
    laws = _build_laws(pts, segs)
    traj = Trajectory(pts, segs, curves, laws)
    if reach is not None:
        traj.check_workspace(reach)
    return traj
