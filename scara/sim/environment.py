"""The environment interface of the plant: a compiled function giving the wrench on the end-effector.

An environment (a compliant plane, a potential field, a constant push...) is a module-level numba
function compiled with the explicit signature :data:`ENV_SIG` (and ``cache=_numba_cache.ENABLED``, see
:mod:`scara._numba_cache`)::

    @njit(ENV_SIG, cache=_numba_cache.ENABLED)
    def environment(t, q, qd, x, xd, params, h):
        ...

=========  =====  ====================================================================
argument   shape  meaning
=========  =====  ====================================================================
``t``      -      time, s
``q, qd``  (4,)   joint positions and velocities (rad, m; rad/s, m/s)
``x, xd``  (4,)   end-effector ``[x, y, z, phi]`` and its rate (m, rad; m/s, rad/s)
``params`` (P,)   the environment's parameters (stiffness, plane height...), any length
``h``      (6,)   output: wrench the environment exerts on the end-effector, base frame
                  ``[f_x, f_y, f_z, mu_x, mu_y, mu_z]``, N and N m
=========  =====  ====================================================================

The plant applies it as the joint torques ``J(q)^T h`` (geometric Jacobian, base frame) and the
control law measures it as ``h`` (see :mod:`scara.control.law`).
"""

from numba import njit, types

from .. import _numba_cache  # chooses where numba caches (before anything compiles)

__all__ = ["ENV_SIG", "no_environment", "accepts_signature"]

_vec = types.float64[::1]
ENV_SIG = types.void(types.float64, _vec, _vec, _vec, _vec, _vec, _vec)
"""numba signature of every environment: ``(t, q, qd, x, xd, params, h)``."""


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


def accepts_signature(function, signature):
    """Whether ``function`` is a numba dispatcher compiled for exactly ``signature`` (a numba signature).

    Parameters
    ----------
    function : object
        Candidate law or environment.
    signature : numba signature
        E.g. :data:`ENV_SIG` or :data:`scara.control.law.LAW_SIG`.

    Returns
    -------
    bool
        True when ``function`` has a compiled specialisation for ``signature``.
    """
    signatures = getattr(function, "signatures", None)
    if not signatures:
        return False
    return tuple(signature.args) in [tuple(s) for s in signatures]
