"""The force chapter's figures draw the results they are given; the drag figure follows (fake) mouse events."""

import matplotlib

matplotlib.use("Agg")

from types import SimpleNamespace  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from scara.experiments import interaction as fc  # noqa: E402
from scara.viz import drag as vd  # noqa: E402
from scara.viz import force as vf  # noqa: E402
from scara.viz import impedance as vi  # noqa: E402


@pytest.fixture(scope="module")
def runs():
    return fc.impedance_control(duration=1.0), fc.force_control("velocity", duration=1.0)


def test_force_plots_show_the_results(runs):
    imp, vel = runs
    fig = vi.plot_contact_force(imp, tlim=(0, 0.5), prediction=(imp.t, imp.t * 0))
    line = fig.axes[0].lines[0]
    assert np.array_equal(line.get_ydata(), np.linalg.norm(imp.extras["f_e"], axis=1))
    peak = np.linalg.norm(imp.extras["f_e"][imp.t <= 0.5], axis=1).max()
    assert fig.axes[0].get_ylim()[1] == pytest.approx(1.1 * peak)
    fig = vf.plot_force_tracking([vel], labels=["velocity"], predictions=[(vel.t, vel.t)])
    ys = [ln.get_ydata() for ln in fig.axes[0].lines]
    assert any(np.array_equal(y, vel.extras["f_e"][:, 2]) for y in ys)
    fig = vf.plot_free_directions(vel)
    assert np.array_equal(fig.axes[0].lines[1].get_ydata(), vel.x[:, 0])


def test_drag_figure_follows_fake_mouse_events():
    live = vd.TipDragFigure()
    rest = live.drag.tip.copy()
    ax = live._ax
    press = SimpleNamespace(inaxes=ax, xdata=0.8, ydata=0.4)
    live._press(press)
    for _ in range(60):  # the timer's ticks, run by hand
        live._tick()
    assert live.drag.target[:2] == pytest.approx([0.8, 0.4])
    assert np.linalg.norm(live.drag.tip[:2] - rest[:2]) > 0.05
    assert "hand x = 0.800 m" in live.tip_text.value
    live._motion(SimpleNamespace(inaxes=ax, xdata=0.7, ydata=0.3))
    live._release(None)
    for _ in range(200):
        live._tick()
    assert live.drag.target is None and "released" in live.tip_text.value
    assert live.drag.tip[:2] == pytest.approx(rest[:2], abs=2e-3)
    # a slider change reaches the simulation
    live.live.controls["K_P"].value = 300.0
    assert live.drag.gains.K_P == pytest.approx(300.0)
