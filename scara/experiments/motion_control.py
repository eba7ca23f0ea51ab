"""Motion control: PD with gravity compensation and computed torque (inverse dynamics), in joint and task space.

The experiments of the motion-control chapter, the ground the robust and adaptive chapters stand on:

* :func:`set_point`: a constant reference (the Lyapunov and LaSalle argument of PD + gravity);
* :func:`path_tracking`: the report's path, with a joint law or computed torque in operational space;
* :func:`error_response`: computed torque released from an initial error, with the linear prediction;
* :func:`payload_offset`: the steady height error the unknown payload leaves, in closed form.

Every controller believes the model without the payload (``robot.params``); the plant carries it.
Every gain is a keyword: a ``Gains`` of the controller's module, ``None`` for the book's defaults.
"""

import numpy as np

from .. import study
from ..constants import DT, PATH_DURATION, PAYLOAD
from ..control import computed_torque as _computed_torque
from ..control import operational_space as _operational_space
from ..control import pd_gravity as _pd_gravity
from ..control import sampled_gains as _sampled
from ..errors import ScaraValueError
from ..loop_interface import REF_Q, REF_SIZE, REF_X
from ..lti import initial_response
from ..robot import as_robot
from ..sim import Plant, simulate
from ..validate import choice, real_array, real_scalar, sample_count
from .joint_control import _plant, _reference
from .warmup import warm_up

__all__ = [
    "GOAL_OFFSET", "ERROR_JOINT", "ERROR_TASK", "JOINT_CONTROLLERS", "PATH_CONTROLLERS", "start_configuration",
    "set_point", "path_tracking", "error_response", "payload_offset",
]

GOAL_OFFSET = (0.4, 0.4, -0.1, 0.5)
"""Default set point of :func:`set_point` relative to the report path's start configuration: ``q_goal - q_start``,
rad, rad, m, rad (about 23 deg on the shoulder and the elbow, 10 cm down, 29 deg on the wrist)."""

ERROR_JOINT = (0.05, -0.05, 0.02, 0.1)
"""Default initial error ``e0 = q_d - q(0)`` of :func:`error_response` in joint space, rad, rad, m, rad."""

ERROR_TASK = (0.02, -0.02, 0.01, 0.1)
"""Default initial error ``e0 = x_d - x(0)`` of :func:`error_response` in operational space, m, m, m, rad."""

JOINT_CONTROLLERS = ("pd_gravity", "computed_torque")
"""Controllers of :func:`set_point` (joint space)."""

PATH_CONTROLLERS = ("pd_gravity", "computed_torque", "operational_space")
"""Controllers of :func:`path_tracking` and :func:`payload_offset`."""

_MODULES = {"pd_gravity": _pd_gravity, "computed_torque": _computed_torque, "operational_space": _operational_space}


def start_configuration(robot=None):
    """The report path's start configuration ``q_d(0)`` (4,), rad, rad, m, rad.

    Parameters
    ----------
    robot : Scara or ScaraParameters, optional
        The robot whose inverse kinematics places the path's start (default the book's).

    Returns
    -------
    (4,) ndarray
        ``[theta1, theta2, d3, theta4]`` at ``t = 0`` of :func:`scara.sim.joint_reference`.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``robot`` is not a Scara, a ScaraParameters or None.
    """
    from ..sim import joint_reference

    _, ref = joint_reference(DT, DT, robot=as_robot(robot))
    return np.array(ref[0, REF_Q : REF_Q + 4])


def _controller(name, options, gains, robot):
    name = choice(name, "controller", options)
    return name, _MODULES[name].controller(gains, robot.params)


def _check_sampled(name, ctrl, dt):
    """Refuse computed-torque gains outside the sampled-time stability region, before running."""
    if name == "pd_gravity":  # its normalised gains K / B_ii change with the configuration
        return
    K_P, K_D = ctrl.gains[:4], ctrl.gains[4:]
    for i in range(4):
        rho = _sampled.spectral_radius(K_P[i], K_D[i], dt)
        if rho >= 1.0:
            raise ScaraValueError(
                f"gains K_P[{i}] = {float(K_P[i]):g} 1/s^2, K_D[{i}] = {float(K_D[i]):g} 1/s are unstable at "
                f"dt = {dt:g} s: the sampled error's spectral radius is {rho:.4g} >= 1 "
                f"(stable when K_D dt < 2 and K_P dt < 2 K_D)"
            )


