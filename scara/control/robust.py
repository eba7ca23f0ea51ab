"""Robust control by approximate inverse dynamics and a unit-vector term (report section 6).

:math:`u = \\hat B(q)\\,y + \\hat n(q, \\dot q)` with :math:`y = \\ddot q_d + K_D \\dot e + K_P e + w`, ``e = q_d - q``.
The model is deliberately crude, as in the report: ``B_hat`` and ``C_hat`` keep only the diagonal entries of the model's
``B(q)`` and ``C(q, qd)``, ``n_hat = C_hat qd + g_hat``, and the model has no payload. The unit-vector term (Siciliano
et al., *Robotics*, section 8.5.3)

    w = rho z / ||z||   if ||z|| >= epsilon,      w = (rho / epsilon) z   otherwise,
    z = D^T Q xi,  xi = [e; ed],  D = [0; I],  H^T Q + Q H = -P,  H = [[0, I], [-K_P, -K_D]],

counteracts ``eta = (I - B^-1 B_hat) y - B^-1 (n_hat - n)``, the acceleration error of the model, as long
as ``||eta|| <= rho``; then ``||xi||`` is ultimately bounded by :func:`error_bound`, which grows like
``sqrt(rho epsilon)``: the wider the boundary layer, the smoother the torque and the larger the error.
As ``epsilon -> 0`` the law tends to the discontinuous ``rho z / ||z||``; sampled at ``dt`` it switches at
the sample rate (chatters) once ``epsilon`` falls below :func:`epsilon_min`.
"""

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.linalg import solve_continuous_lyapunov

from .. import _generated as _g
from .. import _numba_cache  # chooses where numba caches (before anything compiles)
from ..compiled import coriolis, gravity, inertia
from ..errors import ScaraValueError
from ..loop_interface import LAW_SIG, REF_Q, REF_QD, REF_QDD, Controller
from ._checks import check_gains, check_model, positive_scalar, positive_vector

__all__ = [
    "Gains", "controller", "robust_law", "lyapunov", "error_bound", "RhoBound", "rho_bound", "eta_norm", "epsilon_min",
]

G_KP, G_KD, G_RHO, G_EPS, G_DTQ = 0, 4, 8, 9, 10
"""Offsets in the flat gains: ``K_P`` (4), ``K_D`` (4), ``rho``, ``epsilon``, ``D^T Q`` (4 x 8, row-major)."""
GAINS_SIZE = 42
WORK_SIZE = 48


@dataclass(frozen=True)
class Gains:
    """Gains of the robust controller (the book's defaults).

    Parameters
    ----------
    K_P : float or 4 floats
        Position gains, 1/s^2 (per joint; ``K_P = diag(K_P)``). Default 100: with ``K_D = 20`` a double
        pole at -10 1/s per joint.
    K_D : float or 4 floats
        Velocity gains, 1/s.
    rho : float
        Amplitude of the unit-vector term, rad/s^2 (m/s^2 for joint 3); must exceed ``||eta||``
        (see :func:`rho_bound`).
    epsilon : float
        Width of the boundary layer on ``||z||`` (units of ``z = D^T Q xi``); > 0. Default 3e-3, twice the
        smallest width the 1 ms sample keeps smooth (:func:`epsilon_min` with the model's largest
        inertia overestimate, 5.9).
    P : float or 8 floats
        ``P = diag(P)`` of the Lyapunov equation (a scalar means ``P I``; its scale trades with
        ``epsilon``). Default 100 on the position errors and 1 on the velocity errors: then per joint
        ``z = 0.5 e + 0.05 ed``, the sliding surface ``ed + 10 e``, so that inside the layer ``w`` adds
        stiffness rather than damping (with ``P = I``, ``z = 0.005 e + 0.025 ed`` and the sampled law
        chatters long before ``w`` stiffens the position loop).
    """

    K_P: object = 100.0
    K_D: object = 20.0
    rho: float = 10.0
    epsilon: float = 3e-3
    P: object = (100.0, 100.0, 100.0, 100.0, 1.0, 1.0, 1.0, 1.0)

    def __post_init__(self):
        object.__setattr__(self, "K_P", positive_vector("K_P", self.K_P))
        object.__setattr__(self, "K_D", positive_vector("K_D", self.K_D))
        object.__setattr__(self, "rho", positive_scalar("rho", self.rho))
        object.__setattr__(self, "epsilon", positive_scalar("epsilon", self.epsilon))
        object.__setattr__(self, "P", positive_vector("P", self.P, size=8))


