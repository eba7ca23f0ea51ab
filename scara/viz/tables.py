"""Markdown tables and LaTeX for the model notebook.

Every function returns a string: a Markdown table (to show with ``IPython.display.Markdown``) or a
LaTeX expression (for ``IPython.display.Math``). Symbols are written in the book's notation
(``\\dot\\theta_1``, ``m_{l_2}``, ``k_{r_3}``...). sympy is imported inside the functions that need
it, so that importing :mod:`scara.viz` stays cheap.
"""

import re
from dataclasses import fields

__all__ = [
    "latex",
    "parameter_table",
    "errata_table",
    "base_parameter_table",
    "identifiability_table",
    "PARAMETER_INFO",
    "PI_REASONS",
]

PARAMETER_INFO = {
    "a1": ("$a_1$", "m", "length of link 1 (DH $a_1$, report Table 4)"),
    "a2": ("$a_2$", "m", "length of link 2 (DH $a_2$, report Table 4)"),
    "l1": ("$l_1$", "m", "distance of the centre of mass of link 1 from joint 1"),
    "l2": ("$l_2$", "m", "distance of the centre of mass of link 2 from joint 2"),
    "l3": ("$l_3$", "m", "depth of the centre of mass of the quill (link 3) below frame 3"),
    "l4": ("$l_4$", "m", "depth of the centre of mass of the wrist (link 4) below frame 4"),
    "g0": ("$g_0$", "m/s²", "gravitational acceleration, along $-z_0$"),
    "m_l": ("$m_{l_1}, \\dots, m_{l_4}$", "kg", "link masses"),
    "I_l": (
        "$I_{l_1}, \\dots, I_{l_4}$",
        "kg m²",
        "link moments of inertia about the vertical axis through the link's centre of mass",
    ),
    "m_m": ("$m_{m_1}, \\dots, m_{m_4}$", "kg", "motor masses (motors 3 and 4 ride on the vertical stage)"),
    "I_m": ("$I_{m_1}, \\dots, I_{m_4}$", "kg m²", "rotor moments of inertia about the motor axis"),
    "k_r": (
        "$k_{r_1}, \\dots, k_{r_4}$",
        "rad/rad (joints 1, 2, 4), rad/m (joint 3)",
        "gear ratios: rotor speed over joint speed",
    ),
}
"""Symbol, unit and meaning of each :class:`scara.ScaraParameters` field."""

PI_REASONS = {
    "m_l1": "link 1 turns about the fixed joint-1 axis in a horizontal plane: its centre of mass "
    "never changes height, and its motion is fully described by its inertia about joint 1",
    "m_l2": "as a point at the elbow (distance $a_1$ from joint 1) it only adds $m_{l_2} a_1^2$ to the "
    "constant part of $b_{11}$, like an inertia of link 1",
    "m_l3": "the quill, the wrist and motors 3 and 4 sit at the same horizontal place and move together "
    "along $d_3$: only their total mass shows",
    "m_l4": "same as $m_{l_3}$: only the total mass of the vertical stage shows",
    "m_l1*l1": "link 1 moves in a horizontal plane about a fixed axis: its first moment multiplies no "
    "velocity, acceleration or gravity term",
    "m_l2*l2": "the only term coupling joints 1 and 2 through $\\cos\\theta_2$ besides the stage mass, "
    "which is fixed by joint 3",
    "m_l3*l3": "the quill's centre of mass lies on the vertical joint axis: its depth only adds a "
    "constant to the potential energy",
    "m_l4*l4": "same as $m_{l_3} l_3$ for the wrist",
    "I_l1+m_l1*l1^2": "everything that turns with joint 1 about the fixed axis only adds up in the "
    "constant part of $b_{11}$",
    "I_l2+m_l2*l2^2": "the quill turns exactly with link 2 about a vertical axis, so their inertias "
    "always appear summed",
    "I_l3": "same as $I_{l_2} + m_{l_2} l_2^2$: link 3 and link 2 have the same angular velocity",
    "I_l4": "the wrist's inertia enters $b_{14}$ and $b_{44}$ with weight 1, the rotor 4 with $k_{r_4}$ "
    "and $k_{r_4}^2$: the two are told apart",
    "m_m1": "motor 1 stands on the base: its stator never moves",
    "m_m2": "motor 2 sits on the elbow axis: like $m_{l_2}$, it only adds $m_{m_2} a_1^2$ to $b_{11}$",
    "m_m3": "same as $m_{l_3}$: only the total mass of the vertical stage shows",
    "m_m4": "same as $m_{l_3}$: only the total mass of the vertical stage shows",
    "I_m1": "rotor 1 turns at $k_{r_1}\\dot\\theta_1$ about the fixed axis: it adds "
    "$I_{m_1} k_{r_1}^2$ to the constant part of $b_{11}$ only",
    "I_m2": "rotor 2 enters $b_{11}$, $b_{12}$, $b_{22}$ with weights $1$, $k_{r_2}$, $k_{r_2}^2$, unlike "
    "any link inertia",
    "I_m3": "rotor 3 enters $b_{13}$ and $b_{33}$ with $k_{r_3}$ and $k_{r_3}^2$, unlike the stage mass",
    "I_m4": "rotor 4 enters $b_{14}$ and $b_{44}$ with $k_{r_4}$ and $k_{r_4}^2$, unlike the wrist",
}
"""Physical reason for the identifiability of each entry of the report's ``pi`` (Eq. 23), by name."""

