"""Errors raised by the :mod:`scara` package.

Every error that is caused by bad input derives from :class:`~scara.errors.ScaraValueError`, itself a
``ValueError``, and its message names the offending field and value.
"""

__all__ = ["ScaraValueError", "UnreachableError", "SingularJacobianError", "SimulationDiverged", "StudyError"]


class ScaraValueError(ValueError):
    """Invalid input to a :mod:`scara` function; the message names the field and the value."""


class UnreachableError(ScaraValueError):
    """A Cartesian point lies outside the SCARA's workspace.

    Parameters
    ----------
    point : sequence of float
        The offending point ``(x, y, z, phi)`` (or ``(x, y)``), m and rad.
    radius : float
        Its horizontal distance from the base axis, m.
    reach : (float, float)
        The reachable annulus ``(r_min, r_max)``, m.

    Attributes
    ----------
    point : tuple of float
        The offending point ``(x, y, z, phi)`` in m and rad.
    radius : float
        Its horizontal distance from the base axis, m.
    reach : tuple of float
        The reachable annulus ``(r_min, r_max)``, m.
    """

    def __init__(self, point, radius, reach):
        self.point = tuple(float(v) for v in point)
        self.radius = float(radius)
        self.reach = (float(reach[0]), float(reach[1]))
        super().__init__(
            f"point {self.point} is unreachable: its horizontal distance from the base axis is "
            f"{self.radius:.6g} m, outside the workspace annulus "
            f"[{self.reach[0]:.6g}, {self.reach[1]:.6g}] m"
        )


class SingularJacobianError(ScaraValueError):
    """A Jacobian is singular (or too ill-conditioned) at the given configuration.

    Damped least squares (``damping > 0``) solves the same problem robustly.

    Parameters
    ----------
    message : str
        Where the Jacobian is singular, and what to do instead.
    time : float, optional
        When a loop met the singularity, s.
    result : object, optional
        A loop's run up to then.

    Attributes
    ----------
    time : float or None
        When a loop met the singularity, s (``None`` outside a loop).
    result : object or None
        A loop's run up to then (the samples before ``time``, a result of the same type a finished
        run returns), or ``None``.
    """

    def __init__(self, message, time=None, result=None):
        super().__init__(message)
        self.time = time
        self.result = result


class SimulationDiverged(ScaraValueError):
    """A simulation diverged (non-finite state, or an error or speed beyond its bound).

    Parameters
    ----------
    message : str
        What diverged, and when.
    time : float
        When the divergence was detected, s.
    result : object
        The run up to then, or None.

    Attributes
    ----------
    time : float
        When the divergence was detected, s.
    result : object
        The run up to then: the samples before ``time``, a result of the same type a finished run
        returns (see :mod:`scara.loop`).
    """

    def __init__(self, message, time, result):
        super().__init__(message)
        self.time = time
        self.result = result


class StudyError(RuntimeError):
    """A run of a study (:func:`scara.study.run_study() <scara.study.runner.run_study>`) raised another error
    than a divergence.

    The study stops; the rows finished before are saved (when the study has a ``path``), so a rerun
    after the fix resumes from them.

    Parameters
    ----------
    message : str
        Which run failed, with which parameters, and the error it raised.
    run : int, optional
        The run's number (its row in the study's table, from 0).
    parameters : dict, optional
        The run's parameters, ``{name: value}``.
    traceback : str, optional
        The traceback of the error where it happened (on a worker), as text.

    Attributes
    ----------
    run : int or None
        The run's number.
    parameters : dict or None
        The run's parameters.
    traceback : str
        The error's traceback on the worker, or ``""``.
    """

    def __init__(self, message, run=None, parameters=None, traceback=""):
        super().__init__(message)
        self.run = run
        self.parameters = parameters
        self.traceback = traceback
