"""Motion planning with artificial potentials (section 9): the robot pushed and pulled by a field.

The dynamic experiment, :func:`potential_field`: the plant of :mod:`scara.sim` with the field as its
environment (:mod:`scara.sim.fields`, force ``-grad U - D pd`` through ``J^T``) and a controller
that only compensates gravity (:mod:`scara.control.gravity_compensation`). Gravity is compensated
because the field is horizontal and nothing else would hold the vertical axis: the quill would fall
freely (``gravity="felt"`` shows it). With the exact model the compensation's work cancels gravity's,
so without damping the conserved energy is ``E = T + U`` (kinetic plus field); with gravity felt it
is ``T + U + m g z``.

The run goes in chunks of :data:`CHUNK` s and stops (``stop=True``) at the first sample where

* the goal is reached: distance below ``tolerance`` (default :data:`~scara.potentials.GOAL_TOLERANCE`) and speed
  below :data:`SPEED_TOLERANCE`; or
* the field holds the robot away from the goal (:class:`LocalMinimumRule`): for ``hold`` s on end,
  the gradient's norm stays below ``gradient`` times the goal's peak pull, the speed below ``speed``
  and the distance to the goal above ``tolerance``. Newton's method on the gradient from there
  (:func:`scara.potentials.stationary_point`) tells a local minimum (a positive-definite Hessian
  within ``tolerance``) from a flat field that the goal's pull does not reach.

The result's ``status`` then says which (``extras["outcome"]`` is ``"goal"``, ``"local_minimum"``,
``"flat"`` or, when ``duration`` ran out first, ``"timeout"``); a run that was not asked to stop has
``status == "ok"`` and outcome ``"timeout"``.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..constants import DT
from ..control import gravity_compensation
from ..errors import ScaraValueError, SimulationDiverged, SingularJacobianError
from ..loop_interface import REF_Q, REF_SIZE, REF_X
from ..potentials import (
    DLS_DAMPING,
    GOAL_TOLERANCE,
    KINEMATIC_GAIN,
    Field,
    Goal,
    Obstacle,
    check_reachable,
    run_kinematic,
    stationary_point,
)
from ..robot import Scara, as_robot
from ..sim import SUBSTEPS, SimResult, simulate
from ..sim.fields import field_plant
from ..validate import flag, int_index, real_array, real_scalar

__all__ = [
    "Chase", "CHASE_MASS", "CHASE_SWITCH", "warm_up", "potential_field", "potential_kinematic", "make_field",
    "LocalMinimumRule", "DAMPING", "START", "CHUNK", "SPEED_TOLERANCE", "SLALOMS", "LOCAL_MINIMUM", "energy_drift",
    "obstacle_clearance", "START_Z", "CHASE_MODELS", "CHASE_MARGIN", "field_message",
    "scripted_chase", "CHASE_CIRCLE",
]

DAMPING = 30.0
"""Default damping ``D`` on the end-effector's horizontal velocity, N s/m."""

START = (0.8, -0.4)
"""Default start of the end-effector ``(x, y)``, m."""

START_Z = 0.5
"""Height of the end-effector at the start, m (the field does not move it)."""

CHUNK = 0.25
"""Length of the pieces a stoppable run is simulated in, s."""

SPEED_TOLERANCE = 0.01
"""Speed below which the end-effector counts as at rest, m/s."""


