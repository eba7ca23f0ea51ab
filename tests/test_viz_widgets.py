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


# --- repainting: blit when the frame is unchanged ----------------------------------------------------


def _two_axes_parts():
    def compute(a):
        t = np.linspace(0.0, 10.0, 501)
        return t, np.sin(a * t), np.cos(a * t) * np.exp(-0.1 * t)

    def draw(fig, result):
        t, y1, y2 = result
        a1, a2 = fig.subplots(2, 1, sharex=True)
        lines = (a1.plot(t, y1, label="sin")[0], a2.plot(t, y2, ls="--", label="decay")[0])
        a1.legend(loc="upper right")
        a1.set(ylim=(-1.2, 1.2), ylabel="y1")
        a2.set(ylim=(-1.2, 1.2), xlabel="t [s]", ylabel="y2")
        a1.set_title("a = ?")
        return lines, a1

    def update(arts, result):
        (l1, l2), a1 = arts
        t, y1, y2 = result
        l1.set_data(t, y1)
        l2.set_data(t, y2)
        a1.set_title(f"a = {y1[10]:.3f}")

    return compute, draw, update


def _browser_draw(box, monkeypatch, sent):
    from ipympl import backend_nbagg

    monkeypatch.setattr(backend_nbagg.Canvas, "send_binary", lambda self, data: sent.append(len(data)))
    canvas = box.live.canvas
    canvas._handle_message(canvas, {"type": "initialized"}, [])
    canvas._handle_message(canvas, {"type": "draw"}, [])


def _pixels(canvas):
    return np.asarray(canvas.get_renderer().buffer_rgba()).copy()


def test_unchanged_frame_blits_and_the_image_matches_a_full_draw(monkeypatch):
    """Same limits: the repaint restores the saved frame and redraws the curves and title over it, and
    sends one image at once. The image equals a conventional full draw of the same figure, except where
    a curve crosses the frame (it is now drawn over the spines and ticks instead of under them)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    compute, draw, update = _two_axes_parts()
    controls = {"a": widgets.FloatSlider(1.0, min=0.5, max=3.0)}
    box = live_figure(compute, draw, update, controls, threaded=False, figsize=(6.0, 4.0))
    sent = []
    _browser_draw(box, monkeypatch, sent)
    live = box.live
    assert live.blitter.enabled and len(sent) == 1
    box.controls["a"].value = 2.5
    assert live.blitter.blits == 1 and live.blitter.full_draws == 0 and len(sent) == 2
    blitted = _pixels(live.canvas)

    ref = Figure(figsize=(6.0, 4.0), dpi=style.LIVE_DPI)
    FigureCanvasAgg(ref)
    ref_arts = draw(ref, compute(1.0))
    update(ref_arts, compute(2.5))
    for ax, live_ax in zip(ref.axes, box.figure.axes):
        ax.set_position(live_ax.get_position())
    ref.canvas.draw()
    full = np.asarray(ref.canvas.buffer_rgba())
    assert blitted.shape == full.shape
    differ = np.any(blitted != full, axis=2)
    frame = np.zeros_like(differ)  # within 6 px of a spine (ticks are 3.5 pt = 4.7 px long)
    h = differ.shape[0]
    for ax in box.figure.axes:
        x0, y0, x1, y1 = np.round(ax.bbox.extents).astype(int)
        for x in (x0, x1):
            frame[h - y1 - 6:h - y0 + 6, max(x - 6, 0):x + 6] = True
        for y in (y0, y1):
            frame[max(h - y - 6, 0):h - y + 6, x0 - 6:x1 + 6] = True
    assert not np.any(differ & ~frame), f"{np.sum(differ & ~frame)} pixels away from the frame differ"
    # and a blit of different data did change the image
    box.controls["a"].value = 1.5
    assert np.any(_pixels(live.canvas) != blitted)


def test_changed_limits_redraw_in_full_and_new_artists_are_marked(monkeypatch):
    compute, draw, update = _two_axes_parts()

    def update_scaled(arts, result):
        update(arts, result)
        arts[1].set_ylim(-2.0, 2.0) if result[1][10] > 0.15 else None

    controls = {"a": widgets.FloatSlider(1.0, min=0.1, max=3.0)}
    box = live_figure(compute, draw, update_scaled, controls, threaded=False)
    sent = []
    _browser_draw(box, monkeypatch, sent)
    blitter = box.live.blitter
    box.controls["a"].value = 2.0  # y1[10] = sin(0.4) > 0.15: new limits
    assert blitter.full_draws == 1 and blitter.blits == 0
    box.live.canvas._handle_message(box.live.canvas, {"type": "draw"}, [])  # the browser's request
    box.controls["a"].value = 2.5  # same limits again: blit
    assert blitter.blits == 1
    ax = box.figure.axes[1]
    before = _pixels(box.live.canvas)
    ax.axhline(0.0, color="red")  # an artist added by an update: marked, and blitted with the others
    assert box.live.refresh() and blitter.blits == 2 and ax.lines[-1].get_animated()
    assert np.sum(np.any(_pixels(box.live.canvas) != before, axis=2)) > 100  # the new line is drawn
    ax.axhline(0.5)  # an artist added and drawn with no refresh (a timer's draw_idle): seen on the draw
    box.live.canvas._handle_message(box.live.canvas, {"type": "draw"}, [])
    assert ax.lines[-1].get_animated() and blitter._background is None
    box.live.canvas._handle_message(box.live.canvas, {"type": "draw"}, [])  # the draw it asked for
    assert box.live.refresh()


def test_a_repaint_from_another_thread_waits_for_the_one_in_progress(monkeypatch):
    """Widget messages and their timers run on a kernel subshell's thread, other repaints on the main
    thread: a blit and a full draw of the canvas each hold the blitter's lock, so that one never restores
    the background between the other's restore and draw (which painted the changing artists twice)."""
    compute, draw, update = _two_axes_parts()
    box = live_figure(compute, draw, update, {"a": widgets.FloatSlider(1.0, min=0.5, max=3.0)}, threaded=False)
    _browser_draw(box, monkeypatch, [])
    live = box.live
    done = {}

    def in_thread(name, call):
        t = threading.Thread(target=lambda: done.setdefault(name, call()))
        t.start()
        return t

    with live.blitter.lock:  # a repaint in progress on this thread
        threads = [in_thread("blit", live.refresh), in_thread("draw", live.canvas.draw)]
        time.sleep(0.3)
        assert not done, f"{sorted(done)} ran while another repaint held the canvas"
    for t in threads:
        t.join(5.0)
    assert sorted(done) == ["blit", "draw"] and done["blit"] is True


