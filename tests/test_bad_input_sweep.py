"""Every numeric argument of every experiment and public constructor, given a bad value in turn.

Each case passes one argument ``True``, a numeric string, ``NaN`` or ``-1`` (a vector argument gets the
bad value in its first entry) with every other argument valid, and asserts our
:class:`~scara.errors.ScaraValueError` whose message names that argument, before anything runs (the
base calls are short runs, so a value that slipped through would show as a result, not an error).
Where a negative value is legal the case is skipped with the reason in :data:`NEGATIVE_LEGAL`.
"""

import math

import numpy as np
import pytest

from scara import ScaraParameters, experiments
from scara.control import (
    adaptive,
    computed_torque,
    force,
    impedance,
    operational_space,
    pd_gravity,
    robust,
    sampled_gains,
)
from scara.experiments.interaction import TipDrag, hold_reference, make_plane
from scara.planning import PathPoint, PathSegment, plan
from scara.planning.timing import Trapezoid
from scara.potentials import Goal, Obstacle
from scara.sim import Plant
from scara.sim.contact import Plane

SHORT = {"duration": 0.01}
POINTS = [PathPoint(0.0, (0.5, 0.0, 0.3)), PathPoint(2.0, (0.6, 0.2, 0.3)), PathPoint(4.0, (0.4, 0.3, 0.3))]
X_HOLD = (0.5, 0.2, 0.5, 0.0)

