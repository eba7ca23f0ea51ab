"""Gravity compensation alone: ``tau = g(q)`` from the model the controller believes.

No feedback: with an exact model the controller cancels gravity and the robot moves only under the
other forces acting on it (a potential field, a push), as if it floated. For this SCARA gravity acts
on the vertical joint only, ``g = (0, 0, m g0, 0)`` with ``m`` the mass carried by joint 3, and does
not depend on ``q``: the torque the engine holds over a sample is exact.

A controller believing ``g0 = 0`` (``model=ScaraParameters().replace(g0=0.0)``) commands zero torque:
the robot then feels gravity.
"""

import numpy as np
from numba import njit

from .. import _numba_cache  # first: chooses where numba caches
from .. import compiled as _c
from ..loop_interface import LAW_SIG, Controller
from ._checks import check_model

__all__ = ["controller", "gravity_compensation_law", "WORK_SIZE"]

WORK_SIZE = 0
"""Scratch the law needs: none (it writes ``g`` straight into ``tau``)."""


@njit(LAW_SIG, cache=_numba_cache.ENABLED, error_model="numpy")
def gravity_compensation_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """``tau = g(q)`` with the believed ``model`` (signature ``LAW_SIG``).

    Parameters
    ----------
    t : float
        Sample time, s.
    dt : float
        Controller sample period, s (integrates the internal state).
    q, qd : (4,) ndarray
        Measured joint positions (rad, m) and velocities (rad/s, m/s).
    ref : (24,) ndarray
        Reference at this sample, laid out by the ``REF_*`` offsets of :mod:`scara.loop_interface`.
    h : (6,) ndarray
        Measured wrench on the end-effector, base frame ``[f, mu]``, N and N m.
    gains : (G,) ndarray
        The flat gains, ``Gains.as_array()`` of this module.
    model : (27,) ndarray
        The parameters the controller believes, :meth:`scara.ScaraParameters.as_array`.
    state : (S,) ndarray
        Internal state, updated in place (may be empty).
    work : (W,) ndarray
        Scratch space.
    tau : (4,) ndarray
        Output: joint torques and force, N m and N, written in place.
    """
    _c.gravity(q, model, tau)


def controller(model=None):
    """Gravity compensation ready for :func:`scara.sim.simulate` (no gains).

    Parameters
    ----------
    model : ScaraParameters, optional
        The parameters whose gravity is cancelled (default the book's robot without payload).

    Returns
    -------
    scara.loop_interface.Controller
    """
    _, model = check_model(model)
    return Controller(
        name="gravity_compensation", law=gravity_compensation_law, gains=np.zeros(0),
        model=model, state0=np.zeros(0), work_size=WORK_SIZE,
    )
