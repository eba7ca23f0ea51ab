"""The plant of the dynamic chapters: the true robot, its payload, friction, torque limits, environment.

The controller never sees these numbers: it holds its own model (the ``model`` of its
:class:`~scara.loop_interface.Controller`). The engine (:func:`scara.sim.simulate`) integrates

.. math::

   B(q)\\,\\ddot q + C(q, \\dot q)\\,\\dot q + g(q)
   = \\operatorname{sat}(\\tau) - \\tau_f(\\dot q) + J(q)^T h(t, q, \\dot q)

with ``B, C, g`` from the plant's ``params`` with the payload added, ``sat`` the torque limits,
``tau_f`` the friction and ``h`` the environment's wrench.

Friction per joint ``i``: ``tau_f,i = b_i qd_i + f_c,i tanh(qd_i / v_eps)``. The Coulomb term is the
smooth ``tanh`` with smoothing speed ``v_eps`` (the plant's ``coulomb_speed``, default
:data:`~scara.sim.plant.COULOMB_SPEED` = 0.05 rad/s or m/s): below it the friction force grows linearly with slope
``f_c / v_eps``, which makes the equations stiff. RK4 stays stable when the step ``h`` times the
largest rate ``(b_i + f_c,i / v_eps) / B_ii`` stays below about 2.8 (its stability limit on the
negative real axis); :func:`scara.sim.simulate` checks this before running.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ScaraValueError
from ..loop_interface import ENV_SIG, accepts_signature
from ..params import ScaraParameters
from ..validate import real_array, real_scalar
from .environment import no_environment

__all__ = ["Plant", "COULOMB_SPEED"]

COULOMB_SPEED = 0.05
"""Default smoothing speed ``v_eps`` of the Coulomb friction ``f_c tanh(qd / v_eps)``, rad/s (m/s for joint 3)."""


def _per_joint(name, value, default, allow_inf=False):
    if value is None:
        value = default
    a = real_array(value, name, allow_inf=allow_inf)
    if a.ndim == 0:
        a = np.full(4, float(a))
    if a.shape != (4,):
        raise ScaraValueError(f"{name} must be a number or 4 numbers (one per joint), got {value!r}")
    for i, v in enumerate(a):
        if math.isnan(v) or (math.isinf(v) and not allow_inf):
            raise ScaraValueError(f"{name}[{i}] must be {'a number' if allow_inf else 'finite'}, got {v!r}")
        if v < 0 or (allow_inf and v == 0):
            raise ScaraValueError(f"{name}[{i}] must be {'positive' if allow_inf else '>= 0'}, got {v!r}")
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Plant:
    """The simulated robot (what really moves), as opposed to the model a controller believes.

    Parameters
    ----------
    params : ScaraParameters
        True geometry, masses, inertias and gear ratios (default: the book's robot).
    payload : float
        Mass hung at the end-effector, kg
        (:meth:`ScaraParameters.with_payload() <scara.ScaraParameters.with_payload>`); the report's
        experiments use 4 kg. Default 0.
    viscous : float or (4,) array
        Viscous friction coefficients ``b_i`` per joint, N m s/rad (N s/m for joint 3). Default 0.
    coulomb : float or (4,) array
        Coulomb friction levels ``f_c,i`` per joint, N m (N). Default 0.
    coulomb_speed : float
        Smoothing speed ``v_eps`` of ``f_c tanh(qd / v_eps)``, rad/s (m/s), > 0. Default
        :data:`~scara.sim.plant.COULOMB_SPEED`.
    torque_limit : float or (4,) array or None
        Saturation of the commanded torques, ``|tau_i| <= limit_i``, N m (N); ``inf`` leaves a joint
        unlimited. Default ``None``: no limits.
    environment : numba dispatcher
        A function compiled with :data:`scara.loop_interface.ENV_SIG` giving the wrench on the
        end-effector. Default :func:`scara.sim.environment.no_environment` (free space).
    environment_params : 1-D float array
        Parameters passed to ``environment`` (any length). Default empty.

    Examples
    --------
    >>> plant = Plant(payload=4.0, viscous=(2.0, 1.0, 5.0, 0.1))
    >>> plant.true_params.m_l[3] - plant.params.m_l[3]
    4.0
    """

    params: ScaraParameters = field(default_factory=ScaraParameters)
    payload: float = 0.0
    viscous: object = None
    coulomb: object = None
    coulomb_speed: float = COULOMB_SPEED
    torque_limit: object = None
    environment: object = no_environment
    environment_params: object = None

    def __post_init__(self):
        if not isinstance(self.params, ScaraParameters):
            raise ScaraValueError(f"params must be a ScaraParameters, got {type(self.params).__name__}")
        object.__setattr__(self, "payload", real_scalar(self.payload, "payload", nonnegative=True, unit="kg"))
        object.__setattr__(self, "viscous", _per_joint("viscous", self.viscous, 0.0))
        object.__setattr__(self, "coulomb", _per_joint("coulomb", self.coulomb, 0.0))
        v_eps = real_scalar(self.coulomb_speed, "coulomb_speed", positive=True, unit="rad/s")
        object.__setattr__(self, "coulomb_speed", v_eps)
        limit = None if self.torque_limit is None else _per_joint("torque_limit", self.torque_limit, None, True)
        object.__setattr__(self, "torque_limit", limit)
        if not accepts_signature(self.environment, ENV_SIG):
            raise ScaraValueError(
                f"environment must be a numba function compiled with scara.loop_interface.ENV_SIG, "
                f"got {self.environment!r}"
            )
        ep = np.zeros(0) if self.environment_params is None else self.environment_params
        try:
            ep = np.array(ep, dtype=float, ndmin=1)
        except (TypeError, ValueError):
            raise ScaraValueError(f"environment_params must be an array of numbers, got {ep!r}") from None
        if ep.ndim != 1 or not np.all(np.isfinite(ep)):
            raise ScaraValueError(f"environment_params must be a finite 1-D array, got {self.environment_params!r}")
        ep.setflags(write=False)
        object.__setattr__(self, "environment_params", ep)

    @property
    def true_params(self):
        """The parameters that move: ``params`` with the payload, :class:`~scara.ScaraParameters`."""
        return self.params.with_payload(self.payload) if self.payload else self.params

    @property
    def has_environment(self):
        """Whether an environment other than free space is attached, bool."""
        return self.environment is not no_environment

    @property
    def limits(self):
        """Torque limits as a (4,) array, ``inf`` where unlimited."""
        return np.full(4, np.inf) if self.torque_limit is None else np.asarray(self.torque_limit)
