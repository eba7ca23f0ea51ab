"""The SCARA robot: kinematics, dynamics, regressor, inverse kinematics and manipulability.

Every method accepts a single state (shape ``(4,)``) or a stack of states (shape ``(..., 4)``) and
returns arrays with the same leading axes; arguments that take several states must have leading shapes
that broadcast (equal, or one state against a stack). Every argument is checked first
(:mod:`scara.validate`: real, finite, the right shape) and bad input raises
:class:`~scara.errors.ScaraValueError` naming it. The numbers come from code generated from the symbolic
model (:mod:`scara._generated`); nothing here imports sympy.
"""

import math

import numpy as np

from . import _generated as _g
from .errors import ScaraValueError, UnreachableError
from .params import ScaraParameters
from .validate import choice, real_array, real_scalar, show, stack_shapes

__all__ = ["Scara", "TASKS", "as_robot"]

TASKS = {
    "xy": (0, 1),
    "xyz": (0, 1, 2),
    "xyzphi": (0, 1, 2, 5),
}
"""Rows of the geometric Jacobian for each task: planar position, position, position + yaw."""


def _joint_array(value, name, size=4):
    """``value`` as a float array of shape ``(..., size)``, finite; else :class:`ScaraValueError`."""
    return real_array(value, name, shape=(..., size))


def _model(self, name, shape, *states, names=("q",)):
    """Evaluate generated function ``name`` on checked joint arrays: the scalar code for one state (fast
    on Python floats), the vectorised code for stacks (leading shapes checked first)."""
    if all(x.ndim == 1 for x in states):
        out = np.empty(shape)
        getattr(_g, name)(*(x.tolist() for x in states), self._P_list, out)
        return out
    if len(states) > 1:
        stack_shapes(zip(names, states))
    return getattr(_g, name + "_v")(*states, self._P)


def _states(*pairs):
    """Check ``(value, name)`` pairs as joint arrays and their leading shapes; list of arrays."""
    arrays = [_joint_array(v, n) for v, n in pairs]
    if len(arrays) > 1:
        stack_shapes(zip((n for _, n in pairs), arrays))
    return arrays


def _elbow(elbow):
    """``elbow`` as the float 1.0 or -1.0 (a real scalar, not a bool, not an array)."""
    value = real_scalar(elbow, "elbow")
    if value not in (1.0, -1.0):
        raise ScaraValueError(f"elbow must be 1 or -1, got {elbow!r} (the sign of sin(theta2))")
    return value


