"""Closed-loop inverse kinematics (CLIK): discrete-time algorithms that track a task trajectory.

Task coordinates ``x = [x, y, z, phi]`` (``task="xyzphi"``, the full, square problem) or
``[x, y, z]`` (``task="xyz"``, which leaves the robot one redundant degree of freedom). With
``e = x_d - x(q)``, ``J`` the analytic Jacobian (its first ``m`` rows) and step ``dt``:

=================  =====================================================================
``inverse``        ``qd = J^-1 (xd_d + K e)``                       (report Eq. 4)
``transpose``      ``qd = J^T K e``                                 (report Eq. 5)
``pseudoinverse``  ``qd = J^+ (xd_d + K e) + (I - J^+ J) qd_0``     (report Eq. 6)
``dls``            ``qd = J^T (J J^T + lambda^2 I)^-1 (xd_d + K e)``   damped least squares
``second_order``   ``qdd = J^-1 (xdd_d + K_D ed + K_P e - Jd qd)``  (report Eq. 7, square task)
=================  =====================================================================

The second-order algorithm runs on the square task only (there ``J^+ = J^-1`` and Eq. 7's
null-space term vanishes); the redundant task uses the first-order pseudoinverse.

integrated by explicit Euler, ``q_{k+1} = q_k + dt qd_k`` (and ``qd_{k+1} = qd_k + dt qdd_k``).
The secondary velocity is the gradient of an objective,
``qd_0 = k_0 dw/dq - k_c * (q - q_pref)`` with ``w = sqrt(det(J_P J_P^T))`` the manipulability of the
positional Jacobian (finite differences) and ``k_c`` per-joint weights pulling towards ``q_pref``.

The loop runs as one numba kernel; the reference is sampled beforehand at every step.
"""

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from . import _numba_cache, lti
from . import compiled as _c
from . import loop as _loop
from .errors import ScaraValueError, SimulationDiverged, SingularJacobianError
from .robot import Scara
from .smallmat import solve4, solve_spd3, solve_spd4
from .validate import choice, flag, int_index, real_array, real_scalar, show

__all__ = [
    "METHODS", "BOOK_GAINS", "book_gains", "ClikResult", "Stability", "SimulationDiverged", "SingularJacobianError",
    "run_clik", "stability", "error_dynamics",
    "error_system", "damping_ratio", "predicted_overshoot", "transpose_gain_eigenvalue",
    "STATUS_OK", "STATUS_SINGULAR", "STATUS_DIVERGED", "METHOD_INVERSE", "METHOD_TRANSPOSE", "METHOD_PSEUDOINVERSE",
    "METHOD_DLS", "METHOD_SECOND_ORDER", "channel_models", "error_responses", "overshoot_comparison",
]

METHODS = ("inverse", "transpose", "pseudoinverse", "dls", "second_order")
"""The methods :func:`run_clik` accepts: Jacobian inverse, transpose, pseudo-inverse, damped least squares,
second order."""
TASK_SIZE = {"xyz": 3, "xyzphi": 4}
BOOK_GAINS = {
    "inverse": {"K": 100.0},
    "transpose": {"K": 100.0},
    "pseudoinverse": {"K": 100.0},
    "dls": {"K": 100.0, "damping": 0.05},
    "second_order": {"K_P": 2500.0, "K_D": 100.0},
}
"""The book's gains per method, the only place they are written: K in 1/s; K_P = 2500 1/s^2 with
K_D = 2 sqrt(K_P) = 100 1/s (coincident poles at -50 1/s, critically damped); damping in m."""
GAIN_NAMES = ("K", "K_P", "K_D", "damping")
STATUS_OK, STATUS_SINGULAR, STATUS_DIVERGED = _loop.STATUS_OK, _loop.STATUS_SINGULAR, _loop.STATUS_ERROR_LIMIT
"""The kernel's status codes (:mod:`scara.loop`): done, singular Jacobian (``SingularJacobianError``), task
error beyond :data:`DIVERGENCE_LIMIT` (``SimulationDiverged``)."""
METHOD_INVERSE, METHOD_TRANSPOSE, METHOD_PSEUDOINVERSE, METHOD_DLS, METHOD_SECOND_ORDER = range(len(METHODS))
"""The kernel's method codes: each method's index in :data:`METHODS`."""
DIVERGENCE_LIMIT = 10.0
"""A task error above this (m or rad) counts as divergence."""

_jit = njit(cache=_numba_cache.ENABLED, error_model="numpy")
_jit_inline = njit(cache=_numba_cache.ENABLED, error_model="numpy", inline="always")
"""For the loop's pieces: inlined into the kernel when it compiles (a call with a dozen array arguments costs
about as much as the piece's arithmetic, measured with ``benchmarks/bench_clik.py``)."""


@_jit
def _manipulability(q, P, J, a):
    """``sqrt(det(J_P J_P^T))`` with ``J_P`` the first three rows of the analytic Jacobian (``J``, ``a``: work)."""
    _c.analytic_jacobian(q, P, J)
    for i in range(3):
        for j in range(3):
            s = 0.0
            for k in range(4):
                s += J[i, k] * J[j, k]
            a[i, j] = s
    det = (a[0, 0] * (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]) - a[0, 1] * (a[1, 0] * a[2, 2] - a[1, 2] * a[2, 0])
           + a[0, 2] * (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]))
    return np.sqrt(max(det, 0.0))


