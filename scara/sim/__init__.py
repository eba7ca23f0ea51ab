"""The plant and the one simulation engine of the dynamic chapters.

>>> from scara.sim import simulate, Plant
>>> from scara.control import computed_torque
>>> ctrl = computed_torque.controller()
>>> r = simulate(ctrl, Plant(payload=4.0), duration=0.1)
>>> r.q.shape
(101, 4)
"""

from ..errors import SimulationDiverged
from ..loop_interface import ENV_SIG
from .engine import SPEED_LIMIT, SUBSTEPS, simulate, warm_up
from .environment import no_environment
from .metrics import (
    chattering_power_fraction,
    error_stats,
    position_error,
    torque_rms,
    torque_total_variation,
)
from .plant import COULOMB_SPEED, Plant
from .reference import joint_reference
from .result import SimResult

__all__ = [
    "simulate", "Plant", "SimResult", "SimulationDiverged", "joint_reference", "warm_up", "ENV_SIG",
    "no_environment", "SUBSTEPS", "SPEED_LIMIT", "COULOMB_SPEED", "position_error", "error_stats",
    "torque_rms", "torque_total_variation", "chattering_power_fraction",
]
