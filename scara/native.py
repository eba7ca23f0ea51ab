"""The C library ``scara/c/build/libscara.so`` from Python, through ``ctypes``.

The library holds the C99 model generated from :mod:`scara.symbolic` (``scara/c/scara_model.h``, written
by ``python -m scara.symbolic.ccodegen``), the control laws and the simulation. Build it with ``make
native`` (``make -C scara/c``); ``make book`` and ``make test`` build it first. This module does not run
the compiler by itself: a missing or out-of-date library raises :class:`NativeLibraryError` saying which
command to run (a compiler run on first use would surprise, and fails in a read-only install); the tests
call :func:`build` explicitly. The environment variable ``SCARA_NATIVE_LIB`` names another library file (then no
freshness check is made).

This is the one module of the package that speaks ``ctypes``. It offers:

* :func:`declare` and :func:`function`: a table of C functions with their argument and result types,
  to which any module adds its own (the laws and the simulation declare theirs), resolved when the
  library is first loaded;
* :func:`pointer` and :func:`output`: a float64 C-contiguous array as a ``POINTER(c_double)``;
* checked Python wrappers of the model functions (:func:`fkine`, :func:`jacobian`, ...,
  :func:`forward_dynamics`) that validate every argument with :mod:`scara.validate` and return new arrays.

The C side checks nothing but finiteness where it returns a status code (``scara_forward_dynamics``)
and definiteness (``scara_solve_spd4``); the status codes are :data:`STATUS` (``scara/c/scara_status.h``).
"""

import ctypes
import fcntl
import functools
import os
import pathlib
import subprocess

import numpy as np

from .errors import ScaraValueError
from .params import ScaraParameters
from .robot import Scara
from .validate import real_array, show

__all__ = [
    "LIBRARY", "STATUS", "OK", "ERR_NOT_FINITE", "ERR_INERTIA", "ERR_SINGULAR", "ERR_DIVERGED", "DOUBLE_P",
    "NativeLibraryError", "build", "library", "declare", "function", "pointer", "output", "params_array",
    "check_status",
    "fkine", "jacobian", "analytic_jacobian", "analytic_jacobian_dot", "inertia", "coriolis", "coriolis_qd",
    "gravity", "kinetic_energy", "potential_energy", "regressor", "regressor_base", "dynamic_parameters",
    "base_parameters", "forward_dynamics", "inverse_dynamics", "task_pose", "solve_spd4",
]

C_DIR = pathlib.Path(__file__).resolve().parent / "c"
LIBRARY = C_DIR / "build" / "libscara.so"
"""Where ``make -C scara/c`` writes the library (``SCARA_NATIVE_LIB`` overrides it)."""

OK, ERR_NOT_FINITE, ERR_INERTIA, ERR_SINGULAR, ERR_DIVERGED = 0, 1, 2, 3, 4
STATUS = {
    OK: "SCARA_OK",
    ERR_NOT_FINITE: "SCARA_ERR_NOT_FINITE",
    ERR_INERTIA: "SCARA_ERR_INERTIA",
    ERR_SINGULAR: "SCARA_ERR_SINGULAR",
    ERR_DIVERGED: "SCARA_ERR_DIVERGED",
}
"""The status codes of ``scara/c/scara_status.h`` by value."""

N_PARAMS = 27
N_DYN = 20
N_BASE = 8

DOUBLE_P = ctypes.POINTER(ctypes.c_double)
"""``double *`` (and ``const double *``, ``const scara_params *``)."""


class NativeLibraryError(OSError):
    """The C library is missing, older than its sources, or lacks a declared function."""


_DECLARED = {}


def declare(name, argtypes, restype=None):
    """Add a C function of the library to the table; its types are set when the library is loaded.

    Parameters
    ----------
    name : str
        The C symbol, starting with ``scara_``.
    argtypes : sequence of ctypes types
        Argument types, e.g. ``(DOUBLE_P, DOUBLE_P, ctypes.c_double)``.
    restype : ctypes type or None
        Result type (``ctypes.c_int`` for a status code, ``None`` for ``void``).

    Returns
    -------
    str
        ``name``, to pass to :func:`function`.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``name`` does not start with ``scara_`` or was declared before with other types.
    """
    if not isinstance(name, str) or not name.startswith("scara_"):
        raise ScaraValueError(f"name must be a C symbol starting with 'scara_', got {show(name)}")
    entry = (tuple(argtypes), restype)
    if _DECLARED.get(name, entry) != entry:
        raise ScaraValueError(f"name {name!r} is already declared with other types: {_DECLARED[name]}")
    _DECLARED[name] = entry
    return name


