"""The one simulation engine of the dynamic chapters.

The controller runs at its sample period ``dt`` and its torque is held (zero-order hold) while the
plant is integrated by classical RK4 with ``substeps`` steps per sample. The whole loop is one numba
kernel, compiled once with an explicit signature and cached: the control law and the environment
come in as first-class functions (``types.FunctionType(LAW_SIG)``, ``types.FunctionType(ENV_SIG)``),
so every controller and environment runs in the same compiled engine, and gains, masses and the
reference come in as arrays, so changing them never recompiles. Measured (``benchmarks/bench_sim.py``):
the engine compiles once per machine and later processes load it from numba's cache (no recompilation
per process or per controller); a 30 s run at 1 kHz takes about 1.5 times the bare arithmetic of the
same computation written with direct calls.

One sample ``k`` (time ``t_k = k dt``):

1. measure ``q, qd``; stop if they are not finite or ``|qd_i|`` exceeds the speed limit;
2. the environment's wrench ``h`` at the measured state, the law ``tau = law(t_k, q, qd, ref_k, h)``;
3. saturate ``tau`` at the plant's torque limits and log the sample;
4. integrate the plant over ``[t_k, t_k + dt]`` with ``tau`` held:
   :math:`B(q)\\,\\ddot q = \\tau - C(q, \\dot q)\\,\\dot q - g(q) - b\\,\\dot q - f_c \\tanh(\\dot q / v_\\epsilon)
   + J(q)^T h(t, q, \\dot q)`
   (:class:`~scara.sim.Plant`), by ``substeps`` classical RK4 steps.

:data:`.SUBSTEPS` = 1: at 1 kHz one RK4 step per sample already agrees with 32 to about 1e-13 rad along
the report's path with computed torque, eight orders below the zero-order hold's tracking error
(2e-5 rad); the benchmark prints this convergence study.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit, types

from .. import _numba_cache  # chooses where numba caches (before anything compiles)
from .. import compiled as _c
from ..errors import ScaraValueError
from ..loop import (
    STATUS_BAD_TORQUE,
    STATUS_INERTIA,
    STATUS_NOT_FINITE,
    STATUS_OK,
    STATUS_TOO_FAST,
    failure,
    failure_status,
)
from ..loop_interface import (
    ENV_SIG,
    LAW_SIG,
    REF_Q,
    REF_QD,
    REF_SIZE,
    REF_X,
    WRENCH_SIZE,
    Controller,
    accepts_signature,
)
from ..validate import sample_count
from .plant import Plant
from .reference import joint_reference
from .result import SimResult
from .step import add_wrench

__all__ = ["simulate", "SUBSTEPS", "SPEED_LIMIT", "warm_up"]

SUBSTEPS = 1
"""Default RK4 steps per controller sample (the convergence study: module docstring, ``benchmarks/bench_sim.py``)."""

SPEED_LIMIT = (50.0, 50.0, 10.0, 50.0)
"""Default joint speeds (rad/s, rad/s, m/s, rad/s) beyond which a run counts as diverged: some 50 times
the report path's peak joint speeds, and beyond what the motors can turn."""

_v = types.float64[::1]
_m = types.float64[:, ::1]
_f = types.float64
_i = types.int64
LAW_TYPE = types.FunctionType(LAW_SIG)
ENV_TYPE = types.FunctionType(ENV_SIG)
ENGINE_SIG = types.UniTuple(_i, 2)(
    LAW_TYPE, ENV_TYPE, types.boolean, _m, _f, _i, _v, _v, _v, _v, _v, _v, _v, _v, _v, _f, _v, _v, _v,
    _m, _m, _m, _m, _m, _m,
)
"""Signature of the engine kernel (see :func:`_engine`)."""


_jit = njit(cache=_numba_cache.ENABLED, error_model="numpy")
_jit_inline = njit(cache=_numba_cache.ENABLED, error_model="numpy", inline="always")
"""For the loop's pieces: inlined into the kernel when it compiles (a call with a dozen array arguments costs
about as much as the piece's arithmetic, measured with ``benchmarks/bench_clik.py``)."""


@_jit_inline
def _measure(q, qd, speed_limit, qm, qdm):
    """Copy the state into the law's buffers ``qm``, ``qdm``; the status: non-finite, too fast or ok."""
    for i in range(4):
        if not (math.isfinite(q[i]) and math.isfinite(qd[i])):
            return STATUS_NOT_FINITE
        if abs(qd[i]) > speed_limit[i]:
            return STATUS_TOO_FAST
        qm[i] = q[i]
        qdm[i] = qd[i]
    return STATUS_OK


