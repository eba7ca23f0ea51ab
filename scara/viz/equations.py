"""Long symbolic expressions as display equations that fit the book's text column.

A sympy sum printed on one line can be thousands of pixels wide (the SCARA's kinetic energy is about
6000 px). The functions here break a sum into its terms and pack the terms greedily into the lines of
an ``aligned`` environment, so that no line is wider than ``width`` *visible characters* (a rough
measure: a LaTeX command such as ``\\theta`` counts as one character, braces, ``^`` and ``_`` as
none). A term that is a product with a long sum inside (``\\dot d_3^2 (a + b + ...)``) is opened up,
its inner sum broken over lines between ``\\Big(`` and ``\\Big)``. A matrix too wide for the column is
shown with its long entries named (``c_{11}``, ...) and each named entry written out below.

At the book's text size MathJax draws about 11 px per visible character, so the default width of 50
characters keeps a line under about 560 px, inside the 688 px column.

sympy is imported inside the functions, so importing :mod:`scara.viz` stays cheap.
"""

import re

from .tables import latex

__all__ = ["DEFAULT_WIDTH", "equation", "matrix_equations", "show", "show_matrix", "visible_length"]

DEFAULT_WIDTH = 50
"""Default budget of one equation line, in visible characters (about 560 px at the text size)."""

_IGNORED = re.compile(r"\\(left|right|Big|big|mathrm|operatorname|text|mathsf|quad|qquad|,|;|!)(?![a-zA-Z])")
_COMMAND = re.compile(r"\\[a-zA-Z]+")


def visible_length(tex):
    """Rough width of a LaTeX string in characters as MathJax draws it.

    Parameters
    ----------
    tex : str
        LaTeX of one line (no line breaks).

    Returns
    -------
    int
        Number of drawn characters: each command (``\\theta``, ``\\cos``...) counts as one, except
        spacing and sizing commands (none) and operator names (their letters); braces, ``^``, ``_``
        and spaces count as none. Sub- and superscripts count fully, which overestimates slightly.
    """
    s = _IGNORED.sub("", tex)
    s = re.sub(r"\\(cos|sin|tan)(?![a-zA-Z])", "xxx", s)
    s = _COMMAND.sub("x", s)
    s = re.sub(r"[{}^_\s&]", "", s)
    return len(s)


def _check_width(width):
    from ..errors import ScaraValueError

    if not (isinstance(width, int) and width >= 10):
        raise ScaraValueError(f"width must be an integer of at least 10 visible characters, got {width!r}")


def _signed(term):
    """(sign, positive part) of one term of a sum: ``("-", t)`` for ``-t``."""
    if term.could_extract_minus_sign():
        return "-", -term
    return "+", term


def _term_tokens(term, width):
    """The pieces of one term between which a line may break, the first with its sign."""
    import sympy as sp

    sign, t = _signed(term)
    text = latex(t)
    if visible_length(text) <= width // 2 or not t.is_Mul:
        return [f"{sign} {text}"]
    sums = [f for f in t.args if f.is_Add]
    if len(sums) != 1:
        return [f"{sign} {text}"]
    inner = sums[0]
    rest = sp.Mul(*[f for f in t.args if f is not inner])
    prefix = "" if rest == 1 else latex(rest) + " "
    tokens = _sum_tokens(inner, width)
    tokens[0] = f"{sign} {prefix}\\Big( {tokens[0].removeprefix('+ ')}"
    tokens[-1] = tokens[-1] + " \\Big)"
    return tokens


def _sum_tokens(expr, width):
    import sympy as sp

    terms = expr.as_ordered_terms() if isinstance(expr, sp.Add) else [expr]
    tokens = []
    for term in terms:
        tokens += _term_tokens(term, width)
    return tokens


