"""Argument checks shared by every public entry point of :mod:`scara`.

Each check returns the value in a canonical form (a Python ``float``, an ``int``, a float
``ndarray``, a member of a closed set) or raises :class:`scara.errors.ScaraValueError` whose
message names the argument and shows the value. The rules are the same everywhere:

* numbers are real and finite: Python ``int``/``float``, numpy integer and floating scalars and
  arrays, or any ``numbers.Real``; strings (also strings of digits such as ``'1234'``),
  bytes, complex numbers, ``None``, dicts, sets and other objects are refused, never coerced;
* ``bool`` is not a number (``True`` is not ``1.0``) unless a check says ``allow_bool=True``;
* a scalar is a scalar: a one-element array where a scalar is expected is refused;
* values are returned as given: nothing is clipped, rounded or wrapped (an angle of 4 rad stays
  4 rad), so a check either keeps the value or refuses it with the allowed range.

The checks are cheap (a few microseconds) and run before any generated or compiled code, which
checks nothing itself (see :mod:`scara.compiled`).

Examples
--------
>>> real_scalar(0.5, "dt", positive=True)
0.5
>>> real_scalar("0.5", "dt")
Traceback (most recent call last):
...
scara.errors.ScaraValueError: dt must be a real number, got '0.5' (str)
>>> real_array([[0, 0, 0.1, 0]], "q", shape=(..., 4)).shape
(1, 4)
>>> choice("xyz", "task", ("xy", "xyz"))
'xyz'
"""

import math
import numbers

import numpy as np

from .errors import ScaraValueError

__all__ = ["real_scalar", "real_array", "choice", "int_index", "stack_shapes", "flag", "show", "sample_count"]

_NUMERIC_KINDS = "iuf"


def show(value, limit=120):
    """A short ``repr`` of ``value`` for error messages (long ones cut to ``limit`` characters).

    Parameters
    ----------
    value : object
        Any object.
    limit : int
        Longest text returned, characters.

    Returns
    -------
    str
        The text, at most ``limit`` characters.
    """
    try:
        text = repr(value)
    except Exception:  # a hostile __repr__ must not hide the real error
        text = f"<{type(value).__name__} object>"
    if len(text) > limit:
        text = text[: limit - 5] + " ...)"
    return text


def _got(value):
    return f"got {show(value)} ({type(value).__name__})"


def _bounds_text(positive, nonnegative, low, high):
    parts = []
    if positive:
        parts.append("> 0")
    elif nonnegative:
        parts.append(">= 0")
    if low is not None:
        parts.append(f">= {low:g}")
    if high is not None:
        parts.append(f"<= {high:g}")
    return " and ".join(parts)


def _check_bounds(a, name, value, positive, nonnegative, low, high, unit):
    a = np.asarray(a, dtype=float)
    bad = np.zeros(a.shape, dtype=bool)
    if positive:
        bad |= ~(a > 0)
    if nonnegative:
        bad |= ~(a >= 0)
    if low is not None:
        bad |= ~(a >= low)
    if high is not None:
        bad |= ~(a <= high)
    if np.any(bad):
        where = ""
        if np.ndim(a):
            idx = tuple(int(i) for i in np.argwhere(bad)[0])
            where = f" (entry {idx} is {float(a[idx])!r})"
        u = f" {unit}" if unit else ""
        raise ScaraValueError(
            f"{name} must be {_bounds_text(positive, nonnegative, low, high)}{u}, got {show(value)}{where}"
        )


