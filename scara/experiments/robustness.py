"""How robust is robust: the joint-space controllers over thousands of plants drawn from a stated uncertainty.

The controllers of the motion-control, robust and adaptive chapters believe the nominal model (the
book's robot without payload or friction); the plant they drive is drawn from :data:`UNCERTAINTY`:

* :func:`draw_plants`: a Latin hypercube sample of the 17 uncertain parameters, one row per plant;
* :func:`uncertain_run`: one controller on one such plant along the report's path (an experiment of
  :mod:`scara.study`);
* :func:`robustness_study`: every controller on every plant, one row of metrics per run;
* :func:`spec_probability`, :func:`parameter_influence`: the probability of meeting a specification and
  which parameter matters most (Spearman's rank correlation);
* :func:`worst_plant`, :func:`rerun`: the worst plant found, and its run again in full.
"""

import dataclasses
from typing import NamedTuple

import numpy as np
import pandas as pd
from scipy.stats import binomtest, qmc, spearmanr

from .. import study
from ..constants import DT, PAYLOAD
from ..control import adaptive as _adaptive
from ..control import computed_torque as _computed_torque
from ..control import robust as _robust
from ..errors import ScaraValueError
from ..robot import as_robot
from ..sim import Plant, simulate
from ..validate import choice, int_index, real_scalar
from .joint_control import FRICTION, _reference

__all__ = [
    "Uncertain", "UNCERTAINTY", "PARAMETERS", "CONTROLLERS", "STUDY_DURATION", "STUDY_METRICS", "draw_plants",
    "uncertain_run", "robustness_study", "spec_probability", "parameter_influence", "worst_plant", "rerun",
    "warm_kernels",
]


class Uncertain(NamedTuple):
    """One uncertain parameter of the plant, uniformly distributed on ``[low, high]``.

    Parameters
    ----------
    name : str
        Its keyword in :func:`uncertain_run` and its column in :func:`draw_plants`.
    symbol : str
        The quantity it sets, in the book's notation (LaTeX).
    low, high : float
        Bounds of the uniform distribution, in ``unit``.
    unit : str
        Its unit (``"1"`` for a factor on a nominal value).
    description : str
        What it is, in words.
    """

    name: str
    symbol: str
    low: float
    high: float
    unit: str
    description: str


def _uncertainty():
    rows = [Uncertain("payload", "m_p", 0.0, 8.0, "kg", "mass hung at the end-effector")]
    for i in range(4):
        j = i + 1
        rows.append(Uncertain(f"m_scale_{j}", f"m_{{l_{j}}} / \\bar m_{{l_{j}}}", 0.8, 1.2, "1",
                              f"factor on the mass of link {j}"))
    for i in range(4):
        j = i + 1
        rows.append(Uncertain(f"I_scale_{j}", f"I_{{l_{j}}} / \\bar I_{{l_{j}}}", 0.8, 1.2, "1",
                              f"factor on the moment of inertia of link {j}"))
    for kind, symbol, units, what in (("viscous", "b_{{{}}}", ("N m s/rad", "N s/m"), "viscous friction"),
                                      ("coulomb", "f_{{c,{}}}", ("N m", "N"), "Coulomb friction")):
        for i in range(4):
            j = i + 1
            unit = units[1] if i == 2 else units[0]
            rows.append(Uncertain(f"{kind}_{j}", symbol.format(j), 0.0, 2.0 * FRICTION[kind][i], unit,
                                  f"{what} of joint {j}"))
    return {u.name: u for u in rows}


UNCERTAINTY = _uncertainty()
"""The stated uncertainty of the plant, name -> :class:`Uncertain`, every one uniform and independent.

The payload (the report's unknown mass) anywhere from nothing to twice the report's 4 kg; every link's
mass and moment of inertia within +-20 % of the book's value; each joint's viscous and Coulomb friction
from none to twice the chapter's :data:`~scara.experiments.joint_control.FRICTION` (viscous 2, 1, 5,
0.01 N m s/rad or N s/m; Coulomb 1, 0.5, 5, 0.005 N m or N). The geometry, the motors and the gears are
known: they come from drawings and data sheets, the payload and friction from the job and the wear."""

PARAMETERS = tuple(UNCERTAINTY)
"""The names of the 17 uncertain parameters, in the order of :data:`UNCERTAINTY`."""

CONTROLLERS = ("computed_torque", "robust", "adaptive")
"""The controllers of the study: computed torque (motion-control chapter), robust and adaptive control."""

