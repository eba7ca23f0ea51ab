"""The sampled-time limit on the gains of computed torque (inverse dynamics control).

With an exact model, computed torque makes each joint's error ``e = q_d - q`` a double integrator
driven by the commanded correction. The engine (:func:`scara.sim.simulate`) measures the state at
``t_k = k dt``, computes the law at once (no computation delay) and holds its torque over
``[t_k, t_k + dt]`` (zero-order hold). For a constant reference each joint's error then obeys

``edd(t) = -(K_P e_k + K_D ed_k)``,   ``t_k <= t < t_k + dt``,

a double integrator whose input is held. Integrating it exactly over one sample gives the discrete
model of the state ``[e, ed]`` (:func:`sampled_error_model`)

.. math::

   \\Phi = \\begin{bmatrix} 1 - K_P\\,dt^2/2 & dt - K_D\\,dt^2/2 \\\\ -K_P\\,dt & 1 - K_D\\,dt \\end{bmatrix},

with trace ``2 - K_P dt^2 / 2 - K_D dt`` and determinant ``1 - K_D dt + K_P dt^2 / 2``. Jury's test on
``z^2 - tr z + det`` (``|det| < 1``, ``1 - tr + det > 0``, ``1 + tr + det > 0``) gives the stability
region in closed form:

* ``1 - tr + det = K_P dt^2 > 0``: any ``K_P > 0``;
* ``1 + tr + det = 4 - 2 K_D dt > 0``: ``K_D dt < 2``;
* ``det < 1``: ``K_P dt < 2 K_D`` (``det > -1`` follows from the two before).

With ``K_P = omega_n^2`` and ``K_D = 2 zeta omega_n`` (``x = omega_n dt``) the last two read ``x < 1 / zeta``
and ``x < 4 zeta``: the spectral radius is below 1 exactly for

``omega_n < min(1 / zeta, 4 zeta) / dt``   (:func:`max_stable_omega`),

``1 / dt`` = 1000 rad/s for the critically damped ``zeta = 1`` at 1 kHz, the most allowed (``2 / dt``) at
``zeta = 1/2``. The book's default ``omega_n = 20 rad/s`` sits 50 times below it. Past the limit, at
``zeta >= 1/2``, an eigenvalue leaves the unit disc through ``z = -1``: the error alternates in sign
from one sample to the next and grows.

The model is exact for the linear error dynamics only: on the robot the law evaluates ``B``, ``C``
and ``g`` at the sample and holds them, while the plant's own change over the sample (of order
``qd dt``) perturbs the double integrator by a relative amount of the same order, small for small errors.
"""

import numpy as np

from ..lti import StateModel
from ..validate import real_scalar

__all__ = ["sampled_error_model", "spectral_radius", "max_stable_omega", "continuous_error_model"]


def _gains(K_P, K_D, dt):
    K_P = real_scalar(K_P, "K_P", positive=True, unit="1/s^2")
    K_D = real_scalar(K_D, "K_D", positive=True, unit="1/s")
    dt = real_scalar(dt, "dt", positive=True, unit="s")
    return K_P, K_D, dt


def continuous_error_model(K_P, K_D):
    """The continuous error model ``edd + K_D ed + K_P e = 0`` of one joint, state ``[e, ed]``.

    Parameters
    ----------
    K_P : float
        Proportional gain, 1/s^2, > 0.
    K_D : float
        Derivative gain, 1/s, > 0.

    Returns
    -------
    scara.lti.StateModel
        ``A = [[0, 1], [-K_P, -K_D]]`` (1/s), output ``e``, continuous time.

    Raises
    ------
    scara.errors.ScaraValueError
        If a gain is not a finite number > 0.
    """
    K_P, K_D, _ = _gains(K_P, K_D, 1.0)
    return StateModel(np.array([[0.0, 1.0], [-K_P, -K_D]]))


