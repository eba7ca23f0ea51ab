"""Potential fields as an environment of the plant: the force ``-grad U(p) - D pd`` on the end-effector.

The field itself (goal, obstacles, their compiled gradient) lives in :mod:`scara.potentials`; this
module is the thin adapter to the engine's environment interface
(:data:`scara.sim.ENV_SIG <scara.loop_interface.ENV_SIG>`). Its
parameters are ``[D, *field.as_array()]``: the damping ``D`` (N s/m) on the horizontal velocity,
then the flat field. The wrench is ``h = [f_x, f_y, 0, 0, 0, 0]`` with

.. math::

   f = -\\nabla U(x, y) - D\\,(\\dot x, \\dot y),

horizontal and without moment, so the plant receives ``J(q)^T h``: joint torques from the field
through the transpose of the Jacobian, no inverse, which is why the dynamic robot crosses its
singularities without trouble.
"""

import numpy as np
from numba import njit

from .. import _numba_cache  # first: chooses where numba caches
from ..errors import ScaraValueError
from ..loop_interface import ENV_SIG
from ..potentials import Field, field_gradient
from ..validate import real_scalar
from .plant import Plant

__all__ = ["potential_environment", "environment_params", "field_plant"]


@njit(ENV_SIG, cache=_numba_cache.ENABLED, error_model="numpy")
def potential_environment(t, q, qd, x, xd, params, h):
    """``h = [-grad U(x, y) - D (xd, yd), 0, 0, 0, 0]`` with ``params = [D, *field]`` (signature ``ENV_SIG``).

    Its arguments are every environment's, documented once with
    :data:`scara.loop_interface.ENV_SIG` (the table in :mod:`scara.loop_interface`).
    """
    gx, gy = field_gradient(x[0], x[1], params[1:])
    h[0] = -gx - params[0] * xd[0]
    h[1] = -gy - params[0] * xd[1]
    for i in range(2, 6):
        h[i] = 0.0


def environment_params(fld, damping=0.0):
    """``[D, *fld.as_array()]``, the parameters of :func:`potential_environment`.

    Parameters
    ----------
    fld : scara.potentials.Field
    damping : float
        ``D``, N s/m (>= 0).

    Returns
    -------
    (2 + 4 n,) ndarray
        ``[D, *fld.as_array()]``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``fld`` is not a :class:`scara.potentials.Field` or ``damping`` is not a finite number >= 0.
    """
    if not isinstance(fld, Field):
        raise ScaraValueError(f"fld must be a scara.potentials.Field, got {fld!r}")
    D = real_scalar(damping, "damping", nonnegative=True, unit="N s/m")
    return np.concatenate([[D], fld.as_array()])


def field_plant(fld, damping=0.0, **plant_args):
    """A :class:`.Plant` pushed by the field ``fld`` with damping ``D`` (N s/m); other keywords go to ``Plant``.

    Parameters
    ----------
    fld : scara.potentials.Field
        The potential field whose force ``-grad U(x, y)`` (N) acts on the end-effector.
    damping : float
        ``D``, N s/m (>= 0), on the end-effector's horizontal velocity. Default 0.
    **plant_args
        Keywords of :class:`~scara.sim.Plant` (``params``, ``payload`` in kg, ``viscous``, ``coulomb``,
        ``coulomb_speed``, ``torque_limit``), with ``Plant``'s defaults; not ``environment`` or
        ``environment_params``, which this function sets.

    Returns
    -------
    scara.sim.Plant
        The plant with the field as its environment.
    """
    return Plant(environment=potential_environment, environment_params=environment_params(fld, damping),
                 **plant_args)
