"""Direct force control: an outer force loop around an inner motion loop (report sections 8.2-8.3).

Both schemes use the task-space inverse dynamics of :mod:`scara.control.task_space` (report Eq. 10,
:math:`u = B y + n + J^T h_e`) and close the force loop through the reference ``x_F`` of the inner loop
(Eq. 13, textbook convention: ``f_e`` the force the end-effector exerts on the environment, ``f_d`` the
one wanted, the engine measuring ``h = -h_e``):

.. math::

   x_F = C_F (f_d - f_e).

**Inner position loop** (section 8.2; Siciliano et al., section 9.5.2, Eq. 9.59 ff.):

:math:`y = J_A^{-1} M_d^{-1} (-K_D \\dot x_e + K_P (x_F - x_e) - M_d \\dot J_A \\dot q)`  (the report's Eq. 12 prints
``+K_D xd_e`` and ``J`` for ``Jdot``: see the errata),

so ``M_d xdd_e + K_D xd_e + K_P x_e = K_P x_F``: the end-effector follows ``x_F``. Against a plane of
stiffness ``K_e`` the force along the normal obeys the loop ``L(s) = C_F(s) K_P (K_e + D_e s) /
(M_d s^2 + K_D s + K_P)`` (:func:`normal_loop`): with a pure gain ``C_F = k_F``, ``L(0) = k_F K_e`` is finite and
a force error ``1 / (1 + k_F K_e)`` remains; a PI ``C_F = k_F + k_I / s`` removes it (the report's choice).
The integrator starts at the measured initial pose (``x_F(0) = x_e(0)``), so the robot starts at rest.

**Inner velocity loop** (section 8.3; Siciliano et al., Eq. 9.62 ff.):

:math:`y = J_A^{-1} M_d^{-1} (-K_D \\dot x_e + K_P x_F - M_d \\dot J_A \\dot q)`  (Eq. 14, with ``Jdot`` for ``J``),

so ``M_d xdd_e + K_D xd_e = K_P x_F``: ``x_F`` commands a velocity and the loop ``L(s) = K_F K_P
(K_e + D_e s) / (s (M_d s + K_D))`` already holds an integrator: a pure gain ``C_F = K_F`` gives zero
steady-state force error. That integrator sits in the plant, after where a disturbance enters; an
unmodelled payload (a force ``m_p g0`` at the tip) therefore leaves the error
``m_p g0 M_d / (B_33 K_P K_F)`` (:func:`payload_force_error`), while the PI of the position-loop scheme,
integrating before the disturbance, still removes it.

Along the directions where ``f_d`` and ``f_e`` vanish (the plane's tangent), ``x_F`` stays put: with the
position loop the end-effector holds its initial ``x, y``; with the velocity loop nothing holds it, and any
steady bias of the task acceleration there makes it drift (report footnote 2). The unmodelled payload is
one: through the model's coupling of joint 3 with joints 1 and 2 it biases the task acceleration along
the plate (:func:`payload_task_acceleration`), and the velocity loop drifts at :func:`payload_drift`.

Default gains: the inner loop ``M_d = 10`` kg, ``K_D = 800`` N s/m, ``K_P = 16000`` N/m (a double pole at
-40 rad/s), on every axis. Position loop: the PI placing a triple pole at ``-K_D / (3 M_d) = -26.7`` rad/s
on the default plane (:func:`design_pi`, ``K_e = 5000`` N/m, ``D_e`` neglected): ``k_F = 6.7e-5`` m/N,
``k_I = 2.4e-3`` m/(N s). Velocity loop: ``K_F = 2e-4`` m/N, the double pole ``M_d s^2 + K_D s +
K_F K_P K_e`` at -40 rad/s on that plane (:func:`design_velocity_gain`).
"""

from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import _numba_cache  # first: chooses where numba caches
from ..constants import F_D
from ..errors import ScaraValueError
from ..loop_interface import LAW_SIG, Controller
from ..lti import feedback, step_response, transfer_function
from ..params import ScaraParameters
from ..validate import real_array, real_scalar
from ._checks import check_gains, check_model
from .impedance import contact_axis
from .task_space import CORE_WORK, axis_gains, contact_wrench_A, task_space_torque, task_state

