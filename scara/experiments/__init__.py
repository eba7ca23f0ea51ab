"""The book's experiments, one module per part of the course, one function per experiment.

Every gain is a keyword whose default comes from one table (:data:`~scara.clik.BOOK_GAINS` for the kinematic
algorithms); the functions return results and never draw.

* :mod:`scara.experiments.inverse_kinematics`: closed-loop inverse kinematics and redundancy;
* :mod:`scara.experiments.motion_control`: PD + gravity and computed torque (joint and operational space);
* :mod:`scara.experiments.joint_control`: robust and adaptive control, and the joint-space comparison;
* :mod:`scara.experiments.robustness`: the joint-space controllers over thousands of uncertain plants (a
  study of :mod:`scara.study`; imported on its own: ``from scara.experiments import robustness``);
* :mod:`scara.experiments.interaction`: impedance, direct force and parallel force/position control;
* :mod:`scara.experiments.potentials`: motion through artificial potentials;
* :mod:`scara.experiments.c_controller`: the C library against the numba package, its timing, and what a real
  controller adds (quantised encoders, the sample rate);
* :mod:`scara.experiments.warmup`: :func:`~scara.experiments.warmup.warm_up`, which compiles every kernel the notebooks
  use.

>>> from scara import experiments
>>> r = experiments.clik(method="inverse", duration=2.0)
>>> r.q.shape, r.x.shape
((2001, 4), (2001, 4))
"""

from .interaction import TipDrag, force_control, impedance_control, parallel_force_position
from .inverse_kinematics import (
    BOOK_GAINS,
    INITIAL_ERROR,
    clik,
    clik_verdict,
    line_past_axis,
    redundancy,
    reference,
    run_or_partial,
    transpose_gain_bound,
    wrist_gain_bound,
)
from .joint_control import (
    FRICTION,
    adaptation_gain_bisection,
    adaptive_control,
    adaptive_payload_sweep,
    joint_space_comparison,
    robust_control,
    robust_epsilon_sweep,
    robust_rho_sweep,
    tracking_error_norm,
)
from .motion_control import error_response, path_tracking, payload_offset, set_point
from .potentials import Chase, potential_field, potential_kinematic
from .warmup import warm_up

__all__ = [
    "BOOK_GAINS", "INITIAL_ERROR", "clik", "clik_verdict", "reference", "redundancy", "run_or_partial",
    "line_past_axis", "transpose_gain_bound", "wrist_gain_bound", "warm_up",
    "FRICTION", "robust_control", "robust_epsilon_sweep", "robust_rho_sweep",
    "adaptive_control", "adaptive_payload_sweep", "adaptation_gain_bisection", "joint_space_comparison",
    "tracking_error_norm", "potential_field", "potential_kinematic", "Chase",
    "impedance_control", "force_control", "parallel_force_position", "TipDrag",
    "set_point", "path_tracking", "error_response", "payload_offset",
]
