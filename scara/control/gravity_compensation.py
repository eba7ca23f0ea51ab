"""Gravity compensation alone: :math:`\\tau = g(q)` from the model the controller believes.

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
    """:math:`\\tau = g(q)` with the believed ``model`` (signature ``LAW_SIG``).

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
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
