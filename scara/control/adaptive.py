"""Adaptive control of Slotine and Li (report section 7).

:math:`u = Y(q, \\dot q, \\dot q_r, \\ddot q_r)\\,\\hat\\pi + K_D \\sigma` with ``qd_r = qd_d + Lambda e``,
``qdd_r = qdd_d + Lambda ed``, ``sigma = qd_r - qd = ed + Lambda e`` and the adaptation
``pi_hat_dot = K_pi^-1 Y^T sigma`` (Siciliano et al., *Robotics*, section 8.5.4). ``pi_hat`` is the law's state, started
from the model without payload and integrated at the controller's sample rate by explicit Euler: the torque at sample k
uses ``pi_hat_k``, then ``pi_hat_{k+1} = pi_hat_k + dt K_pi^-1 Y_k^T sigma_k``. That is the discrete gradient algorithm
a digital controller runs; it needs no future sample, and it is stable as long as the adaptation is slow against the
sample rate (:func:`adaptation_gain_limit`).

Two parameter sets: the 8 identifiable base parameters (``regressor_base``, names
``scara._generated.BASE_NAMES``) or the report's 20-vector of Eq. 23 (``regressor``), whose
non-identifiable directions the adaptation cannot tell apart.
"""

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numba import njit

from .. import _generated as _g
from .. import _numba_cache  # chooses where numba caches (before anything compiles)
from ..compiled import regressor, regressor_base
from ..errors import ScaraValueError
from ..loop_interface import LAW_SIG, REF_Q, REF_QD, REF_QDD, Controller
from ._checks import check_gains, check_model, positive_vector

__all__ = [
    "PARAMETERS",
    "PAYLOAD_INDEX",
    "Gains",
    "adaptation_gain_limit",
    "adaptive_law_base",
    "adaptive_law_full",
    "controller",
    "excitation",
    "initial_estimate",
]

PARAMETERS = {"base": len(_g.BASE_NAMES), "full": len(_g.PI_NAMES)}
"""Number of adapted parameters of each parameter set."""
PAYLOAD_INDEX = {"base": _g.BASE_NAMES.index("m_l3 + m_l4 + m_m3 + m_m4"), "full": _g.PI_NAMES.index("m_l4")}
"""Index of the parameter a payload on the wrist changes: the vertical-stage mass (base), ``m_l4`` (full)."""
G_KD, G_LAMBDA, G_KPI_INV = 0, 4, 8
"""Offsets in the flat gains: ``K_D`` (4), ``Lambda`` (4), ``diag(K_pi)^-1`` (n)."""


@dataclass(frozen=True)
class Gains:
    """Gains of the adaptive controller (the book's defaults).

    The second choice of the report's Fig. 13, only the payload-carrying parameter adapting, is
    :meth:`payload_only`.

    Parameters
    ----------
    K_D : float or 4 floats
        ``K_D`` on ``sigma``, N m s/rad (N s/m for joint 3). Roughly 40 1/s times each joint's inertia
        (joint 4 moves 0.006 kg m^2: its gain must stay small for the 1 ms sample).
    Lambda : float or 4 floats
        ``Lambda``, 1/s: ``e`` decays like ``exp(-Lambda t)`` once ``sigma = 0``.
    K_pi : float or n floats
        Diagonal of ``K_pi`` (N m per parameter unit squared, e.g. N m/kg^2 for a mass): a scalar gives equal
        eigenvalues on every parameter; ``inf`` freezes a parameter at its initial estimate. Default 1e5, equal:
        the rotor-inertia columns of the regressor carry ``k_r^2`` (about 1e5 for the ball screw), and with
        equal gains below about 2.5e4 the sampled loop diverges on the report's path.
    """

    K_D: object = (400.0, 100.0, 400.0, 0.25)
    Lambda: object = 10.0
    K_pi: object = 1e5
    K_PI_PAYLOAD: ClassVar[float] = 0.05
    """``K_pi`` entry of the payload parameter in :meth:`payload_only` (N m/kg^2; the sampled loop
    diverges below about 2.4e-4): the estimate settles within 2 % in about half a second."""

    def __post_init__(self):
        object.__setattr__(self, "K_D", positive_vector("K_D", self.K_D))
        object.__setattr__(self, "Lambda", positive_vector("Lambda", self.Lambda))
        k = np.asarray(self.K_pi, dtype=object)
        size = 1 if k.ndim == 0 else len(k)
        v = positive_vector("K_pi", self.K_pi, size=size, allow_inf=True)
        object.__setattr__(self, "K_pi", v[0] if k.ndim == 0 else v)

    @classmethod
    def payload_only(cls, parameters="base", K_pi=None, **changes):
        """Gains whose ``K_pi`` lets only the payload parameter (:data:`PAYLOAD_INDEX`) adapt.

        Parameters
        ----------
        parameters : {"base", "full"}
            Which parameter vector ``K_pi`` is for: the 8 base parameters or the report's 20.
        K_pi : float, optional
            The payload parameter's entry (default :attr:`K_PI_PAYLOAD`); every other entry is ``inf`` (frozen).
        **changes
            Other fields of the gains (``K_D``, ``Lambda``).

        Returns
        -------
        Gains
            The gains.
        """
        n = _n_parameters(parameters)
        k = np.full(n, np.inf)
        k[PAYLOAD_INDEX[parameters]] = cls.K_PI_PAYLOAD if K_pi is None else K_pi
        return cls(K_pi=tuple(k), **changes)