@dataclass(frozen=True)
class LocalMinimumRule:
    """When a run counts as trapped by a local minimum of the field.

    Parameters
    ----------
    gradient : float
        Largest gradient norm, as a fraction of the goal's peak pull ``height / (spread sqrt(e))``.
    speed : float
        Largest end-effector speed, m/s.
    hold : float
        How long both must hold with the goal farther than the tolerance, s.
    """

    gradient: float = 0.01
    speed: float = SPEED_TOLERANCE
    hold: float = 0.5

    def __post_init__(self):
        for name in ("gradient", "speed", "hold"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ScaraValueError(f"LocalMinimumRule.{name} must be a positive number, got {v!r}")


# The report's three videos (configurations of obstacles) and a trap: start, goal and obstacles (x, y[, spread,
# height]) with the goal's default spread and height.
SLALOMS = (
    {"start": (0.8, -0.4), "goal": (-0.5, 0.55), "obstacles": ((0.45, 0.05, 0.15, 15.0), (0.05, 0.4, 0.12, 15.0))},
    {"start": (-0.3, -0.8), "goal": (0.7, 0.5), "obstacles": ((0.3, -0.45, 0.15, 15.0), (0.35, 0.05, 0.12, 15.0))},
    {"start": (0.65, 0.6), "goal": (0.5, -0.75),
     "obstacles": ((0.85, 0.1, 0.12, 15.0), (0.3, 0.15, 0.15, 15.0), (0.7, -0.4, 0.1, 10.0))},
)
"""Three configurations of obstacles in which the robot slaloms to the goal (the report's three videos)."""

LOCAL_MINIMUM = {"start": (0.8, -0.4), "goal": (-0.6, 0.4),
                 "obstacles": ((0.45, 0.15, 0.12, 15.0), (0.2, 0.0, 0.12, 15.0), (0.2, -0.3, 0.12, 15.0))}
"""A configuration with a local minimum of the field between the start and the goal."""


def _obstacle(i, spec):
    if isinstance(spec, Obstacle):
        return spec
    bad = f"obstacles[{i}] must be an Obstacle or (x, y[, spread[, height]]) in m, m, m, J, got {spec!r}"
    try:
        values = tuple(float(v) for v in spec)
    except (TypeError, ValueError):
        raise ScaraValueError(bad) from None
    if not 2 <= len(values) <= 4:
        raise ScaraValueError(bad)
    kw = dict(zip(("spread", "height"), values[2:]))
    try:
        return Obstacle(values[:2], **kw)
    except ScaraValueError as err:
        raise ScaraValueError(f"obstacles[{i}]: {err}") from None


def make_field(goal, obstacles=(), goal_spread=None, goal_height=None):
    """A :class:`~scara.potentials.Field` from a goal point and obstacle specifications.

    Parameters
    ----------
    goal : (x, y) or Goal
        The goal, m (a :class:`~scara.potentials.Goal` keeps its own spread and height).
    obstacles : sequence
        Each an :class:`~scara.potentials.Obstacle` or ``(x, y[, spread[, height]])`` (m, m, J).
    goal_spread, goal_height : float, optional
        The goal's spread (m) and depth (J); defaults :class:`~scara.potentials.Goal`'s.

    Returns
    -------
    scara.potentials.Field
        The field.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``obstacles`` is not a sequence.
    """
    if not isinstance(goal, Goal):
        kw = {}
        if goal_spread is not None:
            kw["spread"] = real_scalar(goal_spread, "goal_spread", positive=True, unit="m")
        if goal_height is not None:
            kw["height"] = real_scalar(goal_height, "goal_height", positive=True, unit="J")
        goal = real_array(goal, "goal", shape=(2,))
        goal = Goal(goal, **kw)
    if obstacles is None:
        obstacles = ()
    try:
        specs = list(obstacles)
    except TypeError:
        raise ScaraValueError(f"obstacles must be a sequence, got {obstacles!r}") from None
    return Field(goal, tuple(_obstacle(i, o) for i, o in enumerate(specs)))


def _start(robot, start, elbow, q0):
    if q0 is not None:
        q0 = np.array(q0, dtype=float)
        if q0.shape != (4,) or not np.all(np.isfinite(q0)):
            raise ScaraValueError(f"q0 must be 4 finite numbers (rad, rad, m, rad), got {q0!r}")
        return q0
    check_reachable(start, robot.reach, "start")
    return robot.ikine([start[0], start[1], START_Z, 0.0], elbow=elbow)


def _run_length(flag, carry=0):
    """For each sample, how many consecutive samples up to it have ``flag`` true (``carry`` more before the first)."""
    pos = np.arange(len(flag))
    last_false = np.maximum.accumulate(np.where(flag, -1, pos))
    return np.where(last_false < 0, pos + 1 + carry, pos - last_false)


def _derived(robot, fld, q, qd, x):
    pd = np.einsum("nij,nj->ni", robot.jacobian(q)[:, :2, :], qd)
    return {
        "goal_distance": np.hypot(*(x[:, :2] - fld.goal.position).T),
        "speed": np.hypot(pd[:, 0], pd[:, 1]),
        "gradient_norm": np.linalg.norm(fld.gradient(x[:, :2]), axis=1),
    }


def potential_field(goal=SLALOMS[0]["goal"], obstacles=SLALOMS[0]["obstacles"], damping=DAMPING, goal_spread=None,
                    goal_height=None, start=START, elbow=1, q0=None, qd0=None, duration=20.0, dt=DT,
                    substeps=SUBSTEPS, gravity="compensated", stop=True, tolerance=GOAL_TOLERANCE,
                    local_minimum=None, payload=0.0, robot=None):
    """The robot in a potential field: gravity compensated, pushed by ``-grad U - D pd`` through ``J^T``.

    Parameters
    ----------
    goal : (x, y) or Goal
        The goal, m, inside the workspace.
    obstacles : sequence
        :class:`~scara.potentials.Obstacle` or ``(x, y[, spread[, height]])`` each (m, m, J); default the first slalom.
    damping : float
        ``D``, N s/m (>= 0); 0 makes the robot a nonlinear mass-spring system.
    goal_spread, goal_height : float, optional
        The goal's spread (m) and depth (J), default :class:`~scara.potentials.Goal`'s.
    start : (x, y)
        Start of the end-effector, m (at height :data:`START_Z`, yaw 0), ignored when ``q0`` is given.
    elbow : {1, -1}
        Arm configuration at the start.
    q0, qd0 : (4,) arrays, optional
        Initial joints and joint velocities (default at rest).
    duration : float
        Longest simulated time, s.
    dt : float
        Sample period, s; the plant is integrated by RK4 with ``substeps`` steps per sample.
    substeps : int
        RK4 steps per sample.
    gravity : {"compensated", "felt"}
        Whether the controller cancels gravity (the field then moves the arm alone) or commands nothing.
    stop : bool
        Stop at the goal or at a local minimum (module docstring); False runs the whole ``duration``.
    tolerance : float
        Distance to the goal that counts as reached, m.
    local_minimum : LocalMinimumRule, optional
        The trap-detection rule (default ``LocalMinimumRule()``).
    payload : float
        Mass at the end-effector, kg (the compensation then uses the model with the payload).
    robot : Scara or ScaraParameters, optional
        Default ``Scara()``.

    Returns
    -------
    SimResult
        ``x_d`` holds the goal (with the start's height and yaw), so ``e[:, :2]`` is the way left;
        ``extras``: ``goal_distance``, ``speed`` (m/s), ``gradient_norm`` (N), ``potential``,
        ``kinetic``, ``gravity_energy``, ``energy`` (J), ``obstacle_distance`` (N, n_obstacles) in m,
        ``field`` (the flat field), ``outcome`` (str).

    Raises
    ------
    UnreachableError
        When the goal or the start lies outside the workspace.
    ScaraValueError
        For a non-positive spread or height, an obstacle on the goal, other bad arguments.
    SimulationDiverged
        If the run diverges (with the partial result).
    """
    robot = as_robot(robot)
    fld = make_field(goal, obstacles, goal_spread, goal_height)
    run, q, qd, duration = _field_run(robot, fld, damping, start, elbow, q0, qd0, duration, dt, substeps, gravity,
                                      tolerance, local_minimum, payload)
    parts, status, outcome, stop_k, failed_at = run.chunks(q, qd, duration, stop)
    result = _assemble(robot, fld, parts, run.plant, gravity, run.ctrl.name, status, outcome, stop_k, run.dt)
    if failed_at is not None:
        raise SimulationDiverged(f"potential field simulation {status}", failed_at, result)
    return result


def _field_run(robot, fld, damping, start, elbow, q0, qd0, duration, dt, substeps, gravity, tolerance, local_minimum,
               payload):
    """:func:`potential_field`'s arguments checked: its :class:`_FieldRun`, the initial ``q``, ``qd``, ``duration``."""
    check_reachable(fld.goal.position, robot.reach, "goal")
    if gravity not in ("compensated", "felt"):
        raise ScaraValueError(f"gravity must be 'compensated' or 'felt', got {gravity!r}")
    tolerance = real_scalar(tolerance, "tolerance", positive=True, unit="m")
    rule = LocalMinimumRule() if local_minimum is None else local_minimum
    if not isinstance(rule, LocalMinimumRule):
        raise ScaraValueError(f"local_minimum must be a LocalMinimumRule, got {rule!r}")
    q = _start(robot, start, elbow, q0)
    qd = np.zeros(4) if qd0 is None else np.array(qd0, dtype=float)
    if qd.shape != (4,) or not np.all(np.isfinite(qd)):
        raise ScaraValueError(f"qd0 must be 4 finite numbers, got {qd0!r}")
    duration = real_scalar(duration, "duration", positive=True, unit="s")
    dt = real_scalar(dt, "dt", positive=True, high=duration, unit="s")
    substeps = int_index(substeps, "substeps", low=1)
    plant = field_plant(fld, damping, params=robot.params, payload=payload)
    model = plant.true_params if gravity == "compensated" else robot.params.replace(g0=0.0)
    ctrl = gravity_compensation.controller(model)
    return _FieldRun(robot, fld, ctrl, plant, dt, substeps, tolerance, rule), q, qd, duration


@dataclass(frozen=True)
class _FieldRun:
    """One :func:`potential_field` run's fixed pieces: simulated in chunks, each checked for a stop."""

    robot: Scara
    fld: Field
    ctrl: object
    plant: object
    dt: float
    substeps: int
    tolerance: float
    rule: LocalMinimumRule

    def chunks(self, q, qd, duration, stop):
        """Simulate from ``(q, qd)`` chunk by chunk: ``(parts, status, outcome, stop_k, failed_at)``.

        ``parts`` are ``(t0, SimResult)`` pieces, ``stop_k`` the global sample of a stop (or ``None``),
        ``failed_at`` the time of a divergence, s (or ``None``; ``parts[-1]`` then holds the samples before).
        """
        dt = self.dt
        x0 = self.robot.pose(q)
        ref = np.zeros((1, REF_SIZE))
        ref[0, REF_Q : REF_Q + 4] = q  # the controller's q_d: the start (gravity compensation ignores it)
        ref[0, REF_X : REF_X + 4] = (*self.fld.goal.position, x0[2], x0[3])  # x_d: the goal, the start's z, phi
        chunk = min(CHUNK, duration) if stop else duration
        parts, t0, outcome, status, stop_k = [], 0.0, "timeout", "ok", None
        first, carry = 0, 0  # global index of the chunk's first sample; trapped samples in a row before it
        steps_total, steps_chunk, done = max(1, round(duration / dt)), max(1, round(chunk / dt)), 0
        while done < steps_total:  # chunks of whole steps of dt, together round(duration / dt) of them
            n = min(steps_chunk, steps_total - done) + 1
            done += n - 1
            try:
                r = simulate(self.ctrl, self.plant, (np.arange(n) * dt, np.repeat(ref, n, axis=0)), dt=dt,
                             substeps=self.substeps, duration=(n - 1) * dt, q0=q, qd0=qd)
            except SimulationDiverged as err:
                parts.append((t0, err.result))
                status = f"diverged at t = {t0 + err.time:.4f} s" + err.result.status.partition(":")[2]
                return parts, status, outcome, stop_k, t0 + err.time
            parts.append((t0, r))
            q, qd, t0 = r.q[-1].copy(), r.qd[-1].copy(), t0 + r.t[-1]
            if not stop:
                continue
            hit, carry = self.stop_check(r, carry)
            if hit is not None:
                i, outcome, status = hit
                stop_k = first + i
                status = f"stopped at t = {stop_k * dt:.3f} s: " + status
                break
            first += n - 1
        return parts, status, outcome, stop_k, None

    def stop_check(self, r, carry):
        """The first stop in a chunk ``r``: ``((i, outcome, why), carry)`` or ``(None, carry)`` for the next chunk.

        ``carry``: trapped samples in a row before the chunk's first (which is the previous chunk's last:
        checked again, harmlessly).
        """
        rule, tolerance, fld = self.rule, self.tolerance, self.fld
        gtol = rule.gradient * fld.goal.peak_force
        d = _derived(self.robot, fld, r.q, r.qd, r.x)
        at_goal = (d["goal_distance"] < tolerance) & (d["speed"] < SPEED_TOLERANCE)
        trapped = (d["gradient_norm"] < gtol) & (d["speed"] < rule.speed) & (d["goal_distance"] > tolerance)
        run = _run_length(trapped, carry)
        held = run >= round(rule.hold / self.dt)
        hits = [(int(np.argmax(f)), name) for f, name in ((at_goal, "goal"), (held, "local_minimum")) if f.any()]
        if not hits:
            return None, (run[-1] - 1 if trapped[-1] else 0)  # the last sample is the next chunk's first
        i, outcome = min(hits)
        p = r.x[i, :2]
        if outcome == "goal":
            return (i, outcome, f"goal reached (within {tolerance:g} m, at rest)"), 0
        p_min, is_min = stationary_point(fld, p)
        if not (is_min and np.linalg.norm(p_min - p) < tolerance):
            outcome = "flat"
        what = "local minimum" if outcome == "local_minimum" else "flat field (no minimum nearby)"
        why = (f"{what} at ({p[0]:.3f}, {p[1]:.3f}) m, {d['goal_distance'][i]:.3f} m from the goal; the gradient's "
               f"norm ({d['gradient_norm'][i]:.3g} N) and the speed stayed below {gtol:.3g} N and {rule.speed:g} "
               f"m/s for {rule.hold:g} s")
        return (i, outcome, why), 0


def _assemble(robot, fld, parts, plant, gravity, name, status, outcome, stop_k, dt):
    cat = {}
    for key in ("q", "qd", "tau", "x", "x_d", "q_d", "h"):
        arrays = [getattr(p, key)[:-1] for _, p in parts[:-1]] + [getattr(parts[-1][1], key)]
        cat[key] = np.concatenate(arrays)
    m = len(cat["q"]) if stop_k is None else stop_k + 1
    cat = {k: v[:m] for k, v in cat.items()}
    t = np.arange(m) * dt
    heavy = Scara(plant.true_params)
    extras = _derived(robot, fld, cat["q"], cat["qd"], cat["x"])
    extras["potential"] = fld.potential(cat["x"][:, :2])
    extras["kinetic"] = np.reshape(heavy.kinetic_energy(cat["q"], cat["qd"]), m)
    extras["gravity_energy"] = (np.reshape(heavy.potential_energy(cat["q"]), m) if gravity == "felt"
                                else np.zeros(m))
    extras["energy"] = extras["kinetic"] + extras["potential"] + extras["gravity_energy"]
    c = np.array([o.position for o in fld.obstacles]).reshape(-1, 2)
    extras["obstacle_distance"] = np.linalg.norm(cat["x"][:, None, :2] - c[None], axis=2)
    extras["field"] = np.array(fld.as_array())
    extras["damping"] = float(plant.environment_params[0])
    extras["outcome"] = outcome
    return SimResult(t=t, **cat, extras=extras, controller=name, status=status, dt=dt)


def energy_drift(result):
    """Largest change of the total energy over the run relative to its largest kinetic energy, ``max|E - E0| / max T``.

    Parameters
    ----------
    result : SimResult
        From :func:`potential_field` (its ``extras["energy"]`` and ``extras["kinetic"]``).

    Returns
    -------
    float
        ``max|E - E0| / max T``, dimensionless.

    Raises
    ------
    scara.errors.ScaraValueError
        If the run does not move (its kinetic energy stays 0).
    """
    E = result.extras["energy"]
    T = result.extras["kinetic"]
    if not np.max(T) > 0:
        raise ScaraValueError("energy_drift needs a run that moves (its kinetic energy stayed 0)")
    return float(np.max(np.abs(E - E[0])) / np.max(T))


def field_message(result, tolerance=GOAL_TOLERANCE):
    """What a :func:`potential_field` run came to, in words: the goal reached or not, how far, when.

    The goal counts as reached when the end-effector's last sample is within ``tolerance`` of it (the
    test of a run's stop at the goal, without its speed: a run that was not stopped may pass through).
    A run that stopped at a local minimum or a flat field, or that ran out of time, is not at the goal;
    the message then gives the distance left and the reason the run gave (its ``status``).

    Parameters
    ----------
    result : SimResult
        From :func:`potential_field` (its ``t``, ``extras["goal_distance"]``, ``extras["outcome"]``, ``status``).
    tolerance : float
        Distance within which the goal counts as reached, m, > 0 (default
        :data:`scara.potentials.GOAL_TOLERANCE`, the run's own).

    Returns
    -------
    str
        ``"goal reached: 0.004 m from it at t = 7.31 s (tolerance 0.01 m)"`` or ``"goal not reached: 0.930 m
        away at t = 20.00 s (tolerance 0.01 m); time ran out"``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``tolerance`` is not a positive number.
    """
    tolerance = real_scalar(tolerance, "tolerance", positive=True, unit="m")
    d = float(result.extras["goal_distance"][-1])
    t = float(result.t[-1])
    if d < tolerance:
        return f"goal reached: {d:.3f} m from it at t = {t:.2f} s (tolerance {tolerance:g} m)"
    outcome = result.extras.get("outcome")
    why = {"timeout": "time ran out", "goal": "stopped near the goal"}.get(outcome, result.status.partition(": ")[2])
    text = f"goal not reached: {d:.3f} m away at t = {t:.2f} s (tolerance {tolerance:g} m)"
    return text + (f"; {why}" if why else "")


def obstacle_clearance(result):
    """Smallest distance from the end-effector to each obstacle's centre over the run, m, (n_obstacles,).

    Parameters
    ----------
    result : SimResult
        From :func:`potential_field` (its ``extras["obstacle_distance"]``, (N, n_obstacles), m: the
        horizontal distance of the end-effector to each obstacle's centre at every sample).

    Returns
    -------
    (n_obstacles,) ndarray
        Smallest distance to each obstacle's centre, m.
    """
    return result.extras["obstacle_distance"].min(axis=0)


def potential_kinematic(goal=SLALOMS[0]["goal"], obstacles=SLALOMS[0]["obstacles"], method="dls", order=1,
                        goal_spread=None, goal_height=None, start=START, elbow=1, q0=None, duration=10.0, dt=DT,
                        gain=KINEMATIC_GAIN, mass=1.0, damping=0.0, dls_damping=DLS_DAMPING, switch=0.0,
                        robot=None):
    """The kinematic variant: joints moved by ``J^#`` of the field's velocity (or acceleration) command.

    Parameters as :func:`potential_field` and :func:`scara.potentials.run_kinematic` (``method``
    ``"inverse"`` or ``"dls"``, ``order`` 1 or 2, ``gain`` (m/s)/N, ``mass`` kg, ``damping`` N s/m,
    ``dls_damping`` m, ``switch`` m^2).

    Parameters
    ----------
    goal : (x, y) or Goal
        The goal, m, inside the workspace. Default the first slalom's, ``SLALOMS[0]["goal"]``.
    obstacles : sequence
        :class:`~scara.potentials.Obstacle` or ``(x, y[, spread[, height]])`` each (m, m, m, J). Default the first
        slalom's.
    method : {"inverse", "dls"}
        Plain inverse of the analytic Jacobian, or damped least squares. Default ``"dls"``.
    order : {1, 2}
        Gradient flow ``qd = J^# [-k grad U, 0, 0]`` (1) or a point mass in the field (2). Default 1.
    goal_spread, goal_height : float, optional
        The goal's spread (m) and depth (J), default :class:`~scara.potentials.Goal`'s.
    start : (x, y)
        Start of the end-effector, m (at height :data:`START_Z`, yaw 0), ignored when ``q0`` is given.
        Default :data:`START`.
    elbow : {1, -1}
        Arm configuration of the inverse kinematics at ``start``. Default 1.
    q0 : (4,) array, optional
        Initial joints (rad, rad, m, rad), in place of ``start`` and ``elbow``. The run starts at rest.
    duration, dt : float
        Length of the run and step, s. Default 10 s and 1 ms.
    gain : float
        ``k`` of the gradient flow (``order=1``), (m/s)/N, > 0. Default :data:`scara.potentials.KINEMATIC_GAIN`.
    mass : float
        ``m`` of the point mass (``order=2``), kg, > 0. Default 1.
    damping : float
        ``D`` of the point mass (``order=2``), N s/m, >= 0. Default 0.
    dls_damping : float
        ``lambda_0`` of damped least squares, m, > 0 (``method="dls"`` only). Default
        :data:`scara.potentials.DLS_DAMPING`.
    switch : float
        ``w0``, m^2: with ``"dls"``, damp only where the manipulability ``a1 a2 |sin theta2|`` is below
        ``w0``; 0 (default) damps everywhere.
    robot : Scara or ScaraParameters, optional
        Geometry of the arm, its reach and parameters. Default ``Scara()``.

    Returns
    -------
    scara.potentials.KinematicResult

    Raises
    ------
    SingularJacobianError
        When the plain inverse meets a singular Jacobian; with ``time`` and the partial ``result``
        (:mod:`scara.loop`).
    SimulationDiverged
        When the state becomes non-finite; with ``time`` and the partial ``result``.
    """
    robot = as_robot(robot)
    fld = make_field(goal, obstacles, goal_spread, goal_height)
    check_reachable(fld.goal.position, robot.reach, "goal")
    q = _start(robot, start, elbow, q0)
    return run_kinematic(fld, q, robot.P, method=method, order=order, dt=dt, duration=duration, gain=gain,
                         mass=mass, damping=damping, dls_damping=dls_damping, switch=switch)


CHASE_MASS = 10.0
"""Mass of the point the kinematic chase moves, kg (of the order of the arm's mass at the end-effector)."""

CHASE_SWITCH = 0.05
"""Manipulability ``a1 a2 |sin theta2|`` below which the chase's DLS switch damps the inverse, m^2."""

CHASE_MODELS = ("kinematic", "dynamic")

CHASE_MARGIN = 1e-3
"""How far inside the workspace's rims a chased goal beyond them is put back, m."""


class Chase:
    """The robot chasing a goal that moves (the report's phone-driven goal), simulated piece by piece.

    Undamped by default, as in the report: the end-effector behaves as a nonlinear mass-spring system
    and swings around the goal. Each :meth:`step` holds the goal still over a short piece and carries
    the state on to the next.

    Parameters
    ----------
    goal : (x, y)
        First goal, m (kept in the workspace as in :meth:`step`).
    obstacles : sequence
        As in :func:`potential_field`.
    model : {"kinematic", "dynamic"}
        ``"kinematic"``: a point of mass ``mass`` in the field, resolved into joint accelerations by
        the inverse Jacobian or, with ``dls=True``, damped least squares switched on where the
        manipulability falls below ``switch`` (:func:`scara.potentials.run_kinematic`, ``order=2``).
        ``"dynamic"``: the robot itself, pushed through ``J^T`` (:func:`potential_field`'s plant);
        it needs no inverse and ignores ``dls``.
    damping : float
        ``D``, N s/m (default 0).
    dls : bool
        Use the DLS switch (kinematic model).
    mass : float
        Point mass of the kinematic model, kg.
    switch : float
        Manipulability threshold of the DLS switch, m^2.
    goal_spread, goal_height : float, optional
        The goal's Gaussian, default :class:`~scara.potentials.Goal`'s.
    start, elbow, q0 : as in :func:`potential_field`.
    dt : float
        Step, s.
    robot : Scara or ScaraParameters, optional
        The robot chasing (default ``Scara()``); its link lengths set the reach ``(|a1 - a2|, a1 + a2)``.

    Attributes
    ----------
    q, qd : (4,) arrays
        The current state.
    t : float
        Simulated time so far, s.
    message : str
        ``""`` or why the last piece stopped early (a singular or diverging inverse); the state then
        restarts at rest where it stopped.

    Examples
    --------
    >>> c = Chase((0.3, 0.6))
    >>> x = c.step((0.3, 0.6), 0.5)
    >>> x.shape
    (500, 4)
    """

    def __init__(self, goal=(0.3, 0.6), obstacles=(), model="kinematic", damping=0.0, dls=True, mass=CHASE_MASS,
                 switch=CHASE_SWITCH, goal_spread=None, goal_height=None, start=START, elbow=1, q0=None, dt=DT,
                 robot=None):
        if model not in CHASE_MODELS:
            raise ScaraValueError(f"model must be one of {CHASE_MODELS}, got {model!r}")
        self.robot = as_robot(robot)
        damping = real_scalar(damping, "damping", nonnegative=True, unit="N s/m")
        mass = real_scalar(mass, "mass", positive=True, unit="kg")
        switch = real_scalar(switch, "switch", nonnegative=True, unit="m^2")
        self.model, self.damping, self.dls, self.mass, self.switch = model, damping, flag(dls, "dls"), mass, switch
        self.obstacles, self.goal_spread, self.goal_height = obstacles, goal_spread, goal_height
        self.dt = real_scalar(dt, "dt", positive=True, unit="s")
        self.q = _start(self.robot, start, elbow, q0)
        self.field = self._field(goal)
        self.qd = np.zeros(4)
        self.t = 0.0
        self.message = ""
        self.ctrl = gravity_compensation.controller(self.robot.params)

    def _field(self, goal):
        """The field with ``goal`` kept in the workspace: radially onto the annulus
        ``r_min + CHASE_MARGIN <= r <= r_max - CHASE_MARGIN``; a goal on the base axis (``r = 0``) goes
        out along the last goal's direction (the first one along the end-effector's, or ``x`` if that is
        on the axis too), so that the goal stays put while the robot moves."""
        x, y = real_array(goal, "goal", shape=(2,)).tolist()
        r_min, r_max = self.robot.reach
        lo, hi = r_min + CHASE_MARGIN, r_max - CHASE_MARGIN
        r = math.hypot(x, y)
        if not lo <= r <= hi:
            if r > 0.0:
                ux, uy = x / r, y / r
            else:  # no direction of its own: the last goal's, or the end-effector's at the start, or x
                ex, ey = self.field.goal.position if hasattr(self, "field") else self.robot.pose(self.q)[:2]
                e = math.hypot(ex, ey)
                ux, uy = (ex / e, ey / e) if e > 0.0 else (1.0, 0.0)
            r = min(max(r, lo), hi)
            x, y = r * ux, r * uy
        return make_field((x, y), self.obstacles, self.goal_spread, self.goal_height)

    @property
    def goal(self):
        """The goal in use (projected into the workspace), (x, y) m."""
        return self.field.goal.position

    def step(self, goal, duration):
        """Advance ``duration`` s with the goal at ``goal`` (projected into the workspace); returns ``x`` (n, 4).

        ``n = round(duration / dt)`` samples, the first one after the current state; fewer when the
        piece stopped early (see :attr:`message`).

        Parameters
        ----------
        goal : (x, y)
            Goal held over this piece, m, base frame; outside the annulus of the reach ``(r_min, r_max)``
            narrowed by :data:`CHASE_MARGIN` on both rims it is moved radially onto it (:attr:`goal`). It
            replaces the previous goal, with the spread, height and obstacles given at construction.
        duration : float
            Length of the piece, s; at least one step ``dt`` is taken.

        Returns
        -------
        (n, 4) ndarray
            End-effector ``[x, y, z, phi]`` at each step of the chunk, m and rad.
        """
        self.field = self._field(goal)
        n = max(1, int(round(float(duration) / self.dt)))
        self.message = ""
        if self.model == "dynamic":
            plant = field_plant(self.field, self.damping, params=self.robot.params)
            ref = np.zeros((n + 1, 24))
            r = simulate(self.ctrl, plant, (np.arange(n + 1) * self.dt, ref), dt=self.dt, duration=n * self.dt,
                         q0=self.q, qd0=self.qd)
            q, qd, x = r.q[1:], r.qd[1:], r.x[1:]
        else:
            try:
                r = run_kinematic(self.field, self.q, self.robot.P, method="dls" if self.dls else "inverse",
                                  order=2, dt=self.dt, duration=n * self.dt, mass=self.mass, damping=self.damping,
                                  switch=self.switch, qd0=self.qd)
            except (SingularJacobianError, SimulationDiverged) as err:  # the samples before the failure
                r = err.result
                self.message = r.status
            q, qd, x = r.q[1:], r.qd[1:], r.x[1:]
            if self.message:
                if len(q) == 0 or not np.all(np.isfinite(q[-1])):
                    q, qd, x = r.q[-1:], np.zeros((1, 4)), r.x[-1:]
                qd = np.vstack([qd[:-1], np.zeros((1, 4))])
        self.q, self.qd = q[-1].copy(), qd[-1].copy()
        self.t += len(x) * self.dt
        return x


def warm_up():
    """Compile, or load from numba's cache, the field's kernels, its environment and the kinematic planner."""
    potential_field(duration=0.01, stop=False)
    potential_kinematic(duration=0.01)
    potential_kinematic(duration=0.01, order=2, method="inverse")


CHASE_CIRCLE = {"centre": (0.35, 0.35), "radius": 0.25, "period": 10.0}
"""The book's scripted chase: the goal once around this circle (m, m, s), counter-clockwise from its right end."""


def scripted_chase(centre=CHASE_CIRCLE["centre"], radius=CHASE_CIRCLE["radius"], period=CHASE_CIRCLE["period"],
                   laps=1.0, piece=0.04, damping=20.0, model="kinematic", dls=True, robot=None):
    """A :class:`Chase` whose goal a script moves around a circle (the live chase's stand-in on the static page).

    The goal starts at the circle's right end, ``centre + (radius, 0)``, where the robot starts at rest, and
    goes counter-clockwise at a steady ``2 pi radius / period``; as in the live chase it is held still over
    each ``piece`` s, at the point of the circle reached at the end of that piece.

    Parameters
    ----------
    centre : (float, float)
        Centre of the circle, m, base frame.
    radius : float
        Radius of the circle, m, > 0; the whole circle must lie in the workspace's annulus.
    period : float
        Time of one lap, s, > 0.
    laps : float
        Laps to run, > 0.
    piece : float
        Time the goal is held still, s, > 0 (the live chase's timer period).
    damping : float
        ``D``, N s/m, >= 0.
    model : {"kinematic", "dynamic"}
        As in :class:`Chase`.
    dls : bool
        As in :class:`Chase`.
    robot : Scara or ScaraParameters, optional

    Returns
    -------
    dict
        ``t`` (n,) s, the end of each piece; ``goal`` (n, 2) m; ``x`` (n, 4) the end-effector then, m and
        rad; ``q`` (n, 4); ``distance`` (n,) m between the two; ``message`` (n,) strings, :attr:`Chase.message`.

    Raises
    ------
    scara.errors.ScaraValueError
        If a number is out of its range, or the circle leaves the workspace.
    """
    centre = real_array(centre, "centre", shape=(2,))
    radius = real_scalar(radius, "radius", positive=True, unit="m")
    period = real_scalar(period, "period", positive=True, unit="s")
    laps = real_scalar(laps, "laps", positive=True)
    piece = real_scalar(piece, "piece", positive=True, unit="s")
    c = float(np.hypot(*centre))
    chase = Chase(centre + (radius, 0.0), model=model, damping=damping, dls=dls, start=centre + (radius, 0.0),
                  robot=robot)
    r_min, r_max = chase.robot.reach
    if c + radius > r_max - CHASE_MARGIN or c - radius < r_min + CHASE_MARGIN:
        raise ScaraValueError(f"the circle (centre {centre.tolist()} m, radius {radius:g} m) must lie within the "
                              f"workspace's annulus {r_min:g}..{r_max:g} m")
    n = max(1, int(round(laps * period / piece)))
    t = piece * np.arange(1, n + 1)
    angle = 2.0 * np.pi * t / period
    goal = centre + radius * np.column_stack([np.cos(angle), np.sin(angle)])
    x, q, message = np.empty((n, 4)), np.empty((n, 4)), []
    for k in range(n):
        x[k] = chase.step(goal[k], piece)[-1]
        q[k] = chase.q
        message.append(chase.message)
    return {"t": t, "goal": goal, "x": x, "q": q, "distance": np.hypot(*(x[:, :2] - goal).T),
            "message": np.array(message)}
