"""The C library in the loop: the C law inside the numba engine, and the whole closed loop in C.

Two ways to run a controller's C law (``scara/c/scara_laws.h``) instead of its numba law:

* :func:`c_controller` gives the same :class:`~scara.loop_interface.Controller` with its law replaced
  by a numba function of :data:`~scara.loop_interface.LAW_SIG` that calls the C law through
  ``ctypes`` (its arrays passed as pointers), so :func:`scara.sim.simulate` runs the C law inside the
  numba engine unchanged. That function holds the address of the C function, which is only known once
  the library is loaded: it cannot be cached by numba and compiles once per process and law (0.2-0.5 s
  each on the book's machine, ``benchmarks/bench_c_loop.py``), on the first :func:`c_controller` of that law.
* :func:`simulate_c` runs the whole loop in C (``scara/c/scara_sim.h``): the generated plant, RK4, the
  C law and the C version of the plant's environment, checked like :func:`~scara.sim.simulate`
  (the same checks, the same :class:`~scara.sim.SimResult`, the same failures).

Both mirror the numba engine step for step, so their runs equal its run to rounding (the tests hold
them to 1e-9 over the book's runs; on the book's machine they agree to the last bit). The C side
validates nothing; everything is checked here first.

When the C law returns a status other than ``SCARA_OK`` (an input not finite, a singular Jacobian),
the run stops as the numba engine stops on the numba law's non-finite torque:
:class:`~scara.errors.SimulationDiverged` with the status ``"the control law returned a non-finite
torque"``; the message of :func:`simulate_c` names the C status.
"""

import ctypes
import re
from dataclasses import replace
from functools import cache

import numpy as np
from numba import njit

from .. import native
from ..errors import ScaraValueError, SimulationDiverged
from ..loop import STATUS_BAD_TORQUE, STATUS_INERTIA, STATUS_NOT_FINITE, STATUS_OK, STATUS_TOO_FAST
from ..loop_interface import LAW_SIG, Controller
from .contact import plane_environment, point_spring
from .engine import SPEED_LIMIT, SUBSTEPS, _finish, prepare
from .environment import no_environment
from .fields import potential_environment

__all__ = ["c_controller", "simulate_c", "c_law_name", "C_LAWS", "C_ENVIRONMENTS", "C_STATUS"]

C_LAWS = {
    "scara.control.gravity_compensation.gravity_compensation_law": "gravity_compensation",
    "scara.control.pd_gravity.pd_gravity_law": "pd_gravity",
    "scara.control.computed_torque.computed_torque_law": "computed_torque",
    "scara.control.operational_space.operational_space_law": "operational_space",
    "scara.control.robust.robust_law": "robust",
    "scara.control.adaptive.adaptive_law_base": "adaptive_base",
    "scara.control.adaptive.adaptive_law_full": "adaptive_full",
    "scara.control.impedance.impedance_law": "impedance",
    "scara.control.force.position_loop_law": "position_loop",
    "scara.control.force.velocity_loop_law": "velocity_loop",
    "scara.control.parallel.parallel_law": "parallel",
}
"""The numba laws (module and name) with a C version, ``scara_<name>_law`` of ``scara_laws.h``."""

C_ENVIRONMENTS = {
    no_environment: "scara_no_environment",
    plane_environment: "scara_plane_environment",
    point_spring: "scara_point_spring",
    potential_environment: "scara_potential_environment",
}
"""The numba environments with a C version in ``scara_sim.h``."""

C_STATUS = native.STATUS
"""The status codes of ``scara_status.h`` by value (:data:`scara.native.STATUS`)."""

_LOOP_STATUS = {0: STATUS_OK, 1: STATUS_NOT_FINITE, 2: STATUS_TOO_FAST, 3: STATUS_BAD_TORQUE, 4: STATUS_BAD_TORQUE,
                5: STATUS_INERTIA}
