"""The experiments of the chapter on the C controller: equality, timing, and what a real loop adds.

* :func:`equality_runs`: the book's runs along the report's path with the numba law and with its C law
  inside the same engine (:func:`scara.sim.c_engine.c_controller`); :func:`torque_difference` of a pair;
* :func:`c_step_times`, :func:`numba_step_times`: nanoseconds per step of a law, each step timed alone
  with the same clock (``scara_bench_clock_ns``, ``CLOCK_MONOTONIC``) on the rows of a run;
* :func:`rt_loop`: the 1 kHz real-time example ``scara/c/examples/rt_loop.c``, built and run, its report
  parsed;
* :func:`quantised_controller`: a controller whose C law sees the joint positions rounded to an
  encoder's resolution and velocities differenced from them, as a real controller does;
* :func:`saturated_run`: a run with drives limited to a share of the torques the path asks for;
* :func:`largest_sample_period`: the longest sample period at which the robust law's boundary layer
  stays smooth (:func:`scara.control.robust.epsilon_min`), and :func:`robust_at_rate`.

Timings depend on the machine and its load; nothing here asserts them.
"""

import ctypes
import subprocess
from functools import cache

import numpy as np
from numba import njit, types

from .. import native
from ..constants import DT, F_D, PATH_DURATION, PAYLOAD
from ..control import adaptive, c_laws, computed_torque, force, parallel, robust
from ..errors import ScaraValueError
from ..loop_interface import LAW_SIG, Controller
from ..params import ScaraParameters
from ..robot import Scara
from ..sim import Plant, joint_reference, simulate
from ..sim.c_engine import c_controller
from ..sim.metrics import chattering_power_fraction, error_stats, torque_total_variation
from ..validate import int_index, real_array, real_scalar
from . import interaction, joint_control

__all__ = [
    "EQUALITY_LAWS", "equality_setup", "equality_runs", "torque_difference", "c_step_times", "numba_step_times",
    "rt_loop", "quantised_controller", "quantised_run", "encoder_resolution", "largest_sample_period", "robust_at_rate",
    "c_function_source", "saturated_run", "inertia_ratio",
]

EQUALITY_LAWS = ("computed_torque", "robust", "adaptive_base", "parallel")
"""The runs of :func:`equality_runs`: one law of each dynamic chapter (parallel: against the plate)."""

_P = native.DOUBLE_P


def equality_setup(name, duration=PATH_DURATION):
    """The book's run of ``name`` along the report's path: controller, plant, reference and start.

    Parameters
    ----------
    name : str
        One of :data:`EQUALITY_LAWS`: computed torque, robust and adaptive (base parameters) control
        with the unknown 4 kg payload, or parallel force/position control against the plate (the path
        projected onto it, starting at rest on the surface); book gains.
    duration : float
        Simulated time, s (> 0).

    Returns
    -------
    controller : scara.loop_interface.Controller
    plant : scara.sim.Plant
    reference : (t (N,), ref (N, 24))
        s and reference rows.
    q0 : (4,) ndarray or None
        Initial joints, rad and m (None: the reference's start).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``name`` is unknown or ``duration`` is not a positive number.
    """
    duration = real_scalar(duration, "duration", positive=True, unit="s")
    if name == "parallel":
        plane = interaction.make_plane()
        ref = interaction.projected_reference(plane, DT, duration)
        ctrl = parallel.controller(parallel.Gains(force.PositionLoopGains()), F_D, model=ScaraParameters())
        return ctrl, interaction.contact_plant(plane), ref, interaction.surface_start(ref[1], plane)
    makers = {"computed_torque": computed_torque.controller, "robust": robust.controller,
              "adaptive_base": adaptive.controller}
    if name not in makers:
        raise ScaraValueError(f"name must be one of {EQUALITY_LAWS}, got {name!r}")
    return makers[name](), Plant(payload=PAYLOAD), joint_reference(DT, duration), None


def equality_runs(names=EQUALITY_LAWS, duration=PATH_DURATION):
    """Each law's book run with the numba law and with its C law in the same engine.

    Parameters
    ----------
    names : sequence of str
        Among :data:`EQUALITY_LAWS` (:func:`equality_setup` says what each runs).
    duration : float
        Simulated time, s (> 0; the report's path lasts 30 s).

    Returns
    -------
    dict
        ``name -> (numba run, C run)``, two :class:`~scara.sim.SimResult` of the same inputs.

    Raises
    ------
    scara.errors.ScaraValueError
        If a name is unknown or ``duration`` is not a positive number.
    """
    runs = {}
    for name in names:
        ctrl, plant, ref, q0 = equality_setup(name, duration)
        runs[name] = tuple(simulate(c, plant, reference=ref, duration=float(ref[0][-1]), q0=q0)
                           for c in (ctrl, c_controller(ctrl)))
    return runs


