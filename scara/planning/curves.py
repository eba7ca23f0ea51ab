"""Segment geometries parameterised by arc length: straight lines, circular arcs, spline pieces.

Every curve has a length ``L`` (m) and ``evaluate()`` returning, for arc lengths ``sigma`` in
``[0, L]``, the point, the unit tangent ``dp/dsigma`` and the curvature vector ``d2p/dsigma2``.
"""

import numpy as np
from scipy.interpolate import CubicSpline

from ..errors import ScaraValueError

__all__ = ["Line", "Circle", "SplinePiece", "circle_through", "spline_runs", "spline_through"]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)


class Line:
    """Straight segment from ``p0`` to ``p1`` (3-vectors, m); a zero-length line is a dwell.

    Parameters
    ----------
    p0, p1 : (3,) array_like
        Start and end points, m.
    """

    kind = "line"

    def __init__(self, p0, p1):
        self.p0 = np.asarray(p0, dtype=float)
        self.p1 = np.asarray(p1, dtype=float)
        chord = self.p1 - self.p0
        self.length = float(np.linalg.norm(chord))
        self.direction = chord / self.length if self.length > 0 else np.zeros(3)

    def evaluate(self, sigma):
        """Point, unit tangent and curvature vector ``d^2 p / d sigma^2`` at arc lengths ``sigma``, each ``(..., 3)``.

        Parameters
        ----------
        sigma : array_like
            Arc lengths from the start of the curve, m (any shape).

        Returns
        -------
        p, tangent, curvature : ndarray
            Each ``(..., 3)``: point (m), unit tangent and ``d^2 p / d sigma^2`` (zero).
        """
        sigma = np.asarray(sigma, dtype=float)[..., None]
        p = self.p0 + sigma * self.direction
        return p, np.broadcast_to(self.direction, p.shape), np.zeros_like(p)


class Circle:
    """Circular arc of radius ``radius`` from ``p0`` to ``p1``, turning counter-clockwise about ``normal``.

    The arc is the shorter of the two (at most half a circle): its centre lies at
    ``m + h (normal x c)`` with ``m`` the chord's midpoint, ``c`` the chord's direction and
    ``h = sqrt(radius^2 - (chord/2)^2)``.

    Parameters
    ----------
    p0, p1 : (3,) array_like
        End points, m.
    radius : float
        Radius, m; at least half the chord.
    normal : (3,) array_like
        Unit normal of the arc's plane, perpendicular to the chord.
    """

    kind = "circle"

    def __init__(self, p0, p1, radius, normal):
        self.p0 = np.asarray(p0, dtype=float)
        self.p1 = np.asarray(p1, dtype=float)
        self.radius = float(radius)
        self.normal = np.asarray(normal, dtype=float)
        chord = self.p1 - self.p0
        c = np.linalg.norm(chord)
        u = chord / c
        h = np.sqrt(max(self.radius**2 - (c / 2) ** 2, 0.0))
        self.centre = 0.5 * (self.p0 + self.p1) + h * np.cross(self.normal, u)
        self.e1 = (self.p0 - self.centre) / self.radius
        self.e2 = np.cross(self.normal, self.e1)
        r1 = self.p1 - self.centre
        self.angle = float(np.arctan2(r1 @ self.e2, r1 @ self.e1))
        self.length = self.radius * self.angle

    def evaluate(self, sigma):
        """Point, unit tangent and curvature vector ``d^2 p / d sigma^2`` at arc lengths ``sigma``, each ``(..., 3)``.

        Parameters
        ----------
        sigma : array_like
            Arc lengths from the start of the curve, m (any shape).

        Returns
        -------
        p, tangent, curvature : ndarray
            Each ``(..., 3)``: point (m), unit tangent and ``d^2 p / d sigma^2`` (1/m).
        """
        theta = np.asarray(sigma, dtype=float)[..., None] / self.radius
        c, s = np.cos(theta), np.sin(theta)
        radial = c * self.e1 + s * self.e2
        p = self.centre + self.radius * radial
        return p, -s * self.e1 + c * self.e2, -radial / self.radius


def circle_through(p0, p1, radius, plane=None, hint=None):
    """The normal of the plane of a circular segment, by the book's rule.

    Parameters
    ----------
    p0, p1 : (3,) arrays
        End points, m.
    radius : float
        Radius, m.
    plane : (3,) array or None
        The segment's plane vector: the arc lies in the plane through the chord whose normal is
        closest to it (the vector's component perpendicular to the chord), turning
        counter-clockwise about it.
    hint : (3,) array or None
        Without a plane vector, a third point of the plane (Appendix B: the midpoint of the
        spline through all the points); the arc bulges towards it.

    Returns
    -------
    normal : (3,) ndarray
        Unit normal, perpendicular to the chord.

    Raises
    ------
    ValueError
        Plain (the planner adds the row) when the data define no plane: the plane vector is parallel
        to the chord, or the hint lies on it.
    """
    u = (p1 - p0) / np.linalg.norm(p1 - p0)
    if plane is not None:
        n = plane - (plane @ u) * u
        if np.linalg.norm(n) < 1e-9 * np.linalg.norm(plane):
            raise ValueError(f"plane vector {tuple(float(x) for x in plane)} is parallel to the chord")
    else:
        n = np.cross(hint - p0, u)
        if np.linalg.norm(n) < 1e-9 * np.linalg.norm(hint - p0) or np.linalg.norm(hint - p0) == 0:
            raise ValueError("the spline midpoint lies on the chord, so it defines no plane: give a plane vector")
    return n / np.linalg.norm(n)


