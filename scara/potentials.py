"""Artificial potentials in the plane of the arm: Gaussian goals and obstacles, their gradients, a kinematic planner.

The SCARA's arm (joints 1 and 2) sets the end-effector's horizontal position ``p = (x, y)``; the
potentials live in that plane. A field is a sum of Gaussians

``U(p) = sum_i a_i exp(-|p - c_i|^2 / (2 s_i^2))``,   ``grad U(p) = -sum_i a_i exp(...) (p - c_i) / s_i^2``

with centre ``c_i`` (m), spread ``s_i`` (m) and signed height ``a_i`` (J): the goal is a well
(``a = -height``, :class:`~scara.potentials.Goal`), each obstacle a hill (``a = +height``,
:class:`~scara.potentials.Obstacle`). The
force on the end-effector is ``f = -grad U(p)`` (N), horizontal: the field exerts no vertical force
and no moment, so it leaves the height ``z`` and the yaw ``phi`` alone (in the dynamic model they
keep their initial values unless something else moves them; the kinematic planner below commands
zero rate for both).

Far from its centre a Gaussian well pulls with a force that fades as ``exp(-r^2 / 2 s^2)``: the
goal's spread must be of the size of the workspace for the pull to reach across it.

The flat layout of a field, :meth:`Field.as_array`, is ``[n, c_x, c_y, s, a, ...]`` (``1 + 4 n``
numbers, the goal first); the compiled :func:`field_potential` and :func:`field_gradient` read it,
inside the simulation engine's environment (:mod:`scara.sim.fields`) and in the kinematic kernel
(:func:`run_kinematic`).

The kinematic planner moves the joints without dynamics, like closed-loop inverse kinematics with
the field in place of a reference, task ``[x, y, z, phi]`` (analytic Jacobian ``J``, square):

* ``order=1``, a gradient flow: ``qd = J^# v`` with ``v = [-k grad U(p), 0, 0]``;
* ``order=2``, a unit point mass in the field: ``qdd = J^# (a - Jd qd)`` with
  :math:`a = [(-\\nabla U(p) - D \\dot p) / m, 0, 0]`,

where ``J^#`` is the plain inverse ``J^-1`` or damped least squares
``J^T (J J^T + lambda^2 I)^-1``. With ``switch = w0 > 0`` the damping turns on only near a
singularity: ``lambda^2 = lambda_0^2 (1 - (w / w0)^2)`` when the arm's manipulability
``w = |det J_xy| = a1 a2 |sin theta2|`` falls below ``w0``, else 0 (the plain inverse).
Euler steps as in CLIK (``order=1``) and semi-implicit Euler (``order=2``: velocity first, then
position), step ``dt``.
"""

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from . import _numba_cache  # first: chooses where numba caches
from . import compiled as _c
from . import loop as _loop
from .errors import ScaraValueError, UnreachableError
from .smallmat import solve4, solve_spd4
from .validate import real_array, real_scalar

__all__ = [
    "Goal", "Obstacle", "Field", "GOAL_TOLERANCE", "field_potential", "field_gradient", "check_reachable",
    "stationary_point", "KinematicResult", "run_kinematic", "KINEMATIC_METHODS", "KINEMATIC_GAIN",
    "DLS_DAMPING",
]

GOAL_TOLERANCE = 0.01
"""Distance from the goal within which it counts as reached, m."""

KINEMATIC_GAIN = 0.01
"""Default gain ``k`` of the kinematic gradient flow, (m/s)/N."""

DLS_DAMPING = 0.05
"""Default damping ``lambda_0`` of damped least squares in the kinematic planner, m."""

KINEMATIC_METHODS = ("inverse", "dls")

_jit = njit(cache=_numba_cache.ENABLED, error_model="numpy")
_jit_inline = njit(cache=_numba_cache.ENABLED, error_model="numpy", inline="always")
"""For the loop's pieces: inlined into the kernel when it compiles (a call with a dozen array arguments costs
about as much as the piece's arithmetic, measured with ``benchmarks/bench_clik.py``)."""


def _number(name, value, positive=True):
    return real_scalar(value, name, positive=positive)


def _point(name, value):
    return tuple(real_array(value, name, shape=(2,)).tolist())