def torque_difference(pair):
    """``tau_C - tau_numba`` of a pair of runs and the largest torque, for scale.

    Parameters
    ----------
    pair : (SimResult, SimResult)
        The numba run and the C run (a value of :func:`equality_runs`).

    Returns
    -------
    difference : (N, 4) ndarray
        N m and N (joint 3).
    scale : float
        ``max |tau_numba|`` over the run, N m or N.
    """
    numba_run, c_run = pair
    return c_run.tau - numba_run.tau, float(np.abs(numba_run.tau).max())


def _rows(run, ref, steps):
    """The inputs of a law along ``run``: t, q, qd, ref, h (writable C-contiguous copies)."""
    n = len(run.t)
    if steps > 0 and n < 2:
        raise ScaraValueError(f"run must have at least 2 samples, got {n}")
    return [np.array(a, dtype=float) for a in (run.t, run.q, run.qd, ref[:n], run.h)]


def c_step_times(controller, run, ref, steps=100_000):
    """Wall time of each of ``steps`` calls of the C law of ``controller``, timed inside C.

    ``scara_bench_law`` calls the law through a pointer, step ``k`` on row ``k % N`` of the run, and reads
    ``CLOCK_MONOTONIC`` just before and after each call (the clock's own cost, about 0.03 µs, is included).

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        A controller with a C law (:func:`scara.control.c_laws.has_c_law`); its state evolves from step to step.
    run : SimResult
        A run of that controller: its ``t``, ``q``, ``qd`` and ``h`` rows are the inputs.
    ref : (M, 24) array_like
        The run's reference rows (``M >= len(run.t)``).
    steps : int
        Calls (>= 1).

    Returns
    -------
    (steps,) ndarray
        ns per call.

    Raises
    ------
    scara.errors.ScaraValueError
        If an argument is invalid or the law returns a failure status.
    """
    name = c_laws.c_law_name(controller)
    steps = int_index(steps, "steps", low=1)
    ref = real_array(ref, "ref", shape=(None, 24))
    rows = _rows(run, ref, steps)
    law = ctypes.cast(c_laws.c_function(name), c_laws.LAW_POINTER)
    state, work, tau, times = controller.state0.copy(), np.zeros(controller.work_size), np.zeros(4), np.empty(steps)
    gains, model = np.ascontiguousarray(controller.gains), np.ascontiguousarray(controller.model)
    ptr = [a.ctypes.data_as(_P) if a.size else None for a in (*rows, gains, model, state, work, tau, times)]
    status = native.function("scara_bench_law")(law, steps, len(rows[0]), DT, *ptr)
    native.check_status(status, f"scara_{name}_law")
    return times


@cache
def _numba_loop():
    """The njit loop timing a law per call with ``scara_bench_clock_ns`` (compiled once per process)."""
    clock = native.function("scara_bench_clock_ns")
    vec, mat = types.float64[::1], types.float64[:, ::1]
    sig = types.void(types.FunctionType(LAW_SIG), types.int64, types.float64, vec, mat, mat, mat, mat, vec, vec,
                     vec, vec, vec, vec)

    @njit(sig)  # not cached: the clock's address is a constant of this process
    def loop(law, steps, dt, t, q, qd, ref, h, gains, model, state, work, tau, times):
        m = t.shape[0]
        for k in range(steps):
            r = k % m
            t0 = clock()
            law(t[r], dt, q[r], qd[r], ref[r], h[r], gains, model, state, work, tau)
            times[k] = clock() - t0

    return loop


def numba_step_times(controller, run, ref, steps=100_000):
    """Wall time of each of ``steps`` calls of the numba law of ``controller``, in an njit loop.

    The same inputs and clock as :func:`c_step_times`; the law is called as the engine calls it, as a
    first-class function.

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        Its numba law runs; its state evolves from step to step.
    run : SimResult
        The rows of the inputs, as for :func:`c_step_times`.
    ref : (M, 24) array_like
        The run's reference rows.
    steps : int
        Calls (>= 1).

    Returns
    -------
    (steps,) ndarray
        ns per call.

    Raises
    ------
    scara.errors.ScaraValueError
        If an argument is invalid.
    """
    if not isinstance(controller, Controller):
        raise ScaraValueError(f"controller must be a scara.loop_interface.Controller, got {controller!r}")
    steps = int_index(steps, "steps", low=1)
    ref = real_array(ref, "ref", shape=(None, 24))
    t, q, qd, r, h = _rows(run, ref, steps)
    times = np.empty(steps)
    state, work, tau = controller.state0.copy(), np.zeros(controller.work_size), np.zeros(4)
    _numba_loop()(controller.law, steps, DT, t, q, qd, r, h, np.ascontiguousarray(controller.gains),
                  np.ascontiguousarray(controller.model), state, work, tau, times)
    return times


