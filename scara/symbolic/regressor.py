"""The Slotine--Li regressor and the identifiable (base) parameters.

:math:`Y(q, \\dot q, \\dot q_r, \\ddot q_r)\\,\\pi = B(q)\\,\\ddot q_r + C(q, \\dot q)\\,\\dot q_r + g(q)`,
with the report's parameter vector :math:`\\pi` (Eq. 23). The gear ratios ``k_ri``, the link lengths
``a_i`` and ``g0`` are known constants that stay inside ``Y``.

The base parameters are found exactly: every entry of ``Y`` is a polynomial in a finite set of
functions of the state (``sin theta2``, ``cos theta2``, velocities, accelerations, ``g0``), so ``Y pi``
equals ``sum_j W_j pi_j`` with a constant coefficient matrix ``W`` (rows: joint x monomial). The
reduced row echelon form of ``W`` names the independent columns; every other column is a fixed
combination of them, and folding those combinations into the independent parameters gives the
base parameter vector.
"""

from functools import cache

import sympy as sp

from .dynamics import model
from .symbols import N_JOINTS, I_l, I_m, a1, a2, g0, k_r, l1, l2, l3, l4, m_l, m_m, q, qd, qd_r, qdd_r

PI = sp.Matrix(sp.symbols("pi1:21", real=True))
"""Symbols of the report's parameter vector, Eq. 23."""

PI_DEFINITION = (
    *m_l,
    m_l[0] * l1,
    m_l[1] * l2,
    m_l[2] * l3,
    m_l[3] * l4,
    I_l[0] + m_l[0] * l1**2,
    I_l[1] + m_l[1] * l2**2,
    I_l[2],
    I_l[3],
    *m_m,
    *I_m,
)
"""Eq. 23: ``pi`` in terms of the physical parameters."""

PI_NAMES = (
    "m_l1", "m_l2", "m_l3", "m_l4",
    "m_l1*l1", "m_l2*l2", "m_l3*l3", "m_l4*l4",
    "I_l1+m_l1*l1^2", "I_l2+m_l2*l2^2", "I_l3", "I_l4",
    "m_m1", "m_m2", "m_m3", "m_m4",
    "I_m1", "I_m2", "I_m3", "I_m4",
)

# Preferred representatives of each group of dependent columns, by index into pi: the link
# inertias about the joint axes first, then the first moment of link 2, the stage mass, the wrist
# and the rotor inertias. Any order gives a valid base; this one gives physically readable groups.
_PIVOT_PREFERENCE = (8, 9, 5, 2, 11, 17, 18, 19)


def _in_terms_of_pi(expr):
    """Rewrite an expression of the physical parameters as one of ``pi`` (it must be linear)."""
    subs = {m_l[i]: PI[i] for i in range(4)}
    subs.update({l1: PI[4] / PI[0], l2: PI[5] / PI[1], l3: PI[6] / PI[2], l4: PI[7] / PI[3]})
    subs.update({I_l[0]: PI[8] - PI[4] ** 2 / PI[0], I_l[1]: PI[9] - PI[5] ** 2 / PI[1]})
    subs.update({I_l[2]: PI[10], I_l[3]: PI[11]})
    subs.update({m_m[i]: PI[12 + i] for i in range(4)})
    subs.update({I_m[i]: PI[16 + i] for i in range(4)})
    return sp.expand(sp.cancel(expr.xreplace(subs)))


@cache
def regressor():
    """``Y(q, qd, qd_r, qdd_r)``, ``(4, 20)``, for the report's ``pi`` (Eq. 23).

    Raises ``AssertionError`` if the model is not linear in ``pi`` (it must be).
    """
    m = model()
    tau = m["B"] * qdd_r + m["C"] * qd_r + m["g"]
    tau_pi = tau.applyfunc(_in_terms_of_pi)
    Y = tau_pi.jacobian(PI)
    assert all(not (entry.free_symbols & set(PI)) for entry in Y), "model is not linear in pi"
    assert sp.expand(Y * PI - tau_pi) == sp.zeros(N_JOINTS, 1)
    return Y.applyfunc(sp.factor_terms)


def _state_monomials(expr):
    """Map each monomial of the state in ``expr`` to its (state-free) coefficient."""
    state = [sp.sin(q[1]), sp.cos(q[1]), *qd, *qd_r, *qdd_r, g0]
    gens = [sp.Dummy() for _ in state]
    poly = sp.Poly(sp.expand(expr).xreplace(dict(zip(state, gens))), *gens)
    assert not (poly.free_symbols_in_domain & set(q)), f"unexpected state dependence in {expr}"
    return dict(poly.terms())


@cache
def coefficient_matrix():
    """``W`` with ``Y pi = sum_j W[:, j] pi_j`` over (joint, state monomial) rows, sympy matrix."""
    Y = regressor()
    keys, rows = [], {}
    for i in range(N_JOINTS):
        for j in range(Y.shape[1]):
            for mono, coeff in _state_monomials(Y[i, j]).items():
                key = (i, mono)
                if key not in rows:
                    keys.append(key)
                    rows[key] = [0] * Y.shape[1]
                rows[key][j] = coeff
    return sp.Matrix([rows[k] for k in keys])


@cache
def base_parameters():
    """The identifiable parameters.

    Returns
    -------
    dict with
        ``columns``: indices (into ``pi``) of the independent columns of ``Y``, in base order;
        ``beta``: sympy matrix ``(nb, 1)`` of base parameters in terms of ``pi``;
        ``beta_physical``: the same in terms of the physical parameters;
        ``Y_base``: ``(4, nb)`` regressor with ``Y_base beta = Y pi``;
        ``unidentifiable``: indices of parameters with a zero column (no effect on the dynamics).
    """
    W = coefficient_matrix()
    n = W.shape[1]
    order = list(_PIVOT_PREFERENCE) + [j for j in range(n) if j not in _PIVOT_PREFERENCE]
    R, pivots = W[:, order].rref(simplify=True)
    columns = [order[p] for p in pivots]
    beta = []
    for row, p in enumerate(pivots):
        term = PI[order[p]]
        for col in range(n):
            if col not in pivots and R[row, col] != 0:
                term += sp.simplify(R[row, col]) * PI[order[col]]
        beta.append(term)
    beta = sp.Matrix(beta)
    to_physical = dict(zip(PI, PI_DEFINITION))
    Y = regressor()
    return {
        "columns": tuple(columns),
        "beta": beta,
        "beta_physical": beta.xreplace(to_physical).applyfunc(sp.expand),
        "Y_base": Y[:, columns],
        "unidentifiable": tuple(j for j in range(n) if all(W[i, j] == 0 for i in range(W.shape[0]))),
    }


def kinematic_constants():
    """Symbols that the regressor keeps inside ``Y``: ``a1, a2, g0, k_r1..k_r4``.

    Returns
    -------
    tuple of sympy.Symbol
        ``a1, a2, g0, k_r1..k_r4``.
    """
    return (a1, a2, g0, *k_r)
