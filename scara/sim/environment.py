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

    Parameters
    ----------
    t : float
        Time, s.
    q, qd : (4,) ndarray
        Joint positions (rad, m) and velocities (rad/s, m/s).
    x, xd : (4,) ndarray
        End-effector ``[x, y, z, phi]`` (m, rad) and its rate (m/s, rad/s).
    params : (P,) ndarray
        The environment's parameters (layout defined by its module).
    h : (6,) ndarray
        Output: the wrench on the end-effector, base frame ``[f_x, f_y, f_z, mu_x, mu_y, mu_z]``, N and N m,
        written in place.
    """
    for i in range(6):
        h[i] = 0.0
