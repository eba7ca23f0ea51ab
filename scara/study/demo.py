"""A tiny experiment to try a study with (no simulation, no compiled kernel): a damped oscillator.

Its step response has the closed form :math:`y(t) = 1 - e^{-\\zeta \\omega t}
(\\cos \\omega_d t + \\frac{\\zeta}{\\sqrt{1 - \\zeta^2}} \\sin \\omega_d t)`, with
:math:`\\omega_d = \\omega \\sqrt{1 - \\zeta^2}`, whose overshoot is
:math:`e^{-\\pi \\zeta / \\sqrt{1 - \\zeta^2}}`.
"""

import math

from ..errors import ScaraValueError
from ..validate import real_scalar
from .marker import experiment

__all__ = ["damped_oscillator"]


@experiment(returns=("overshoot", "peak_time"))
def damped_oscillator(zeta=0.5, omega=1.0):
    """The overshoot and peak time of an underdamped second-order step response.

    Parameters
    ----------
    zeta : float
        Damping ratio, in (0, 1).
    omega : float
        Natural frequency, rad/s, > 0.

    Returns
    -------
    dict
        ``overshoot`` (fraction of the step) and ``peak_time`` (s).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``zeta`` is not in (0, 1) or ``omega`` not > 0.
    """
    zeta = real_scalar(zeta, "zeta", positive=True)
    omega = real_scalar(omega, "omega", positive=True, unit="rad/s")
    if zeta >= 1.0:
        raise ScaraValueError(f"zeta must be < 1 (an underdamped response), got {zeta!r}")
    root = math.sqrt(1.0 - zeta * zeta)
    return {"overshoot": math.exp(-math.pi * zeta / root), "peak_time": math.pi / (omega * root)}
