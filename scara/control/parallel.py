"""Parallel force/position control (report section 8.4, Eqs. 15-16; Siciliano et al., section 9.6).

A position loop on the path and the PI force loop act in parallel on the same inner loop:

:math:`y = J_A^{-1} M_d^{-1} (-K_D \\dot x_e + K_P (\\tilde x + x_F) - M_d \\dot J_A \\dot q)`,  ``xt = x_d - x_e``,
:math:`x_F = C_F (f_d - f_e)`,  ``C_F = k_F + k_I / s``

(the report's Eq. 15 prints ``J`` for ``Jdot``). Along the plane's normal the integral of the force error
prevails over the position error: at rest ``f_e = f_d`` whatever the reference ``x_d`` asks there (the
integrator absorbs ``K_P xt``), so the loop there is the position-loop force control of
:mod:`scara.control.force` with ``x_F`` shifted by ``x_d``. Along the plane, where ``f_d`` and ``f_e``
vanish, it is a position controller ``M_d xdd + K_D xd + K_P x = K_P x_d``, which lags a moving path by
about ``K_D / K_P`` times its speed.

With ``feedforward=True`` the path's velocity and acceleration are added (``M_d xdd_d + K_D xd_d``), an
extension beyond the textbook law that removes that lag with an exact model.

Default gains (:class:`Gains`): those of :class:`scara.control.force.PositionLoopGains` (written there).
"""

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from .. import _numba_cache  # first: chooses where numba caches
from ..constants import F_D
from ..errors import ScaraValueError
from ..loop_interface import LAW_SIG, REF_X, REF_XD, REF_XDD, Controller
from ._checks import check_gains
from .force import PositionLoopGains, _force, _model
from .task_space import CORE_WORK, contact_wrench_A, task_space_torque, task_state

__all__ = ["Gains", "controller", "parallel_law", "WORK_SIZE"]

WORK_SIZE = CORE_WORK + 4
"""Scratch of the law: the core's and the task acceleration (4)."""


def _defaults():
    return PositionLoopGains()


@dataclass(frozen=True)
class Gains:
    """Gains of parallel force/position control: the inner loop and PI of the position-loop scheme.

    Parameters
    ----------
    force : scara.control.force.PositionLoopGains
        ``M_d, K_D, K_P`` of the inner loop and ``k_F, k_I`` of ``C_F`` (default the book's).
    """

    force: PositionLoopGains = field(default_factory=_defaults)

    def __post_init__(self):
        self.as_array()  # checks the type of ``force`` when built (its fields check themselves)

    def as_array(self):
        """Flat gains ``[M_d, K_D, K_P, k_F, k_I]`` (4 each, 20), validated.

        Returns
        -------
        (20,) ndarray
            ``[M_d, K_D, K_P, k_F, k_I]``, 4 entries each.

        Raises
        ------
        scara.errors.ScaraValueError
            If ``force`` is not a :class:`scara.control.force.PositionLoopGains`.
        """
        if not isinstance(self.force, PositionLoopGains):
            raise ScaraValueError(f"Gains.force must be a force.PositionLoopGains, got {type(self.force).__name__}")
        return self.force.as_array()


@njit(LAW_SIG, cache=_numba_cache.ENABLED, error_model="numpy")
def parallel_law(t, dt, q, qd, ref, h, gains, model, state, work, tau):
    """Parallel force/position control (signature ``LAW_SIG``).

    ``gains = [M_d, K_D, K_P, k_F, k_I (4 each), f_d (3), feedforward (0 or 1)]``; ``state = x_I (4)``, the
    integral part of ``x_F``, starting at 0.

    Its arguments are every law's, documented once with
    :data:`scara.loop_interface.LAW_SIG` (the table in :mod:`scara.loop_interface`).
    """
    x, xd = task_state(q, qd, model, work)
    a = work[CORE_WORK : CORE_WORK + 4]
    ff = gains[23]
    for i in range(4):
        fd = gains[20 + i] if i < 3 else 0.0
        ef = fd - contact_wrench_A(h, i)
        xF = state[i] + gains[12 + i] * ef
        et = ref[REF_X + i] - x[i]
        a[i] = (
            ff * ref[REF_XDD + i]
            + (gains[4 + i] * (ff * ref[REF_XD + i] - xd[i]) + gains[8 + i] * (et + xF)) / gains[i]
        )
        state[i] += gains[16 + i] * ef * dt
    task_space_torque(q, qd, a, h, model, work, tau)


def _x_i(state_log):
    return {"x_I": state_log.copy()}


def controller(gains=None, f_d=F_D, model=None, feedforward=False):
    """Parallel force/position control ready for :func:`scara.sim.simulate`.

    Parameters
    ----------
    gains : Gains, optional
    f_d : 3 floats
        Desired force on the environment, base frame, N (default ``[0, 0, 40]``).
    model : ScaraParameters, optional
    feedforward : bool
        Add the path's ``M_d xdd_d + K_D xd_d`` (beyond the textbook law). Default False.

    Returns
    -------
    scara.loop_interface.Controller

    Raises
    ------
    scara.errors.ScaraValueError
        If ``feedforward`` is not True or False.

    Examples
    --------
    >>> controller().gains.shape
    (24,)
    """
    gains = check_gains(gains, Gains)
    if not isinstance(feedforward, (bool, np.bool_)):
        raise ScaraValueError(f"feedforward must be True or False, got {feedforward!r}")
    flat = np.concatenate([gains.as_array(), _force(f_d), [1.0 if feedforward else 0.0]])
    return Controller(
        name="parallel", law=parallel_law, gains=flat, model=_model(model), state0=np.zeros(4),
        work_size=WORK_SIZE, extras=_x_i,
    )
