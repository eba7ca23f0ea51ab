"""Joint-space control with an unknown payload: robust (report section 6) and adaptive (section 7) control,
and their comparison with PD plus gravity and computed torque.

Every gain is a keyword whose default (``None``) is the controller's ``Gains`` default. Runs return a
:class:`scara.sim.SimResult`; sweeps and the comparison return rows (lists of dicts).
"""

import numpy as np

from .. import study
from ..constants import DT, PATH_DURATION, PAYLOAD
from ..control import adaptive as _adaptive
from ..control import computed_torque as _computed_torque
from ..control import pd_gravity as _pd_gravity
from ..control import robust as _robust
from ..errors import ScaraValueError, SimulationDiverged
from ..loop_interface import REF_Q, REF_QD
from ..robot import as_robot
from ..sim import (
    Plant,
    chattering_power_fraction,
    error_stats,
    joint_reference,
    simulate,
    torque_rms,
    torque_total_variation,
)
from ..validate import flag, int_index, real_array
from .warmup import warm_up

__all__ = [
    "FRICTION", "SETTLE", "robust_control", "adaptive_control", "joint_space_comparison", "tracking_error_norm",
    "robust_epsilon_sweep", "robust_rho_sweep", "adaptive_payload_sweep", "adaptation_gain_bisection",
    "ROBUST_ROW", "robust_sweep_row", "PAYLOAD_ROW", "PAYLOAD_ROW_OPTIONS", "adaptive_payload_row",
]

FRICTION = {"viscous": (2.0, 1.0, 5.0, 0.01), "coulomb": (1.0, 0.5, 5.0, 0.005)}
"""Joint friction of the runs with ``friction=True``: viscous N m s/rad (N s/m), Coulomb N m (N)."""
SETTLE = 1.0
"""Time left out of the error statistics (the start-up transient), s."""


def _plant(payload, friction, robot):
    flag(friction, "friction")
    return Plant(params=robot.params, payload=payload, **(FRICTION if friction else {}))


def _model(model, robot):
    """The controller's model: ``model`` if given, else the robot run (without the payload)."""
    return robot.params if model is None else model


def _reference(dt, duration, robot):
    t, ref = joint_reference(dt, duration, robot=robot)
    return np.arange(len(ref)) * dt, ref


def _changes(**values):
    return {k: v for k, v in values.items() if v is not None}


@study.experiment(warm=warm_up)
def robust_control(epsilon=None, rho=None, K_P=None, K_D=None, P=None, payload=PAYLOAD, duration=PATH_DURATION,
                   dt=DT, friction=False, model=None, robot=None):
    """The report's robust control (Fig. 11-12): diagonal model without payload, unit-vector term.

    Parameters
    ----------
    epsilon : float, optional
        Width of the boundary layer on ``||z||`` (units of ``z``); ``None`` here and below: the
        :class:`scara.control.robust.Gains` default.
    rho : float, optional
        Amplitude of the unit-vector term, rad/s^2 (m/s^2 for joint 3).
    K_P, K_D : float or 4 floats, optional
        Position (1/s^2) and velocity (1/s) gains.
    P : float or 8 floats, optional
        ``P = diag(P)`` of the Lyapunov equation.
    payload : float
        Mass at the end-effector the controller does not know, kg.
    duration, dt : float
        Simulated time and controller period, s.
    friction : bool
        Add the joint friction :data:`FRICTION` to the plant.
    model : ScaraParameters, optional
        The controller's model (default: ``robot`` without payload).
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's): the plant's robot, to which the ``payload`` is added, and
        unless ``model`` is given the controller's model.

    Returns
    -------
    scara.sim.SimResult
    """
    robot = as_robot(robot)
    gains = _robust.Gains(**_changes(epsilon=epsilon, rho=rho, K_P=K_P, K_D=K_D, P=P))
    ctrl = _robust.controller(gains, _model(model, robot))
    return simulate(ctrl, _plant(payload, friction, robot), dt=dt, duration=duration,
                    reference=_reference(dt, duration, robot))