@dataclass(frozen=True)
class _Gaussian:
    position: tuple = (0.0, 0.0)
    spread: float = 0.1
    height: float = 1.0
    sign = 1.0

    def __post_init__(self):
        kind = type(self).__name__
        object.__setattr__(self, "position", _point(f"{kind}.position", self.position))
        object.__setattr__(self, "spread", _number(f"{kind}.spread", self.spread))
        object.__setattr__(self, "height", _number(f"{kind}.height", self.height))

    @property
    def amplitude(self):
        """Signed height ``a`` of ``a exp(-r^2 / 2 s^2)``, J (negative for the goal's well)."""
        return self.sign * self.height

    @property
    def peak_force(self):
        """Largest pull or push of this Gaussian alone, ``height / (spread sqrt(e))`` N, at ``r = spread``."""
        return self.height / (self.spread * math.sqrt(math.e))


@dataclass(frozen=True)
class Goal(_Gaussian):
    """The attractive potential: a Gaussian well ``-height exp(-|p - position|^2 / (2 spread^2))``.

    Parameters
    ----------
    position : (x, y)
        Centre, m.
    spread : float
        Standard deviation ``s``, m (> 0). Near the goal the field is a spring of stiffness
        ``height / spread^2`` N/m; its pull is largest (``peak_force``) at ``spread`` from it.
    height : float
        Depth of the well, J (> 0).
    """

    position: tuple = (0.0, 0.0)
    spread: float = 0.6
    height: float = 40.0
    sign = -1.0


@dataclass(frozen=True)
class Obstacle(_Gaussian):
    """A repulsive potential: a Gaussian hill ``height exp(-|p - position|^2 / (2 spread^2))``.

    Parameters
    ----------
    position : (x, y)
        Centre, m.
    spread : float
        Standard deviation ``s``, m (> 0).
    height : float
        Height of the hill, J (> 0).
    """

    position: tuple = (0.0, 0.0)
    spread: float = 0.1
    height: float = 4.0
    sign = 1.0


def _arrays(field_array):
    F = np.asarray(field_array, dtype=float)
    n = int(F[0])
    g = F[1 : 1 + 4 * n].reshape(n, 4)
    return g[:, 0:2], g[:, 2], g[:, 3]


