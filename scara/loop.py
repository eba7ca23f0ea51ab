"""The contract every loop of the package keeps: CLIK, the simulation engine and the kinematic planner.

The three loops (:func:`scara.clik.run_clik`, :func:`scara.sim.simulate`,
:func:`scara.potentials.run_kinematic`) run as numba kernels that return ``(status, k)``: a code
from the table below and the sample at which the run stopped. Every kernel logs sample ``k`` only
once it has passed its checks, so after a failure the rows ``< k`` hold the valid samples and the
failure happened at ``t = k dt``. Their wrappers then keep one contract:

* a finished run returns a result with the fields ``t`` (N,), ``q``, ``qd``, ``x``, ``x_d`` (N, 4),
  ``dt``, ``status == "ok"`` and the task error ``e = x_d - x`` (:class:`LoopResult`);
* a singular Jacobian raises :class:`~scara.errors.SingularJacobianError`, every other failure
  :class:`~scara.errors.SimulationDiverged`; both carry ``time`` (``t = k dt``, s) and ``result``, a
  result of the same type holding the ``k`` samples before (``len(result) == k``, every
  ``result.t < time``), whose ``status`` says what happened (:func:`failure`).

==========================  ====  ===========================================================
:data:`STATUS_OK`              0  the run reached its end
:data:`STATUS_SINGULAR`        1  the Jacobian could not be inverted
:data:`STATUS_ERROR_LIMIT`     2  the task error left the loop's bound
:data:`STATUS_NOT_FINITE`      3  the state became non-finite (NaN or inf)
:data:`STATUS_TOO_FAST`        4  a joint speed exceeded the speed limit
:data:`STATUS_BAD_TORQUE`      5  the control law returned a non-finite torque
:data:`STATUS_INERTIA`         6  the plant's inertia matrix lost positive definiteness
==========================  ====  ===========================================================

The codes are plain module-level integers: numba reads them as compile-time constants inside the
kernels.
"""

from .errors import SimulationDiverged, SingularJacobianError
from .task_error import TaskError

__all__ = [
    "STATUS_OK", "STATUS_SINGULAR", "STATUS_ERROR_LIMIT", "STATUS_NOT_FINITE", "STATUS_TOO_FAST",
    "STATUS_BAD_TORQUE", "STATUS_INERTIA", "REASONS", "LoopResult", "failure", "failure_status", "end_time",
]

STATUS_OK = 0
"""The run reached the end of its samples."""
STATUS_SINGULAR = 1
"""The Jacobian could not be inverted (:class:`~scara.errors.SingularJacobianError`)."""
STATUS_ERROR_LIMIT = 2
"""The task error left the loop's bound (:class:`~scara.errors.SimulationDiverged`)."""
STATUS_NOT_FINITE = 3
"""The state became non-finite (:class:`~scara.errors.SimulationDiverged`)."""
STATUS_TOO_FAST = 4
"""A joint speed exceeded the speed limit (:class:`~scara.errors.SimulationDiverged`)."""
STATUS_BAD_TORQUE = 5
"""The control law returned a non-finite torque (:class:`~scara.errors.SimulationDiverged`)."""
STATUS_INERTIA = 6
"""The plant's inertia matrix lost positive definiteness (:class:`~scara.errors.SimulationDiverged`)."""

REASONS = {
    STATUS_SINGULAR: "the Jacobian is singular",
    STATUS_ERROR_LIMIT: "the task error exceeded its bound",
    STATUS_NOT_FINITE: "the state became non-finite (NaN or inf)",
    STATUS_TOO_FAST: "a joint speed exceeded the speed limit",
    STATUS_BAD_TORQUE: "the control law returned a non-finite torque",
    STATUS_INERTIA: "the plant's inertia matrix lost positive definiteness",
}
"""The sentence for each failure code."""


class LoopResult(TaskError):
    """What every loop's result has: ``t``, ``q``, ``qd``, ``x``, ``x_d``, ``dt``, ``status`` and ``e``.

    A mixin of the result dataclasses (:class:`scara.clik.ClikResult`, :class:`scara.sim.SimResult`,
    :class:`scara.potentials.KinematicResult`); ``len(result)`` is the number of samples.
    """

    __slots__ = ()

    def __len__(self):
        return len(self.t)


def end_time(result):
    """When a run ended, s: ``t[-1]`` of a finished run; for a failure's partial result the failure's time.

    The partial result holds the samples before the failure, ``t = 0, dt, ..., (k - 1) dt``, so the
    failure happened at ``k dt``, one step after its last sample (``0`` when it holds none).

    Parameters
    ----------
    result : LoopResult
        A finished run, or the ``result`` of a loop's exception (``status`` not ``"ok"``).

    Returns
    -------
    float
    """
    status = str(getattr(result, "status", "ok"))
    if status.startswith(("diverged", "singular")):
        return float(len(result.t) * result.dt)
    return float(result.t[-1])


def failure_status(status, time):
    """The ``status`` text of a partial result: ``"diverged at t = ... s: <reason>"`` (``"singular at"``).

    Parameters
    ----------
    status : int
        A failure code of this module (not :data:`STATUS_OK`).
    time : float
        When the run failed, s.

    Returns
    -------
    str
    """
    what = "singular" if status == STATUS_SINGULAR else "diverged"
    return f"{what} at t = {time:.4f} s: {REASONS[status]}"


def failure(status, time, result, message):
    """The exception a loop raises for a failure code: the error type, its ``time`` and partial ``result``.

    Parameters
    ----------
    status : int
        A failure code of this module (not :data:`STATUS_OK`).
    time : float
        When the run failed (``k dt``), s.
    result : LoopResult
        The samples before ``time``.
    message : str
        The sentence for the reader.

    Returns
    -------
    SingularJacobianError or SimulationDiverged
        The first for :data:`STATUS_SINGULAR`, the second for every other code.
    """
    kind = SingularJacobianError if status == STATUS_SINGULAR else SimulationDiverged
    return kind(message, float(time), result)
