"""The C chapter's figures (scara.viz.c_controller) and the runs behind them (scara.experiments.c_controller).

The figures are checked for what they show (the plotted differences, the histograms' shares and medians)
and for legible text at the width the book shows them; the experiments for the numbers the chapter
states: the quantised law is the C law fed rounded positions and differenced velocities, the longest
smooth sample period solves the robust chapter's bound, the timings are per call and positive.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.text import Text

from scara.control import c_laws, computed_torque, robust
from scara.errors import ScaraValueError
from scara.experiments import c_controller as ecc
from scara.loop_interface import REF_QDD
from scara.sim import joint_reference
from scara.viz import c_controller as vcc
from scara.viz import style

MIN_PX = style.MIN_TEXT_PX


def _smallest_px(fig):
    width = fig.get_size_inches()[0]
    sizes = [t.get_fontsize() for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    return min(style.shown_px(s, width, fig.dpi) for s in sizes)


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _differences():
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 1.0, 101)
    return t, {"computed_torque": (np.zeros((101, 4)), 110.0),
               "robust": (rng.normal(scale=1e-14, size=(101, 4)), 100.0)}


def test_equality_figure_plots_the_relative_differences():
    t, diffs = _differences()
    fig = vcc.plot_equality(diffs, t)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in axes] == ["computed torque", "robust"]
    for ax, (diff, scale) in zip(axes, diffs.values()):
        lines = [line for line in ax.get_lines() if line.get_label().startswith("joint")]
        assert [line.get_label() for line in lines] == ["joint 1", "joint 2", "joint 3", "joint 4"]
        for j, line in enumerate(lines):
            np.testing.assert_array_equal(line.get_ydata(), diff[:, j] / scale)
        assert ax.get_ylim()[1] > vcc.BOUND  # the tests' band is in view
    texts = [t.get_text() for t in axes[0].texts]
    assert "max |Δτ| = 0 of 110 N m" in texts
    assert _smallest_px(fig) >= MIN_PX


def test_step_time_histograms_are_shares_with_their_medians():
    rng = np.random.default_rng(4)
    times = {"computed_torque": (rng.normal(130, 5, 1000), rng.normal(230, 8, 1000)),
             "robust": (rng.normal(160, 5, 1000), rng.normal(200, 8, 1000))}
    fig = vcc.plot_step_times(times)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 2
    for ax, (c_ns, numba_ns) in zip(axes, times.values()):
        medians = {line.get_label(): line.get_xdata()[0] for line in ax.get_lines()}
        assert medians["C median"] == pytest.approx(np.median(c_ns) * 1e-3)
        assert medians["numba median"] == pytest.approx(np.median(numba_ns) * 1e-3)
        steps = [p for p in ax.patches if p.get_label() in ("C", "numba")]
        assert len(steps) == 2
        for patch in steps:  # a step outline: (x0, 0), (x0, h0), (x1, h0), (x1, h1) ... the bins' heights
            heights = patch.get_xy()[1:-1:2, 1]
            assert heights.sum() == pytest.approx(100.0)  # every step counted, as a share
    assert _smallest_px(fig) >= MIN_PX


def test_one_step_of_the_quantised_law_is_the_c_law_on_rounded_positions():
    ctrl = computed_torque.controller()
    res = np.array([1e-3, 2e-3, 5e-4, 4e-3])
    qc = ecc.quantised_controller(ctrl, res)
    assert qc.gains.size == ctrl.gains.size + 4 and qc.state0.size == 5 and qc.work_size == ctrl.work_size + 8
    _, ref = joint_reference(duration=0.01)
    rng = np.random.default_rng(5)
    dt = 1e-3
    state, work, tau = qc.state0.copy(), np.zeros(qc.work_size), np.zeros(4)
    previous = None
    for k in range(3):
        q = ref[k, :4] + rng.normal(scale=3e-3, size=4)
        qd = rng.normal(size=4)  # the law must ignore the true velocity
        qc.law(k * dt, dt, q, qd, ref[k].copy(), np.zeros(6), qc.gains, qc.model, state, work, tau)
        qm = res * np.floor(q / res + 0.5)
        assert np.all(np.abs(qm - q) <= res / 2 + 1e-15)
        qdm = np.zeros(4) if previous is None else (qm - previous) / dt
        expected, _, status = c_laws.step(ctrl, k * dt, qm, qdm, ref[k], np.zeros(6), ctrl.state0, dt)
        assert status == 0
        np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-12)
        previous = qm


@pytest.mark.parametrize("bad", [-1e-3, np.nan, (1e-3, 1e-3), True, "1e-3"])
def test_quantised_controller_refuses_a_bad_resolution(bad):
    with pytest.raises(ScaraValueError, match="resolution"):
        ecc.quantised_controller(computed_torque.controller(), bad)


def test_the_quantised_law_stops_the_run_on_a_failing_c_law():
    qc = ecc.quantised_controller(computed_torque.controller(), 0.0)
    tau = np.zeros(4)
    ref = np.zeros(24)
    ref[REF_QDD] = np.nan  # not finite: SCARA_ERR_NOT_FINITE, the wrapper returns NaN torques
    qc.law(0.0, 1e-3, np.zeros(4), np.zeros(4), ref, np.zeros(6), qc.gains, qc.model, qc.state0.copy(),
           np.zeros(qc.work_size), tau)
    assert np.all(np.isnan(tau))


def test_encoder_resolution_is_a_count_behind_the_gears():
    from scara.params import ScaraParameters

    k_r = np.asarray(ScaraParameters().k_r, dtype=float)
    np.testing.assert_allclose(ecc.encoder_resolution(4096), 2 * np.pi / (4096 * k_r), rtol=1e-15)
    for bad in (0, 1.5, True, "4096"):
        with pytest.raises(ScaraValueError, match="counts"):
            ecc.encoder_resolution(bad)


@pytest.mark.parametrize("ratio", [1.0, 5.9])
def test_largest_sample_period_solves_the_boundary_layer_bound(ratio):
    gains = robust.Gains()
    dt = ecc.largest_sample_period(gain_ratio=ratio)
    assert robust.epsilon_min(gains, dt, ratio) == pytest.approx(gains.epsilon, rel=1e-9)
    # closed form of epsilon_min = epsilon for the joint with the largest Q22 (equal gains: any joint)
    _, _, Q = robust.lyapunov(gains)
    q22 = np.diag(Q)[4:].max()
    kd = float(np.asarray(gains.K_D).max())
    assert dt == pytest.approx(2 * gains.epsilon / (ratio * (gains.rho * q22 + kd * gains.epsilon)), rel=1e-9)


def test_c_function_source_reads_the_generated_file():
    text = ecc.c_function_source("scara_gravity")
    lines = text.splitlines()
    assert lines[0].startswith("/*") and lines[1].startswith("void scara_gravity(") and lines[-1] == "}"
    assert text in ecc.native.C_DIR.joinpath("scara_model.c").read_text()
    with pytest.raises(ScaraValueError, match="name"):
        ecc.c_function_source("scara_nothing")
    with pytest.raises(ScaraValueError, match="file"):
        ecc.c_function_source("scara_gravity", "../native.py")


def test_step_times_are_per_call_and_positive():
    runs = ecc.equality_runs(("computed_torque",), duration=0.05)
    ctrl, _, (_, ref), _ = ecc.equality_setup("computed_torque", duration=0.05)
    numba_run, c_run = runs["computed_torque"]
    diff, scale = ecc.torque_difference(runs["computed_torque"])
    assert diff.shape == (51, 4) and np.abs(diff).max() <= 1e-12 * scale
    for timer in (ecc.c_step_times, ecc.numba_step_times):
        ns = timer(ctrl, numba_run, ref, steps=500)
        assert ns.shape == (500,) and np.all(ns >= 0) and np.median(ns) > 0
    with pytest.raises(ScaraValueError, match="steps"):
        ecc.c_step_times(ctrl, numba_run, ref, steps=0)
    with pytest.raises(ScaraValueError, match="name"):
        ecc.equality_setup("pd")


def test_saturated_run_holds_the_torques_at_the_share_of_their_peaks():
    full, s_full = ecc.saturated_run(1.0, duration=2.0)
    cut, s_cut = ecc.saturated_run(0.3, duration=2.0)
    # the limits at 100 % clip nothing: the run is the unlimited one, whose peaks set the limits
    np.testing.assert_array_equal(np.abs(full.tau).max(axis=0)[[0, 1, 3]], s_full["limits"][[0, 1, 3]])
    np.testing.assert_allclose(s_cut["limits"][[0, 1, 3]], 0.3 * s_full["limits"][[0, 1, 3]], rtol=1e-15)
    assert s_cut["limits"][2] == s_full["limits"][2]  # joint 3: twice its peak in both
    assert np.all(np.abs(cut.tau) <= s_cut["limits"])
    assert np.all(s_cut["saturated"][[0, 1, 3]] > 0) and s_cut["saturated"][2] == 0
    assert s_cut["position_max"] > s_full["position_max"]
    for bad in (0.0, 1.5, True):
        with pytest.raises(ScaraValueError, match="fraction"):
            ecc.saturated_run(bad, duration=0.1)


def test_inertia_ratio_stays_within_the_robust_chapters_workspace_bound():
    from scara.params import ScaraParameters

    _, ref = joint_reference(1e-3, 30.0)
    q = ref[::500, :4]
    ratio = ecc.inertia_ratio(q)
    bound = robust.rho_bound(ref, ScaraParameters().with_payload(4.0))
    # an eigenvalue lambda of B^-1 B_hat has |1 - lambda| <= the spectral radius of I - B^-1 B_hat
    assert np.all(ratio <= 1.0 + bound.radius + 1e-9)
    assert ratio.max() > 3.0 and ratio.min() < 1.1  # the path's ends against its middle (the chapter's text)
    with pytest.raises(ScaraValueError, match="payload"):
        ecc.inertia_ratio(q, payload=-1.0)