@dataclass(frozen=True)
class Field:
    """A goal and obstacles: the potential ``U`` (J), its gradient (N) and Hessian (N/m) in the plane.

    Parameters
    ----------
    goal : Goal
    obstacles : sequence of Obstacle
        May be empty.

    Raises
    ------
    ScaraValueError
        When an obstacle sits on the goal: with the obstacles, the field's minimum nearest the goal
        (Newton's method started at the goal, :func:`stationary_point`) must be a minimum and lie
        within ``GOAL_TOLERANCE / 2`` of the goal, so that a robot settling there has reached it.

    Examples
    --------
    >>> f = Field(Goal((0.5, 0.5)), [Obstacle((0.0, 0.7))])
    >>> round(float(f.potential([0.5, 0.5])), 4)
    -40.0
    >>> f.gradient([0.5, 0.5]).round(4).tolist()  # the obstacle's push, N
    [-0.0001, 0.0]
    """

    goal: Goal
    obstacles: tuple = ()
    _array: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if not isinstance(self.goal, Goal):
            raise ScaraValueError(f"goal must be a scara.potentials.Goal, got {self.goal!r}")
        try:
            obstacles = tuple(self.obstacles)
        except TypeError:
            raise ScaraValueError(f"obstacles must be a sequence of Obstacle, got {self.obstacles!r}") from None
        for i, o in enumerate(obstacles):
            if not isinstance(o, Obstacle):
                raise ScaraValueError(f"obstacles[{i}] must be a scara.potentials.Obstacle, got {o!r}")
        object.__setattr__(self, "obstacles", obstacles)
        rows = [(*g.position, g.spread, g.amplitude) for g in (self.goal, *obstacles)]
        a = np.concatenate([[float(len(rows))], np.ravel(rows)])
        a.setflags(write=False)
        object.__setattr__(self, "_array", a)
        self._check_goal()

    def _check_goal(self):
        if not self.obstacles:
            return
        goal = np.array(self.goal.position)
        p, ok = stationary_point(self, goal)
        shift = float(np.linalg.norm(p - goal))
        if ok and shift <= GOAL_TOLERANCE / 2:
            return
        c = np.array([o.position for o in self.obstacles])
        s = np.array([o.spread for o in self.obstacles])
        h = np.array([o.height for o in self.obstacles])
        d = np.linalg.norm(c - goal, axis=1)
        i = int(np.argmax(h / s**2 * np.exp(-(d**2) / (2 * s**2))))  # the largest curvature at the goal
        why = "the goal is no longer a minimum of the field" if not ok else (
            f"the field's minimum moves {shift:.3g} m from the goal (more than GOAL_TOLERANCE / 2 = "
            f"{GOAL_TOLERANCE / 2:g} m)"
        )
        raise ScaraValueError(
            f"obstacles[{i}] = {self.obstacles[i]!r} sits on the goal {self.goal.position}: at {d[i]:.3g} m from it, "
            f"{why}; move it away or make it narrower"
        )

    def as_array(self):
        """Flat layout ``[n, c_x, c_y, s, a, ...]`` (1 + 4 n,), the goal first, read-only.

        Returns
        -------
        (1 + 4 n,) ndarray
            The flat layout, read-only.
        """
        return self._array

    @property
    def gaussians(self):
        """The goal then the obstacles."""
        return (self.goal, *self.obstacles)

    def _terms(self, p):
        """Offsets ``p - c`` (..., n, 2), Gaussians ``a exp(-|p - c|^2 / (2 s^2))`` (..., n) and ``s^2`` (n,)."""
        p = np.asarray(p, dtype=float)
        c, s, a = _arrays(self._array)
        d = p[..., None, :] - c
        return d, a * np.exp(-np.sum(d * d, axis=-1) / (2 * s**2)), s**2

    def potential(self, p):
        """``U(p)``, J, shape ``(...)`` for points ``p`` of shape ``(..., 2)`` (m).

        Parameters
        ----------
        p : (..., 2) array_like
            Points ``(x, y)`` in the plane of the arm, base frame, m.

        Returns
        -------
        ndarray
            ``(...)``, J.
        """
        _, g, _ = self._terms(p)
        return np.sum(g, axis=-1)

    def gradient(self, p):
        """``grad U(p)``, N, shape ``(..., 2)``; the force on the end-effector is its negative.

        Parameters
        ----------
        p : (..., 2) array_like
            Points ``(x, y)`` in the plane of the arm, base frame, m.

        Returns
        -------
        ndarray
            ``(..., 2)``, N.
        """
        d, g, s2 = self._terms(p)
        return -np.sum((g / s2)[..., None] * d, axis=-2)

    def hessian(self, p):
        """Hessian of ``U``, N/m, shape ``(..., 2, 2)``.

        Parameters
        ----------
        p : (..., 2) array_like
            Points ``(x, y)`` in the plane of the arm, base frame, m.

        Returns
        -------
        ndarray
            ``(..., 2, 2)``, N/m.
        """
        d, g, s2 = self._terms(p)
        outer = d[..., :, None] * d[..., None, :] / s2[..., None, None]
        return np.sum((g / s2)[..., None, None] * (outer - np.eye(2)), axis=-3)

    def force(self, p, pd=None, damping=0.0):
        """Force on the end-effector ``f = -grad U(p) - damping pd``, N, shape ``(..., 2)``.

        Parameters
        ----------
        p, pd : (..., 2) arrays
            Position (m) and velocity (m/s) in the plane.
        damping : float
            ``D``, N s/m (>= 0).

        Returns
        -------
        ndarray
            ``(..., 2)``, N.
        """
        f = -self.gradient(p)
        return f if pd is None else f - float(damping) * np.asarray(pd, dtype=float)


@_jit
def field_potential(x, y, F):
    """``U(x, y)`` (J) of the flat field ``F`` (:meth:`Field.as_array`); compiled, allocation-free.

    Parameters
    ----------
    x, y : float
        Point of the plane, m.
    F : (1 + 4 n,) ndarray
        The flat field, :meth:`Field.as_array`.

    Returns
    -------
    float
        ``U(x, y)``, J.
    """
    u = 0.0
    for i in range(int(F[0])):
        b = 1 + 4 * i
        dx = x - F[b]
        dy = y - F[b + 1]
        s2 = F[b + 2] * F[b + 2]
        u += F[b + 3] * math.exp(-(dx * dx + dy * dy) / (2.0 * s2))
    return u


