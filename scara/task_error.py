"""The task-space error of a sampled run, shared by every result that has ``x`` and ``x_d``.

:class:`TaskError` is a mixin for the result dataclasses (:class:`scara.clik.ClikResult`,
:class:`scara.sim.SimResult`, :class:`scara.potentials.KinematicResult`): any object with ``x`` and
``x_d`` of shape ``(N, 4)`` (``[x, y, z, phi]``, m and rad) gets the error and its norms by the same
definition, so every plot and metric reads them the same way.
"""

import numpy as np

__all__ = ["TaskError"]


class TaskError:
    """``e``, ``position_error`` and ``orientation_error`` from the attributes ``x`` and ``x_d`` (N, 4)."""

    __slots__ = ()

    @property
    def e(self):
        """Task error ``x_d - x``, (N, 4): m for ``x, y, z``, rad for the yaw ``phi``."""
        return self.x_d - self.x

    @property
    def position_error(self):
        """Norm of the position error, m, (N,)."""
        return np.linalg.norm(self.e[:, :3], axis=1)

    @property
    def orientation_error(self):
        """Orientation (yaw) error, rad, (N,)."""
        return self.e[:, 3]
