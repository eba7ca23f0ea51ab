"""The force chapter's figures draw the results they are given; the drag figure follows (fake) mouse events."""

import matplotlib

matplotlib.use("Agg")

from types import SimpleNamespace  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from scara.errors import ScaraValueError  # noqa: E402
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


class _Clock:
    """A stand-in for ``time.monotonic`` that moves on by the timer's period at every reading."""

    def __init__(self, step):
        self.now, self.step = 0.0, step

    def monotonic(self):
        self.now += self.step
        return self.now


def test_drag_figure_follows_fake_mouse_events(monkeypatch):
    live = vd.TipDragFigure()
    monkeypatch.setattr(vd, "time", _Clock(live.interval))  # every tick simulates one timer period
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


def _hold(live, hand, seconds, monkeypatch):
    monkeypatch.setattr(vd, "time", _Clock(live.interval))
    live._press(SimpleNamespace(inaxes=live._ax, xdata=hand[0], ydata=hand[1]))
    for _ in range(int(round(seconds / live.interval))):
        live._tick()


@pytest.mark.parametrize("max_force", [300.0, 150.0])
def test_drag_figure_settles_where_the_springs_balance_under_its_cap(max_force, monkeypatch):
    live = vd.TipDragFigure(max_force=max_force)
    drag = live.drag
    rest = drag.rest[:2]
    hand = rest + [-0.2, -0.2]  # 28 cm from rest: band force 2/3 kN/m x 0.283 m = 189 N when settled
    # omega_n = sqrt(3000 / 10) rad/s, zeta = 0.43: the transient decays as exp(-7.5 t), gone after 5 s
    _hold(live, hand, 5.0, monkeypatch)
    K_s, K_P = drag.spring, drag.gains.K_P
    pull = K_s * K_P / (K_s + K_P) * np.linalg.norm(hand - rest)
    if pull < max_force:
        expected = (K_s * hand + K_P * rest) / (K_s + K_P)
    else:  # the band pulls with its cap: K_P |tip - rest| = max_force along the line to the hand
        expected = rest + max_force / K_P * (hand - rest) / np.linalg.norm(hand - rest)
    assert drag.tip[:2] == pytest.approx(expected, abs=1e-3)
    assert live.band_force == pytest.approx(min(pull, max_force), rel=1e-2)
    assert ("(at its cap)" in live.tip_text.value) == (pull >= max_force)


def test_drag_figure_says_a_diverged_simulation_and_goes_back_to_rest(monkeypatch):
    live = vd.TipDragFigure()
    live.live.controls["M_d"].value = 1.0
    live.live.controls["K_D"].value = 3000.0  # K_D / M_d = 3000 1/s: unstable with the 1 ms step
    rest = live.drag.tip.copy()
    monkeypatch.setattr(vd, "time", _Clock(live.interval))
    live._press(SimpleNamespace(inaxes=live._ax, xdata=0.3, ydata=0.2))
    for _ in range(10):  # it diverges within the first 10 ms
        if "diverged" in live.live.message.value:
            break
        live._tick()
    assert "diverged" in live.live.message.value
    assert live.drag.t == 0.0 and live._held is None
    assert live.drag.tip == pytest.approx(rest)


def test_drag_figure_text_fits_beside_the_top_view_and_the_figure_takes_the_column():
    """The gains' text sits in its own column, inside the figure and clear of the top view (inside the top view
    it ran past the axes), and the figure is the column's width, the top view half of it or more."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from scara.viz import style

    live = vd.TipDragFigure()
    fig = live.live.figure
    assert fig.get_figwidth() == pytest.approx(style.WIDTH)
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    text = live._gains.get_window_extent(fig.canvas.get_renderer())
    view = live._ax.get_window_extent()
    assert view.width >= 0.5 * fig.bbox.width
    assert text.x0 >= view.x1 and text.x1 <= fig.bbox.x1 and text.y0 >= fig.bbox.y0 and text.y1 <= fig.bbox.y1
    assert "K_P = 1000 N/m" in live._gains.get_text()


def test_a_drag_over_the_text_column_does_not_move_the_hand(monkeypatch):
    live = vd.TipDragFigure()
    monkeypatch.setattr(vd, "time", _Clock(live.interval))
    live._press(SimpleNamespace(inaxes=live._ax, xdata=0.8, ydata=0.4))
    side = [a for a in live.live.figure.axes if a is not live._ax][0]
    live._motion(SimpleNamespace(inaxes=side, xdata=0.1, ydata=0.9))  # the text column's own coordinates
    assert live._held == (0.8, 0.4)


def test_force_tracking_difference_panel_shows_the_later_run_minus_the_first():
    from scara.sim import SimResult

    t = np.linspace(0.0, 1.0, 11)

    def run(fz):
        f = np.zeros((11, 3))
        f[:, 2] = fz
        z = np.zeros((11, 4))
        return SimResult(t=t.copy(), q=z, qd=z, tau=z, x=z, x_d=z, q_d=z, h=np.zeros((11, 6)), extras={"f_e": f},
                         controller="parallel", status="ok", dt=0.1)

    a, b = run(40.0 + 0.0 * t), run(40.0 + 0.5 * t)
    fig = vf.plot_force_tracking([a, b], labels=["a", "b"], difference=True)
    ax, ad = fig.axes
    assert ad.lines[0].get_ydata() == pytest.approx(0.5 * t)  # b - a, N, on its own axis
    assert "[N]" in ad.get_ylabel() and ad.get_xlabel() == "t [s]"
    with pytest.raises(ScaraValueError, match="two runs"):
        vf.plot_force_tracking([a], difference=True)
    short = run(40.0)
    short.t[:] = t * 2
    with pytest.raises(ScaraValueError, match="same times"):
        vf.plot_force_tracking([a, short], difference=True)


def test_drag_video_legend_is_beside_the_top_view_and_names_every_line(monkeypatch):
    import scara.viz.animation as va

    seen = {}

    def capture(anim, fps=20, fig=None):
        anim._draw_was_started = True  # not encoded: the figure is what is checked
        fig.canvas.draw()
        seen["fig"] = fig
        return None

    monkeypatch.setattr(va, "to_html", capture)
    record = fc.recorded_drag()
    vd.drag_animation(record, fc.TipDrag().rest)
    ax = seen["fig"].axes[0]
    legend = ax.get_legend()
    box, view = legend.get_window_extent(), ax.get_window_extent()
    assert box.x0 >= view.x1 and box.x1 <= seen["fig"].bbox.x1  # over no part of the arm's workspace
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels == ["rest pose", "tip", "band (spring)", "hand"]


def test_impedance_video_robot_panel_is_the_larger_and_every_line_is_named(monkeypatch):
    import scara.viz.animation as va

    seen = {}

    def capture(anim, fps=20, fig=None):
        anim._draw_was_started = True  # not encoded: the figure is what is checked
        seen["fig"] = fig

    monkeypatch.setattr(va, "to_html", capture)
    vi.impedance_animation(fc.impedance_control(duration=1.0), fc.make_plane(), every=0.5)
    robot, force = seen["fig"].axes[:2]
    # the 3-D panel keeps its box's aspect: height-bound, it is as wide as the force's and over half as tall
    assert robot.name == "3d" and robot.get_position().width > force.get_position().width
    assert robot.get_position().height > 0.55
    assert [t.get_text() for t in robot.get_legend().get_texts()] == ["path $x_d$"]
    assert [t.get_text() for t in force.get_legend().get_texts()] == ["the whole run", "up to now"]
