"""Blits reach the browser whole: an image the browser drops (a newer one arrived while it was decoding) leaves
no ghost once the next one is painted. The browser is modelled as ipympl 0.10's front end paints: a ``full``
image replaces the canvas, a ``diff`` image is painted over it (its transparent pixels keep what was there)."""

import io

import matplotlib

matplotlib.use("Agg")

import ipywidgets as widgets  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from scara.viz.widgets import live_figure  # noqa: E402


def _parts():
    def compute(a):
        t = np.linspace(0.0, 10.0, 501)
        return t, np.sin(a * t)

    def draw(fig, result):
        ax = fig.add_subplot()
        (line,) = ax.plot(*result, lw=2.0)
        ax.set(ylim=(-1.2, 1.2), xlabel="t [s]", ylabel="y")
        ax.set_title("a = ?")
        return line, ax

    def update(arts, result):
        line, ax = arts
        line.set_data(*result)
        ax.set_title(f"a = {result[1][10]:.3f}")

    return compute, draw, update


class _Browser:
    """What the page shows: every image the kernel sends is painted, except those :attr:`drop` names."""

    def __init__(self):
        self.shown = None
        self.sent = []
        self.drop = set()

    def receive(self, mode, data):
        self.sent.append(mode)
        if len(self.sent) - 1 in self.drop:
            return
        img = np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))
        if mode == "full" or self.shown is None:
            self.shown = img.copy()
        else:
            painted = img[..., 3] != 0  # a diff image is transparent where nothing changed
            self.shown[painted] = img[painted]


@pytest.fixture()
def page(monkeypatch):
    from ipympl import backend_nbagg

    browser = _Browser()
    monkeypatch.setattr(backend_nbagg.Canvas, "send_binary",
                        lambda self, data: browser.receive(self._current_image_mode, data))
    compute, draw, update = _parts()
    box = live_figure(compute, draw, update, {"a": widgets.FloatSlider(1.0, min=0.5, max=3.0)}, threaded=False,
                      figsize=(5.0, 3.0))
    canvas = box.live.canvas
    canvas._handle_message(canvas, {"type": "initialized"}, [])
    canvas._handle_message(canvas, {"type": "draw"}, [])  # the browser's first request: a full draw
    return box, browser


def _kernel_pixels(box):
    return np.asarray(box.live.canvas.get_renderer().buffer_rgba())


def test_a_dropped_blit_leaves_no_ghost(page):
    box, browser = page
    assert browser.sent == ["full"]
    box.controls["a"].value = 2.5
    browser.drop = {2}  # the next image is lost: the one after it arrived before it was decoded
    box.controls["a"].value = 1.5
    box.controls["a"].value = 2.0
    assert box.live.blitter.blits == 3 and len(browser.sent) == 4
    ghosts = np.any(browser.shown != _kernel_pixels(box), axis=2)
    assert not ghosts.any(), f"{ghosts.sum()} pixels still show the lost image's predecessor"  # lossless PNG
    assert browser.sent == ["full"] * 4  # every blit whole, never a difference image


def test_a_full_draw_after_a_dropped_image_repaints_everything(page):
    box, browser = page
    browser.drop = {1}
    box.controls["a"].value = 2.5  # lost
    canvas = box.live.canvas
    canvas._handle_message(canvas, {"type": "draw"}, [])  # e.g. the browser's request after a resize
    ghosts = np.any(browser.shown != _kernel_pixels(box), axis=2)
    assert not ghosts.any(), f"{ghosts.sum()} pixels still show the image before the lost one"
    assert browser.sent[-1] == "full"
