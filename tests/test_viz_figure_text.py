"""Figure text is legible at the width the figure is shown: no text under about 9 px on the page.

The book's content column is 688 px wide; a figure of ``w`` inches at ``dpi`` is drawn ``w * dpi`` px
wide and shown at ``min(w * dpi, 688)`` px, so a font of ``s`` points appears at
``s * dpi / 72 * min(1, 688 / (w * dpi))`` px. Each figure function listed in ``FIGURES`` is called
with its defaults and every visible text of the figure (titles, labels, tick labels, annotations) is
measured that way.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import pytest
from matplotlib.text import Text

from scara import Scara
from scara.viz import schematic

COLUMN_PX = 688
MIN_TEXT_PX = 9.0

FIGURES = {
    "robot_schematic": lambda: schematic.robot_schematic(Scara()),
}
"""Figure functions checked here, by name; each returns a matplotlib figure."""


def shown_font_px(fig, fontsize_pt):
    width_px = fig.get_figwidth() * fig.dpi
    return fontsize_pt * fig.dpi / 72.0 * min(1.0, COLUMN_PX / width_px)


def small_texts(fig):
    """(number of visible texts, sorted list of (text, px) of those under MIN_TEXT_PX)."""
    fig.canvas.draw()
    texts = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    small = {
        (t.get_text(), round(shown_font_px(fig, t.get_fontsize()), 1))
        for t in texts
        if shown_font_px(fig, t.get_fontsize()) < MIN_TEXT_PX
    }
    return len(texts), sorted(small)


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_no_text_under_9_px_at_the_shown_width(name):
    fig = FIGURES[name]()
    try:
        n_texts, small = small_texts(fig)
        assert n_texts > 0, f"{name} draws no text"
        assert not small, f"{name}: texts under {MIN_TEXT_PX} px at the shown width: {small}"
    finally:
        plt.close(fig)


def test_schematic_size_is_the_documented_one():
    fig = schematic.robot_schematic(Scara())
    try:
        assert tuple(fig.get_size_inches()) == pytest.approx(schematic.FIGSIZE)
        assert fig.dpi == schematic.DPI
        # at the documented size, the smallest font the module promises is legible
        assert shown_font_px(fig, schematic.MIN_FONT_PT) >= MIN_TEXT_PX
    finally:
        plt.close(fig)


def test_the_measure_catches_small_text():
    """The check can fail: a 7 pt label on a 10 in figure at 100 dpi is 6.7 px at 688 px."""
    fig, ax = plt.subplots(figsize=(10, 3), dpi=100)
    try:
        ax.set_xlabel("time, s", fontsize=12)
        ax.set_title("tiny", fontsize=7)
        ax.tick_params(labelsize=12)
        assert small_texts(fig)[1] == [("tiny", 6.7)]
    finally:
        plt.close(fig)
