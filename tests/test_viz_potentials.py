"""The potentials chapter's figures and widgets build (the chase: ``tests/test_viz_chase.py``)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from scara.experiments import potentials as ep
from scara.viz import potentials as vp


@pytest.fixture(scope="module")
def run():
    return ep.potential_field(**ep.SLALOMS[0])


def test_run_and_energy_figures(run):
    fig = vp.plot_run(run)
    top = fig.axes[0]
    assert len(fig.axes) == 3 and "goal reached" in top.get_title()
    paths = [line for line in top.lines if len(line.get_xydata()) == len(run.t)]
    assert len(paths) == 1 and np.allclose(paths[0].get_xydata(), run.x[:, :2])
    fig = vp.plot_energy(ep.potential_field(damping=0.0, stop=False, duration=1.0))
    assert [a.get_ylabel() for a in fig.axes] == ["energy [J]", "E - E(0) [J]"]


def test_animation_is_a_small_inline_video(run):
    html = vp.animate_run(run, seconds=0.5, fps=4).data
    assert html.startswith("<video") and "data:video/mp4;base64," in html and len(html) < 200_000


def test_field_live_reruns_on_a_slider():
    box = vp.field_live()
    assert "scara-live" in box._dom_classes and "goal reached" in box.message.value
    before = box.live.runs
    box.controls["goal_height"].value = 60.0
    assert box.live.runs == before + 1 and "goal reached" in box.message.value
    box.controls["damping"].value = 0.0  # the undamped robot swings past the goal until the time runs out
    assert "goal not reached" in box.message.value and "time ran out" in box.message.value


def test_animation_has_a_legend_a_colour_bar_and_a_scale_bar(run, monkeypatch):
    import scara.viz.animation as va

    seen = {}

    def capture(anim, fps=20, bitrate=600, fig=None):
        anim._draw_was_started = True  # not encoded: the figure is what is checked
        seen["fig"] = anim._fig
        anim._fig.canvas.draw()

    monkeypatch.setattr(va, "to_html", capture)
    vp.animate_run(run)
    fig = seen["fig"]
    r = fig.canvas.get_renderer()
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["end-effector", "goal", "obstacle"]
    bar = [a for a in fig.axes if a.get_ylabel() == "U [J]"]
    assert len(bar) == 1  # the colour of the field means U, in J
    view = fig.axes[0]
    assert any(t.get_text() == "0.5 m" for t in view.texts)
    for artist in [fig.legends[0], bar[0].yaxis.label]:
        box = artist.get_window_extent(r)
        assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1 and not box.overlaps(view.get_window_extent(r))
    # every text of the key at 10 pt: 11 px at the video's 80 dpi
    assert all(t.get_fontsize() >= 10.0 for t in fig.legends[0].get_texts())
