"""Appendix A of the report, typed in exactly as printed (Eqs. 17, 19, 21, 22, 24).

Only for the errata comparison in the model notebook and its tests: the package never computes
with these expressions. Typographical forms are kept, including the ones that cannot be right
(e.g. a velocity where an acceleration must stand); :func:`compare` lists every entry where the
printed form differs from the derived one.
"""

import sympy as sp

from .symbols import I_l, I_m, a1, a2, g0, k_r, l1, l2, m_l, m_m, q, qd, qdd

_NAMES = {
    "a1": a1, "a2": a2, "l1": l1, "l2": l2, "g": g0,
    **{f"Il{i + 1}": I_l[i] for i in range(4)}, **{f"Im{i + 1}": I_m[i] for i in range(4)},
    **{f"ml{i + 1}": m_l[i] for i in range(4)}, **{f"mm{i + 1}": m_m[i] for i in range(4)},
    **{f"kr{i + 1}": k_r[i] for i in range(4)},
    "th1": q[0], "th2": q[1], "d3": q[2], "th4": q[3],
    "thd1": qd[0], "thd2": qd[1], "dd3": qd[2], "thd4": qd[3],
    "thdd1": qdd[0], "thdd2": qdd[1], "ddd3": qdd[2], "thdd4": qdd[3],
}


def _parse(text):
    return sp.sympify(text, locals=_NAMES)


JACOBIAN_EQ17 = sp.Matrix(
    [
        [_parse("-a1*sin(th1) - a2*sin(th1 + th2)"), _parse("-a2*sin(th1 + th2)"), 0, 0],
        [_parse("a1*cos(th1) + a2*cos(th1 + th2)"), _parse("a2*cos(th1 + th2)"), 0, 0],
        [0, 0, 1, 0],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [1, 1, 0, 1],
    ]
)
"""Eq. 17, the geometric Jacobian."""

_B_EQ19 = {
    (0, 0): "Il1 + Il2 + Il3 + Il4 + Im2 + Im3 + Im4 + Im1*kr1**2 + ml1*l1**2"
    " + ml2*a1**2 + ml2*l2**2 + ml3*a1**2 + ml3*a2**2 + ml4*a1**2 + ml4*a2**2"
    " + mm2*a1**2 + mm3*a1**2 + mm4*a1**2 + 2*(ml2*l2 + (ml3 + ml4)*a2)*a1*cos(th2)",
    (0, 1): "Il2 + Il3 + Il4 + Im3 + Im4 + Im2*kr2 + ml2*l2**2 + ml3*a2**2 + ml4*a2**2"
    " + mm3*a1**2 + mm4*a1**2 + (ml2*l2 + (ml3 + ml4 + mm3 + mm4)*a2)*a1*cos(th2)",
    (0, 2): "Im3*kr3",
    (0, 3): "Il4 + Im4*kr4",
    (1, 0): "Il2 + Il3 + Il4 + Im3 + Im4 + Im2*kr2 + ml2*l2**2 + ml3*a2**2 + ml4*a2**2"
    " + mm3*a1**2 + mm4*a1**2 + (ml2*l2 + (ml3 + ml4 + mm3 + mm4)*a2)*a1*cos(th2)",
    (1, 1): "Il2 + Il3 + Il4 + Im3 + Im4 + Im2*kr2**2 + ml2*l2**2 + ml3*a2**2 + ml4*a2**2"
    " + mm3*a1**2 + mm3*a2**2 + mm4*a1**2 + mm4*a2**2 + 2*(mm3 + mm4)*a1*a2*cos(th2)",
    (1, 2): "Im3*kr3",
    (1, 3): "Il4 + Im4*kr4",
    (2, 0): "Im3*kr3",
    (2, 1): "Im3*kr3",
    (2, 2): "Im3*kr3**2 + ml3 + ml4 + mm3 + mm4",
    (3, 0): "Il4 + Im4*kr4",
    (3, 1): "Il4 + Im4*kr4",
    (3, 3): "Il4 + Im4*kr4**2",
}
INERTIA_EQ19 = sp.Matrix(4, 4, lambda i, j: _parse(_B_EQ19.get((i, j), "0")))
"""Eq. 19, the inertia matrix as printed (entries not printed are zero)."""

_C_EQ21 = {
    (0, 0): "-(ml2*l2 + (ml3 + ml4)*a2)*a1*sin(th2)*thd2",
    (0, 1): "-(ml2*l2 + (ml3 + ml4)*a2)*a1*sin(th2)*thd1"
    " - (ml2*l2 + (ml3 + ml4 + mm3 + mm4)*a2)*a1*sin(th2)*thd2",
    (1, 0): "(ml2*l2 + (ml3 + ml4)*a2)*a1*sin(th2)*thd1",
    (1, 1): "-(mm3 + mm4)*a1*a2*sin(th2)*thd2",
}
CORIOLIS_EQ21 = sp.Matrix(4, 4, lambda i, j: _parse(_C_EQ21.get((i, j), "0")))
"""Eq. 21, the Coriolis/centrifugal matrix as printed."""

