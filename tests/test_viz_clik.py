"""The CLIK and redundancy figures draw what they claim (Agg backend, short runs)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from scara import Scara, clik, experiments  # noqa: E402
from scara.viz import clik as vc  # noqa: E402
from scara.viz import redundancy as vr  # noqa: E402
from scara.viz import style  # noqa: E402
from scara.viz import timeseries as vts  # noqa: E402


@pytest.fixture(scope="module")
def runs():
    return experiments.clik("inverse", duration=1.0), experiments.clik("transpose", duration=1.0)


def test_position_error_line_is_the_results_error(runs):
    fig = vts.plot_errors(list(runs), log=True)
    lines = fig.axes[0].get_lines()
    for line, r in zip(lines, runs):
        np.testing.assert_array_equal(line.get_xdata(), r.t)
        np.testing.assert_array_equal(line.get_ydata(), r.position_error)
    assert fig.axes[0].get_yscale() == "log"
    plt.close(fig)


def test_orientation_and_per_axis_errors(runs):
    fig = vts.plot_errors(list(runs), kind="orientation", log=False)
    np.testing.assert_array_equal(fig.axes[0].get_lines()[1].get_ydata(), runs[1].orientation_error)
    plt.close(fig)
    fig = vts.plot_errors(list(runs), per_axis=True, log=False)
    assert len(fig.axes) == 3
    np.testing.assert_array_equal(fig.axes[2].get_lines()[0].get_ydata(), runs[0].e[:, 2])
    plt.close(fig)


def test_path_overlay_draws_desired_then_actual(runs):
    fig = vts.plot_path(runs[1])
    top, height = fig.axes
    np.testing.assert_array_equal(top.get_lines()[0].get_xdata(), runs[1].x_d[:, 0])
    np.testing.assert_array_equal(top.get_lines()[1].get_ydata(), runs[1].x[:, 1])
    np.testing.assert_array_equal(height.get_lines()[1].get_ydata(), runs[1].x[:, 2])
    plt.close(fig)


def test_path_error_panel_draws_the_distance_in_mm(runs):
    fig = vts.plot_path(list(runs), error_panel=True)
    top, height, err = fig.axes
    assert err.get_yscale() == "log" and "[mm]" in err.get_ylabel()
    for line, r in zip(err.get_lines(), runs):
        np.testing.assert_allclose(line.get_ydata(), 1e3 * np.linalg.norm((r.x_d - r.x)[:, :3], axis=1))
    assert [ln.get_color() for ln in err.get_lines()] == [ln.get_color() for ln in height.get_lines()[1:]]
    plt.close(fig)


def test_pole_plot_gives_each_system_its_own_marker_and_the_colours_asked():
    from matplotlib.colors import same_color

    systems = [clik.error_system("inverse", K=100.0), clik.error_system("inverse", K=1900.0, dt=1e-3),
               clik.error_system("inverse", K=2100.0, dt=1e-3), clik.error_system("second_order", K_P=2500.0,
                                                                                  K_D=20.0)]
    fig = vts.plot_poles(systems, labels=list("abcd"))
    lines = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_label() in "abcd"]
    assert len({ln.get_marker() for ln in lines}) == 4 and len({ln.get_color() for ln in lines}) == 4
    plt.close(fig)
    blue = style.METHOD_COLORS["inverse"]
    fig = vts.plot_poles(systems, labels=list("abcd"), colors=[blue] * 4, markers=["o", "s", "D", "x"])
    lines = {ln.get_label(): ln for ax in fig.axes for ln in ax.get_lines()}
    assert all(same_color(lines[k].get_color(), blue) for k in "abcd")
    assert [lines[k].get_marker() for k in "abcd"] == ["o", "s", "D", "x"]
    plt.close(fig)


def test_pole_plot_points_are_the_systems_poles():
    cont = clik.error_system("second_order", K_P=2500.0, K_D=20.0)
    disc = clik.error_system("second_order", K_P=2500.0, K_D=20.0, dt=1e-3)
    fig = vts.plot_poles([cont, disc], labels=["c", "d"])
    s_ax, z_ax = fig.axes
    pts = [ln for ln in s_ax.get_lines() if ln.get_label() == "c"][0]
    np.testing.assert_allclose(pts.get_xdata() + 1j * pts.get_ydata(), cont.poles())
    pts = [ln for ln in z_ax.get_lines() if ln.get_label() == "d"][0]
    np.testing.assert_allclose(pts.get_xdata() + 1j * pts.get_ydata(), disc.poles())
    circle = z_ax.get_lines()[0]
    np.testing.assert_allclose(np.hypot(circle.get_xdata(), circle.get_ydata()), 1.0)
    plt.close(fig)


def test_error_prediction_and_overshoot():
    r = experiments.clik("second_order", K_P=2500.0, K_D=20.0, duration=0.7)
    fig = vc.plot_error_prediction(r, axis=0, tmax=0.6)
    sim, cont, disc = fig.axes[0].get_lines()[:3]
    np.testing.assert_array_equal(sim.get_ydata(), r.e[:601, 0])
    assert abs(cont.get_ydata()[0] - r.e[0, 0]) < 1e-15
    np.testing.assert_allclose(disc.get_ydata(), r.e[:601, 0], atol=2e-5)  # the Euler map is the simulation, linearised
    plt.close(fig)
    o = clik.overshoot_comparison(r)
    assert o["predicted"] == pytest.approx(np.exp(-0.2 * np.pi / np.sqrt(1 - 0.04)))
    assert abs(o["relative_difference"]) < 0.1
    assert o["discrete"] == pytest.approx(o["simulated"], rel=1e-3)


def test_singular_value_ratio_and_joints():
    r = experiments.redundancy(duration=1.0)
    fig = vr.plot_singular_value_ratio(r)
    np.testing.assert_array_equal(fig.axes[0].get_lines()[0].get_ydata(), Scara().singular_value_ratio(r.q, "xyz"))
    plt.close(fig)
    w = experiments.redundancy(k_c=1.0, theta4_pref=0.5, duration=1.0)
    fig = vts.plot_joints([r, w])
    assert len(fig.axes) == 4
    np.testing.assert_array_equal(fig.axes[3].get_lines()[1].get_ydata(), w.q[:, 3])
    plt.close(fig)


def test_diverged_partial_result_is_marked():
    with pytest.raises(clik.SimulationDiverged) as info:
        experiments.clik("transpose", K=700.0, duration=1.0, check=False)
    fig = vts.plot_errors(info.value.result)
    assert fig.axes[0].get_lines()[-1].get_xdata()[0] == pytest.approx(info.value.time)
    plt.close(fig)


def test_verdict_before_the_run():
    assert experiments.clik_verdict("transpose", K=500.0).stable
    assert not experiments.clik_verdict("transpose", K=700.0).stable
    assert not experiments.clik_verdict("inverse", K=2100.0).stable
    lam = clik.transpose_gain_eigenvalue(Scara(), experiments.reference()[1], np.ones(4), 4)
    assert experiments.transpose_gain_bound() == pytest.approx(2.0 / (1e-3 * lam))


def test_static_slider_has_one_image_per_value_and_a_jslink(monkeypatch):
    import ipywidgets as widgets

    calls = []
    real = widgets.jslink
    monkeypatch.setattr(widgets, "jslink", lambda a, b: calls.append((a, b)) or real(a, b))
    zetas = (0.2, 1.0, 1.5)
    box = vc.damping_slider(zetas, tmax=0.2)
    slider, stack = box.children
    assert len(stack.children) == len(zetas) == len(slider.options)
    assert all(isinstance(im, widgets.Image) and im.value[:4] == b"\x89PNG" for im in stack.children)
    assert calls == [((slider, "index"), (stack, "selected_index"))]


def test_clik_live_disables_the_gains_of_other_methods_and_draws_the_run():
    box = vc.clik_live(duration=1.0)
    c = box.controls
    assert c["K"].disabled is False and c["zeta"].disabled and c["omega_n"].disabled
    c["method"].value = "second_order"
    assert c["K"].disabled and not c["zeta"].disabled
    c["zeta"].value = 0.5
    run = experiments.clik("second_order", K_P=2500.0, K_D=50.0, duration=1.0)
    arts = box.live.artists
    np.testing.assert_allclose(arts["pos"].get_ydata(), np.maximum(run.position_error, 1e-12))
    assert "stable" in box.message.value
    c["method"].value = "transpose"
    c["K"].value = 1000.0  # beyond the bound: the partial run and the time it diverged
    assert "diverged at t" in box.message.value and "unstable" in box.message.value
    assert arts["end"][0].get_visible()


def test_redundancy_live_updates_the_wrist_angle():
    box = vr.redundancy_live(k_0=0.0, k_c=0.0, duration=1.0)
    assert box.controls["theta4_pref"].disabled  # k_c = 0: the preferred angle does not matter
    box.controls["k_c"].value = 2.0
    assert not box.controls["theta4_pref"].disabled
    run = experiments.redundancy(k_c=2.0, theta4_pref=0.5, duration=1.0)
    np.testing.assert_allclose(box.live.artists["q4"].get_ydata(), run.q[:, 3])


def test_round_off_floor_clips_and_marks(runs):
    fig = vts.plot_errors(list(runs), kind="orientation", floor=1e-12)
    ax = fig.axes[0]
    inverse = ax.get_lines()[0]
    np.testing.assert_array_equal(inverse.get_ydata(), np.maximum(np.abs(runs[0].orientation_error), 1e-12))
    assert ax.get_ylim()[0] < 1e-12 and any(np.allclose(ln.get_ydata(), 1e-12) for ln in ax.get_lines()[2:])
    plt.close(fig)


def test_second_order_panels_are_position_and_orientation():
    r = experiments.clik("second_order", K_P=2500.0, K_D=20.0, duration=0.7)
    fig = vc.plot_second_order_errors(r, tmax=0.6)
    a, b = fig.axes
    for ax, axis in ((a, 0), (b, 3)):
        t, e, yc, yd = clik.error_responses(r, axis, 0.6)
        sim, cont, disc = ax.get_lines()[:3]
        np.testing.assert_array_equal(sim.get_ydata(), e)
        np.testing.assert_allclose(cont.get_ydata(), yc)
        np.testing.assert_allclose(disc.get_ydata(), yd)
    assert a.get_title(loc="left").startswith("(a)") and b.get_title(loc="left").startswith("(b)")
    assert len(fig.legends) == 1 and not a.get_legend()  # one legend, above the panels
    plt.close(fig)


def test_line_past_axis_bounds_the_joint_speed():
    """Passing the folded arm's singularity at 1 mm: the inverse's joint speeds explode, DLS's do not."""
    inv = experiments.line_past_axis(1e-3, "inverse")
    dls = experiments.line_past_axis(1e-3, "dls")
    assert np.abs(inv.qd).max() > 100.0 > 10.0 > np.abs(dls.qd).max()
    assert dls.position_error.max() < 5e-3  # the price: a tracking error of millimetres, not more
    fig = vc.plot_joint_speed([inv, dls])
    np.testing.assert_array_equal(fig.axes[0].get_lines()[1].get_ydata(), np.maximum(np.abs(dls.qd[:, 0]), 1e-3))
    plt.close(fig)


def test_live_message_says_stable_marginal_or_unstable():
    from scara.viz.clik import verdict_text

    def text(omega_n):  # zeta = 0.05, dt = 1 ms: on the unit circle at omega_n = 100 rad/s
        return verdict_text(clik.stability("second_order", 1e-3, K_P=[omega_n**2] * 4, K_D=[0.1 * omega_n] * 4))

    assert text(50.0).startswith("stable: ")
    assert text(100.0).startswith("WARNING, marginal: ") and "marginal at this precision" in text(100.0)
    assert text(105.0).startswith("WARNING, unstable: ")