__all__ = [
    "PositionLoopGains", "VelocityLoopGains", "controller", "position_loop_law", "velocity_loop_law",
    "normal_loop", "closed_loop", "closed_loop_poles", "design_pi", "design_velocity_gain",
    "payload_force_error", "payload_task_acceleration", "payload_drift", "predicted_force", "WORK_SIZE", "LOOPS",
]

WORK_SIZE = CORE_WORK + 4
"""Scratch of the laws: the core's and the task acceleration (4)."""

LOOPS = ("position", "velocity")
"""The inner loops of :func:`controller`."""

_INNER = ("M_d", "K_D", "K_P")


@dataclass(frozen=True)
class PositionLoopGains:
    """Force control with inner position loop: inner ``M_d, K_D, K_P`` and the PI ``C_F``, per task axis.

    Parameters
    ----------
    M_d : float or 4-tuple
        Inner-loop inertia, kg (kg m^2), > 0.
    K_D : float or 4-tuple
        Inner-loop damping, N s/m (N m s/rad), > 0.
    K_P : float or 4-tuple
        Inner-loop stiffness, N/m (N m/rad), > 0.
    k_F : float or 4-tuple
        Proportional part of ``C_F``, m/N (rad/(N m)), >= 0.
    k_I : float or 4-tuple
        Integral part of ``C_F``, m/(N s), >= 0 (0: a pure gain, which leaves a force error).
    """

    M_d: object = 10.0
    K_D: object = 800.0
    K_P: object = 16000.0
    k_F: object = 6.7e-5
    k_I: object = 2.4e-3

    def __post_init__(self):
        self.as_array()  # checks every field when built

    def as_array(self):
        """Flat gains ``[M_d, K_D, K_P, k_F, k_I]`` (4 each, 20), validated.

        Returns
        -------
        (20,) ndarray
            ``[M_d, K_D, K_P, k_F, k_I]``, 4 entries each.
        """
        name = type(self).__name__
        inner = [axis_gains(n, getattr(self, n), owner=name) for n in _INNER]
        outer = [axis_gains(n, getattr(self, n), strict=False, owner=name) for n in ("k_F", "k_I")]
        return np.concatenate(inner + outer)


@dataclass(frozen=True)
class VelocityLoopGains:
    """Force control with inner velocity loop: inner ``M_d, K_D, K_P`` and the gain ``C_F = K_F``, per axis.

    Parameters
    ----------
    M_d, K_D, K_P : float or 4-tuple
        As in :class:`PositionLoopGains` (``K_P`` scales ``x_F`` into a force).
    K_F : float or 4-tuple
        ``C_F``, m/N (rad/(N m)), > 0.
    """

    M_d: object = 10.0
    K_D: object = 800.0
    K_P: object = 16000.0
    K_F: object = 2e-4

    def __post_init__(self):
        self.as_array()  # checks every field when built

    def as_array(self):
        """Flat gains ``[M_d, K_D, K_P, K_F]`` (4 each, 16), validated.

        Returns
        -------
        (16,) ndarray
            ``[M_d, K_D, K_P, K_F]``, 4 entries each.
        """
        name = type(self).__name__
        return np.concatenate([axis_gains(n, getattr(self, n), owner=name) for n in (*_INNER, "K_F")])


