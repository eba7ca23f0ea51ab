"""Computed torque in operational space: inverse dynamics control of the task coordinates.

The law commands the task acceleration (Siciliano et al., *Robotics*, section 8.6.3;
the inner core is the interaction chapter's, Eq. 9.26 ff.)

``a = xdd_d + K_D (xd_d - xd) + K_P (x_d - x)``,   ``x = [x, y, z, phi]``,

with ``x``, ``xd`` from the model's kinematics at the measured state, and realises it by inverse
dynamics through the analytic Jacobian (:func:`scara.control.task_space.task_space_torque`):

.. math::

   \\tau = B(q) J_A^{-1} (a - \\dot J_A \\dot q) + C(q, \\dot q)\\,\\dot q + g(q) - J^T h.

With an exact model the plant moves as ``xdd = a``: the task error ``xt = x_d - x`` obeys
``xt'' + K_D xt' + K_P xt = 0`` on each task axis, decoupled and linear, whatever the configuration
(as long as ``J_A`` is invertible). The measured wrench ``h`` is compensated, so contact forces do not
disturb it either (in free space ``h = 0``).

Default gains (:class:`Gains`): ``K_P = 400 1/s^2`` and ``K_D = 40 1/s`` on every axis, the joint-space
computed torque's (:mod:`scara.control.computed_torque`): ``s^2 + 40 s + 400 = (s + 20)^2``, a
critically damped double pole at ``-20 rad/s`` per axis.

Singularity. For this arm ``det J_A = a1 a2 sin(theta2)``: at the stretched or folded elbow the task
acceleration cannot be realised. The law stops the run there: when ``|sin(theta2)|`` falls below
:data:`SINGULAR_SIN` it returns NaN torques, and the engine stops with the loop's status code
``STATUS_BAD_TORQUE`` (:class:`scara.errors.SimulationDiverged`, with the time and the samples before),
as the interaction controllers built on the same core do; it never commands the unbounded torques a
near-singular inverse would give.
"""

from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import _numba_cache  # first: chooses where numba caches
from ..loop_interface import LAW_SIG, REF_X, REF_XD, REF_XDD, Controller
from ._checks import check_gains, check_model
from .task_space import CORE_WORK, axis_gains, task_space_torque, task_state

__all__ = ["Gains", "controller", "operational_space_law", "error_poles", "SINGULAR_SIN", "WORK_SIZE"]

WORK_SIZE = CORE_WORK + 4
"""Scratch of the law: the task-space core's and the task acceleration (4)."""

SINGULAR_SIN = 1e-3
"""Smallest ``|sin(theta2)|`` at which the law runs (``|det J_A| = a1 a2 |sin(theta2)|``). ``J_A``'s smallest
singular value shrinks in proportion to ``|sin(theta2)|`` (0.20 ``|sin(theta2)|`` m for the book's arm, a
condition number near 10^4 at the threshold): there a 1 mm task error across the singular direction asks
for some 5 rad of joint motion, far outside the small errors the law's linear error dynamics describe.
The report's path keeps ``|sin(theta2)| >= 0.39``."""


@dataclass(frozen=True)
class Gains:
    """Gains of computed torque in operational space, diagonal per task axis ``[x, y, z, phi]``.

    Parameters
    ----------
    K_P : float or 4-tuple
        Stiffness of the error dynamics per task axis, 1/s^2, > 0.
    K_D : float or 4-tuple
        Damping of the error dynamics per task axis, 1/s, > 0.
    """

    K_P: object = 400.0
    K_D: object = 40.0

    def __post_init__(self):
        self.as_array()  # checks every field when built

    def as_array(self):
        """Flat gains ``[K_P (4), K_D (4)]`` (8,), validated.

        Returns
        -------
        (8,) ndarray
            ``[K_P (1/s^2), K_D (1/s)]``, 4 entries each (``x, y, z, phi``).
        """
        return np.concatenate([axis_gains(n, getattr(self, n)) for n in ("K_P", "K_D")])


@njit(LAW_SIG, cache=_numba_cache.ENABLED, error_model="numpy")
def operational_space_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """``a = xdd_d + K_D (xd_d - xd) + K_P (x_d - x)`` realised by inverse dynamics (signature ``LAW_SIG``).

    NaN torques (the engine then stops) when ``|sin(theta2)| <`` :data:`SINGULAR_SIN`. Its arguments are
    every law's, documented once with :data:`scara.loop_interface.LAW_SIG` (the table in
    :mod:`scara.loop_interface`).
    """
    if not abs(np.sin(q[1])) >= SINGULAR_SIN:  # also catches NaN
        for i in range(4):
            tau[i] = np.nan
        return
    x, xd = task_state(q, qd, model, work)
    a = work[CORE_WORK : CORE_WORK + 4]
    for i in range(4):
        a[i] = ref[REF_XDD + i] + gains[4 + i] * (ref[REF_XD + i] - xd[i]) + gains[i] * (ref[REF_X + i] - x[i])
    task_space_torque(q, qd, a, h, model, work, tau)


def error_poles(gains=None):
    """Poles of ``s^2 + K_D s + K_P`` per task axis ``[x, y, z, phi]``, (4, 2) complex array, rad/s.

    Parameters
    ----------
    gains : Gains, optional
        Default :class:`Gains` (the book's).

    Returns
    -------
    (4, 2) complex ndarray
        The two poles of each task axis' error dynamics, rad/s.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``gains`` is not an operational-space :class:`Gains`.

    Examples
    --------
    >>> error_poles(Gains(K_P=100.0, K_D=20.0))[0].tolist()
    [(-10+0j), (-10+0j)]
    """
    g = check_gains(gains, Gains, "operational_space.Gains").as_array()
    return np.array([np.roots([1.0, g[4 + i], g[i]]) for i in range(4)]).astype(complex)


def controller(gains=None, model=None):
    """Computed torque in operational space ready for :func:`scara.sim.simulate` (task reference ``REF_X..``).

    Parameters
    ----------
    gains : Gains, optional
        Default :class:`Gains` (the book's).
    model : ScaraParameters, optional
        The parameters the controller believes (default the book's robot without payload).

    Returns
    -------
    scara.loop_interface.Controller

    Raises
    ------
    scara.errors.ScaraValueError
        If ``gains`` is not an operational-space :class:`Gains` or ``model`` not a ScaraParameters.

    Examples
    --------
    >>> controller(Gains(K_D=(40.0, 40.0, 60.0, 40.0))).gains[4:].tolist()
    [40.0, 40.0, 60.0, 40.0]
    """
    gains = check_gains(gains, Gains, "operational_space.Gains")
    _, model = check_model(model)
    return Controller(
        name="operational_space", law=operational_space_law, gains=gains.as_array(), model=model,
        state0=np.zeros(0), work_size=WORK_SIZE,
    )