"""``SCARA_SIM_*`` (why a C run stopped, ``scara_sim.h``) to the engine's codes of :mod:`scara.loop`."""
_SIM_LAW_FAILED = 3

_HEADER = native.C_DIR / "scara_laws.h"
_LAW_ARGTYPES = (ctypes.c_double, ctypes.c_double) + (native.DOUBLE_P,) * 9


@cache
def _sizes():
    """``{name: (n_gains, n_state, n_work)}`` from the ``#define SCARA_<NAME>_N_*`` of ``scara_laws.h``."""
    found = {}
    for name, kind, value in re.findall(r"#define SCARA_(\w+)_N_(GAINS|STATE|WORK)\s+(\d+)", _HEADER.read_text()):
        found.setdefault(name.lower(), {})[kind] = int(value)
    return {name: (d["GAINS"], d["STATE"], d["WORK"]) for name, d in found.items() if len(d) == 3}


def c_law_name(controller):
    """The C law of a controller's numba law, checked against the C law's buffer sizes.

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        A controller of :mod:`scara.control` (its ``law`` one of :data:`C_LAWS`).

    Returns
    -------
    str
        ``<name>`` of ``scara_<name>_law``.

    Raises
    ------
    ScaraValueError
        If ``controller`` is not a Controller, its law has no C version, or its gains, state or work
        differ in length from the C law's (``SCARA_<NAME>_N_GAINS``, ``_N_STATE``, ``_N_WORK``).
    """
    if not isinstance(controller, Controller):
        raise ScaraValueError(f"controller must be a scara.loop_interface.Controller, got {type(controller).__name__}")
    py = getattr(controller.law, "py_func", None)
    key = f"{getattr(py, '__module__', '')}.{getattr(py, '__name__', '')}"
    if key not in C_LAWS:
        raise ScaraValueError(
            f"controller.law of {controller.name!r} ({controller.law!r}) has no C version; the C laws are those "
            f"of {sorted(C_LAWS)}"
        )
    name = C_LAWS[key]
    sizes = (np.size(controller.gains), np.size(controller.state0), controller.work_size)
    if sizes != _sizes()[name]:
        raise ScaraValueError(
            f"controller {controller.name!r} has gains, state and work of lengths {sizes}, the C law scara_{name}_law "
            f"takes {_sizes()[name]}"
        )
    return name


def _c_function(name):
    """The ctypes function ``scara_<name>_law`` (declared with :data:`scara.loop_interface.LAW_SIG`'s arguments)."""
    return native.function(native.declare(f"scara_{name}_law", _LAW_ARGTYPES, ctypes.c_int))


@cache
def _numba_law(name):
    """The numba function of ``LAW_SIG`` calling the C law ``scara_<name>_law`` (compiled once per process).

    A status other than ``SCARA_OK`` sets ``tau`` to NaN, so the engine stops with its non-finite torque
    (as it stops on the numba law's NaN).
    """
    cfunc = _c_function(name)

    @njit(LAW_SIG, error_model="numpy")  # not cached: the C function's address is a constant of this process
    def law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
        status = cfunc(t, dt, q.ctypes, qd.ctypes, ref.ctypes, h.ctypes, gains.ctypes, model.ctypes, state.ctypes,
                       work.ctypes, tau.ctypes)
        if status != 0:
            for i in range(4):
                tau[i] = np.nan

    law.__name__ = law.__qualname__ = f"c_{name}_law"
    return law


def c_controller(controller):
    """The same controller with its numba law replaced by its C law, for :func:`scara.sim.simulate`.

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        A controller of :mod:`scara.control` whose law has a C version (:data:`C_LAWS`).

    Returns
    -------
    scara.loop_interface.Controller
        The same name, gains, model, state and extras; ``law`` a numba function of
        :data:`~scara.loop_interface.LAW_SIG` calling the C law (compiled on the first call per process and
        law, not cached: module docstring).

    Raises
    ------
    ScaraValueError
        As :func:`c_law_name`.
    """
    return replace(controller, law=_numba_law(c_law_name(controller)))


