"""The adaptive-control figures draw what they claim, legibly (Agg backend, short runs)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from scara.control import adaptive  # noqa: E402
from scara.errors import ScaraValueError  # noqa: E402
from scara.experiments import joint_control as jc  # noqa: E402
from scara.params import ScaraParameters  # noqa: E402
from scara.sim import joint_reference  # noqa: E402
from scara.viz import adaptive as va  # noqa: E402
from scara.viz import style  # noqa: E402
from scara.viz import timeseries as vts  # noqa: E402

STAGE = adaptive.PAYLOAD_INDEX["base"]
TRUTH = adaptive.initial_estimate(ScaraParameters().with_payload(4.0))
PI0 = adaptive.initial_estimate()


@pytest.fixture(scope="module")
def runs():
    return jc.adaptive_control(duration=1.5), jc.adaptive_control(K_pi="payload", duration=1.5)


def small_texts(fig):
    """(number of visible texts, those shown under the style's minimum at the book's column width)."""
    fig.canvas.draw()
    texts = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    px = [(t.get_text(), style.shown_px(t.get_fontsize(), fig.get_figwidth(), fig.dpi)) for t in texts]
    return len(texts), [(s, round(p, 1)) for s, p in px if p < style.MIN_TEXT_PX]


def assert_legible(fig):
    n, small = small_texts(fig)
    assert n > 5
    assert not small, small


def test_the_legibility_measure_can_fail():
    fig, ax = plt.subplots(figsize=(14, 3), dpi=96)  # 1344 px shown at 688: 8 pt -> 8 * 96/72 * 688/1344 px
    ax.set_title("tiny", fontsize=8)
    assert ("tiny", 5.5) in small_texts(fig)[1]
    plt.close(fig)


def test_fig13_panels_hold_the_estimates(runs):
    equal, payload = runs
    fig = va.plot_adaptation(equal, payload, TRUTH, PI0)
    a, b = fig.axes[:2]
    lines = a.get_lines()
    assert len(lines) == 8
    for j, line in enumerate(lines):
        np.testing.assert_allclose(line.get_ydata(), equal.extras["pi_hat"][:, j] / PI0[j])
    assert a.get_yscale() == "log"
    est_eq, est_pl, truth = b.get_lines()[:3]
    np.testing.assert_array_equal(est_eq.get_ydata(), equal.extras["pi_hat"][:, STAGE])
    np.testing.assert_array_equal(est_pl.get_ydata(), payload.extras["pi_hat"][:, STAGE])
    assert truth.get_ydata()[0] == pytest.approx(TRUTH[STAGE])
    # the payload-only estimate ends near the truth in 1.5 s, the equal one stays at its start
    assert abs(est_pl.get_ydata()[-1] - TRUTH[STAGE]) < 0.02 * TRUTH[STAGE]
    assert abs(est_eq.get_ydata()[-1] - PI0[STAGE]) < 1e-3 * PI0[STAGE]
    assert_legible(fig)
    plt.close(fig)


def test_fig14b_height_error_is_the_runs(runs):
    fig = va.plot_z_tracking(list(runs), labels=["equal", "payload"], tlim=(0.0, 1.0))
    a, b = fig.axes
    k = runs[0].t <= 1.0
    np.testing.assert_allclose(a.get_lines()[0].get_ydata(), 1e3 * runs[0].x_d[k, 2])
    np.testing.assert_allclose(a.get_lines()[1].get_ydata(), 1e3 * runs[0].x[k, 2])
    for line, r in zip(b.get_lines(), runs):
        np.testing.assert_array_equal(line.get_ydata(), np.maximum(np.abs(r.e[:, 2]), 1e-10))
    assert_legible(fig)
    plt.close(fig)


def test_excitation_marks_the_zero_eigenvalues():
    dt = 1e-2
    _, ref = joint_reference(dt, 30.0)
    eb, ef = adaptive.excitation(ref, dt), adaptive.excitation(ref, dt, parameters="full")
    ce = np.arange(1.0, 9.0)
    fig = va.plot_excitation(eb, ef, ce)
    a, b = fig.axes
    base, nonzero, zero = a.get_lines()
    np.testing.assert_array_equal(base.get_ydata(), eb)
    assert len(zero.get_ydata()) == 12  # 20 parameters, 8 identifiable
    assert len(nonzero.get_ydata()) == 8
    widths = sorted(p.get_width() for p in b.patches)
    np.testing.assert_allclose(widths, ce)
    assert_legible(fig)
    plt.close(fig)


def test_payload_convergence_lines_are_relative_errors(runs):
    payload = runs[1]
    fig = va.plot_payload_convergence([payload], [TRUTH[STAGE]], ["4 kg"])
    line = fig.axes[0].get_lines()[0]
    expected = np.maximum(np.abs(payload.extras["pi_hat"][:, STAGE] - TRUTH[STAGE]) / TRUTH[STAGE], 1e-12)
    np.testing.assert_allclose(line.get_ydata(), expected)
    assert_legible(fig)
    plt.close(fig)


def test_plot_estimates_checks_its_input(runs):
    with pytest.raises(ScaraValueError, match="index"):
        vts.plot_estimates(runs[0], 8)
    with pytest.raises(ScaraValueError, match="truth"):
        vts.plot_estimates(runs[0], 0, relative=True)
    with pytest.raises(ScaraValueError, match="colors"):
        vts.plot_estimates(list(runs), 0, colors=["k"])


def test_comparison_table_has_one_row_per_run():
    rows = [{"controller": "adaptive", "friction": True, "position_rms": 3e-4, "position_max": 5e-4,
             "torque_rms": (2.0, 1.0, 103.0, 0.007), "chattering": 0.0012}]
    table = va.comparison_table(rows).splitlines()
    assert len(table) == 3
    cells = [c.strip() for c in table[2].strip("|").split("|")]
    assert cells == ["adaptive", "on", "0.3", "0.5", "2 / 1 / 0.007", "103", "0.12"]


def test_static_slider_holds_one_image_per_gain():
    box = va.payload_gain_slider(gains=(1e-2, 5e-2), duration=0.5)
    slider, stack = box.children
    assert "scara-static" in box._dom_classes
    assert list(slider.options) == ["1e-02", "5e-02"]
    assert len(stack.children) == 2 and stack.selected_index == 1
    assert all(img.value[:4] == b"\x89PNG" for img in stack.children)


def test_a_diverging_gain_is_reported_with_its_time():
    r, msg = va._payload_run(1e-5, 4.0, 2.0)
    assert msg is not None and msg.startswith("diverged at t = ")
    assert r.t[-1] < 2.0


def test_live_figure_follows_the_payload():
    box = va.adaptive_live(duration=0.5)
    live = box.live
    assert live.controls["K_pi_others"].disabled
    truth_line = live.artists["truth"]
    assert truth_line.get_ydata()[0] == pytest.approx(TRUTH[STAGE])
    live.controls["payload"].value = 7.0
    assert live.runs == 2
    seven = adaptive.initial_estimate(ScaraParameters().with_payload(7.0))[STAGE]
    assert truth_line.get_ydata()[0] == pytest.approx(seven)
    assert "final estimate" in box.message.value
    live.controls["adapt_others"].value = True
    assert not live.controls["K_pi_others"].disabled
    assert_legible(live.figure)


def _y_labels_clear(fig):
    """Each axis's y label lies inside the figure and left of its tick labels in view (drawn once more)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        label = ax.yaxis.label.get_window_extent(renderer)
        lo, hi = sorted(ax.get_ylim())
        ticks = [t.get_window_extent(renderer) for t, v in zip(ax.get_yticklabels(), ax.get_yticks())
                 if t.get_text() and lo <= v <= hi]
        assert label.x0 >= 0.0, f"{ax.get_ylabel()!r} starts {label.x0:.1f} px outside the figure"
        assert label.x1 <= min(b.x0 for b in ticks), f"{ax.get_ylabel()!r} runs into its tick labels"


def test_live_figure_keeps_its_y_labels_inside_after_the_layout_is_fixed():
    # the layout is computed for the first run only; later runs change the tick labels' width
    box = va.adaptive_live(duration=0.6)
    live = box.live
    _y_labels_clear(live.figure)
    for name, value in (("payload", 0.0), ("payload", 10.0), ("K_pi", 1e-4)):
        live.controls[name].value = value
        _y_labels_clear(live.figure)
    assert "diverged" in box.message.value  # the last run's estimate reached thousands of kg
