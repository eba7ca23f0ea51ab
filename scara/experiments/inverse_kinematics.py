"""Inverse-kinematics experiments: closed-loop inverse kinematics (section 4) and redundancy (section 5).

Every gain's default is in :data:`scara.clik.BOOK_GAINS` (also reachable as ``experiments.BOOK_GAINS``): a
gain left ``None`` here is the book's (:func:`scara.clik.book_gains`); the runs, the stability verdicts and the
widgets of the chapters read it from there.
"""

from functools import lru_cache

import numpy as np

from .. import study
from ..clik import BOOK_GAINS, DIVERGENCE_LIMIT, book_gains, run_clik, stability, transpose_gain_eigenvalue
from ..constants import DT, PATH_DURATION
from ..errors import ScaraValueError, SimulationDiverged, SingularJacobianError
from ..robot import as_robot
from ..trajectory import PathPoint, plan, report_trajectory
from ..validate import flag, real_array, real_scalar, sample_count
from .warmup import warm_up

__all__ = [
    "BOOK_GAINS", "INITIAL_ERROR", "clik", "reference", "redundancy", "clik_verdict", "transpose_gain_bound",
    "run_or_partial", "line_past_axis", "wrist_gain_bound",
]

INITIAL_ERROR = (0.02, -0.02, 0.01, 0.1)
"""Initial task error ``x_d(0) - x(0)`` of the book's CLIK runs (m, m, m, rad)."""


@lru_cache(maxsize=8)
def _reference(dt, duration):
    traj = report_trajectory()
    t = np.arange(int(np.floor(duration / dt + 1e-9)) + 1) * dt  # the last sample at or before duration
    s = traj.sample(t)
    x, xd, xdd = s.x, s.xd, s.xdd
    for a in (t, x, xd, xdd):
        a.setflags(write=False)
    return t, x, xd, xdd


def reference(dt=DT, duration=PATH_DURATION):
    """The report's trajectory sampled every ``dt`` from 0 to ``duration``: ``(t, x, xd, xdd)``.

    Parameters
    ----------
    dt : float
        Step, s (> 0, at most ``duration``).
    duration : float
        Length, s, in ``(0, 30]``, a whole number of steps ``dt``.

    Returns
    -------
    t : (N,) array; x, xd, xdd : (N, 4) arrays of ``[x, y, z, phi]`` and derivatives (read-only, cached)

    Raises
    ------
    scara.errors.ScaraValueError
        If ``duration`` or ``dt`` are not real numbers in their ranges.
    """
    sample_count(dt, duration)
    dt = real_scalar(dt, "dt", positive=True, unit="s")
    duration = real_scalar(duration, "duration", positive=True, high=PATH_DURATION, unit="s")
    if dt > duration:
        raise ScaraValueError(f"dt = {dt!r} s must not exceed duration = {duration!r} s")
    if duration / dt > 3e6:
        raise ScaraValueError(f"dt = {dt!r} s over {duration!r} s is more than 3 million steps")
    return _reference(float(dt), float(duration))


def _start(robot, x0, initial_error):
    """Joint positions whose pose is ``x0 - initial_error``, the yaw kept as given (not wrapped)."""
    e0 = real_array(initial_error, "initial_error", shape=(4,))
    target = x0 - e0
    q0 = robot.ikine(target)
    q0[3] += target[3] - (q0[0] + q0[1] + q0[3])  # ikine wraps theta4; add back the multiple of 2 pi
    return q0


@study.experiment(warm=warm_up)
def clik(method="inverse", K=None, K_P=None, K_D=None, damping=None, dt=DT, duration=PATH_DURATION,
         initial_error=INITIAL_ERROR, check=True, robot=None):
    """Closed-loop inverse kinematics along the report's trajectory, task ``[x, y, z, phi]``.

    Parameters
    ----------
    method : {"inverse", "transpose", "pseudoinverse", "dls", "second_order"}
    K : float or (4,) array
        First-order gain, 1/s (default :data:`~scara.clik.BOOK_GAINS`).
    K_P, K_D : float or (4,) array
        Second-order gains, 1/s^2 and 1/s.
    damping : float
        Damped least squares' ``lambda``, m.
    dt : float
        Step, s.
    duration : float
        How much of the 30 s path to run, s.
    initial_error : (4,) array_like
        ``x_d(0) - x(0)``, m and rad (the yaw error is kept as given, e.g. 4 rad stays 4 rad).
    check : bool
        Refuse gains outside the discrete stability bound (``False`` runs anyway, e.g. to show
        divergence).
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's, ``Scara()``).

    Returns
    -------
    scara.clik.ClikResult
        With ``t`` (N,), ``q`` (N, 4), ``x`` and ``x_d`` (N, 4).
    """
    gains = book_gains(method, K=K, K_P=K_P, K_D=K_D, damping=damping)
    robot = as_robot(robot)
    t, x, xd, xdd = reference(dt, duration)
    q0 = _start(robot, x[0], initial_error)
    return run_clik(robot, t, x, xd, xdd, method=method, q0=q0, check=check, **gains)


