"""Bad input to the dynamic experiments and the controllers' gains: refused, naming the argument.

The kinematic entries are covered by ``tests/test_bad_input.py``; here the engine's users: every
experiment of chapters 05-08 refuses a non-number, a non-finite or a non-positive time step and
duration before anything runs, the controllers' ``Gains`` check their fields when built (not when a
run starts), and the sweeps refuse keywords they cannot use instead of ignoring them.
"""

import math

import numpy as np
import pytest

from scara import ScaraValueError
from scara import experiments as ex
from scara.control import computed_torque, impedance, pd_gravity
from scara.experiments import joint_control as jc

SHORT = {"duration": 0.05}

EXPERIMENTS = {
    "robust_control": ex.robust_control,
    "adaptive_control": ex.adaptive_control,
    "joint_space_comparison": ex.joint_space_comparison,
    "impedance_control": ex.impedance_control,
    "force_control": ex.force_control,
    "parallel_force_position": ex.parallel_force_position,
    "potential_field": ex.potential_field,
}
BAD_TIMES = ["1e-3", None, [1e-3], math.nan, math.inf, 0.0, -1e-3, True]


@pytest.mark.parametrize("name", sorted(EXPERIMENTS))
@pytest.mark.parametrize("value", BAD_TIMES, ids=repr)
def test_bad_dt_is_refused_by_name(name, value):
    with pytest.raises(ScaraValueError, match=r"\bdt\b"):
        EXPERIMENTS[name](dt=value, **SHORT)


@pytest.mark.parametrize("name", sorted(EXPERIMENTS))
@pytest.mark.parametrize("value", BAD_TIMES, ids=repr)
def test_bad_duration_is_refused_by_name(name, value):
    with pytest.raises(ScaraValueError, match=r"\bduration\b"):
        EXPERIMENTS[name](duration=value)


@pytest.mark.parametrize("module", [computed_torque, pd_gravity], ids=lambda m: m.__name__.rsplit(".", 1)[-1])
@pytest.mark.parametrize("field", ["K_P", "K_D"])
@pytest.mark.parametrize("value", [-1.0, 0.0, math.nan, math.inf, "400", (1.0, 2.0, 3.0), (1.0, 1.0, 1.0, -1.0)],
                         ids=repr)
def test_joint_gains_check_their_fields_when_built(module, field, value):
    with pytest.raises(ScaraValueError, match=rf"\b{field}\b"):
        module.Gains(**{field: value})


@pytest.mark.parametrize("module", [computed_torque, pd_gravity, impedance],
                         ids=lambda m: m.__name__.rsplit(".", 1)[-1])
def test_controllers_refuse_a_foreign_gains_or_model(module):
    with pytest.raises(ScaraValueError, match=rf"gains must be an? {module.__name__.rsplit('.', 1)[-1]}\.Gains"):
        module.controller(object())
    with pytest.raises(ScaraValueError, match="model must be a ScaraParameters"):
        module.controller(None, model={"m1": 1.0})


def test_gains_arrays_are_the_fields():
    g = computed_torque.Gains(K_P=(1.0, 2.0, 3.0, 4.0), K_D=5.0)
    assert g.as_array().tolist() == [1.0, 2.0, 3.0, 4.0, 5.0, 5.0, 5.0, 5.0]


@pytest.mark.parametrize("sweep, own", [(ex.robust_epsilon_sweep, "epsilon"), (ex.robust_rho_sweep, "rho")])
@pytest.mark.parametrize("keyword", ["fricton", "payload_kg", "K_pi"])
def test_robust_sweeps_refuse_unknown_keywords(sweep, own, keyword):
    with pytest.raises(ScaraValueError, match=keyword):
        sweep(**{keyword: 1.0}, duration=2.0)


@pytest.mark.parametrize("sweep, own", [(ex.robust_epsilon_sweep, "epsilon"), (ex.robust_rho_sweep, "rho")])
def test_robust_sweeps_refuse_their_own_variable_as_a_gain(sweep, own):
    with pytest.raises(ScaraValueError, match=own):
        sweep(**{own: 1e-3}, duration=2.0)


def test_robust_sweep_passes_friction_and_model_on():
    """A sweep row is the summary of the run robust_control makes with the same friction and model."""
    kw = {"rho": 5.0, "duration": 2.0}
    [row] = ex.robust_epsilon_sweep(epsilons=(3e-3,), friction=True, **kw)
    direct = jc._summary(ex.robust_control(epsilon=3e-3, friction=True, **kw))
    without = jc._summary(ex.robust_control(epsilon=3e-3, friction=False, **kw))
    assert row["position_rms"] == direct["position_rms"]
    assert row["position_rms"] != without["position_rms"]
    assert np.sum(direct["torque_rms"]) > np.sum(without["torque_rms"])  # the motors also push the friction


