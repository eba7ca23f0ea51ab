"""ScaraParameters' positive-definiteness rule against a numeric check of B(q) over a grid of theta2."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from states import parameter_sets

from scara import ScaraParameters, ScaraValueError
from scara import _generated as _g
from scara.params import CONDITION_MAX

# theta2 over a full turn, 0 and +-pi included exactly (B depends on q only through theta2)
THETA2 = np.concatenate([np.linspace(-np.pi, np.pi, 721), [0.0]])
GRID = np.zeros((len(THETA2), 4))
GRID[:, 1] = THETA2


def flat(**fields):
    """The flat parameter array for ``fields``, built without ScaraParameters' checks."""
    base = ScaraParameters().to_dict()
    base.update(fields)
    values = []
    for name in _g.PARAMETER_NAMES:
        if name[-1].isdigit() and name[:-1] in ("m_l", "I_l", "m_m", "I_m", "k_r"):
            values.append(float(base[name[:-1]][int(name[-1]) - 1]))
        else:
            values.append(float(base[name]))
    return np.array(values)


def grid_eigenvalues(P):
    """Eigenvalues of B(q) at every grid point, (n, 4) ascending."""
    return np.linalg.eigvalsh(_g.inertia_v(GRID, P))


def grid_verdict(P):
    """Numerically positive definite over the grid, with the constructor's condition bound."""
    lam = grid_eigenvalues(P)
    return lam[:, 0].min() > lam[:, -1].max() / CONDITION_MAX


def accepted(fields):
    try:
        ScaraParameters(**fields)
    except ScaraValueError as exc:
        assert "positive definite" in str(exc)
        return False
    return True


@settings(max_examples=40, deadline=None)
@given(params=parameter_sets())
def test_valid_sets_pass_and_the_extremes_bound_the_grid(params):
    """Physically valid sets pass; the smallest eigenvalue over the grid is never below the smaller of
    its values at theta2 = 0 and pi (concave in cos theta2), the largest never above (convex)."""
    lam = grid_eigenvalues(params.as_array())
    assert lam[:, 0].min() > 0
    ends = lam[np.isin(THETA2, (0.0, np.pi))]
    scale = lam[:, -1].max()
    assert lam[:, 0].min() >= ends[:, 0].min() - 1e-12 * scale
    assert lam[:, -1].max() <= ends[:, -1].max() + 1e-12 * scale


sparse = st.lists(st.one_of(st.just(0.0), st.floats(0.1, 10.0)), min_size=4, max_size=4).map(tuple)
tiny = st.lists(st.one_of(st.just(0.0), st.floats(1e-4, 1.0)), min_size=4, max_size=4).map(tuple)
rotor = st.lists(st.one_of(st.just(0.0), st.floats(1e-6, 1e-3)), min_size=4, max_size=4).map(tuple)


@settings(max_examples=150, deadline=None)
@given(m_l=sparse, I_l=tiny, m_m=sparse, I_m=rotor, l2=st.sampled_from([0.0, 0.25, 0.5]))
def test_rule_agrees_with_the_grid_on_sparse_sets(m_l, I_l, m_m, I_m, l2):
    """Masses and inertias with many zeros: accepted exactly when B is definite over the whole grid."""
    fields = {"m_l": m_l, "I_l": I_l, "m_m": m_m, "I_m": I_m, "l2": l2}
    assert accepted(fields) == grid_verdict(flat(**fields))


def test_singular_only_at_the_extremes_is_refused():
    """A point mass on link 2 at l2 = a2 (where the quill's mass sits) and nothing else turning about
    joints 1 and 2: B is singular at theta2 = 0 and pi only, so a grid without them would miss it."""
    fields = {"m_l": (0.0, 2.0, 1.0, 0.0), "I_l": (0.0, 0.0, 0.0, 0.01), "m_m": (0.0,) * 4, "I_m": (0.0,) * 4,
              "l2": 0.5}
    lam = grid_eigenvalues(flat(**fields))
    ratio = lam[:, 0] / lam[:, -1]
    at_ends = np.isin(THETA2, (0.0, np.pi, -np.pi))
    assert ratio[at_ends].max() < 1e-14  # singular there
    assert ratio[~at_ends].min() > 1e-6  # definite everywhere else on the grid
    with pytest.raises(ScaraValueError, match="not positive definite"):
        ScaraParameters(**fields)
    assert ScaraParameters(**dict(fields, I_l=(0.0, 0.01, 0.0, 0.01)))  # inertia about joint 2 cures it


def test_massless_robot_is_refused_naming_the_fields():
    zero = (0.0,) * 4
    with pytest.raises(ScaraValueError, match=r"B\(q\) singular or not positive definite.*m_l=\(0.0"):
        ScaraParameters(m_l=zero, I_l=zero, m_m=zero, I_m=zero)