def real_scalar(value, name, *, positive=False, nonnegative=False, low=None, high=None, allow_bool=False, unit=""):
    """``value`` as a finite Python ``float``, else :class:`~scara.errors.ScaraValueError` naming ``name``.

    Parameters
    ----------
    value : object
        A real number (``int``, ``float``, numpy real scalar or 0-d array, ``numbers.Real``).
    name : str
        The argument's name, used in the message.
    positive, nonnegative : bool
        Require ``> 0`` or ``>= 0``.
    low, high : float, optional
        Inclusive bounds.
    allow_bool : bool
        Accept ``True``/``False`` as 1.0/0.0 (only where a function documents it).
    unit : str
        Unit shown in the message, e.g. ``"s"``.

    Returns
    -------
    float

    Raises
    ------
    scara.errors.ScaraValueError
        If ``value`` is not a single finite real number (a string, a bool unless ``allow_bool``, an array) or
        lies outside its bounds; the message names ``name``.
    """
    if isinstance(value, (bool, np.bool_)) and not allow_bool:
        raise ScaraValueError(f"{name} must be a real number, not a bool, {_got(value)}")
    if isinstance(value, np.ndarray):
        if value.shape != ():
            raise ScaraValueError(f"{name} must be a single real number, got an array of shape {value.shape}")
        if value.dtype.kind not in _NUMERIC_KINDS and not (allow_bool and value.dtype.kind == "b"):
            raise ScaraValueError(f"{name} must be a real number, got an array of dtype {value.dtype}")
        value = value[()]
    if isinstance(value, (bool, np.bool_)):
        out = float(value)
    elif isinstance(value, (numbers.Real, np.integer, np.floating)):
        try:
            out = float(value)
        except (OverflowError, TypeError, ValueError):
            raise ScaraValueError(f"{name} must be a finite real number, {_got(value)}") from None
    else:
        raise ScaraValueError(f"{name} must be a real number, {_got(value)}")
    if not math.isfinite(out):
        raise ScaraValueError(f"{name} must be finite, got {show(value)}")
    _check_bounds(out, name, value, positive, nonnegative, low, high, unit)
    return out


def _shape_ok(shape, spec):
    if spec is None:
        return True
    spec = tuple(spec)
    if spec and spec[0] is Ellipsis:
        tail = spec[1:]
        if len(shape) < len(tail):
            return False
        shape = shape[len(shape) - len(tail) :] if tail else ()
        spec = tail
    if len(shape) != len(spec):
        return False
    return all(s is None or s == n for n, s in zip(shape, spec))


def _spec_text(spec):
    items = ", ".join("..." if s is Ellipsis else "N" if s is None else str(s) for s in spec)
    return "(" + items + ("," if len(spec) == 1 else "") + ")"


