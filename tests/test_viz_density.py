"""The book's images at twice the pixel density, with the text metadata the browser test reads, and
the poster frame of every video."""

import base64
import io
import re

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402
from PIL import Image  # noqa: E402

from scara.errors import ScaraValueError  # noqa: E402
from scara.viz import style  # noqa: E402
from scara.viz.animation import to_html  # noqa: E402
from scara.viz.widgets import figure_png, static_slider  # noqa: E402


def _known_fonts():
    """A figure whose smallest painted text is a 7.5 pt legend, with smaller texts that are not painted."""
    fig, (ax, off) = plt.subplots(1, 2, figsize=(6.0, 3.0), dpi=96)
    ax.plot([0, 1], [0, 1], label="line")
    ax.set_title("title", fontsize=14)
    ax.set_xlabel("x [m]", fontsize=12)
    ax.tick_params(labelsize=9)
    ax.legend(fontsize=7.5)
    ax.annotate("a note", (0.5, 0.5), fontsize=8)
    ax.text(0.1, 0.9, "hidden", fontsize=3, visible=False)
    ax.text(0.1, 0.8, "", fontsize=2)
    off.tick_params(labelsize=4)  # axes drawn without axes: its tick labels are not painted
    off.axis("off")
    off.set_title("panel", fontsize=10)
    return fig


def test_smallest_font_is_the_smallest_painted_text():
    fig = _known_fonts()
    assert style.smallest_font_pt(fig) == 7.5
    fig.axes[0].get_legend().set_visible(False)
    assert style.smallest_font_pt(fig) == 8.0  # the annotation
    fig.axes[0].tick_params(axis="y", labelsize=6.5)
    assert style.smallest_font_pt(fig) == 6.5
    plt.close(fig)


def test_tick_labels_outside_the_limits_do_not_count():
    fig, ax = plt.subplots()
    ax.set_xticks([0.0, 0.5, 1.0, 3.0], ["0", "0.5", "1", "far"])
    ax.set_xlim(0.0, 1.0)
    ax.tick_params(labelsize=9)
    ax.get_xaxis().get_major_ticks()[3].label1.set_fontsize(2.0)
    assert style.smallest_font_pt(fig) == 9.0
    ax.set_xlim(0.0, 3.0)
    assert style.smallest_font_pt(fig) == 2.0
    plt.close(fig)


def test_a_figure_without_text_has_no_smallest_font():
    fig, ax = plt.subplots()
    ax.axis("off")
    assert style.smallest_font_pt(fig) == np.inf
    plt.close(fig)


def _png(data):
    return Image.open(io.BytesIO(data))


def test_figure_png_has_twice_the_pixels_and_its_text_metadata():
    fig = _known_fonts()
    one = io.BytesIO()
    fig.savefig(one, format="png", dpi=96, bbox_inches="tight")
    data = figure_png(fig)
    image = _png(data)
    w1, h1 = _png(one.getvalue()).size
    # tight bounding boxes round to whole pixels at each density: within 2 px of twice the size
    assert abs(image.size[0] - 2 * w1) <= 2 and abs(image.size[1] - 2 * h1) <= 2
    assert style.png_size(data) == image.size
    assert float(image.text[style.MIN_FONT_KEY]) == 7.5
    assert float(image.text[style.DPI_KEY]) == 2 * 96


def test_inline_png_reports_the_css_width():
    fig = _known_fonts()
    b64, meta = style.inline_png(fig)
    image = _png(base64.b64decode(b64))
    assert meta == {"width": image.size[0] / 2}
    assert float(image.text[style.DPI_KEY]) == 2 * fig.dpi
    # the smallest text shown, in CSS px: 7.5 pt at 96 CSS px per inch
    pt, dpi = float(image.text[style.MIN_FONT_KEY]), float(image.text[style.DPI_KEY])
    shown = pt * dpi / 72 * meta["width"] / image.size[0]
    assert shown == pytest.approx(7.5 * 96 / 72)
    plt.close(fig)
    empty = plt.figure()
    assert style.inline_png(empty) is None
    plt.close(empty)


