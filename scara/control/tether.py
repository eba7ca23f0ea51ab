"""The impedance-controlled tip pulled by a hand through a spring: where it settles and how it gets there.

Along one task axis the held tip obeys ``M_d x'' + K_D x' + K_P (x - x_rest) = K_s (p - x)``, with ``K_s``
the stiffness of the spring to the hand at ``p``: a second-order system of stiffness ``K = K_P + K_s``,
natural frequency ``omega_n = sqrt(K / M_d)`` and damping ratio ``zeta = K_D / (2 sqrt(M_d K))``, that
settles the fraction ``K_s / K`` of the way from the rest point to the hand.
"""

import math

from ..validate import real_scalar

__all__ = ["tethered_response"]


def tethered_response(M_d, K_D, K_P, spring):
    """Natural frequency, damping ratio and settled share of the way to the hand of a tethered tip.

    Parameters
    ----------
    M_d : float
        Desired mass of the impedance along the axis, kg, > 0.
    K_D : float
        Its damping, N s/m, >= 0.
    K_P : float
        Its stiffness towards the rest point, N/m, >= 0.
    spring : float
        Stiffness ``K_s`` of the spring to the hand, N/m, >= 0 (with ``K_P + K_s > 0``).

    Returns
    -------
    dict
        ``omega_n`` (rad/s), ``zeta`` (dimensionless) and ``share``, the fraction ``K_s / (K_P + K_s)``
        of the way from the rest point to the hand where the tip settles.

    Raises
    ------
    scara.errors.ScaraValueError
        If an argument is not a real number in its range, or ``K_P + spring`` is zero.

    Examples
    --------
    >>> r = tethered_response(M_d=2.0, K_D=20.0, K_P=100.0, spring=100.0)
    >>> r["omega_n"], r["zeta"], r["share"]
    (10.0, 0.5, 0.5)
    """
    M_d = real_scalar(M_d, "M_d", positive=True, unit="kg")
    K_D = real_scalar(K_D, "K_D", nonnegative=True, unit="N s/m")
    K_P = real_scalar(K_P, "K_P", nonnegative=True, unit="N/m")
    spring = real_scalar(spring, "spring", nonnegative=True, unit="N/m")
    K = K_P + spring
    if not K > 0:
        from ..errors import ScaraValueError

        raise ScaraValueError(f"K_P + spring must be > 0 N/m, got K_P = {K_P!r}, spring = {spring!r}")
    return {"omega_n": math.sqrt(K / M_d), "zeta": K_D / (2.0 * math.sqrt(M_d * K)), "share": spring / K}
