"""Impedance control (report section 8.1, Eqs. 10-11; Siciliano et al., section 9.3).

The law (textbook convention: ``h_e`` the wrench the end-effector exerts on the environment, ``h_A`` its
task-space form ``[f_e, mu_e,z]``; the engine measures ``h = -h_e``):

.. math::

   u = B(q)\\,y + n(q, \\dot q) + J^T(q)\\,h_e,

   y = J_A^{-1} M_d^{-1} \\bigl(M_d \\ddot x_d + K_D \\dot{\\tilde x} + K_P \\tilde x - M_d \\dot J_A \\dot q -
   h_A\\bigr), \\qquad \\tilde x = x_d - x.

With an exact model the end-effector obeys, along each task axis,

.. math::

   M_d \\ddot{\\tilde x} + K_D \\dot{\\tilde x} + K_P \\tilde x = h_A,

a mass ``M_d`` tied to the path by a spring ``K_P`` and a damper ``K_D``, pushed by the contact force.
Against a plane of stiffness ``K_e`` and damping ``D_e`` (normal along a task axis) the contact force
follows a reference ``d`` metres inside the plane as the second-order system (:func:`normal_force_tf`)

.. math::

   \\frac{F(s)}{D(s)} = \\frac{K_P (K_e + D_e s)}{M_d s^2 + (K_D + D_e) s + K_P + K_e},

settling at ``K_P K_e d / (K_P + K_e)`` (the two springs in series).

Default gains (:class:`Gains`): ``M_d = 10`` kg, ``K_D = 150`` N s/m, ``K_P = 1000`` N/m on every axis
(kg m^2, N m s/rad, N m/rad for ``phi``). In free space ``omega_n = 10`` rad/s, ``zeta = 0.75``; on the
default plane (5000 N/m, 20 N s/m) ``omega_n = 24.5`` rad/s, ``zeta = 0.35``: the second-order
behaviour is made visible on purpose, as in the report's video (overshoot about 31 %).
"""

from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import _numba_cache  # first: chooses where numba caches
from ..errors import ScaraValueError
from ..loop_interface import LAW_SIG, REF_X, REF_XD, REF_XDD, Controller
from ..lti import dc_gain, step_info, step_response, transfer_function
from ..validate import real_array, real_scalar
from ._checks import check_gains, check_model
from .task_space import CORE_WORK, axis_gains, contact_wrench_A, task_space_torque, task_state

__all__ = ["Gains", "controller", "impedance_law", "normal_force_tf", "contact_step_info", "normal_axis",
           "contact_axis", "closed_loop_energy", "predicted_contact_force", "WORK_SIZE"]

WORK_SIZE = CORE_WORK + 4
"""Scratch of the law: the core's and the task acceleration (4)."""


@dataclass(frozen=True)
class Gains:
    """Impedance gains, diagonal per task axis ``[x, y, z, phi]``, the book's defaults.

    Parameters
    ----------
    M_d : float or 4-tuple
        Desired (apparent) inertia, kg (kg m^2 for ``phi``), > 0: a zero makes ``M_d`` singular.
    K_D : float or 4-tuple
        Desired damping, N s/m (N m s/rad), > 0.
    K_P : float or 4-tuple
        Desired stiffness, N/m (N m/rad), > 0.
    """

    M_d: object = 10.0
    K_D: object = 150.0
    K_P: object = 1000.0

    def __post_init__(self):
        self.as_array()  # checks every field when built

    def as_array(self):
        """Flat gains ``[M_d (4), K_D (4), K_P (4)]`` (12,), validated.

        Returns
        -------
        (12,) ndarray
            ``[M_d, K_D, K_P]``, 4 entries each.
        """
        return np.concatenate([axis_gains(n, getattr(self, n)) for n in ("M_d", "K_D", "K_P")])