STUDY_DURATION = 8.0
"""Simulated time of each run of the book's study, s: the path's first two moves, from rest to rest."""

STUDY_METRICS = ("position_rms", "position_max", "torque_peak", "torque_peak_1", "torque_peak_2", "torque_peak_3",
                 "torque_peak_4")
"""The metrics of :func:`robustness_study` (of :data:`scara.study.METRICS <scara.study.metrics.METRICS>`)."""

def draw_plants(n, seed=0):
    """``n`` plants drawn from :data:`UNCERTAINTY` by Latin hypercube sampling, one row each.

    Each parameter's range is cut into ``n`` strata of equal probability and each stratum holds exactly
    one of the ``n`` plants (scrambled, ``scipy.stats.qmc.LatinHypercube``): every parameter's
    marginal is covered evenly however many dimensions there are (17 here), which a plain random draw
    of a few thousand points does only up to clusters and gaps of order ``1 / sqrt(n)``.

    Parameters
    ----------
    n : int
        Number of plants, >= 1.
    seed : int
        Seed of the draw, >= 0: the same seed gives the same plants.

    Returns
    -------
    pandas.DataFrame
        ``n`` rows, one column per parameter of :data:`UNCERTAINTY` (in its units), index ``plant``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``n`` or ``seed`` is not an integer in range.

    Examples
    --------
    >>> plants = draw_plants(4, seed=1)
    >>> plants.shape, bool(plants["payload"].between(0.0, 8.0).all())
    ((4, 17), True)
    """
    n = int_index(n, "n", low=1)
    seed = int_index(seed, "seed", low=0)
    u = qmc.LatinHypercube(d=len(PARAMETERS), rng=np.random.default_rng(seed)).random(n)
    low = np.array([UNCERTAINTY[p].low for p in PARAMETERS])
    high = np.array([UNCERTAINTY[p].high for p in PARAMETERS])
    frame = pd.DataFrame(low + u * (high - low), columns=list(PARAMETERS))
    frame.index.name = "plant"
    return frame


def warm_kernels():
    """Compile, or load from numba's cache, the engine and the laws :func:`uncertain_run` uses.

    Run once on each worker of a study before its first run.

    Returns
    -------
    int
        How many controllers were warmed (3).
    """
    from ..sim import warm_up

    return warm_up([_computed_torque.controller(), _robust.controller(), _adaptive.controller()])


def _controller(name, model):
    if name == "computed_torque":
        return _computed_torque.controller(None, model)
    if name == "robust":
        return _robust.controller(None, model)
    return _adaptive.controller(_adaptive.Gains.payload_only(), model, "base")


def _perturbed_plant(robot, values):
    for name, value in values.items():
        u = UNCERTAINTY[name]
        values[name] = real_scalar(value, name, unit=u.unit)
        if not u.low <= values[name] <= u.high:
            raise ScaraValueError(f"{name} must be in [{u.low:g}, {u.high:g}] {u.unit} ({u.description}), "
                                  f"got {value!r}")
    p = robot.params
    m_l = tuple(m * values[f"m_scale_{i + 1}"] for i, m in enumerate(p.m_l))
    I_l = tuple(v * values[f"I_scale_{i + 1}"] for i, v in enumerate(p.I_l))
    return Plant(params=dataclasses.replace(p, m_l=m_l, I_l=I_l), payload=values["payload"],
                 viscous=[values[f"viscous_{i + 1}"] for i in range(4)],
                 coulomb=[values[f"coulomb_{i + 1}"] for i in range(4)])


