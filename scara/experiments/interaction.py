"""Interaction experiments (report section 8): impedance, direct force and parallel force/position control.

Every run puts the compliant plane of :class:`scara.sim.contact.Plane` in the workspace (its keywords
``plane_point``, ``plane_normal``, ``K_e``, ``D_e``; None = the default plane, a ceiling 1 cm below the
start of the report's path), runs a controller of :mod:`scara.control` along the report's path and
returns the :class:`~scara.sim.SimResult` with ``extras["f_e"]`` (N, 3): the force the end-effector
exerts on the plane, N (the textbook's ``f_e``, i.e. ``-h[:, :3]``).

Unless ``q0`` is given the robot starts at rest on the plane's surface at the path's first point,
moved along the normal out of the material if the path starts inside it (for the default plane: 1 cm
below the path's start, touching the plane with zero force).
"""

from dataclasses import replace

import numpy as np

from .. import study
from ..constants import DT, F_D, PATH_DURATION
from ..control import force as _force
from ..control import impedance as _impedance
from ..control import parallel as _parallel
from ..errors import ScaraValueError
from ..loop_interface import REF_SIZE, REF_X, REF_XD, REF_XDD
from ..robot import as_robot
from ..sim import Plant, joint_reference, simulate
from ..sim.contact import Plane, plane_environment, point_spring
from ..sim.reference import reference_rows
from ..validate import choice, flag, real_array, real_scalar, sample_count, show

__all__ = [
    "make_plane", "contact_plant", "surface_start", "impedance_control", "force_control",
    "parallel_force_position", "hold_reference", "joint_rates", "contact_force", "projected_reference",
    "TipDrag", "recorded_drag",
]


def make_plane(plane_point=None, plane_normal=None, K_e=None, D_e=None):
    """The plane from keywords, None = :class:`~scara.sim.contact.Plane`'s default.

    Parameters
    ----------
    plane_point : 3 floats, optional
        A point of the surface, m.
    plane_normal : 3 floats, optional
        Normal out of the material.
    K_e : float, optional
        Stiffness, N/m.
    D_e : float, optional
        Damping, N s/m.

    Returns
    -------
    scara.sim.contact.Plane
        The plane.

    Raises
    ------
    scara.errors.ScaraValueError
        If a point, normal, stiffness or damping is not a finite number of its kind (named as the argument).
    """
    for name, value in (("plane_point", plane_point), ("plane_normal", plane_normal)):
        if value is not None:
            real_array(value, name, shape=(3,))
    for name, value in (("K_e", K_e), ("D_e", D_e)):
        if value is not None:
            real_scalar(value, name, positive=name == "K_e", nonnegative=True)
    d = Plane()
    return Plane(
        point=d.point if plane_point is None else plane_point,
        normal=d.normal if plane_normal is None else plane_normal,
        stiffness=d.stiffness if K_e is None else K_e, damping=d.damping if D_e is None else D_e,
    )


def contact_plant(plane, payload=0.0, robot=None):
    """The robot touching ``plane``, a :class:`~scara.sim.Plant`.

    Parameters
    ----------
    plane : scara.sim.contact.Plane
    payload : float
        Mass at the tip the controllers do not know, kg.
    robot : Scara or ScaraParameters, optional
        The robot that moves (default the book's).

    Returns
    -------
    scara.sim.Plant
        The plant with the plane as its environment.
    """
    params = as_robot(robot).params
    return Plant(params=params, payload=payload, environment=plane_environment, environment_params=plane.as_array())


def surface_start(ref, plane, robot=None):
    """Joint positions (4,) at the path's first point, moved out of ``plane`` along its normal if inside.

    Parameters
    ----------
    ref : (N, 24) array
        Reference rows (:func:`scara.sim.joint_reference`).
    plane : scara.sim.contact.Plane
    robot : Scara or ScaraParameters, optional
        The robot (default the book's).

    Returns
    -------
    (4,) ndarray
        Joint positions, rad and m.
    """
    robot = as_robot(robot)
    x0 = np.array(ref[0, REF_X : REF_X + 4], dtype=float)
    depth = float(plane.penetration(x0[:3]))
    if depth > 0:
        x0[:3] += depth * np.asarray(plane.normal)
    return robot.ikine(x0)


