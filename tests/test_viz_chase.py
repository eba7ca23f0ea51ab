"""The chase of the potentials chapter follows a goal moved by mouse events."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.backend_bases import MouseEvent

from scara.viz import chase as vc


def test_chase_live_goal_follows_the_mouse_and_the_robot_the_goal():
    box = vc.chase_live()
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


def test_chase_animation_is_a_small_inline_video():
    from scara.experiments.potentials import scripted_chase

    record = scripted_chase(laps=0.1)  # 1 s, 25 frames
    html = vc.chase_animation(record, fps=25).data
    assert html.startswith("<video") and "data:video/mp4;base64," in html
    assert len(html) < 200_000