def _adaptive_gains(K_pi, K_D, Lambda, parameters):
    changes = _changes(K_D=K_D, Lambda=Lambda)
    if isinstance(K_pi, str):
        if K_pi != "payload":
            raise ScaraValueError(f"K_pi must be a number, n numbers or 'payload', got {K_pi!r}")
        return _adaptive.Gains.payload_only(parameters, **changes)
    return _adaptive.Gains(**_changes(K_pi=K_pi), **changes)


@study.experiment(warm=warm_up)
def adaptive_control(K_pi=None, K_D=None, Lambda=None, payload=PAYLOAD, duration=PATH_DURATION, dt=DT,
                     parameters="base", friction=False, model=None, robot=None):
    """The report's adaptive control (Fig. 13-14): Slotine-Li, estimate started from the model without payload.

    Parameters
    ----------
    K_pi : float, n floats or "payload"
        Adaptation gains; ``None``: equal eigenvalues (``Gains().K_pi``); ``"payload"``: only the
        payload-carrying parameter adapts (:meth:`scara.control.adaptive.Gains.payload_only`).
    K_D : float or 4 floats, optional
        Derivative gain, N m s/rad (N s/m for joint 3); ``None``: the :class:`scara.control.adaptive.Gains` default.
    Lambda : float or 4 floats, optional
        ``Lambda``, 1/s: ``e`` decays like ``exp(-Lambda t)`` once ``sigma = 0``.
    payload : float
        Mass at the end-effector, kg.
    duration, dt : float
        s.
    parameters : {"base", "full"}
        The 8 base parameters or the report's 20.
    friction : bool
        Add :data:`FRICTION` to the plant.
    model : ScaraParameters, optional
        The model the estimate starts from (default: ``robot`` without payload).
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's), as for :func:`robust_control`.

    Returns
    -------
    scara.sim.SimResult
        ``extras["pi_hat"]`` (N, n): the estimate over time.
    """
    robot = as_robot(robot)
    gains = _adaptive_gains(K_pi, K_D, Lambda, parameters)
    ctrl = _adaptive.controller(gains, _model(model, robot), parameters)
    reference = _reference(dt, duration, robot)
    return simulate(ctrl, _plant(payload, friction, robot), dt=dt, duration=duration, reference=reference)


def tracking_error_norm(result, robot=None):
    """``||xi|| = ||[q_d - q; qd_d - qd]||`` of a run on the report's path, (N,) (mixed rad, m, rad/s, m/s).

    Parameters
    ----------
    result : scara.sim.SimResult
        A run that followed the report's joint path (:func:`scara.sim.joint_reference`) from ``t = 0``,
        e.g. of :func:`robust_control` or :func:`adaptive_control`; the reference is rebuilt at its
        ``result.dt`` (s) up to ``result.t[-1]`` (s) and compared with ``result.q``, ``result.qd``.
    robot : Scara or ScaraParameters, optional
        The robot the run was made with (default the book's): its inverse kinematics gives ``q_d``.

    Returns
    -------
    (N,) ndarray
        ``||xi||`` at each sample (mixed rad, m, rad/s, m/s).
    """
    _, ref = joint_reference(result.dt, float(result.t[-1]), robot=as_robot(robot))
    n = len(result.t)
    e = ref[:n, REF_Q : REF_Q + 4] - result.q
    ed = ref[:n, REF_QD : REF_QD + 4] - result.qd
    return np.linalg.norm(np.hstack([e, ed]), axis=1)


def _summary(result, settle=SETTLE):
    s = error_stats(result, settle)
    return {
        "position_rms": s["position_rms"], "position_max": s["position_max"],
        "orientation_max": s["orientation_max"],
        "torque_rms": tuple(float(v) for v in torque_rms(result, settle)),
        "chattering": float(np.max(chattering_power_fraction(result, settle=settle))),
        "total_variation": tuple(float(v) for v in torque_total_variation(result, settle)),
    }