def rt_loop(seconds=1.0):
    """Build and run the 1 kHz real-time example for ``seconds``; its report as a dict.

    Parameters
    ----------
    seconds : float
        Run time, s (0.002 to 60).

    Returns
    -------
    dict
        ``samples``, ``missed_deadlines`` (ints); ``jitter``, ``control_step``, ``plant_step``: (median,
        p99, max) in µs; ``max_abs_error`` (4,) rad and m; ``final_q`` (4,).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``seconds`` is out of range.
    subprocess.CalledProcessError
        If the build or the run fails.
    """
    seconds = real_scalar(seconds, "seconds", positive=True, unit="s")
    if not 0.002 <= seconds <= 60.0:
        raise ScaraValueError(f"seconds must be in [0.002, 60] s, got {seconds!r}")
    subprocess.run(["make", "-s", "-C", str(native.C_DIR), "rt"], check=True, capture_output=True)
    out = subprocess.run([str(native.C_DIR / "build" / "rt_loop"), repr(seconds)], check=True,
                         capture_output=True, text=True).stdout
    fields = {line.split()[0]: line.split()[1:] for line in out.splitlines() if line.strip()}
    number = {k: np.array(v, dtype=float) for k, v in fields.items() if k != "rt_loop"}
    return {
        "samples": int(number["samples"][0]), "missed_deadlines": int(number["missed_deadlines"][0]),
        "jitter": tuple(number["jitter_median_p99_max_us"]),
        "control_step": tuple(number["control_step_median_p99_max_us"]),
        "plant_step": tuple(number["plant_step_median_p99_max_us"]),
        "max_abs_error": number["max_abs_error"], "final_q": number["final_q"],
    }


def encoder_resolution(counts, robot_params=None):
    """Joint-side resolution of encoders of ``counts`` per motor turn, behind the gears ``k_r``.

    Parameters
    ----------
    counts : int
        Counts per motor revolution (>= 1), e.g. 4096 for a 12-bit encoder.
    robot_params : ScaraParameters, optional
        Gear ratios ``k_r`` and ``a1``... of the robot (default the book's). Joint 3's screw is taken as
        converting one motor turn into ``2 pi / k_r3`` metres, as the model's ``k_r3`` (rad/m) states.

    Returns
    -------
    (4,) ndarray
        ``2 pi / (counts k_r)``: rad for joints 1, 2, 4 and m for joint 3.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``counts`` is not a positive integer.
    """
    counts = int_index(counts, "counts", low=1)
    params = ScaraParameters() if robot_params is None else robot_params
    return 2.0 * np.pi / (counts * np.asarray(params.k_r, dtype=float))


@cache
def _quantised_law(name):
    """The numba law of ``LAW_SIG`` that quantises ``q``, differences it and calls ``scara_<name>_law``.

    gains = [resolution (4), the C law's gains]; state = [started, q_prev (4), the C law's state];
    work = [q_m (4), qd_m (4), the C law's work]. A C status other than ``SCARA_OK`` sets ``tau`` to NaN.
    """
    cfunc = c_laws.c_function(name)

    @njit(LAW_SIG, error_model="numpy")  # not cached: the C function's address is a constant of this process
    def law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
        qm, qdm = work[0:4], work[4:8]
        for i in range(4):
            r = gains[i]
            qm[i] = r * np.floor(q[i] / r + 0.5) if r > 0.0 else q[i]
            qdm[i] = (qm[i] - state[1 + i]) / dt if state[0] != 0.0 else 0.0
            state[1 + i] = qm[i]
        state[0] = 1.0
        g, s, w = gains[4:], state[5:], work[8:]
        status = cfunc(t, dt, qm.ctypes, qdm.ctypes, ref.ctypes, h.ctypes, g.ctypes, model.ctypes, s.ctypes,
                       w.ctypes, tau.ctypes)
        if status != 0:
            for i in range(4):
                tau[i] = np.nan

    return law


