"""The robust-control figures draw what they claim, legibly (Agg backend, short runs)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from scara.control import robust  # noqa: E402
from scara.errors import ScaraValueError  # noqa: E402
from scara.experiments import joint_control as jc  # noqa: E402
from scara.viz import robust as vr  # noqa: E402
from scara.viz import style  # noqa: E402
from scara.viz import timeseries as vts  # noqa: E402


@pytest.fixture(scope="module")
def runs():
    """A chattering and a smooth run over the first 1.5 s of the path."""
    return jc.robust_control(epsilon=1e-4, duration=1.5), jc.robust_control(epsilon=1e-2, duration=1.5)


def small_texts(fig, dpi=style.DPI):
    """(number of visible texts, those under the style minimum at the width the book shows the figure)."""
    fig.canvas.draw()
    texts = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    width = fig.get_figwidth()
    small = sorted({(t.get_text(), round(style.shown_px(t.get_fontsize(), width, dpi), 1)) for t in texts
                    if style.shown_px(t.get_fontsize(), width, dpi) < style.MIN_TEXT_PX})
    return len(texts), small


def assert_legible(fig, dpi=style.DPI, min_texts=6):
    n, small = small_texts(fig, dpi)
    assert n >= min_texts, f"the figure draws {n} texts, expected at least {min_texts}"
    assert not small, f"texts under {style.MIN_TEXT_PX} px at the shown width: {small}"


def test_torque_comparison_lines_are_the_torques(runs):
    fig = vr.plot_torque_comparison(list(runs), labels=["small", "large"], window=(0.5, 0.53),
                                    colors=vr.EPSILON_COLORS)
    axes = np.array(fig.axes[:8]).reshape(4, 2)
    for j in range(4):
        whole, close = axes[j]
        for line, r, c in zip(whole.get_lines(), runs, vr.EPSILON_COLORS):
            np.testing.assert_array_equal(line.get_xdata(), r.t)
            np.testing.assert_array_equal(line.get_ydata(), r.tau[:, j])
            assert to_rgba(line.get_color()) == to_rgba(c)
        k = (runs[0].t >= 0.5) & (runs[0].t <= 0.53)
        np.testing.assert_array_equal(close.get_lines()[0].get_ydata(), runs[0].tau[k, j])
        assert close.get_xlim() == pytest.approx((0.5, 0.53))
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["small", "large"]
    assert_legible(fig)
    with pytest.raises(ScaraValueError, match="window"):
        vr.plot_torque_comparison(list(runs), window=(1.0, 0.5))


def test_error_norm_draws_norms_and_bounds(runs):
    xi = [jc.tracking_error_norm(r) for r in runs]
    bounds = [robust.error_bound(1e-4), robust.error_bound(1e-2)]
    fig = vts.plot_error_norm(list(runs), norms=xi, bounds=bounds, labels=["a", "b"], ylim=(1e-4, 20),
                              bound_label=["bound a", "bound b"], colors=vr.EPSILON_COLORS)
    ax = fig.axes[0]
    lines = ax.get_lines()
    for line, r, n in zip(lines[:2], runs, xi):
        np.testing.assert_array_equal(line.get_xdata(), r.t)
        np.testing.assert_allclose(line.get_ydata(), np.maximum(n, 1e-12))
    assert [ln.get_ydata()[0] for ln in lines[2:]] == pytest.approx(bounds)
    assert [to_rgba(ln.get_color()) for ln in lines[2:]] == [to_rgba(c) for c in vr.EPSILON_COLORS]
    assert ax.get_ylim() == pytest.approx((1e-4, 20))
    assert ax.get_yscale() == "log"
    assert_legible(fig)
    plt.close(fig)
    fig = vts.plot_error_norm(runs[0])  # default: the position error, no bound
    np.testing.assert_allclose(fig.axes[0].get_lines()[0].get_ydata(), np.maximum(runs[0].position_error, 1e-12))
    with pytest.raises(ScaraValueError, match="norm"):
        vts.plot_error_norm(list(runs), norms=[xi[0][:-1], xi[1]])
    with pytest.raises(ScaraValueError, match="one entry per result"):
        vts.plot_error_norm(list(runs), bounds=[1.0])


def test_path_takes_colours(runs):
    fig = vts.plot_path(list(runs), colors=vr.EPSILON_COLORS)
    top = fig.axes[0].get_lines()
    assert [to_rgba(ln.get_color()) for ln in top[1:3]] == [to_rgba(c) for c in vr.EPSILON_COLORS]
    with pytest.raises(ScaraValueError, match="colors"):
        vts.plot_path(list(runs), colors=["k"])


def test_tradeoff_lines_are_the_sweep_rows():
    rows = [{"epsilon": e, "position_rms": 1e-3 * e, "total_variation": 1.0 / e} for e in (1e-4, 1e-3, 1e-2)]
    other = [dict(r, position_rms=2 * r["position_rms"]) for r in rows]
    fig = vr.plot_epsilon_tradeoff({"1 kHz": rows, "2 kHz": other}, epsilon_min={"1 kHz": 2.5e-4})
    a1, a2 = fig.axes
    np.testing.assert_allclose(a1.get_lines()[0].get_xdata(), [1e-4, 1e-3, 1e-2])
    np.testing.assert_allclose(a1.get_lines()[0].get_ydata(), [1e-4, 1e-3, 1e-2])  # mm
    np.testing.assert_allclose(a2.get_lines()[0].get_ydata(), [1e4, 1e3, 1e2])
    marks = [ln for ln in a1.get_lines() if ln.get_linestyle() == ":"]
    assert len(marks) == 1 and marks[0].get_xdata()[0] == pytest.approx(2.5e-4)
    assert a1.get_xscale() == a2.get_xscale() == "log"
    assert_legible(fig)
    with pytest.raises(ScaraValueError, match="sweeps"):
        vr.plot_epsilon_tradeoff({})


def test_animation_colours_joints_by_torque(runs, monkeypatch):
    from scara.viz import animation

    seen = {}

    def capture(anim, fps=20, bitrate=600, fig=None):
        seen["anim"], seen["fig"] = anim, fig
        return "video"

    monkeypatch.setattr(animation, "to_html", capture)
    r = runs[1]
    assert vr.animate_robust(r, frames=3) == "video"
    fig = seen["fig"]
    seen["anim"]._func(2)  # the last frame: t[-1]
    dots = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() == "o" and ln.get_markersize() == 11]
    assert len(dots) == 4
    late = r.t >= 0.75  # SETTLE is capped at half the run
    level = np.clip(np.abs(r.tau[-1]) / np.abs(r.tau[late]).max(axis=0), 0, 1)
    cmap = plt.get_cmap(vr.TORQUE_CMAP)
    for dot, v in zip(dots, level):
        assert to_rgba(dot.get_markerfacecolor()) == pytest.approx(cmap(v))
    # a legend entry for every coloured (not grey) line of the video; the joint dots have their own entry
    def coloured(lines):
        rgb = {to_rgba(ln.get_color(), 1.0)[:3] for ln in lines if ln.get_linestyle() != "None"}
        return {c for c in rgb if max(c) - min(c) > 0.05}

    drawn = coloured(fig.axes[0].get_lines())
    assert len(drawn) >= 2 and drawn <= coloured(fig.legends[0].legend_handles), "a coloured line has no entry"
    assert any("torque" in t.get_text() for t in fig.legends[0].get_texts())
    bars = [ln for ln in fig.axes[0].get_lines() if ln.get_linewidth() == 2.5]
    (x, y, z), = [ln.get_data_3d() for ln in bars]
    assert np.hypot(np.ptp(x), np.ptp(y)) == pytest.approx(0.2) and np.ptp(z) == 0.0  # the scale bar, on the floor
    assert any(t.get_text() == "0.2 m" for t in fig.axes[0].texts)
    assert fig.dpi == style.DPI  # the video is saved at savefig.dpi = style.DPI: the size the text is checked at
    assert_legible(fig, min_texts=5)  # the title, the scale's three labels and its name
    plt.close(fig)
    with pytest.raises(ScaraValueError, match="frames"):
        vr.animate_robust(r, frames=1)


def test_animation_is_a_small_inline_video(runs):
    html = vr.animate_robust(runs[1], frames=4)
    assert "<video" in html.data and "data:video/mp4;base64," in html.data
    assert len(html.data) < 200_000


def test_epsilon_slider_holds_one_image_per_value():
    box = vr.epsilon_slider(epsilons=(1e-4, 1e-2), duration=1.5)
    slider, stack = box.children
    assert "scara-static" in box._dom_classes
    assert list(slider.options) == ["1e-04", "1e-02"]
    assert len(stack.children) == 2 and all(im.value[:4] == b"\x89PNG" for im in stack.children)
    assert stack.children[0].value != stack.children[1].value
    with pytest.raises(ScaraValueError, match="joint"):
        vr.epsilon_slider(joint=4)


def test_live_figure_reruns_on_a_change():
    box = vr.robust_live(duration=1.0)
    live = box.live
    assert "scara-live" in box._dom_classes
    assert set(box.controls) == {"epsilon", "rho", "K_P", "K_D", "payload"}
    assert box.controls["epsilon"].value == pytest.approx(robust.Gains().epsilon)
    assert "position error" in live.message.value
    err = live.artists["err"]
    before = err.get_ydata().copy()
    box.controls["payload"].value = 0.0
    assert live.runs == 2
    assert not np.allclose(err.get_ydata(), before)
    assert_legible(box.figure, dpi=style.LIVE_DPI)
