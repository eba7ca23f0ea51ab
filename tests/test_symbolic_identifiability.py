"""Which entries of the report's ``pi`` the joint torques identify (:mod:`scara.symbolic.identifiability`)."""

import pytest

from scara.symbolic.identifiability import identifiability_classes
from scara.symbolic.regressor import PI_NAMES, base_parameters


@pytest.fixture(scope="module")
def base():
    return base_parameters()


def test_identifiability_classes(base):
    classes = identifiability_classes(base)
    kinds = {PI_NAMES[j]: kind for j, (kind, _) in classes.items()}
    assert {n for n, k in kinds.items() if k == "none"} == {"m_l1", "m_l1*l1", "m_l3*l3", "m_l4*l4", "m_m1"}
    assert {n for n, k in kinds.items() if k == "individual"} == {"m_l2*l2", "I_l4", "I_m2", "I_m3", "I_m4"}
    assert kinds["m_l3"] == kinds["I_m1"] == kinds["I_l3"] == "combination"
    # the four stage masses share one base parameter
    holders = {classes[j][1] for j in range(20) if PI_NAMES[j] in ("m_l3", "m_l4", "m_m3", "m_m4")}
    assert len(holders) == 1


def test_every_base_parameter_holds_an_identifiable_entry(base):
    """Each of the base parameters is listed as a holder of some entry, and no zero column is held."""
    classes = identifiability_classes(base)
    held = {k for kind, ks in classes.values() if kind != "none" for k in ks}
    assert held == set(range(len(base["beta"])))
    assert all(not ks for kind, ks in classes.values() if kind == "none")