def sampled_error_model(K_P, K_D, dt):
    """The exact discrete model of one joint's error under computed torque with a zero-order hold.

    The double integrator ``edd = u`` with ``u`` held over each sample is discretised exactly, in closed
    form (its matrix exponential is a polynomial): ``x[k+1] = A_d x[k] + B_d u[k]`` with
    ``A_d = [[1, dt], [0, 1]]``, ``B_d = [dt^2 / 2, dt]``; the tests compare it with python-control's
    zero-order-hold ``c2d``. The loop is closed with the held command ``u[k] = -(K_P e[k] + K_D ed[k])``:
    :math:`\\Phi = A_d - B_d [K_P, K_D]`. (The closed form, not ``scipy.signal.cont2discrete``: the live figure
    checks the gains on every move, and the matrix exponential cost 10-25 ms a call.)

    Parameters
    ----------
    K_P : float
        Proportional gain, 1/s^2, > 0.
    K_D : float
        Derivative gain, 1/s, > 0.
    dt : float
        Sample period, s, > 0.

    Returns
    -------
    scara.lti.StateModel
        ``A = Phi`` (2, 2), dimensionless, state ``[e, ed]``, output ``e``, sample time ``dt``.

    Raises
    ------
    scara.errors.ScaraValueError
        If a gain or ``dt`` is not a finite number > 0.

    Examples
    --------
    >>> m = sampled_error_model(400.0, 40.0, 1e-3)
    >>> np.round(m.A, 6).tolist()
    [[0.9998, 0.00098], [-0.4, 0.96]]
    """
    K_P, K_D, dt = _gains(K_P, K_D, dt)
    Ad = np.array([[1.0, dt], [0.0, 1.0]])
    Bd = np.array([[0.5 * dt * dt], [dt]])
    Phi = Ad - Bd @ np.array([[K_P, K_D]])
    return StateModel(Phi, np.array([[1.0, 0.0]]), dt)


def spectral_radius(K_P, K_D, dt):
    """Largest eigenvalue magnitude of :func:`sampled_error_model`: the error shrinks per sample when < 1.

    Parameters
    ----------
    K_P : float
        Proportional gain, 1/s^2, > 0.
    K_D : float
        Derivative gain, 1/s, > 0.
    dt : float
        Sample period, s, > 0.

    Returns
    -------
    float
        ``max |z_i|`` of ``Phi``, dimensionless.

    Raises
    ------
    scara.errors.ScaraValueError
        If a gain or ``dt`` is not a finite number > 0.

    Examples
    --------
    >>> round(spectral_radius(400.0, 40.0, 1e-3), 6)  # exp(-0.02): 0.980
    0.981902
    """
    return float(np.max(np.abs(sampled_error_model(K_P, K_D, dt).poles())))


def max_stable_omega(zeta, dt):
    """Largest ``omega_n`` (rad/s) with ``K_P = omega_n^2``, ``K_D = 2 zeta omega_n`` and spectral radius < 1.

    Closed form (module docstring): ``min(1 / zeta, 4 zeta) / dt``. The limit is a supremum: at it the
    spectral radius is exactly 1 (an eigenvalue at ``z = -1`` for ``zeta >= 1/2``, a pair on the unit circle
    for ``zeta < 1/2``); every ``omega_n`` below it is stable, every one above it unstable.

    It holds for the engine's timing (:func:`scara.sim.simulate`): the state measured at ``t_k``, the
    torque computed from it with no delay and held until ``t_k + dt``. A law whose torque came one sample
    late would have a lower limit.

    Parameters
    ----------
    zeta : float
        Damping ratio of the continuous error dynamics, dimensionless, > 0.
    dt : float
        Sample period, s, > 0.

    Returns
    -------
    float
        The limit ``omega_n``, rad/s.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``zeta`` or ``dt`` is not a finite number > 0.

    Examples
    --------
    >>> [max_stable_omega(zeta, 1e-3) for zeta in (1.0, 0.5, 0.25)]
    [1000.0, 2000.0, 1000.0]
    """
    zeta = real_scalar(zeta, "zeta", positive=True)
    dt = real_scalar(dt, "dt", positive=True, unit="s")
    return float(min(1.0 / zeta, 4.0 * zeta) / dt)