@njit(LAW_SIG, cache=_numba_cache.ENABLED, error_model="numpy")
def position_loop_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """Force control with inner position loop and PI ``C_F`` (signature ``LAW_SIG``).

    ``gains = [M_d, K_D, K_P, k_F, k_I (4 each), f_d (3)]``; ``state = [started, x_I (4)]`` with
    :math:`x_F = x_I + k_F (f_d - f_e)` and ``x_I`` the integral part, starting at the measured pose.

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
    """
    x, xd = task_state(q, qd, model, work)
    a = work[CORE_WORK : CORE_WORK + 4]
    if state[0] == 0.0:
        for i in range(4):
            state[1 + i] = x[i]
        state[0] = 1.0
    for i in range(4):
        fd = gains[20 + i] if i < 3 else 0.0
        ef = fd - contact_wrench_A(h, i)
        xF = state[1 + i] + gains[12 + i] * ef
        a[i] = (-gains[4 + i] * xd[i] + gains[8 + i] * (xF - x[i])) / gains[i]
        state[1 + i] += gains[16 + i] * ef * dt
    task_space_torque(q, qd, a, h, model, work, tau)


@njit(LAW_SIG, cache=_numba_cache.ENABLED, error_model="numpy")
def velocity_loop_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """Force control with inner velocity loop and ``C_F = K_F`` (signature ``LAW_SIG``).

    ``gains = [M_d, K_D, K_P, K_F (4 each), f_d (3)]``, no state.

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
    """
    _, xd = task_state(q, qd, model, work)
    a = work[CORE_WORK : CORE_WORK + 4]
    for i in range(4):
        fd = gains[16 + i] if i < 3 else 0.0
        xF = gains[12 + i] * (fd - contact_wrench_A(h, i))
        a[i] = (-gains[4 + i] * xd[i] + gains[8 + i] * xF) / gains[i]
    task_space_torque(q, qd, a, h, model, work, tau)