@_jit_inline
def _saturate_and_log(k, q, qd, x, h, state, tau, tau_max, q_out, qd_out, tau_out, x_out, h_out, state_out):
    """Saturate ``tau`` at ``tau_max`` and log sample ``k``; ``STATUS_BAD_TORQUE`` (nothing logged) if not finite."""
    for i in range(4):
        if not math.isfinite(tau[i]):
            return STATUS_BAD_TORQUE
    for i in range(4):
        if tau[i] > tau_max[i]:
            tau[i] = tau_max[i]
        elif tau[i] < -tau_max[i]:
            tau[i] = -tau_max[i]
        q_out[k, i] = q[i]
        qd_out[k, i] = qd[i]
        tau_out[k, i] = tau[i]
        x_out[k, i] = x[i]
    for i in range(6):
        h_out[k, i] = h[i]
    for i in range(state.shape[0]):
        state_out[k, i] = state[i]
    return STATUS_OK


@njit(ENGINE_SIG, cache=_numba_cache.ENABLED, error_model="numpy", nogil=True)
def _engine(law, env, with_env, ref, dt, substeps, q0, qd0, gains, model, state, work, P, viscous, coulomb, v_eps,
            tau_max, env_params, speed_limit, q_out, qd_out, tau_out, x_out, h_out, state_out):
    """The loop; returns ``(status, k)`` (:mod:`scara.loop`): ``(STATUS_OK, N)`` when done, else the code and the
    failing sample ``k`` (rows ``< k`` valid)."""
    n = ref.shape[0]
    T = np.zeros((4, 4))
    J = np.zeros((6, 4))
    B = np.zeros((4, 4))
    C = np.zeros((4, 4))
    g = np.zeros(4)
    rhs = np.zeros(4)
    net = np.zeros(4)
    xs = np.zeros(4)
    xds = np.zeros(4)
    hs = np.zeros(6)
    q1 = np.zeros(4)
    qd1 = np.zeros(4)
    qdd = np.zeros(4)
    kq = np.zeros((4, 4))
    kv = np.zeros((4, 4))
    q = q0.copy()
    qd = qd0.copy()
    qm = np.zeros(4)
    qdm = np.zeros(4)
    x = np.zeros(4)
    xd = np.zeros(4)
    h = np.zeros(6)
    tau = np.zeros(4)
    step = dt / substeps
    half = 0.5 * step
    sixth = step / 6.0
    for k in range(n):
        t = k * dt
        status = _measure(q, qd, speed_limit, qm, qdm)
        if status != STATUS_OK:
            return status, k
        _c.pose_into(q, qd, P, T, J, x, xd)
        if with_env:
            env(t, qm, qdm, x, xd, env_params, h)
        law(t, dt, qm, qdm, ref[k], h, gains, model, state, work, tau)
        status = _saturate_and_log(k, q, qd, x, h, state, tau, tau_max, q_out, qd_out, tau_out, x_out, h_out,
                                   state_out)
        if status != STATUS_OK:
            return status, k
        if k == n - 1:
            break
        # RK4 over [t, t + dt] with tau held, written out here: as a called function with two dozen array
        # arguments it cost a third more, and still about a tenth more with numba's inline="always" (measured)
        for s in range(substeps):
            ts = t + s * step
            for stage in range(4):
                c = 0.0 if stage == 0 else (half if stage < 3 else step)
                for i in range(4):
                    if stage == 0:
                        q1[i] = q[i]
                        qd1[i] = qd[i]
                    else:
                        q1[i] = q[i] + c * kq[stage - 1, i]
                        qd1[i] = qd[i] + c * kv[stage - 1, i]
                    kq[stage, i] = qd1[i]
                    r = tau[i] - viscous[i] * qd1[i]
                    if coulomb[i] != 0.0:  # tanh costs a tenth of the dynamics: skipped when off
                        r -= coulomb[i] * np.tanh(qd1[i] / v_eps)
                    net[i] = r
                if with_env:
                    add_wrench(env, ts + c, q1, qd1, P, env_params, T, J, xs, xds, hs, net)
                if not _c.forward_dynamics_into(q1, qd1, net, P, B, C, g, rhs, qdd):
                    return STATUS_INERTIA, k + 1
                for i in range(4):
                    kv[stage, i] = qdd[i]
            for i in range(4):
                q[i] += sixth * (kq[0, i] + 2.0 * kq[1, i] + 2.0 * kq[2, i] + kq[3, i])
                qd[i] += sixth * (kv[0, i] + 2.0 * kv[1, i] + 2.0 * kv[2, i] + kv[3, i])
    return STATUS_OK, n