def lyapunov(gains=None):
    """``H`` (8, 8), ``P`` (8, 8) and the solution ``Q`` (8, 8) of ``H^T Q + Q H = -P``.

    ``H = [[0, I], [-K_P, -K_D]]`` is the closed-loop matrix of ``xi = [e; ed]`` without uncertainty;
    Hurwitz for positive gains, so ``Q`` is symmetric positive definite.

    Parameters
    ----------
    gains : Gains, optional
        Its ``K_P`` (1/s^2), ``K_D`` (1/s) build ``H`` and its ``P`` is the right-hand side; default
        ``Gains()``.

    Returns
    -------
    H, P, Q : (8, 8) ndarray
        The error dynamics' matrix, the chosen ``P`` and the Lyapunov solution ``Q``.
    """
    gains = Gains() if gains is None else gains
    H = np.zeros((8, 8))
    H[:4, 4:] = np.eye(4)
    H[4:, :4] = -np.diag(gains.K_P)
    H[4:, 4:] = -np.diag(gains.K_D)
    P = np.diag(gains.P)
    Q = solve_continuous_lyapunov(H.T, -P)  # solves H^T Q + Q H = -P
    return H, P, 0.5 * (Q + Q.T)


def controller(gains=None, model=None):
    """The robust controller as a :class:`~scara.loop_interface.Controller`.

    Parameters
    ----------
    gains : Gains, optional
        Default: ``Gains()``.
    model : ScaraParameters, optional
        What the controller believes (default: the robot without payload); only the diagonals of its
        ``B`` and ``C`` and its ``g`` are used.

    Returns
    -------
    scara.loop_interface.Controller
        The law with its gains and model arrays.
    """
    gains = check_gains(gains, Gains)
    _, P = check_model(model)
    _, _, Q = lyapunov(gains)
    flat = np.empty(GAINS_SIZE)
    flat[G_KP:G_KP + 4] = gains.K_P
    flat[G_KD:G_KD + 4] = gains.K_D
    flat[G_RHO] = gains.rho
    flat[G_EPS] = gains.epsilon
    flat[G_DTQ:] = Q[4:, :].ravel()  # D^T Q
    return Controller("robust", robust_law, flat, P, np.zeros(0), WORK_SIZE)


@njit(LAW_SIG, cache=_numba_cache.ENABLED)
def robust_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """Approximate (diagonal) inverse dynamics with the unit-vector term; see the module docstring.

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
    """
    B = work[0:16].reshape((4, 4))
    C = work[16:32].reshape((4, 4))
    g = work[32:36]
    xi = work[36:44]
    z = work[44:48]
    for i in range(4):
        xi[i] = ref[REF_Q + i] - q[i]
        xi[4 + i] = ref[REF_QD + i] - qd[i]
    nz2 = 0.0
    for i in range(4):
        s = 0.0
        for j in range(8):
            s += gains[G_DTQ + 8 * i + j] * xi[j]
        z[i] = s
        nz2 += s * s
    nz = math.sqrt(nz2)
    rho = gains[G_RHO]
    eps = gains[G_EPS]
    scale = rho / nz if nz >= eps else rho / eps
    inertia(q, model, B)
    coriolis(q, qd, model, C)
    gravity(q, model, g)
    for i in range(4):
        y = ref[REF_QDD + i] + gains[G_KD + i] * xi[4 + i] + gains[G_KP + i] * xi[i] + scale * z[i]
        tau[i] = B[i, i] * y + C[i, i] * qd[i] + g[i]