def _stale_against_sources(path):
    built = path.stat().st_mtime
    sources = sorted(C_DIR.glob("*.[ch]")) + [C_DIR / "Makefile"]
    return [s.name for s in sources if s.exists() and s.stat().st_mtime > built]


def build():
    """Build the library with ``make -C scara/c`` (under a file lock, so parallel test workers wait).

    A process that has already loaded the library keeps the code it loaded.

    Returns
    -------
    pathlib.Path
        :data:`LIBRARY`.

    Raises
    ------
    NativeLibraryError
        If make fails (its output in the message), e.g. no C compiler: ``.ci/run`` installs gcc.
    """
    (C_DIR / "build").mkdir(exist_ok=True)
    with open(C_DIR / "build" / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            run = subprocess.run(["make", "-C", str(C_DIR)], capture_output=True, text=True)
        except FileNotFoundError:
            raise NativeLibraryError("make is not installed: it builds the C library (make -C scara/c)") from None
    if run.returncode != 0:
        raise NativeLibraryError(f"make -C scara/c failed ({run.returncode}):\n{run.stdout}{run.stderr}")
    return LIBRARY


@functools.cache
def library():
    """The loaded library (once per process).

    Returns
    -------
    ctypes.CDLL
        ``SCARA_NATIVE_LIB`` if set, else :data:`LIBRARY`.

    Raises
    ------
    NativeLibraryError
        If the file is missing, or (the default path) older than a source in ``scara/c``: run ``make native``.
    """
    override = os.environ.get("SCARA_NATIVE_LIB")
    path = pathlib.Path(override) if override else LIBRARY
    if not path.is_file():
        where = "SCARA_NATIVE_LIB names" if override else "the C library"
        raise NativeLibraryError(f"{where} {path} does not exist: run `make native` (make -C scara/c) first")
    if not override:
        newer = _stale_against_sources(path)
        if newer:
            raise NativeLibraryError(
                f"the C library {path} is older than {', '.join(newer)}: run `make native` (make -C scara/c)"
            )
    return ctypes.CDLL(str(path))


def function(name):
    """A declared C function of the library, its argument and result types set.

    Parameters
    ----------
    name : str
        A name given to :func:`declare`.

    Returns
    -------
    ctypes function pointer
        Call it with the declared types (:func:`pointer` for arrays).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``name`` was never declared.
    NativeLibraryError
        If the library cannot be loaded or lacks the symbol (built from older sources).
    """
    if name not in _DECLARED:
        raise ScaraValueError(f"name {show(name)} is not declared: call scara.native.declare first")
    return _bound(name)


@functools.cache
def _bound(name):
    try:
        f = getattr(library(), name)
    except AttributeError:
        raise NativeLibraryError(f"the C library lacks {name}: run `make native` (make -C scara/c)") from None
    f.argtypes, f.restype = _DECLARED[name]
    return f


def pointer(a, name="array"):
    """``a``'s data as a ``double *``; ``a`` must already be a float64 C-contiguous ndarray (never copied).

    Parameters
    ----------
    a : ndarray of float64, C-contiguous
        The buffer; the caller keeps it alive during the call.
    name : str
        The argument's name, for the error message.

    Returns
    -------
    ctypes.POINTER(ctypes.c_double)
        A pointer to ``a[0]`` (C reads or writes ``a`` in place).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``a`` is not a float64 C-contiguous ndarray.
    """
    if not (isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous):
        kind = type(a).__name__
        if isinstance(a, np.ndarray):
            kind = f"dtype {a.dtype}, C-contiguous {a.flags.c_contiguous}"
        raise ScaraValueError(f"{name} must be a float64 C-contiguous ndarray, got {kind}: {show(a)}")
    return a.ctypes.data_as(DOUBLE_P)


def output(shape):
    """A new float64 array and its pointer, for a C function to fill.

    Parameters
    ----------
    shape : tuple of int
        The array's shape.

    Returns
    -------
    ndarray
        The (uninitialised) array.
    ctypes.POINTER(ctypes.c_double)
        Its data pointer.
    """
    out = np.empty(shape)
    return out, out.ctypes.data_as(DOUBLE_P)


def params_array(params, name="params"):
    """The flat parameter array ``P`` (27,) of ``params``, float64 C-contiguous (a ``const scara_params *``).

    Parameters
    ----------
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters; an array in the order of ``scara._generated.PARAMETER_NAMES`` is taken as
        it is (finite numbers only: its physical sense is not checked, unlike a :class:`scara.ScaraParameters`).
    name : str
        The argument's name, for the error message.

    Returns
    -------
    ndarray of float64, shape (27,)

    Raises
    ------
    scara.errors.ScaraValueError
        If an array is not 27 finite real numbers.
    """
    if isinstance(params, Scara):
        return np.ascontiguousarray(params.P)
    if isinstance(params, ScaraParameters):
        return np.ascontiguousarray(params.as_array())
    return np.ascontiguousarray(real_array(params, name, shape=(N_PARAMS,)))


def check_status(status, what):
    """Raise for a non-zero status code of the library.

    Parameters
    ----------
    status : int
        A code of :data:`STATUS`.
    what : str
        What failed and with which argument, for the message.

    Raises
    ------
    scara.errors.ScaraValueError
        For any code but ``OK`` (0), naming it and ``what``.
    """
    if status != OK:
        raise ScaraValueError(f"{what}: {STATUS.get(status, f'unknown status {status}')}")


def _vector(value, name, n=4):
    return np.ascontiguousarray(real_array(value, name, shape=(n,)))


def _evaluate(cname, shape, *arrays):
    out, out_p = output(shape)
    function(cname)(*[a.ctypes.data_as(DOUBLE_P) for a in arrays], out_p)
    return out


_SHAPES = {
    "fkine": (1, (4, 4)), "jacobian": (1, (6, 4)), "analytic_jacobian": (1, (4, 4)),
    "analytic_jacobian_dot": (2, (4, 4)), "inertia": (1, (4, 4)), "coriolis": (2, (4, 4)),
    "coriolis_qd": (2, (4,)), "gravity": (1, (4,)), "kinetic_energy": (2, (1,)), "potential_energy": (1, (1,)),
    "regressor": (4, (4, N_DYN)), "regressor_base": (4, (4, N_BASE)), "dynamic_parameters": (0, (N_DYN,)),
    "base_parameters": (0, (N_BASE,)), "inverse_dynamics": (3, (4,)), "task_pose": (1, (4,)),
}
"""Each void model function: (number of joint-vector arguments before ``P``, output shape)."""

for _name, (_n, _shape) in _SHAPES.items():
    declare(f"scara_{_name}", (DOUBLE_P,) * (_n + 2), None)
declare("scara_forward_dynamics", (DOUBLE_P,) * 5, ctypes.c_int)
declare("scara_solve_spd4", (DOUBLE_P,) * 3, ctypes.c_int)
del _name, _n, _shape


def fkine(q, params):
    """End-effector pose ``T_0^4(q)`` from the C model, ``(4, 4)``, translation in m.

    Parameters
    ----------
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4, 4)

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_fkine", (4, 4), _vector(q, "q"), params_array(params))


def task_pose(q, params):
    """End-effector ``[x, y, z, phi]`` (m, m, m, rad) from the C model, ``(4,)``; ``phi`` is not wrapped.

    Parameters
    ----------
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4,)

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_task_pose", (4,), _vector(q, "q"), params_array(params))


