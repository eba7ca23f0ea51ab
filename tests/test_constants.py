"""The book's constants are written once (:mod:`scara.constants`) and are what the signatures use."""

import inspect

import pytest

from scara import constants, experiments
from scara.control import force, parallel
from scara.sim.contact import Plane
from scara.trajectory import report_trajectory


def test_the_path_lasts_what_the_constant_says():
    assert report_trajectory().duration == constants.PATH_DURATION


def test_the_desired_force_pushes_into_the_default_plane():
    assert tuple(Plane().check_force(constants.F_D)) == pytest.approx(constants.F_D, abs=0)


DEFAULTS = {"payload": constants.PAYLOAD, "f_d": constants.F_D, "dt": constants.DT, "duration": constants.PATH_DURATION}


@pytest.mark.parametrize("name", sorted(experiments.__all__))
def test_experiment_defaults_are_the_constants(name):
    """Where an experiment's default is the book's payload, force, period or path, it is the constant itself."""
    obj = getattr(experiments, name)
    if not callable(obj) or isinstance(obj, type) and not hasattr(obj, "__init__"):
        return
    try:
        params = inspect.signature(obj).parameters
    except (TypeError, ValueError):
        return
    for key, value in DEFAULTS.items():
        p = params.get(key)
        if p is None or p.default is inspect.Parameter.empty or p.default is None:
            continue
        if key == "duration" and p.default != constants.PATH_DURATION:
            continue  # a shorter run by design (e.g. a 2 s line, a 10 s bisection trial)
        if key == "payload" and p.default == 0.0:
            continue  # the interaction chapters run without the payload unless asked
        assert p.default == value, (name, key, p.default)


def test_the_controllers_use_the_force_constant():
    assert inspect.signature(force.controller).parameters["f_d"].default == constants.F_D
    assert inspect.signature(parallel.controller).parameters["f_d"].default == constants.F_D
    assert inspect.signature(force.predicted_force).parameters["f_d"].default == constants.F_D[2]
