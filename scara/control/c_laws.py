"""The C control laws of ``scara/c/scara_laws.h``, one step at a time from Python.

Every numba law of :mod:`scara.control` has a C twin in the library ``libscara`` (built by
``make -C scara/c``, reached through :mod:`scara.native`): the same operations in the same order, with
the same gains, state and scratch layouts, so that its torque and its updated state equal the numba
law's to round-off. :data:`LAWS` maps each numba law to the name of its C function
(``scara_<name>_law``); :func:`step` runs one sample of the C law of a
:class:`~scara.loop_interface.Controller`.

The C side checks one thing only, that every input is finite (it returns ``SCARA_ERR_NOT_FINITE``
and leaves the torque and the state untouched otherwise); sizes, shapes and types are this module's
job: :func:`step` checks every argument (:mod:`scara.validate`) before the call, so a bad one raises
:class:`~scara.errors.ScaraValueError` naming it, never reaches C.

Examples
--------
>>> import numpy as np
>>> from scara.control import computed_torque
>>> c = computed_torque.controller()
>>> c_law_name(c)
'computed_torque'
>>> z = np.zeros
>>> tau, state, status = step(c, 0.0, z(4), z(4), z(24), z(6), c.state0)
>>> status, round(float(tau[2]), 6)  # at rest: the weight on joint 3, N
(0, 63.765)
"""

import ctypes

import numpy as np

from .. import native
from ..constants import DT
from ..errors import ScaraValueError
from ..loop_interface import REF_SIZE, WRENCH_SIZE, Controller
from ..validate import real_array, real_scalar
from . import (
    adaptive,
    computed_torque,
    force,
    gravity_compensation,
    impedance,
    operational_space,
    parallel,
    pd_gravity,
    robust,
)

__all__ = ["LAWS", "SIZES", "LAW_ARGTYPES", "c_law_name", "has_c_law", "c_function", "step"]

LAWS = {
    gravity_compensation.gravity_compensation_law: "gravity_compensation",
    pd_gravity.pd_gravity_law: "pd_gravity",
    computed_torque.computed_torque_law: "computed_torque",
    operational_space.operational_space_law: "operational_space",
    robust.robust_law: "robust",
    adaptive.adaptive_law_base: "adaptive_base",
    adaptive.adaptive_law_full: "adaptive_full",
    impedance.impedance_law: "impedance",
    force.position_loop_law: "position_loop",
    force.velocity_loop_law: "velocity_loop",
    parallel.parallel_law: "parallel",
}
"""Each numba law of :mod:`scara.control` -> the name of its C law (``scara_<name>_law``).

:meta hide-value:
"""

_N_BASE, _N_FULL = adaptive.PARAMETERS["base"], adaptive.PARAMETERS["full"]
SIZES = {
    "gravity_compensation": (0, 0, gravity_compensation.WORK_SIZE),
    "pd_gravity": (8, 0, pd_gravity.WORK_SIZE),
    "computed_torque": (8, 0, computed_torque.WORK_SIZE),
    "operational_space": (8, 0, operational_space.WORK_SIZE),
    "robust": (robust.GAINS_SIZE, 0, robust.WORK_SIZE),
    "adaptive_base": (8 + _N_BASE, _N_BASE, 4 * _N_BASE + 12),
    "adaptive_full": (8 + _N_FULL, _N_FULL, 4 * _N_FULL + 12),
    "impedance": (12, 0, impedance.WORK_SIZE),
    "position_loop": (23, 5, force.WORK_SIZE),
    "velocity_loop": (19, 0, force.WORK_SIZE),
    "parallel": (24, 4, parallel.WORK_SIZE),
}
"""``(gains, state, work)`` lengths of each C law, the numba modules' sizes (``SCARA_<NAME>_N_GAINS``,
``_N_STATE``, ``_N_WORK`` in ``scara_laws.h``; a test reads the header and compares)."""

LAW_ARGTYPES = (ctypes.c_double, ctypes.c_double) + (native.DOUBLE_P,) * 9
"""The ctypes argument types of every C law, ``(t, dt, q, qd, ref, h, gains, model, state, work, tau)``, two
``c_double`` and nine ``double *``.

:meta hide-value:
"""

for _name in SIZES:
    native.declare(f"scara_{_name}_law", LAW_ARGTYPES, ctypes.c_int)
del _name

LAW_POINTER = ctypes.CFUNCTYPE(ctypes.c_int, *LAW_ARGTYPES)
"""The ctypes type of a pointer to a C law (``scara_bench_law``'s first argument).

:meta hide-value:
"""