def _force(f_d):
    try:
        f = np.array(f_d, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ScaraValueError(f"f_d must be 3 numbers (N), got {f_d!r}") from None
    if f.shape != (3,) or not np.all(np.isfinite(f)):
        raise ScaraValueError(f"f_d must be 3 finite numbers (N), got {f_d!r}")
    return f


def _model(model):
    return check_model(model)[1]


def _x_i(state_log):
    return {"x_I": state_log[:, 1:5]}


def _loop_gains(loop, gains):
    """``gains`` for the scheme ``loop`` (its class's defaults for ``None``), else :class:`ScaraValueError`."""
    if loop not in LOOPS:
        raise ScaraValueError(f"loop must be one of {LOOPS}, got {loop!r}")
    cls = PositionLoopGains if loop == "position" else VelocityLoopGains
    return check_gains(gains, cls, what=f"force.{cls.__name__} (loop={loop!r})")


def controller(loop="position", gains=None, f_d=F_D, model=None):
    """Direct force control ready for :func:`scara.sim.simulate`.

    Parameters
    ----------
    loop : {"position", "velocity"}
        The inner loop (report sections 8.2 and 8.3).
    gains : PositionLoopGains or VelocityLoopGains, optional
        Default the book's for ``loop``.
    f_d : 3 floats
        Desired force the end-effector exerts on the environment, base frame, N. Default the report's
        ``[0, 0, 40]``. (Whether a plane can produce it is checked where the plane is known:
        :meth:`scara.sim.contact.Plane.check_force`.)
    model : ScaraParameters, optional
        What the controller believes.

    Returns
    -------
    scara.loop_interface.Controller

    Examples
    --------
    >>> c = controller("velocity")
    >>> c.name, c.gains[-3:].tolist()
    ('force_velocity_loop', [0.0, 0.0, 40.0])
    """
    gains = _loop_gains(loop, gains)
    flat = np.concatenate([gains.as_array(), _force(f_d)])
    if loop == "position":
        return Controller(
            name="force_position_loop", law=position_loop_law, gains=flat, model=_model(model),
            state0=np.zeros(5), work_size=WORK_SIZE, extras=_x_i,
        )
    return Controller(
        name="force_velocity_loop", law=velocity_loop_law, gains=flat, model=_model(model), state0=np.zeros(0),
        work_size=WORK_SIZE,
    )


def _axis_values(gains, plane):
    i, Ke, De = contact_axis(plane)
    return Ke, De, gains.as_array()[i::4]


def normal_loop(plane, loop="position", gains=None):
    """Open force loop ``L(s)`` along the plane's normal, from the force error to ``f_e``.

    Parameters
    ----------
    plane : scara.sim.contact.Plane
        The contact (:func:`scara.control.impedance.contact_axis`: its normal, stiffness and damping).
    loop : {"position", "velocity"}
        The inner loop.
    gains : PositionLoopGains or VelocityLoopGains, optional
        Default the book's for ``loop``.

    Returns
    -------
    scipy.signal.TransferFunction
        ``(k_F + k_I / s) K_P (K_e + D_e s) / (M_d s^2 + K_D s + K_P)`` (position loop; the integrator
        dropped when ``k_I = 0``) or ``K_F K_P (K_e + D_e s) / (s (M_d s + K_D))`` (velocity loop).
    """
    num, den = _open_loop(plane, loop, gains)
    return transfer_function(num, den)


def _open_loop(plane, loop, gains):
    """Coefficients ``(num, den)`` of :func:`normal_loop`."""
    gains = _loop_gains(loop, gains)
    Ke, De, v = _axis_values(gains, plane)
    env = np.array([De, Ke])
    if loop == "position":
        M, KD, KP, kF, kI = v
        inner = np.array([M, KD, KP])
        if kI == 0.0:
            return KP * kF * env, inner
        return KP * np.polymul([kF, kI], env), np.polymul([1.0, 0.0], inner)
    M, KD, KP, KF = v
    return KF * KP * env, np.array([M, KD, 0.0])


def closed_loop(plane, loop="position", gains=None):
    """Closed force loop ``f_e / f_d = L / (1 + L)`` along the normal (:func:`normal_loop`).

    Parameters
    ----------
    plane : scara.sim.contact.Plane
        The contact.
    loop : {"position", "velocity"}
        The inner loop.
    gains : PositionLoopGains or VelocityLoopGains, optional
        Default the book's for ``loop``.

    Returns
    -------
    scipy.signal.TransferFunction
        Coinciding poles and zeros cancelled (:func:`scara.lti.feedback`).
    """
    return feedback(*_open_loop(plane, loop, gains))


def closed_loop_poles(plane, loop="position", gains=None):
    """Poles of :func:`closed_loop`, sorted, rad/s.

    Parameters
    ----------
    plane : scara.sim.contact.Plane
        The contact.
    loop : {"position", "velocity"}
        The inner loop.
    gains : PositionLoopGains or VelocityLoopGains, optional
        Default the book's for ``loop``.

    Returns
    -------
    complex array
        Two (velocity loop) or three (position loop) poles.
    """
    return np.sort_complex(np.asarray(closed_loop(plane, loop, gains).poles, dtype=complex))


def _inner_gains(cls, M_d, K_D, K_P):
    d = cls()
    M = float(np.ravel(d.M_d)[0]) if M_d is None else real_scalar(M_d, "M_d", positive=True, unit="kg")
    KD = float(np.ravel(d.K_D)[0]) if K_D is None else real_scalar(K_D, "K_D", positive=True, unit="N s/m")
    KP = float(np.ravel(d.K_P)[0]) if K_P is None else real_scalar(K_P, "K_P", positive=True, unit="N/m")
    return M, KD, KP


def design_pi(plane, pole=None, M_d=None, K_D=None, K_P=None):
    """PI gains ``(k_F, k_I)`` placing a triple closed-loop pole at ``-pole`` along the normal (``D_e`` neglected).

    ``s (M_d s^2 + K_D s + K_P) + K_P K_e (k_F s + k_I) = M_d (s + p)^3`` needs ``p = K_D / (3 M_d)``,
    ``k_F = (3 p^2 M_d / K_P - 1) / K_e`` and ``k_I = p^3 M_d / (K_P K_e)``.

    Parameters
    ----------
    plane : scara.sim.contact.Plane
        The contact; only its stiffness ``K_e`` enters.
    pole : float, optional
        Must be ``K_D / (3 M_d)`` (the default); another value needs another ``K_D``.
    M_d, K_D, K_P : float, optional
        Inner gains along the normal, kg, N s/m, N/m (default :class:`PositionLoopGains`).

    Returns
    -------
    (float, float)
        ``k_F`` (m/N), ``k_I`` (m/(N s)).

    Raises
    ------
    ScaraValueError
        If ``pole`` is not ``K_D / (3 M_d)``, or the triple pole needs a negative ``k_F``.
    """
    _, Ke, _ = contact_axis(plane)
    M, KD, KP = _inner_gains(PositionLoopGains, M_d, K_D, K_P)
    p = KD / (3 * M)
    if pole is not None and abs(real_scalar(pole, "pole", unit="rad/s") - p) > 1e-9 * p:
        raise ScaraValueError(f"pole must be K_D / (3 M_d) = {p:.6g} rad/s for a triple pole, got {pole!r}")
    kF = (3 * p**2 * M / KP - 1.0) / Ke
    if kF < 0:
        raise ScaraValueError(
            f"a triple pole at -{p:.4g} rad/s needs 3 p^2 M_d >= K_P; got K_P = {K_P!r} > {3 * p**2 * M:.6g}"
        )
    return kF, p**3 * M / (KP * Ke)


def design_velocity_gain(plane, pole=None, M_d=None, K_D=None, K_P=None):
    """``K_F`` (m/N) placing the double root of ``M_d s^2 + K_D s + K_F K_P K_e`` at ``-K_D / (2 M_d)``.

    ``D_e`` is neglected (it adds ``K_F K_P D_e`` to the damping).

    Parameters
    ----------
    plane : scara.sim.contact.Plane
        The contact; only its stiffness ``K_e`` enters.
    pole : float, optional
        Must be ``K_D / (2 M_d)`` (the default).
    M_d, K_D, K_P : float, optional
        Inner gains along the normal, kg, N s/m, N/m (default :class:`VelocityLoopGains`).

    Returns
    -------
    float
        ``K_F``, m/N.

    Raises
    ------
    ScaraValueError
        If ``pole`` is not ``K_D / (2 M_d)``.
    """
    _, Ke, _ = contact_axis(plane)
    M, KD, KP = _inner_gains(VelocityLoopGains, M_d, K_D, K_P)
    p = KD / (2 * M)
    if pole is not None and abs(real_scalar(pole, "pole", unit="rad/s") - p) > 1e-9 * p:
        raise ScaraValueError(f"pole must be K_D / (2 M_d) = {p:.6g} rad/s for a double pole, got {pole!r}")
    return p**2 * M / (KP * Ke)


def payload_force_error(payload, gains=None, model=None):
    """Steady-state force error (N) of the velocity-loop scheme with an unmodelled payload on a ceiling.

    At rest the payload's weight ``m_p g0`` is a force the inverse dynamics does not cancel; only the
    force loop pushes against it, through ``B_33 K_P K_F / M_d``: ``f_d - f_e = m_p g0 M_d / (B_33 K_P K_F)``
    along ``z0`` (``B_33`` the believed inertia of the prismatic joint). The position-loop scheme's PI
    makes it zero.

    Parameters
    ----------
    payload : float
        kg.
    gains : VelocityLoopGains, optional
    model : ScaraParameters, optional

    Returns
    -------
    float
        The steady-state force error, N.
    """
    from ..robot import Scara

    gains = VelocityLoopGains() if gains is None else gains
    model = ScaraParameters() if model is None else model
    g = gains.as_array()
    B33 = Scara(model).inertia(np.zeros(4))[2, 2]
    return float(payload) * model.g0 * g[2] / (B33 * g[10] * g[14])


def payload_task_acceleration(q, payload, model=None):
    """Task acceleration the direct schemes' core asks for at rest at ``q`` to hold up an unmodelled payload.

    The payload's weight ``m_p g0`` is a force on joint 3 that the believed model does not cancel. At rest,
    with the plate holding the tip, the core's torque ``B y + n + J^T h_e`` (:mod:`scara.control.task_space`)
    makes up for it only if ``B y = m_p g0 e_3``: the law asks for the joint acceleration
    :math:`y = m_p g_0 B^{-1} e_3`, which never happens. In the model, pushing joint 3 also turns joints 1 and 2
    (``b_13 = b_23 = I_m3 k_r3``, the reaction of the screw's rotor, which turns on the forearm), so ``y``
    is not along joint 3 alone and the task acceleration ``a = J_A y`` the law believes it asks for has
    components along the plate, in ``x``, ``y`` and ``phi``. Those are the ones no force error answers:
    the velocity loop meets them with a steady velocity (:func:`payload_drift`), the position loop with
    the steady offset ``-M_d a / K_P`` of the tip from ``x_F``.

    Parameters
    ----------
    q : (4,) array_like
        Joint positions, rad, rad, m, rad.
    payload : float
        Unmodelled mass at the tip, kg, >= 0.
    model : ScaraParameters, optional
        The parameters the controller believes (default the book's).

    Returns
    -------
    (4,) ndarray
        ``a = [x, y, z, phi]''``, m/s^2 and rad/s^2.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not 4 finite numbers or ``payload`` is not a number >= 0.
    """
    from ..robot import Scara

    q = real_array(q, "q", shape=(4,), unit="rad, rad, m, rad")
    payload = real_scalar(payload, "payload", nonnegative=True, unit="kg")
    model = ScaraParameters() if model is None else model
    robot = Scara(model)
    y = np.linalg.solve(robot.inertia(q), np.array([0.0, 0.0, payload * model.g0, 0.0]))
    return robot.analytic_jacobian(q) @ y


def payload_drift(q, payload, gains=None, model=None):
    """Steady drift of the velocity-loop scheme along a horizontal plate with an unmodelled payload.

    Along the plate ``f_d = f_e = 0``, so the velocity loop's task acceleration there is its damping alone,
    ``-K_D xd / M_d``. To hold the payload it must equal :func:`payload_task_acceleration` ``a`` (nonzero
    along the plate through the screw's rotor coupling), and it does only while the tip moves at
    ``xd = -M_d a / K_D``: a constant drift with no tangential force error. Along the normal (``z``) the
    force loop answers instead, with the error of :func:`payload_force_error`.

    Parameters
    ----------
    q : (4,) array_like
        Joint positions, rad, rad, m, rad.
    payload : float
        Unmodelled mass at the tip, kg, >= 0.
    gains : VelocityLoopGains, optional
        Default the book's.
    model : ScaraParameters, optional
        The parameters the controller believes (default the book's).

    Returns
    -------
    (4,) ndarray
        ``[xd, yd, 0, phid]``, m/s and rad/s (0 along the plate's normal ``z``).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not 4 finite numbers, ``payload`` is not a number >= 0, or a gain is out of range.
    """
    a = payload_task_acceleration(q, payload, model)
    g = (VelocityLoopGains() if gains is None else gains).as_array()
    rate = -g[0:4] * a / g[4:8]
    rate[2] = 0.0
    return rate


def predicted_force(t, plane, loop="position", gains=None, f_d=F_D[2]):
    """The linear prediction of the contact force along the normal after a step ``f_d``, N (N,).

    The step response of :func:`closed_loop`, to lay over a simulation started at rest on the surface.

    Parameters
    ----------
    t : (N,) array
        Times from the step, s, evenly spaced from 0.
    plane : scara.sim.contact.Plane
        The contact.
    loop : {"position", "velocity"}
        The inner loop.
    gains : PositionLoopGains or VelocityLoopGains, optional
        Default the book's for ``loop``.
    f_d : float
        Size of the step, N.

    Returns
    -------
    (N,) float array
        The force the end-effector exerts along the normal, N.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``plane`` lacks a normal, stiffness or damping, ``loop`` is unknown, or ``t`` or ``f_d`` are not finite.
    """
    f_d = real_scalar(f_d, "f_d", unit="N")
    return step_response(closed_loop(plane, loop, gains), t) * f_d