def joint_rates(q, xd, robot=None):
    """Joint velocities (4,) giving a task rate at a configuration, ``J_A(q)^-1 xd``.

    Parameters
    ----------
    q : (4,) array
        Joint positions, rad and m.
    xd : 4 floats
        ``[xd, yd, zd, phid]``, m/s and rad/s.
    robot : Scara or ScaraParameters, optional
        The robot (default the book's).

    Returns
    -------
    (4,) ndarray
        Joint velocities, rad/s and m/s.
    """
    robot = as_robot(robot)
    return np.linalg.solve(robot.analytic_jacobian(np.asarray(q, dtype=float)), np.asarray(xd, dtype=float))


def hold_reference(x_d, dt=DT, duration=5.0, robot=None):
    """A constant reference: ``(t, ref)`` for :func:`~scara.sim.simulate`.

    Parameters
    ----------
    x_d : 4 floats
        The pose ``[x, y, z, phi]`` held, m and rad.
    dt, duration : float
        Sample period and length, s (> 0; ``duration`` a whole number of periods).
    robot : Scara or ScaraParameters, optional
        The robot whose inverse kinematics gives ``q_d`` (default the book's).

    Returns
    -------
    t, ref : ndarray
        Times (N,), s, and reference rows (N, 24) holding ``x_d``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``x_d`` is not four finite numbers.
    """
    x_d = real_array(x_d, "x_d", shape=(4,))
    dt = real_scalar(dt, "dt", positive=True, unit="s")
    duration = real_scalar(duration, "duration", positive=True, unit="s")
    n = sample_count(dt, duration) + 1
    t = np.arange(n) * dt
    x = np.tile(x_d, (n, 1))
    z = np.zeros_like(x)
    return t, reference_rows(as_robot(robot), t, x, z, z)


def projected_reference(plane, dt=DT, duration=PATH_DURATION, robot=None):
    """The report's path projected onto the plane's surface: ``(t, ref)`` for :func:`~scara.sim.simulate`.

    Points move along the normal onto the surface, ``p - ((p - p0) . n) n``; velocity and acceleration
    lose their normal components. Along the plane the path is unchanged; along the normal the position
    reference is the undeformed surface, which leaves the depth to the force loop.

    Parameters
    ----------
    plane : scara.sim.contact.Plane
    dt, duration : float
        Sample period and length, s.
    robot : Scara or ScaraParameters, optional
        The robot whose inverse kinematics gives ``q_d`` (default the book's).

    Returns
    -------
    t, ref : ndarray
        Times (N,), s, and reference rows (N, 24).
    """
    robot = as_robot(robot)
    t, ref = joint_reference(dt=dt, duration=duration, robot=robot)
    n = np.asarray(plane.normal)
    x = np.array(ref[:, REF_X : REF_X + 4])
    xd = np.array(ref[:, REF_XD : REF_XD + 4])
    xdd = np.array(ref[:, REF_XDD : REF_XDD + 4])
    x[:, :3] -= ((x[:, :3] - np.asarray(plane.point)) @ n)[:, None] * n
    for a in (xd, xdd):
        a[:, :3] -= (a[:, :3] @ n)[:, None] * n
    return t, reference_rows(robot, t, x, xd, xdd)


def contact_force(result):
    """The force the end-effector exerts on the environment, ``-h[:, :3]``, N (N, 3).

    Parameters
    ----------
    result : SimResult

    Returns
    -------
    (N, 3) ndarray
        The force on the environment, N.
    """
    return -np.asarray(result.h)[:, :3]


def _check_reference(reference):
    """``(t, ref)`` as float arrays of shapes (N,) and (N, 24), else :class:`~scara.errors.ScaraValueError`."""
    if isinstance(reference, (str, bytes)) or not isinstance(reference, (tuple, list)) or len(reference) != 2:
        raise ScaraValueError(
            f"reference must be a pair (t (N,), ref (N, {REF_SIZE})) as joint_reference returns, got {show(reference)}"
        )
    t = real_array(reference[0], "reference[0] (t)", shape=(None,), min_size=2)
    ref = real_array(reference[1], "reference[1] (ref)", shape=(len(t), REF_SIZE))
    return t, ref


def _run(ctrl, plane, payload, dt, duration, reference, q0, qd0, robot):
    if reference is None:
        reference = joint_reference(dt=dt, duration=duration, robot=robot)
    else:
        reference = _check_reference(reference)
    if q0 is None:
        q0 = surface_start(reference[1], plane, robot)
    r = simulate(ctrl, contact_plant(plane, payload, robot), reference=reference, dt=dt, duration=duration, q0=q0,
                 qd0=qd0)
    return replace(r, extras={**r.extras, "f_e": contact_force(r)})


