"""Free space: the environment of a plant that touches nothing.

Environments plug into the plant through the signature :data:`scara.loop_interface.ENV_SIG` (its
table of arguments is there); the compliant plane is in :mod:`scara.sim.contact`, the potential field
in :mod:`scara.sim.fields`.
"""

from numba import njit

from .. import _numba_cache  # chooses where numba caches (before anything compiles)
from ..loop_interface import ENV_SIG

__all__ = ["no_environment"]


@njit(ENV_SIG, cache=_numba_cache.ENABLED)
def no_environment(t, q, qd, x, xd, params, h):
    """Free space: the wrench is zero.

    Its arguments are every environment's, documented once with
    :data:`scara.loop_interface.ENV_SIG` (the table in :mod:`scara.loop_interface`).
    """
    for i in range(6):
        h[i] = 0.0