@study.experiment(warm=warm_kernels)
def uncertain_run(controller="computed_torque", payload=PAYLOAD, m_scale_1=1.0, m_scale_2=1.0, m_scale_3=1.0,
                  m_scale_4=1.0, I_scale_1=1.0, I_scale_2=1.0, I_scale_3=1.0, I_scale_4=1.0, viscous_1=0.0,
                  viscous_2=0.0, viscous_3=0.0, viscous_4=0.0, coulomb_1=0.0, coulomb_2=0.0, coulomb_3=0.0,
                  coulomb_4=0.0, duration=STUDY_DURATION, dt=DT, robot=None):
    """One controller of the book, believing the nominal model, on a plant with the given deviations.

    The controller holds the book's gains and the nominal model (``robot`` without payload or friction):
    ``"computed_torque"`` as in the motion-control chapter
    (:func:`~scara.experiments.motion_control.path_tracking`), ``"robust"`` as in the robust-control
    chapter (:func:`~scara.experiments.joint_control.robust_control`) and ``"adaptive"`` as in the
    adaptive-control chapter, on the 8 base parameters with the payload-only adaptation gain (the
    chapter's choice: :meth:`scara.control.adaptive.Gains.payload_only`). The plant is ``robot`` with
    the link masses and inertias scaled, the payload hung at the end-effector and the joint friction
    added. The run follows the report's path from its start, at rest.

    Parameters
    ----------
    controller : {"computed_torque", "robust", "adaptive"}
        The law.
    payload : float
        Mass at the end-effector, kg, in [0, 8]. Default the report's 4 kg.
    m_scale_1, m_scale_2, m_scale_3, m_scale_4 : float
        Factors on the link masses ``m_l`` of ``robot``, in [0.8, 1.2]. Default 1.
    I_scale_1, I_scale_2, I_scale_3, I_scale_4 : float
        Factors on the link moments of inertia ``I_l``, in [0.8, 1.2]. Default 1.
    viscous_1, viscous_2, viscous_3, viscous_4 : float
        Viscous friction of each joint, N m s/rad (N s/m for joint 3), within :data:`UNCERTAINTY`'s
        range. Default 0.
    coulomb_1, coulomb_2, coulomb_3, coulomb_4 : float
        Coulomb friction of each joint, N m (N for joint 3), within :data:`UNCERTAINTY`'s range. Default 0.
    duration : float
        Simulated time from the path's start, s, within its 30 s. Default :data:`STUDY_DURATION`.
    dt : float
        Controller sample period, s.
    robot : Scara or ScaraParameters, optional
        The nominal robot (default the book's): the controller's model and the plant before its deviations.

    Returns
    -------
    scara.sim.SimResult

    Raises
    ------
    scara.errors.ScaraValueError
        If ``controller`` is unknown or a deviation is not a number within its range of :data:`UNCERTAINTY`.
    scara.errors.SimulationDiverged
        If the run diverges.

    Examples
    --------
    >>> r = uncertain_run("robust", payload=8.0, coulomb_3=10.0,
    ...                   duration=2.0)
    >>> float(r.t[-1]), r.tau.shape
    (2.0, (2001, 4))
    """
    controller = choice(controller, "controller", CONTROLLERS)
    robot = as_robot(robot)
    values = dict(zip(PARAMETERS, (payload, m_scale_1, m_scale_2, m_scale_3, m_scale_4, I_scale_1, I_scale_2,
                                   I_scale_3, I_scale_4, viscous_1, viscous_2, viscous_3, viscous_4, coulomb_1,
                                   coulomb_2, coulomb_3, coulomb_4)))
    plant = _perturbed_plant(robot, values)
    return simulate(_controller(controller, robot.params), plant, reference=_reference(dt, duration, robot), dt=dt,
                    duration=duration)


def _study_table(n_plants, controllers, seed, duration):
    n_plants = int_index(n_plants, "n_plants", low=1)
    if isinstance(controllers, str):
        controllers = (controllers,)
    try:
        controllers = tuple(controllers)
    except TypeError:
        raise ScaraValueError(f"controllers must be a sequence of names from {CONTROLLERS}, "
                              f"got {controllers!r}") from None
    if not controllers:
        raise ScaraValueError(f"controllers must name at least one of {CONTROLLERS}, got {controllers!r}")
    for c in controllers:
        choice(c, "controllers", CONTROLLERS)
    duration = real_scalar(duration, "duration", positive=True, unit="s")
    plants = draw_plants(n_plants, seed=seed)
    table = pd.concat([plants.assign(controller=c) for c in controllers], ignore_index=True)
    table["duration"] = duration
    return table[["controller", *PARAMETERS, "duration"]]