def _pick(cls, **given):
    """Gains of ``cls`` with the given non-None values, the rest its defaults."""
    return cls(**{k: v for k, v in given.items() if v is not None})


def warm_up():
    """The warm-up of a study's workers for these experiments: each contact law run for two samples, which
    compiles their kernels or loads them from numba's cache."""
    for loop in ("position", "velocity"):
        force_control(loop=loop, duration=0.002)
    impedance_control(duration=0.002)


@study.experiment(warm=warm_up)
def impedance_control(M_d=None, K_D=None, K_P=None, plane_point=None, plane_normal=None, K_e=None, D_e=None,
                      payload=0.0, dt=DT, duration=PATH_DURATION, reference=None, q0=None, qd0=None, robot=None):
    """Impedance control along the report's path against the plane (report Fig. 15 and its video).

    Parameters
    ----------
    M_d, K_D, K_P : float or 4-tuple, optional
        Impedance per task axis (kg, N s/m, N/m; default :class:`scara.control.impedance.Gains`).
    plane_point, plane_normal : (3,) array_like, optional
        A point of the plane's surface, m, and its normal (towards the free side); default
        :class:`scara.sim.contact.Plane`'s.
    K_e, D_e : float, optional
        The plane's stiffness, N/m, and damping, N s/m; default :class:`scara.sim.contact.Plane`'s.
    payload : float
        Unmodelled mass at the tip, kg.
    dt, duration : float
        Sample period and length, s.
    reference : (t, ref), optional
        Default the report's path (:func:`scara.sim.joint_reference`).
    q0, qd0 : (4,) arrays, optional
        Initial state (default: at rest on the surface at the path's start).
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's): the controller's model and the plant's robot (the
        ``payload`` is added to the plant only).

    Returns
    -------
    SimResult
        With ``extras["f_e"]`` (N, 3), N.

    Examples
    --------
    >>> r = impedance_control(duration=0.2)
    >>> round(float(r.extras["f_e"][-1, 2]), 1)  # up into the ceiling, N
    8.7
    """
    robot = as_robot(robot)
    plane = make_plane(plane_point, plane_normal, K_e, D_e)
    gains = _pick(_impedance.Gains, M_d=M_d, K_D=K_D, K_P=K_P)
    return _run(_impedance.controller(gains, robot.params), plane, payload, dt, duration, reference, q0, qd0, robot)


@study.experiment(warm=warm_up)
def force_control(loop="position", f_d=F_D, M_d=None, K_D=None, K_P=None, k_F=None, k_I=None,
                  K_F=None, plane_point=None, plane_normal=None, K_e=None, D_e=None, payload=0.0, dt=DT,
                  duration=PATH_DURATION, reference=None, q0=None, qd0=None, check=True, robot=None):
    """Direct force control against the plane, inner position or velocity loop (report Figs. 16-17).

    Parameters
    ----------
    loop : {"position", "velocity"}
    f_d : 3 floats
        Desired force on the plane, N (default the report's ``[0, 0, 40]``); it must push into the plane
        along its normal (:meth:`~scara.sim.contact.Plane.check_force`).
    M_d, K_D, K_P : optional
        Inner loop (default the loop's gains of :mod:`scara.control.force`).
    k_F, k_I : optional
        PI ``C_F`` of the position loop (m/N, m/(N s)); only for ``loop="position"``.
    K_F : optional
        Gain ``C_F`` of the velocity loop (m/N); only for ``loop="velocity"``.
    plane_point, plane_normal : (3,) array_like, optional
        A point of the plane's surface, m, and its normal; default :class:`scara.sim.contact.Plane`'s.
    K_e, D_e : float, optional
        The plane's stiffness, N/m, and damping, N s/m.
    payload : float
        Unmodelled mass at the tip, kg.
    dt, duration : float
        Sample period and length, s.
    reference : (t, ref), optional
        Times (N,) in s and reference rows (N, 24); default the report's path projected onto the plane.
    q0, qd0 : (4,) array_like, optional
        Initial state, rad and m, rad/s and m/s (default: at rest on the surface at the path's start).
    robot : Scara or ScaraParameters, optional
        The robot that moves (default the book's).
    check : bool
        Refuse an ``f_d`` the plane cannot produce (default). ``False`` runs it anyway, to show what a
        force reference along the plane does: nothing resists it there, and the end-effector drifts.

    Returns
    -------
    SimResult
        With ``extras["f_e"]`` (N, 3).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``loop`` is not one of the loops, or a gain of the other loop is given.
    """
    loop = choice(loop, "loop", _force.LOOPS)
    check = flag(check, "check")
    robot = as_robot(robot)
    if loop == "position":
        if K_F is not None:
            raise ScaraValueError(f"K_F = {K_F!r} is the velocity loop's gain; the position loop takes k_F and k_I")
        gains = _pick(_force.PositionLoopGains, M_d=M_d, K_D=K_D, K_P=K_P, k_F=k_F, k_I=k_I)
    else:
        if k_F is not None or k_I is not None:
            raise ScaraValueError(
                f"k_F = {k_F!r}, k_I = {k_I!r} are the position loop's PI; the velocity loop takes K_F"
            )
        gains = _pick(_force.VelocityLoopGains, M_d=M_d, K_D=K_D, K_P=K_P, K_F=K_F)
    plane = make_plane(plane_point, plane_normal, K_e, D_e)
    if check:
        f_d = plane.check_force(f_d)
    ctrl = _force.controller(loop, gains, f_d, model=robot.params)
    return _run(ctrl, plane, payload, dt, duration, reference, q0, qd0, robot)