def test_bisection_refuses_unknown_keywords():
    with pytest.raises(TypeError, match="Lamda"):
        ex.adaptation_gain_bisection(Lamda=5.0)


@pytest.mark.parametrize("value", [1, 1.0, "yes", None])
def test_friction_must_be_a_bool(value):
    with pytest.raises(ScaraValueError, match="friction"):
        ex.robust_control(friction=value, **SHORT)


# --- the issue's examples: each one got through before, each now gets our error naming the argument ----------
def _examples():
    from scara import ScaraParameters
    from scara.control import force
    from scara.experiments.interaction import hold_reference
    from scara.planning.timing import Trapezoid
    from scara.sim import Plant, simulate

    hold = (0.5, 0.2, 0.5, 0.0)
    return [
        ("Plant(payload=True)", "payload", lambda: Plant(payload=True)),
        ("Plant(payload='4')", "payload", lambda: Plant(payload="4")),
        ("force_control(check='no')", "check", lambda: ex.force_control(check="no", **SHORT)),
        ("simulate(dt=0.7, duration=1.0)", "duration",
         lambda: simulate(pd_gravity.controller(), dt=0.7, duration=1.0)),
        ("clik(dt=0.6, duration=1.0)", "duration", lambda: ex.clik(dt=0.6, duration=1.0)),
        ("hold_reference(x, dt=0)", "dt", lambda: hold_reference(hold, dt=0)),
        ("impedance_control(reference='path')", "reference", lambda: ex.impedance_control(reference="path")),
        ("Trapezoid(0.0, 'a', 0.25, 0.25)", "duration", lambda: Trapezoid(0.0, "a", 0.25, 0.25)),
        ("ScaraParameters().with_payload(-1.0)", "payload", lambda: ScaraParameters().with_payload(-1.0)),
        ("redundancy(k_c=1e6)", "k_c", lambda: ex.redundancy(k_c=1e6)),
        ("impedance.Gains(M_d=0)", "M_d", lambda: impedance.Gains(M_d=0)),
        ("force.PositionLoopGains(k_F=-1)", "k_F", lambda: force.PositionLoopGains(k_F=-1)),
    ]


@pytest.mark.parametrize("case", range(12), ids=[c[0] for c in _examples()])
def test_the_issue_examples_get_our_error_naming_the_argument(case):
    _, name, call = _examples()[case]
    with pytest.raises(ScaraValueError) as info:
        call()
    assert str(info.value).startswith(name) or f"{name} " in str(info.value) or f".{name}" in str(info.value)


def test_a_whole_number_of_samples_runs_to_its_end():
    """The duration check refuses only what cannot be run: 0.01 s at 2 ms steps ends at 0.01 s, 1.0 s at 10 ms too."""
    from scara.sim import simulate

    r = simulate(pd_gravity.controller(), dt=2e-3, duration=0.01)
    assert r.t[-1] == pytest.approx(0.01, rel=1e-12) and len(r.t) == 6
    assert len(ex.clik(dt=0.01, duration=1.0).t) == 101


@pytest.mark.parametrize("dt", [1e-3, 4e-3])
def test_the_wrist_gain_bound_holds_just_inside_and_fails_just_outside(dt):
    """theta4 - pref is multiplied by 1 - k_c dt each step: |.| < 1 just below 2 / dt, > 1 just above."""
    bound = ex.wrist_gain_bound(dt)
    assert bound == pytest.approx(2.0 / dt, rel=1e-15)
    inside = ex.redundancy(k_c=0.99 * bound, theta4_pref=0.5, dt=dt, duration=200 * dt)
    err = inside.q[:, 3] - 0.5
    assert err[1:] == pytest.approx(err[:-1] * (1 - 0.99 * bound * dt), rel=1e-9, abs=1e-13)
    assert abs(err[-1]) < abs(err[0]) * 0.99**199
    with pytest.raises(ScaraValueError, match="k_c"):
        ex.redundancy(k_c=1.01 * bound, dt=dt, duration=200 * dt)
    outside = ex.redundancy(k_c=1.01 * bound, theta4_pref=0.5, dt=dt, duration=200 * dt, check=False)
    err = outside.q[:, 3] - 0.5
    assert abs(err[-1]) > abs(err[0]) * 1.01**199 * 0.999  # grows by |1 - k_c dt| = 1.02 a step