def error_bound(epsilon, gains=None, rho=None, eta_max=None):
    """Ultimate bound on ``||xi|| = ||[e; ed]||`` of the boundary-layer law (continuous time).

    With :math:`V = \\xi^T Q \\xi`: ``dV/dt <= -xi^T P xi + 2 z^T (eta - w)``. Outside the layer
    ``z^T (eta - w) <= ||z|| (||eta|| - rho) <= 0``; inside, ``2 ||z|| eta_max - 2 rho ||z||^2 / epsilon <=
    eta_max^2 epsilon / (2 rho)``. So ``dV/dt < 0`` once ``||xi||^2 > r^2 = eta_max^2 epsilon / (2 rho
    lambda_min(P))`` and ``xi`` ends (and, starting at 0, stays) in ``||xi|| <= sqrt(cond(Q)) r``.

    Parameters
    ----------
    epsilon : float or array
        Boundary-layer width(s).
    gains : Gains, optional
        ``K_P``, ``K_D``, ``P`` (and ``rho`` unless given).
    rho : float, optional
        Default ``gains.rho``.
    eta_max : float, optional
        A bound on ``||eta||`` (<= rho); default ``rho``, the guaranteed case ``sqrt(cond(Q) rho epsilon /
        (2 lambda_min(P)))``.

    Returns
    -------
    float or array like ``epsilon``
        The bound, in the mixed units of ``xi`` (rad, m, rad/s, m/s).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``epsilon`` is not positive and finite or ``eta_max`` is not in [0, ``rho``].
    """
    gains = Gains() if gains is None else gains
    rho = gains.rho if rho is None else positive_scalar("rho", rho)
    eta_max = rho if eta_max is None else float(eta_max)
    if not 0 <= eta_max <= rho:
        raise ScaraValueError(f"eta_max must be in [0, rho = {rho!r}], got {eta_max!r}")
    eps = np.asarray(epsilon, dtype=float)
    if not np.all(np.isfinite(eps) & (eps > 0)):
        raise ScaraValueError(f"epsilon must be positive and finite, got {epsilon!r}")
    _, P, Q = lyapunov(gains)
    lq = np.linalg.eigvalsh(Q)
    r2 = eta_max**2 * eps / (2.0 * rho * np.linalg.eigvalsh(P)[0])
    out = np.sqrt(lq[-1] / lq[0] * r2)
    return float(out) if out.ndim == 0 else out


def _model_terms(P, q, qd, diagonal=True):
    """``B_hat`` (..., 4, 4) and ``n_hat = C_hat qd + g_hat`` (..., 4) of parameters ``P``; ``diagonal``
    keeps only the diagonal entries of ``B`` and ``C`` (the law's model)."""
    B = _g.inertia_v(q, P)
    C = _g.coriolis_v(q, qd, P)
    if diagonal:
        B = np.eye(4) * np.diagonal(B, axis1=-2, axis2=-1)[..., None, :]
        C = np.eye(4) * np.diagonal(C, axis1=-2, axis2=-1)[..., None, :]
    return B, (C @ qd[..., None])[..., 0] + _g.gravity_v(q, P)