def parallel_force_position(f_d=F_D, M_d=None, K_D=None, K_P=None, k_F=None, k_I=None,
                            feedforward=False, project=True, plane_point=None, plane_normal=None, K_e=None, D_e=None,
                            payload=0.0, dt=DT, duration=PATH_DURATION, reference=None, q0=None, qd0=None,
                            robot=None):
    """Parallel force/position control: the force along the normal, the path along the plane (Figs. 18-19).

    Parameters
    ----------
    f_d : 3 floats
        Desired force on the plane, N (default ``[0, 0, 40]``), checked against the plane.
    M_d, K_D, K_P, k_F, k_I : optional
        Default :class:`scara.control.force.PositionLoopGains`.
    feedforward : bool
        Add the path's velocity and acceleration (beyond the textbook law).
    project : bool
        Project the path onto the plane (:func:`projected_reference`, default): the position loop then
        asks nothing along the normal that the force loop has to fight. False keeps the path as planned,
        whose climb of 13.7 cm into the default plane the integral action has to absorb (force errors of
        about 20 N while it climbs). Ignored when ``reference`` is given.
    plane_point, plane_normal : (3,) array_like, optional
        A point of the plane's surface, m, and its normal; default :class:`scara.sim.contact.Plane`'s.
    K_e, D_e : float, optional
        The plane's stiffness, N/m, and damping, N s/m.
    payload : float
        Unmodelled mass at the tip, kg.
    dt, duration : float
        Sample period and length, s.
    reference : (t, ref), optional
        Times (N,) in s and reference rows (N, 24); default the report's path projected onto the plane.
    q0, qd0 : (4,) array_like, optional
        Initial state, rad and m, rad/s and m/s (default: at rest on the surface at the path's start).
    robot : Scara or ScaraParameters, optional
        The robot that moves (default the book's).

    Returns
    -------
    SimResult
        With ``extras["f_e"]`` (N, 3) and ``extras["x_I"]`` (N, 4).

    Raises
    ------
    scara.errors.ScaraValueError
        If a gain, the plane, the reference or the initial state is invalid, before running.
    """
    robot = as_robot(robot)
    project = flag(project, "project")
    plane = make_plane(plane_point, plane_normal, K_e, D_e)
    f_d = plane.check_force(f_d)
    gains = _parallel.Gains(_pick(_force.PositionLoopGains, M_d=M_d, K_D=K_D, K_P=K_P, k_F=k_F, k_I=k_I))
    ctrl = _parallel.controller(gains, f_d, model=robot.params, feedforward=feedforward)
    if reference is None and project:
        reference = projected_reference(plane, dt, duration, robot)
    return _run(ctrl, plane, payload, dt, duration, reference, q0, qd0, robot)