def _constant_reference(q_goal, dt, duration, robot):
    """Times and rows of a reference standing at ``q_goal`` (joint part) and its pose (task part)."""
    n = sample_count(dt, duration) + 1
    ref = np.zeros((n, REF_SIZE))
    ref[:, REF_Q : REF_Q + 4] = q_goal
    ref[:, REF_X : REF_X + 4] = robot.pose(q_goal)
    return np.arange(n) * dt, ref


def set_point(controller="pd_gravity", q_start=None, q_goal=None, gains=None, payload=0.0, friction=False,
              duration=3.0, dt=DT, robot=None):
    """A joint law driving the robot from rest at ``q_start`` to a constant ``q_goal``.

    With PD + gravity, an exact gravity model and no friction the Lyapunov function
    (:func:`scara.control.pd_gravity.lyapunov`) never increases (up to the sampling) and LaSalle's
    argument gives ``q -> q_goal``; with a payload the height settles short (:func:`payload_offset`).

    Parameters
    ----------
    controller : {"pd_gravity", "computed_torque"}
        The joint law.
    q_start : (4,) array, optional
        Initial configuration at rest (rad, rad, m, rad); default :func:`start_configuration`.
    q_goal : (4,) array, optional
        The set point (rad, rad, m, rad); default :func:`start_configuration` plus :data:`GOAL_OFFSET`.
    gains : Gains, optional
        The controller module's ``Gains`` (:class:`scara.control.pd_gravity.Gains` or
        :class:`scara.control.computed_torque.Gains`); default the book's.
    payload : float
        Mass the plant carries at the end-effector and the controller does not know, kg, >= 0.
    friction : bool
        Add :data:`scara.experiments.FRICTION <scara.experiments.joint_control.FRICTION>` to the plant.
    duration : float
        Simulated time, s, a whole number of samples ``dt``.
    dt : float
        Controller sample period, s.
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's): the plant's robot and the controller's model.

    Returns
    -------
    scara.sim.SimResult
        ``q_d`` is ``q_goal`` throughout and ``x_d`` its pose.

    Raises
    ------
    scara.errors.ScaraValueError
        If an argument is invalid (named in the message), or computed torque's gains lie outside the
        sampled-time stability region (:mod:`scara.control.sampled_gains`), before running.
    scara.errors.SimulationDiverged
        If the run diverges.

    Examples
    --------
    >>> from scara.control import pd_gravity
    >>> r = set_point(duration=1.0)
    >>> V = pd_gravity.lyapunov(r.q, r.qd, r.q_d[0])  # J
    >>> round(float(V[0]), 1), bool(V[-1] < 1e-4 * V[0])
    (553.3, True)
    """
    robot = as_robot(robot)
    name, ctrl = _controller(controller, JOINT_CONTROLLERS, gains, robot)
    _check_sampled(name, ctrl, dt)
    start = start_configuration(robot)
    q_start = start if q_start is None else real_array(q_start, "q_start", shape=(4,))
    q_goal = start + GOAL_OFFSET if q_goal is None else real_array(q_goal, "q_goal", shape=(4,))
    plant = _plant(payload, friction, robot)
    reference = _constant_reference(q_goal, dt, duration, robot)
    return simulate(ctrl, plant, reference=reference, dt=dt, duration=duration, q0=q_start, qd0=np.zeros(4))


