"""The live-figure helper without a browser: latest values, coalescing, messages, disabled controls."""

import asyncio
import threading
import time

import matplotlib

matplotlib.use("Agg")

import ipywidgets as widgets  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from scara.errors import ScaraValueError  # noqa: E402
from scara.viz import style  # noqa: E402
from scara.viz.widgets import live_figure, static_slider  # noqa: E402


def _parts(calls, delay=0.0):
    def compute(a, mode):
        calls.append((a, mode, threading.current_thread() is threading.main_thread()))
        time.sleep(delay)
        if a < 0:
            raise ScaraValueError(f"a must be >= 0, got {a!r}")
        x = np.linspace(0.0, 1.0, 11)
        return x, a * x

    def draw(fig, result):
        ax = fig.add_subplot()
        (line,) = ax.plot(*result)
        return line

    def update(line, result):
        line.set_data(*result)

    controls = {
        "a": widgets.FloatSlider(1.0, min=-5.0, max=5.0, continuous_update=True),
        "mode": widgets.Dropdown(options=["scale", "fixed"], value="scale"),
    }
    return compute, draw, update, controls


def test_figure_is_made_once_and_updated_in_place_with_the_latest_values():
    calls = []
    box = live_figure(*_parts(calls), applies={"a": lambda v: v["mode"] == "scale"})
    line = box.live.artists
    fig = box.figure
    assert "scara-live" in box._dom_classes
    assert "scara-live-figure" in box.live.canvas._dom_classes
    assert "scara-live-message" in box.message._dom_classes
    assert not box.live.canvas.toolbar_visible and not box.live.canvas.header_visible and not box.live.canvas.resizable
    assert box.controls["a"].continuous_update is False
    box.controls["a"].value = 3.0
    assert calls[-1][:2] == (3.0, "scale")
    assert box.live.artists is line and box.figure is fig and fig.axes[0].get_lines() == [line]
    np.testing.assert_allclose(line.get_ydata(), 3.0 * np.linspace(0, 1, 11))
    assert matplotlib.get_backend().lower() == "agg"  # the global backend is untouched


def test_error_goes_to_the_message_and_the_figure_keeps_its_data():
    calls = []
    box = live_figure(*_parts(calls))
    box.controls["a"].value = 2.0
    before = box.live.artists.get_ydata().copy()
    box.controls["a"].value = -1.0
    assert "a must be &gt;= 0, got -1.0" in box.message.value
    np.testing.assert_array_equal(box.live.artists.get_ydata(), before)
    box.controls["a"].value = 0.5
    assert box.message.value == ""


def test_controls_that_do_not_apply_are_disabled():
    box = live_figure(*_parts([]), applies={"a": lambda v: v["mode"] == "scale"})
    assert not box.controls["a"].disabled
    box.controls["mode"].value = "fixed"
    assert box.controls["a"].disabled
    box.controls["mode"].value = "scale"
    assert not box.controls["a"].disabled


def test_initial_values_must_give_a_figure():
    compute, draw, update, controls = _parts([])
    controls["a"].value = -1.0
    with pytest.raises(ScaraValueError, match="initial values"):
        live_figure(compute, draw, update, controls)


def test_moves_during_a_run_coalesce_into_one_run_with_the_latest_values():
    calls = []
    box = live_figure(*_parts(calls, delay=0.05))
    calls.clear()

    async def moves():
        box.controls["a"].value = 2.0  # starts a run in the worker thread
        for v in (2.5, 3.0, 3.5, 4.0):  # arrive while it runs: only recorded
            await asyncio.sleep(0.005)
            box.controls["a"].value = v
        for _ in range(200):
            await asyncio.sleep(0.01)
            if not box.live._busy:
                break

    asyncio.run(moves())
    assert [c[0] for c in calls] == [2.0, 4.0]
    assert not any(main for _, _, main in calls)  # computed off the event loop's thread
    np.testing.assert_allclose(box.live.artists.get_ydata(), 4.0 * np.linspace(0, 1, 11))
    assert box.live.runs == 3


def test_static_slider_carries_its_class():
    import matplotlib.pyplot as plt

    def draw(v):
        fig, ax = plt.subplots(figsize=style.figsize(0.3))
        ax.plot([0, 1], [0, v])
        return fig

    box = static_slider([1, 2], draw)
    assert "scara-static" in box._dom_classes
    slider, stack = box.children
    assert len(stack.children) == 2


def test_text_sizes_at_the_book_width():
    for pts in (style.FONT, style.SMALL_FONT, style.TICK_FONT):
        assert style.shown_px(pts, style.WIDTH) >= style.MIN_TEXT_PX
    assert style.shown_px(10.0, 2 * 688 / 96) == pytest.approx(10.0 * 96 / 72 / 2)


def test_an_unexpected_failure_is_a_message_and_the_widget_stays_responsive():
    calls = []
    compute, draw, update, controls = _parts(calls)

    def fragile(a, mode):
        if a == 4.0:
            raise RuntimeError("boom")
        return compute(a, mode)

    box = live_figure(fragile, draw, update, controls)
    box.controls["a"].value = 4.0
    assert "RuntimeError: boom" in box.message.value
    box.controls["a"].value = 2.0
    assert box.message.value == "" and calls[-1][0] == 2.0
    np.testing.assert_allclose(box.live.artists.get_ydata(), 2.0 * np.linspace(0, 1, 11))


def test_no_image_is_sent_before_the_browser_canvas_is_initialized(monkeypatch):
    """ipympl 0.10 sends the raw RGBA buffer, not a PNG, as an image sent before the browser's model says
    'initialized'; the browser's image then breaks and the canvas stays 0x0. The helper must send none."""
    from ipympl import backend_nbagg

    sent = []
    monkeypatch.setattr(backend_nbagg.Canvas, "send_binary", lambda self, data: sent.append(len(data)))
    box = live_figure(*_parts([]), threaded=False)
    box.controls["a"].value = 2.0  # a change before any browser view: a draw request only
    assert sent == []
    assert box.live.canvas.syncing_data_url  # still no browser: ipympl's own flag agrees
    # the constrained layout was computed once anyway: the axes moved from the default subplot box
    left, bottom, width, height = box.figure.axes[0].get_position().bounds
    assert left < matplotlib.rcParams["figure.subplot.left"] - 0.01
    # once the browser has said 'initialized' and asks for a draw, the image goes out
    box.live.canvas._handle_message(box.live.canvas, {"type": "initialized"}, [])
    box.live.canvas._handle_message(box.live.canvas, {"type": "draw"}, [])
    assert len(sent) == 1 and sent[0] > 0
