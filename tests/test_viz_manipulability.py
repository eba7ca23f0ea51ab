"""The manipulability chapter's figures, animation and widgets draw what they claim (Agg backend)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from scara import ScaraValueError  # noqa: E402
from scara.manipulability import ellipsoid  # noqa: E402
from scara.viz import ellipses as vel  # noqa: E402
from scara.viz import manipulability as ve  # noqa: E402
from scara.viz import pose_ellipsoids as vp  # noqa: E402

Q = np.array([[0.3, 0.9, 0.55, -0.4], [-1.2, 2.0, 0.5, 1.0], [0.7, 1.4, 0.6, 0.0]])


def _lines(ax, gid):
    return [ln for ln in ax.get_lines() if ln.get_gid() == gid]


def _reach_along(points, centre, axis):
    """Largest extent of drawn points along a unit axis from the centre."""
    pts = points[np.isfinite(points).all(axis=1)]
    return np.abs((pts - centre) @ axis).max()


def test_top_view_ellipses_have_their_vertices_at_scale_times_semi_axis(robot):
    scales = {"velocity": 0.1, "force": 0.02, "dynamic": 0.5}
    fig = ve.plot_ellipsoids_top(robot, Q, scales=scales)
    ax = fig.axes[0]
    for kind in vel.COLORS:
        lines = _lines(ax, kind)
        assert len(lines) == len(Q)
        e = ellipsoid(robot, Q, kind, "xy")
        for k, line in enumerate(lines):
            pts = np.column_stack(line.get_data())
            c = e.centre[k]
            # every drawn point satisfies the quadratic form at the drawing scale ...
            u = (pts - c) / scales[kind]
            assert np.allclose(np.einsum("ni,ij,nj->n", u, e.matrix[k], u), 1.0)
            # ... and the vertices sit at scale * semi-axis along each axis
            for i in range(2):
                assert np.isclose(_reach_along(pts, c, e.axes[k][:, i]), scales[kind] * e.semi_axes[k][i])
                vertex = c + scales[kind] * e.semi_axes[k][i] * e.axes[k][:, i]
                assert np.linalg.norm(pts - vertex, axis=1).min() < 1e-12
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["velocity ×0.1 m per m/s", "force ×0.02 m per N", "dynamic ×0.5 m per m/s²"]
    assert ax.get_aspect() == 1.0


def test_unbounded_force_axis_is_clipped_and_marked(robot):
    q = [0.3, 0.0, 0.5, 0.0]  # stretched: no radial velocity, unbounded radial force
    fig = ve.plot_ellipsoids_top(robot, q, kinds=("velocity", "force"), scales={"force": 0.1}, clip=0.25)
    ax = fig.axes[0]
    radial = np.array([np.cos(0.3), np.sin(0.3)])
    c = robot.fkine(q)[:2, 3]
    (unb,) = _lines(ax, "force-unbounded")
    pts = np.column_stack(unb.get_data())
    assert np.allclose(np.abs((pts - c) @ radial), 0.25) and unb.get_marker() == r"$\infty$"
    # the force "ellipse" is a strip: two lines parallel to the radial direction, 0.1/sigma_1 away
    (strip,) = _lines(ax, "force")
    pts = np.column_stack(strip.get_data())
    pts = pts[np.isfinite(pts).all(axis=1)]
    normal = np.array([-radial[1], radial[0]])
    sigma = ellipsoid(robot, q, "velocity", "xy").semi_axes[0]
    assert np.allclose(np.abs((pts - c) @ normal), 0.1 / sigma)
    # the velocity ellipse is a segment across the arm
    (vel,) = _lines(ax, "velocity")
    pts = np.column_stack(vel.get_data())
    assert np.abs((pts - c) @ radial).max() < 1e-12
    assert any("unbounded" in t.get_text() for t in ax.get_legend().get_texts())


def test_surface_3d_lies_on_the_ellipsoid_and_becomes_a_cylinder(robot):
    e = ellipsoid(robot, Q[0], "dynamic")
    X, Y, Z = vel.surface_3d(e.centre, e.axes, e.semi_axes, scale=0.5)
    u = (np.stack([X, Y, Z], -1) - e.centre) / 0.5
    assert np.allclose(np.einsum("...i,ij,...j->...", u, e.matrix, u), 1.0)
    f = ellipsoid(robot, [0.3, np.pi, 0.5, 0.0], "force")  # folded: unbounded along link 1
    X, Y, Z = vel.surface_3d(f.centre, f.axes, f.semi_axes, scale=0.1, clip=0.3)
    d = np.stack([X, Y, Z], -1) - f.centre
    along = d @ f.axes[:, 0]
    assert np.isclose(np.abs(along).max(), 0.3)
    across = np.stack([d @ f.axes[:, 1] / (0.1 * f.semi_axes[1]), d @ f.axes[:, 2] / (0.1 * f.semi_axes[2])], -1)
    assert np.allclose(np.linalg.norm(across, axis=-1), 1.0)


def test_3d_figure_draws_a_robot_and_three_wireframes_per_pose(robot, traj):
    q = ve.report_poses(robot, traj)
    assert q.shape == (7, 4)
    assert np.allclose(robot.fkine(q)[:, :3, 3], traj.sample(np.array(ve.REPORT_TIMES)).p)
    fig = ve.plot_ellipsoids_3d(robot, q[:3], traj=traj)
    ax = fig.axes[0]
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    assert sum(isinstance(c, Line3DCollection) for c in ax.collections) == 3 * 3
    box = ax.get_box_aspect()
    spans = np.array([np.diff(ax.get_xlim())[0], np.diff(ax.get_ylim())[0], np.diff(ax.get_zlim())[0]])
    assert np.allclose(box / box[0], spans / spans[0])  # equal scales on the three axes
    assert [t.get_text().split(" ×")[0] for t in fig.legends[0].get_texts()] == list(vel.COLORS)


def test_reciprocity_figure_bars_and_products(robot):
    fig = ve.plot_reciprocity(robot, Q[1])
    ax = fig.axes[0]
    sv = ellipsoid(robot, Q[1], "velocity").semi_axes
    heights = [p.get_height() for p in ax.patches]
    assert np.allclose(heights[:3], sv) and np.allclose(heights[3:], 1 / sv)
    (prod,) = [ln for ln in ax.get_lines() if ln.get_label() == "product"]
    assert np.allclose(prod.get_ydata(), 1.0)


def test_limiting_cases_figure(robot):
    fig = ve.plot_limiting_cases(robot)
    assert len(fig.axes) == 4
    tops = fig.axes[1::2]
    assert all(_lines(ax, "force-unbounded") for ax in tops)


def test_static_slider_holds_one_image_per_value_and_a_jslink(robot):
    import warnings

    import ipywidgets as widgets
    from ipywidgets.widgets.widget_link import Link

    values = np.linspace(0.0, np.pi, 3)
    box = vp.pose_static_slider(robot, values=values, initial=1)
    slider, stack = box.children
    assert len(stack.children) == len(values) == len(slider.options)
    assert all(isinstance(im, widgets.Image) and im.value[:4] == b"\x89PNG" for im in stack.children)
    assert list(slider.options) == ["0.0", "90.0", "180.0"] and stack.selected_index == 1
    with warnings.catch_warnings():  # the registry of live widgets is deprecated, still the way to find a Link
        warnings.simplefilter("ignore", DeprecationWarning)
        links = [w for w in widgets.Widget.widgets.values() if isinstance(w, Link)]
    assert any(ln.source == (slider, "index") and ln.target == (stack, "selected_index") for ln in links)


def test_pose_figure_title_lists_the_semi_axes(robot):
    fig = vp.pose_figure(robot, [0.2, 0.0, 0.5, 0.0])
    title = fig._suptitle.get_text()
    assert "∞" in title and "1.12" in title  # stretched: unbounded force axis, velocity sqrt(1.25)


def test_pose_live_has_three_sliders_and_redraws_on_one_canvas(robot):
    import ipywidgets as widgets

    box = vp.pose_live(robot)
    sliders = list(box.controls.values())
    assert len(sliders) == 3 and all(isinstance(s, widgets.FloatSlider) for s in sliders)
    fig, ax3, ax2 = box.figure, *box.live.artists["axes"]
    box.controls["theta2"].value = 0.0  # stretched: the force ellipse is unbounded along the links
    assert box.figure is fig and fig.axes == [ax3, ax2]
    assert "∞" in box.live.artists["title"].get_text()


@pytest.mark.parametrize("view", ["3d", "top"])
def test_animation_is_an_inline_video(robot, traj, view):
    html = ve.animate_ellipsoids(robot, traj, view=view, frames=4, fps=4)
    assert "<video" in html.data and "data:video/mp4;base64," in html.data


def test_bad_view(robot, traj):
    with pytest.raises(ScaraValueError, match="view must be"):
        ve.animate_ellipsoids(robot, traj, view="side", frames=2)


@pytest.mark.parametrize("theta2", [0.0, 1.6, -2.5])
def test_pose_views_keep_their_labels_apart_and_inside_the_figure(robot, theta2):
    box = vp.pose_live(robot)
    box.controls["theta2"].value = theta2
    fig = box.figure
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    ax3, ax2 = box.live.artists["axes"]
    labels = [ax3.xaxis.label, ax3.yaxis.label, ax3.zaxis.label, ax2.xaxis.label, ax2.yaxis.label]
    boxes = [t.get_window_extent(r) for t in labels]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert not a.overlaps(b)
    assert ax3.zaxis.label.get_rotation() == 90  # read upright, "z [m]"
    frame = fig.bbox
    texts = [*labels, ax2.get_legend(), box.live.artists["title"]]
    for t in texts:
        e = t.get_window_extent(r)
        assert frame.x0 <= e.x0 and e.x1 <= frame.x1 and frame.y0 <= e.y0 and e.y1 <= frame.y1, t
    # the 3D panel is not cut: its tight box (panes, ticks, labels) stays in the left part of the figure
    tight = ax3.get_tightbbox(r)
    assert frame.x0 <= tight.x0 and tight.x1 <= ax2.yaxis.get_tightbbox(r).x0


def test_trip_poses_are_labelled_with_their_point_numbers(robot, traj):
    q = ve.report_poses(robot, traj)
    fig = ve.plot_ellipsoids_top(robot, q, traj=traj, times=ve.REPORT_TIMES)
    labels = [t.get_text() for t in fig.axes[0].texts]
    # the points of the trajectory chapter at those times: 0, 1, 2, 3, 5, 7, 9
    assert labels == ["0: 0 s", "1: 5 s", "2: 8 s", "3: 12 s", "5: 19 s", "7: 24 s", "9: 30 s"]
    fig = ve.plot_ellipsoids_top(robot, q[:1], times=[0.0])  # no trajectory: the time alone
    assert [t.get_text() for t in fig.axes[0].texts] == ["0 s"]


@pytest.mark.parametrize("view", ["3d", "top"])
def test_ellipsoid_videos_keep_labels_and_legend_inside_the_frame(monkeypatch, robot, traj, view):
    import scara.viz.animation as anm

    seen = {}
    monkeypatch.setattr(anm, "to_html", lambda anim, **kw: seen.setdefault("anim", anim))
    ve.animate_ellipsoids(robot, traj, view=view, frames=12)
    anim = seen["anim"]
    fig = anim._fig
    for k in (0, 6, 11):
        anim._func(k)
        fig.canvas.draw()
        r = fig.canvas.get_renderer()
        ax = fig.axes[0]
        legend = fig.legends[0]
        names = [t.get_text() for t in legend.get_texts()]
        assert names[:3] == [f"{kind} ×{s:g} m per {u}" for kind, s, u in (
            ("velocity", 0.15, "m/s"), ("force", 0.03, "N"), ("dynamic", 0.75, "m/s²"))]
        assert names[3] == "path of the trip"
        labels = [ax.xaxis.label, ax.yaxis.label] + ([ax.zaxis.label] if view == "3d" else [])
        for t in [*legend.get_texts(), *fig.texts, *labels]:
            e, f = t.get_window_extent(r), fig.bbox
            assert f.x0 <= e.x0 and e.x1 <= f.x1 and f.y0 <= e.y0 and e.y1 <= f.y1, t.get_text()
        assert min(t.get_fontsize() for t in [*legend.get_texts(), *labels]) * fig.dpi / 72 >= 11 - 1e-9
    import matplotlib.pyplot as plt

    plt.close(fig)