@njit(LAW_SIG, cache=_numba_cache.ENABLED, error_model="numpy")
def impedance_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """Impedance control, Eqs. 10-11 corrected (signature ``LAW_SIG``).

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
    """
    x, xd = task_state(q, qd, model, work)
    a = work[CORE_WORK : CORE_WORK + 4]
    for i in range(4):
        m = gains[i]
        et = ref[REF_X + i] - x[i]
        edt = ref[REF_XD + i] - xd[i]
        a[i] = ref[REF_XDD + i] + (gains[4 + i] * edt + gains[8 + i] * et - contact_wrench_A(h, i)) / m
    task_space_torque(q, qd, a, h, model, work, tau)


def controller(gains=None, model=None):
    """Impedance control ready for :func:`scara.sim.simulate`.

    Parameters
    ----------
    gains : Gains, optional
        Default :class:`Gains`.
    model : ScaraParameters, optional
        What the controller believes (default the book's robot, no payload).

    Returns
    -------
    scara.loop_interface.Controller

    Examples
    --------
    >>> controller(Gains(K_P=500.0)).gains[8:].tolist()
    [500.0, 500.0, 500.0, 500.0]
    """
    gains = check_gains(gains, Gains)
    _, model = check_model(model)
    return Controller(
        name="impedance", law=impedance_law, gains=gains.as_array(), model=model,
        state0=np.zeros(0), work_size=WORK_SIZE,
    )


def normal_axis(plane):
    """Index (0, 1 or 2) of the task axis along the plane's normal; the analysis needs one.

    Parameters
    ----------
    plane : scara.sim.contact.Plane
        Or any object with a unit ``normal`` (3 floats, base frame).

    Returns
    -------
    int
        0, 1 or 2 for ``x0``, ``y0``, ``z0``.

    Raises
    ------
    ScaraValueError
        If the normal is not along ``x0``, ``y0`` or ``z0`` (the axes then couple through the gains).
    """
    try:
        n = real_array(plane.normal, "plane.normal", shape=(3,))
    except AttributeError:
        raise ScaraValueError(f"plane must be a contact plane (e.g. scara.sim.contact.Plane), got {plane!r}") from None
    i = int(np.argmax(np.abs(n)))
    if abs(abs(n[i]) - 1.0) > 1e-12:
        raise ScaraValueError(f"the analysis needs a plane normal along x0, y0 or z0, got {list(plane.normal)}")
    return i


def contact_axis(plane):
    """The plane's normal axis, stiffness and damping: what the linear contact models need of it.

    Parameters
    ----------
    plane : scara.sim.contact.Plane
        Or any object with ``normal`` (3 floats along a base axis), ``stiffness`` (``K_e``, N/m, > 0) and
        ``damping`` (``D_e``, N s/m, >= 0).

    Returns
    -------
    (int, float, float)
        The axis (:func:`normal_axis`), ``K_e`` (N/m), ``D_e`` (N s/m).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``plane`` lacks a unit ``normal`` along a base axis, a ``stiffness`` or a ``damping``.
    """
    i = normal_axis(plane)
    try:
        Ke, De = plane.stiffness, plane.damping
    except AttributeError:
        raise ScaraValueError(f"plane must have a stiffness and a damping (e.g. a Plane), got {plane!r}") from None
    Ke = real_scalar(Ke, "plane.stiffness", positive=True, unit="N/m")
    De = real_scalar(De, "plane.damping", nonnegative=True, unit="N s/m")
    return i, Ke, De


def normal_force_tf(plane, gains=None):
    """Transfer function from the reference's depth in the plane (m) to the contact force (N), in contact.

    Parameters
    ----------
    plane : scara.sim.contact.Plane
        The contact (:func:`contact_axis`: its normal, stiffness and damping).
    gains : Gains, optional
        Default the book's.

    Returns
    -------
    scipy.signal.TransferFunction
        ``K_P (K_e + D_e s) / (M_d s^2 + (K_D + D_e) s + K_P + K_e)`` along the normal
        (see :mod:`scara.lti`).
    """
    i, Ke, De = contact_axis(plane)
    g = (gains or Gains()).as_array()
    M, KD, KP = g[i], g[4 + i], g[8 + i]
    return transfer_function([KP * De, KP * Ke], [M, KD + De, KP + Ke])


