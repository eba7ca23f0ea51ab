"""The plant's friction, torque limits and validation; the engine's checks of its arguments."""

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson, cumulative_trapezoid
from test_sim_engine import Q0, QD0, law, zero_law

from scara import Scara, ScaraParameters, ScaraValueError
from scara.control import computed_torque
from scara.loop_interface import REF_Q, REF_QD, REF_QDD, Controller
from scara.sim import Plant, joint_reference, simulate
from scara.sim.environment import no_environment


def test_friction_dissipates_energy_at_its_power():
    """Free robot without gravity: dE/dt = -sum qd_i (b_i qd_i + f_c,i tanh(qd_i / v_eps)). The energy lost
    equals the integral of that power: within the trapezoid rule's error T dt^2 max|P''| / 12, and within
    1e-8 of the start energy with Simpson's O(dt^4) rule."""
    b = np.array([3.0, 1.5, 20.0, 0.005])
    fc = np.array([2.0, 1.0, 10.0, 0.002])
    v_eps = 0.5
    params = ScaraParameters(g0=0.0)
    plant = Plant(params, viscous=b, coulomb=fc, coulomb_speed=v_eps)
    dt, T = 1e-3, 2.0
    r = simulate(law(zero_law), plant, joint_reference(duration=T), duration=T, q0=Q0, qd0=QD0)
    E = Scara(params).kinetic_energy(r.q, r.qd)
    power = np.sum(r.qd * (b * r.qd + fc * np.tanh(r.qd / v_eps)), axis=1)
    lost = E[0] - E
    assert lost[-1] > 0.9 * E[0]  # most of the energy is gone after 2 s
    trapezoid_bound = T * dt**2 * np.abs(np.diff(power, 2)).max() / dt**2 / 12
    assert np.abs(lost - cumulative_trapezoid(power, x=r.t, initial=0)).max() <= trapezoid_bound
    assert np.abs(lost - cumulative_simpson(power, x=r.t, initial=0)).max() <= 1e-8 * E[0]
    assert np.all(np.diff(E) < 0)  # friction only takes energy out


def test_saturated_torque_never_exceeds_its_limit():
    """Limits at half the peak torque the path needs (inverse dynamics of the reference) on joints 1, 2, 4."""
    ref = joint_reference()[1]
    q, qd, qdd = (ref[:, i : i + 4] for i in (REF_Q, REF_QD, REF_QDD))
    needed = np.abs(Scara().inverse_dynamics(q, qd, qdd)).max(axis=0)
    limit = np.r_[0.5 * needed[:2], np.inf, 0.5 * needed[3]]
    r = simulate(computed_torque.controller(), Plant(torque_limit=limit))
    assert np.all(np.abs(r.tau) <= limit)
    reached = (np.abs(r.tau) == limit).any(axis=0)
    assert reached[[0, 1, 3]].all()
    free = simulate(computed_torque.controller())
    assert np.abs(r.joint_error).max() > 100 * np.abs(free.joint_error).max()


def test_unlimited_joints_pass_the_torque_unchanged():
    limit = (np.inf, np.inf, np.inf, np.inf)
    a = simulate(computed_torque.controller(), Plant(torque_limit=limit), duration=1.0)
    b = simulate(computed_torque.controller(), duration=1.0)
    np.testing.assert_array_equal(a.tau, b.tau)


def test_stiff_coulomb_friction_is_refused_before_running():
    plant = Plant(coulomb=(0.0, 0.0, 0.0, 1.0), coulomb_speed=1e-3)  # (1 / 1e-3) / 0.006 kg m^2 * 1 ms = 167
    with pytest.raises(ScaraValueError, match="coulomb_speed"):
        simulate(computed_torque.controller(), plant, duration=0.1)
    simulate(computed_torque.controller(), plant, duration=0.01, dt=1e-3, substeps=100)  # h = 10 us: 1.67, fine


def test_plant_payload_and_defaults():
    plant = Plant(payload=4.0)
    assert plant.true_params.m_l[3] == pytest.approx(ScaraParameters().m_l[3] + 4.0)
    assert not Plant().has_environment and Plant().environment is no_environment
    np.testing.assert_array_equal(Plant().limits, np.inf)
    np.testing.assert_array_equal(Plant(viscous=2.0).viscous, 2.0)


@pytest.mark.parametrize(
    "kwargs, word",
    [({"params": Scara()}, "params"), ({"payload": -1.0}, "payload"), ({"payload": np.nan}, "payload"),
     ({"payload": "x"}, "payload"), ({"viscous": (1.0, 2.0, 3.0)}, "viscous"), ({"viscous": -1.0}, "viscous"),
     ({"coulomb": np.inf}, "coulomb"), ({"coulomb_speed": 0.0}, "coulomb_speed"),
     ({"torque_limit": 0.0}, "torque_limit"), ({"torque_limit": (1.0, np.nan, 1.0, 1.0)}, "torque_limit"),
     ({"environment": lambda *a: None}, "environment"), ({"environment_params": [np.nan]}, "environment_params"),
     ({"environment_params": [[1.0]]}, "environment_params")],
)
def test_bad_plant_fields_are_named(kwargs, word):
    with pytest.raises(ScaraValueError, match=word):
        Plant(**kwargs)


def _controller(**changes):
    c = computed_torque.controller()
    fields = {k: getattr(c, k) for k in ("name", "law", "gains", "model", "state0", "work_size")}
    fields.update(changes)
    return Controller(**fields)


@pytest.mark.parametrize(
    "kwargs, word",
    [({"controller": object()}, "controller"), ({"plant": ScaraParameters()}, "plant"), ({"dt": 0.0}, "dt"),
     ({"dt": -1e-3}, "dt"), ({"dt": np.nan}, "dt"), ({"duration": 31.0}, "duration"), ({"duration": 0.0}, "duration"),
     ({"substeps": 0}, "substeps"), ({"substeps": 1.5}, "substeps"), ({"substeps": True}, "substeps"),
     ({"q0": np.zeros(3)}, "q0"), ({"qd0": [0.0, np.nan, 0.0, 0.0]}, "qd0"), ({"speed_limit": -1.0}, "speed_limit"),
     ({"speed_limit": (1.0, 2.0)}, "speed_limit"), ({"reference": (np.zeros(3), np.zeros((3, 5)))}, "reference"),
     ({"reference": joint_reference(dt=2e-3, duration=1.0)}, "reference"),
     ({"reference": joint_reference(dt=1e-3, duration=1.0), "duration": 2.0}, "duration"),
     ({"controller": _controller(gains=np.array([np.nan] * 8))}, "gains"),
     ({"controller": _controller(model=np.zeros(26))}, "model"),
     ({"controller": _controller(state0=np.array([np.inf]))}, "state0"),
     ({"controller": _controller(work_size=-1)}, "work_size"),
     ({"controller": _controller(law=lambda *a: None)}, "law")],
)
def test_bad_simulate_arguments_are_named(kwargs, word):
    args = {"controller": computed_torque.controller(), "duration": 0.1}
    args.update(kwargs)
    with pytest.raises(ScaraValueError, match=word):
        simulate(args.pop("controller"), **args)
