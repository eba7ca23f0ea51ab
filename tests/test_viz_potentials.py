"""The potentials chapter's figures and widgets build, and the chase follows a goal moved by mouse events."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.backend_bases import MouseEvent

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
    assert box.live.runs == before + 1 and "stopped at" in box.message.value


def test_chase_live_goal_follows_the_mouse_and_the_robot_the_goal():
    box = vp.chase_live()
    try:
        arts, canvas = box.live.artists, box.figure.canvas
        canvas.draw()

        def event(name, xy, button=1):
            x, y = arts["ax"].transData.transform(xy)
            canvas.callbacks.process(name, MouseEvent(name, canvas, x, y, button=button))

        event("motion_notify_event", (0.0, 0.0), None)  # no button down: ignored
        assert box.state["goal"] == (0.3, 0.6) and not box.state["running"]
        event("button_press_event", (0.5, -0.5))
        event("motion_notify_event", (0.4, -0.3), None)
        event("button_release_event", (0.4, -0.3))
        event("motion_notify_event", (-0.5, 0.5), None)  # released: ignored
        assert box.state["goal"] == pytest.approx((0.4, -0.3)) and box.state["running"]
        box.controls["damping"].value = 40.0  # restarts the chase with damping, where the robot is
        tick = box.timer.callbacks[0][0]
        for _ in range(150):  # 6 s of simulated time
            tick()
        x = arts["robot"]["ee"].get_xydata()[-1]
        assert np.hypot(x[0] - 0.4, x[1] + 0.3) < 0.01
        assert "m apart; t = 6.00 s" in box.message.value
    finally:
        box.timer.stop()