@_jit
def field_gradient(x, y, F):
    """``grad U(x, y)`` (N) of the flat field ``F`` as a tuple ``(g_x, g_y)``; compiled, allocation-free.

    Parameters
    ----------
    x, y : float
        Point of the plane, m.
    F : (1 + 4 n,) ndarray
        The flat field, :meth:`Field.as_array`.

    Returns
    -------
    g_x, g_y : float
        ``grad U(x, y)``, N.
    """
    gx = 0.0
    gy = 0.0
    for i in range(int(F[0])):
        b = 1 + 4 * i
        dx = x - F[b]
        dy = y - F[b + 1]
        s2 = F[b + 2] * F[b + 2]
        e = F[b + 3] * math.exp(-(dx * dx + dy * dy) / (2.0 * s2)) / s2
        gx -= e * dx
        gy -= e * dy
    return gx, gy


def check_reachable(point, reach, name="goal"):
    """Raise :exc:`.UnreachableError` if a point ``(x, y)`` lies outside the annulus ``reach = (r_min, r_max)``.

    Parameters
    ----------
    point : (2,) array_like
        ``(x, y)``, base frame, m; must be finite (else :class:`~scara.errors.ScaraValueError`).
    reach : (2,) sequence of float
        ``(r_min, r_max)``, m, the horizontal reach of the arm (:attr:`scara.Scara.reach`,
        ``(|a1 - a2|, a1 + a2)``); the bounds are inclusive, within 1e-12 m.
    name : str
        Name of the point quoted in the error message for a malformed point. Default ``"goal"``.

    Raises
    ------
    scara.errors.UnreachableError
        If the point lies outside the annulus.
    """
    x, y = _point(name, point)
    r = math.hypot(x, y)
    if not (reach[0] - 1e-12 <= r <= reach[1] + 1e-12):
        raise UnreachableError((x, y), r, reach)


def stationary_point(fld, p0, iterations=50, tol=1e-12):
    """Newton's method on ``grad U = 0`` from ``p0``: the stationary point there, and whether it is a minimum.

    Parameters
    ----------
    fld : Field
    p0 : (2,) array
        Start, m.
    iterations : int
        Most Newton steps.
    tol : float
        Stop when the step is shorter, m.

    Returns
    -------
    p : (2,) array
        The point reached, m.
    is_minimum : bool
        Whether Newton converged there with a positive-definite Hessian (a strict local minimum).
    """
    p = np.array(p0, dtype=float)
    for _ in range(iterations):
        H = fld.hessian(p)
        if np.any(np.linalg.eigvalsh(H) <= 0):
            return p, False
        step = np.linalg.solve(H, fld.gradient(p))
        p = p - step
        if np.linalg.norm(step) < tol:
            return p, bool(np.all(np.linalg.eigvalsh(fld.hessian(p)) > 0))
    return p, False


# --------------------------------------------------------------------------- kinematic planner
@_jit_inline
def _field_command(order, J, Jd, q, qd, P, gx, gy, gain, mass, damping, r):
    """The task command ``r`` (4,): the velocity ``[-k grad U, 0, 0]`` (``order=1``) or the acceleration
    ``[(-grad U - D pd) / m, 0, 0] - Jd qd`` (``order=2``)."""
    if order == 1:
        r[0] = -gain * gx
        r[1] = -gain * gy
        r[2] = 0.0
        r[3] = 0.0
        return
    _c.analytic_jacobian_dot(q, qd, P, Jd)
    vx = 0.0
    vy = 0.0
    for j in range(4):
        vx += J[0, j] * qd[j]
        vy += J[1, j] * qd[j]
    r[0] = (-gx - damping * vx) / mass
    r[1] = (-gy - damping * vy) / mass
    r[2] = 0.0
    r[3] = 0.0
    for i in range(4):
        s = 0.0
        for j in range(4):
            s += Jd[i, j] * qd[j]
        r[i] -= s


