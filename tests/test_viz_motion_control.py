"""The motion-control figures draw what they claim, legibly (Agg backend, short runs)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from scara.control import computed_torque, pd_gravity  # noqa: E402
from scara.errors import ScaraValueError  # noqa: E402
from scara.sim import Plant, simulate  # noqa: E402
from scara.viz import motion_control as vm  # noqa: E402
from scara.viz import style  # noqa: E402


def assert_legible(fig, dpi=style.DPI, min_texts=6):
    fig.canvas.draw()
    texts = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    width = fig.get_figwidth()
    small = sorted({t.get_text() for t in texts if style.shown_px(t.get_fontsize(), width, dpi) < style.MIN_TEXT_PX})
    assert len(texts) >= min_texts, f"the figure draws {len(texts)} texts, expected at least {min_texts}"
    assert not small, f"texts under {style.MIN_TEXT_PX} px at the shown width: {small}"


@pytest.fixture(scope="module")
def runs():
    """PD + gravity and computed torque over the first second of the path with the 4 kg payload."""
    plant = Plant(payload=4.0)
    return [simulate(pd_gravity.controller(), plant, duration=1.0),
            simulate(computed_torque.controller(), plant, duration=1.0)]


def test_lyapunov_panels_hold_V_and_the_balance():
    t = np.linspace(0.0, 2.0, 201)
    V = 50.0 * np.exp(-3 * t)
    D = V[0] - V + 1e-3 * t
    fig = vm.plot_lyapunov(t, V, D)
    a1, a2 = fig.axes
    assert a1.get_yscale() == "log"
    np.testing.assert_allclose(a1.get_lines()[0].get_ydata(), V)
    balance, dissipated = a2.get_lines()
    np.testing.assert_allclose(balance.get_ydata(), V[0] - V)
    np.testing.assert_allclose(dissipated.get_ydata(), D)
    assert dissipated.get_linestyle() == "--"
    assert_legible(fig)
    plt.close(fig)
    with pytest.raises(ScaraValueError, match="dissipated"):
        vm.plot_lyapunov(t, V, D[:-1])


def test_prediction_draws_simulated_predicted_and_difference():
    t = np.linspace(0.0, 1.0, 101)
    pred = np.stack([np.exp(-20 * t), 0.5 * np.exp(-20 * t)], axis=1)
    sim = pred + 1e-6 * t[:, None]
    fig = vm.plot_prediction({"joint space": (t, sim, pred, ["$e_1$", "$e_2$"], "rad"),
                              "operational space": (t, sim[:, :1], pred[:, :1], ["$e_x$"], "m")})
    top, other_top, bottom, other_bottom = fig.axes
    lines = top.get_lines()
    np.testing.assert_allclose(lines[0].get_ydata(), sim[:, 0])
    np.testing.assert_allclose(lines[1].get_ydata(), pred[:, 0])
    np.testing.assert_allclose(lines[3].get_ydata(), pred[:, 1])
    np.testing.assert_allclose(bottom.get_lines()[1].get_ydata(), 1e-6 * t)
    assert top.get_title() == "joint space" and other_top.get_title() == "operational space"
    assert len(other_bottom.get_lines()) == 1
    assert_legible(fig)
    plt.close(fig)
    with pytest.raises(ScaraValueError, match="joint space"):
        vm.plot_prediction({"joint space": (t, sim, pred[:-1], ["a", "b"], "rad")})
    with pytest.raises(ScaraValueError, match="panels"):
        vm.plot_prediction({})


def test_spectral_radius_lines_and_limits():
    w = np.linspace(0.01, 2.5, 50)
    radii = {"ζ = 1": np.abs(1 - w), "ζ = 0.5": np.abs(1 - w / 2)}
    fig = vm.plot_spectral_radius(w, radii, limits={"ζ = 1": 2.0})
    ax = fig.axes[0]
    lines = ax.get_lines()
    np.testing.assert_allclose(lines[0].get_ydata(), radii["ζ = 1"])
    np.testing.assert_allclose(lines[1].get_ydata(), radii["ζ = 0.5"])
    dotted = [ln for ln in lines if ln.get_linestyle() == ":"]
    assert len(dotted) == 1 and dotted[0].get_xdata()[0] == pytest.approx(2.0)
    assert to_rgba(dotted[0].get_color()) == to_rgba(lines[0].get_color())
    assert any(np.allclose(ln.get_ydata(), 1.0) for ln in lines)  # the stability level
    assert_legible(fig)
    plt.close(fig)
    with pytest.raises(ScaraValueError, match="radii"):
        vm.plot_spectral_radius(w, {"a": w[:-1]})


def test_height_error_lines_are_the_runs_in_mm(runs):
    offsets = [0.0115, 0.0116]
    fig = vm.plot_height_error(runs, offsets=offsets)
    ax = fig.axes[0]
    lines = ax.get_lines()
    for r, line in zip(runs, lines[0::2]):
        np.testing.assert_allclose(line.get_ydata(), 1e3 * (r.x_d[:, 2] - r.x[:, 2]))
        assert to_rgba(line.get_color()) == to_rgba(vm.COLORS[r.controller])
    assert [ln.get_ydata()[0] for ln in lines[1::2]] == pytest.approx([11.5, 11.6])
    # the payload pulls both down by about m g0 / K_P,3 within the first second (a physical check of the data)
    assert 1e3 * (runs[0].x_d[-1, 2] - runs[0].x[-1, 2]) == pytest.approx(11.5, abs=1.0)
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["PD + gravity", "computed torque"]
    assert_legible(fig, min_texts=4)
    plt.close(fig)
    with pytest.raises(ScaraValueError, match="one entry per run"):
        vm.plot_height_error(runs, offsets=[0.01])


def test_pd_gains_follow_the_book_rule():
    g = vm._pd_gains_like(400.0, 40.0)
    assert g == pd_gravity.Gains()  # B_ii omega^2 and 2 B_ii omega at 20 rad/s, two figures: the book's defaults


def test_payload_slider_holds_one_image_per_payload():
    box = vm.payload_slider(payloads=(0.0, 4.0), duration=1.0)
    slider, stack = box.children
    assert "scara-static" in box._dom_classes
    assert list(slider.options) == ["0", "4"]
    assert len(stack.children) == 2 and all(im.value[:4] == b"\x89PNG" for im in stack.children)
    assert stack.children[0].value != stack.children[1].value


def test_live_figure_follows_the_payload_and_reports_the_sampled_limit():
    box = vm.motion_live(duration=1.0)
    live = box.live
    assert "scara-live" in box._dom_classes
    assert set(box.controls) == {"K_P", "K_D", "payload"}
    assert box.controls["K_P"].value == pytest.approx(400.0)
    assert "spectral radius" in live.message.value and "unstable" not in live.message.value
    sag = live.artists["sag"]
    # the predicted sags of the book's gains, m_p g0 / K_P,3 and m_p g0 / (B_33 K_P), in mm
    assert [ln.get_ydata()[0] for ln in sag] == pytest.approx([11.54, 11.58], abs=0.01)
    box.controls["payload"].value = 0.0
    assert live.runs == 2
    assert not any(ln.get_visible() for ln in sag)  # no payload: no sag drawn on the log axis
    err = live.artists["err"][1].get_ydata().copy()
    box.controls["K_D"].value = 10 ** 3.5  # K_D dt = 3.2 > 2: the sampled loop is unstable
    assert "not run" in live.message.value and "unstable" in live.message.value
    np.testing.assert_array_equal(live.artists["err"][1].get_ydata(), err)  # the last run stays
    assert_legible(box.figure, dpi=style.LIVE_DPI, min_texts=4)


def test_gain_and_payload_moves_repaint_by_blitting():
    """Both error axes are fixed log axes: a move over the gains' and the payload's ranges changes the
    curves only, so every repaint is a blit, never a full draw (the cost of a full draw is what kept the
    first version of the figure over the latency budget)."""
    box = vm.motion_live(duration=1.0)
    live = box.live
    live.canvas.draw()  # the first image, as the browser's request makes it: saves the background
    draws = live.blitter.full_draws
    moves = [("K_P", 10.0), ("K_P", 1e4), ("payload", 10.0), ("K_P", 400.0), ("K_D", 3.0), ("payload", 0.5)]
    for name, value in moves:
        box.controls[name].value = value
        assert "not run" not in live.message.value and "diverged" not in live.message.value, (name, value)
    assert live.blitter.blits == len(moves)
    assert live.blitter.full_draws == draws
    for ln in live.artists["z"]:
        z = ln.get_ydata()
        assert np.all(np.isfinite(z)) and z.min() >= 1e3 * vm._SAG_FLOOR and z.max() <= 1e3 * vm._ERROR_CEIL


@pytest.mark.parametrize("rho", [0.95, 1 - 4e-5, 1 + 2e-5, 1 - 3e-9, 1.5])
def test_radius_text_shows_the_side_of_one(rho):
    """A radius printed in the message never reads as 1 when it is not: the digits shown, parsed back,
    are on the same side of 1 as the radius."""
    text = vm._radius_text(rho)
    shown = float(text.split()[0])
    assert shown != 1.0 and (shown < 1.0) == (rho < 1.0)
    assert abs(shown - rho) <= 0.5 * abs(1 - rho)


def test_radius_text_of_exactly_one_says_so():
    assert vm._radius_text(1.0).endswith("(1 to round-off)")