class _Plant(ctypes.Structure):
    _fields_ = [("params", ctypes.c_void_p), ("viscous", ctypes.c_double * 4), ("coulomb", ctypes.c_double * 4),
                ("coulomb_speed", ctypes.c_double), ("torque_limit", ctypes.c_double * 4),
                ("environment", ctypes.c_void_p), ("environment_params", ctypes.c_void_p)]


class _Controller(ctypes.Structure):
    _fields_ = [("law", ctypes.c_void_p), ("gains", ctypes.c_void_p), ("model", ctypes.c_void_p),
                ("state", ctypes.c_void_p), ("n_state", ctypes.c_size_t), ("work", ctypes.c_void_p)]


class _Log(ctypes.Structure):
    _fields_ = [(name, ctypes.c_void_p) for name in ("q", "qd", "tau", "x", "h", "state")]


def _address(function):
    return ctypes.cast(function, ctypes.c_void_p).value


def _env_function(name):
    argtypes = (ctypes.c_double,) + (native.DOUBLE_P,) * 6
    return native.function(native.declare(name, argtypes, None))


def _pointer(a):
    return a.ctypes.data_as(ctypes.c_void_p)


_SIMULATE = native.declare(
    "scara_simulate",
    (ctypes.POINTER(_Controller), ctypes.POINTER(_Plant), ctypes.c_void_p, ctypes.c_size_t, ctypes.c_double,
     ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.POINTER(_Log),
     ctypes.POINTER(ctypes.c_size_t), ctypes.POINTER(ctypes.c_int)),
    ctypes.c_int,
)


def run_c(law, gains, model, state, work, plant, env, env_params, ref, dt, substeps, q0, qd0, speed_limit, out):
    """Call ``scara_simulate`` on arrays, checking nothing: ``(status, samples, cause)``.

    The C call behind :func:`simulate_c`, which checks its arguments first; a test may call it with
    inputs :func:`simulate_c` refuses (a NaN in the reference) to see the C side's status.

    Parameters
    ----------
    law : str
        ``<name>`` of ``scara_<name>_law``.
    gains, model, state, work : 1-D float64 arrays
        The law's buffers (``state`` updated in place).
    plant : scara.sim.Plant
        Friction, ``coulomb_speed`` and torque limits are read from it.
    env : str or None
        The C environment's name, ``None`` for free space.
    env_params : 1-D float64 array
        The environment's parameters.
    ref : (N, 24) float64 array, C-contiguous
        Reference rows.
    dt : float
        Sample period, s.
    substeps : int
        RK4 steps per sample.
    q0, qd0 : (4,) float64 arrays
        Initial state, rad and m, rad/s and m/s.
    speed_limit : (4,) float64 array
        rad/s and m/s.
    out : dict
        Logs ``q``, ``qd``, ``tau``, ``x`` (N, 4), ``h`` (N, 6), ``state`` (N, S), C-contiguous float64, and
        the plant's parameters ``P`` (27,).

    Returns
    -------
    status : int
        ``scara_status.h`` code.
    samples : int
        Rows logged.
    cause : int
        ``SCARA_SIM_*`` of ``scara_sim.h``.
    """
    arrays = [np.ascontiguousarray(a, dtype=float) for a in (gains, model, work, env_params, q0, qd0, speed_limit)]
    gains, model, work, env_params, q0, qd0, speed_limit = arrays
    P = np.ascontiguousarray(out["P"], dtype=float)
    c_plant = _Plant(_pointer(P), (ctypes.c_double * 4)(*plant.viscous), (ctypes.c_double * 4)(*plant.coulomb),
                     plant.coulomb_speed, (ctypes.c_double * 4)(*plant.limits),
                     None if env is None else _address(_env_function(env)), _pointer(env_params))
    c_ctrl = _Controller(_address(_c_function(law)), _pointer(gains), _pointer(model), _pointer(state), len(state),
                         _pointer(work))
    log = _Log(*(_pointer(out[k]) for k in ("q", "qd", "tau", "x", "h", "state")))
    samples = ctypes.c_size_t(0)
    cause = ctypes.c_int(0)
    simulate = native.function(_SIMULATE)
    status = simulate(ctypes.byref(c_ctrl), ctypes.byref(c_plant), _pointer(ref), len(ref), dt, substeps,
                      _pointer(q0), _pointer(qd0), _pointer(speed_limit), ctypes.byref(log), ctypes.byref(samples),
                      ctypes.byref(cause))
    return status, samples.value, cause.value


