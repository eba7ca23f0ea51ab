"""Errata of a printed matrix as a narrow table with the long expressions folded away.

:func:`errata_markdown` turns the rows of :func:`scara.symbolic.report.compare` into MyST Markdown: a
table of entry, difference (printed − derived, when it is short), and the reason, followed by one
folded dropdown per entry holding the printed and the derived expressions as display equations
broken to the column width (:func:`scara.viz.equations.equation`). Show it from a notebook cell with
``display(Markdown(...))`` and the cell metadata ``mystnb: {markdown_format: myst}``.
"""

from .equations import DEFAULT_WIDTH, equation, visible_length
from .tables import latex, markdown_table

__all__ = ["entry_latex", "errata_markdown"]

SHORT = 36
"""A difference of at most this many visible characters is shown in the table itself."""


def entry_latex(label):
    """LaTeX of an entry label of :func:`scara.symbolic.report.compare`: ``"b11"`` -> ``b_{11}``.

    Parameters
    ----------
    label : str
        A letter and the entry's indices, e.g. ``"b11"``.

    Returns
    -------
    str
        The LaTeX label.
    """
    name, index = label[0], label[1:]
    return f"{name}_{{{index}}}"


def errata_markdown(rows, reasons, width=DEFAULT_WIDTH):
    """MyST Markdown of the differences between printed and derived entries.

    Parameters
    ----------
    rows : list of dict
        As returned by :func:`scara.symbolic.report.compare` (keys ``entry``, ``printed``,
        ``derived``, ``difference``).
    reasons : dict of str to str
        The reason of each difference, by entry label (``"b11"``, ``"y1,3"``...), in Markdown.
    width : int
        Line budget of the folded equations, visible characters.

    Returns
    -------
    str
        A table (entry, printed − derived, reason) and one ``{dropdown}`` per entry with the printed
        and the derived expressions; ``"No entry differs."`` for no rows.

    Raises
    ------
    scara.errors.ScaraValueError
        If an entry of ``rows`` has no reason in ``reasons``.
    """
    from ..errors import ScaraValueError

    if not rows:
        return "No entry differs."
    missing = [r["entry"] for r in rows if r["entry"] not in reasons]
    if missing:
        raise ScaraValueError(f"reasons has no entry for {missing!r}")
    body = []
    for r in rows:
        diff = latex(r["difference"])
        shown = f"${diff}$".replace("|", r"\vert ") if visible_length(diff) <= SHORT else "see below"
        body.append((f"${entry_latex(r['entry'])}$", shown, reasons[r["entry"]]))
    parts = [markdown_table(("entry", "printed − derived", "reason"), body), ""]
    for r in rows:
        name = entry_latex(r["entry"])
        parts += [
            f":::{{dropdown}} ${name}$: printed and derived",
            "$$",
            equation(rf"{name}^{{\mathrm{{printed}}}}", r["printed"], width),
            "$$",
            "",
            "$$",
            equation(rf"{name}^{{\mathrm{{derived}}}}", r["derived"], width),
            "$$",
            "",
            "$$",
            equation(rf"{name}^{{\mathrm{{printed}}}} - {name}^{{\mathrm{{derived}}}}", r["difference"], width),
            "$$",
            ":::",
            "",
        ]
    return "\n".join(parts)