def equation(lhs, expr, width=DEFAULT_WIDTH):
    """LaTeX of ``lhs = expr``, broken into lines of at most ``width`` visible characters.

    Parameters
    ----------
    lhs : str
        LaTeX of the left-hand side.
    expr : sympy expression
        A scalar expression; a sum is broken between its terms (and inside a long product's sum).
    width : int
        Budget of each line, visible characters (see :func:`visible_length`).

    Returns
    -------
    str
        ``lhs = ...`` on one line when it fits, otherwise an ``aligned`` environment with the
        continuation lines starting with their sign. A single term longer than ``width`` stays whole.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``width`` is not an integer of at least 10.
    """
    _check_width(width)
    one_line = f"{lhs} = {latex(expr)}"
    if visible_length(one_line) <= width:
        return one_line
    tokens = _sum_tokens(expr, width)
    tokens[0] = tokens[0].removeprefix("+ ")
    lines, current = [], ""
    first_budget = width - visible_length(lhs) - 1
    for token in tokens:
        budget = first_budget if not lines else width - 2
        if current and visible_length(current + token) > budget:
            lines.append(current)
            current = token
        else:
            current = f"{current} {token}" if current else token
    lines.append(current)
    body = " \\\\\n  &\\quad ".join(lines)
    return f"\\begin{{aligned}}\n  {lhs} = {{}}& {body}\n\\end{{aligned}}"


def matrix_equations(lhs, matrix, entry="m", width=DEFAULT_WIDTH):
    """LaTeX of ``lhs = matrix``, with the entries that do not fit named and written out below.

    Parameters
    ----------
    lhs : str
        LaTeX of the left-hand side.
    matrix : sympy.Matrix
    entry : str
        LaTeX of the letter naming the long entries: entry ``(i, j)`` becomes ``{entry}_{ij}``
        (1-based).
    width : int
        Budget of each line, visible characters.

    Returns
    -------
    list of str
        The matrix equation first, then one :func:`equation` per named entry. A single string in the
        list when the whole matrix fits.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``width`` is not an integer of at least 10.
    """
    import sympy as sp

    _check_width(width)
    rows, cols = matrix.shape
    texts = [[latex(matrix[i, j]) for j in range(cols)] for i in range(rows)]
    budget = width - visible_length(lhs) - 4

    def row_width(columns):
        return sum(max(visible_length(texts[i][j]) for i in range(rows)) + 2 for j in columns)

    if row_width(range(cols)) <= budget:
        return [f"{lhs} = {latex(matrix)}"]
    cell = max(4, budget // cols - 2)
    named = {}
    shown = sp.zeros(rows, cols)
    for i in range(rows):
        for j in range(cols):
            if visible_length(texts[i][j]) > cell:
                name = f"{entry}_{{{i + 1}{j + 1}}}"
                named.setdefault(matrix[i, j], name)
                shown[i, j] = sp.Symbol(named[matrix[i, j]])
            else:
                shown[i, j] = matrix[i, j]
    out = [f"{lhs} = {latex(shown)}"]
    done = set()
    for i in range(rows):
        for j in range(cols):
            name = named.get(matrix[i, j]) if visible_length(texts[i][j]) > cell else None
            if name is not None and name not in done:
                done.add(name)
                out.append(equation(name, matrix[i, j], width))
    return out


def show(lhs, expr, width=DEFAULT_WIDTH, entry="m"):
    """Display ``lhs = expr`` in a notebook: :func:`equation`, or :func:`matrix_equations` for a matrix.

    Parameters
    ----------
    lhs : str
        LaTeX of the left-hand side.
    expr : sympy expression or matrix
    width : int
        Budget of each line, visible characters.
    entry : str
        Letter naming a matrix's long entries.
    """
    from IPython.display import Math, display

    if getattr(expr, "is_Matrix", False):
        for tex in matrix_equations(lhs, expr, entry, width):
            display(Math(tex))
    else:
        display(Math(equation(lhs, expr, width)))


def show_matrix(lhs, matrix, entry="m", width=DEFAULT_WIDTH):
    """Display :func:`matrix_equations`, one display equation each (a notebook helper).

    Parameters
    ----------
    lhs : str
        LaTeX of the left-hand side.
    matrix : sympy.Matrix
        The matrix shown.
    entry : str
        LaTeX of the letter naming the long entries (see :func:`matrix_equations`).
    width : int
        Budget of each line, visible characters.
    """
    from IPython.display import Math, display

    for tex in matrix_equations(lhs, matrix, entry, width):
        display(Math(tex))