class TipDrag:
    """Drag the end-effector of the robot under impedance control, a short chunk of simulation at a time.

    A hand at the point ``target`` pulls the tip through a virtual spring (:func:`scara.sim.contact.point_spring`,
    stiffness ``spring``, force capped at ``max_force``) while the impedance controller holds the rest pose
    ``rest``: the tip settles where the two springs balance, ``(K_s p + K_P x_rest) / (K_s + K_P)`` along each
    axis, with the transient of ``M_d s^2 + K_D s + K_P + K_s``. Each :meth:`step` runs the engine for
    ``chunk`` seconds from the state where the last one stopped (the law has no internal state, so chunks
    add up exactly to one long run).

    Parameters
    ----------
    M_d, K_D, K_P : float or 4-tuple, optional
        Impedance (default :class:`scara.control.impedance.Gains`); :meth:`set_gains` changes them.
    spring : float
        ``K_s``, N/m, > 0.
    max_force : float
        Cap of the spring's force, N, > 0.
    dt, chunk : float
        Sample period and length of one step, s.
    rest : 4 floats, optional
        Rest pose ``[x, y, z, phi]`` (default the start of the report's path).
    robot : Scara or ScaraParameters, optional
        The robot dragged (default the book's): the controller's model and the plant's robot.

    Examples
    --------
    >>> drag = TipDrag()
    >>> for _ in range(25):
    ...     _ = drag.step((0.8, 0.4))
    >>> drag.tip[:2].round(3).tolist()  # 2/3 of the way to the hand
    [0.789, 0.455]
    """

    REACH = (0.15, 0.92)
    """Annulus (m) the hand's point is kept in, inside the workspace and away from its singular rims."""

    def __init__(self, M_d=None, K_D=None, K_P=None, spring=2000.0, max_force=150.0, dt=DT, chunk=0.04,
                 rest=None, robot=None):
        self.spring = real_scalar(spring, "spring", positive=True, unit="N/m")
        self.max_force = real_scalar(max_force, "max_force", positive=True, unit="N")
        self.dt = real_scalar(dt, "dt", positive=True, unit="s")
        chunk = real_scalar(chunk, "chunk", positive=True, unit="s")
        self._robot = as_robot(robot)
        if rest is None:
            rest = joint_reference(dt=dt, duration=10 * dt, robot=self._robot)[1][0, REF_X : REF_X + 4]
        self.rest = real_array(rest, "rest", shape=(4,)).copy()
        self._ref = hold_reference(self.rest, dt, chunk, self._robot)
        self.chunk = float(self._ref[0][-1])
        self._gains = _impedance.Gains()
        self.set_gains(M_d, K_D, K_P)
        self.reset()

    def reset(self):
        """Back to rest, at rest, at ``t = 0``."""
        self.q = self._robot.ikine(self.rest)
        self.qd = np.zeros(4)
        self.t = 0.0
        self.target = None

    def set_gains(self, M_d=None, K_D=None, K_P=None):
        """Change the impedance; takes effect at the next :meth:`step`.

        Parameters
        ----------
        M_d, K_D, K_P : float or 4-tuple, optional
            New values (kg, N s/m, N/m); None keeps the current one.
        """
        g = self._gains
        self._gains = _impedance.Gains(
            M_d=g.M_d if M_d is None else M_d, K_D=g.K_D if K_D is None else K_D, K_P=g.K_P if K_P is None else K_P
        )
        self._controller = _impedance.controller(self._gains, self._robot.params)

    @property
    def gains(self):
        """The current :class:`scara.control.impedance.Gains`."""
        return self._gains

    @property
    def tip(self):
        """Current end-effector pose ``[x, y, z, phi]`` (4,), m and rad."""
        return self._robot.pose(self.q)

    def clip(self, target):
        """The hand's point (3,), its horizontal distance kept in :attr:`REACH`.

        Parameters
        ----------
        target : 2 or 3 floats
            ``(x, y)`` (at the rest height) or ``(x, y, z)``, m.

        Returns
        -------
        (3,) ndarray
            The hand's point, m, its horizontal distance within :attr:`REACH`.

        Raises
        ------
        scara.errors.ScaraValueError
            If ``target`` is not 2 or 3 finite numbers.
        """
        p = np.array(target, dtype=float).reshape(-1)
        if p.shape not in ((2,), (3,)) or not np.all(np.isfinite(p)):
            raise ScaraValueError(f"target must be 2 or 3 finite numbers (m), got {target!r}")
        p = np.append(p, self.rest[2]) if p.shape == (2,) else p
        r = float(np.hypot(p[0], p[1]))
        lo, hi = self.REACH
        if r < lo:
            p[:2] = (p[:2] / r * lo) if r > 0 else (lo, 0.0)
        elif r > hi:
            p[:2] *= hi / r
        return p

    def step(self, target=None, duration=None):
        """Simulate one chunk with the hand at ``target``; returns its :class:`~scara.sim.SimResult` (times from ``t``).

        Parameters
        ----------
        target : 2 or 3 floats, optional
            The hand's point (m, :meth:`clip`); None releases the tip.
        duration : float, optional
            Length of this chunk, s (default ``chunk``), rounded to a whole number of samples ``dt``
            (at least one): a live figure passes the wall-clock time since its last tick.

        Returns
        -------
        scara.sim.SimResult
            The chunk's run, times continuing from ``t``.

        Raises
        ------
        scara.errors.ScaraValueError
            If ``duration`` is not a positive number of seconds, or ``target`` not 2 or 3 numbers.
        scara.errors.SimulationDiverged
            If the chunk diverges (too stiff a band for the impedance), with the partial run.
        """
        if duration is not None:
            duration = real_scalar(duration, "duration", positive=True, unit="s")
            duration = max(1, round(duration / self.dt)) * self.dt
        if duration is not None and abs(duration - self.chunk) > 1e-12:
            reference = hold_reference(self.rest, self.dt, duration, self._robot)
        else:
            reference = self._ref
        self.target = None if target is None else self.clip(target)
        p = np.zeros(5) if self.target is None else np.r_[self.target, self.spring, self.max_force]
        plant = Plant(params=self._robot.params, environment=point_spring, environment_params=p)
        r = simulate(self._controller, plant, reference=reference, dt=self.dt, duration=float(reference[0][-1]),
                     q0=self.q, qd0=self.qd)
        self.q = r.q[-1].copy()
        self.qd = r.qd[-1].copy()
        t0 = self.t
        self.t += float(r.t[-1])
        return replace(r, t=r.t + t0)