native.declare("scara_bench_law", (LAW_POINTER, ctypes.c_int64, ctypes.c_int64, ctypes.c_double)
               + (native.DOUBLE_P,) * 11, ctypes.c_int)
native.declare("scara_bench_clock_ns", (), ctypes.c_int64)


def c_law_name(controller):
    """The name of the C law of ``controller`` (its numba law's name without ``_law``).

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        A controller of :mod:`scara.control` (a family's ``controller()`` factory builds one).

    Returns
    -------
    str
        E.g. ``"computed_torque"``: the C function is ``scara_computed_torque_law``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``controller`` is not a Controller or its law has no C twin.
    """
    if not isinstance(controller, Controller):
        raise ScaraValueError(f"controller must be a scara.loop_interface.Controller, got {type(controller).__name__}")
    try:
        return LAWS[controller.law]
    except (KeyError, TypeError):
        raise ScaraValueError(
            f"controller {controller.name!r} has no C law: its law {controller.law!r} is none of scara.control's"
        ) from None


def has_c_law(controller):
    """Whether ``controller``'s law has a C twin in ``scara_laws.h``.

    Parameters
    ----------
    controller : object
        Anything; a :class:`~scara.loop_interface.Controller` of :mod:`scara.control` gives True.

    Returns
    -------
    bool
        True when :func:`c_law_name` would answer.
    """
    try:
        c_law_name(controller)
    except ScaraValueError:
        return False
    return True


def c_function(name):
    """The ctypes function ``scara_<name>_law`` of the C library (built on first use, see :mod:`scara.native`).

    Parameters
    ----------
    name : str
        One of the values of :data:`LAWS`.

    Returns
    -------
    ctypes function
        With its argument and result types declared (:data:`LAW_ARGTYPES`, returning the status ``int``).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``name`` is not a C law.
    scara.native.NativeLibraryError
        If the library is not built or older than its sources (run ``make native``).
    """
    if name not in SIZES:
        raise ScaraValueError(f"name must be one of {tuple(SIZES)}, got {name!r}")
    return native.function(f"scara_{name}_law")


def _vector(value, name, size):
    return np.ascontiguousarray(real_array(value, name, shape=(size,)), dtype=float)


def _pointer(a):
    return a.ctypes.data_as(native.DOUBLE_P) if a.size else None


def step(controller, t, q, qd, ref, h, state, dt=DT):
    """One sample of the C law of ``controller``: ``(tau, new_state, status)``.

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        A controller of :mod:`scara.control` (:func:`has_c_law`); its ``gains`` and ``model`` are passed.
    t : float
        Sample time, s.
    q, qd : (4,) array_like
        Measured joint positions (rad, m) and velocities (rad/s, m/s).
    ref : (24,) array_like
        Reference row (layout of the ``REF_*`` offsets of :mod:`scara.loop_interface`).
    h : (6,) array_like
        Measured wrench on the end-effector, base frame ``[f, mu]``, N and N m.
    state : (S,) array_like
        The law's internal state before the sample (``controller.state0`` at the start); not modified.
    dt : float
        Controller sample period, s (> 0). Default ``scara.constants.DT`` (1 ms).

    Returns
    -------
    tau : (4,) ndarray
        Joint torques and the force of joint 3, N m and N (NaN on ``SCARA_ERR_SINGULAR``).
    new_state : (S,) ndarray
        The state after the sample.
    status : int
        ``SCARA_OK`` (0), or ``SCARA_ERR_SINGULAR`` (3) when a task-space law meets a singular ``J_A``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``controller`` has no C law, or an argument is not finite, is a bool or a string, or has the
        wrong shape for the law (the message names it).
    scara.native.NativeLibraryError
        If the library is not built or older than its sources (run ``make native``).
    """
    name = c_law_name(controller)
    n_gains, n_state, n_work = SIZES[name]
    gains = _vector(controller.gains, "controller.gains", n_gains)
    model = _vector(controller.model, "controller.model", native.N_PARAMS)
    t = real_scalar(t, "t", unit="s")
    dt = real_scalar(dt, "dt", positive=True, unit="s")
    q = _vector(q, "q", 4)
    qd = _vector(qd, "qd", 4)
    ref = _vector(ref, "ref", REF_SIZE)
    h = _vector(h, "h", WRENCH_SIZE)
    new_state = np.array(_vector(state, "state", n_state))
    work = np.zeros(n_work)
    tau = np.zeros(4)
    status = c_function(name)(t, dt, _pointer(q), _pointer(qd), _pointer(ref), _pointer(h), _pointer(gains),
                              _pointer(model), _pointer(new_state), _pointer(work), _pointer(tau))
    return tau, new_state, int(status)