def joint_space_comparison(payload=PAYLOAD, friction=(False, True), duration=PATH_DURATION, dt=DT, robot=None):
    """PD plus gravity, computed torque (exact model, payload included), robust and adaptive, side by side.

    PD plus gravity, robust and adaptive believe the model without payload; computed torque knows it.
    Every controller runs with its book defaults (adaptive: payload-only ``K_pi``).

    Parameters
    ----------
    payload : float
        kg.
    friction : tuple of bool
        Plants to run: without and/or with :data:`FRICTION`.
    duration, dt : float
        s.
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's): every controller's model (computed torque's with the
        payload) and the plant's robot.

    Returns
    -------
    list of dict
        One row per controller and friction setting: ``controller``, ``friction``, ``position_rms``,
        ``position_max`` (m, after :data:`SETTLE`), ``orientation_max`` (rad), ``torque_rms`` (4,),
        ``chattering`` (largest fraction of torque power above 50 Hz over the joints),
        ``total_variation`` (4,) per second.
    """
    robot = as_robot(robot)
    reference = _reference(dt, duration, robot)
    truth = _plant(payload, False, robot).true_params
    model = robot.params
    controllers = {
        "PD + gravity": _pd_gravity.controller(model=model),
        "computed torque (exact)": _computed_torque.controller(model=truth),
        "robust": _robust.controller(model=model),
        "adaptive": _adaptive.controller(_adaptive.Gains.payload_only(), model=model),
    }
    rows = []
    for fr in friction:
        plant = _plant(payload, fr, robot)
        for name, ctrl in controllers.items():
            r = simulate(ctrl, plant, dt=dt, duration=duration, reference=reference)
            rows.append({"controller": name, "friction": bool(fr), **_summary(r)})
    return rows


ROBUST_GAINS = ("epsilon", "rho", "K_P", "K_D", "P")
"""Keywords of :func:`robust_control` that are gains (the fields of :class:`scara.control.robust.Gains`)."""


ROBUST_ROW = ("xi_rms", "xi_max", "xi_max_all", "xi_bound", "eta_max", "chattering", "total_variation",
              "position_rms")
"""The numbers of a row of the robust sweeps (:func:`robust_sweep_row`)."""


@study.experiment(returns=ROBUST_ROW, warm=warm_up)
def robust_sweep_row(epsilon=None, rho=None, K_P=None, K_D=None, P=None, payload=PAYLOAD, duration=PATH_DURATION,
                     dt=DT, friction=False, model=None, robot=None):
    """One run of :func:`robust_control` summed up as a row of the robust sweeps (the arguments are its).

    Parameters
    ----------
    epsilon, rho, K_P, K_D, P : optional
        The robust gains, as for :func:`robust_control` (units of ``z``; rad/s^2; 1/s^2; 1/s; -).
    payload : float
        Mass at the end-effector the controller does not know, kg.
    duration, dt : float
        Simulated time and controller period, s.
    friction : bool
        Joint friction in the plant.
    model : ScaraParameters, optional
        The controller's model.
    robot : Scara or ScaraParameters, optional
        The robot run.

    Returns
    -------
    dict
        The numbers :data:`ROBUST_ROW` (their meaning: :func:`robust_epsilon_sweep`).
    """
    robot = as_robot(robot)
    kw = _changes(epsilon=epsilon, rho=rho, K_P=K_P, K_D=K_D, P=P)
    r = robust_control(payload=payload, duration=duration, dt=dt, friction=friction, model=model, robot=robot, **kw)
    xi = tracking_error_norm(r, robot)
    late = r.t >= SETTLE
    s = _summary(r)
    g = _robust.Gains(**kw)
    return {
        "xi_rms": float(np.sqrt(np.mean(xi[late] ** 2))), "xi_max": float(xi[late].max()),
        "xi_max_all": float(xi.max()), "xi_bound": _robust.error_bound(g.epsilon, g),
        "eta_max": float(_robust.eta_norm(r.q, r.qd, r.tau, _plant(payload, False, robot).true_params,
                                          model=_model(model, robot)).max()),
        "chattering": s["chattering"], "total_variation": float(np.sum(s["total_variation"])),
        "position_rms": s["position_rms"],
    }