def eta_norm(q, qd, tau, plant, model=None):
    """``||eta|| = ||y - qdd||`` along a run of the robust law (rad/s^2, m/s^2), (N,).

    The law applied :math:`\\tau = \\hat B y + \\hat n` (diagonal model), so :math:`y = \\hat B^{-1} (\\tau - \\hat n)`;
    the robot answered :math:`\\ddot q = B^{-1} (\\tau - n)`; their difference is the ``eta`` the unit-vector term must
    dominate (``||eta|| <= rho``).

    Parameters
    ----------
    q, qd, tau : (N, 4) arrays
        Measured states and the torques the law applied (a :class:`scara.sim.SimResult`'s).
    plant : ScaraParameters
        The true robot (payload included).
    model : ScaraParameters, optional
        The law's model (default: the robot without payload).

    Returns
    -------
    (N,) ndarray
        ``||eta||`` at each sample, rad/s^2 and m/s^2 mixed.
    """
    _, Pm = check_model(model)
    Pt = np.asarray(plant.as_array())
    q, qd, tau = (np.asarray(a, dtype=float) for a in (q, qd, tau))
    Bh, nh = _model_terms(Pm, q, qd)
    y = (tau - nh) / np.diagonal(Bh, axis1=-2, axis2=-1)
    B, n = _model_terms(Pt, q, qd, diagonal=False)
    qdd = np.linalg.solve(B, (tau - n)[..., None])[..., 0]
    return np.linalg.norm(y - qdd, axis=-1)


@dataclass(frozen=True)
class RhoBound:
    """The textbook's bound on ``rho`` and its ingredients (see :func:`rho_bound`).

    Attributes
    ----------
    alpha : float
        ``sup ||I - B^-1 B_hat||`` (2-norm) over the workspace (``B`` depends on theta2 only); the theory
        needs ``alpha < 1``.
    radius : float
        ``sup`` of the spectral radius of ``I - B^-1 B_hat``: a lower bound of ``alpha`` in every norm.
    B_inv_max : float
        ``sup ||B^-1||`` over the workspace.
    Phi : float
        ``sup ||n_hat - n||`` along the path, N m / N.
    qdd_max : float
        ``sup ||qdd_d||`` along the path.
    rho_book : float
        ``(alpha qdd_max + alpha ||K|| xi_max + B_inv_max Phi) / (1 - alpha)``, the book's sufficient rho
        (``inf`` when ``alpha >= 1``: no rho is guaranteed to work).
    rho_path : float
        ``sup_t (||eta_0(t)|| + alpha(t) ||K|| xi_max) / (1 - alpha(t))`` with ``eta_0 = (I - B^-1 B_hat)
        qdd_d - B^-1 n_tilde`` on the path itself: the sups taken together, not one by one (``inf`` if
        ``alpha(t) >= 1`` somewhere on the path).
    """

    alpha: float
    radius: float
    B_inv_max: float
    Phi: float
    qdd_max: float
    rho_book: float
    rho_path: float