def test_static_slider_frames_are_shown_at_half_their_pixels():
    box = static_slider([1.0, 2.0], lambda v: _known_fonts())
    for image in box.children[1].children:
        width, _ = style.png_size(image.value)
        assert float(image.width) == width / 2
        assert _png(image.value).text[style.MIN_FONT_KEY] == "7.5"


def test_shown_px_is_the_css_size_at_any_density():
    assert style.MIN_TEXT_PX == 11.0
    for pts in (style.FONT, style.SMALL_FONT, style.TICK_FONT):
        assert style.shown_px(pts, style.WIDTH) >= style.MIN_TEXT_PX
    # a 10 pt font in a figure twice the column wide shows at half its size
    assert style.shown_px(10.0, 2 * style.COLUMN_PX / style.DPI) == pytest.approx(10.0 * 96 / 72 / 2)


def _animation(n=6):
    """Frames that fill the axes with a grey level rising from 0.1 to 0.9 (so each frame differs)."""
    fig, ax = plt.subplots(figsize=(3.0, 2.0), dpi=80)
    patch = ax.add_patch(plt.Rectangle((0, 0), 1, 1, color="0.1"))
    ax.set_xlim(0, 1), ax.set_ylim(0, 1)
    ax.set_title("grey", fontsize=10)
    ax.tick_params(labelsize=9)
    levels = np.linspace(0.1, 0.9, n)

    def frame(i):
        patch.set_color(str(levels[i]))
        return (patch,)

    return fig, FuncAnimation(fig, frame, frames=n, blit=False), levels


def _poster_and_video(html):
    poster = re.search(r'poster="data:image/png;base64,([^"]+)"', html).group(1)
    video = re.search(r'src="data:video/mp4;base64,([^"]+)"', html).group(1)
    return _png(base64.b64decode(poster)).convert("RGB"), base64.b64decode(video)


def _last_video_frame(mp4, tmp_path):
    import imageio_ffmpeg

    path = tmp_path / "v.mp4"
    path.write_bytes(mp4)
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    frames = [np.frombuffer(f, np.uint8).reshape(meta["size"][1], meta["size"][0], 3) for f in reader]
    return meta["size"], frames


def test_video_has_the_last_frame_as_its_poster(tmp_path):
    fig, anim, levels = _animation()
    html = to_html(anim, fps=5).data
    poster, mp4 = _poster_and_video(html)
    size, frames = _last_video_frame(mp4, tmp_path)
    assert poster.size == tuple(size), "the poster has the video's pixel size"
    # H.264 at a low bitrate: a few grey levels of error on average, far below the 0.16 (41 levels)
    # between consecutive frames
    diff_last = np.abs(np.asarray(poster, float) - frames[-1]).mean()
    diff_first = np.abs(np.asarray(poster, float) - frames[0]).mean()
    assert diff_last < 6.0 and diff_first > 4 * diff_last
    text = _png(base64.b64decode(re.search(r'base64,([^"]+)"', html).group(1))).text
    assert float(text[style.MIN_FONT_KEY]) == 9.0
    assert float(text[style.DPI_KEY]) == pytest.approx(size[0] / fig.get_figwidth(), rel=0.01)


def test_chosen_poster_frame(tmp_path):
    fig, anim, levels = _animation()
    poster, mp4 = _poster_and_video(to_html(anim, fps=5, poster_frame=0).data)
    _, frames = _last_video_frame(mp4, tmp_path)
    assert np.abs(np.asarray(poster, float) - frames[0]).mean() < 6.0


@pytest.mark.parametrize("bad", [-1, 1.0, True, "0"])
def test_poster_frame_must_be_a_frame_index(bad):
    fig, anim, _ = _animation(3)
    with pytest.raises(ScaraValueError, match="poster_frame"):
        to_html(anim, poster_frame=bad)
    plt.close(fig)


def test_poster_frame_beyond_the_last_frame_is_refused():
    fig, anim, _ = _animation(3)
    with pytest.raises(ScaraValueError, match="poster_frame must be below the number of frames \\(3\\), got 3"):
        to_html(anim, poster_frame=3)
    plt.close(fig)