GRAVITY_EQ22 = sp.Matrix([0, 0, _parse("(ml3 + mm3 + ml4 + mm4)*g"), 0])
"""Eq. 22, the gravity vector as printed."""

_Y_EQ24 = {
    (1, 2): "a1**2*thdd1",
    (1, 3): "(a1**2 + a2**2)*thdd1 + a2**2*thdd2 + a1*a2*(2*thd1 + thd2)*cos(th2)"
    " - a1*a2*thd2*(2*thd1 + thd2)*sin(th2)",
    (1, 4): "(a1**2 + a2**2)*thdd1 + a2**2*thdd2 + a1*a2*(2*thd1 + thd2)*cos(th2)"
    " - a1*a2*thd2*(2*thd2 + thd2)*sin(th2)",
    (1, 6): "a1*(2*thd1 + thd2)*cos(th2) - a1*thd2*(2*thd1 + thd2)*sin(th2)",
    (1, 9): "thdd1",
    (1, 10): "thdd1 + thdd2",
    (1, 11): "thdd1 + thdd2",
    (1, 12): "thdd1 + thdd2 + thdd4",
    (1, 14): "a1**2*thdd1",
    (1, 15): "a1**2*(thdd1 + thdd2) + a1*a2*thdd2*cos(th2) - a1*a2*thd2**2*sin(th2)",
    (1, 16): "a1**2*(thdd1 + thdd2) + a1*a2*thdd2*cos(th2) - a1*a2*thd2**2*sin(th2)",
    (1, 17): "kr1**2*thdd1",
    (1, 18): "thdd1 + kr2**2*thdd2",
    (1, 19): "thdd1 + thdd2 + kr3**2*ddd3",
    (1, 20): "thdd1 + thdd2 + kr4**2*thdd4",
    (2, 3): "a2**2*(thdd1 + thdd2) + a1*a2*thd1*cos(th2) + a1*a2*thd1**2*sin(th2)",
    (2, 4): "a2**2*(thdd1 + thdd2) + a1*a2*thd1*cos(th2) + a1*a2*thd1**2*sin(th2)",
    (2, 6): "a1*thd1*cos(th2) + a1*thd1**2*sin(th2)",
    (2, 10): "thdd1 + thdd2",
    (2, 11): "thdd1 + thdd2",
    (2, 12): "thdd1 + thdd2 + thdd4",
    (2, 15): "a1**2*(thdd1 + thdd2) + a2**2*thdd2 + a1*a2*(thd1 + 2*thd2)*cos(th2) - a1*a2*thd2**2*sin(th2)",
    (2, 16): "a1**2*(thdd1 + thdd2) + a2**2*thdd2 + a1*a2*(thd1 + 2*thd2)*cos(th2) - a1*a2*thd2**2*sin(th2)",
    (2, 18): "kr2*thdd1 + kr2**2*thdd2",
    (2, 19): "thdd1 + thdd2 + kr3*ddd3",
    (2, 20): "thdd1 + thdd2 + kr4*thdd4",
    (3, 3): "g + ddd3",
    (3, 4): "g + ddd3",
    (3, 15): "g + ddd3",
    (3, 16): "g + ddd3",
    (3, 19): "kr3**2*ddd3 + kr3*(thdd1 + thdd2)",
    (4, 12): "thdd1 + thdd2 + thdd4",
    (4, 20): "kr4*(thdd1 + thdd2) + kr4**2*thdd4",
}
REGRESSOR_EQ24 = sp.Matrix(4, 20, lambda i, j: _parse(_Y_EQ24.get((i + 1, j + 1), "0")))
"""Eq. 24, the regressor ``Y(q, qd, qdd)`` as printed (1-based ``y_{i,j}`` in the report)."""


def compare(printed, derived, name):
    """Entries where a printed matrix differs from the derived one.

    Parameters
    ----------
    printed, derived : sympy matrices of the same shape
    name : str
        Symbol used in the entry labels, e.g. ``"b"`` gives ``b11``.

    Returns
    -------
    list of dict
        One per differing entry (1-based ``i``, ``j``), with ``entry``, ``printed``, ``derived`` and
        ``difference = printed - derived`` (simplified).

    Raises
    ------
    ValueError
        If a printed matrix and the derived one differ in shape.
    """
    if printed.shape != derived.shape:
        raise ValueError(f"shape mismatch for {name}: printed {printed.shape}, derived {derived.shape}")
    rows = []
    for i in range(printed.shape[0]):
        for j in range(printed.shape[1]):
            diff = sp.simplify(sp.expand(printed[i, j] - derived[i, j]))
            if diff != 0:
                label = f"{name}{i + 1}{j + 1}" if max(printed.shape) < 10 else f"{name}{i + 1},{j + 1}"
                rows.append(
                    {"entry": label, "i": i + 1, "j": j + 1, "printed": printed[i, j], "derived": derived[i, j],
                     "difference": sp.factor_terms(diff)}
                )
    return rows