_CLASS_LABELS = {
    "individual": "individually",
    "combination": "only in combination",
    "none": "not at all",
}


def _latex_names():
    """``{Symbol: LaTeX}`` for every symbol of :mod:`scara.symbolic.symbols`, book notation."""
    from ..symbolic import symbols as s

    names = {}
    joint = [r"\theta_{1}", r"\theta_{2}", "d_{3}", r"\theta_{4}"]
    for i, base in enumerate(joint):
        letter, sub = base.rsplit("_", 1)
        names[s.q[i]] = base
        names[s.qd[i]] = rf"\dot{{{letter}}}_{sub}"
        names[s.qdd[i]] = rf"\ddot{{{letter}}}_{sub}"
        names[s.qd_r[i]] = rf"\dot{{{letter}}}_{{r,{sub[1:-1]}}}"
        names[s.qdd_r[i]] = rf"\ddot{{{letter}}}_{{r,{sub[1:-1]}}}"
    for i in range(4):
        names[s.m_l[i]] = f"m_{{l_{i + 1}}}"
        names[s.I_l[i]] = f"I_{{l_{i + 1}}}"
        names[s.m_m[i]] = f"m_{{m_{i + 1}}}"
        names[s.I_m[i]] = f"I_{{m_{i + 1}}}"
        names[s.k_r[i]] = f"k_{{r_{i + 1}}}"
    names[s.g0] = "g_{0}"
    return names


def latex(expr):
    """LaTeX of a sympy expression or matrix in the book's notation.

    Parameters
    ----------
    expr : sympy expression or matrix
        Anything ``sympy.latex()`` accepts; symbols of :mod:`scara.symbolic.symbols` are renamed
        (``thetad1`` becomes ``\\dot{\\theta}_{1}``, ``m_l2`` becomes ``m_{l_2}``, ...).

    Returns
    -------
    str
        LaTeX without surrounding dollars.

    Examples
    --------
    >>> from scara.symbolic.symbols import qd, m_l
    >>> latex(m_l[1] * qd[0])
    'm_{l_2} \\\\dot{\\\\theta}_{1}'
    """
    import sympy as sp

    return sp.latex(expr, symbol_names=_latex_names())


def _cell(expr):
    """An expression as inline math in a Markdown table cell (no bare ``|``)."""
    return "$" + latex(expr).replace("|", r"\vert ") + "$"


def markdown_table(header, rows):
    """A Markdown table.

    Parameters
    ----------
    header : sequence of str
        Column titles.
    rows : iterable of sequences
        One sequence of cells per row (each printed with ``str``).

    Returns
    -------
    str
    """
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _value(v):
    if isinstance(v, tuple):
        return ", ".join(_value(x) for x in v)
    return f"{v:.6g}"


