"""Bad input at every public entry point: our error naming the argument, or a finite, correct result.

Categories thrown (strategies below): strings, strings of digits, complex numbers, dicts, None,
arbitrary objects, bools, NaN, +-inf, arrays where scalars are expected, scalars or wrong lengths
where arrays are expected, mismatched leading shapes, zero or negative values where positive ones
are required, absurd magnitudes, unknown names.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara import Scara, ScaraParameters, ScaraValueError, experiments
from scara.clik import (
    damping_ratio,
    error_dynamics,
    error_system,
    predicted_overshoot,
    run_clik,
    stability,
    transpose_gain_eigenvalue,
)
from scara.manipulability import ellipsoid
from scara.planning import PathPoint, PathSegment, plan
from scara.trajectory import report_points, report_segments, report_trajectory

SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
Q = np.array([0.3, 0.8, 0.5, 0.1])
POINTS = [PathPoint(0.0, (0.5, 0.0, 0.3)), PathPoint(2.0, (0.6, 0.2, 0.3)), PathPoint(4.0, (0.4, 0.3, 0.3))]


class _Thing:
    def __repr__(self):
        return "<thing>"


# ------------------------------------------------------------------------------------------ strategies
not_numbers = st.one_of(
    st.text(max_size=6),
    st.integers(0, 10**6).map(str),  # a string of digits
    st.complex_numbers(allow_nan=False, allow_infinity=False, min_magnitude=1e-3),
    st.dictionaries(st.text(max_size=3), st.floats(), max_size=2),
    st.none(),
    st.builds(_Thing),
    st.booleans(),
    st.just(b"12"),
)
non_finite = st.sampled_from([math.nan, math.inf, -math.inf, np.float64("nan")])
bad_scalar = st.one_of(
    not_numbers,
    non_finite,
    st.lists(st.floats(-1, 1), min_size=1, max_size=4).map(np.array),  # an array where a scalar is expected
    st.lists(st.floats(-1, 1), min_size=2, max_size=3),
)
bad_positive = st.one_of(bad_scalar, st.floats(-1e6, 0.0), st.just(0))  # zero or negative where > 0
absurd = st.sampled_from([1e200, -1e200, 1e30])


def bad_array(size):
    """Anything but ``size`` real finite numbers in a last axis."""
    wrong_length = st.integers(0, 7).filter(lambda n: n != size).flatmap(
        lambda n: st.lists(st.floats(-1, 1), min_size=n, max_size=n)
    )
    with_nan = st.integers(0, size - 1).flatmap(
        lambda i: non_finite.map(lambda v: [0.1] * i + [v] + [0.1] * (size - 1 - i))
    )
    return st.one_of(
        not_numbers,
        wrong_length,
        with_nan,
        st.floats(-1, 1),  # a scalar where an array is expected
        st.just(np.ones(size, dtype=complex)),
        st.just(np.ones(size, dtype=bool)),
        st.just([0.1] * (size - 1) + ["1"]),
        st.just([[0.1] * size, [0.1] * (size - 1)]),  # ragged
        st.just({"q": [0.1] * size}),
    )


unknown_name = st.one_of(st.text(max_size=8), st.none(), st.integers(), st.just(["xyz"]), st.just({"xyz": 1}))


def refused(name, fn, *args, **kwargs):
    """``fn`` raises our error and the message names ``name``."""
    with pytest.raises(ScaraValueError) as info:
        fn(*args, **kwargs)
    assert name in str(info.value), f"{name!r} not named in: {info.value}"
    return info.value


# ------------------------------------------------------------------------------------------ the issue's examples
ISSUE_EXAMPLES = [
    ("digit string as masses", "m_l", lambda: ScaraParameters(m_l="1234")),
    ("string gear ratios", "k_r", lambda: ScaraParameters(k_r="abcd")),
    ("complex length", "a1", lambda: ScaraParameters(a1=0.5 + 1j)),
    ("dict as robot", "robot", lambda: ellipsoid({"a1": 0.5}, Q)),
    ("object as robot", "robot", lambda: run_clik(object(), [0, 1e-3], np.zeros((2, 4)), np.zeros((2, 4)))),
    ("array elbow", "elbow", lambda: Scara().ikine([0.7, 0.2, 0.5, 0.3], elbow=np.array([1, -1]))),
    ("bool elbow", "elbow", lambda: Scara().ikine([0.7, 0.2, 0.5, 0.3], elbow=True)),
    ("mismatched stacks", "qd", lambda: Scara().coriolis(np.zeros((3, 4)), np.zeros((2, 4)))),
    ("mismatched regressor stacks", "qdd_r", lambda: Scara().regressor(*[np.zeros((3, 4))] * 3, np.zeros((2, 4)))),
    ("massless robot", "inertia matrix",
     lambda: ScaraParameters(m_l=(0,) * 4, I_l=(0,) * 4, m_m=(0,) * 4, I_m=(0,) * 4)),
    ("link of 1e200 m", "a1", lambda: ScaraParameters(a1=1e200)),
    ("unknown stability method", "method", lambda: stability("foo", 1e-3, K=[100.0])),
    ("NaN step", "dt", lambda: stability("inverse", math.nan, K=[100.0])),
    ("zero K_P in damping_ratio", "K_P", lambda: damping_ratio(0.0, 10.0)),
    ("negative K_D in overshoot", "K_D", lambda: predicted_overshoot(100.0, -1.0)),
    ("curvature 1e-12", "curvature", lambda: plan(POINTS[:2], [1e-12])),
    ("end time 1e300 s", "time", lambda: plan([POINTS[0], PathPoint(1e300, (0.6, 0.2, 0.3))], [0])),
    ("NaN reach", "reach", lambda: plan(POINTS[:2], [0], reach=(0.0, math.nan))),
    ("advance of a missing point", "advances", lambda: report_trajectory(advances={42: 10.0})),
    ("dt above duration", "dt", lambda: experiments.clik(dt=100.0, duration=1.0)),
    ("dt not dividing into a duration", "dt", lambda: experiments.clik(dt=0.6, duration=0.5)),
    ("surface with n=0", "n", lambda: ellipsoid(Scara(), Q).surface(n=0)),
    ("unknown error_system method", "method", lambda: error_system("foo", K=1.0)),
    ("unknown error_dynamics method", "method", lambda: error_dynamics("foo", 1e-3, K=1.0)),
]


@pytest.mark.parametrize("case, name, call", ISSUE_EXAMPLES, ids=[c[0] for c in ISSUE_EXAMPLES])
def test_issue_examples_are_refused_naming_the_argument(case, name, call):
    refused(name, call)


def test_initial_yaw_error_is_kept_as_given():
    """An initial yaw error of 4 rad stays 4 rad (it used to be wrapped to 4 - 2 pi = -2.28 rad)."""
    r = experiments.clik(initial_error=(0.0, 0.0, 0.0, 4.0), duration=0.01)
    assert r.e[0, 3] == pytest.approx(4.0, abs=1e-12)
    assert np.all(np.isfinite(r.e))


def test_a_duration_between_two_samples_is_refused():
    """A fixed-step run cannot end between two samples: 1.0 s at 0.3 s steps is refused, not cut to 0.9 s."""
    with pytest.raises(ScaraValueError, match=r"duration = 1\.0 s must be a whole number of steps dt = 0\.3 s"):
        experiments.reference(0.3, 1.0)
    with pytest.raises(ScaraValueError, match="duration"):
        experiments.clik(dt=0.6, duration=1.0)
    t, *_ = experiments.reference(0.25, 1.0)
    assert t[-1] == 1.0 and np.allclose(t, [0.0, 0.25, 0.5, 0.75, 1.0])


def test_long_segment_workspace_check_is_cheap():
    """A 1e5 s circle: the check is per segment (it used to sample every 2 ms, 5e7 samples)."""
    pts = [PathPoint(0.0, (0.5, 0.0, 0.3)), PathPoint(1e5, (0.0, 0.6, 0.3))]
    traj = plan(pts, [PathSegment(1 / 0.5, plane=(0.0, 0.0, 1.0))], reach=Scara().reach)
    (r_lo, _), (r_hi, _) = traj.radius_range()
    # the arc of radius 0.5 through both ends: its centre and extreme distances follow in closed form
    circle = traj.curves[0]
    d = np.linalg.norm(circle.centre[:2])
    theta = np.linspace(0, circle.angle, 100001)
    arc = circle.centre + 0.5 * (np.cos(theta)[:, None] * circle.e1 + np.sin(theta)[:, None] * circle.e2)
    r = np.linalg.norm(arc[:, :2], axis=1)
    assert r_hi == pytest.approx(r.max(), abs=1e-9) and r_lo == pytest.approx(r.min(), abs=1e-9)
    assert r_hi <= d + 0.5 + 1e-12


# ------------------------------------------------------------------------------------------ parameters
SCALAR_FIELDS = ("a1", "a2", "l1", "l2", "l3", "l4", "g0")
TUPLE_FIELDS = ("m_l", "I_l", "m_m", "I_m", "k_r")


@SETTINGS
@given(field=st.sampled_from(SCALAR_FIELDS), value=st.one_of(bad_scalar, absurd))
def test_parameter_scalars(field, value):
    refused(field, ScaraParameters, **{field: value})


@SETTINGS
@given(field=st.sampled_from(TUPLE_FIELDS), value=st.one_of(bad_array(4), absurd.map(lambda v: (1.0, 1.0, 1.0, v))))
def test_parameter_tuples(field, value):
    refused(field, ScaraParameters, **{field: value})


@SETTINGS
@given(value=st.one_of(bad_positive.filter(lambda v: not (isinstance(v, (int, float)) and v == 0)), absurd))
def test_payload(value):
    refused("payload", ScaraParameters().with_payload, value)


def test_parameter_replace_unknown_field():
    refused("speed", ScaraParameters().replace, speed=3.0)


@SETTINGS
@given(value=st.one_of(not_numbers, st.builds(dict), st.just(ScaraParameters)))
def test_robot_params(value):
    if value is None:
        return  # None means the default robot
    refused("params", Scara, value)


# ------------------------------------------------------------------------------------------ robot methods
ROBOT = Scara()
METHODS = {
    "fkine": ("q",), "pose": ("q",), "jacobian": ("q",), "analytic_jacobian": ("q",),
    "analytic_jacobian_dot": ("q", "qd"), "inertia": ("q",), "coriolis": ("q", "qd"), "gravity": ("q",),
    "kinetic_energy": ("q", "qd"), "potential_energy": ("q",), "inverse_dynamics": ("q", "qd", "qdd"),
    "forward_dynamics": ("q", "qd", "tau"), "regressor": ("q", "qd", "qd_r", "qdd_r"),
    "regressor_base": ("q", "qd", "qd_r", "qdd_r"), "ikine": ("x",), "task_jacobian": ("q",),
    "manipulability": ("q",), "singular_value_ratio": ("q",),
}
SLOTS = [(m, i) for m, names in METHODS.items() for i in range(len(names))]


@SETTINGS
@given(slot=st.sampled_from(SLOTS), value=bad_array(4))
def test_robot_states(slot, value):
    method, i = slot
    names = METHODS[method]
    args = [[0.5, 0.1, 0.3, 0.0] if method == "ikine" else Q] * len(names)
    args[i] = value
    refused(names[i], getattr(ROBOT, method), *args)


@SETTINGS
@given(slot=st.sampled_from([s for s in SLOTS if len(METHODS[s[0]]) > 1]), n=st.integers(2, 4), k=st.integers(2, 4))
def test_robot_leading_shapes(slot, n, k):
    method, i = slot
    if n == k:
        k = n + 1
    names = METHODS[method]
    args = [np.tile(Q, (n, 1))] * len(names)
    args[i] = np.tile(Q, (k, 1))
    err = refused("leading shapes", getattr(ROBOT, method), *args)
    assert names[i] in str(err)


@SETTINGS
@given(method=st.sampled_from(["task_jacobian", "manipulability", "singular_value_ratio"]), task=unknown_name)
def test_robot_task(method, task):
    refused("task", getattr(ROBOT, method), Q, task=task)


@SETTINGS
@given(elbow=st.one_of(bad_scalar, st.floats(-5, 5).filter(lambda v: abs(v) != 1)))
def test_ikine_elbow(elbow):
    refused("elbow", ROBOT.ikine, [0.7, 0.2, 0.5, 0.3], elbow=elbow)


# ------------------------------------------------------------------------------------------ manipulability
@SETTINGS
@given(which=st.sampled_from(["robot", "q", "kind", "task"]), value=st.one_of(not_numbers, unknown_name, bad_array(4)))
def test_ellipsoid(which, value):
    kwargs = {"robot": ROBOT, "q": Q, "kind": "velocity", "task": "xyz", which: value}
    if which == "q" and isinstance(value, str):
        pass
    refused(which, ellipsoid, **kwargs)


@SETTINGS
@given(which=st.sampled_from(["n", "scale"]), value=st.one_of(bad_positive, st.just(1)))
def test_ellipsoid_surface(which, value):
    if which == "scale" and type(value) is int and value == 1:
        return  # a scale of 1 is valid
    refused(which, ellipsoid(ROBOT, Q).surface, **{which: value})


# ------------------------------------------------------------------------------------------ planner
@SETTINGS
@given(field=st.sampled_from(["time", "position", "advance", "phi", "kind"]), value=st.one_of(bad_scalar, absurd))
def test_path_point(field, value):
    if field == "position" and np.shape(value) == (3,) and np.all(np.isfinite(value)):
        return  # a valid position
    row = {"time": 2.0, "position": (0.6, 0.2, 0.3), "kind": "via", "advance": 10.0, "phi": 0.0, field: value}
    refused(f"points[1].{field}", plan, [POINTS[0], PathPoint(**row), POINTS[2]], [0, 0])


@SETTINGS
@given(field=st.sampled_from(["curvature", "accel", "decel", "plane"]), value=st.one_of(bad_scalar, absurd),
       small=st.one_of(st.floats(1e-300, 9e-4), st.floats(-0.99, -1e-6)), use_small=st.booleans())
def test_path_segment(field, value, small, use_small):
    if use_small:  # curvatures below the threshold or not -1; fractions not in (0, 1]
        value = small if field == "curvature" else (abs(small) + 1.001 if field != "plane" else (small, 0, 0))
        if field == "plane":
            return
    if field == "plane" and (value is None or np.shape(value) == (3,) and np.all(np.isfinite(value))):
        return  # no plane vector, or 3 finite numbers, is valid
    row = {"curvature": 1 / 0.3 if field == "plane" else 0.0, field: value}
    refused(f"segments[0].{field}", plan, POINTS, [PathSegment(**row), 0])


@SETTINGS
@given(reach=st.one_of(bad_array(2), st.just((0.5, 0.2)), st.just((-1.0, 1.0)), st.just((0.0, 1e9))))
def test_plan_reach(reach):
    if reach is None:
        return  # no check
    refused("reach", plan, POINTS, [0, 0], reach=reach)


@SETTINGS
@given(t=st.one_of(not_numbers, non_finite, st.just([0.0, math.nan]), st.just(np.array([1j]))))
def test_trajectory_sample(t):
    refused("t", report_trajectory().sample, t)


def test_trajectory_sample_far_times_rest_at_the_ends():
    traj = report_trajectory()
    s = traj.sample([-1e300, 1e300])
    assert np.allclose(s.p, traj.positions[[0, -1]]) and np.all(s.v == 0)


@SETTINGS
@given(advances=st.one_of(
    st.integers(-3, 12).filter(lambda i: i not in (3, 4, 6, 8)).map(lambda i: {i: 10.0}),
    bad_scalar.map(lambda v: {3: v}),
    st.sampled_from([{3.0: 10.0}, {"3": 10.0}, {3: 100.0}, {3: -1.0}, [10.0], "3"]),
))
def test_report_advances(advances):
    refused("advances", report_points, advances)


@SETTINGS
@given(which=st.sampled_from(["accel", "decel"]),
       value=st.one_of(not_numbers, non_finite, st.just([0.25] * 8), st.just(0.0)))
def test_report_fractions(which, value):
    with pytest.raises(ScaraValueError, match=which):
        plan(report_points(), report_segments(**{which: value}))


# ------------------------------------------------------------------------------------------ CLIK
N = 5
T = np.arange(N) * 1e-3
XR = np.tile([0.7, 0.2, 0.5, 0.3], (N, 1))
RUN_ARGS = {"robot": ROBOT, "t": T, "x_ref": XR, "xd_ref": np.zeros((N, 4))}


@SETTINGS
@given(which=st.sampled_from(["t", "x_ref", "xd_ref", "xdd_ref", "q0", "qd0", "q_pref"]), value=bad_array(4))
def test_run_clik_arrays(which, value):
    if value is None and which in ("xdd_ref", "q0", "qd0", "q_pref"):
        return  # the defaults
    kwargs = dict(RUN_ARGS, method="pseudoinverse", **{which: value})
    if which == "t" and isinstance(value, list) and len(value) >= 2 and all(isinstance(v, float) for v in value):
        if np.all(np.isfinite(value)) and np.all(np.diff(value) > 0) and len(value) == N:
            return  # a valid time vector
    refused(which, run_clik, **kwargs)


@SETTINGS
@given(which=st.sampled_from(["K", "K_P", "K_D", "damping", "k_0", "k_c", "method", "task", "check"]),
       value=st.one_of(bad_scalar, unknown_name))
def test_run_clik_scalars(which, value):
    method = {"K_P": "second_order", "K_D": "second_order", "damping": "dls", "k_0": "pseudoinverse",
              "k_c": "pseudoinverse"}.get(which, "inverse")
    if which in ("K", "K_P", "K_D", "k_c") and isinstance(value, (list, np.ndarray)) and np.shape(value) in ((4,),):
        return  # one gain per coordinate is valid
    if which == "check" and isinstance(value, bool):
        return  # a flag
    if value is None and which in ("K", "K_P", "K_D", "damping"):
        return  # the book's gain
    valid_int = type(value) is int and (value > 0 or which in ("damping", "k_0", "k_c"))
    if which not in ("method", "task", "check") and valid_int:
        if which != "k_c" or value >= 0:
            return  # a valid gain (k_0 of any sign; damping and k_c >= 0)
    kwargs = dict(RUN_ARGS, method=method)
    kwargs[which] = value
    refused(which, run_clik, **kwargs)


@SETTINGS
@given(which=st.sampled_from(["method", "dt", "K", "jjt_max", "jjt_min"]), value=st.one_of(bad_scalar, unknown_name))
def test_stability(which, value):
    if which != "method" and type(value) is int and (value > 0 or which == "K"):
        return  # a valid number (a gain of any sign is judged, not refused)
    kwargs = {"method": "transpose", "dt": 1e-3, "K": [100.0], "jjt_max": 50.0, "jjt_min": 0.0, which: value}
    if which == "K" and (isinstance(value, (list, np.ndarray)) or value is None):
        return  # K is one gain per coordinate (any length); the transpose's verdict does not use it
    refused(which, stability, **kwargs)


@SETTINGS
@given(which=st.sampled_from(["K_P", "K_D"]), value=st.one_of(bad_positive, absurd.map(lambda v: -v)))
def test_damping_ratio_and_overshoot(which, value):
    if isinstance(value, (list, np.ndarray)) and np.all(np.isfinite(value)) and np.all(np.asarray(value) > 0):
        return  # gains per coordinate are valid
    kwargs = {"K_P": 2500.0, "K_D": 100.0, which: value}
    if isinstance(value, float) and math.isfinite(value) and value > 0:  # a huge positive gain: finite, correct result
        assert damping_ratio(**kwargs) == pytest.approx(kwargs["K_D"] / (2 * math.sqrt(kwargs["K_P"])))
        return
    refused(which, damping_ratio, **kwargs)
    refused(which, predicted_overshoot, **kwargs)


@SETTINGS
@given(fn=st.sampled_from([error_dynamics, error_system]), which=st.sampled_from(["method", "dt", "K", "K_P", "K_D"]),
       value=st.one_of(bad_scalar, unknown_name))
def test_error_maps(fn, which, value):
    if fn is error_system and which == "dt" and value is None:
        return  # continuous time
    if which != "method" and type(value) is int and (value > 0 or which != "dt"):
        return  # an integer is a valid gain or step
    kwargs = {"method": "second_order" if which in ("K_P", "K_D") else "inverse", "dt": 1e-3, "K": 10.0,
              "K_P": 100.0, "K_D": 20.0, which: value}
    refused(which, fn, **kwargs)


@SETTINGS
@given(which=st.sampled_from(["robot", "x_ref", "K", "m", "samples"]), value=st.one_of(not_numbers, non_finite))
def test_transpose_gain_eigenvalue(which, value):
    kwargs = {"robot": ROBOT, "x_ref": XR, "K": np.ones(4), "m": 4, which: value}
    refused(which, transpose_gain_eigenvalue, **kwargs)


# ------------------------------------------------------------------------------------------ experiments
@SETTINGS
@given(which=st.sampled_from(["method", "K", "dt", "duration", "initial_error", "robot", "check"]),
       value=st.one_of(bad_positive, unknown_name, absurd))
def test_experiment_clik(which, value):
    if which == "K" and isinstance(value, (list, np.ndarray)) and len(value) == 4:
        return  # four gains are valid
    if which in ("K", "robot") and value is None or which == "check" and isinstance(value, bool):
        return  # None means the default; check is a flag
    integer = type(value) is int
    if which == "K" and integer and value > 0 or which == "duration" and integer and 0 < value <= 30:
        return  # valid numbers
    if which == "initial_error" and isinstance(value, (list, np.ndarray)) and np.shape(value) == (4,):
        return
    kwargs = {"duration": 0.01, which: value}
    if which == "dt":
        kwargs["duration"] = 1.0
    refused(which, experiments.clik, **kwargs)


@SETTINGS
@given(which=st.sampled_from(["k_0", "k_c", "theta4_pref", "K", "dt", "duration"]),
       value=st.one_of(not_numbers, non_finite))
def test_experiment_redundancy(which, value):
    if which == "K" and value is None:
        return  # None means the book's gain
    refused(which, experiments.redundancy, **{"duration": 0.01, which: value})