# name: (callable, base keywords, numeric arguments: {argument: default vector or None for a scalar})
TARGETS = {
    "clik": (experiments.clik, {**SHORT, "method": "dls"},
             {"K": None, "damping": None, "dt": None, "duration": None, "initial_error": (0.02, -0.02, 0.01, 0.1)}),
    "clik second order": (experiments.clik, {**SHORT, "method": "second_order"}, {"K_P": None, "K_D": None}),
    "redundancy": (experiments.redundancy, SHORT,
                   {"k_0": None, "k_c": None, "theta4_pref": None, "K": None, "dt": None, "duration": None}),
    "clik_verdict": (lambda **kw: experiments.clik_verdict("second_order", **kw), SHORT,
                     {"K_P": None, "K_D": None, "dt": None, "duration": None}),
    "clik_verdict transpose": (lambda **kw: experiments.clik_verdict("transpose", **kw), SHORT, {"K": None}),
    "transpose_gain_bound": (experiments.transpose_gain_bound, SHORT, {"dt": None, "duration": None}),
    "reference": (experiments.reference, SHORT, {"dt": None, "duration": None}),
    "line_past_axis": (lambda **kw: experiments.line_past_axis(**{"offset": 0.1, **kw}), {**SHORT, "method": "dls"},
                       {"offset": None, "K": None, "damping": None, "duration": None, "dt": None, "height": None}),
    "robust_control": (experiments.robust_control, SHORT,
                       {"epsilon": None, "rho": None, "K_P": None, "K_D": None, "P": None, "payload": None,
                        "duration": None, "dt": None}),
    "adaptive_control": (experiments.adaptive_control, SHORT,
                         {"K_pi": None, "K_D": None, "Lambda": None, "payload": None, "duration": None, "dt": None}),
    "joint_space_comparison": (experiments.joint_space_comparison, {**SHORT, "friction": (False,)},
                               {"payload": None, "duration": None, "dt": None}),
    "robust_epsilon_sweep": (experiments.robust_epsilon_sweep, {**SHORT, "epsilons": (1e-3,)},
                             {"epsilons": (1e-3,), "payload": None, "duration": None, "dt": None, "rho": None}),
    "robust_rho_sweep": (experiments.robust_rho_sweep, {**SHORT, "rhos": (1.0,)},
                         {"rhos": (1.0,), "payload": None, "duration": None, "dt": None, "epsilon": None}),
    "adaptive_payload_sweep": (experiments.adaptive_payload_sweep, {**SHORT, "payloads": (1.0,)},
                               {"payloads": (1.0,), "duration": None, "dt": None, "K_D": None, "Lambda": None}),
    "adaptation_gain_bisection": (experiments.adaptation_gain_bisection, {**SHORT, "steps": 0},
                                  {"K_pi": None, "payload": None, "duration": None, "dt": None, "steps": None,
                                   "K_D": None, "Lambda": None}),
    "set_point": (experiments.set_point, SHORT,
                  {"q_start": (0.3, 0.6, 0.5, -0.9), "q_goal": (0.7, 1.0, 0.4, -0.4), "payload": None, "duration": None,
                   "dt": None}),
    "set_point computed torque": (lambda **kw: experiments.set_point("computed_torque", **kw), SHORT,
                                  {"payload": None, "duration": None, "dt": None}),
    "path_tracking": (lambda **kw: experiments.path_tracking("operational_space", **kw), SHORT,
                      {"payload": None, "duration": None, "dt": None}),
    "error_response": (experiments.error_response, SHORT,
                       {"omega_n": None, "zeta": None, "e0": (0.05, -0.05, 0.02, 0.1), "duration": None, "dt": None}),
    "payload_offset": (lambda **kw: experiments.payload_offset("computed_torque", **kw), {}, {"payload": None}),
    "sampled_error_model": (lambda **kw: sampled_gains.sampled_error_model(**{"K_P": 400.0, "K_D": 40.0,
                                                                              "dt": 1e-3, **kw}), {},
                            {"K_P": None, "K_D": None, "dt": None}),
    "max_stable_omega": (lambda **kw: sampled_gains.max_stable_omega(**{"zeta": 1.0, "dt": 1e-3, **kw}), {},
                         {"zeta": None, "dt": None}),
    "potential_field": (experiments.potential_field, {**SHORT, "stop": False},
                        {"damping": None, "goal_spread": None, "goal_height": None, "duration": None, "dt": None,
                         "tolerance": None, "payload": None, "start": (0.8, -0.4), "goal": (-0.5, 0.55)}),
    "potential_kinematic": (experiments.potential_kinematic, SHORT,
                            {"goal_spread": None, "goal_height": None, "duration": None, "dt": None, "gain": None,
                             "mass": None, "damping": None, "dls_damping": None, "switch": None,
                             "start": (0.8, -0.4), "goal": (-0.5, 0.55)}),
    "impedance_control": (experiments.impedance_control, SHORT,
                          {"M_d": None, "K_D": None, "K_P": None, "K_e": None, "D_e": None, "payload": None,
                           "dt": None, "duration": None, "plane_point": (0.76568542, 0.56568542, 0.51),
                           "plane_normal": (0.0, 0.0, -1.0)}),
    "force_control": (experiments.force_control, SHORT,
                      {"f_d": (0.0, 0.0, 40.0), "M_d": None, "K_D": None, "K_P": None, "k_F": None, "k_I": None,
                       "K_e": None, "D_e": None, "payload": None, "dt": None, "duration": None}),
    "force_control velocity": (lambda **kw: experiments.force_control("velocity", **kw), SHORT, {"K_F": None}),
    "parallel_force_position": (experiments.parallel_force_position, SHORT,
                                {"f_d": (0.0, 0.0, 40.0), "M_d": None, "K_D": None, "K_P": None, "k_F": None,
                                 "k_I": None, "K_e": None, "D_e": None, "payload": None, "dt": None,
                                 "duration": None}),
    "hold_reference": (lambda **kw: hold_reference(**{"x_d": X_HOLD, **kw}), SHORT,
                       {"x_d": X_HOLD, "dt": None, "duration": None}),
    "make_plane": (make_plane, {}, {"plane_point": (0.7, 0.5, 0.5), "plane_normal": (0.0, 0.0, -1.0), "K_e": None,
                                    "D_e": None}),
    "TipDrag": (TipDrag, {}, {"M_d": None, "K_D": None, "K_P": None, "spring": None, "max_force": None, "dt": None,
                              "chunk": None, "rest": X_HOLD}),
    "Chase": (experiments.Chase, {}, {"damping": None, "mass": None, "switch": None, "goal_spread": None,
                                      "goal_height": None, "dt": None, "goal": (0.3, 0.6), "start": (0.8, -0.4)}),
    "Plant": (Plant, {}, {"payload": None, "viscous": None, "coulomb": None, "coulomb_speed": None,
                          "torque_limit": None}),
    "robust.Gains": (robust.Gains, {}, {"K_P": None, "K_D": None, "rho": None, "epsilon": None, "P": None}),
    "adaptive.Gains": (adaptive.Gains, {}, {"K_D": None, "Lambda": None, "K_pi": None}),
    "computed_torque.Gains": (computed_torque.Gains, {}, {"K_P": None, "K_D": None}),
    "pd_gravity.Gains": (pd_gravity.Gains, {}, {"K_P": None, "K_D": None}),
    "operational_space.Gains": (operational_space.Gains, {}, {"K_P": None, "K_D": None}),
    "impedance.Gains": (impedance.Gains, {}, {"M_d": None, "K_D": None, "K_P": None}),
    "force.PositionLoopGains": (force.PositionLoopGains, {},
                                {"M_d": None, "K_D": None, "K_P": None, "k_F": None, "k_I": None}),
    "force.VelocityLoopGains": (force.VelocityLoopGains, {}, {"M_d": None, "K_D": None, "K_P": None, "K_F": None}),
    "ScaraParameters": (ScaraParameters, {},
                        {"a1": None, "a2": None, "l1": None, "l2": None, "l3": None, "l4": None, "g0": None,
                         "m_l": (15.0, 10.0, 3.0, 1.0), "I_l": (0.35, 0.22, 0.005, 0.002), "m_m": (5.0, 3.0, 1.5, 1.0),
                         "I_m": (3e-4, 1e-4, 2e-5, 1e-5), "k_r": (50.0, 50.0, 314.0, 20.0)}),
    "with_payload": (lambda **kw: ScaraParameters().with_payload(**kw), {}, {"payload": None}),
    "Trapezoid": (lambda **kw: Trapezoid(**{"start": 0.0, "duration": 2.0, "accel": 0.25, "decel": 0.25, **kw}), {},
                  {"start": None, "duration": None, "accel": None, "decel": None}),
    "PathPoint": (lambda **kw: plan([POINTS[0], PathPoint(**{"time": 2.0, "position": (0.6, 0.2, 0.3), "kind": "via",
                                                              **kw}), POINTS[2]], [0, 0]), {},
                  {"time": None, "position": (0.6, 0.2, 0.3), "advance": None, "phi": None}),
    "PathSegment": (lambda **kw: plan(POINTS, [PathSegment(**{"curvature": 0.0, **kw}), 0]), {},
                    {"curvature": None, "accel": None, "decel": None}),
    "Plane": (Plane, {}, {"point": (0.7, 0.5, 0.5), "normal": (0.0, 0.0, -1.0), "stiffness": None, "damping": None}),
    "Goal": (Goal, {}, {"position": (0.3, 0.6), "spread": None, "height": None}),
    "Obstacle": (Obstacle, {}, {"position": (0.3, 0.6), "spread": None, "height": None}),
}

