"""Computed torque (inverse dynamics control) in joint space (Siciliano et al., *Robotics*, section 8.5.2).

.. math::

   \\tau = B(q) \\bigl(\\ddot q_d + K_D (\\dot q_d - \\dot q) + K_P (q_d - q)\\bigr) + C(q, \\dot q)\\,\\dot q + g(q)

with ``B, C, g`` from the model the controller believes. With an exact model, the plant's dynamics
:math:`B \\ddot q + C \\dot q + g = \\tau` become :math:`\\ddot q = \\ddot q_d + K_D \\dot e + K_P e`: the
error ``e = q_d - q`` obeys ``ed' + K_D ed + K_P e = 0`` per joint, decoupled and linear, whatever the configuration.

Default gains (:class:`Gains`): ``K_P = 400 1/s^2``, ``K_D = 40 1/s`` on every joint, i.e. the
characteristic polynomial ``s^2 + 40 s + 400 = (s + 20)^2``: a double closed-loop pole at
``-20 rad/s`` (critically damped, settling in about ``4.7 / 20 = 0.24 s`` to 1 %). At the 1 kHz
sample rate, ``20 rad/s * 1 ms = 0.02``: the zero-order hold's delay (``dt / 2``) barely shifts these
poles, and ``omega_n`` sits 50 times below the sampled-time limit ``min(1 / zeta, 4 zeta) / dt`` = 1000 rad/s
(:mod:`scara.control.sampled_gains`).

With a wrong model, e.g. an unknown payload ``m_p`` on the end-effector, the prismatic joint 3 (whose
inertia ``B_33`` is constant and whose gravity term is ``(m_3 + m_p) g0``) obeys
``(B_33 + m_p) ed' + B_33 (K_D ed + K_P e) = m_p (qdd_d,3 + g0)``: at rest the height error settles at
``e_3 = m_p g0 / (B_33 K_P)`` (about 11.6 mm for 4 kg with the defaults), the offset the robust and
adaptive controllers remove.
"""

from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import _numba_cache  # chooses where numba caches (before anything compiles)
from .. import compiled as _c
from ..loop_interface import LAW_SIG, REF_Q, REF_QD, REF_QDD, Controller
from ._checks import JointPD, check_gains, check_model

__all__ = ["Gains", "controller", "computed_torque_law", "closed_loop_poles", "WORK_SIZE"]

WORK_SIZE = 40
"""Scratch the law needs: ``B`` (16), ``C`` (16), ``g`` (4), the commanded acceleration (4)."""


@dataclass(frozen=True)
class Gains(JointPD):
    """Gains of computed torque, the book's defaults.

    The defaults place the error's poles: ``K_P = omega_n^2`` and ``K_D = 2 zeta omega_n`` with
    ``omega_n = 20 rad/s`` and ``zeta = 1`` give ``400 1/s^2`` and ``40 1/s``, the double pole at ``-20 rad/s``
    (settling to 1 % in ``4.7 / omega_n = 0.24 s``), on every joint alike since the model's inertia is
    cancelled.

    Parameters
    ----------
    K_P : float or 4-tuple
        Proportional gains on ``e = q_d - q``, 1/s^2 (the error dynamics' stiffness), > 0.
    K_D : float or 4-tuple
        Derivative gains on ``ed = qd_d - qd``, 1/s, > 0.
    """

    K_P: object = 400.0
    K_D: object = 40.0


@njit(LAW_SIG, cache=_numba_cache.ENABLED, error_model="numpy")
def computed_torque_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """:math:`\\tau = B (\\ddot q_d + K_D \\dot e + K_P e) + C \\dot q + g`, the believed ``model`` (``LAW_SIG``).

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
    """
    B = work[0:16].reshape((4, 4))
    C = work[16:32].reshape((4, 4))
    g = work[32:36]
    a = work[36:40]
    for i in range(4):
        e = ref[REF_Q + i] - q[i]
        ed = ref[REF_QD + i] - qd[i]
        a[i] = ref[REF_QDD + i] + gains[4 + i] * ed + gains[i] * e
    _c.inverse_dynamics_into(q, qd, a, model, B, C, g, tau)


def closed_loop_poles(gains=None):
    """Poles of ``s^2 + K_D s + K_P`` per joint, (4, 2) complex array, rad/s.

    Parameters
    ----------
    gains : Gains, optional
        Default :class:`Gains`.

    Returns
    -------
    (4, 2) complex ndarray
        The two poles of each joint, rad/s.
    """
    g = (gains or Gains()).as_array()
    return np.array([np.roots([1.0, g[4 + i], g[i]]) for i in range(4)])


def controller(gains=None, model=None):
    """Computed torque ready for :func:`scara.sim.simulate`.

    Parameters
    ----------
    gains : Gains, optional
        Default :class:`Gains` (the book's).
    model : ScaraParameters, optional
        The parameters the controller believes (default the book's robot without payload).

    Returns
    -------
    scara.loop_interface.Controller

    Examples
    --------
    >>> c = controller(Gains(K_P=900.0, K_D=60.0))
    >>> c.gains.tolist()
    [900.0, 900.0, 900.0, 900.0, 60.0, 60.0, 60.0, 60.0]
    """
    gains = check_gains(gains, Gains)
    _, model = check_model(model)
    return Controller(
        name="computed_torque", law=computed_torque_law, gains=gains.as_array(),
        model=model, state0=np.zeros(0), work_size=WORK_SIZE,
    )
