"""Marking a function as an experiment a study may run: :func:`experiment`.

A study sends its experiment to worker processes, so the function must be one they can import by
its module and name (Dask pickles a module-level function by reference): a function defined at the
top level of an importable module, not a lambda or a function nested in another. The mark records
what the runner needs to know without calling it: the keyword parameters a table may set, whether
it returns a :class:`~scara.sim.SimResult` (whose metrics come from
:data:`scara.study.METRICS <scara.study.metrics.METRICS>`) or a row of named numbers, and the
warm-up each worker runs once before its first run.

>>> from scara import study
>>> @study.experiment(returns=("y",))
... def square(x=1.0):
...     return {"y": x * x}
>>> study.experiment_info(square).parameters
('x',)
"""

import inspect
from dataclasses import dataclass

from ..errors import ScaraValueError
from ..validate import show

__all__ = ["ExperimentInfo", "experiment", "is_experiment", "experiment_info"]

ATTRIBUTE = "__scara_experiment__"
"""The attribute :func:`experiment` sets on the function it marks."""


@dataclass(frozen=True)
class ExperimentInfo:
    """What the study runner knows about an experiment (set by :func:`experiment`).

    Parameters
    ----------
    name : str
        ``module.qualname`` of the function.
    parameters : tuple of str
        The names of its keyword parameters (those a study's table may set).
    returns : tuple of str or None
        ``None`` for an experiment returning a :class:`~scara.sim.SimResult`; else the names of the
        numbers in the dict (row) it returns.
    warm : callable or None
        A function of no argument each worker runs once before its first run (compiling or loading
        kernels), or ``None``.
    """

    name: str
    parameters: tuple
    returns: tuple | None
    warm: object


def _keyword_names(fn):
    kinds = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    return tuple(p.name for p in inspect.signature(fn).parameters.values() if p.kind in kinds)


def _check_function(fn):
    if not inspect.isfunction(fn):
        raise ScaraValueError(f"experiment must be a Python function, got {show(fn)}")
    if "<" in fn.__qualname__:  # <lambda>, <locals>: workers could not import it by name
        raise ScaraValueError(
            f"experiment must be a function defined at the top level of a module (workers import it by name), "
            f"got {fn.__qualname__} of {fn.__module__}"
        )


def _check_returns(returns):
    if returns is None:
        return None
    if isinstance(returns, str) or not isinstance(returns, (tuple, list)):
        raise ScaraValueError(f"returns must be a tuple of metric names, got {show(returns)}")
    names = tuple(returns)
    if not names or not all(isinstance(n, str) and n for n in names) or len(set(names)) != len(names):
        raise ScaraValueError(f"returns must be a non-empty tuple of distinct names, got {show(returns)}")
    return names


def experiment(fn=None, *, returns=None, warm=None):
    """Mark ``fn`` as an experiment a study may run (a decorator, with or without arguments).

    Parameters
    ----------
    fn : function, optional
        A function defined at the top level of an importable module, its parameters set by keyword;
        it returns a :class:`~scara.sim.SimResult` (``returns=None``) or a dict holding at least the
        names in ``returns``. Omitted when the decorator is called with arguments.
    returns : tuple of str, optional
        The names of the numbers a row experiment returns (its metrics); ``None``: ``fn`` returns a
        :class:`~scara.sim.SimResult`, measured by :data:`scara.study.METRICS <scara.study.metrics.METRICS>`.
    warm : callable, optional
        A function of no argument (defined at module level) each worker runs once before its first
        run of the study, e.g. :func:`scara.experiments.warm_up() <scara.experiments.warmup.warm_up>`.

    Returns
    -------
    function
        ``fn`` itself, with the attribute ``__scara_experiment__`` holding its :class:`ExperimentInfo`
        (or, when ``fn`` is omitted, a decorator doing this).

    Raises
    ------
    scara.errors.ScaraValueError
        If ``fn`` is not a module-level function, ``returns`` not a tuple of distinct names or
        ``warm`` not callable.
    """
    returns = _check_returns(returns)
    if warm is not None and not callable(warm):
        raise ScaraValueError(f"warm must be a function of no argument or None, got {show(warm)}")

    def mark(f):
        _check_function(f)
        info = ExperimentInfo(f"{f.__module__}.{f.__qualname__}", _keyword_names(f), returns, warm)
        setattr(f, ATTRIBUTE, info)
        return f

    return mark if fn is None else mark(fn)


def is_experiment(fn):
    """Whether ``fn`` is marked by :func:`experiment`.

    Parameters
    ----------
    fn : object
        Anything.

    Returns
    -------
    bool
        ``True`` when ``fn`` carries an :class:`ExperimentInfo`.
    """
    return isinstance(getattr(fn, ATTRIBUTE, None), ExperimentInfo)


def experiment_info(fn):
    """The :class:`ExperimentInfo` of an experiment.

    Parameters
    ----------
    fn : function
        A function marked by :func:`experiment`.

    Returns
    -------
    ExperimentInfo
        Its name, keyword parameters, returned names and warm-up.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``fn`` is not marked (the message names ``experiment`` and shows the object).
    """
    if not is_experiment(fn):
        raise ScaraValueError(f"experiment must be a function marked with @scara.study.experiment, got {show(fn)}")
    return getattr(fn, ATTRIBUTE)
