"""The trajectory chapter's figures, animation and widgets show what they claim (Agg backend)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from scara.trajectory import PLACES, PathPoint, PathSegment, report_trajectory  # noqa: E402
from scara.viz import curves as vcu  # noqa: E402
from scara.viz import replanning as vrp  # noqa: E402
from scara.viz import robot as vr  # noqa: E402
from scara.viz import style  # noqa: E402
from scara.viz import timing as vti  # noqa: E402
from scara.viz import trajectory as vt  # noqa: E402


def _line(ax, gid=None, label=None):
    lines = [ln for ln in ax.get_lines()
             if (gid is None or ln.get_gid() == gid) and (label is None or ln.get_label() == label)]
    assert len(lines) == 1, [ln.get_label() for ln in ax.get_lines()]
    return lines[0]


def _texts(fig):
    return [t.get_text() for ax in fig.axes for t in ax.texts]


# ----------------------------------------------------------------------------- robot drawing
Q = [(0.3, 0.9, 0.55, -0.4), (-1.2, 2.0, 0.5, 1.0), (0.0, 0.0, 0.62, 0.0)]


@pytest.mark.parametrize("q", Q)
def test_robot_3d_puts_the_end_effector_at_fkine(robot, q):
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    art = vr.draw_robot(ax, robot, q, arm_height=0.8)
    T = robot.fkine(q)
    xs, ys, zs = art["ee"].get_data_3d()
    assert np.allclose([xs[0], ys[0], zs[0]], T[:3, 3])
    # the quill hangs from the wrist at arm height down to d3
    qx, qy, qz = (np.asarray(a) for a in art["quill"].get_data_3d())
    assert np.allclose(qx, T[0, 3]) and np.allclose(qy, T[1, 3]) and np.allclose(qz, [0.8, q[2]])
    # links: origin -> elbow a1 (cos, sin) theta1 -> wrist, all at arm height
    lx, ly, lz = (np.asarray(a) for a in art["links"].get_data_3d())
    a1 = robot.params.a1
    assert np.allclose(lx, [0, a1 * np.cos(q[0]), T[0, 3]]) and np.allclose(ly, [0, a1 * np.sin(q[0]), T[1, 3]])
    assert np.allclose(lz, 0.8)
    # the frame arrow points along the end-effector's x axis, at angle phi = theta1 + theta2 + theta4
    fx, fy, fz = (np.asarray(a) for a in art["frame"].get_data_3d())
    phi = q[0] + q[1] + q[3]
    assert np.allclose([fx[1] - fx[0], fy[1] - fy[0], fz[1] - fz[0]], 0.1 * np.array([np.cos(phi), np.sin(phi), 0]))


def test_update_robot_moves_the_same_artists(robot):
    fig = plt.figure()
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    a3 = vr.draw_robot(ax3, robot, Q[0])
    a2 = vr.draw_robot_top(ax2, robot, Q[0])
    moved = vr.update_robot(a3, robot, Q[1]) + vr.update_robot(a2, robot, Q[1])
    assert a3["ee"] in moved and a2["ee"] in moved
    T = robot.fkine(Q[1])
    xs, ys, zs = a3["ee"].get_data_3d()
    assert np.allclose([xs[0], ys[0], zs[0]], T[:3, 3])
    x, y = a2["ee"].get_data()
    assert np.allclose([x[0], y[0]], T[:2, 3])


def test_workspace_circle_radius(robot):
    fig, ax = plt.subplots()
    (outer,) = vr.workspace_circle(ax, robot)  # r_min = 0 for a1 = a2: only the outer circle
    x, y = outer.get_data()
    assert np.allclose(np.hypot(x, y), robot.reach[1])


# ----------------------------------------------------------------------------- path figures
def test_top_view_shows_the_sampled_path(traj):
    fig = vt.plot_path_top(traj, n=700)
    ax = fig.axes[0]
    t = np.linspace(traj.start, traj.duration, 700)
    assert np.array_equal(_line(ax, gid="path").get_xydata(), traj.sample(t).p[:, :2])
    assert ax.get_aspect() == 1.0
    labels = " ".join(t.get_text() for t in ax.texts)
    for name in PLACES.values():
        assert name in labels
    assert "2, 6" in labels  # the two visits of the same place share one label


@pytest.mark.parametrize("figsize", [(5.5, 6), (6, 6)])
def test_top_view_labels_cover_no_label_and_no_marker(traj, robot, figsize):
    fig = vt.plot_path_top(traj, robot, q=robot.ikine(traj.sample(0.0).x), figsize=figsize)
    ax = fig.axes[0]
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in ax.texts]
    assert len(boxes) == 9  # ten points, two of them at one place
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert not a.overlaps(b), (a, b)
    # no label over a point marker or a circle centre (marker centre inside the box)
    marks = np.r_[traj.positions[:, :2], [c.centre[:2] for c in traj.curves if c.kind == "circle"]]
    for x, y in ax.transData.transform(marks):
        assert not any(b.contains(x, y) for b in boxes), (x, y)
    frame = ax.get_window_extent(renderer)
    assert all(frame.x0 <= b.x0 and b.x1 <= frame.x1 and frame.y0 <= b.y0 and b.y1 <= frame.y1 for b in boxes)


def test_3d_view_marks_points_by_kind_and_circle_centres(traj):
    fig = vt.plot_path_3d(traj, n=500)
    ax = fig.axes[0]
    x, y, z = _line(ax, gid="path").get_data_3d()
    assert np.allclose(np.c_[x, y, z], traj.sample(np.linspace(traj.start, traj.duration, 500)).p)
    via = _line(ax, label="via point").get_data_3d()
    assert np.allclose(np.array(via).T, traj.positions[[3, 4, 6, 8]])
    cx, cy, cz = _line(ax, label="circle centre").get_data_3d()
    assert np.allclose([cx[0], cy[0], cz[0]], traj.curves[3].centre)
    text = " ".join(_texts(fig))
    assert all(name in text for name in PLACES.values())


def test_speed_profiles_peak_is_the_segment_top_speed(traj):
    fig = vti.plot_speed_profiles(traj)
    assert len(fig.axes) == 2
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.texts]
    assert labels == [str(j + 1) for j in range(len(traj.segments))]  # every trapezoid numbered
    for j, (curve, law) in enumerate(zip(traj.curves, traj.laws)):
        line = _line(ax, gid=f"planned-{j + 1}")
        t, v = line.get_data()
        assert v.max() == pytest.approx(curve.length * law.peak_speed, rel=1e-12)
        assert t[0] == pytest.approx(law.start) and t[-1] == pytest.approx(law.end)
        advanced = traj.points[j]["kind"] == "via"
        assert (line.get_linestyle() == ":") == advanced
        if advanced:  # the nominal trapezoid without the advance is there too, starting on time
            tn, _ = _line(ax, gid=f"nominal-{j + 1}").get_data()
            assert tn[0] == pytest.approx(traj.times[j])
    t, speed = _line(fig.axes[-1], label="|v(t)|").get_data()
    assert np.allclose(speed, np.linalg.norm(traj.sample(t).v, axis=-1))


def test_kinematics_figure_holds_p_v_a_and_phi(traj):
    fig = vti.plot_kinematics(traj, n=400)
    axes = np.array(fig.axes).reshape(3, 2)
    t = np.linspace(traj.start, traj.duration, 400)
    s = traj.sample(t)
    for row, data in enumerate((s.p, s.v, s.a)):
        for k, ln in enumerate(axes[row, 0].get_lines()[:3]):
            assert np.allclose(ln.get_ydata(), data[:, k])
    for row, data in enumerate((s.phi, s.phid, s.phidd)):
        assert np.allclose(axes[row, 1].get_lines()[0].get_ydata(), data)


def test_circle_substitution_draws_the_planned_circle():
    pts = [PathPoint(0, (0.5, 0.0, 0.3)), PathPoint(2, (0.6, 0.3, 0.3)), PathPoint(4, (0.3, 0.5, 0.45)),
           PathPoint(6, (0.0, 0.6, 0.4))]
    fig = vcu.plot_circle_substitution(pts, [0, PathSegment(1 / 0.2), 0], n=100)
    ax = fig.axes[0]
    from scara.trajectory import plan

    c = plan(pts, [0, PathSegment(1 / 0.2), 0]).curves[1]
    x, y, z = _line(ax, label="circle replacing the spline").get_data_3d()
    assert np.allclose(np.linalg.norm(np.c_[x, y, z] - c.centre, axis=1), 0.2)
    mx, my, mz = _line(ax, label="spline midpoint").get_data_3d()
    assert abs((np.array([mx[0], my[0], mz[0]]) - c.p0) @ c.normal) < 1e-12  # the midpoint is in the plane
    with pytest.raises(ValueError, match="no circular segment without a plane"):
        vcu.plot_circle_substitution(pts, [0, PathSegment(1 / 0.2, (0, 0, 1)), 0])


def test_tables_list_every_row(traj):
    points = vt.point_table(traj).splitlines()
    assert len(points) == 2 + len(traj.points) and "Vesuvio" in points[2 + 3]
    segments = vt.segment_table(traj).splitlines()
    assert len(segments) == 2 + len(traj.segments) and "1/0.08" in segments[2 + 3]


# ----------------------------------------------------------------------------- animation and widgets
def test_animate_trip_is_an_inline_video(traj):
    html = vt.animate_trip(traj, frames=4, fps=4, figsize=(2, 2), dpi=40).data
    assert "<video" in html and "data:video/mp4;base64," in html


def test_advance_static_slider_is_linked_in_the_browser():
    import warnings

    import ipywidgets as widgets
    from ipywidgets.widgets.widget_link import Link

    values = [0.0, 30.0, 60.0]
    box = vrp.advance_static_slider(values=values, dpi=30)
    assert isinstance(box, widgets.VBox)
    slider, stack = box.children
    assert isinstance(stack, widgets.Stack) and len(stack.children) == len(values)
    assert all(isinstance(im, widgets.Image) and im.value[:4] == b"\x89PNG" for im in stack.children)
    assert len({im.value for im in stack.children}) == len(values)  # one distinct image per value
    assert list(slider.options) == ["0", "30", "60"]
    with warnings.catch_warnings():  # the registry of live widgets is deprecated but still the way to find a Link
        warnings.simplefilter("ignore", DeprecationWarning)
        links = [w for w in widgets.Widget.widgets.values() if isinstance(w, Link)]
    assert any(ln.source == (slider, "index") and ln.target == (stack, "selected_index") for ln in links)


def test_replan_live_never_selects_a_refused_pair():
    box = vrp.replan_live()
    sliders = {s.description: s for s in box.controls.values()}
    assert {"accel fraction", "decel fraction"} <= set(sliders)
    assert {f"advance {i} [%]" for i in vrp.VIA_POINTS} <= set(sliders)
    from scara.trajectory import PlanningError

    with pytest.raises(PlanningError, match="must not exceed 1"):
        vrp.replan_figure(0.6, 0.6)
    speed_axis = box.live.artists["axes"][1]
    sliders["accel fraction"].value = 0.6  # 0.6 + 0.25: plans
    assert box.message.value == ""
    before = speed_axis.get_lines()[0].get_ydata().copy()
    # the coupled ranges make 0.6 + 0.6 unselectable: the slider stops at 0.4, which plans
    sliders["decel fraction"].value = 0.6
    assert sliders["decel fraction"].value == pytest.approx(0.4, abs=1e-9)
    assert box.message.value == ""
    assert not np.array_equal(speed_axis.get_lines()[0].get_ydata(), before)
    # a planner error (here forced through the compute function) keeps the last lines and shows the message
    live = box.live
    result, error = live._safe_compute({**live.values(), "accel": 0.6, "decel": 0.6})
    assert result is None and "must not exceed 1" in error
    fig = vrp.replan_figure(0.3, 0.3, {3: 10.0})
    t, speed = fig.axes[1].get_lines()[0].get_data()
    assert np.allclose(speed, np.linalg.norm(report_trajectory(0.3, 0.3, {3: 10.0}).sample(t).v, axis=-1))


def _fraction_grid(slider):
    n = int(round((slider.max - slider.min) / slider.step))
    return [round(slider.min + k * slider.step, 10) for k in range(n + 1)]


def test_replan_live_fraction_ranges_allow_only_pairs_the_planner_accepts():
    from scara.trajectory import PlanningError

    box = vrp.replan_live()
    accel, decel = box.controls["accel"], box.controls["decel"]
    step = vrp.FRACTION_STEP
    assert accel.max == pytest.approx(0.75, abs=1e-12) and decel.max == pytest.approx(0.75, abs=1e-12)
    for a in _fraction_grid(accel.__class__(0.05, min=0.05, max=0.95, step=step)):
        decel.value = min(decel.value, 1 - a)  # a reader's order: first make room, then move accel
        accel.value = a
        assert decel.max == pytest.approx(1 - a, abs=1e-9)  # the last accepted value is the top of the track
        assert accel.value + decel.max <= 1 + 1e-12
        report_trajectory(a, decel.max)  # the largest selectable pair plans
        if decel.max + step <= 0.95 + 1e-9:  # one step further would be refused
            with pytest.raises(PlanningError, match="must not exceed 1"):
                report_trajectory(a, decel.max + step)
        assert box.message.value == ""
    # the tie runs both ways: moving decel narrows accel
    accel.value, decel.value = 0.05, 0.7
    assert accel.max == pytest.approx(0.3, abs=1e-9)
    accel.value = 0.9  # beyond the track: the slider holds it at its end
    assert accel.value == pytest.approx(0.3, abs=1e-9)
    assert box.message.value == ""


def test_couple_fractions_checks_its_input():
    import ipywidgets as widgets

    from scara.errors import ScaraValueError

    a, d = widgets.FloatSlider(0.6, min=0.05, max=0.95, step=0.05), widgets.FloatSlider(0.6, min=0.05, max=0.95,
                                                                                         step=0.05)
    with pytest.raises(ScaraValueError, match="accel.value"):
        vrp.couple_fractions(a, d)
    d.value = 0.4
    for bad in (0.0, 0.7, True, "0.05"):
        with pytest.raises(ScaraValueError, match="step"):
            vrp.couple_fractions(a, d, step=bad)
    vrp.couple_fractions(a, d, step=0.1)
    assert d.max == pytest.approx(0.4) and a.max == pytest.approx(0.6)


def test_replan_live_updates_its_lines_in_place_with_the_planners_values():
    box = vrp.replan_live()
    arts = box.live.artists
    a1, a2 = arts["axes"]
    path, speed = arts["path"], arts["speed"]
    n_artists = (len(a1.get_children()), len(a2.get_children()))
    box.controls["accel"].value = 0.4
    box.controls["adv3"].value = 60.0
    assert box.message.value == ""
    assert path in a1.get_lines() and speed in a2.get_lines()  # the same lines, not cleared and redrawn
    assert (len(a1.get_children()), len(a2.get_children())) == n_artists
    t, v = speed.get_data()
    assert len(t) == vrp.LIVE_SAMPLES
    advances = {i: box.controls[f"adv{i}"].value for i in vrp.VIA_POINTS}
    traj = report_trajectory(0.4, 0.25, advances)
    s = traj.sample(t)
    np.testing.assert_allclose(v, np.linalg.norm(s.v, axis=-1), rtol=0, atol=1e-12)
    np.testing.assert_allclose(path.get_xydata(), s.p[:, :2], rtol=0, atol=1e-12)
    assert a2.get_ylim()[1] >= v.max()
    (x0, x1), (y0, y1) = a1.get_xlim(), a1.get_ylim()
    assert x0 <= s.p[:, 0].min() and s.p[:, 0].max() <= x1 and y0 <= s.p[:, 1].min() and s.p[:, 1].max() <= y1
    assert f"{1e3 * max(d['distance'] for d in traj.via.values()):.1f} mm" in arts["title"].get_text()


def _video_figure(monkeypatch, make, frames):
    """Draw the video's frames ``frames`` without encoding: the figure after each, as (fig, renderer)."""
    import scara.viz.animation as anm

    seen = {}
    monkeypatch.setattr(anm, "to_html", lambda anim, **kw: seen.setdefault("anim", anim))
    anim = make()
    for k in frames:
        anim._func(k)
        anim._fig.canvas.draw()
        yield anim._fig, anim._fig.canvas.get_renderer()
    plt.close(anim._fig)