@_jit
def _secondary(q, P, k_0, k_c, q_pref, J, a, qq, out):
    """``qd_0 = k_0 dw/dq - k_c (q - q_pref)``, central differences for ``dw/dq`` (h = 1e-6).

    ``J`` (4, 4), ``a`` (3, 3) and ``qq`` (4,) are work buffers.
    """
    h = 1e-6
    for i in range(4):
        qq[i] = q[i]
    for i in range(4):
        g = 0.0
        if k_0 != 0.0:
            qq[i] = q[i] + h
            wp = _manipulability(qq, P, J, a)
            qq[i] = q[i] - h
            wm = _manipulability(qq, P, J, a)
            qq[i] = q[i]
            g = (wp - wm) / (2.0 * h)
        out[i] = k_0 * g - k_c[i] * (q[i] - q_pref[i])


@_jit
def _weighted_solve(J, m, lam2, r, y, A, work):
    """``y = (J J^T + lam2 I)^-1 r`` over the first ``m`` rows; False when singular."""
    for i in range(m):
        for j in range(m):
            s = lam2 if i == j else 0.0
            for k in range(4):
                s += J[i, k] * J[j, k]
            A[i, j] = s
    if m == 4:
        return solve_spd4(A, r, y)
    return solve_spd3(A[:3, :3], r[:3], y[:3])


@_jit_inline
def _second_order_acceleration(k, m, J, Jd, q, qd, P, e, xd_ref, xdd_ref, K_P, K_D, r, work, qdd):
    """``qdd = J^-1 (xdd_d + K_D (xd_d - J qd) + K_P e - Jd qd)`` at sample ``k``; False when ``J`` is singular."""
    _c.analytic_jacobian_dot(q, qd, P, Jd)
    for i in range(m):
        jq = 0.0
        jdq = 0.0
        for j in range(4):
            jq += J[i, j] * qd[j]
            jdq += Jd[i, j] * qd[j]
        r[i] = xdd_ref[k, i] + K_D[i] * (xd_ref[k, i] - jq) + K_P[i] * e[i] - jdq
    return solve4(J, r, qdd, work, 1e-9)


@_jit_inline
def _add_null_space(m, q, P, J, k_0, k_c, q_pref, Jw, Aw, qw, v0, r, z, A, work, qdot):
    """``qdot += (I - J^+ J) qd_0`` with the secondary velocity ``qd_0`` (:func:`_secondary`); False when singular."""
    _secondary(q, P, k_0, k_c, q_pref, Jw, Aw, qw, v0)
    for i in range(m):  # project v0 on the null space: v0 - J^+ J v0
        s = 0.0
        for j in range(4):
            s += J[i, j] * v0[j]
        r[i] = s
    if not _weighted_solve(J, m, 0.0, r, z, A, work):
        return False
    for j in range(4):
        s = 0.0
        for i in range(m):
            s += J[i, j] * z[i]
        qdot[j] += v0[j] - s
    return True


@_jit_inline
def _first_order_rate(method, k, m, J, q, P, e, xd_ref, K, lam, k_0, k_c, q_pref, Jw, Aw, qw, v0, r, y, z, A, work,
                      qdot):
    """The joint rate ``qdot`` of the transpose, pseudoinverse or DLS at sample ``k``; False when singular.

    (The inverse, the book's default, is written out in :func:`_clik_kernel`.)
    """
    for i in range(m):
        r[i] = K[i] * e[i] + (xd_ref[k, i] if method != METHOD_TRANSPOSE else 0.0)
    if method == METHOD_TRANSPOSE:
        for j in range(4):
            s = 0.0
            for i in range(m):
                s += J[i, j] * r[i]
            qdot[j] = s
        return True
    lam2 = lam * lam if method == METHOD_DLS else 0.0  # pseudoinverse: lam = 0
    if not _weighted_solve(J, m, lam2, r, y, A, work):
        return False
    for j in range(4):
        s = 0.0
        for i in range(m):
            s += J[i, j] * y[i]
        qdot[j] = s
    null_space = k_0 != 0.0 or k_c[0] != 0.0 or k_c[1] != 0.0 or k_c[2] != 0.0 or k_c[3] != 0.0
    if method == METHOD_PSEUDOINVERSE and null_space:
        return _add_null_space(m, q, P, J, k_0, k_c, q_pref, Jw, Aw, qw, v0, r, z, A, work, qdot)
    return True