def robustness_study(n_plants=1000, controllers=CONTROLLERS, seed=0, duration=STUDY_DURATION, path=None,
                     client=None, progress="auto"):
    """Every controller on the same ``n_plants`` plants drawn from :data:`UNCERTAINTY`: one row per run.

    The runs of :func:`uncertain_run` go through :func:`~scara.study.runner.run_study`: batched into tasks on a
    Dask cluster, each worker warming the kernels once (:func:`warm_kernels`). A run's result does not
    depend on where or in which order it ran.

    Parameters
    ----------
    n_plants : int
        Plants drawn (:func:`draw_plants`), >= 1. Default 1000, the book's study (3000 runs: 60 s measured
        on two idle cores with the default ``duration``, 35 ms per run on a worker).
    controllers : sequence of str
        Names from :data:`CONTROLLERS`; each runs on every plant.
    seed : int
        Seed of the draw, >= 0.
    duration : float
        Simulated time of each run, s (default :data:`STUDY_DURATION`; 30 for the whole path).
    path : str or pathlib.Path, optional
        Directory the rows are saved to as they come (Parquet, one file per task); the same call again
        runs only the rows not yet saved. Default: nothing saved.
    client : distributed.Client or str, optional
        The cluster, or its scheduler's address (``"tcp://host:8786"``); default the address in the
        environment variable ``SCARA_DASK_SCHEDULER``, else a local cluster of one worker process per
        core, started and closed by the call.
    progress : {"auto", True, False}
        A progress bar ("auto": when in a terminal or a notebook).

    Returns
    -------
    pandas.DataFrame
        One row per run, plants in draw order within each controller, the controllers in the order
        given (index ``run``): ``controller``, the 17 parameters, ``duration``, the metrics of
        :data:`STUDY_METRICS` (m, N m or N; NaN for a run that diverged), ``outcome`` (``"ok"`` or
        ``"diverged"``) and ``seconds`` (the run's compute time).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``n_plants`` is not an integer >= 1, a controller is unknown, ``seed`` or ``duration`` is
        invalid, or ``path`` holds another study.
    scara.errors.StudyError
        If a run fails otherwise than by diverging (the rows finished before are saved under ``path``).
    """
    table = _study_table(n_plants, controllers, seed, duration)
    return study.run_study(uncertain_run, table, list(STUDY_METRICS), path=path, client=client, progress=progress)


def _check_rows(rows, metric):
    if not isinstance(rows, pd.DataFrame):
        raise ScaraValueError(f"rows must be a pandas DataFrame of robustness_study, got {type(rows).__name__}")
    missing = [c for c in ("controller", "outcome") if c not in rows.columns]
    if missing:
        raise ScaraValueError(f"rows must be the table of robustness_study: it lacks the column {missing[0]!r}")
    metrics = [c for c in rows.columns if c not in (*PARAMETERS, "controller", "duration", "outcome", "seconds")]
    if not isinstance(metric, str) or metric not in metrics:
        raise ScaraValueError(f"metric must be one of the table's metrics {metrics}, got {metric!r}")
    if rows.empty:
        raise ScaraValueError("rows must hold at least one run, got an empty table")
    return metric


def spec_probability(rows, spec=1e-3, metric="position_max", confidence=0.95):
    """Per controller, the fraction of plants on which ``metric <= spec``, with its confidence interval.

    A run that diverged does not meet the specification. The interval is Wilson's score interval for a
    binomial proportion (``scipy.stats.binomtest(k, n).proportion_ci``,
    ``method="wilson"``): its coverage stays close to the nominal level for every proportion, where the
    exact (Clopper-Pearson) interval is conservative and the normal approximation fails near 0 and 1,
    which is where a robust controller's fraction lies.

    Parameters
    ----------
    rows : pandas.DataFrame
        The rows of :func:`robustness_study`.
    spec : float
        The specification, in the metric's unit (m for the position metrics), > 0. Default 1 mm.
    metric : str
        A metric column of ``rows``. Default ``"position_max"`` (largest position error after the first
        second, m).
    confidence : float
        Confidence level of the interval, in (0, 1). Default 0.95.

    Returns
    -------
    pandas.DataFrame
        One row per controller, in the order they first appear: ``controller``, ``runs``, ``met`` (count),
        ``probability`` (``met / runs``), ``low`` and ``high`` (the interval).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``rows`` is not such a table, ``metric`` is not one of its metrics, ``spec <= 0`` or
        ``confidence`` is outside (0, 1).

    Examples
    --------
    >>> rows = pd.DataFrame({
    ...     "controller": ["robust"] * 4,
    ...     "position_max": [5e-4, 2e-3, 9e-4, np.nan],
    ...     "outcome": ["ok", "ok", "ok", "diverged"]})
    >>> p = spec_probability(rows)
    >>> int(p["met"][0]), float(p["probability"][0])
    (2, 0.5)
    """
    metric = _check_rows(rows, metric)
    spec = real_scalar(spec, "spec", positive=True)
    confidence = real_scalar(confidence, "confidence", positive=True, high=1.0)
    if confidence == 1.0:
        raise ScaraValueError(f"confidence must be in (0, 1), got {confidence!r}")
    out = []
    for name, group in rows.groupby("controller", sort=False):
        ok = (group["outcome"] == "ok") & (group[metric] <= spec)
        k, n = int(ok.sum()), len(group)
        ci = binomtest(k, n).proportion_ci(confidence_level=confidence, method="wilson")
        out.append({"controller": name, "runs": n, "met": k, "probability": k / n, "low": float(ci.low),
                    "high": float(ci.high)})
    return pd.DataFrame(out)