def quantised_controller(controller, resolution):
    """``controller``'s C law fed as a real controller is: quantised positions, differenced velocities.

    Each sample the measured ``q`` is rounded to a multiple of ``resolution`` (an encoder's step) and the
    velocity is ``(q_m[k] - q_m[k-1]) / dt`` of those rounded positions (zero at the first sample, the
    robot at rest); the law never sees the true ``qd``. ``resolution = 0`` keeps ``q`` exact and still
    differences it.

    Parameters
    ----------
    controller : scara.loop_interface.Controller
        A controller with a C law (:func:`scara.control.c_laws.has_c_law`).
    resolution : float or (4,) array_like
        Quantisation step per joint, rad (m for joint 3), >= 0.

    Returns
    -------
    scara.loop_interface.Controller
        For :func:`scara.sim.simulate`: gains ``[resolution, gains]``, state ``[0, q_prev (4), state]``,
        its extras given the law's own state columns.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``controller`` has no C law or ``resolution`` is negative or not finite.
    """
    name = c_laws.c_law_name(controller)
    res = np.asarray(real_array(resolution, "resolution", nonnegative=True), dtype=float)
    if res.shape not in ((), (1,), (4,)):
        raise ScaraValueError(f"resolution must be a number or 4 numbers, got shape {res.shape}")
    res = np.broadcast_to(res, (4,)).astype(float)
    extras = controller.extras

    def _extras(state):
        return extras(state[:, 5:])

    return Controller(f"{controller.name} (quantised)", _quantised_law(name),
                      np.concatenate([res, controller.gains]), np.asarray(controller.model, dtype=float),
                      np.concatenate([np.zeros(5), controller.state0]), controller.work_size + 8, _extras)


def quantised_run(resolution, law="computed_torque", payload=0.0, duration=10.0, settle=1.0):
    """One run along the report's path with quantised measurements, and its summary.

    Parameters
    ----------
    resolution : float or (4,) array_like
        As :func:`quantised_controller`; ``None`` runs the exact measurements (the C law, true ``q``, ``qd``).
    law : {"computed_torque", "robust"}
        The controller, book gains, its model the robot without payload.
    payload : float
        Mass at the tip, kg (>= 0); the default 0 makes computed torque's model exact, so that the
        measurement alone limits the tracking.
    duration : float
        s (> 0).
    settle : float
        Start of the summary's window, s.

    Returns
    -------
    run : SimResult
    summary : dict
        ``position_max`` (m), ``chattering`` (largest share of torque power above 50 Hz over the
        joints) and ``total_variation`` (4,), N m/s (N/s joint 3), from ``settle`` on.

    Raises
    ------
    scara.errors.ScaraValueError
        For an unknown law or an invalid argument.
    """
    makers = {"computed_torque": computed_torque.controller, "robust": robust.controller}
    if law not in makers:
        raise ScaraValueError(f"law must be one of {tuple(makers)}, got {law!r}")
    ctrl = makers[law]()
    ctrl = c_controller(ctrl) if resolution is None else quantised_controller(ctrl, resolution)
    payload = real_scalar(payload, "payload", nonnegative=True, unit="kg")
    run = simulate(ctrl, Plant(payload=payload), duration=duration)
    return run, _summary(run, settle)


def _summary(run, settle):
    return {"position_max": float(error_stats(run, settle)["position_max"]),
            "chattering": float(np.max(chattering_power_fraction(run, settle=settle))),
            "total_variation": torque_total_variation(run, settle)}


def largest_sample_period(gains=None, gain_ratio=1.0):
    """The longest sample period at which the robust law's boundary layer stays smooth.

    :func:`scara.control.robust.epsilon_min` grows with ``dt``; the answer is the ``dt`` at which it
    reaches the gains' ``epsilon`` (bisection to 1e-12 relative).

    Parameters
    ----------
    gains : scara.control.robust.Gains, optional
        Default the book's.
    gain_ratio : float
        Largest eigenvalue of ``B^-1 B_hat`` (as for ``epsilon_min``; >= 1 for a model that overstates).

    Returns
    -------
    float
        s.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``gain_ratio`` is not positive.
    """
    gains = robust.Gains() if gains is None else gains
    ratio = real_scalar(gain_ratio, "gain_ratio", positive=True)
    lo, hi = 1e-7, 1.0
    while hi - lo > 1e-12 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if robust.epsilon_min(gains, mid, ratio) < gains.epsilon else (lo, mid)
    return lo


def robust_at_rate(dt, duration=10.0, settle=1.0):
    """The robust chapter's run (book gains, 4 kg payload) sampled at ``dt``, and its summary.

    Parameters
    ----------
    dt : float
        Sample period, s (> 0).
    duration : float
        s.
    settle : float
        Start of the summary's window, s.

    Returns
    -------
    run : SimResult
    summary : dict
        As :func:`quantised_run`.

    Raises
    ------
    scara.errors.ScaraValueError
        For an invalid argument.
    """
    run = joint_control.robust_control(dt=dt, duration=duration)
    return run, _summary(run, settle)