@study.experiment(warm=warm_up)
def path_tracking(controller="pd_gravity", gains=None, payload=0.0, friction=False, duration=PATH_DURATION, dt=DT,
                  robot=None):
    """A law following the report's path: the joint reference for the joint laws, the task one for the third.

    Parameters
    ----------
    controller : {"pd_gravity", "computed_torque", "operational_space"}
        The law: PD + gravity and computed torque read ``q_d`` and its derivatives, computed torque in
        operational space reads ``x_d`` and its derivatives.
    gains : Gains, optional
        The controller module's ``Gains``; default the book's.
    payload : float
        Mass the plant carries at the end-effector and the controller does not know, kg, >= 0.
    friction : bool
        Add :data:`scara.experiments.FRICTION <scara.experiments.joint_control.FRICTION>` to the plant.
    duration : float
        Simulated time from the path's start, s, within its 30 s.
    dt : float
        Controller sample period, s.
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's): the plant's robot and the controller's model.

    Returns
    -------
    scara.sim.SimResult
        Starting on the path at rest (``q(0) = q_d(0)``).

    Raises
    ------
    scara.errors.ScaraValueError
        If an argument is invalid (named in the message), or computed torque's gains lie outside the
        sampled-time stability region (:mod:`scara.control.sampled_gains`), before running.
    scara.errors.SimulationDiverged
        If the run diverges.
    """
    robot = as_robot(robot)
    name, ctrl = _controller(controller, PATH_CONTROLLERS, gains, robot)
    _check_sampled(name, ctrl, dt)
    plant = _plant(payload, friction, robot)
    return simulate(ctrl, plant, reference=_reference(dt, duration, robot), dt=dt, duration=duration)


def _initial_state(space, e0, robot):
    """The goal (the path's start) and the configuration at the initial error ``e0`` from it."""
    goal = start_configuration(robot)
    if space == "joint":
        return goal, goal - e0
    x0 = robot.pose(goal) - e0
    q0 = robot.ikine(x0, elbow=1 if np.sin(goal[1]) > 0 else -1)
    q0[3] = x0[3] - q0[0] - q0[1]  # the yaw itself, not modulo 2 pi
    return goal, q0


def error_response(omega_n=20.0, zeta=1.0, e0=None, duration=1.0, dt=DT, space="joint", robot=None):
    """Computed torque (exact model) released from an initial error, and the linear model's prediction.

    Gains ``K_P = omega_n^2``, ``K_D = 2 zeta omega_n`` on every joint or task axis; the reference stands
    at the report path's start configuration (its pose in operational space), the robot starts at rest
    at the error ``e0`` from it. Each error component then follows ``e'' + K_D e' + K_P e = 0`` from
    ``(e0_i, 0)``, up to the sampling (the torque is held over ``dt``: a relative difference of order
    ``omega_n dt``, :mod:`scara.control.sampled_gains`).

    Parameters
    ----------
    omega_n : float
        Natural frequency of the error dynamics, rad/s, > 0 and below the sampled-time limit
        :func:`scara.control.sampled_gains.max_stable_omega`.
    zeta : float
        Damping ratio, > 0.
    e0 : (4,) array, optional
        Initial error ``q_d - q(0)`` (rad, rad, m, rad) in joint space, ``x_d - x(0)`` (m, m, m, rad) in
        operational space; default :data:`ERROR_JOINT` or :data:`ERROR_TASK`.
    duration : float
        Simulated time, s, a whole number of samples.
    dt : float
        Controller sample period, s.
    space : {"joint", "operational"}
        Computed torque in joint space or in operational space.
    robot : Scara or ScaraParameters, optional
        The robot run and the exact model the controller believes (default the book's).

    Returns
    -------
    result : scara.sim.SimResult
        The run; its error is ``result.joint_error`` (joint space) or ``result.e`` (operational space).
    predicted : (N, 4) ndarray
        The continuous linear model's error at ``result.t`` (:func:`scara.lti.initial_response`), in the
        units of ``e0``.

    Raises
    ------
    scara.errors.ScaraValueError
        If an argument is invalid, or ``omega_n`` is at or beyond the sampled-time stability limit for
        ``zeta`` and ``dt`` (said before running).

    Examples
    --------
    >>> r, predicted = error_response(duration=0.5)
    >>> e = r.joint_error  # rad, rad, m, rad
    >>> bool(abs(e - predicted).max() < 0.01 * abs(e[0]).max())
    True
    """
    robot = as_robot(robot)
    space = choice(space, "space", ("joint", "operational"))
    omega_n = real_scalar(omega_n, "omega_n", positive=True, unit="rad/s")
    zeta = real_scalar(zeta, "zeta", positive=True)
    limit = _sampled.max_stable_omega(zeta, dt)
    if omega_n >= limit:
        raise ScaraValueError(
            f"omega_n = {omega_n!r} rad/s is beyond the sampled-time stability limit {limit:.6g} rad/s for "
            f"zeta = {zeta!r} and dt = {dt!r} s (min(1 / zeta, 4 zeta) / dt)"
        )
    default = ERROR_JOINT if space == "joint" else ERROR_TASK
    e0 = np.array(default) if e0 is None else real_array(e0, "e0", shape=(4,))
    K_P, K_D = omega_n**2, 2.0 * zeta * omega_n
    module = _computed_torque if space == "joint" else _operational_space
    ctrl = module.controller(module.Gains(K_P=K_P, K_D=K_D), robot.params)
    goal, q0 = _initial_state(space, e0, robot)
    reference = _constant_reference(goal, dt, duration, robot)
    result = simulate(ctrl, Plant(params=robot.params), reference=reference, dt=dt, duration=duration, q0=q0,
                      qd0=np.zeros(4))
    model = _sampled.continuous_error_model(K_P, K_D)
    predicted = np.stack([initial_response(model, result.t, [e, 0.0]) for e in e0], axis=1)
    return result, predicted