def _robust_rows(settings, payload, duration, dt, friction, model, robot, gains, swept):
    """The sweep's rows, one run per setting, through the study runner
    (:func:`scara.study.run_study() <scara.study.runner.run_study>`)."""
    unknown = sorted(set(gains) - set(ROBUST_GAINS) | set(gains) & {swept})
    if unknown:
        allowed = [g for g in ROBUST_GAINS if g != swept]
        raise ScaraValueError(f"unknown keyword {unknown[0]!r} for a sweep over {swept}: the gains are {allowed}")
    fixed = {**_changes(**gains), "payload": payload, "duration": duration, "dt": dt, "friction": friction,
             "model": model, "robot": as_robot(robot)}
    table = study.run_study(robust_sweep_row, [{swept: float(v)} for v in settings], list(ROBUST_ROW), fixed=fixed,
                            progress=False)
    return [{swept: float(row[swept]), **{k: float(row[k]) for k in ROBUST_ROW}}
            for row in table.to_dict(orient="records")]


def robust_epsilon_sweep(epsilons=(1e-4, 3e-4, 1e-3, 1e-2), payload=PAYLOAD, duration=PATH_DURATION, dt=DT,
                         friction=False, model=None, robot=None, **gains):
    """The boundary-layer trade-off: tracking error against chattering for several ``epsilon``.

    Parameters
    ----------
    epsilons : sequence of float
        Boundary-layer widths to run (units of ``z``), each > 0.
    payload : float
        Mass hung at the end-effector of the plant, kg.
    duration, dt : float
        Length and controller period of each run, s.
    friction : bool
        Joint friction in the plant.
    model : ScaraParameters, optional
        What the controller believes (default: the robot without payload).
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's).
    **gains
        Other robust gains (``rho``, ``K_P``, ``K_D``, ``P``); any other keyword is refused.

    Returns
    -------
    list of dict
        Per value: ``epsilon``, ``xi_rms``, ``xi_max`` (of ``||[e; ed]||`` after :data:`SETTLE`), ``xi_max_all``
        (whole run), ``xi_bound`` (:func:`scara.control.robust.error_bound`), ``eta_max`` (largest ``||eta||``
        of the run), ``chattering`` (largest fraction of torque power above 50 Hz), ``total_variation`` (sum
        over joints, per second), ``position_rms`` (m).

    Raises
    ------
    scara.errors.ScaraValueError
        If an ``epsilon``, gain, ``dt`` or ``duration`` is invalid, before running.
    """
    epsilons = real_array(epsilons, "epsilons", shape=(None,), positive=True)
    return _robust_rows(epsilons, payload, duration, dt, friction, model, robot, gains, "epsilon")


def robust_rho_sweep(rhos=(0.25, 0.5, 1.0, 2.0, 5.0, 10.0), payload=PAYLOAD, duration=PATH_DURATION, dt=DT,
                     friction=False, model=None, robot=None, **gains):
    """The same rows as :func:`robust_epsilon_sweep`, over ``rho`` (key ``rho``): which rho works.

    Parameters
    ----------
    rhos : sequence of float
        Amplitudes ``rho`` of the unit-vector term to run, rad/s^2 (m/s^2 for joint 3), each > 0.
        Default ``(0.25, 0.5, 1.0, 2.0, 5.0, 10.0)``; the book's default is ``Gains().rho`` = 10.
    payload : float
        Mass at the end-effector the controller does not know, kg. Default 4.
    duration, dt : float
        Simulated time and controller period, s. Default 30 s and 1 ms.
    friction : bool
        Add the joint friction :data:`FRICTION` to the plant.
    model : ScaraParameters, optional
        The controller's model (default: the robot without payload).
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's), as for :func:`robust_control`.
    **gains
        Other robust gains forwarded to :func:`robust_control`: ``epsilon`` (units of ``z``), ``K_P``
        (1/s^2), ``K_D`` (1/s), ``P``; omitted or ``None``, the default of
        :class:`scara.control.robust.Gains`. Any other keyword is refused.

    Returns
    -------
    list of dict
        One row per ``rho``, with the keys of :func:`robust_epsilon_sweep`'s rows and ``rho``.

    Raises
    ------
    scara.errors.ScaraValueError
        If a ``rho``, gain, ``dt`` or ``duration`` is invalid, before running.
    """
    rhos = real_array(rhos, "rhos", shape=(None,), positive=True)
    return _robust_rows(rhos, payload, duration, dt, friction, model, robot, gains, "rho")