def rho_bound(reference, plant, model=None, gains=None, xi_max=0.0, diagonal=True, n_theta2=721):
    """The textbook's sufficient ``rho`` for this robot, model and path (Siciliano et al. section 8.5.3).

    From :math:`\\ddot q = y - \\eta`, ``||eta|| <= alpha (||qdd_d|| + ||K|| ||xi|| + rho) + B_M Phi``, so ``||eta|| <=
    rho`` whenever ``rho >= (alpha Q_M + alpha ||K|| xi_max + B_M Phi) / (1 - alpha)``.

    Parameters
    ----------
    reference : (N, 24) array
        Joint reference rows (``REF_*`` layout), e.g. from :func:`scara.sim.joint_reference`.
    plant : ScaraParameters
        The true robot (with its payload).
    model : ScaraParameters, optional
        The controller's model (default: the robot without payload).
    gains : Gains, optional
        For ``||K|| = ||[K_P, K_D]||``.
    xi_max : float
        Largest tracking error ``||xi||`` the bound must cover (0: on the path).
    diagonal : bool
        ``True``: the law's model, diagonal ``B_hat`` and ``C_hat``; ``False``: the full model (only the
        payload is unknown), for comparison.
    n_theta2 : int
        Grid size over theta2 in [-pi, pi] for the workspace sups.

    Returns
    -------
    RhoBound

    Raises
    ------
    scara.errors.ScaraValueError
        If ``reference`` is not a finite (N, 24) array.
    """
    gains = Gains() if gains is None else gains
    _, Pm = check_model(model)
    Pt = np.asarray(plant.as_array())
    ref = np.asarray(reference, dtype=float)
    if ref.ndim != 2 or ref.shape[1] != 24 or not np.all(np.isfinite(ref)):
        raise ScaraValueError(f"reference must be a finite (N, 24) array, got shape {ref.shape}")
    qs = np.zeros((n_theta2, 4))
    qs[:, 1] = np.linspace(-np.pi, np.pi, n_theta2)
    Binv = np.linalg.inv(_g.inertia_v(qs, Pt))
    A = np.eye(4) - Binv @ _model_terms(Pm, qs, qs * 0, diagonal)[0]
    alpha = float(np.linalg.norm(A, 2, axis=(1, 2)).max())
    radius = float(np.abs(np.linalg.eigvals(A)).max())
    B_inv_max = float(np.linalg.norm(Binv, 2, axis=(1, 2)).max())
    q, qd, qdd = ref[:, REF_Q:REF_Q + 4], ref[:, REF_QD:REF_QD + 4], ref[:, REF_QDD:REF_QDD + 4]
    B, n = _model_terms(Pt, q, qd, diagonal=False)
    Bh, nh = _model_terms(Pm, q, qd, diagonal)
    Phi = float(np.linalg.norm(nh - n, axis=1).max())
    qdd_max = float(np.linalg.norm(qdd, axis=1).max())
    normK = float(np.linalg.norm(np.hstack([np.diag(gains.K_P), np.diag(gains.K_D)]), 2))
    rho_book = (alpha * qdd_max + alpha * normK * xi_max + B_inv_max * Phi) / (1.0 - alpha) if alpha < 1 else np.inf
    Ap = np.eye(4) - np.linalg.solve(B, Bh)
    alpha_t = np.linalg.norm(Ap, 2, axis=(1, 2))
    eta0 = np.linalg.norm(np.einsum("nij,nj->ni", Ap, qdd) - np.linalg.solve(B, (nh - n)[..., None])[..., 0], axis=1)
    rho_path = float(np.max((eta0 + alpha_t * normK * xi_max) / (1.0 - alpha_t))) if alpha_t.max() < 1 else np.inf
    return RhoBound(alpha, radius, B_inv_max, Phi, qdd_max, float(rho_book), rho_path)


def epsilon_min(gains=None, dt=1e-3, gain_ratio=1.0):
    """Smallest boundary layer the sampled law keeps smooth: below it, ``w`` chatters at the sample rate.

    Inside the layer ``w = (rho / epsilon) z`` is a linear velocity feedback of gain ``(rho / epsilon)
    Q22`` on top of ``K_D``; with the torque held over ``dt``, ``ed_{k+1} = (1 - dt k) ed_k`` diverges
    (and the saturation of ``w`` at ``rho`` turns the divergence into a limit cycle, chattering) once
    ``dt k > 2``, ``k = gain_ratio (K_D + (rho / epsilon) Q22)``. So per joint ``epsilon_min = rho Q22 dt
    gain_ratio / (2 - K_D dt gain_ratio)`` (the position terms, slower, neglected).

    Parameters
    ----------
    gains : Gains, optional
    dt : float
        Controller period, s.
    gain_ratio : float
        Largest eigenvalue of ``B^-1 B_hat`` (how much the model overstates the inertia; 1 for an exact
        model).

    Returns
    -------
    float
        The largest of the per-joint values.
    """
    gains = Gains() if gains is None else gains
    dt = positive_scalar("dt", dt)
    r = positive_scalar("gain_ratio", gain_ratio)
    _, _, Q = lyapunov(gains)
    q22 = np.diag(Q)[4:]
    kd = np.asarray(gains.K_D)
    if np.any(kd * dt * r >= 2):
        return np.inf
    return float(np.max(gains.rho * q22 * dt * r / (2.0 - kd * dt * r)))