@_jit
def _clik_kernel(method, m, x_ref, xd_ref, xdd_ref, q0, qd0, K, K_P, K_D, lam, k_0, k_c, q_pref, P, dt,
                 q_out, qd_out, x_out):
    """The loop; returns ``(status, k)`` (:mod:`scara.loop`): ``(STATUS_OK, N)``, else the failing sample ``k``
    (rows ``< k`` valid)."""
    n = x_ref.shape[0]
    T = np.empty((4, 4))
    J = np.empty((4, 4))
    Jd = np.empty((4, 4))
    Jw = np.empty((4, 4))
    Aw = np.empty((3, 3))
    qw = np.empty(4)
    A = np.empty((4, 4))
    work = np.empty((4, 5))
    x = np.empty(4)
    e = np.zeros(4)
    r = np.zeros(4)
    y = np.zeros(4)
    z = np.zeros(4)
    v0 = np.zeros(4)
    qdot = np.zeros(4)
    qdd = np.zeros(4)
    q = q0.copy()
    qd = qd0.copy()
    for k in range(n):
        _c.task_pose(q, P, T, x)
        for i in range(m):
            e[i] = x_ref[k, i] - x[i]
            if not abs(e[i]) <= DIVERGENCE_LIMIT:  # also catches NaN
                return STATUS_DIVERGED, k
        for i in range(4):
            q_out[k, i] = q[i]
            x_out[k, i] = x[i]
        if k == n - 1:  # last sample: no step left to command; repeat the last velocity
            for i in range(4):
                qd_out[k, i] = qd[i] if method == METHOD_SECOND_ORDER else (qd_out[k - 1, i] if k > 0 else 0.0)
            break
        _c.analytic_jacobian(q, P, J)
        if method == METHOD_SECOND_ORDER:
            if not _second_order_acceleration(k, m, J, Jd, q, qd, P, e, xd_ref, xdd_ref, K_P, K_D, r, work, qdd):
                return STATUS_SINGULAR, k
            for i in range(4):
                qd_out[k, i] = qd[i]
                q[i] += dt * qd[i]
                qd[i] += dt * qdd[i]
            continue
        if method == METHOD_INVERSE:  # the book's default in the loop itself: through the helper it ran a third slower
            for i in range(m):
                r[i] = K[i] * e[i] + xd_ref[k, i]
            ok = solve4(J, r, qdot, work, 1e-9)
        else:
            ok = _first_order_rate(method, k, m, J, q, P, e, xd_ref, K, lam, k_0, k_c, q_pref, Jw, Aw, qw, v0, r, y, z,
                                   A, work, qdot)
        if not ok:
            return STATUS_SINGULAR, k
        for i in range(4):
            qd_out[k, i] = qdot[i]
            q[i] += dt * qdot[i]
    return STATUS_OK, n


def _gain(value, name, m, positive=True):
    a = real_array(value, name, positive=positive)
    if a.ndim == 0:
        a = np.full(m, float(a))
    if a.shape != (m,):
        raise ScaraValueError(f"{name} must be a number or {m} numbers (one per task coordinate), got {show(value)}")
    return np.concatenate([a, np.zeros(4 - m)])


def _channel_gain(value, name, method):
    if value is None:
        raise ScaraValueError(f"method {method!r} needs the gain {name}")
    return real_scalar(value, name)