def real_array(value, name, shape=None, *, positive=False, nonnegative=False, low=None, high=None, allow_bool=False,
               unit="", min_size=None, allow_inf=False):
    """``value`` as a finite float ``ndarray`` of the given shape, else :class:`~scara.errors.ScaraValueError`.

    Parameters
    ----------
    value : array_like
        Real numbers: a number, nested lists/tuples of numbers, or a numpy array of integer or
        floating dtype. Strings, bytes, dicts, sets, ``None``, complex and boolean arrays (unless
        ``allow_bool``) and ragged nests are refused.
    name : str
        The argument's name.
    shape : tuple, optional
        Required shape: integers are exact lengths, ``None`` any length, and a leading ``...``
        any number of leading axes, e.g. ``(4,)``, ``(None, 4)``, ``(..., 4)``.
    positive, nonnegative : bool
        Require every entry ``> 0`` or ``>= 0``.
    low, high : float, optional
        Inclusive bounds of every entry.
    allow_bool : bool
        Take ``True``/``False`` entries as 1/0 (refused by default).
    unit : str
        Unit shown in the error message.
    min_size : int, optional
        Minimum number of entries along the first axis.
    allow_inf : bool
        Accept ``+inf`` entries (e.g. "no limit", "frozen"); ``nan`` and ``-inf`` are still refused.

    Returns
    -------
    ndarray of float64
        A new array when a conversion was needed; the input itself when it already was one.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``value`` is not a regular array of finite real numbers (bools refused unless ``allow_bool``) of the
        given shape, size and bounds; the message names ``name``.
    """
    if isinstance(value, (str, bytes, dict, set, frozenset)) or value is None:
        raise ScaraValueError(f"{name} must be an array of real numbers, {_got(value)}")
    if isinstance(value, (bool, np.bool_)) and not allow_bool:
        raise ScaraValueError(f"{name} must contain real numbers, not bools, {_got(value)}")
    if isinstance(value, (list, tuple)) and not allow_bool and _holds_bool(value):
        raise ScaraValueError(f"{name} must contain real numbers, not bools, {_got(value)}")
    try:
        a = np.asarray(value)
    except (TypeError, ValueError, OverflowError):
        raise ScaraValueError(
            f"{name} must be an array of real numbers (a regular nest of lists), {_got(value)}"
        ) from None
    kind = a.dtype.kind
    if kind == "O":
        flat = a.ravel().tolist() if a.ndim else [a[()]]
        for v in flat:
            real = isinstance(v, (numbers.Real, np.integer, np.floating))
            if isinstance(v, (bool, np.bool_)) and not allow_bool or not real:
                raise ScaraValueError(f"{name} must contain only real numbers, found {show(v)} ({type(v).__name__})")
        try:
            a = a.astype(float)
        except (OverflowError, TypeError, ValueError):
            raise ScaraValueError(f"{name} must contain finite real numbers, got {show(value)}") from None
    elif kind == "b" and not allow_bool:
        raise ScaraValueError(f"{name} must contain real numbers, not bools, got {show(value)}")
    elif kind not in _NUMERIC_KINDS + "b":
        raise ScaraValueError(f"{name} must contain real numbers, got {show(value)} (dtype {a.dtype})")
    if a.dtype != np.float64:
        a = a.astype(np.float64)
    if shape is not None and not _shape_ok(a.shape, shape):
        raise ScaraValueError(f"{name} must have shape {_spec_text(tuple(shape))}, got shape {a.shape}: {show(value)}")
    if min_size is not None and (a.ndim == 0 or a.shape[0] < min_size):
        raise ScaraValueError(f"{name} must have at least {min_size} entries, got shape {a.shape}")
    finite = np.isfinite(a)
    if allow_inf:
        finite |= np.isposinf(a)
    if not finite.all():
        idx = tuple(int(i) for i in np.argwhere(~finite)[0])
        raise ScaraValueError(f"{name} must be finite, got {float(a[idx])!r} at index {idx}")
    _check_bounds(a, name, value, positive, nonnegative, low, high, unit)
    return a


def _holds_bool(value):
    """Whether a nest of lists and tuples holds a bool (numpy would turn ``[True, 0.5]`` into ``[1.0, 0.5]``)."""
    for v in value:
        if isinstance(v, (bool, np.bool_)) or isinstance(v, (list, tuple)) and _holds_bool(v):
            return True
    return False


def choice(value, name, options):
    """``value`` if it is one of ``options`` (a closed set of names), else :class:`~scara.errors.ScaraValueError`.

    Only hashable values of the options' types are compared, so ``1`` never matches ``True`` and
    an array never reaches ``==``.

    Parameters
    ----------
    value : object
        The argument as given.
    name : str
        Its name, for the error message.
    options : iterable
        The accepted values.

    Returns
    -------
    object
        The member of ``options`` equal to ``value`` (of the same type).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``value`` is not one of ``options``; the message names ``name``.
    """
    options = tuple(options)
    types = {type(o) for o in options}
    if type(value) in types:
        for o in options:
            if type(o) is type(value) and o == value:
                return o
    raise ScaraValueError(f"{name} must be one of {options}, {_got(value)}")