def test_three_d_figures_are_always_drawn_in_full():
    def draw(fig, result):
        ax = fig.add_subplot(projection="3d")
        return ax.plot(*result)[0]

    def update(line, result):
        line.set_data_3d(*result)

    compute = lambda a: (np.linspace(0, 1, 5), a * np.ones(5), np.zeros(5))  # noqa: E731
    box = live_figure(compute, draw, update, {"a": widgets.FloatSlider(1.0)}, threaded=False)
    assert not box.live.blitter.enabled
    box.controls["a"].value = 0.5
    assert box.live.blitter.full_draws == 1 and not box.figure.axes[0].lines[0].get_animated()


def test_steady_limits_keep_a_view_that_still_fits():
    from matplotlib.figure import Figure

    from scara.viz.blitting import steady_limits

    ax = Figure().add_subplot()
    assert steady_limits(ax, 2.0, 4.0)  # (0, 1) does not hold the data
    np.testing.assert_allclose(ax.get_ylim(), (1.9, 4.1))
    assert not steady_limits(ax, 2.2, 3.9)  # fits, unused ends 0.3 and 0.2 of 2.2: kept
    assert steady_limits(ax, 2.2, 3.0)  # 1.1 of 2.2 unused at the top: shrinks
    np.testing.assert_allclose(ax.get_ylim(), (2.16, 3.04))
    assert steady_limits(ax, 2.0, 3.0)  # below the view: grows
    ax.set_yscale("log")
    assert steady_limits(ax, 1e-12, 1e-2)
    np.testing.assert_allclose(np.log10(ax.get_ylim()), (-12.5, -1.5))
    assert not steady_limits(ax, 1e-12, 1e-4)  # 2.5 of 11 decades unused at the top: kept
    assert steady_limits(ax, 1e-12, 1e-6)  # 4.5 decades unused: shrinks
    assert steady_limits(ax, 0.5, 0.5, axis="x")  # a constant on (0, 1): the view closes in, pad 0.05
    np.testing.assert_allclose(ax.get_xlim(), (0.45, 0.55))


@pytest.mark.parametrize("lo, hi, log", [(2.0, 1.0, False), (float("nan"), 1.0, False), (0.0, 1.0, True),
                                         (1.0, float("inf"), False)])
def test_steady_limits_refuses_a_range_it_cannot_show(lo, hi, log):
    from matplotlib.figure import Figure

    from scara.viz.blitting import steady_limits

    ax = Figure().add_subplot()
    if log:
        ax.set_yscale("log")
    with pytest.raises(ScaraValueError, match="lo, hi"):
        steady_limits(ax, lo, hi)
    with pytest.raises(ScaraValueError, match="axis"):
        steady_limits(ax, 1.0, 2.0, axis="z")