def _vector(value, name, size=None, finite=True):
    try:
        a = np.array(value, dtype=float, ndmin=1)
    except (TypeError, ValueError):
        raise ScaraValueError(f"{name} must be an array of numbers, got {value!r}") from None
    if a.ndim != 1 or (size is not None and a.shape != (size,)):
        want = f"shape ({size},)" if size is not None else "a 1-D array"
        raise ScaraValueError(f"{name} must have {want}, got shape {a.shape}: {value!r}")
    if finite and not np.all(np.isfinite(a)):
        raise ScaraValueError(f"{name} must be finite, got {value!r}")
    return np.ascontiguousarray(a)


def _check_controller(controller):
    if not isinstance(controller, Controller):
        raise ScaraValueError(f"controller must be a scara.loop_interface.Controller, got {type(controller).__name__}")
    if not accepts_signature(controller.law, LAW_SIG):
        raise ScaraValueError(
            f"controller.law of {controller.name!r} must be compiled with scara.loop_interface.LAW_SIG, "
            f"got {controller.law!r}"
        )
    gains = _vector(controller.gains, f"controller.gains of {controller.name!r}")
    model = _vector(controller.model, f"controller.model of {controller.name!r}", 27)
    state = _vector(controller.state0, f"controller.state0 of {controller.name!r}")
    w = controller.work_size
    if isinstance(w, bool) or not isinstance(w, (int, np.integer)) or w < 0:
        raise ScaraValueError(f"controller.work_size of {controller.name!r} must be an int >= 0, got {w!r}")
    return gains, model, state, np.zeros(int(w))


def _check_reference(reference, dt, duration):
    if reference is None:
        return joint_reference(dt=dt, duration=duration)
    try:
        t, ref = reference
    except (TypeError, ValueError):
        raise ScaraValueError("reference must be a pair (t (N,), ref (N, 24)) as joint_reference returns") from None
    t = np.asarray(t, dtype=float)
    ref = np.asarray(ref, dtype=float)
    if t.ndim != 1 or ref.shape != (len(t), REF_SIZE) or len(t) < 2:
        raise ScaraValueError(
            f"reference must be (t (N,), ref (N, {REF_SIZE})) with N >= 2, got shapes {t.shape}, {ref.shape}"
        )
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(ref))):
        raise ScaraValueError("reference must be finite")
    steps = np.diff(t)
    if abs(t[0]) > 1e-12 or np.max(np.abs(steps - dt)) > 1e-9 * max(dt, 1.0):
        raise ScaraValueError(
            f"reference times must be k * dt from 0 with dt = {dt!r} s, got t[0] = {t[0]!r}, steps in "
            f"[{steps.min()!r}, {steps.max()!r}] s"
        )
    if duration > t[-1] + 1e-9 * dt:
        raise ScaraValueError(f"duration = {duration!r} s is beyond the reference, which ends at {t[-1]!r} s")
    return t, ref


def _check_stiffness(plant, P, q0, h):
    """The friction's rate ``(b + f_c / v_eps) / B_ii`` times the RK4 step must stay in RK4's stability region."""
    if not (np.any(plant.viscous) or np.any(plant.coulomb)):
        return
    from .. import compiled

    B = np.empty((4, 4))
    compiled.inertia(q0, P, B)
    rate = (plant.viscous + plant.coulomb / plant.coulomb_speed) / np.diag(B)
    i = int(np.argmax(rate))
    if rate[i] * h > 2.5:
        raise ScaraValueError(
            f"friction of joint {i + 1} is too stiff for the RK4 step {h:.3g} s: (viscous + coulomb / coulomb_speed)"
            f" / B_ii = {rate[i]:.4g} 1/s, so step * rate = {rate[i] * h:.3g} > 2.5 (RK4 is stable below about 2.8);"
            f" raise coulomb_speed = {plant.coulomb_speed!r} or substeps"
        )


