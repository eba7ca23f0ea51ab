"""A study's table of parameter sets: checked and brought to one form.

The table comes as a ``pandas.DataFrame``, a list of dicts (one per run) or a dict of
equal-length columns. Every column names a keyword parameter of the experiment; every value is a
number, a bool or a string (one kind per column), never NaN or None. The checked table is a
DataFrame indexed by ``run`` (0 .. n-1, the table's order); each run travels to its worker as a
plain dict of Python values (:func:`rows`), and its content has a stable hash (:func:`table_hash`)
that tells a resumed study it is the same table.
"""

import hashlib
import json
import math
import numbers
from collections.abc import Mapping, Sequence

import numpy as np

from ..errors import ScaraValueError
from ..validate import show

__all__ = ["check_table", "rows", "table_hash"]


def _kind(value):
    """``"bool"``, ``"int"``, ``"float"`` or ``"str"``, else None; NaN is None."""
    if isinstance(value, (bool, np.bool_)):
        return "bool"
    if isinstance(value, str):
        return "str"
    if isinstance(value, (numbers.Integral, np.integer)):
        return "int"
    if isinstance(value, (numbers.Real, np.floating)):
        return None if math.isnan(float(value)) else "float"
    return None


def _python(value, kind):
    return {"bool": bool, "str": str, "int": int, "float": float}[kind](value)


def _columns_of(table):
    """``{name: list of values}`` from a DataFrame, a list of dicts or a dict of columns."""
    import pandas as pd

    if isinstance(table, pd.DataFrame):
        return {name: table[name].tolist() for name in table.columns}
    if isinstance(table, Mapping):
        columns = {}
        for name, column in table.items():
            if isinstance(column, (str, bytes)) or not isinstance(column, (Sequence, np.ndarray, pd.Series)):
                raise ScaraValueError(f"table must map each column name to a sequence of values, got "
                                      f"{show(column)} for column {name!r}")
            columns[name] = list(column)
        lengths = {name: len(c) for name, c in columns.items()}
        if len(set(lengths.values())) > 1:
            raise ScaraValueError(f"table's columns must have equal lengths, got {lengths}")
        return columns
    if isinstance(table, Sequence) and not isinstance(table, (str, bytes)):
        return _columns_of_rows(table)
    raise ScaraValueError(f"table must be a pandas DataFrame, a list of dicts or a dict of columns, got {show(table)}")


def _columns_of_rows(table):
    names = None
    for i, row in enumerate(table):
        if not isinstance(row, Mapping):
            raise ScaraValueError(f"table must be a list of dicts, got {show(row)} as row {i}")
        if names is None:
            names = list(row)
        elif set(row) != set(names):
            raise ScaraValueError(f"table's rows must all have the same keys: row 0 has {names}, row {i} {list(row)}")
    return {name: [row[name] for row in table] for name in names or []}


def _check_column(name, values):
    kinds = set()
    for i, value in enumerate(values):
        kind = _kind(value)
        if kind is None:
            raise ScaraValueError(
                f"table's column {name!r} must hold numbers, bools or strings (never NaN or None), "
                f"got {show(value)} in row {i}"
            )
        kinds.add(kind)
    if kinds == {"int", "float"}:
        return "float"
    if len(kinds) > 1:
        raise ScaraValueError(f"table's column {name!r} must hold one kind of value, got {sorted(kinds)}")
    return kinds.pop()


def check_table(table, parameters):
    """The table as a DataFrame indexed by ``run``, checked against the experiment's parameters.

    Parameters
    ----------
    table : pandas.DataFrame, list of dict or dict of sequences
        One parameter set per row (a DataFrame's own index is dropped: runs are numbered in order).
    parameters : tuple of str
        The experiment's keyword parameters (``ExperimentInfo.parameters``).

    Returns
    -------
    pandas.DataFrame
        One row per run, index ``run`` = 0 .. n-1, a column per parameter given, dtype ``int64``,
        ``float64`` (integers and floats mixed), ``bool`` or ``str``.

    Raises
    ------
    scara.errors.ScaraValueError
        If the table is of another type, empty, ragged, names a column that is not a parameter, or holds a
        value that is not a number, bool or string (or is NaN); the message names ``table``.
    """
    import pandas as pd

    columns = _columns_of(table)
    n = len(table.index) if isinstance(table, pd.DataFrame) else len(next(iter(columns.values()), ()))
    if n == 0 or not columns:
        raise ScaraValueError(f"table must have at least one row and one column, got {show(table)}")
    for name in columns:
        if not isinstance(name, str) or name not in parameters:
            raise ScaraValueError(f"table's column {name!r} is not a parameter of the experiment, whose "
                                  f"parameters are {list(parameters)}")
    data = {}
    for name, values in columns.items():
        kind = _check_column(name, values)
        data[name] = pd.Series([_python(v, kind) for v in values], dtype={"str": "str"}.get(kind, kind))
    frame = pd.DataFrame(data)
    frame.index = pd.RangeIndex(n, name="run")
    return frame


def rows(frame):
    """Each run's parameters as a plain dict of Python values, in table order.

    Parameters
    ----------
    frame : pandas.DataFrame
        A table from :func:`check_table`.

    Returns
    -------
    list of dict
        ``[{name: value}, ...]``, one per run, values of types ``int``, ``float``, ``bool``, ``str``.
    """
    return [{k: (v.item() if isinstance(v, np.generic) else v) for k, v in row.items()}
            for row in frame.to_dict(orient="records")]


def table_hash(frame):
    """A SHA-256 of the table's columns and values (exact: floats by their shortest repr).

    Parameters
    ----------
    frame : pandas.DataFrame
        A table from :func:`check_table`.

    Returns
    -------
    str
        64 hexadecimal digits.
    """
    text = json.dumps({"columns": list(frame.columns), "rows": [list(r.values()) for r in rows(frame)]})
    return hashlib.sha256(text.encode()).hexdigest()