def c_function_source(name, file="scara_model.c"):
    """The text of the C function ``name`` as it stands in ``scara/c/<file>``, from its comment to its brace.

    Parameters
    ----------
    name : str
        The C function's name, e.g. ``"scara_gravity"``.
    file : str
        A source file of ``scara/c`` (default the generated model).

    Returns
    -------
    str
        The comment line above the definition (if any), the definition and its body.

    Raises
    ------
    scara.errors.ScaraValueError
        If the file or the function does not exist.
    """
    path = native.C_DIR / str(file)
    if path.parent != native.C_DIR or not path.is_file():
        raise ScaraValueError(f"file must be a source file of {native.C_DIR}, got {file!r}")
    lines = path.read_text().splitlines()
    starts = [i for i, line in enumerate(lines) if line.split("(")[0].split()[-1:] == [str(name)]
              and not line.rstrip().endswith(";")]
    if not starts:
        raise ScaraValueError(f"name must be a function defined in {file}, got {name!r}")
    first = starts[0] - 1 if starts[0] > 0 and lines[starts[0] - 1].startswith("/*") else starts[0]
    last = next(i for i in range(starts[0], len(lines)) if lines[i] == "}")
    return "\n".join(lines[first : last + 1])


def saturated_run(fraction, law="robust", payload=PAYLOAD, duration=PATH_DURATION, settle=1.0):
    """The book's run of ``law`` with the drives of joints 1, 2 and 4 limited to a share of its peak torques.

    The peaks are those of the unlimited run (the C law in the engine, 4 kg payload); joint 3 keeps
    twice its peak, as a drive sized for the weight it carries would (below the weight the arm falls).

    Parameters
    ----------
    fraction : float
        Limit of joints 1, 2 and 4 as a share of their peak torque in the unlimited run, in (0, 1].
    law : {"computed_torque", "robust"}
        The controller, book gains, its model without the payload.
    payload : float
        kg (>= 0).
    duration : float
        s (> 0).
    settle : float
        Start of the summary's window, s.

    Returns
    -------
    run : SimResult
    summary : dict
        As :func:`quantised_run`, plus ``limits`` (4,), N m and N, and ``saturated`` (4,): the share of
        samples at which each joint's torque sits at its limit.

    Raises
    ------
    scara.errors.ScaraValueError
        For an unknown law or an invalid argument.
    """
    makers = {"computed_torque": computed_torque.controller, "robust": robust.controller}
    if law not in makers:
        raise ScaraValueError(f"law must be one of {tuple(makers)}, got {law!r}")
    fraction = real_scalar(fraction, "fraction", positive=True, high=1.0)
    payload = real_scalar(payload, "payload", nonnegative=True, unit="kg")
    ctrl = c_controller(makers[law]())
    free = simulate(ctrl, Plant(payload=payload), duration=duration)
    limits = fraction * np.abs(free.tau).max(axis=0)
    limits[2] = 2.0 * np.abs(free.tau[:, 2]).max()
    run = simulate(ctrl, Plant(payload=payload, torque_limit=tuple(limits)), duration=duration)
    summary = _summary(run, settle)
    summary["limits"] = limits
    summary["saturated"] = np.mean(np.abs(run.tau) >= limits * (1.0 - 1e-12), axis=0)
    return run, summary


def inertia_ratio(q, payload=PAYLOAD):
    """How much the robust law's model overstates the inertia at each pose: the largest eigenvalue of ``B^-1 B_hat``.

    ``B_hat`` is the diagonal of the book's robot's inertia without the payload (the robust chapter's
    model), ``B`` the inertia of the robot carrying ``payload``; this is the ``gain_ratio`` of
    :func:`scara.control.robust.epsilon_min` pose by pose (its workspace maximum is the robust chapter's 5.9).

    Parameters
    ----------
    q : (N, 4) array_like
        Joint positions, rad and m.
    payload : float
        kg (>= 0).

    Returns
    -------
    (N,) ndarray
        Dimensionless.

    Raises
    ------
    scara.errors.ScaraValueError
        For an invalid argument.
    """
    q = real_array(q, "q", shape=(None, 4))
    payload = real_scalar(payload, "payload", nonnegative=True, unit="kg")
    model, truth = Scara(), Scara(ScaraParameters().with_payload(payload))
    out = np.empty(len(q))
    for k, qk in enumerate(q):
        B_hat = np.diag(np.diag(model.inertia(qk)))
        out[k] = np.max(np.linalg.eigvals(np.linalg.solve(truth.inertia(qk), B_hat)).real)
    return out