class Scara:
    """A 4-DOF SCARA robot, ``q = [theta1, theta2, d3, theta4]`` (rad, rad, m, rad).

    Parameters
    ----------
    params : ScaraParameters, optional
        Geometry, masses, inertias, gear ratios. Default: the book's robot (report Table 4).

    Examples
    --------
    >>> robot = Scara()
    >>> T = robot.fkine([0.0, 0.0, 0.5, 0.0])
    >>> T[:3, 3].round(3).tolist()
    [1.0, 0.0, 0.5]
    >>> q = robot.ikine([0.7, 0.2, 0.5, 0.3])
    >>> robot.pose(q).round(12).tolist()
    [0.7, 0.2, 0.5, 0.3]
    """

    def __init__(self, params=None):
        if params is None:
            params = ScaraParameters()
        if not isinstance(params, ScaraParameters):
            raise ScaraValueError(f"params must be a ScaraParameters, got {type(params).__name__}")
        self.params = params
        self._P = params.as_array()
        self._P_list = self._P.tolist()

    def __repr__(self):
        return f"Scara({self.params!r})"

    @property
    def P(self):
        """Flat parameter array (27,) passed to the generated and compiled functions."""
        return self._P

    @property
    def reach(self):
        """Horizontal reach ``(r_min, r_max) = (|a1 - a2|, a1 + a2)``, m."""
        a1, a2 = self.params.a1, self.params.a2
        return abs(a1 - a2), a1 + a2

    # ----------------------------------------------------------------- kinematics
    def fkine(self, q):
        """Homogeneous transform base -> end-effector, ``(..., 4, 4)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).

        Returns
        -------
        ndarray
            ``T``, ``(..., 4, 4)``, translation in m.
        """
        return _model(self, "fkine", (4, 4), _joint_array(q, "q"))

    def pose(self, q):
        """Task coordinates ``[x, y, z, phi]`` (m, m, m, rad), ``(..., 4)``; ``phi`` is the yaw about ``z0``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).

        Returns
        -------
        ndarray
            ``[x, y, z, phi]``, ``(..., 4)``.
        """
        q = _joint_array(q, "q")
        T = _model(self, "fkine", (4, 4), q)
        return np.concatenate([T[..., :3, 3], (q[..., 0] + q[..., 1] + q[..., 3])[..., None]], axis=-1)

    def jacobian(self, q):
        """Geometric Jacobian ``[v; omega] = J(q) qd`` in the base frame, ``(..., 6, 4)`` (report Eq. 17).

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).

        Returns
        -------
        ndarray
            ``J``, ``(..., 6, 4)``.
        """
        return _model(self, "jacobian", (6, 4), _joint_array(q, "q"))

    def analytic_jacobian(self, q):
        """Analytic Jacobian ``d[x, y, z, phi]/dq``, ``(..., 4, 4)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).

        Returns
        -------
        ndarray
            ``(..., 4, 4)``.
        """
        return _model(self, "analytic_jacobian", (4, 4), _joint_array(q, "q"))

    def analytic_jacobian_dot(self, q, qd):
        """Time derivative of the analytic Jacobian along ``qd`` (rad/s, m/s), ``(..., 4, 4)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).
        qd : array_like, shape (..., 4)
            Joint velocities (rad/s, rad/s, m/s, rad/s).

        Returns
        -------
        ndarray
            ``(..., 4, 4)``.
        """
        return _model(self, "analytic_jacobian_dot", (4, 4), *_states((q, "q"), (qd, "qd")))

    def ikine(self, x, elbow=1):
        """Closed-form inverse kinematics of ``x = [x, y, z, phi]``.

        Parameters
        ----------
        x : array_like, shape (..., 4)
            End-effector position (m) and yaw about ``z0`` (rad).
        elbow : {1, -1}
            Sign of ``sin(theta2)``: the two mirror-image arm configurations (one number for the
            whole stack).

        Returns
        -------
        q : ndarray, shape (..., 4)
            Joint positions; ``theta1`` and ``theta4`` wrapped into ``(-pi, pi]``, so the pose's yaw
            ``theta1 + theta2 + theta4`` equals ``phi`` modulo ``2 pi`` (add the multiple of ``2 pi``
            to ``theta4`` to keep a yaw outside that range).

        Raises
        ------
        UnreachableError
            If a point's horizontal distance from the base axis lies outside ``[|a1-a2|, a1+a2]``.
        """
        elbow = _elbow(elbow)
        x = _joint_array(x, "x")
        a1, a2 = self.params.a1, self.params.a2
        r2 = x[..., 0] ** 2 + x[..., 1] ** 2
        c2 = (r2 - a1 * a1 - a2 * a2) / (2.0 * a1 * a2)
        tol = 1e-12
        bad = (c2 > 1.0 + tol) | (c2 < -1.0 - tol)
        if np.any(bad):
            idx = tuple(np.argwhere(np.atleast_1d(bad))[0]) if np.ndim(bad) else ()
            point = x[idx] if idx else x
            raise UnreachableError(point, math.sqrt(float(np.atleast_1d(r2)[idx] if idx else r2)), self.reach)
        c2 = np.clip(c2, -1.0, 1.0)
        s2 = elbow * np.sqrt(1.0 - c2 * c2)
        theta2 = np.arctan2(s2, c2)
        theta1 = np.arctan2(x[..., 1], x[..., 0]) - np.arctan2(a2 * s2, a1 + a2 * c2)
        theta1 = np.angle(np.exp(1j * theta1))
        theta4 = np.angle(np.exp(1j * (x[..., 3] - theta1 - theta2)))
        return np.stack([theta1, theta2, x[..., 2], theta4], axis=-1)

    # ----------------------------------------------------------------- dynamics
    def inertia(self, q):
        """Inertia matrix ``B(q)`` (kg, kg m, kg m^2 entries), ``(..., 4, 4)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).

        Returns
        -------
        ndarray
            ``B``, ``(..., 4, 4)``.
        """
        return _model(self, "inertia", (4, 4), _joint_array(q, "q"))

    def coriolis(self, q, qd):
        """Coriolis/centrifugal matrix ``C(q, qd)`` (Christoffel symbols), ``(..., 4, 4)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).
        qd : array_like, shape (..., 4)
            Joint velocities (rad/s, rad/s, m/s, rad/s).

        Returns
        -------
        ndarray
            ``C``, ``(..., 4, 4)``.
        """
        return _model(self, "coriolis", (4, 4), *_states((q, "q"), (qd, "qd")))

    def gravity(self, q):
        """Gravity torques/forces ``g(q)`` (N m, N), ``(..., 4)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).

        Returns
        -------
        ndarray
            ``g``, ``(..., 4)``.
        """
        return _model(self, "gravity", (4,), _joint_array(q, "q"))

    def kinetic_energy(self, q, qd):
        """Kinetic energy ``qd^T B(q) qd / 2``, J, ``(...)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).
        qd : array_like, shape (..., 4)
            Joint velocities (rad/s, rad/s, m/s, rad/s).

        Returns
        -------
        ndarray or float
            ``T``, J, ``(...)``.
        """
        return _model(self, "kinetic_energy", (1,), *_states((q, "q"), (qd, "qd")))[..., 0]

    def potential_energy(self, q):
        """Gravitational potential energy (zero at ``z = 0``), J, ``(...)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).

        Returns
        -------
        ndarray or float
            ``U``, J, ``(...)``.
        """
        return _model(self, "potential_energy", (1,), _joint_array(q, "q"))[..., 0]

    def inverse_dynamics(self, q, qd, qdd):
        """Joint torques/forces ``tau = B qdd + C qd + g`` (N m, N), ``(..., 4)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).
        qd : array_like, shape (..., 4)
            Joint velocities (rad/s, rad/s, m/s, rad/s).
        qdd : array_like, shape (..., 4)
            Joint accelerations (rad/s^2, rad/s^2, m/s^2, rad/s^2).

        Returns
        -------
        ndarray
            ``tau``, ``(..., 4)``.
        """
        q, qd, qdd = _states((q, "q"), (qd, "qd"), (qdd, "qdd"))
        q, qd, qdd = np.broadcast_arrays(q, qd, qdd)
        B = _model(self, "inertia", (4, 4), q)
        C = _model(self, "coriolis", (4, 4), q, qd)
        return (B @ qdd[..., None])[..., 0] + (C @ qd[..., None])[..., 0] + _model(self, "gravity", (4,), q)

    def forward_dynamics(self, q, qd, tau):
        """Joint accelerations ``qdd = B^-1 (tau - C qd - g)`` (rad/s^2, m/s^2), ``(..., 4)``.

        Parameters
        ----------
        q, qd : array_like, shape (..., 4)
            Joint positions and velocities.
        tau : array_like, shape (..., 4)
            Joint torques (N m) and the force on joint 3 (N).

        Returns
        -------
        ndarray
            ``qdd``, ``(..., 4)``.
        """
        q, qd, tau = _states((q, "q"), (qd, "qd"), (tau, "tau"))
        q, qd, tau = np.broadcast_arrays(q, qd, tau)
        B = _model(self, "inertia", (4, 4), q)
        C = _model(self, "coriolis", (4, 4), q, qd)
        rhs = tau - (C @ qd[..., None])[..., 0] - _model(self, "gravity", (4,), q)
        return np.linalg.solve(B, rhs[..., None])[..., 0]

    # ----------------------------------------------------------------- regressor
    def regressor(self, q, qd, qd_r, qdd_r):
        """Slotine--Li regressor ``Y``, ``(..., 4, 20)``: ``Y @ dynamic_parameters() == B qdd_r + C(q, qd) qd_r + g``.

        Parameters
        ----------
        q, qd : array_like, shape (..., 4)
            Joint positions and velocities.
        qd_r, qdd_r : array_like, shape (..., 4)
            Reference velocities and accelerations (with ``qd_r = qd``, ``qdd_r = qdd`` the regressor
            of the inverse dynamics).

        Returns
        -------
        ndarray
            ``Y``, ``(..., 4, 20)``.
        """
        args = _states((q, "q"), (qd, "qd"), (qd_r, "qd_r"), (qdd_r, "qdd_r"))
        return _model(self, "regressor", (4, 20), *args)

    def regressor_base(self, q, qd, qd_r, qdd_r):
        """Base-parameter regressor, ``(..., 4, 8)``: ``Y_b @ base_parameters() == Y @ dynamic_parameters()``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).
        qd : array_like, shape (..., 4)
            Joint velocities (rad/s, rad/s, m/s, rad/s).
        qd_r, qdd_r : array_like, shape (..., 4)
            Reference velocities and accelerations of the Slotine-Li law (units of ``qd``, ``qdd``).

        Returns
        -------
        ndarray
            ``Y_b``, ``(..., 4, 8)``.
        """
        args = _states((q, "q"), (qd, "qd"), (qd_r, "qd_r"), (qdd_r, "qdd_r"))
        return _model(self, "regressor_base", (4, len(_g.BASE_NAMES)), *args)

    def dynamic_parameters(self):
        """The report's parameter vector ``pi`` (Eq. 23), ``(20,)``; names in ``scara._generated.PI_NAMES``.

        Returns
        -------
        (20,) ndarray
            ``pi``, SI units.
        """
        return _g.dynamic_parameters_v(self._P)

    def base_parameters(self):
        """The identifiable (base) parameters, ``(8,)``; definitions in ``scara._generated.BASE_NAMES``.

        Returns
        -------
        (8,) ndarray
            The base parameters, SI units.
        """
        return _g.base_parameters_v(self._P)

    # ----------------------------------------------------------------- manipulability
    def task_jacobian(self, q, task="xyz"):
        """Rows of the geometric Jacobian for a task, ``(..., m, 4)``.

        Parameters
        ----------
        task : {"xy", "xyz", "xyzphi"}
            Planar position (m = 2), position (m = 3), or position and yaw (m = 4).
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).

        Returns
        -------
        ndarray
            ``(..., m, 4)``, ``m`` the task's size.

        Raises
        ------
        scara.errors.ScaraValueError
            If ``task`` is not one of its options.
        """
        task = choice(task, "task", TASKS)
        return self.jacobian(q)[..., TASKS[task], :]

    def manipulability(self, q, task="xyz"):
        """Yoshikawa's measure ``w = sqrt(det(J J^T))`` of the task Jacobian, ``(...)``.

        For this robot ``w = a1 a2 |sin(theta2)|`` for every task (the prismatic and wrist columns
        contribute unit, decoupled directions).

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).
        task : {"xy", "xyz", "xyzphi"}
            Rows of the Jacobian: planar position, position, or position and yaw.

        Returns
        -------
        ndarray or float
            ``w``, ``(...)``.
        """
        J = self.task_jacobian(q, task)
        return np.sqrt(np.clip(np.linalg.det(J @ np.swapaxes(J, -1, -2)), 0.0, None))

    def singular_value_ratio(self, q, task="xyz"):
        """Ratio of the smallest to the largest singular value of the task Jacobian (0 at a singularity), ``(...)``.

        Parameters
        ----------
        q : array_like, shape (..., 4)
            Joint positions (rad, rad, m, rad).
        task : {"xy", "xyz", "xyzphi"}
            Rows of the Jacobian: planar position, position, or position and yaw.

        Returns
        -------
        ndarray or float
            The ratio in [0, 1], ``(...)``.
        """
        s = np.linalg.svd(self.task_jacobian(q, task), compute_uv=False)
        return s[..., -1] / s[..., 0]


def as_robot(robot, name="robot"):
    """The robot an experiment runs: a :class:`Scara` from ``None``, a ``Scara`` or a ``ScaraParameters``.

    Parameters
    ----------
    robot : Scara, ScaraParameters or None
        ``None`` is the book's robot, ``Scara()``; a :class:`ScaraParameters` becomes ``Scara(robot)``.
    name : str
        The argument's name, for the error message.

    Returns
    -------
    Scara

    Raises
    ------
    ScaraValueError
        For anything else, naming ``name`` and the value.

    Examples
    --------
    >>> as_robot(ScaraParameters(a1=0.6, a2=0.45)).params.a1
    0.6
    """
    if robot is None:
        return Scara()
    if isinstance(robot, Scara):
        return robot
    if isinstance(robot, ScaraParameters):
        return Scara(robot)
    kind = type(robot).__name__
    raise ScaraValueError(f"{name} must be a Scara, a ScaraParameters or None, got {show(robot)} ({kind})")