def wrist_gain_bound(dt=DT):
    """The largest wrist gain ``k_c`` of :func:`redundancy` that the step ``dt`` keeps stable: ``2 / dt``, 1/s.

    With the position task the null space of ``J_P`` is the wrist axis (``theta4`` moves no point of
    the arm), and the rows of ``J_P^+`` for ``theta4`` are zero, so the wrist obeys only the secondary
    term: ``theta4' = -k_c (theta4 - theta4_pref)``. The loop integrates it with explicit Euler, so
    ``theta4_{k+1} - theta4_pref = (1 - k_c dt) (theta4_k - theta4_pref)``: the error contracts if and only
    if ``|1 - k_c dt| < 1``, i.e. ``0 < k_c dt < 2``, the same bound as the first-order task gain's
    ``K dt < 2`` (:func:`scara.clik.stability`). Above ``1 / dt`` the wrist overshoots and alternates.

    Parameters
    ----------
    dt : float
        Step, s (> 0).

    Returns
    -------
    float
        ``2 / dt``, 1/s (exclusive).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``dt`` is not a positive number of seconds.
    """
    return 2.0 / real_scalar(dt, "dt", positive=True, unit="s")


@study.experiment(warm=warm_up)
def redundancy(k_0=0.0, k_c=0.0, theta4_pref=0.0, K=None, dt=DT, duration=PATH_DURATION,
               initial_error=(0.0, 0.0, 0.0, 0.0), robot=None, check=True):
    """Position-only CLIK (task ``[x, y, z]``, one redundant joint) with null-space objectives.

    ``qd = J_P^+ (pd_d + K e) + (I - J_P^+ J_P) qd_0`` with ``qd_0 = k_0 dw/dq - k_c (theta4 - theta4_pref) e_4``,
    ``w = sqrt(det(J_P J_P^T))``.

    Parameters
    ----------
    k_0 : float
        Manipulability-gradient gain (report section 5), 1/s per unit of ``w``.
    k_c : float
        Gain pulling the wrist angle ``theta4`` to ``theta4_pref``, 1/s, ``>= 0`` and below
        :func:`wrist_gain_bound` ``= 2 / dt`` (the wrist's error is multiplied by ``1 - k_c dt`` each step).
    theta4_pref : float
        Preferred wrist angle, rad.
    K : float, optional
        Task gain, 1/s (default the pseudoinverse's in :data:`~scara.clik.BOOK_GAINS`).
    dt, duration : float
        Step and how much of the 30 s path to run, s (as for :func:`clik`).
    initial_error : (4,) array_like
        ``x_d(0) - x(0)``, m and rad; its angle entry is ignored (the angle is not a task here).
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's).
    check : bool
        Refuse ``K`` and ``k_c`` outside their discrete stability bounds (``False`` runs anyway).

    Returns
    -------
    scara.clik.ClikResult

    Raises
    ------
    scara.errors.ScaraValueError
        For bad arguments, and with ``check`` for ``k_c >= 2 / dt``, before running.
    """
    K = book_gains("pseudoinverse", K=K)["K"]
    robot = as_robot(robot)
    k_c = real_scalar(k_c, "k_c", nonnegative=True, unit="1/s")
    theta4_pref = real_scalar(theta4_pref, "theta4_pref", unit="rad")
    if flag(check, "check") and not k_c < wrist_gain_bound(dt):
        raise ScaraValueError(
            f"k_c = {k_c!r} 1/s is outside the discrete-time stability bound k_c dt < 2 (dt = {dt!r} s: "
            f"k_c < {wrist_gain_bound(dt):g} 1/s); pass check=False to run anyway"
        )
    t, x, xd, _ = reference(dt, duration)
    q0 = _start(robot, x[0], initial_error)
    kcv = np.array([0.0, 0.0, 0.0, k_c])
    q_pref = np.array([0.0, 0.0, 0.0, theta4_pref])
    return run_clik(robot, t, x, xd, method="pseudoinverse", q0=q0, task="xyz", K=K, k_0=k_0, k_c=kcv, q_pref=q_pref,
                    check=check)