def adaptive_payload_sweep(payloads=(1.0, 4.0, 7.0), K_pi="payload", duration=PATH_DURATION, dt=DT,
                           parameters="base", robot=None, **gains):
    """Final estimate of the payload-carrying parameter against its true value, per payload.

    Parameters
    ----------
    payloads : sequence of float
        Masses at the end-effector, kg, one run each. Default ``(1.0, 4.0, 7.0)``.
    K_pi : float, n floats, "payload" or None
        Adaptation gains as for :func:`adaptive_control`. Default ``"payload"``: only the
        payload-carrying parameter adapts (:meth:`scara.control.adaptive.Gains.payload_only`).
    duration, dt : float
        Simulated time and controller period, s. Default 30 s and 1 ms.
    parameters : {"base", "full"}
        The 8 base parameters (the estimate compared is the vertical-stage mass, kg) or the report's 20
        (``m_l4``, kg); :data:`scara.control.adaptive.PAYLOAD_INDEX`. Default ``"base"``.
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's), as for :func:`adaptive_control`.
    **gains
        Other keywords forwarded to :func:`adaptive_control`: the gains ``K_D`` (N m s/rad, N s/m for
        joint 3) and ``Lambda`` (1/s), omitted or ``None`` for the default of
        :class:`scara.control.adaptive.Gains` (also ``friction`` and ``model``, as there).

    Returns
    -------
    list of dict
        ``payload``, ``estimate`` (final), ``truth``, ``relative_error``, ``position_rms`` (m, after :data:`SETTLE`).

    Raises
    ------
    scara.errors.ScaraValueError
        If a payload, gain, ``dt`` or ``duration`` is invalid, before running.
    """
    _adaptive.initial_estimate(None, parameters)  # checks ``parameters``
    payloads = real_array(payloads, "payloads", shape=(None,), nonnegative=True, unit="kg")
    fixed = {**gains, "K_pi": K_pi, "duration": duration, "dt": dt, "parameters": parameters, "robot": as_robot(robot)}
    unknown = sorted(set(gains) - set(PAYLOAD_ROW_OPTIONS))
    if unknown:
        raise ScaraValueError(f"unknown keyword {unknown[0]!r} for the payload sweep: the others are "
                              f"{list(PAYLOAD_ROW_OPTIONS)}")
    table = study.run_study(adaptive_payload_row, [{"payload": float(m)} for m in payloads], list(PAYLOAD_ROW),
                            fixed=fixed, progress=False)
    return [{"payload": float(row["payload"]), **{k: float(row[k]) for k in PAYLOAD_ROW}}
            for row in table.to_dict(orient="records")]


PAYLOAD_ROW = ("estimate", "truth", "relative_error", "position_rms")
"""The numbers of a row of :func:`adaptive_payload_sweep` (:func:`adaptive_payload_row`)."""
PAYLOAD_ROW_OPTIONS = ("K_D", "Lambda", "friction", "model")
"""The keywords :func:`adaptive_payload_sweep` passes on to :func:`adaptive_control` besides its own."""


@study.experiment(returns=PAYLOAD_ROW, warm=warm_up)
def adaptive_payload_row(payload=PAYLOAD, K_pi="payload", K_D=None, Lambda=None, duration=PATH_DURATION, dt=DT,
                         parameters="base", friction=False, model=None, robot=None):
    """One run of :func:`adaptive_control` summed up as a row of :func:`adaptive_payload_sweep` (its arguments).

    Parameters
    ----------
    payload : float
        Mass at the end-effector, kg.
    K_pi, K_D, Lambda : optional
        The adaptive gains, as for :func:`adaptive_control`.
    duration, dt : float
        Simulated time and controller period, s.
    parameters : {"base", "full"}
        The estimated parameter vector.
    friction : bool
        Joint friction in the plant.
    model : ScaraParameters, optional
        The model the estimate starts from.
    robot : Scara or ScaraParameters, optional
        The robot run.

    Returns
    -------
    dict
        The numbers :data:`PAYLOAD_ROW` (their meaning: :func:`adaptive_payload_sweep`).
    """
    robot = as_robot(robot)
    i = _adaptive.PAYLOAD_INDEX[parameters]
    r = adaptive_control(K_pi=K_pi, K_D=K_D, Lambda=Lambda, payload=payload, duration=duration, dt=dt,
                         parameters=parameters, friction=friction, model=model, robot=robot)
    truth = _adaptive.initial_estimate(_plant(payload, False, robot).true_params, parameters)[i]
    est = float(r.extras["pi_hat"][-1, i])
    return {"estimate": est, "truth": float(truth), "relative_error": abs(est - truth) / truth,
            "position_rms": _summary(r)["position_rms"]}