NAMED = {"PathPoint": "points[1].{}", "PathSegment": "segments[0].{}"}
"""How a message names the argument where it is not the keyword itself: the planner checks its tables'
rows when it plans, by row."""

NEGATIVE_LEGAL = {
    "l1": "the centre of mass may sit behind the joint (an offset along the link, either sign)",
    "l2": "as l1", "l3": "as l1", "l4": "as l1",
    "k_r": "a gear ratio's sign is the motor's direction of turn",
    "time@PathPoint": "times of either sign (only their order matters)",
    "initial_error": "an error of either sign",
    "theta4_pref": "an angle of either sign",
    "k_0": "a negative manipulability gain descends the gradient, a legal choice",
    "offset": "the line may pass the axis on either side",
    "height": "a height of either sign (the quill's range decides, not the sign)",
    "start": "a point of the plane, either sign",
    "goal": "a point of the plane, either sign",
    "plane_point": "a point, either sign",
    "plane_normal": "a direction, either sign",
    "point": "a point, either sign",
    "normal": "a direction, either sign",
    "position": "a point, either sign",
    "rest": "a pose, either sign",
    "x_d": "a pose, either sign",
    "phi": "an angle of either sign",
    "curvature": "the sign of a curvature says which way it turns",
    "start@Trapezoid": "a start time of either sign",
    "f_d": "a force along the plane's normal: -1 in the first entry is a legal tangential component, "
           "refused only by the plane's check (tested in test_control_force)",
    "switch": "a distance threshold of 0 or less turns the switch off",
    "q_start": "a configuration, either sign",
    "q_goal": "a configuration, either sign",
    "e0": "an error of either sign",
}

BAD = {"True": True, "numeric string": "1", "NaN": math.nan, "negative": -1.0}


def _cases():
    for target, (_, _, args) in TARGETS.items():
        for arg in args:
            for label in BAD:
                marks = ()
                if label == "negative":
                    reason = NEGATIVE_LEGAL.get(f"{arg}@{target}", NEGATIVE_LEGAL.get(arg))
                    if reason:
                        marks = pytest.mark.skip(reason=f"negative {arg} is legal: {reason}")
                yield pytest.param(target, arg, label, id=f"{target}-{arg}-{label}", marks=marks)


def _bad(value, vector):
    if vector is None:
        return value
    return (value, *vector[1:])


@pytest.mark.parametrize("target, arg, label", list(_cases()))
def test_a_bad_number_is_refused_by_name(target, arg, label):
    call, base, args = TARGETS[target]
    kwargs = {**base, arg: _bad(BAD[label], args[arg])}
    with pytest.raises(ValueError) as info:
        call(**kwargs)
    assert type(info.value).__name__ in ("ScaraValueError", "PlanningError", "UnreachableError")
    assert NAMED.get(target, "{}").format(arg) in str(info.value), str(info.value)


def test_the_table_names_real_arguments():
    """Every argument in the table is a keyword of its target (the sweep tests what exists)."""
    import inspect

    wrapped = {"PathPoint": PathPoint, "PathSegment": PathSegment, "Trapezoid": Trapezoid,
               "hold_reference": hold_reference, "with_payload": ScaraParameters().with_payload,
               "line_past_axis": experiments.line_past_axis, "clik_verdict": experiments.clik_verdict,
               "set_point computed torque": experiments.set_point, "path_tracking": experiments.path_tracking,
               "payload_offset": experiments.payload_offset, "sampled_error_model": sampled_gains.sampled_error_model,
               "max_stable_omega": sampled_gains.max_stable_omega,
               "clik_verdict transpose": experiments.clik_verdict, "force_control velocity": experiments.force_control}
    for target, (call, _, args) in TARGETS.items():
        call = wrapped.get(target, call)
        params = inspect.signature(call).parameters
        forwards = any(p.kind == p.VAR_KEYWORD for p in params.values())  # the sweeps' **gains
        for arg in args:
            assert arg in params or forwards, (target, arg)


def test_negative_payload_message_names_the_argument():
    with pytest.raises(ValueError, match="payload"):
        ScaraParameters().with_payload(-1.0)
    assert np.isclose(ScaraParameters().with_payload(4.0).m_l[3], ScaraParameters().m_l[3] + 4.0)
