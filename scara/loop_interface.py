"""The interface of the simulation loop: what plugs into the engine, and how.

The engine (:func:`scara.sim.simulate`) and the things it runs, the control laws of
:mod:`scara.control` and the environments of :mod:`scara.sim`, meet only through what this module
declares: the two numba signatures, the layout of a reference row, the wrench's length and the
:class:`Controller` record. It sits below both :mod:`scara.sim` and :mod:`scara.control` so that
neither imports the other: a controller family needs nothing of the engine to be written, and the
engine needs no controller to run one. It holds declarations only, no algorithm.

**Control laws.** A law is a module-level numba function compiled with the explicit signature
:data:`LAW_SIG` (and ``cache=_numba_cache.ENABLED``, see :mod:`scara._numba_cache`), so that the engine
can take it as a first-class function argument without recompiling in every process::

    @njit(LAW_SIG, cache=_numba_cache.ENABLED)
    def law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
        ...

=========  =========  ==========================================================================
argument   shape      meaning
=========  =========  ==========================================================================
``t``      scalar     sample time, s
``dt``     scalar     controller sample period, s (to integrate internal state)
``q``      (4,)       measured joint positions, rad and m
``qd``     (4,)       measured joint velocities, rad/s and m/s
``ref``    (24,)      reference at this sample, laid out by the ``REF_*`` offsets below
``h``      (6,)       measured wrench on the end-effector, base frame ``[f, mu]``, N and N m
``gains``  (G,)       the controller's flat gains (layout defined by its module)
``model``  (27,)      the parameters the controller believes (:meth:`~scara.ScaraParameters.as_array`)
``state``  (S,)       the controller's internal state, updated in place (may be empty)
``work``   (W,)       scratch space; a law allocates nothing
``tau``    (4,)       output: joint torques and force, N m and N
=========  =========  ==========================================================================

**Environments.** An environment (a compliant plane, a potential field, a constant push...) is a
module-level numba function compiled with the explicit signature :data:`ENV_SIG`::

    @njit(ENV_SIG, cache=_numba_cache.ENABLED)
    def environment(t, q, qd, x, xd, params, h):
        ...

==========  =====  ====================================================================
argument    shape  meaning
==========  =====  ====================================================================
``t``       -      time, s
``q, qd``   (4,)   joint positions and velocities (rad, m; rad/s, m/s)
``x, xd``   (4,)   end-effector ``[x, y, z, phi]`` and its rate (m, rad; m/s, rad/s)
``params``  (P,)   the environment's parameters (stiffness, plane height...), any length
``h``       (6,)   output: wrench the environment exerts on the end-effector, base frame
                   ``[f_x, f_y, f_z, mu_x, mu_y, mu_z]``, N and N m
==========  =====  ====================================================================

The plant applies it as the joint torques ``J(q)^T h`` (geometric Jacobian, base frame) and the
control law measures it as ``h``.

Every array is float64, one-dimensional and C-contiguous.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numba import types

from . import _numba_cache  # noqa: F401 - chooses where numba caches (before anything compiles)

__all__ = [
    "LAW_SIG", "ENV_SIG", "Controller", "accepts_signature", "REF_Q", "REF_QD", "REF_QDD", "REF_X", "REF_XD",
    "REF_XDD", "REF_SIZE", "WRENCH_SIZE",
]

_vec = types.float64[::1]
LAW_SIG = types.void(types.float64, types.float64, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec)
"""numba signature of every control law: ``(t, dt, q, qd, ref, h, gains, model, state, work, tau)``."""

ENV_SIG = types.void(types.float64, _vec, _vec, _vec, _vec, _vec, _vec)
"""numba signature of every environment: ``(t, q, qd, x, xd, params, h)``."""

REF_Q, REF_QD, REF_QDD = 0, 4, 8
"""Offsets of ``q_d``, ``qd_d``, ``qdd_d`` (4 each, joint space) in a reference row."""
REF_X, REF_XD, REF_XDD = 12, 16, 20
"""Offsets of ``x_d``, ``xd_d``, ``xdd_d`` (4 each, task space ``[x, y, z, phi]``) in a reference row."""
REF_SIZE = 24
"""Length of one reference row."""
WRENCH_SIZE = 6
"""Length of the wrench ``h = [f_x, f_y, f_z, mu_x, mu_y, mu_z]``."""


def accepts_signature(function, signature):
    """Whether ``function`` is a numba dispatcher compiled for exactly ``signature`` (a numba signature).

    Parameters
    ----------
    function : object
        Candidate law or environment.
    signature : numba signature
        :data:`LAW_SIG` or :data:`ENV_SIG`.

    Returns
    -------
    bool
        True when one of the dispatcher's compiled signatures has exactly these argument types.
    """
    signatures = getattr(function, "signatures", None)
    if not signatures:
        return False
    return tuple(signature.args) in [tuple(s) for s in signatures]


def _no_extras(state_log):
    """The default ``Controller.extras``: a law with no state to report gives no named arrays.

    Parameters
    ----------
    state_log : ndarray, shape (N, S)
        The controller state logged at every step (unused).

    Returns
    -------
    dict
        Empty.
    """
    return {}


@dataclass(frozen=True)
class Controller:
    """A control law with its data, ready for :func:`scara.sim.simulate`.

    Parameters
    ----------
    name : str
        Short name of the controller family (``"robust"``, ``"adaptive"``...).
    law : numba dispatcher
        The compiled law, signature :data:`LAW_SIG`.
    gains : (G,) float array
        Flat gains in the layout the law reads.
    model : (27,) float array
        Parameters the controller believes, in :meth:`scara.ScaraParameters.as_array` order.
    state0 : (S,) float array
        Initial internal state (S may be 0).
    work_size : int
        Length W of the scratch buffer the law needs.
    extras : callable
        ``extras(state_log) -> dict`` turning the logged state ``(N, S)`` into named arrays of the
        result (e.g. ``{"pi_hat": ...}``).
    """

    name: str
    law: object
    gains: np.ndarray
    model: np.ndarray
    state0: np.ndarray
    work_size: int
    extras: Callable = _no_extras