class SplinePiece:
    """The piece of a cubic spline between two consecutive knots, reparameterised by arc length.

    Parameters
    ----------
    spline : scipy.interpolate.CubicSpline
        A spline ``P(u)`` of 3-vectors.
    u0, u1 : float
        Knots bounding the piece.
    n_table : int
        Samples of the arc-length table that starts Newton's method in :meth:`parameter`.
    """

    kind = "spline"

    def __init__(self, spline, u0, u1, n_table=64):
        self.spline = spline
        self.d1 = spline.derivative(1)
        self.d2 = spline.derivative(2)
        self.u0, self.u1 = float(u0), float(u1)
        self.p0 = spline(self.u0)
        self.p1 = spline(self.u1)
        self._u = np.linspace(self.u0, self.u1, n_table + 1)
        steps = np.array([self._arc(a, b) for a, b in zip(self._u[:-1], self._u[1:])])
        self._s = np.concatenate([[0.0], np.cumsum(steps)])
        self.length = float(self._s[-1])

    def _speed(self, u):
        return np.linalg.norm(self.d1(u), axis=-1)

    def _arc(self, a, b):
        """Arc length from ``a`` to ``b`` (arrays), 10-point Gauss--Legendre."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        half, mid = 0.5 * (b - a), 0.5 * (b + a)
        nodes = mid[..., None] + half[..., None] * _GL_X
        return half * (self._speed(nodes) * _GL_W).sum(axis=-1)

    def parameter(self, sigma):
        """Spline parameter ``u`` at arc lengths ``sigma`` (Newton's method on the arc-length integral).

        Parameters
        ----------
        sigma : array_like
            Arc lengths from the start of the curve, m (any shape).

        Returns
        -------
        ndarray
            The spline parameter ``u``, the shape of ``sigma``.
        """
        sigma = np.clip(np.asarray(sigma, dtype=float), 0.0, self.length)
        k = np.clip(np.searchsorted(self._s, sigma, side="right") - 1, 0, len(self._s) - 2)
        ua, sa = self._u[k], self._s[k]
        frac = (sigma - sa) / (self._s[k + 1] - sa)
        u = ua + frac * (self._u[k + 1] - ua)
        for _ in range(8):
            step = (sa + self._arc(ua, u) - sigma) / self._speed(u)
            u = u - step
            if np.all(np.abs(step) <= 1e-15 * (abs(self.u1) + 1.0)):
                break
        u = np.where(sigma >= self.length, self.u1, np.where(sigma <= 0, self.u0, u))
        return u

    def evaluate(self, sigma):
        """Point, unit tangent and curvature vector ``d^2 p / d sigma^2`` at arc lengths ``sigma``, each ``(..., 3)``.

        Parameters
        ----------
        sigma : array_like
            Arc lengths from the start of the curve, m (any shape).

        Returns
        -------
        p, tangent, curvature : ndarray
            Each ``(..., 3)``: point (m), unit tangent and ``d^2 p / d sigma^2`` (1/m).
        """
        u = self.parameter(sigma)
        d1, d2 = self.d1(u), self.d2(u)
        speed = np.linalg.norm(d1, axis=-1)[..., None]
        tangent = d1 / speed
        # d2p/dsigma2 = (P'' - (t . P'') t) / |P'|^2
        curv = (d2 - (tangent * d2).sum(axis=-1, keepdims=True) * tangent) / speed**2
        return self.spline(u), tangent, curv


def spline_runs(kinds):
    """Group consecutive spline segments: list of ``(first, last)`` segment indices (inclusive).

    Parameters
    ----------
    kinds : sequence of str
        The segments' kinds in order (``"spline"`` for a spline segment).

    Returns
    -------
    list of (int, int)
        ``(first, last)`` segment indices of each run, inclusive.
    """
    runs, start = [], None
    for j, kind in enumerate(list(kinds) + [None]):
        if kind == "spline" and start is None:
            start = j
        elif kind != "spline" and start is not None:
            runs.append((start, j - 1))
            start = None
    return runs


def spline_through(points, parameter=None):
    """Natural cubic spline through ``points`` (n, 3), parameterised by cumulative chord length.

    Returns ``(spline, knots)``.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Points to pass through, m.
    parameter : array_like, shape (n,), optional
        The spline parameter at each point (default: cumulative chord length, m).

    Returns
    -------
    spline, u : scipy.interpolate.CubicSpline, ndarray
        The spline and its knots' parameters (n,).

    Raises
    ------
    scara.errors.ScaraValueError
        If two consecutive points coincide.
    """
    points = np.asarray(points, dtype=float)
    if parameter is None:
        chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
        if np.any(chords == 0):
            raise ScaraValueError("two consecutive points of a spline coincide")
        parameter = np.concatenate([[0.0], np.cumsum(chords)])
    return CubicSpline(parameter, points, bc_type="natural", axis=0), parameter
