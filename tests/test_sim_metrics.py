"""Metrics of a run on signals whose answers are known in closed form."""

import numpy as np
import pytest

from scara import ScaraValueError
from scara.sim import (
    SimResult,
    chattering_power_fraction,
    error_stats,
    position_error,
    torque_rms,
    torque_total_variation,
)
from scara.sim.metrics import CHATTER_CUTOFF, capped_settle, run_deviation, torque_levels, tracking_summary

DT = 1e-3


def make(tau=None, e=None, T=10.0):
    t = np.arange(round(T / DT)) * DT
    n = len(t)
    x_d = np.zeros((n, 4))
    x = x_d - (np.zeros((n, 4)) if e is None else e)
    z = np.zeros((n, 4))
    return SimResult(t=t, q=z, qd=z, tau=np.zeros((n, 4)) if tau is None else tau, x=x, x_d=x_d, q_d=z,
                     h=np.zeros((n, 6)), dt=DT)


def test_error_norm_and_stats():
    t = np.arange(10000) * DT
    e = np.zeros((len(t), 4))
    e[:, 0] = 3e-3
    e[:, 1] = 4e-3
    e[:, 3] = np.where(t < 1.0, 1.0, 0.01)
    r = make(e=e)
    np.testing.assert_allclose(position_error(r), 5e-3)
    s = error_stats(r, settle=1.0)
    assert s["position_rms"] == pytest.approx(5e-3) and s["position_max"] == pytest.approx(5e-3)
    assert s["orientation_max"] == pytest.approx(0.01) and s["z_max"] == 0.0
    assert error_stats(r)["orientation_max"] == pytest.approx(1.0)


def test_torque_rms_and_total_variation_of_a_sine():
    """A sine of amplitude A and frequency f: RMS A / sqrt(2), total variation 4 A f per second."""
    t = np.arange(10000) * DT
    A, f = 3.0, 2.0
    tau = np.outer(np.sin(2 * np.pi * f * t), [1.0, 2.0, 0.0, 0.5]) * A
    r = make(tau=tau)
    np.testing.assert_allclose(torque_rms(r), A * np.array([1.0, 2.0, 0.0, 0.5]) / np.sqrt(2), rtol=1e-3)
    np.testing.assert_allclose(torque_total_variation(r), 4 * A * f * np.array([1.0, 2.0, 0.0, 0.5]), rtol=1e-3)


def test_power_fraction_above_the_cutoff():
    """Two sines on FFT bins, 2 Hz of amplitude 1 and 100 Hz of amplitude a: fraction a^2 / (1 + a^2)."""
    t = np.arange(10000) * DT
    a = 0.3
    slow, fast = np.sin(2 * np.pi * 2.0 * t), a * np.sin(2 * np.pi * 100.0 * t)
    tau = np.stack([slow + fast, slow, fast + 5.0, np.zeros_like(t)], axis=1)
    frac = chattering_power_fraction(make(tau=tau))
    np.testing.assert_allclose(frac, [a**2 / (1 + a**2), 0.0, 1.0, 0.0], atol=1e-12)
    assert CHATTER_CUTOFF == 50.0


@pytest.mark.parametrize("kwargs, word", [({"cutoff": 0.0}, "cutoff"), ({"cutoff": 600.0}, "cutoff"),
                                          ({"settle": -1.0}, "settle"), ({"settle": 20.0}, "settle")])
def test_bad_metric_arguments(kwargs, word):
    with pytest.raises(ScaraValueError, match=word):
        chattering_power_fraction(make(), **kwargs)


def test_capped_settle_keeps_at_least_half_the_run():
    assert capped_settle(make(T=10.0), 1.0) == 1.0
    assert capped_settle(make(T=1.0), 1.0) == pytest.approx(0.5 * (1.0 - DT), rel=1e-12)
    for bad in (-1.0, True, "1", np.nan):
        with pytest.raises(ScaraValueError, match="^settle"):
            capped_settle(make(T=1.0), bad)


def test_tracking_summary_of_known_signals():
    """A constant 5 mm error after a large start-up one; one joint's torque a sine of known variation."""
    t = np.arange(10000) * DT
    e = np.zeros((len(t), 4))
    e[:, 0] = np.where(t < 1.0, 0.3, 3e-3)
    e[:, 1] = 4e-3
    tau = np.zeros((len(t), 4))
    tau[:, 1] = 2.0 * np.sin(2 * np.pi * 1.0 * t)  # amplitude 2 N m at 1 Hz: 4 A f = 8 N m/s
    rms, tv = tracking_summary(make(e=e, tau=tau), settle=1.0)
    assert rms == pytest.approx(5e-3, rel=1e-12)
    assert tv == pytest.approx(8.0, rel=2e-3)  # nine whole periods, 72 N m, over the 8.999 s kept
    rms_all, _ = tracking_summary(make(e=e, tau=tau))
    assert rms_all > 0.09  # the start-up error counts when nothing is left out


def test_torque_levels_scale_each_joint_after_the_transient():
    t = np.arange(5000) * DT
    tau = np.zeros((len(t), 4))
    tau[:, 0] = np.where(t < 1.0, 50.0, 2.0 * np.cos(t))  # a start-up spike 25 times the later peak
    tau[:, 2] = -3.0  # constant: level 1 everywhere
    levels = torque_levels(make(tau=tau, T=5.0), settle=1.0)
    assert levels.shape == (len(t), 4)
    late = t >= 1.0
    peak = np.abs(tau[late, 0]).max()
    np.testing.assert_allclose(levels[late, 0], np.abs(tau[late, 0]) / peak, rtol=1e-12)
    assert np.all(levels[~late, 0] == 1.0)  # the spike is clipped at 1
    assert np.all(levels[:, 2] == 1.0) and np.all(levels[:, 1] == 0.0)  # a zero torque stays at level 0


def test_run_deviation_of_known_offsets():
    base = make(T=2.0)
    t = base.t
    q = np.zeros((len(t), 4))
    q[:, 3] = 0.3 * np.sin(np.pi * t)  # the wrist swings up to 0.3 rad at t = 0.5 s
    x = base.x.copy()
    x[:, 0] += 3e-3 * (t > 1.0)
    x[:, 1] += 4e-3 * (t > 1.0)  # a 5 mm step of the end-effector
    run = SimResult(t=t, q=q, qd=q, tau=base.tau, x=x, x_d=base.x_d, q_d=q, h=base.h, dt=DT)
    dq, dp = run_deviation(run, base)
    np.testing.assert_allclose(dq, [0.0, 0.0, 0.0, 0.3], atol=1e-12)
    assert dp == pytest.approx(5e-3, rel=1e-12)
    with pytest.raises(ScaraValueError, match="same samples"):
        run_deviation(run, make(T=1.0))