def clik_verdict(method, K=None, K_P=None, K_D=None, dt=DT, duration=PATH_DURATION, robot=None):
    """The discrete-time stability verdict of a CLIK run along the report's path, before it runs.

    Parameters
    ----------
    method : str
        One of :data:`scara.clik.METHODS`.
    K, K_P, K_D : float, optional
        Gains (1/s; 1/s^2 and 1/s for ``"second_order"``), the same for every coordinate (default
        :data:`~scara.clik.BOOK_GAINS`).
    dt, duration : float
        Step and length of the run, s.
    robot : Scara or ScaraParameters, optional
        The robot (default the book's); only the transpose's bound depends on it.

    Returns
    -------
    scara.clik.Stability
        From :func:`scara.clik.stability`; for the transpose with the path's largest eigenvalue of
        ``K^1/2 J J^T K^1/2`` (:func:`scara.clik.transpose_gain_eigenvalue`).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``method`` is unknown or a gain, ``dt`` or ``duration`` is not a positive number.
    """
    gains = book_gains(method, K=K, K_P=K_P, K_D=K_D)
    Kv, KPv, KDv = (np.full(4, real_scalar(gains[g], g, positive=True)) for g in ("K", "K_P", "K_D"))
    _, x, _, _ = reference(dt, duration)
    jjt = None
    if method == "transpose":
        jjt = transpose_gain_eigenvalue(as_robot(robot), x, Kv, 4)
    return stability(method, dt, Kv, KPv, KDv, jjt_max=jjt)


def transpose_gain_bound(dt=DT, duration=PATH_DURATION, robot=None):
    """The largest uniform transpose gain ``K`` with ``dt lambda_max(K^1/2 J J^T K^1/2) < 2`` on the path, 1/s.

    With the same gain on every coordinate the eigenvalue scales with ``K``, so the bound is
    ``2 / (dt lambda_max(J J^T))``.

    Parameters
    ----------
    dt, duration : float
        Step and length of the path, s.
    robot : Scara or ScaraParameters, optional
        The robot (default the book's).

    Returns
    -------
    float
    """
    _, x, _, _ = reference(dt, duration)
    return 2.0 / (dt * transpose_gain_eigenvalue(as_robot(robot), x, np.ones(4), 4))


def run_or_partial(run, *args, **kwargs):
    """``run(*args, **kwargs)``'s result and ``None``, or what is left of it and a message when it fails.

    Parameters
    ----------
    run : callable
        An experiment, e.g. :func:`clik`.
    *args, **kwargs
        Its arguments.

    Returns
    -------
    result : ClikResult or None
        The whole run; the partial result of a diverged run; ``None`` at a singular Jacobian.
    message : str or None
        Why the run stopped early (``None`` when it did not).
    """
    try:
        return run(*args, **kwargs), None
    except SimulationDiverged as exc:
        limit = f"task error above {DIVERGENCE_LIMIT:g}"
        return exc.result, f"diverged at t = {exc.time:.4f} s ({limit}); partial run shown"
    except SingularJacobianError as exc:
        return None, str(exc)


def line_past_axis(offset, method="inverse", K=None, damping=None, duration=2.0, dt=DT, height=0.5, robot=None):
    """CLIK along a straight line that passes the base axis ``x = y = 0`` at a distance ``offset``.

    The line runs from ``(0.3, offset, height)`` to ``(-0.3, offset, height)`` in ``duration`` with a
    rest-to-rest trapezoidal timing; the orientation is not a task for the line's planner (``phi``
    follows from the start). At ``offset = 0`` the folded arm (``theta2 = pi``) meets the singularity
    where ``J`` loses rank.

    Parameters
    ----------
    offset : float
        Distance of the line from the base axis, m.
    method : str
        One of :data:`scara.clik.METHODS` (``"inverse"`` or ``"dls"`` in the book).
    K : float, optional
        Gain, 1/s (default the method's in :data:`~scara.clik.BOOK_GAINS`).
    damping : float, optional
        Damped least squares' ``lambda``, m (default :data:`~scara.clik.BOOK_GAINS`'s).
    duration, dt : float
        Length of the line and step, s.
    height : float
        Height ``z`` of the line, m.
    robot : Scara or ScaraParameters, optional
        The robot (default the book's).

    Returns
    -------
    scara.clik.ClikResult

    Raises
    ------
    SingularJacobianError
        When ``method`` needs ``J^-1`` at a configuration where it does not exist.
    scara.errors.ScaraValueError
        If ``duration`` or ``offset`` are not real numbers in their ranges.
    """
    offset = real_scalar(offset, "offset", unit="m")
    height = real_scalar(height, "height", unit="m")
    steps = sample_count(dt, duration)
    duration = real_scalar(duration, "duration", positive=True, unit="s")
    gains = book_gains("dls", K=K, damping=damping)
    robot = as_robot(robot)
    traj = plan([PathPoint(0.0, (0.3, offset, height)), PathPoint(duration, (-0.3, offset, height))], [0])
    t = np.arange(steps + 1) * dt
    s = traj.sample(t)
    return run_clik(robot, t, s.x, s.xd, s.xdd, method=method, **gains)
