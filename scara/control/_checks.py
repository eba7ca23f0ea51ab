"""Validation of controller gains: every failure names the field and the value."""

import math

import numpy as np

from ..errors import ScaraValueError

__all__ = ["positive_scalar", "positive_vector", "check_model"]


def positive_scalar(name, value, allow_inf=False):
    """``value`` as a float > 0 (finite unless ``allow_inf``), else :class:`ScaraValueError`."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ScaraValueError(f"{name} must be a positive number, got {value!r}") from None
    if math.isnan(v) or v <= 0 or (math.isinf(v) and not allow_inf):
        raise ScaraValueError(f"{name} must be a positive {'' if allow_inf else 'finite '}number, got {value!r}")
    return v


def positive_vector(name, value, size=4, allow_inf=False):
    """A scalar (repeated) or ``size`` entries, each > 0, as a tuple of floats."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ScaraValueError(f"{name} must be a positive number or {size} of them, got {value!r}") from None
    if a.ndim == 0:
        a = np.full(size, float(a))
    if a.shape != (size,):
        raise ScaraValueError(f"{name} must be a number or have {size} entries, got shape {a.shape}: {value!r}")
    for i, v in enumerate(a):
        if math.isnan(v) or v <= 0 or (math.isinf(v) and not allow_inf):
            kind = "positive" if allow_inf else "positive and finite"
            raise ScaraValueError(f"{name}[{i}] must be {kind}, got {float(v)!r} (in {name}={value!r})")
    return tuple(float(v) for v in a)


def check_model(model):
    """The parameters a controller believes: a :class:`scara.ScaraParameters` (default) -> its array copy."""
    from ..params import ScaraParameters

    if model is None:
        model = ScaraParameters()
    if not isinstance(model, ScaraParameters):
        raise ScaraValueError(f"model must be a ScaraParameters, got {type(model).__name__}")
    return model, np.array(model.as_array(), dtype=float)
