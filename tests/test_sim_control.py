"""Computed torque and PD with gravity compensation on the plant: the behaviour their theory predicts."""

import math

import numpy as np
import pytest

from scara import Scara, ScaraParameters, ScaraValueError
from scara.control import computed_torque, pd_gravity
from scara.loop_interface import REF_Q, REF_QD, REF_QDD, REF_SIZE, REF_X
from scara.sim import Plant, joint_reference, simulate

PAYLOAD = 4.0


@pytest.fixture(scope="module")
def switches(traj):
    return np.array(sorted({s for law in traj.laws for s in (law.start, *law.phase_times(), law.end)}))


def zoh_bound(ref, dt, switches, gains):
    """Joint error bound of computed torque with an exact model, from the zero-order hold.

    Holding the commanded acceleration over a sample delays it by dt / 2 on average, so the error obeys
    ``ed' + K_D ed + K_P e = u`` with ``|u| <= (dt / 2) |dqdd_d/dt|`` where the reference is smooth;
    where qdd_d jumps by D (a timing-law phase switch), the hold misses the jump for at most one
    sample: an impulse of at most ``D dt``. With the double pole at ``-w`` (``K_P = w^2``) the impulse
    response ``t exp(-w t)`` has integral ``1 / K_P`` and peak ``1 / (e w)``, so
    ``|e| <= dt (max|jerk| / (2 K_P) + D / (e w))`` per joint.
    """
    t = np.arange(len(ref)) * dt
    qdd = ref[:, REF_QDD : REF_QDD + 4]
    d = np.diff(qdd, axis=0)
    tm = 0.5 * (t[1:] + t[:-1])
    near = np.zeros(len(tm), bool)
    for s in switches:
        near |= np.abs(tm - s) < 1.5 * dt
    jerk = np.abs(d[~near]).max(axis=0) / dt
    jump = np.abs(d[near]).max(axis=0)
    kp = gains.as_array()[:4]
    return dt * (jerk / (2 * kp) + jump / (math.e * np.sqrt(kp)))


def test_closed_loop_poles_are_a_double_pole_at_minus_twenty():
    poles = computed_torque.closed_loop_poles()
    np.testing.assert_allclose(poles, -20.0, atol=1e-6)


def test_computed_torque_with_the_true_model_tracks_to_the_hold_accuracy(switches):
    """Exact model, no payload: the joint error stays within the zero-order-hold bound (plus 25 % for the
    neglected terms of order K_D dt = 0.04), and halves with the sample period (first order in dt)."""
    peaks = []
    for dt in (1e-3, 5e-4):
        t, ref = joint_reference(dt=dt)
        r = simulate(computed_torque.controller(), reference=(t, ref), dt=dt)
        peak = np.abs(r.joint_error).max(axis=0)
        bound = zoh_bound(ref, dt, switches, computed_torque.Gains())
        assert np.all(peak <= 1.25 * bound), (dt, peak, bound)
        peaks.append(peak)
    ratio = peaks[0] / peaks[1]
    assert np.all((ratio > 1.8) & (ratio < 2.2)), ratio
    assert np.abs(r.e[:, :3]).max() < 5e-5  # task space: |J_A| < 2 m/rad times the joint error


def test_computed_torque_with_an_unknown_payload_sags_by_the_gravity_it_ignores():
    """With 4 kg the controller does not know of, joint 3 obeys (B33 + m_p) ed' + B33 (K_D ed + K_P e) =
    m_p (qdd_d3 + g0): where the quill rests, its height error settles at m_p g0 / (B33 K_P)."""
    r = simulate(computed_torque.controller(), Plant(payload=PAYLOAD))
    model = ScaraParameters()
    B33 = Scara(model).inertia(np.zeros(4))[2, 2]
    kp = computed_torque.Gains().as_array()[2]
    predicted = PAYLOAD * model.g0 / (B33 * kp)
    t, ref = joint_reference()
    moving = (np.abs(ref[:, REF_QD + 2]) > 0) | (np.abs(ref[:, REF_QDD + 2]) > 0)
    last_move = np.maximum.accumulate(np.where(moving, t, -np.inf))
    rest = (t - last_move > 1.0) & (t > 1.0)  # (roots of the perturbed loop decay at 13.6 1/s: exp(-13.6) after 1 s)
    assert rest.sum() > 5000
    z_err = r.e[rest, 2]
    np.testing.assert_allclose(z_err, predicted, rtol=0.01)
    assert predicted == pytest.approx(0.0116, abs=1e-4)
    ok = simulate(computed_torque.controller())
    assert np.abs(r.e[:, 2]).max() > 1000 * np.abs(ok.e[:, 2]).max()