def _n_parameters(parameters):
    if parameters not in PARAMETERS:
        raise ScaraValueError(f"parameters must be one of {tuple(PARAMETERS)}, got {parameters!r}")
    return PARAMETERS[parameters]


def initial_estimate(model=None, parameters="base"):
    """The parameter vector of ``model`` (default: the robot without payload), (n,).

    Parameters
    ----------
    model : ScaraParameters, optional
        The parameters believed (SI units); default ``ScaraParameters()``, the book's robot without payload.
    parameters : {"base", "full"}
        ``"base"``: the 8 identifiable base parameters (``scara._generated.BASE_NAMES``); ``"full"``: the
        report's 20 of Eq. 23 (``scara._generated.PI_NAMES``). Default ``"base"``.

    Returns
    -------
    (n,) ndarray
        The parameter vector (``n`` = 8 base or 20 full parameters, SI units).
    """
    _, P = check_model(model)
    n = _n_parameters(parameters)
    return (_g.base_parameters_v(P) if parameters == "base" else _g.dynamic_parameters_v(P)).reshape(n)


def _kpi_inverse(gains, n):
    k = np.asarray(gains.K_pi, dtype=float)
    if k.ndim == 0:
        k = np.full(n, float(k))
    if k.shape != (n,):
        raise ScaraValueError(f"K_pi must be a number or have {n} entries for these parameters, got {gains.K_pi!r}")
    return 1.0 / k


def controller(gains=None, model=None, parameters="base", pi0=None):
    """The Slotine-Li adaptive controller as a :class:`~scara.loop_interface.Controller`.

    The result's ``extras`` hold ``pi_hat`` (N, n).

    Parameters
    ----------
    gains : Gains, optional
    model : ScaraParameters, optional
        Geometry and gear ratios for the regressor, and the initial estimate (default: no payload).
    parameters : {"base", "full"}
        Adapt the 8 base parameters or the report's 20.
    pi0 : (n,) array, optional
        Initial estimate (default :func:`initial_estimate` of ``model``).

    Returns
    -------
    scara.loop_interface.Controller
        The law, its gains and model arrays and its state (``pi_hat``).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``pi0`` is not the right number of finite values.
    """
    gains = check_gains(gains, Gains)
    n = _n_parameters(parameters)
    model, P = check_model(model)
    if pi0 is None:
        pi0 = initial_estimate(model, parameters)
    pi0 = np.array(pi0, dtype=float)
    if pi0.shape != (n,) or not np.all(np.isfinite(pi0)):
        raise ScaraValueError(f"pi0 must be {n} finite numbers, got {pi0!r}")
    flat = np.concatenate([gains.K_D, gains.Lambda, _kpi_inverse(gains, n)])
    law = adaptive_law_base if parameters == "base" else adaptive_law_full
    return Controller(f"adaptive_{parameters}", law, flat, P, pi0, 4 * n + 12, _pi_hat_extras)


def _pi_hat_extras(state_log):
    return {"pi_hat": np.asarray(state_log)}