def parameter_table(params=None):
    """Markdown table of the robot's parameters: one row per :class:`scara.ScaraParameters` field.

    Parameters
    ----------
    params : scara.ScaraParameters, optional
        The parameters to list; default ``ScaraParameters()`` (the book's robot).

    Returns
    -------
    str
        Markdown table with columns field, symbol, value, unit, meaning. 4-tuples are listed on
        one row, joint 1 first. Fields missing from :data:`PARAMETER_INFO` still get a row with
        their name and value.

    Examples
    --------
    >>> print(parameter_table().splitlines()[2][:44])
    | `a1` | $a_1$ | 0.5 | m | length of link 1
    """
    if params is None:
        from ..params import ScaraParameters

        params = ScaraParameters()
    rows = []
    for f in fields(params):
        if not f.init:
            continue
        symbol, unit, meaning = PARAMETER_INFO.get(f.name, (f.name, "", ""))
        rows.append((f"`{f.name}`", symbol, _value(getattr(params, f.name)), unit, meaning))
    return markdown_table(("field", "symbol", "value", "unit", "meaning"), rows)


def _entry_label(row):
    name = re.match(r"[A-Za-z]+", row["entry"]).group(0)
    sep = "," if "," in row["entry"] else ""
    return f"${name}_{{{row['i']}{sep}{row['j']}}}$"


def errata_table(rows):
    """Markdown table of the entries where the report's Appendix A differs from the derived model.

    Parameters
    ----------
    rows : list of dict
        As returned by :func:`scara.symbolic.report.compare` (keys ``entry``, ``i``, ``j``,
        ``printed``, ``derived``, ``difference``); several lists may be concatenated.

    Returns
    -------
    str
        Markdown table with columns entry, printed (report), derived (this book), difference
        printed − derived; the expressions as inline LaTeX. An empty ``rows`` gives a one-line
        note instead of a table.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> row = {"entry": "b11", "i": 1, "j": 1, "printed": 2 * x,
    ...        "derived": x, "difference": x}
    >>> print(errata_table([row]).splitlines()[2])
    | $b_{11}$ | $2 x$ | $x$ | $x$ |
    """
    if not rows:
        return "No entry differs."
    body = [(_entry_label(r), _cell(r["printed"]), _cell(r["derived"]), _cell(r["difference"])) for r in rows]
    return markdown_table(("entry", "printed (report)", "derived (this book)", "difference printed − derived"), body)


def _pi_latex(j):
    from ..symbolic.regressor import PI, PI_DEFINITION

    return f"${latex(PI[j])} = {latex(PI_DEFINITION[j])}$"


def base_parameter_table(base):
    """Markdown table of the base (identifiable) parameters.

    Parameters
    ----------
    base : dict
        The result of :func:`scara.symbolic.regressor.base_parameters`.

    Returns
    -------
    str
        Markdown table with one row per base parameter: its name ``beta_k``, its definition in
        terms of the report's ``pi`` (Eq. 23) and in terms of the physical parameters.
    """
    rows = [
        (f"$\\beta_{{{k + 1}}}$", _cell(b), _cell(bp))
        for k, (b, bp) in enumerate(zip(base["beta"], base["beta_physical"]))
    ]
    return markdown_table(("base parameter", "in terms of $\\pi$", "in physical parameters"), rows)


def identifiability_table(base, reasons=None):
    """Markdown table classifying every entry of the report's ``pi`` by identifiability.

    Parameters
    ----------
    base : dict
        The result of :func:`scara.symbolic.regressor.base_parameters`.
    reasons : dict, optional
        ``{name: str}`` physical reason by entry name (``scara.symbolic.regressor.PI_NAMES``);
        default :data:`PI_REASONS`.

    Returns
    -------
    str
        Markdown table with columns parameter, identifiable (individually, only in combination,
        not at all, from :func:`scara.symbolic.identifiability.identifiability_classes`), base
        parameter(s) holding it, reason; rows in the order of ``pi``.
    """
    from ..symbolic.identifiability import identifiability_classes
    from ..symbolic.regressor import PI_NAMES

    if reasons is None:
        reasons = PI_REASONS
    rows = []
    for j, (kind, ks) in identifiability_classes(base).items():
        holders = ", ".join(f"$\\beta_{{{k + 1}}}$" for k in ks) or "—"
        rows.append((_pi_latex(j), _CLASS_LABELS[kind], holders, reasons.get(PI_NAMES[j], "")))
    return markdown_table(("parameter", "identifiable", "in", "why"), rows)