def _inside(fig, r, artist):
    e, f = artist.get_window_extent(r), fig.bbox
    return f.x0 - 0.5 <= e.x0 and e.x1 <= f.x1 + 0.5 and f.y0 - 0.5 <= e.y0 and e.y1 <= f.y1 + 0.5


def test_trip_video_has_labelled_axes_and_a_legend_of_its_lines(monkeypatch, traj):
    from matplotlib.colors import to_hex

    for fig, r in _video_figure(monkeypatch, lambda: vt.animate_trip(traj, frames=30), (0, 15, 29)):
        ax = fig.axes[0]
        assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x [m]", "y [m]", "z [m]")
        legend = fig.legends[0]
        assert [t.get_text() for t in legend.get_texts()] == ["path", "travelled", "named place"]
        colours = {to_hex(h.get_color()) for h in legend.legend_handles}
        assert {to_hex(style.PATH_COLOR), to_hex(style.OKABE_ITO["orange"])} <= colours
        for t in [*legend.get_texts(), *fig.texts, ax.xaxis.label, ax.yaxis.label, ax.zaxis.label]:
            assert _inside(fig, r, t), t.get_text()
        assert style.shown_px(min(t.get_fontsize() for t in legend.get_texts()), 1.0, fig.dpi) >= 11 - 1e-9