@dataclass
class ClikResult(_loop.LoopResult):
    """One CLIK run.

    Attributes
    ----------
    t : (N,) array, s
    q, qd : (N, 4) arrays
        Joint positions and the joint velocities the algorithm commanded.
    x, x_d : (N, 4) arrays
        Actual and desired ``[x, y, z, phi]`` (m, rad).
    method, task : str
    gains : dict
    dt : float
    status : str
        ``"ok"``, or what stopped the run (the partial result a failure carries,
        :func:`scara.loop.failure_status`).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    x: np.ndarray
    x_d: np.ndarray
    method: str
    task: str
    gains: dict = field(default_factory=dict)
    dt: float = 1e-3
    status: str = "ok"


@dataclass(frozen=True)
class Stability:
    """The discrete-time stability verdict for a method, its gains and step.

    Attributes
    ----------
    stable : bool
    spectral_radius : float
        Largest modulus of the linearised error map's eigenvalues (< 1: the error decays).
    message : str
        A sentence for the reader, with the bound.
    marginal : bool
        The spectral radius equals 1 within the round-off of its computation: the error neither
        decays nor grows at this precision (``stable`` is then false).
    """

    stable: bool
    spectral_radius: float
    message: str
    marginal: bool = False


_NEAR_ONE = 1e-3
"""Below this distance from 1 a spectral radius is printed with ``1 - rho`` and the digits that show it."""


def _radius_verdict(rho, tol):
    """The second order's verdict on its spectral radius, in words whose numbers show it.

    Parameters
    ----------
    rho : float
        Spectral radius of the Euler error map.
    tol : float
        Round-off of ``rho`` as computed: within it of 1 the verdict is "marginal".

    Returns
    -------
    stable : bool
    marginal : bool
    text : str
        The radius printed with enough digits to differ visibly from 1 (and ``1 - rho`` when it is
        near 1), then the verdict.
    """
    gap = 1.0 - rho
    if abs(gap) <= tol:
        return False, True, (f"{rho:.6f}, equal to 1 within its round-off ({tol:.1e}): marginal at this "
                             f"precision, the error does not decay; reduce dt or the gains")
    if abs(gap) >= _NEAR_ONE:
        shown = f"{rho:.6f}"
    else:
        digits = int(np.ceil(-np.log10(abs(gap)))) + 2
        shown = f"{rho:.{digits}f} ({'1 - rho' if gap > 0 else 'rho - 1'} = {abs(gap):.2e})"
    if gap > 0:
        return True, False, f"{shown} < 1, stable"
    return False, False, f"{shown} > 1: unstable, reduce dt or the gains"


def error_dynamics(method, dt, K=None, K_P=None, K_D=None, JJt=None):
    """The linearised discrete error map ``e_{k+1} = A e_k`` of one task coordinate or channel.

    Parameters
    ----------
    method : str
        One of :data:`METHODS`.
    dt : float
        Step, s.
    K, K_P, K_D : float
        Gains of the channel (1/s; 1/s^2 and 1/s for the second-order algorithm).
    JJt : float
        For the transpose method: an eigenvalue of ``K^1/2 J J^T K^1/2 / K`` (the channel's
        ``J J^T`` eigenvalue).

    Returns
    -------
    A : ndarray, (1, 1) or (2, 2)
        For first-order methods ``[[1 - dt K]]`` (``[[1 - dt K JJt]]`` for the transpose);
        for the second order, on ``(e, ed)``: ``[[1, dt], [-dt K_P, 1 - dt K_D]]``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``JJt`` or ``dt`` are not real numbers in their ranges, or ``method`` is not one of its
        options.
    """
    method = choice(method, "method", METHODS)
    dt = real_scalar(dt, "dt", positive=True, unit="s")
    if method == "second_order":
        K_P, K_D = _channel_gain(K_P, "K_P", method), _channel_gain(K_D, "K_D", method)
        return np.array([[1.0, dt], [-dt * K_P, 1.0 - dt * K_D]])
    K = _channel_gain(K, "K", method)
    if method == "transpose":
        JJt = real_scalar(_channel_gain(JJt, "JJt", method), "JJt", nonnegative=True)
        return np.array([[1.0 - dt * K * JJt]])
    return np.array([[1.0 - dt * K]])


def stability(method, dt, K=None, K_P=None, K_D=None, jjt_max=None, jjt_min=0.0):
    """Whether the discrete algorithm's error decays, checked before a run.

    Parameters
    ----------
    method : str
        One of :data:`METHODS`.
    dt : float
        Step, s.
    K, K_P, K_D : array_like (m,)
        Gains per task coordinate.
    jjt_max, jjt_min : float
        Transpose method only: the largest and smallest eigenvalues of ``K^1/2 J J^T K^1/2`` along
        the path, 1/s (:func:`transpose_gain_eigenvalue`); the smallest defaults to 0, its lower
        bound, which makes the reported spectral radius the conservative 1.

    Raises
    ------
    ScaraValueError
        For an unknown method, a step that is not a positive finite number, or gains that are not
        real and finite (gains of any sign are judged: non-positive ones are reported unstable).

    Returns
    -------
    Stability
        The first-order error map is ``1 - dt K``: stable for ``0 < K dt < 2``. The transpose's is
        ``I - dt J J^T K``: stable for ``dt lambda_max(K^1/2 J J^T K^1/2) < 2``. The second order's
        is ``[[1, dt], [-dt K_P, 1 - dt K_D]]`` per coordinate.
    """
    method = choice(method, "method", METHODS)
    dt = real_scalar(dt, "dt", positive=True, unit="s")
    if K is not None:
        K = real_array(K, "K")
    if method == "transpose":
        if jjt_max is None:
            raise ScaraValueError("the transpose method's stability needs jjt_max (transpose_gain_eigenvalue)")
        jjt_max = real_scalar(jjt_max, "jjt_max", nonnegative=True, unit="1/s")
        jjt_min = real_scalar(jjt_min, "jjt_min", nonnegative=True, high=jjt_max, unit="1/s")
        rho = max(abs(1.0 - dt * jjt_max), abs(1.0 - dt * jjt_min))
        ok = dt * jjt_max < 2.0
        msg = (f"Jacobian transpose: dt * lambda_max(K^1/2 J J^T K^1/2) = {dt * jjt_max:.4g} along the path; "
               f"stable below 2")
        return Stability(bool(ok), float(rho), msg + ("" if ok else ": the error grows, expect divergence"))
    if method == "second_order":
        for name, g in (("K_P", K_P), ("K_D", K_D)):
            if g is None:
                raise ScaraValueError(f"method {method!r} needs the gain {name}")
        K_P, K_D = (np.atleast_1d(real_array(g, n)) for g, n in ((K_P, "K_P"), (K_D, "K_D")))
        if K_P.ndim != 1 or K_D.ndim != 1 or (K_P.shape != K_D.shape and 1 not in (K_P.size, K_D.size)):
            raise ScaraValueError(
                f"K_P and K_D must be numbers or 1-D arrays of one length, got shapes {K_P.shape}, {K_D.shape}"
            )
        K_P, K_D = np.broadcast_arrays(K_P, K_D)
        maps = [error_dynamics(method, dt, K_P=kp, K_D=kd) for kp, kd in zip(K_P, K_D)]
        rho = float(max(max(abs(np.linalg.eigvals(A))) for A in maps))
        # eigenvalues of a 2x2 map are exact to a few units of round-off times its norm
        tol = 16.0 * np.finfo(float).eps * max(1.0, max(np.abs(A).sum(axis=0).max() for A in maps))
        ok, marginal, verdict = _radius_verdict(rho, tol)
        return Stability(ok, rho, "second order: spectral radius of the Euler error map " + verdict, marginal)
    if K is None:
        raise ScaraValueError(f"method {method!r} needs the gain K")
    Kdt = K * dt
    rho = float(np.max(np.abs(1.0 - Kdt)))
    ok = bool(np.all((Kdt > 0) & (Kdt < 2)))
    msg = f"{method}: K dt = {np.array2string(Kdt, precision=4)}; stable for 0 < K dt < 2"
    return Stability(ok, rho, msg + ("" if ok else ": the error grows, expect divergence"))


def transpose_gain_eigenvalue(robot, x_ref, K, m, elbow=1, samples=400):
    """Largest eigenvalue of ``K^1/2 J J^T K^1/2`` along a reference (1/s).

    Parameters
    ----------
    robot : Scara
    x_ref : (N, 4) array
        Reference task coordinates; the Jacobian is evaluated at their inverse kinematics.
    K : (m,) array
    m : int
        Task size.
    elbow : int
        Elbow branch of the inverse kinematics (+1 or -1).
    samples : int
        Number of reference rows evaluated, evenly spread along it.

    Returns
    -------
    float
        The largest eigenvalue over the rows evaluated, 1/s.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``samples`` or ``m`` are not integers in their ranges, or ``K`` or ``x_ref`` are not real
        arrays of their shapes and ranges.
    """
    if not isinstance(robot, Scara):
        raise ScaraValueError(f"robot must be a Scara, got {show(robot)} ({type(robot).__name__})")
    x_ref = real_array(x_ref, "x_ref", shape=(None, 4), min_size=1)
    m = int_index(m, "m", 3, 4)
    K = real_array(K, "K", shape=(None,), positive=True)
    if K.shape[0] < m:
        raise ScaraValueError(f"K must have at least m = {m} entries, got shape {K.shape}")
    samples = int_index(samples, "samples", 1, 100_000)
    idx = np.linspace(0, len(x_ref) - 1, min(samples, len(x_ref))).astype(int)
    q = robot.ikine(x_ref[idx], elbow=elbow)
    J = robot.analytic_jacobian(q)[:, :m, :]
    Ks = np.sqrt(K[:m])
    M = Ks[:, None] * (J @ np.swapaxes(J, -1, -2)) * Ks[None, :]
    return float(np.linalg.eigvalsh(M).max())


def book_gains(method, **given):
    """Every gain of :func:`run_clik` for ``method``: the given ones, the book's (:data:`BOOK_GAINS`) for the rest.

    A gain the method does not use takes the book's value of a method that does (``K`` of the
    first-order methods, ``K_P``, ``K_D`` of the second-order one, ``damping`` of ``"dls"``), so that a
    result records numbers only.

    Parameters
    ----------
    method : str
        One of :data:`METHODS`.
    **given
        ``K``, ``K_P``, ``K_D``, ``damping``: a value, or ``None`` for the book's.

    Returns
    -------
    dict
        ``{"K": ..., "K_P": ..., "K_D": ..., "damping": ...}``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``method`` is not one of its options.
    """
    method = choice(method, "method", METHODS)
    unknown = sorted(set(given) - set(GAIN_NAMES))
    if unknown:
        raise ScaraValueError(f"the gains are {GAIN_NAMES}, got {unknown}")
    gains = {}
    for name in GAIN_NAMES:
        if given.get(name) is not None:
            gains[name] = given[name]
        else:
            gains[name] = next(t[name] for t in (BOOK_GAINS[method], *BOOK_GAINS.values()) if name in t)
    return gains


def run_clik(robot, t, x_ref, xd_ref, xdd_ref=None, method="inverse", q0=None, qd0=None, task="xyzphi",
             K=None, K_P=None, K_D=None, damping=None, k_0=0.0, k_c=0.0, q_pref=None, check=True):
    """Run a CLIK algorithm along a sampled reference.

    Parameters
    ----------
    robot : Scara
    t : (N,) array
        Uniform times, s (the step is ``t[1] - t[0]``).
    x_ref, xd_ref, xdd_ref : (N, 4) arrays
        Reference task coordinates ``[x, y, z, phi]`` and their derivatives (``xdd_ref`` for the
        second-order method only).
    method : str
        One of :data:`METHODS`.
    q0, qd0 : (4,) arrays
        Initial joint positions (default: inverse kinematics of ``x_ref[0]``) and velocities.
    task : {"xyzphi", "xyz"}
    K, K_P, K_D : float or (m,) array, optional
        Gains, 1/s (``K``, ``K_D``) and 1/s^2 (``K_P``); ``None``: the book's (:func:`book_gains`).
    damping : float, optional
        ``lambda`` of damped least squares, m; ``None``: the book's.
    k_0 : float
        Gain of the manipulability gradient in the null space (pseudoinverse only).
    k_c : float or (4,) array
        Per-joint gains pulling ``q`` towards ``q_pref`` in the null space (pseudoinverse only).
    q_pref : (4,) array
        Preferred joint positions for ``k_c``.
    check : bool
        Check the discrete stability bound first and raise :class:`~scara.errors.ScaraValueError` if it fails.

    Returns
    -------
    ClikResult

    Raises
    ------
    SingularJacobianError
        With the time, when the Jacobian cannot be inverted (use ``method="dls"``).
    SimulationDiverged
        With the time and the partial result, when the error exceeds :data:`DIVERGENCE_LIMIT`.
    scara.errors.ScaraValueError
        If ``q_pref``, ``qd0``, ``q0``, ``k_c``, ``xdd_ref``, ``xd_ref``, ``x_ref`` or ``t`` are not
        real arrays of their shapes and ranges, or ``k_0`` or ``damping`` are not real numbers in
        their ranges, or ``check`` is not a bool, or ``task`` or ``method`` are not among their
        options.
    """
    if not isinstance(robot, Scara):
        raise ScaraValueError(f"robot must be a Scara, got {show(robot)} ({type(robot).__name__})")
    method = choice(method, "method", METHODS)
    task = choice(task, "task", TASK_SIZE)
    check = flag(check, "check")
    K, K_P, K_D, damping = book_gains(method, K=K, K_P=K_P, K_D=K_D, damping=damping).values()
    m = TASK_SIZE[task]
    if method in ("inverse", "second_order") and m != 4:
        raise ScaraValueError(
            f"method {method!r} needs the square task 'xyzphi'; use 'pseudoinverse' for task {task!r}"
        )
    t, dt = _check_times(t)
    x_ref, xd_ref, xdd_ref = _check_references(len(t), x_ref, xd_ref, xdd_ref)
    Kv, KPv, KDv = _gain(K, "K", m), _gain(K_P, "K_P", m), _gain(K_D, "K_D", m)
    damping = real_scalar(damping, "damping", nonnegative=True, unit="m")
    k_0, kcv = _null_space_gains(method, k_0, k_c)
    q0 = robot.ikine(x_ref[0]) if q0 is None else real_array(q0, "q0", shape=(4,))
    qd0 = np.zeros(4) if qd0 is None else real_array(qd0, "qd0", shape=(4,))
    q_pref = np.zeros(4) if q_pref is None else real_array(q_pref, "q_pref", shape=(4,))
    gains = {"K": Kv[:m], "K_P": KPv[:m], "K_D": KDv[:m], "damping": damping, "k_0": k_0, "k_c": kcv}
    if check:
        _check_bound(robot, method, dt, x_ref, Kv, KPv, KDv, m)
    out = np.zeros((3, len(t), 4))  # q, qd, x
    # every array a fresh writable C-contiguous float64 copy and every scalar a float: one specialisation of the
    # kernel for every caller (read-only cached references would compile a second one)
    vec = [np.array(a, dtype=np.float64, order="C") for a in (q0, qd0, Kv, KPv, KDv, kcv, q_pref, robot.P)]
    status, k = _clik_kernel(METHODS.index(method), m, x_ref, xd_ref, xdd_ref, vec[0], vec[1], vec[2], vec[3], vec[4],
                             float(damping), float(k_0), vec[5], vec[6], vec[7], float(dt), out[0], out[1], out[2])
    return _finish(t, out, x_ref, method, task, gains, dt, status, k)


def _check_times(t):
    """Uniform times (N,) s, N >= 2, and their step."""
    t = real_array(t, "t", unit="s")
    if t.ndim != 1 or len(t) < 2:
        raise ScaraValueError(f"t must be a 1-D array of at least 2 times, got shape {t.shape}")
    dt = float(t[1] - t[0])
    if not dt > 0 or not np.allclose(np.diff(t), dt, rtol=1e-9, atol=1e-12):
        raise ScaraValueError(
            f"t must be uniformly increasing (dt > 0), got steps from {np.diff(t).min()!r} to {np.diff(t).max()!r}"
        )
    return t, dt


def _check_references(n, x_ref, xd_ref, xdd_ref):
    """The reference and its derivatives (N, 4), finite, as writable C-contiguous copies (``xdd_ref`` default 0)."""
    out = []
    for name, a in (("x_ref", x_ref), ("xd_ref", xd_ref), ("xdd_ref", xdd_ref)):
        if a is None and name == "xdd_ref":
            a = np.zeros((n, 4))
        a = np.array(real_array(a, name), dtype=np.float64, order="C")
        if a.shape != (n, 4):
            raise ScaraValueError(f"{name} must have shape ({n}, 4), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ScaraValueError(f"{name} must be finite")
        out.append(a)
    return out


def _null_space_gains(method, k_0, k_c):
    """``k_0`` and ``k_c`` (4,) of the null-space objective, refused for a method other than the pseudoinverse."""
    k_0 = real_scalar(k_0, "k_0")
    kcv = real_array(k_c, "k_c", nonnegative=True)
    if kcv.shape not in ((), (4,)):
        raise ScaraValueError(f"k_c must be a number or 4 numbers (one per joint), got shape {kcv.shape}")
    kcv = np.broadcast_to(kcv, (4,)).copy()
    if (k_0 != 0 or np.any(kcv != 0)) and method != "pseudoinverse":
        raise ScaraValueError(
            f"k_0 and k_c act through the null space: only method 'pseudoinverse' uses them, got {method!r}"
        )
    return k_0, kcv


def _check_bound(robot, method, dt, x_ref, Kv, KPv, KDv, m):
    """Refuse gains outside the discrete-time stability bound (:func:`stability`) before running."""
    jjt = transpose_gain_eigenvalue(robot, x_ref, Kv, m) if method == "transpose" else None
    verdict = stability(method, dt, Kv[:m], KPv[:m], KDv[:m], jjt_max=jjt)
    if not verdict.stable:
        raise ScaraValueError(
            f"gains outside the discrete-time stability bound: {verdict.message} (pass check=False to run anyway)"
        )


def _finish(t, out, x_ref, method, task, gains, dt, status, k):
    """The :class:`ClikResult`, or the :mod:`scara.loop` failure at sample ``k`` raised with the samples before."""
    if status == STATUS_OK:
        return ClikResult(t, out[0], out[1], out[2], x_ref, method, task, gains, dt)
    time = float(t[k])
    partial = ClikResult(t[:k], out[0, :k], out[1, :k], out[2, :k], x_ref[:k], method, task, gains, dt,
                         _loop.failure_status(status, time))
    if status == STATUS_SINGULAR:
        message = (f"the Jacobian is singular at t = {time:.4f} s (q = {np.round(out[0, k], 6).tolist()}): "
                   f"method {method!r} cannot invert it; damped least squares (method='dls') stays bounded")
    else:
        message = f"{method} CLIK diverged at t = {time:.4f} s: the task error exceeded {DIVERGENCE_LIMIT} (m or rad)"
    raise _loop.failure(status, time, partial, message)


def damping_ratio(K_P, K_D):
    """``zeta = K_D / (2 sqrt(K_P))`` of the second-order error dynamics ``ed' + K_D ed + K_P e = 0``.

    ``K_P`` (1/s^2) and ``K_D`` (1/s) are positive numbers or arrays; zero or negative gains are
    refused (:class:`~scara.errors.ScaraValueError`).

    Parameters
    ----------
    K_P, K_D : float or array_like
        Proportional (1/s^2) and derivative (1/s) gains, broadcast together.

    Returns
    -------
    ndarray or float
        ``zeta``, dimensionless, the broadcast shape of ``K_P`` and ``K_D``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``K_D`` or ``K_P`` are not real arrays of their shapes and ranges.
    """
    K_P = real_array(K_P, "K_P", positive=True, unit="1/s^2")
    K_D = real_array(K_D, "K_D", positive=True, unit="1/s")
    return K_D / (2.0 * np.sqrt(K_P))


def predicted_overshoot(K_P, K_D):
    """Overshoot of ``e`` released from rest, as a fraction of the initial error.

    ``exp(-zeta pi / sqrt(1 - zeta^2))``, 0 for ``zeta >= 1``.

    Parameters
    ----------
    K_P, K_D : float or array_like
        Proportional (1/s^2) and derivative (1/s) gains, broadcast together.

    Returns
    -------
    ndarray
        Overshoot as a fraction of the initial error, the broadcast shape of ``K_P`` and ``K_D``.
    """
    zeta = damping_ratio(K_P, K_D)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(zeta < 1, np.exp(-zeta * np.pi / np.sqrt(np.clip(1 - zeta**2, 1e-300, None))), 0.0)


def error_system(method, K=None, K_P=None, K_D=None, dt=None, JJt=1.0):
    """State-space model of one channel's error dynamics (:class:`scara.lti.StateModel`).

    Parameters
    ----------
    method : str
        One of :data:`METHODS`.
    K, K_P, K_D : float
        Gains of the channel.
    dt : float, optional
        Step, s: the discrete Euler error map of :func:`error_dynamics`; ``None``: continuous time
        (``ed = -K e``, or ``ed' = -K_D ed - K_P e`` on the state ``(e, ed)``).
    JJt : float
        Transpose method: the channel's ``J J^T`` eigenvalue.

    Returns
    -------
    scara.lti.StateModel
        Output ``e``; no input (the reference is fed forward exactly): use
        :func:`scara.lti.initial_response`; ``.poles()`` are its poles (continuous) or eigenvalues
        (discrete, ``.dt`` the step).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``JJt`` is not a real number in its range, or ``method`` is not one of its options.
    """
    method = choice(method, "method", METHODS)
    JJt = real_scalar(JJt, "JJt", nonnegative=True)
    if dt is not None:
        A = error_dynamics(method, dt, K=K, K_P=K_P, K_D=K_D, JJt=JJt)
    elif method == "second_order":
        A = np.array([[0.0, 1.0], [-_channel_gain(K_P, "K_P", method), -_channel_gain(K_D, "K_D", method)]])
    else:
        A = np.array([[-_channel_gain(K, "K", method) * (JJt if method == "transpose" else 1.0)]])
    return lti.StateModel(A, dt=0.0 if dt is None else dt)


def channel_models(result, axis):
    """Continuous and discrete linear models of one task coordinate's error, and the state it starts from.

    Parameters
    ----------
    result : ClikResult
        A run of ``"second_order"``, ``"inverse"``, ``"pseudoinverse"`` or ``"dls"`` (the transpose's
        channels are coupled by ``J J^T`` and have no per-coordinate model).
    axis : int
        Task coordinate, 0..3 for ``x, y, z, phi``.

    Returns
    -------
    continuous, discrete : scara.lti.StateModel
        :func:`error_system` without and with the run's step.
    x0 : list of float
        Initial state: ``[e(0)]``, or ``[e(0), ed(0)]`` for the second order (``ed(0)`` from the Euler
        map's own first step).

    Raises
    ------
    scara.errors.ScaraValueError
        If the run's method couples the channels (no per-coordinate model) or ``axis`` is not 0..3.
    """
    if not (isinstance(axis, (int, np.integer)) and 0 <= axis < 4):
        raise ScaraValueError(f"axis must be a task coordinate 0..3, got {axis!r}")
    g = result.gains
    e = result.e[:, axis]
    if result.method == "second_order":
        kp, kd = float(g["K_P"][axis]), float(g["K_D"][axis])
        x0 = [e[0], (e[1] - e[0]) / result.dt]
        continuous = error_system("second_order", K_P=kp, K_D=kd)
        return continuous, error_system("second_order", K_P=kp, K_D=kd, dt=result.dt), x0
    if result.method in ("inverse", "pseudoinverse", "dls"):
        k = float(g["K"][axis])
        return error_system(result.method, K=k), error_system(result.method, K=k, dt=result.dt), [e[0]]
    raise ScaraValueError(
        f"no per-coordinate error model for method {result.method!r} (its channels are coupled by J J^T)"
    )


def error_responses(result, axis, tmax):
    """One coordinate's simulated error and its models' responses from the same initial state.

    Parameters
    ----------
    result : ClikResult
        As for :func:`channel_models`.
    axis : int
        Task coordinate, 0..3.
    tmax : float
        Window, s (at most the run's length).

    Returns
    -------
    t : (n,) array, s
    simulated, continuous, discrete : (n,) arrays
        ``result.e[:, axis]`` and :func:`scara.lti.initial_response` of the two models, m or rad.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``tmax`` is not in (0, the run's length], or ``axis`` is not a task axis.
    """
    if not (np.isfinite(tmax) and 0 < tmax <= result.t[-1] - result.t[0] + 0.5 * result.dt):
        raise ScaraValueError(f"tmax must be in (0, {result.t[-1] - result.t[0]:g}] s (the run's length), got {tmax!r}")
    cont, disc, x0 = channel_models(result, axis)
    n = int(round(tmax / result.dt)) + 1
    t = np.arange(n) * result.dt
    yc = lti.initial_response(cont, t, x0)
    yd = lti.initial_response(disc, t, x0)
    return t, result.e[:n, axis], yc, yd


def overshoot_comparison(result, axis=0, tmax=0.6):
    """Overshoot of one coordinate's error: prediction, Euler model and simulation, as numbers.

    The overshoot is how far the error swings past zero, as a fraction of its initial value
    ``e0``: ``-min(e) / e0`` for ``e0 > 0`` (``-max(e) / e0`` for ``e0 < 0``), over ``[0, tmax]``;
    0 when the error never changes sign.

    Parameters
    ----------
    result : ClikResult
        A ``"second_order"`` run.
    axis : int
        Task coordinate.
    tmax : float
        Window, s (long enough for the first swing, short enough to stay in the transient).

    Returns
    -------
    dict
        ``zeta``, ``predicted`` (``exp(-zeta pi / sqrt(1 - zeta^2))``, 0 for ``zeta >= 1``),
        ``discrete`` (the Euler model's), ``simulated``, ``relative_difference``
        (``(simulated - predicted) / predicted``, ``nan`` when nothing is predicted).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``result`` is not a ``'second_order'`` run.
    """
    if result.method != "second_order":
        raise ScaraValueError(f"result must be a 'second_order' run, got method {result.method!r}")
    t, e, yc, yd = error_responses(result, axis, tmax)
    e0 = e[0]

    def swing(y):
        return max(0.0, float(-(y.min() if e0 > 0 else y.max()) / e0))

    kp, kd = float(result.gains["K_P"][axis]), float(result.gains["K_D"][axis])
    pred = float(predicted_overshoot(kp, kd))
    sim = swing(e)
    return {
        "zeta": float(damping_ratio(kp, kd)), "predicted": pred, "discrete": swing(yd), "simulated": sim,
        "relative_difference": (sim - pred) / pred if pred > 0 else float("nan"),
    }