def _environment(plant):
    """The C environment of ``plant`` (``None``: free space), or :class:`~scara.errors.ScaraValueError`."""
    if not plant.has_environment:
        return None
    env = C_ENVIRONMENTS.get(plant.environment)
    if env is None:
        raise ScaraValueError(
            f"plant.environment {plant.environment!r} has no C version; simulate_c takes "
            f"{sorted(f.__name__ for f in C_ENVIRONMENTS)}"
        )
    return env


def simulate_c(controller, plant=None, reference=None, dt=1e-3, substeps=SUBSTEPS, duration=30.0, q0=None,
               qd0=None, speed_limit=SPEED_LIMIT):
    """Run a controller on the plant along a reference, the whole loop in C.

    The arguments, checks, result and failures of :func:`scara.sim.simulate`; the loop is
    ``scara_simulate`` of ``scara/c/scara_sim.h`` (generated plant, RK4, the controller's C law, the
    plant's C environment).

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        A controller whose law has a C version (:data:`C_LAWS`).
    plant : Plant, optional
        Default ``Plant()``; its environment must have a C version (:data:`C_ENVIRONMENTS`).
    reference : (t (N,), ref (N, 24)), optional
        Times ``k dt`` and reference rows; default the report's path sampled at ``dt``.
    dt : float
        Controller sample period, s (> 0).
    substeps : int
        RK4 steps of the plant per sample (>= 1).
    duration : float
        Simulated time, s; ``N = round(duration / dt) + 1`` samples.
    q0, qd0 : (4,) arrays, optional
        Initial joint positions (rad, m) and velocities (rad/s, m/s); default the reference's start.
    speed_limit : float or (4,) array
        Joint speeds beyond which the run counts as diverged, rad/s and m/s.

    Returns
    -------
    SimResult

    Raises
    ------
    SimulationDiverged
        As :func:`scara.sim.simulate` (a C law's failure status counts as a non-finite torque, its
        name in the message).
    ScaraValueError
        For invalid arguments (as :func:`scara.sim.simulate`), a law or environment without a C version.

    Examples
    --------
    >>> from scara.control import computed_torque
    >>> from scara.sim import simulate
    >>> c = computed_torque.controller()
    >>> a, b = simulate(c, duration=1.0), simulate_c(c, duration=1.0)
    >>> bool(abs(a.q - b.q).max() <= 1e-9), len(b)
    (True, 1001)
    """
    run = prepare(controller, plant, reference, dt, substeps, duration, q0, qd0, speed_limit)
    law = c_law_name(controller)
    env = _environment(run.plant)
    status, k, cause = run_c(law, run.gains, run.model, run.state, run.work, run.plant, env,
                             np.array(run.plant.environment_params), run.ref, run.dt, run.substeps, run.q0, run.qd0,
                             run.speed_limit, {**run.out, "P": run.P})
    try:
        return _finish(controller, run.t, run.ref, run.out, _LOOP_STATUS[cause], k, run.dt)
    except SimulationDiverged as err:
        if cause != _SIM_LAW_FAILED:
            raise
        raise type(err)(f"{err}; the C law scara_{law}_law returned {C_STATUS.get(status, status)}", err.time,
                        err.result) from None