def simulate(controller, plant=None, reference=None, dt=1e-3, substeps=SUBSTEPS, duration=30.0, q0=None, qd0=None,
             speed_limit=SPEED_LIMIT):
    """Run a controller on the plant along a reference.

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        The law, its gains, the model it believes and its initial state (a controller module's
        ``controller()`` factory builds one).
    plant : Plant, optional
        The robot that moves (default ``Plant()``: the book's robot, no payload, no friction).
    reference : (t (N,), ref (N, 24)), optional
        Times ``k dt`` and reference rows (:func:`joint_reference`); default the report's path
        sampled at ``dt``.
    dt : float
        Controller sample period, s (> 0); the torque is held over it.
    substeps : int
        RK4 steps of the plant per sample (>= 1), default :data:`.SUBSTEPS`.
    duration : float
        Simulated time, s (> 0, within the reference); ``N = round(duration / dt) + 1`` samples.
    q0, qd0 : (4,) arrays, optional
        Initial joint positions (rad, m) and velocities (rad/s, m/s); default the reference's
        ``q_d(0)`` and ``qd_d(0)``.
    speed_limit : float or (4,) array
        Joint speeds beyond which the run counts as diverged (rad/s, m/s); default :data:`.SPEED_LIMIT`.

    Returns
    -------
    SimResult

    Raises
    ------
    SimulationDiverged
        When the state becomes non-finite, a joint speed exceeds ``speed_limit``, the law returns a
        non-finite torque or the plant's inertia loses positive definiteness; it carries ``time`` and the
        partial ``result`` (the samples before).
    ScaraValueError
        For invalid arguments, before running.
    """
    run = prepare(controller, plant, reference, dt, substeps, duration, q0, qd0, speed_limit)
    gains, model, state, work = run.gains, run.model, run.state, run.work
    plant, ref, dt, substeps, q0, qd0, P, limit, out = (run.plant, run.ref, run.dt, run.substeps, run.q0, run.qd0,
                                                        run.P, run.speed_limit, run.out)
    status, k = _engine(controller.law, plant.environment, plant.has_environment, ref, dt, substeps, q0, qd0,
                        gains, model, state, work, P, np.array(plant.viscous), np.array(plant.coulomb),
                        plant.coulomb_speed, np.array(plant.limits), np.array(plant.environment_params), limit,
                        out["q"], out["qd"], out["tau"], out["x"], out["h"], out["state"])
    return _finish(controller, run.t, ref, out, status, k, dt)


class Run(NamedTuple):
    """The checked arguments of a run and its output buffers (:func:`prepare`)."""

    gains: np.ndarray
    model: np.ndarray
    state: np.ndarray
    work: np.ndarray
    plant: Plant
    t: np.ndarray
    ref: np.ndarray
    dt: float
    substeps: int
    q0: np.ndarray
    qd0: np.ndarray
    P: np.ndarray
    speed_limit: np.ndarray
    out: dict


def prepare(controller, plant, reference, dt, substeps, duration, q0, qd0, speed_limit):
    """The arguments of :func:`simulate` checked, with the zeroed logs of the run, as a :class:`Run`.

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        The controller to run.
    plant : Plant or None
        The plant (``None``: ``Plant()``).
    reference : (t (N,), ref (N, 24)) or None
        The reference (``None``: the report's path sampled at ``dt``).
    dt : float
        Controller sample period, s.
    substeps : int
        RK4 steps per sample.
    duration : float
        Simulated time, s.
    q0, qd0 : (4,) arrays or None
        Initial joint positions (rad, m) and velocities (rad/s, m/s); ``None``: the reference's start.
    speed_limit : float or (4,) array
        Joint speeds beyond which the run counts as diverged, rad/s and m/s.

    Returns
    -------
    Run
        The flat gains, model, state and work of the controller, the plant, the times ``t`` (N,) and rows
        ``ref`` (N, 24) of the run, ``dt``, ``substeps``, ``q0``, ``qd0``, the plant's parameters ``P`` (27,),
        the speed limit (4,) and the logs ``out`` (``q``, ``qd``, ``tau``, ``x`` (N, 4), ``h`` (N, 6), ``state``
        (N, S)).

    Raises
    ------
    ScaraValueError
        For invalid arguments, as :func:`simulate`.
    """
    sample_count(dt, duration)
    gains, model, state, work = _check_controller(controller)
    if plant is None:
        plant = Plant()
    if not isinstance(plant, Plant):
        raise ScaraValueError(f"plant must be a scara.sim.Plant, got {type(plant).__name__}")
    dt, duration, substeps, limit = _check_timing(dt, duration, substeps, speed_limit)
    t, ref = _check_reference(reference, dt, duration)
    n = int(round(duration / dt)) + 1
    t = np.array(t[:n])
    ref = np.array(ref[:n], dtype=float, order="C")  # a writable copy: the law's row argument is writable
    q0 = ref[0, REF_Q : REF_Q + 4].copy() if q0 is None else _vector(q0, "q0", 4)
    qd0 = ref[0, REF_QD : REF_QD + 4].copy() if qd0 is None else _vector(qd0, "qd0", 4)
    P = np.array(plant.true_params.as_array(), dtype=float)
    _check_stiffness(plant, P, q0, dt / substeps)
    out = {"q": np.zeros((n, 4)), "qd": np.zeros((n, 4)), "tau": np.zeros((n, 4)), "x": np.zeros((n, 4)),
           "h": np.zeros((n, WRENCH_SIZE)), "state": np.zeros((n, len(state)))}
    return Run(gains, model, state, work, plant, t, ref, dt, substeps, q0, qd0, P, limit, out)