@njit(cache=_numba_cache.ENABLED)
def _references(q, qd, ref, gains, qd_r, qdd_r, sigma):
    for i in range(4):
        lam = gains[G_LAMBDA + i]
        e = ref[REF_Q + i] - q[i]
        ed = ref[REF_QD + i] - qd[i]
        qd_r[i] = ref[REF_QD + i] + lam * e
        qdd_r[i] = ref[REF_QDD + i] + lam * ed
        sigma[i] = ed + lam * e


@njit(cache=_numba_cache.ENABLED)
def _apply(dt, Y, gains, sigma, state, tau):
    n = state.shape[0]
    for i in range(4):
        s = gains[G_KD + i] * sigma[i]
        for j in range(n):
            s += Y[i, j] * state[j]
        tau[i] = s
    for j in range(n):  # explicit Euler of pi_hat_dot = K_pi^-1 Y^T sigma, after the torque
        s = 0.0
        for i in range(4):
            s += Y[i, j] * sigma[i]
        state[j] += dt * gains[G_KPI_INV + j] * s


@njit(LAW_SIG, cache=_numba_cache.ENABLED)
def adaptive_law_base(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """Slotine-Li law on the 8 base parameters; ``state`` is ``pi_hat`` (8,).

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
    """
    n = state.shape[0]
    qd_r, qdd_r, sigma = work[0:4], work[4:8], work[8:12]
    Y = work[12:12 + 4 * n].reshape((4, n))
    _references(q, qd, ref, gains, qd_r, qdd_r, sigma)
    regressor_base(q, qd, qd_r, qdd_r, model, Y)
    _apply(dt, Y, gains, sigma, state, tau)


@njit(LAW_SIG, cache=_numba_cache.ENABLED)
def adaptive_law_full(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """Slotine-Li law on the report's 20 parameters (Eq. 23); ``state`` is ``pi_hat`` (20,).

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
    """
    n = state.shape[0]
    qd_r, qdd_r, sigma = work[0:4], work[4:8], work[8:12]
    Y = work[12:12 + 4 * n].reshape((4, n))
    _references(q, qd, ref, gains, qd_r, qdd_r, sigma)
    regressor(q, qd, qd_r, qdd_r, model, Y)
    _apply(dt, Y, gains, sigma, state, tau)


def _regressor_on_path(reference, P, parameters):
    ref = np.asarray(reference, dtype=float)
    if ref.ndim != 2 or ref.shape[1] != 24 or not np.all(np.isfinite(ref)):
        raise ScaraValueError(f"reference must be a finite (N, 24) array, got shape {ref.shape}")
    q, qd, qdd = ref[:, REF_Q:REF_Q + 4], ref[:, REF_QD:REF_QD + 4], ref[:, REF_QDD:REF_QDD + 4]
    f = _g.regressor_base_v if parameters == "base" else _g.regressor_v
    return f(q, qd, qd, qdd, P)


def excitation(reference, dt, model=None, parameters="base"):
    """Persistency of excitation along a path: eigenvalues of ``int Y^T Y dt`` (ascending), (n,).

    ``Y = Y(q_d, qd_d, qd_d, qdd_d)`` on the reference (the regressor the law sees at zero error); a zero
    eigenvalue is a parameter direction the path never excites.

    Parameters
    ----------
    reference : (N, 24) array
        Joint reference rows sampled every ``dt`` s.
    dt : float
        Sample period, s.
    model : ScaraParameters, optional
        Geometry and gear ratios of the regressor (SI units); default ``ScaraParameters()``.
    parameters : {"base", "full"}
        The 8 base parameters or the report's 20 (Eq. 23), as in :func:`controller`. Default ``"base"``.

    Returns
    -------
    (n,) ndarray
        Eigenvalues in ascending order (units of ``Y^T Y`` times s).
    """
    _, P = check_model(model)
    _n_parameters(parameters)
    Y = _regressor_on_path(reference, P, parameters)
    return np.linalg.eigvalsh(np.einsum("nij,nik->jk", Y, Y) * dt)


def _spectral_radius(c, Y, Binv, gains, kinv, dt):
    """Frozen-regressor discrete closed loop of ``[e, ed, pi_tilde]`` at the sample rate, adaptation scaled by ``c``."""
    n = kinv.size
    lam, kd = np.asarray(gains.Lambda), np.asarray(gains.K_D)
    radius = 0.0
    for Yk, Bi in zip(Y, Binv):
        # ë held over a sample: a = -Lambda ed - B^-1 (K_D (ed + Lambda e) + Y pi_tilde)
        Ae = -Bi @ (kd * lam * np.eye(4))
        Aed = -np.diag(lam) - Bi * kd[None, :]
        Ap = -Bi @ Yk
        a = np.hstack([Ae, Aed, Ap])
        M = np.zeros((8 + n, 8 + n))
        M[:4, :4] = np.eye(4)
        M[:4, 4:8] = dt * np.eye(4)
        M[4:8, 4:8] = np.eye(4)
        M[:4] += 0.5 * dt**2 * a
        M[4:8] += dt * a
        M[8:, 8:] = np.eye(n)
        S = np.hstack([np.diag(lam), np.eye(4)])  # sigma = Lambda e + ed
        M[8:, :8] += dt * c * (kinv[:, None] * Yk.T) @ S
        radius = max(radius, float(np.abs(np.linalg.eigvals(M)).max()))
    return radius


def adaptation_gain_limit(reference, dt, gains=None, plant=None, model=None, parameters="base", samples=60,
                          c_max=1e8):
    """Largest factor ``c`` on the adaptation (``K_pi -> K_pi / c``) keeping the sampled loop stable.

    A discrete-time bound: at ``samples`` points of the path the loop is linearised with the
    regressor and ``B`` frozen, ``C`` neglected and the torque held over the sample (``ë`` constant),
    and with the Euler update of ``pi_hat``; the state ``[e, ed, pi_tilde]`` then maps linearly from one
    sample to the next. ``c`` is bisected (on a log scale) for the spectral radius to reach 1.

    The bound is necessary, not sufficient: it leaves out that the estimate itself sets the loop gain
    (``Y pi_hat`` holds ``B_hat(pi_hat) Lambda ed``). With only the payload mass adapting it matches a
    bisection on simulation (:func:`scara.experiments.joint_control.adaptation_gain_bisection`) within
    1 %; with equal gains the rotor-inertia estimates grow and the simulated limit is about 90 times
    lower.

    Parameters
    ----------
    reference : (N, 24) array
        Joint reference rows (layout of the ``REF_*`` offsets of :mod:`scara.loop_interface`: ``q_d``
        (rad, m), ``qd_d``, ``qdd_d``, then the task columns, unused here), finite.
    dt : float
        Controller sample period, s (the period of the Euler update of ``pi_hat`` and of the held torque).
    gains : Gains, optional
        The adaptive gains ``K_D``, ``Lambda`` and ``K_pi`` to scale; default ``Gains()``.
    plant : ScaraParameters, optional
        Parameters of the robot actually driven, whose inertia ``B(q_d)`` closes the loop (not a
        :class:`scara.sim.Plant`: e.g. ``ScaraParameters().with_payload(4.0)``); default
        ``ScaraParameters()``, no payload.
    model : ScaraParameters, optional
        What the controller believes, for the regressor; default ``ScaraParameters()``.
    parameters : {"base", "full"}
        The 8 base parameters or the report's 20 (Eq. 23). Default ``"base"``.
    samples : int
        Number of reference rows, evenly spaced over the path, at which the loop is linearised. Default 60.
    c_max : float
        Largest factor tried (upper end of the bisection), dimensionless. Default 1e8.

    Returns
    -------
    c : float
        Largest stable factor (``c_max`` if none up to it destabilises; 0 if ``c -> 0`` is already unstable,
        i.e. ``K_D`` or ``Lambda`` are too large for ``dt``).
    """
    from ..params import ScaraParameters

    gains = Gains() if gains is None else gains
    n = _n_parameters(parameters)
    _, P = check_model(model)
    plant = ScaraParameters() if plant is None else plant
    ref = np.asarray(reference, dtype=float)
    rows = np.linspace(0, len(ref) - 1, samples).astype(int)
    Y = _regressor_on_path(ref[rows], P, parameters)
    Binv = np.linalg.inv(_g.inertia_v(ref[rows, REF_Q:REF_Q + 4], np.asarray(plant.as_array())))
    kinv = _kpi_inverse(gains, n)
    def stable(c):
        return _spectral_radius(c, Y, Binv, gains, kinv, dt) < 1.0 + 1e-9

    if not stable(1e-12):
        return 0.0
    if stable(c_max):
        return float(c_max)
    lo, hi = 1e-12, c_max
    for _ in range(60):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return float(lo)
