"""Trapezoidal timing laws.

A timing law maps time onto a normalised progress ``s(t)`` in ``[0, 1]`` with a trapezoidal speed:
constant acceleration for the first fraction ``f_a`` of the duration, constant speed, constant
deceleration for the last fraction ``f_d``. ``f_a + f_d = 1`` gives a triangular profile.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import ScaraValueError
from ..validate import real_scalar

__all__ = ["Trapezoid"]


@dataclass(frozen=True)
class Trapezoid:
    """Trapezoidal progress law ``s(t)`` from 0 at ``start`` to 1 at ``start + duration``.

    Parameters
    ----------
    start : float
        Start time, s.
    duration : float
        Duration, s (> 0).
    accel : float
        Fraction of the duration spent accelerating, in ``(0, 1]``.
    decel : float
        Fraction of the duration spent decelerating, in ``(0, 1]``; ``accel + decel <= 1``.

    Notes
    -----
    The top speed of the progress is ``1 / (duration (1 - (accel + decel) / 2))`` (1/s), and the
    ramps' accelerations follow from it (:attr:`peak_speed`, :attr:`acceleration`,
    :attr:`deceleration`).

    Examples
    --------
    >>> law = Trapezoid(start=0.0, duration=2.0, accel=0.25, decel=0.25)
    >>> law.peak_speed, law.acceleration
    (0.6666666666666666, 1.3333333333333333)
    >>> s = law.evaluate(np.array([0.0, 1.0, 2.0]))[0]
    >>> [round(float(x), 6) for x in s]
    [0.0, 0.5, 1.0]
    """

    start: float
    duration: float
    accel: float
    decel: float

    def __post_init__(self):
        for name in ("start", "duration", "accel", "decel"):
            object.__setattr__(self, name, real_scalar(getattr(self, name), name))
        if self.duration <= 0:
            raise ScaraValueError(f"duration must be positive, got {self.duration!r}")
        for name in ("accel", "decel"):
            value = getattr(self, name)
            if not 0 < value <= 1:
                raise ScaraValueError(f"{name} fraction must be in (0, 1], got {value!r}")
        if self.accel + self.decel > 1 + 1e-12:
            raise ScaraValueError(
                f"accel + decel fractions must not exceed 1, got {self.accel!r} + {self.decel!r} = "
                f"{self.accel + self.decel!r}"
            )

    @property
    def end(self):
        """End time, s."""
        return self.start + self.duration

    @property
    def peak_speed(self):
        """Top speed of the progress, 1/s."""
        return 1.0 / (self.duration * (1.0 - 0.5 * (self.accel + self.decel)))

    @property
    def acceleration(self):
        """Progress acceleration in the first ramp, 1/s^2."""
        return self.peak_speed / (self.accel * self.duration)

    @property
    def deceleration(self):
        """Magnitude of the progress deceleration in the last ramp, 1/s^2."""
        return self.peak_speed / (self.decel * self.duration)

    def phase_times(self):
        """``(t_a, t_d)``: the end of the acceleration ramp and the start of the deceleration ramp, s.

        Returns
        -------
        (float, float)
            ``(t_a, t_d)``, s.
        """
        return self.start + self.accel * self.duration, self.end - self.decel * self.duration

    def evaluate(self, t):
        """Progress and its derivatives at times ``t`` (any shape).

        Parameters
        ----------
        t : float or array_like
            Times, s.

        Returns
        -------
        s, sd, sdd : ndarray
            Progress (clamped to 0 before ``start`` and 1 after the end), its rate (1/s) and
            acceleration (1/s^2), each of the shape of ``t``.
        """
        t = np.asarray(t, dtype=float)
        v, a, d = self.peak_speed, self.acceleration, self.deceleration
        ta, td = self.phase_times()
        tau = t - self.start
        s = np.zeros_like(t)
        sd = np.zeros_like(t)
        sdd = np.zeros_like(t)
        ramp_up = (t >= self.start) & (t < ta)
        cruise = (t >= ta) & (t < td)
        ramp_down = (t >= td) & (t < self.end)
        after = t >= self.end
        s[ramp_up] = 0.5 * a * tau[ramp_up] ** 2
        sd[ramp_up] = a * tau[ramp_up]
        sdd[ramp_up] = a
        s_a = 0.5 * v * self.accel * self.duration
        s[cruise] = s_a + v * (t[cruise] - ta)
        sd[cruise] = v
        rem = self.end - t[ramp_down]
        s[ramp_down] = 1.0 - 0.5 * d * rem**2
        sd[ramp_down] = d * rem
        sdd[ramp_down] = -d
        s[after] = 1.0
        return s, sd, sdd