@_jit
def _kinematic_kernel(order, F, q0, qd0, P, dt, gain, mass, damping, lam0, w0, q_out, qd_out, x_out,
                      g_out, w_out):
    """The planner's loop; returns ``(status, k)`` (:mod:`scara.loop`): ``(STATUS_OK, N)``, else the failing
    sample ``k`` (rows ``< k`` valid): a singular inverse or a non-finite state."""
    n = q_out.shape[0]
    T = np.empty((4, 4))
    J = np.empty((4, 4))
    Jd = np.empty((4, 4))
    A = np.empty((4, 4))
    work = np.empty((4, 5))
    x = np.zeros(4)
    r = np.zeros(4)
    y = np.zeros(4)
    u = np.zeros(4)
    q = q0.copy()
    qd = qd0.copy()
    for k in range(n):
        for i in range(4):
            if not (math.isfinite(q[i]) and math.isfinite(qd[i])):
                return _loop.STATUS_NOT_FINITE, k
        _c.task_pose(q, P, T, x)
        _c.analytic_jacobian(q, P, J)
        gx, gy = field_gradient(x[0], x[1], F)
        w = abs(J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0])
        for i in range(4):
            q_out[k, i] = q[i]
            x_out[k, i] = x[i]
        g_out[k, 0] = gx
        g_out[k, 1] = gy
        w_out[k] = w
        _field_command(order, J, Jd, q, qd, P, gx, gy, gain, mass, damping, r)
        lam2 = lam0 * lam0
        if w0 > 0.0:
            lam2 = lam2 * (1.0 - (w / w0) ** 2) if w < w0 else 0.0
        if lam2 == 0.0:  # u = J^# r: the plain inverse, or J^T (J J^T + lam2 I)^-1 r
            ok = solve4(J, r, u, work, 1e-12)
        else:
            for i in range(4):
                for j in range(4):
                    s = lam2 if i == j else 0.0
                    for m in range(4):
                        s += J[i, m] * J[j, m]
                    A[i, j] = s
            ok = solve_spd4(A, r, y)
            for j in range(4):
                s = 0.0
                for i in range(4):
                    s += J[i, j] * y[i]
                u[j] = s
        if not ok:
            return _loop.STATUS_SINGULAR, k
        if order == 1:
            for i in range(4):
                qd[i] = u[i]
                qd_out[k, i] = u[i]
                q[i] += dt * u[i]
        else:
            for i in range(4):
                qd_out[k, i] = qd[i]
                qd[i] += dt * u[i]
                q[i] += dt * qd[i]
    return _loop.STATUS_OK, n


@dataclass(frozen=True, eq=False)
class KinematicResult(_loop.LoopResult):
    """One run of :func:`run_kinematic`, with the CLIK result's field names.

    Attributes
    ----------
    t : (N,) array, s
    q, qd : (N, 4) arrays
        Joint positions and velocities (the commanded ones for ``order=1``).
    x : (N, 4) array
        End-effector ``[x, y, z, phi]``, m and rad.
    x_d : (N, 4) array
        The goal (and the initial height and yaw) at every sample.
    gradient : (N, 2) array
        ``grad U`` at the end-effector, N.
    manipulability : (N,) array
        ``a1 a2 |sin theta2|``, m^2.
    method : str
    order : int
    status : str
        ``"ok"``, or what stopped the run (the partial result a failure carries,
        :func:`scara.loop.failure_status`).
    dt : float
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    x: np.ndarray
    x_d: np.ndarray
    gradient: np.ndarray
    manipulability: np.ndarray
    method: str
    order: int
    status: str = "ok"
    dt: float = 1e-3

    @property
    def goal_distance(self):
        """Horizontal distance to the goal, m, (N,)."""
        return np.hypot(self.e[:, 0], self.e[:, 1])


def _kinematic_args(fld, method, order, dt, duration, gain, mass, damping, dls_damping, switch, q0, qd0):
    """:func:`run_kinematic`'s arguments checked, as floats and (4,) arrays (``lam``: 0 for the plain inverse)."""
    if not isinstance(fld, Field):
        raise ScaraValueError(f"fld must be a scara.potentials.Field, got {fld!r}")
    if method not in KINEMATIC_METHODS:
        raise ScaraValueError(f"method must be one of {KINEMATIC_METHODS}, got {method!r}")
    if order not in (1, 2):
        raise ScaraValueError(f"order must be 1 (gradient flow) or 2 (point mass), got {order!r}")
    dt = _number("dt", dt)
    duration = _number("duration", duration)
    gain = _number("gain", gain)
    mass = _number("mass", mass)
    damping = _number("damping", damping, positive=False)
    if damping < 0:
        raise ScaraValueError(f"damping must be >= 0 N s/m, got {damping!r}")
    lam = _number("dls_damping", dls_damping) if method == "dls" else 0.0
    switch = _number("switch", switch, positive=False)
    if switch < 0:
        raise ScaraValueError(f"switch must be >= 0 m^2, got {switch!r}")
    q0 = np.array(q0, dtype=float)
    qd0 = np.zeros(4) if qd0 is None else np.array(qd0, dtype=float)
    for name, v in (("q0", q0), ("qd0", qd0)):
        if v.shape != (4,) or not np.all(np.isfinite(v)):
            raise ScaraValueError(f"{name} must be 4 finite numbers, got {v!r}")
    return dt, duration, gain, mass, damping, lam, switch, q0, qd0