def adaptation_gain_bisection(K_pi=None, parameters="base", payload=PAYLOAD, duration=10.0, dt=DT, steps=12,
                              K_D=None, Lambda=None, robot=None):
    """Largest stable adaptation found by simulation: bisect the factor ``c`` (``K_pi -> K_pi / c``).

    A run counts as stable when it finishes without :class:`~scara.errors.SimulationDiverged`. The bracket starts from
    the
    frozen-regressor bound :func:`scara.control.adaptive.adaptation_gain_limit` (``c_lin``), widened by
    factors of 10 until it holds a stable and an unstable factor.

    Parameters
    ----------
    K_pi : float, n floats, "payload" or None
        Adaptation gains the factor ``c`` scales, as for :func:`adaptive_control`. Default ``None``:
        equal eigenvalues, ``Gains().K_pi``.
    parameters : {"base", "full"}
        The 8 base parameters or the report's 20. Default ``"base"``.
    payload : float
        Mass at the end-effector the controller does not know, kg. Default 4.
    duration, dt : float
        Simulated time of each trial run and controller period, s. Default 10 s and 1 ms.
    steps : int
        Bisection steps (on a log scale) once the bracket holds. Default 12.
    K_D, Lambda : float or 4 floats, optional
        The gains ``K_D`` (N m s/rad, N s/m for joint 3) and ``Lambda`` (1/s), kept fixed while ``K_pi``
        is scaled; ``None``, the default of :class:`scara.control.adaptive.Gains`.
    robot : Scara or ScaraParameters, optional
        The robot run (default the book's), as for :func:`adaptive_control`.

    Returns
    -------
    dict
        ``c_sim`` (largest stable factor found), ``c_unstable`` (smallest unstable one), ``c_lin``.

    Raises
    ------
    scara.errors.ScaraValueError
        If no stable adaptation gain is found down to the lowest scale tried.
    """
    steps = int_index(steps, "steps", low=0)
    robot = as_robot(robot)
    g = _adaptive_gains(K_pi, K_D, Lambda, parameters)
    _, ref = _reference(dt, duration, robot)
    c_lin = _adaptive.adaptation_gain_limit(ref, dt, g, plant=_plant(payload, False, robot).true_params,
                                            model=robot.params, parameters=parameters)
    base = np.asarray(g.K_pi, dtype=float)

    def stable(c):
        k = base / c
        try:
            adaptive_control(K_pi=float(k) if k.ndim == 0 else tuple(k), K_D=g.K_D, Lambda=g.Lambda, payload=payload,
                             duration=duration, dt=dt, parameters=parameters, robot=robot)
        except SimulationDiverged:
            return False
        return True

    lo = c_lin if 0 < c_lin < 1e8 else 1.0
    for _ in range(12):
        if stable(lo):
            break
        lo /= 10.0
    else:
        raise ScaraValueError(
            f"no stable adaptation found down to c = {lo:.3g}: K_D or Lambda are too large for dt = {dt!r}"
        )
    hi = lo * 10.0
    for _ in range(12):
        if not stable(hi):
            break
        lo, hi = hi, hi * 10.0
    else:
        return {"c_sim": float(lo), "c_unstable": np.inf, "c_lin": float(c_lin)}
    for _ in range(steps):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return {"c_sim": float(lo), "c_unstable": float(hi), "c_lin": float(c_lin)}