def jacobian(q, params):
    """Geometric Jacobian ``[v; omega]`` in the base frame from the C model, ``(6, 4)``.

    Parameters
    ----------
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (6, 4)
        m/rad and dimensionless (linear rows), 1/m and dimensionless (angular rows) as the joints' units.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_jacobian", (6, 4), _vector(q, "q"), params_array(params))


def analytic_jacobian(q, params):
    """Analytic Jacobian of ``[x, y, z, phi]`` from the C model, ``(4, 4)``.

    Parameters
    ----------
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4, 4)

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_analytic_jacobian", (4, 4), _vector(q, "q"), params_array(params))


def analytic_jacobian_dot(q, qd, params):
    """Time derivative of the analytic Jacobian from the C model, ``(4, 4)``, per second.

    Parameters
    ----------
    q, qd : array_like, shape (4,)
        Joint positions (rad, m) and velocities (rad/s, m/s).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4, 4)

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` or ``qd`` is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_analytic_jacobian_dot", (4, 4), _vector(q, "q"), _vector(qd, "qd"), params_array(params))


def inertia(q, params):
    """Inertia matrix ``B(q)`` from the C model, ``(4, 4)``, kg m^2 and kg.

    Parameters
    ----------
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4, 4)

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_inertia", (4, 4), _vector(q, "q"), params_array(params))