def run_kinematic(fld, q0, P, method="dls", order=1, dt=1e-3, duration=10.0, gain=KINEMATIC_GAIN, mass=1.0,
                  damping=0.0, dls_damping=DLS_DAMPING, switch=0.0, qd0=None):
    """Move the joints along the field without dynamics (module docstring: gradient flow or point mass).

    Parameters
    ----------
    fld : Field
    q0 : (4,) array
        Initial joints (rad, m).
    P : (27,) array
        Robot parameters (:meth:`scara.ScaraParameters.as_array`).
    method : {"inverse", "dls"}
        Plain inverse of the analytic Jacobian, or damped least squares.
    order : {1, 2}
        Gradient flow (1) or unit point mass (2).
    dt, duration : float
        Step and length, s.
    gain : float
        ``k`` of the gradient flow, (m/s)/N (> 0).
    mass : float
        ``m`` of the point mass, kg (> 0).
    damping : float
        ``D`` of the point mass, N s/m (>= 0).
    dls_damping : float
        ``lambda_0``, m (> 0; ``method="dls"`` only).
    switch : float
        ``w0`` m^2: with ``dls``, damp only where the manipulability is below ``w0`` (0: always).
    qd0 : (4,) array, optional
        Initial joint velocities for ``order=2`` (default zero).

    Returns
    -------
    KinematicResult
        The whole run, ``status == "ok"``.

    Raises
    ------
    SingularJacobianError
        When the plain inverse meets a singular Jacobian (use ``method="dls"``), with ``time`` (s)
        and the partial ``result`` (the samples before, :mod:`scara.loop`).
    SimulationDiverged
        When the state becomes non-finite, with ``time`` and the partial ``result``.
    ScaraValueError
        If ``fld`` is not a :class:`Field`, ``method`` or ``order`` is not one of its options, ``switch`` or
        ``damping`` is negative, or a joint vector is not four finite numbers (before running).
    """
    dt, duration, gain, mass, damping, lam, switch, q0, qd0 = _kinematic_args(
        fld, method, order, dt, duration, gain, mass, damping, dls_damping, switch, q0, qd0)
    n = int(round(duration / dt)) + 1
    q, qd, x = np.zeros((n, 4)), np.zeros((n, 4)), np.zeros((n, 4))
    g, w = np.zeros((n, 2)), np.zeros(n)
    F, q0, qd0, P = (np.array(a, dtype=np.float64, order="C") for a in (fld.as_array(), q0, qd0, P))
    status, k = _kinematic_kernel(int(order), F, q0, qd0, P, dt, gain, mass, damping, lam,
                                  switch if method == "dls" else 0.0, q, qd, x, g, w)
    m = n if status == _loop.STATUS_OK else k
    x_d = np.tile([*fld.goal.position, x[0, 2], x[0, 3]], (m, 1))
    time = k * dt
    result = KinematicResult(t=np.arange(m) * dt, q=q[:m], qd=qd[:m], x=x[:m], x_d=x_d, gradient=g[:m],
                             manipulability=w[:m], method=method, order=order,
                             status="ok" if status == _loop.STATUS_OK else _loop.failure_status(status, time), dt=dt)
    if status == _loop.STATUS_SINGULAR:
        raise _loop.failure(status, time, result, f"the kinematic planner's Jacobian is singular at t = {time:.4f} s "
                            f"(q = {np.round(q[k], 6).tolist()}): method {method!r} cannot invert it; use method='dls'")
    if status != _loop.STATUS_OK:
        raise _loop.failure(status, time, result, f"the kinematic planner {result.status}")
    return result