def _rest_reference(q, dt, duration):
    n = round(duration / dt) + 1
    ref = np.zeros((n, REF_SIZE))
    ref[:, REF_Q : REF_Q + 4] = q
    ref[:, REF_X : REF_X + 4] = Scara().pose(q)
    return np.arange(n) * dt, ref


def test_pd_gravity_regulates_to_the_set_point():
    """PD + gravity, exact model: from 50 mrad / 20 mm off, the error decays (slowest pole about
    -10.9 rad/s: after 3 s, exp(-32) of the start); with an unknown payload joint 3 settles m_p g0 / K_P3 low."""
    q_set = joint_reference(duration=1.0)[1][0, :4]
    ref = _rest_reference(q_set, 1e-3, 3.0)
    q0 = q_set + np.array([0.05, -0.05, 0.02, 0.05])
    r = simulate(pd_gravity.controller(), reference=ref, duration=3.0, q0=q0, qd0=np.zeros(4))
    assert np.abs(r.joint_error[-1]).max() < 1e-9
    assert np.abs(r.joint_error[0]).max() == pytest.approx(0.05)
    loaded = simulate(pd_gravity.controller(), Plant(payload=PAYLOAD), reference=ref, duration=3.0, q0=q0,
                      qd0=np.zeros(4))
    kp3 = pd_gravity.Gains().as_array()[2]
    assert loaded.joint_error[-1, 2] == pytest.approx(PAYLOAD * 9.81 / kp3, rel=1e-6)


def test_pd_gravity_lags_where_computed_torque_tracks():
    """Without inertia compensation the error along the path is driven by B qdd_d + C qd_d: far larger."""
    pd = simulate(pd_gravity.controller())
    ct = simulate(computed_torque.controller())
    assert np.abs(pd.joint_error).max() > 100 * np.abs(ct.joint_error).max()
    assert np.abs(pd.joint_error).max() < 0.05  # but it stays stable and bounded (rad, m)


def test_joint_poles_of_the_default_gains():
    B = np.diag(Scara().inertia(joint_reference(duration=1.0)[1][0, :4]))
    poles = pd_gravity.joint_poles(B)
    assert np.all(abs(poles.imag) < 2.0) and np.all((poles.real < -18.0) & (poles.real > -22.5))  # rounding splits them
    np.testing.assert_allclose(np.sqrt(np.prod(-poles.real, axis=1)), 20.0, rtol=0.01)  # sqrt(K_P / B_ii)


@pytest.mark.parametrize("module", [computed_torque, pd_gravity])
@pytest.mark.parametrize("field, value",
                         [("K_P", -1.0), ("K_D", 0.0), ("K_P", (1.0, 2.0)), ("K_D", np.nan), ("K_P", "a")])
def test_bad_gains_are_named(module, field, value):
    with pytest.raises(ScaraValueError, match=field):
        module.controller(module.Gains(**{field: value}))


@pytest.mark.parametrize("module", [computed_torque, pd_gravity])
def test_bad_model_or_gains_type(module):
    with pytest.raises(ScaraValueError, match="model"):
        module.controller(model=Scara())
    with pytest.raises(ScaraValueError, match="gains"):
        module.controller(gains={"K_P": 1.0})


def test_a_constant_downward_push_sags_computed_torque_like_a_payload():
    """The environment's wrench enters as J^T h: a constant push -F along z0 on the end-effector (joint 3's
    column of J is z0) settles the quill at e_3 = F / (B33 K_P) where it rests, and the law measures h."""
    from numba import njit

    from scara.sim import ENV_SIG

    @njit(ENV_SIG)
    def push_down(t, q, qd, x, xd, params, h):
        for i in range(6):
            h[i] = 0.0
        h[2] = -params[0]

    F = 20.0
    plant = Plant(environment=push_down, environment_params=[F])
    r = simulate(computed_torque.controller(), plant, duration=10.0)
    B33 = Scara().inertia(np.zeros(4))[2, 2]
    predicted = F / (B33 * computed_torque.Gains().as_array()[2])
    t = r.t
    rest = (t > 6.0) & (t <= 8.0)  # z_d = 0.5 m from 5 s to 8 s (report points 1 and 2); 1 s to settle
    np.testing.assert_allclose(r.e[rest, 2], predicted, rtol=0.01)
    np.testing.assert_array_equal(r.h[:, 2], -F)
    assert not r.h[:, [0, 1, 3, 4, 5]].any()