def payload_offset(controller, payload=PAYLOAD, gains=None, robot=None):
    """The steady height error an unknown payload leaves at rest, ``q_d,3 - d3`` (m), in closed form.

    At rest joint 3 (the vertical prismatic joint, the only one gravity acts on) must hold the
    payload's weight ``m_p g0`` that the model's gravity does not cancel:

    * PD + gravity: ``K_P,3 e_3 = m_p g0``, so ``e_3 = m_p g0 / K_P,3`` (``K_P,3`` in N/m), exactly;
    * computed torque, in joint or operational space (``z = d3``): ``B K_P e = [0, 0, m_p g0, 0]``, so
      ``e_3 = m_p g0 / (B_33 K_P,3)`` with the model's constant ``B_33`` (kg) and ``K_P,3`` in 1/s^2. This
      takes ``(B^-1)_33 = 1 / B_33``: the rotor of motor 3 couples joint 3 to joints 1 and 2
      (``B_13 = B_23 = 6.3e-3`` kg m for the book's robot), which changes the offset by a relative
      2.2e-6 and leaves errors of 1e-5 to 5e-5 rad on the other joints (``e = K_P^-1 B^-1 [0, 0, m_p g0, 0]``).

    Parameters
    ----------
    controller : {"pd_gravity", "computed_torque", "operational_space"}
        The law.
    payload : float
        Mass at the end-effector the controller does not know, kg, >= 0.
    gains : Gains, optional
        The controller module's ``Gains``; default the book's.
    robot : Scara or ScaraParameters, optional
        The robot (default the book's): ``g0`` and the model's ``B_33``.

    Returns
    -------
    float
        The steady error ``q_d,3 - d3`` (positive: the end-effector sags below the set point), m.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``controller`` is not one of the three, ``payload`` is not a number >= 0 or ``gains`` not the
        module's ``Gains``.

    Examples
    --------
    >>> [round(payload_offset(c) * 1e3, 2) for c in PATH_CONTROLLERS]
    [11.54, 11.58, 11.58]
    """
    robot = as_robot(robot)
    name, ctrl = _controller(controller, PATH_CONTROLLERS, gains, robot)
    payload = real_scalar(payload, "payload", nonnegative=True, unit="kg")
    weight = payload * robot.params.g0
    K_P3 = float(ctrl.gains[2])
    if name == "pd_gravity":
        return weight / K_P3
    B33 = float(robot.inertia(np.zeros(4))[2, 2])
    return weight / (B33 * K_P3)