def _check_timing(dt, duration, substeps, speed_limit):
    """``dt``, ``duration`` (s), ``substeps`` and the speed limit (4,) of :func:`~scara.sim.simulate`, checked."""
    try:
        dt = float(dt)
        duration = float(duration)
    except (TypeError, ValueError):
        raise ScaraValueError(
            f"dt and duration must be numbers in s, got dt = {dt!r}, duration = {duration!r}"
        ) from None
    if not (math.isfinite(dt) and dt > 0):
        raise ScaraValueError(f"dt must be a positive sample period in s, got {dt!r}")
    if not (math.isfinite(duration) and duration >= dt):
        raise ScaraValueError(f"duration must be finite and at least one sample dt = {dt!r} s, got {duration!r}")
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) or substeps < 1:
        raise ScaraValueError(f"substeps must be a positive int, got {substeps!r}")
    limit = np.asarray(speed_limit, dtype=float)
    limit = np.full(4, float(limit)) if limit.ndim == 0 else limit
    if limit.shape != (4,) or np.any(np.isnan(limit)) or np.any(limit <= 0):
        raise ScaraValueError(f"speed_limit must be a positive number or 4 positive numbers, got {speed_limit!r}")
    return dt, duration, int(substeps), np.ascontiguousarray(limit)


def _finish(controller, t, ref, out, status, k, dt):
    """The :class:`.SimResult` of a run, or the :mod:`scara.loop` failure (with the ``k`` samples before) raised."""
    m = len(t) if status == STATUS_OK else k
    time = float(t[min(k, len(t) - 1)])
    result = SimResult(
        t=t[:m], q=out["q"][:m], qd=out["qd"][:m], tau=out["tau"][:m], x=out["x"][:m],
        x_d=ref[:m, REF_X : REF_X + 4].copy(), q_d=ref[:m, REF_Q : REF_Q + 4].copy(), h=out["h"][:m],
        extras=controller.extras(out["state"][:m]), controller=controller.name,
        status="ok" if status == STATUS_OK else failure_status(status, time), dt=dt,
    )
    if status != STATUS_OK:
        raise failure(status, time, result, f"{controller.name} simulation {result.status}")
    return result


def warm_up(controllers):
    """Compile, or load from numba's cache, the engine and the laws of ``controllers`` with a tiny run each.

    The engine knows no controller: the list of what the book runs is kept by
    :func:`scara.experiments.warm_up() <scara.experiments.warmup.warm_up>`, which calls this.

    Parameters
    ----------
    controllers : iterable of scara.loop_interface.Controller
        The controllers whose laws to compile; each runs 2 ms of the report's path at 1 kHz.

    Returns
    -------
    int
        How many controllers ran.

    Raises
    ------
    ScaraValueError
        If ``controllers`` is not an iterable of controllers (checked before anything runs).
    """
    try:
        controllers = list(controllers)
    except TypeError:
        raise ScaraValueError(f"controllers must be an iterable of Controller, got {controllers!r}") from None
    for c in controllers:
        _check_controller(c)
    reference = joint_reference(dt=1e-3, duration=0.01)
    for controller in controllers:
        simulate(controller, reference=reference, duration=0.002)
    return len(controllers)