def coriolis(q, qd, params):
    """Coriolis and centrifugal matrix ``C(q, qd)`` (Christoffel symbols) from the C model, ``(4, 4)``.

    Parameters
    ----------
    q, qd : array_like, shape (4,)
        Joint positions (rad, m) and velocities (rad/s, m/s).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4, 4)
        ``C qd`` is in N m and N.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` or ``qd`` is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_coriolis", (4, 4), _vector(q, "q"), _vector(qd, "qd"), params_array(params))


def coriolis_qd(q, qd, params):
    """Coriolis and centrifugal torques ``C(q, qd) qd`` from the C model, ``(4,)``, N m and N.

    Parameters
    ----------
    q, qd : array_like, shape (4,)
        Joint positions (rad, m) and velocities (rad/s, m/s).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4,)

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` or ``qd`` is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_coriolis_qd", (4,), _vector(q, "q"), _vector(qd, "qd"), params_array(params))


def gravity(q, params):
    """Gravity torques ``g(q)`` from the C model, ``(4,)``, N m and N.

    Parameters
    ----------
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4,)

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_gravity", (4,), _vector(q, "q"), params_array(params))


def kinetic_energy(q, qd, params):
    """Kinetic energy ``T(q, qd)`` from the C model, J.

    Parameters
    ----------
    q, qd : array_like, shape (4,)
        Joint positions (rad, m) and velocities (rad/s, m/s).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    float

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` or ``qd`` is not 4 finite reals or ``params`` is invalid.
    """
    return float(_evaluate("scara_kinetic_energy", (1,), _vector(q, "q"), _vector(qd, "qd"), params_array(params))[0])


def potential_energy(q, params):
    """Potential energy ``U(q)`` from the C model, J.

    Parameters
    ----------
    q : array_like, shape (4,)
        Joint positions (rad, rad, m, rad).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    float

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not 4 finite reals or ``params`` is invalid.
    """
    return float(_evaluate("scara_potential_energy", (1,), _vector(q, "q"), params_array(params))[0])


def _regressor_args(q, qd, qd_r, qdd_r, params):
    return (_vector(q, "q"), _vector(qd, "qd"), _vector(qd_r, "qd_r"), _vector(qdd_r, "qdd_r"),
            params_array(params))


def regressor(q, qd, qd_r, qdd_r, params):
    """Slotine--Li regressor ``Y`` of the report's ``pi`` (Eq. 23) from the C model, ``(4, 20)``.

    Parameters
    ----------
    q, qd : array_like, shape (4,)
        Joint positions (rad, m) and velocities (rad/s, m/s).
    qd_r, qdd_r : array_like, shape (4,)
        Reference velocities (rad/s, m/s) and accelerations (rad/s^2, m/s^2).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`): the geometry and ``g0`` enter ``Y``.

    Returns
    -------
    ndarray, shape (4, 20)
        ``Y @ dynamic_parameters(params) = B qdd_r + C(q, qd) qd_r + g``.

    Raises
    ------
    scara.errors.ScaraValueError
        If a joint vector is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_regressor", (4, N_DYN), *_regressor_args(q, qd, qd_r, qdd_r, params))


def regressor_base(q, qd, qd_r, qdd_r, params):
    """Regressor of the 8 base parameters from the C model, ``(4, 8)``.

    Parameters
    ----------
    q, qd : array_like, shape (4,)
        Joint positions (rad, m) and velocities (rad/s, m/s).
    qd_r, qdd_r : array_like, shape (4,)
        Reference velocities (rad/s, m/s) and accelerations (rad/s^2, m/s^2).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4, 8)
        ``Y_base @ base_parameters(params) = B qdd_r + C(q, qd) qd_r + g``.

    Raises
    ------
    scara.errors.ScaraValueError
        If a joint vector is not 4 finite reals or ``params`` is invalid.
    """
    return _evaluate("scara_regressor_base", (4, N_BASE), *_regressor_args(q, qd, qd_r, qdd_r, params))


def dynamic_parameters(params):
    """The report's parameter vector ``pi`` (Eq. 23) from the C model, ``(20,)``.

    Parameters
    ----------
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (20,)
        Entries named by ``scara._generated.PI_NAMES`` (kg, kg m, kg m^2).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``params`` is invalid.
    """
    return _evaluate("scara_dynamic_parameters", (N_DYN,), params_array(params))


def base_parameters(params):
    """The base (identifiable) parameter vector from the C model, ``(8,)``.

    Parameters
    ----------
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (8,)
        Entries defined by ``scara._generated.BASE_NAMES``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``params`` is invalid.
    """
    return _evaluate("scara_base_parameters", (N_BASE,), params_array(params))


def inverse_dynamics(q, qd, qdd, params):
    """Joint torques ``tau = B(q) qdd + C(q, qd) qd + g(q)`` from the C model, ``(4,)``, N m and N.

    Parameters
    ----------
    q, qd, qdd : array_like, shape (4,)
        Joint positions (rad, m), velocities (rad/s, m/s) and accelerations (rad/s^2, m/s^2).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4,)

    Raises
    ------
    scara.errors.ScaraValueError
        If a joint vector is not 4 finite reals or ``params`` is invalid.
    """
    args = (_vector(q, "q"), _vector(qd, "qd"), _vector(qdd, "qdd"), params_array(params))
    return _evaluate("scara_inverse_dynamics", (4,), *args)


def forward_dynamics(q, qd, tau, params):
    """Joint accelerations ``qdd = B(q)^-1 (tau - C(q, qd) qd - g(q))`` from the C model, ``(4,)``.

    Parameters
    ----------
    q, qd : array_like, shape (4,)
        Joint positions (rad, m) and velocities (rad/s, m/s).
    tau : array_like, shape (4,)
        Joint torques (N m) and the force on joint 3 (N).
    params : ScaraParameters, Scara or array_like of shape (27,)
        The robot's parameters (see :func:`params_array`).

    Returns
    -------
    ndarray, shape (4,)
        ``qdd`` in rad/s^2 and m/s^2.

    Raises
    ------
    scara.errors.ScaraValueError
        If a joint vector is not 4 finite reals, ``params`` is invalid, or ``B(q)`` of ``params`` is not
        positive definite (``SCARA_ERR_INERTIA``).
    """
    q, qd, tau, P = _vector(q, "q"), _vector(qd, "qd"), _vector(tau, "tau"), params_array(params)
    qdd, qdd_p = output((4,))
    status = function("scara_forward_dynamics")(pointer(q), pointer(qd), pointer(tau), pointer(P), qdd_p)
    if status == ERR_INERTIA:
        raise ScaraValueError(f"params: the inertia matrix B(q) at q = {show(q)} is not positive definite")
    check_status(status, "scara_forward_dynamics")
    return qdd


def solve_spd4(A, b):
    """``x = A^-1 b`` for a symmetric positive-definite ``A`` by the C library's Cholesky, ``(4,)``.

    Parameters
    ----------
    A : array_like, shape (4, 4)
        Symmetric positive-definite matrix (only its lower triangle is read).
    b : array_like, shape (4,)
        Right-hand side.

    Returns
    -------
    ndarray, shape (4,)

    Raises
    ------
    scara.errors.ScaraValueError
        If ``A`` or ``b`` is not finite reals of its shape, or ``A`` is not positive definite.
    """
    A = np.ascontiguousarray(real_array(A, "A", shape=(4, 4)))
    b = _vector(b, "b")
    x, x_p = output((4,))
    status = function("scara_solve_spd4")(pointer(A, "A"), pointer(b, "b"), x_p)
    check_status(status, f"A is not positive definite: {show(A)}")
    return x
