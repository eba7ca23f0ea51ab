"""The result of a dynamic simulation, with the CLIK result's field names so the same plots take both."""

from dataclasses import dataclass, field

import numpy as np

from ..loop import LoopResult

__all__ = ["SimResult"]


@dataclass(frozen=True, eq=False)
class SimResult(LoopResult):
    """One run of :func:`scara.sim.simulate`, sampled at the controller's period.

    Row ``k`` holds the measurement at ``t[k] = k dt`` and the torque the plant received from
    ``t[k]`` to ``t[k + 1]`` (after saturation).

    Attributes
    ----------
    t : (N,) array
        Sample times, s.
    q, qd : (N, 4) arrays
        Joint positions (rad, m) and velocities (rad/s, m/s).
    tau : (N, 4) array
        Applied joint torques (N m) and force on joint 3 (N), held over each sample.
    x, x_d : (N, 4) arrays
        Actual and desired ``[x, y, z, phi]`` (m, rad).
    q_d : (N, 4) array
        Desired joint positions.
    h : (N, 6) array
        Wrench of the environment on the end-effector, base frame, N and N m (zeros in free space).
    extras : dict
        Named arrays from the controller's logged state (``controller.extras(state_log)``).
    controller : str
        Name of the controller.
    status : str
        ``"ok"``, or the reason a run stopped early (the partial result of a divergence:
        :func:`scara.loop.failure_status`;
        :func:`scara.experiments.potential_field() <scara.experiments.potentials.potential_field>`'s stops).
    dt : float
        Controller sample period, s.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    x: np.ndarray
    x_d: np.ndarray
    q_d: np.ndarray
    h: np.ndarray
    extras: dict = field(default_factory=dict)
    controller: str = ""
    status: str = "ok"
    dt: float = 1e-3

    @property
    def joint_error(self):
        """Joint error ``q_d - q``, (N, 4)."""
        return self.q_d - self.q
