"""Validation of controller gains: every failure names the field and the value."""

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ScaraValueError
from ..validate import real_array, real_scalar

__all__ = ["positive_scalar", "positive_vector", "check_gains", "check_model", "JointPD"]


def positive_scalar(name, value, allow_inf=False):
    """``value`` as a float > 0 (finite unless ``allow_inf``), else :class:`ScaraValueError`.

    Parameters
    ----------
    name : str
        Name of the argument being checked, quoted in the error message.
    value : float-like
        The value to check, in whatever unit the argument has (the check is unit-free); a bool or a
        string is refused (:func:`scara.validate.real_scalar`).
    allow_inf : bool
        Accept ``inf`` (e.g. "no limit"). Default False: finite only.

    Returns
    -------
    float
    """
    if allow_inf and isinstance(value, (float, np.floating)) and value == math.inf:
        return math.inf
    return real_scalar(value, name, positive=True)


def positive_vector(name, value, size=4, allow_inf=False):
    """A scalar (repeated) or ``size`` entries, each > 0, as a tuple of floats.

    Parameters
    ----------
    name : str
        Name of the argument being checked, quoted in the error message (with the index of a bad entry).
    value : float or (size,) array-like
        A scalar, repeated ``size`` times, or one entry per joint, in the argument's unit (unit-free
        check); bools and strings are refused (:func:`scara.validate.real_array`).
    size : int
        Number of entries expected. Default 4 (one per joint).
    allow_inf : bool
        Accept ``inf`` entries. Default False: finite only.

    Returns
    -------
    tuple of float
    """
    a = real_array(value, name, positive=True, allow_inf=allow_inf)
    if a.ndim == 0:
        a = np.full(size, float(a))
    if a.shape != (size,):
        raise ScaraValueError(f"{name} must be a number or have {size} entries, got shape {a.shape}: {value!r}")
    return tuple(float(v) for v in a)


def check_model(model):
    """The parameters a controller believes: a :class:`scara.ScaraParameters` (default) -> its array copy.

    Parameters
    ----------
    model : ScaraParameters or None
        Geometry, masses, inertias and gear ratios the controller believes (SI units, see
        :class:`scara.ScaraParameters`); ``None`` means the book's robot, ``ScaraParameters()``.

    Returns
    -------
    model : ScaraParameters
    array : 1-D float array
        ``model.as_array()``, a copy.
    """
    from ..params import ScaraParameters

    if model is None:
        model = ScaraParameters()
    if not isinstance(model, ScaraParameters):
        raise ScaraValueError(f"model must be a ScaraParameters, got {type(model).__name__}")
    return model, np.array(model.as_array(), dtype=float)


def check_gains(gains, cls, what=None):
    """``gains`` if it is a ``cls`` (``None`` means ``cls()``, the book's defaults), else :class:`ScaraValueError`.

    Parameters
    ----------
    gains : cls instance or None
        The gains given to a controller factory.
    cls : type
        The family's frozen ``Gains`` dataclass (it validates its own fields when built).
    what : str, optional
        How the message names the expected type (default ``<module>.<class>``, e.g. ``robust.Gains``).
    """
    if gains is None:
        return cls()
    if not isinstance(gains, cls):
        what = what or f"{cls.__module__.rsplit('.', 1)[-1]}.{cls.__name__}"
        raise ScaraValueError(f"gains must be a {what}, got {type(gains).__name__}")
    return gains


@dataclass(frozen=True)
class JointPD:
    """Per-joint ``K_P`` and ``K_D`` gains, each a positive number or 4 of them, checked when built.

    The base of the joint-space families' ``Gains`` (each subclass sets its defaults and units).

    Parameters
    ----------
    K_P, K_D : float or 4-tuple
        Proportional and derivative gains per joint (units of the subclass), > 0 and finite.
    """

    K_P: object
    K_D: object

    def __post_init__(self):
        object.__setattr__(self, "K_P", positive_vector("K_P", self.K_P))
        object.__setattr__(self, "K_D", positive_vector("K_D", self.K_D))

    def as_array(self):
        """Flat gains ``[K_P (4), K_D (4)]`` (8,)."""
        return np.array(self.K_P + self.K_D)