def recorded_drag(times=None, points=None, drag=None, release=1.0):
    """Replay a recorded hand path through :class:`TipDrag`: the static page's drag animation.

    Parameters
    ----------
    times : (K,) array, optional
        Times of the recorded points, s, increasing; default a scripted 4 s drag (out, round, and back).
    points : (K, 2) array, optional
        The hand's ``x, y`` at those times, m.
    drag : TipDrag, optional
        Default ``TipDrag()``.
    release : float
        Seconds simulated after the last point with the hand released, s.

    Returns
    -------
    dict
        ``t`` (N,), ``x`` (N, 4) tip pose, ``q`` (N, 4), ``hand`` (N, 3) the hand's point (NaN when released),
        ``f`` (N, 3) the spring's force on the tip.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``times`` is not increasing (K,) or ``points`` not (K, 2).
    """
    drag = TipDrag() if drag is None else drag
    if times is None:
        s = np.linspace(0.0, 1.0, 81)
        ang = 2 * np.pi * s
        points = drag.rest[:2] + 0.12 * np.c_[np.cos(ang) - 1.0, np.sin(ang)] * np.sin(np.pi * s)[:, None] ** 0.5
        times = 4.0 * s
    times = np.asarray(times, dtype=float)
    points = np.asarray(points, dtype=float)
    if times.ndim != 1 or points.shape != (len(times), 2) or np.any(np.diff(times) <= 0):
        raise ScaraValueError("times must be increasing (K,) and points (K, 2) in m")
    out = {k: [] for k in ("t", "x", "q", "hand", "f")}
    spans = [(points[k], times[k + 1] - times[k]) for k in range(len(times) - 1)] + [(None, release)]
    for target, span in spans:
        n = max(1, int(round(span / drag.chunk)))
        for _ in range(n):
            r = drag.step(target, duration=max(1, round(span / n / drag.dt)) * drag.dt)
            out["t"].append(r.t[:-1])
            out["x"].append(r.x[:-1])
            out["q"].append(r.q[:-1])
            m = len(r.t) - 1
            out["hand"].append(np.full((m, 3), np.nan) if drag.target is None else np.tile(drag.target, (m, 1)))
            out["f"].append(r.h[:-1, :3])
    return {k: np.concatenate(v) for k, v in out.items()}