def contact_step_info(plane, gains=None, depth=0.01):
    """Second-order prediction of the contact force for a reference ``depth`` m inside the plane.

    Parameters
    ----------
    plane : scara.sim.contact.Plane
        The contact.
    gains : Gains, optional
        Default the book's.
    depth : float
        Depth of the reference inside the plane, m (the step's size).

    Returns
    -------
    dict
        ``final`` (N), ``rise_time`` (10-90 %, s), ``overshoot`` (%), ``peak_time`` (s), ``omega_n``
        (rad/s), ``zeta``, ``poles`` (complex (2,)), measured on the step response
        (:func:`scara.lti.step_info`).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``plane`` lacks a normal, stiffness or damping, or an argument is not a finite number.
    """
    depth = real_scalar(depth, "depth", unit="m")
    tf = normal_force_tf(plane, gains)
    den = np.asarray(tf.den, dtype=float)
    wn = np.sqrt(den[2] / den[0])
    T = np.linspace(0.0, 40.0 / wn, 40001)  # fine enough for the 10-90 % times to 1e-3 / omega_n
    info = step_info(transfer_function(tf.num * depth, tf.den), T, rise_limits=(0.1, 0.9))
    return {
        "final": float(dc_gain(tf) * depth), "rise_time": info["rise_time"], "overshoot": info["overshoot"],
        "peak_time": info["peak_time"], "omega_n": float(wn), "zeta": float(den[1] / (2 * np.sqrt(den[0] * den[2]))),
        "poles": np.roots(den),
    }


def closed_loop_energy(gains, x_d, x, xd, plane=None):
    """Energy stored in the impedance and the plane for a constant reference, J (N,).

    :math:`V = \\dot x^T M_d \\dot x / 2 + \\tilde x^T K_P \\tilde x / 2 + K_e \\delta^2 / 2` (``delta`` > 0 inside the
    plane); with an exact model and a constant ``x_d`` it does not increase (``Vdot = -xd^T K_D xd - D_e delta_dot^2``).

    Parameters
    ----------
    gains : Gains
    x_d : (4,) array
        Constant reference.
    x, xd : (N, 4) arrays
        End-effector pose and rate.
    plane : Plane, optional
        The contact (None: free space).

    Returns
    -------
    (N,) ndarray
        Stored energy at each sample, J.
    """
    g = (gains or Gains()).as_array()
    x = np.asarray(x, dtype=float)
    xd = np.asarray(xd, dtype=float)
    et = np.asarray(x_d, dtype=float) - x
    V = 0.5 * (xd**2 @ g[:4]) + 0.5 * (et**2 @ g[8:])
    if plane is not None:
        delta = np.maximum(plane.penetration(x[:, :3]), 0.0)
        V = V + 0.5 * plane.stiffness * delta**2
    return V


def predicted_contact_force(t, plane, gains=None, depth=0.01):
    """The second-order prediction of the contact force for a reference ``depth`` inside the plane, N (N,).

    Parameters
    ----------
    t : (N,) array
        Times from first contact, s, evenly spaced from 0.
    plane : scara.sim.contact.Plane
        The contact.
    gains : Gains, optional
        Default the book's.
    depth : float
        Depth of the reference inside the plane, m.

    Returns
    -------
    (N,) float array
        The step response of :func:`normal_force_tf` scaled by ``depth``, N.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``plane`` lacks a normal, stiffness or damping, or ``t`` or ``depth`` are not finite.
    """
    depth = real_scalar(depth, "depth", unit="m")
    return step_response(normal_force_tf(plane, gains), t) * depth
