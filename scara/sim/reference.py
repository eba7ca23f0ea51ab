"""The joint-space reference of the dynamic chapters, from the report's task-space path.

Every row of the reference holds ``[q_d, qd_d, qdd_d, x_d, xd_d, xdd_d]`` (4 each; offsets
``REF_*`` of :mod:`scara.loop_interface`). The task reference ``x_d = [x, y, z, phi]`` and its
derivatives are the planner's closed forms (:meth:`scara.planning.Trajectory.sample`); the joint
reference follows by closed-form inverse kinematics, vectorised over time:

* ``q_d = ikine(x_d)``, with the revolute joints unwrapped along time so that ``q_d`` is continuous;
* ``qd_d = J_A(q_d)^-1 xd_d``, the exact first derivative (``x = k(q)`` gives ``xd = J_A qd``);
* ``qdd_d = J_A(q_d)^-1 (xdd_d - Jdot_A(q_d, qd_d) qd_d)``, the exact second derivative
  (differentiating ``xd = J_A qd`` once more), with no numerical differentiation.

So the three are consistent to rounding; where the planner's timing law switches phase, ``xdd_d``
(hence ``qdd_d``) jumps, as the trapezoid prescribes.
"""

from functools import lru_cache

import numpy as np

from ..constants import DT, PATH_DURATION
from ..errors import ScaraValueError, SingularJacobianError
from ..loop_interface import REF_Q, REF_QD, REF_QDD, REF_SIZE, REF_X, REF_XD, REF_XDD
from ..robot import Scara, as_robot
from ..trajectory import report_trajectory
from ..validate import real_scalar, sample_count

__all__ = ["joint_reference", "MAX_SAMPLES"]

MAX_SAMPLES = 3_000_000
"""Largest number of samples of a reference (a guard against a mistyped ``dt``)."""


def _check(dt, duration, total):
    dt = real_scalar(dt, "dt", positive=True, unit="s")
    duration = real_scalar(duration, "duration", positive=True, unit="s")
    sample_count(dt, duration)  # a whole number of samples, or refused
    if duration > total + 1e-12:
        raise ScaraValueError(f"duration must be in (0, {total:g}] s (the trajectory's length), got {duration!r}")
    n = int(round(duration / dt)) + 1
    if n > MAX_SAMPLES:
        raise ScaraValueError(f"dt = {dt!r} s over {duration!r} s gives {n} samples, more than {MAX_SAMPLES}")
    if n < 2:
        raise ScaraValueError(f"duration = {duration!r} s must hold at least one step dt = {dt!r} s")
    return dt, duration, n


def reference_rows(robot, t, x, xd, xdd, elbow=1):
    """Reference rows ``(N, 24)`` from task samples, by closed-form inverse kinematics.

    Parameters
    ----------
    robot : Scara
        The kinematics used for the inverse (the geometry the controller believes).
    t : (N,) array
        Times, s (only its length is used).
    x, xd, xdd : (N, 4) arrays
        Task reference ``[x, y, z, phi]`` (m, rad) and its first two time derivatives.
    elbow : {1, -1}
        Arm configuration of the inverse kinematics (sign of ``sin(theta2)``).

    Returns
    -------
    (N, 24) array
        ``[q_d, qd_d, qdd_d, x_d, xd_d, xdd_d]`` per row.

    Raises
    ------
    SingularJacobianError
        If the path passes through a singular configuration (``theta2 = 0`` or ``pi``).
    """
    q = robot.ikine(x, elbow=elbow)
    for j in (0, 1, 3):
        q[:, j] = np.unwrap(q[:, j])
    J = robot.analytic_jacobian(q)
    det = np.linalg.det(J)
    scale = robot.params.a1 * robot.params.a2
    k = int(np.argmin(np.abs(det)))
    if not abs(det[k]) > 1e-9 * scale:
        raise SingularJacobianError(
            f"the reference passes a singular configuration at t = {t[k]:.4f} s (q = {np.round(q[k], 6).tolist()}): "
            "the joint velocities are unbounded there"
        )
    qd = np.linalg.solve(J, xd[..., None])[..., 0]
    Jd = robot.analytic_jacobian_dot(q, qd)
    qdd = np.linalg.solve(J, (xdd - (Jd @ qd[..., None])[..., 0])[..., None])[..., 0]
    ref = np.empty((len(t), REF_SIZE))
    for off, a in ((REF_Q, q), (REF_QD, qd), (REF_QDD, qdd), (REF_X, x), (REF_XD, xd), (REF_XDD, xdd)):
        ref[:, off : off + 4] = a
    return ref


@lru_cache(maxsize=8)
def _report_reference(dt, n, elbow, params):
    t = np.arange(n) * dt
    s = report_trajectory().sample(t)
    ref = reference_rows(Scara(params), t, s.x, s.xd, s.xdd, elbow)
    t.setflags(write=False)
    ref.setflags(write=False)
    return t, ref


def joint_reference(dt=DT, duration=PATH_DURATION, trajectory=None, elbow=1, robot=None):
    """The reference sampled every ``dt`` from 0 to ``duration``: times and rows ``(t, ref)``.

    Parameters
    ----------
    dt : float
        Sample period, s (> 0); the controller's period in :func:`scara.sim.simulate`.
    duration : float
        Length, s, within the trajectory (the report's: 30 s).
    trajectory : scara.planning.Trajectory, optional
        A planned trajectory; default the report's (:func:`scara.trajectory.report_trajectory`).
    elbow : {1, -1}
        Arm configuration of the inverse kinematics.
    robot : Scara or ScaraParameters, optional
        The robot whose inverse kinematics gives ``q_d`` (default the book's, ``Scara()``).

    Returns
    -------
    t : (N,) array
        ``k dt``, ``N = round(duration / dt) + 1``, s.
    ref : (N, 24) array
        ``[q_d, qd_d, qdd_d, x_d, xd_d, xdd_d]`` per sample (see the module docstring). Read-only
        for the report's trajectory (cached).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``trajectory`` is not a :class:`scara.trajectory.Trajectory` or ``elbow`` is not 1 or -1.

    Examples
    --------
    >>> t, ref = joint_reference(dt=0.01, duration=1.0)
    >>> t.shape, ref.shape
    ((101,), (101, 24))
    """
    if elbow not in (1, -1):
        raise ScaraValueError(f"elbow must be 1 or -1, got {elbow!r}")
    robot = as_robot(robot)
    if trajectory is None:
        dt, duration, n = _check(dt, duration, PATH_DURATION)
        return _report_reference(dt, n, elbow, robot.params)
    if not hasattr(trajectory, "sample") or not hasattr(trajectory, "duration"):
        raise ScaraValueError(f"trajectory must be a scara.planning.Trajectory, got {type(trajectory).__name__}")
    dt, duration, n = _check(dt, duration, float(trajectory.duration) - float(trajectory.start))
    t = np.arange(n) * dt
    s = trajectory.sample(t + float(trajectory.start))
    return t, reference_rows(robot, t, s.x, s.xd, s.xdd, elbow)