def int_index(value, name, low=None, high=None):
    """``value`` as an ``int`` (Python or numpy integer; not bool, not float), optionally in ``[low, high]``.

    Parameters
    ----------
    value : object
        The argument as given.
    name : str
        Its name, for the error message.
    low, high : int, optional
        Inclusive bounds.

    Returns
    -------
    int
        ``value`` as a Python int.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``value`` is not an integer (a bool or a float is refused) or lies outside ``[low, high]``.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise ScaraValueError(f"{name} must be an integer, {_got(value)}")
    out = int(value)
    if (low is not None and out < low) or (high is not None and out > high):
        lo = "" if low is None else f">= {low}"
        hi = "" if high is None else f"<= {high}"
        raise ScaraValueError(f"{name} must be an integer {' and '.join(p for p in (lo, hi) if p)}, got {out}")
    return out


def flag(value, name):
    """``value`` if it is a ``bool`` (or numpy bool), else :class:`~scara.errors.ScaraValueError`.

    Parameters
    ----------
    value : object
        The argument as given.
    name : str
        Its name, for the error message.

    Returns
    -------
    bool
        ``value`` as a Python bool.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``value`` is not True or False; the message names ``name``.
    """
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ScaraValueError(f"{name} must be True or False, {_got(value)}")


SAMPLE_RTOL = 1e-9
"""Relative tolerance of :func:`sample_count`: how far ``duration`` may be from a whole number of steps."""


def sample_count(dt, duration, *, dt_name="dt", duration_name="duration"):
    """The number of steps ``duration / dt``, refused unless it is a whole number (to :data:`SAMPLE_RTOL`).

    A fixed-step loop runs whole steps only: a ``duration`` between two multiples of ``dt`` would end
    early (or late) without a word, so it is refused with both values in the message.

    Parameters
    ----------
    dt : float
        Step, s, > 0.
    duration : float
        Length of the run, s, > 0 and ``k dt`` for an integer ``k >= 1`` within a relative
        ``SAMPLE_RTOL`` of ``duration``.
    dt_name, duration_name : str
        The arguments' names, for the message.

    Returns
    -------
    int
        ``k = round(duration / dt)``.

    Raises
    ------
    ScaraValueError
        If either is not a positive finite number, ``dt > duration``, or ``duration`` is not a whole
        number of steps.

    Examples
    --------
    >>> sample_count(1e-3, 0.05)
    50
    >>> sample_count(0.7, 1.0)
    Traceback (most recent call last):
    ...
    scara.errors.ScaraValueError: duration = 1.0 s must be a whole ...
    """
    dt = real_scalar(dt, dt_name, positive=True, unit="s")
    duration = real_scalar(duration, duration_name, positive=True, unit="s")
    steps = duration / dt
    k = int(round(steps))
    if k < 1 or abs(k * dt - duration) > SAMPLE_RTOL * duration:
        raise ScaraValueError(
            f"{duration_name} = {duration!r} s must be a whole number of steps {dt_name} = {dt!r} s ({steps:.3g} steps)"
        )
    return k


def stack_shapes(names_and_arrays, core=1):
    """Common leading shape of stacks of states, checked before any generated code runs.

    Parameters
    ----------
    names_and_arrays : iterable of (str, ndarray)
        Checked arrays (e.g. from :func:`real_array` with ``shape=(..., 4)``).
    core : int
        Number of trailing axes that make one state (1 for vectors).

    Returns
    -------
    tuple
        The broadcast leading shape. Leading shapes match when numpy broadcasting accepts them
        (equal, or a single state against a stack); otherwise :class:`~scara.errors.ScaraValueError` lists them.

    Raises
    ------
    scara.errors.ScaraValueError
        If the leading (stack) shapes of the arrays do not match.
    """
    pairs = list(names_and_arrays)
    leads = [(n, a.shape[: a.ndim - core]) for n, a in pairs]
    try:
        return np.broadcast_shapes(*(s for _, s in leads))
    except ValueError:
        text = ", ".join(f"{n} {s}" for n, s in leads)
        raise ScaraValueError(f"leading shapes of the stacked states do not match: {text}") from None