def parameter_influence(rows, metric="position_max"):
    """Spearman's rank correlation of each uncertain parameter with ``metric``, per controller.

    Rank correlation measures how monotonically the metric follows a parameter, whatever the shape
    of the dependence; with independent, evenly spread parameters (:func:`draw_plants`) it ranks what
    matters. A run that diverged ranks above every finite value (its metric counts as ``+inf``).

    Parameters
    ----------
    rows : pandas.DataFrame
        The rows of :func:`robustness_study`.
    metric : str
        A metric column of ``rows``. Default ``"position_max"``.

    Returns
    -------
    pandas.DataFrame
        One row per controller and parameter: ``controller``, ``parameter``, ``rho`` (in [-1, 1]; NaN if
        the parameter or the metric is constant), ``p_value`` (of the test of no correlation), sorted by
        controller (in the order they first appear) and then by ``|rho|``, largest first.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``rows`` is not such a table or ``metric`` is not one of its metrics.
    """
    metric = _check_rows(rows, metric)
    out = []
    for name, group in rows.groupby("controller", sort=False):
        y = np.where(group["outcome"] == "ok", group[metric].to_numpy(dtype=float), np.inf)
        block = []
        for p in PARAMETERS:
            if p not in group.columns:
                continue
            x = group[p].to_numpy(dtype=float)
            if len(x) < 2 or np.ptp(x) == 0 or np.ptp(y[np.isfinite(y)] if np.isfinite(y).any() else y) == 0:
                rho, pv = np.nan, np.nan
            else:
                res = spearmanr(x, y)
                rho, pv = float(res.statistic), float(res.pvalue)
            block.append({"controller": name, "parameter": p, "rho": rho, "p_value": pv})
        block.sort(key=lambda r: -abs(r["rho"]) if np.isfinite(r["rho"]) else np.inf)
        out.extend(block)
    return pd.DataFrame(out, columns=["controller", "parameter", "rho", "p_value"])


def worst_plant(rows, controller, metric="position_max"):
    """The run of ``controller`` with the largest ``metric``; a run that diverged counts as the worst.

    Parameters
    ----------
    rows : pandas.DataFrame
        The rows of :func:`robustness_study`.
    controller : str
        One of the table's controllers.
    metric : str
        A metric column of ``rows``. Default ``"position_max"``.

    Returns
    -------
    pandas.Series
        The row (its name is the run's index): the plant's parameters, its metrics and outcome.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``rows`` is not such a table, ``metric`` is not one of its metrics or ``controller`` has no run.
    """
    metric = _check_rows(rows, metric)
    controller = choice(controller, "controller", tuple(rows["controller"].unique()))
    group = rows[rows["controller"] == controller]
    score = np.where(group["outcome"] == "ok", group[metric].to_numpy(dtype=float), np.inf)
    return group.iloc[int(np.argmax(score))]


def rerun(row, robot=None):
    """The run of one row of :func:`robustness_study`, again, in this process: the whole result.

    Parameters
    ----------
    row : pandas.Series or dict
        A row of the study (e.g. :func:`worst_plant`'s): its ``controller``, its parameters and, if
        present, its ``duration`` (s); the other entries are ignored.
    robot : Scara or ScaraParameters, optional
        The nominal robot the study ran (default the book's).

    Returns
    -------
    scara.sim.SimResult
        The same run as the study's (same inputs, same code: the same numbers).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``row`` lacks ``controller`` or a parameter, or a value is invalid.
    scara.errors.SimulationDiverged
        If the run diverges (as it did in the study).
    """
    try:
        get = dict(row)
    except (TypeError, ValueError):
        raise ScaraValueError(f"row must be a row of robustness_study (a Series or dict), got {row!r}") from None
    missing = [k for k in ("controller", *PARAMETERS) if k not in get]
    if missing:
        raise ScaraValueError(f"row must hold the controller and the 17 parameters; it lacks {missing[0]!r}")
    kwargs = {k: get[k] for k in ("controller", *PARAMETERS, "duration") if k in get}
    return uncertain_run(**_plain(kwargs), robot=robot)


def _plain(kwargs):
    """Numpy scalars of a table row as Python numbers (the values the study passed)."""
    return {k: v.item() if isinstance(v, np.generic) else v for k, v in kwargs.items()}
