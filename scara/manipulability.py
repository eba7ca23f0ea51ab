"""Manipulability ellipsoids of the positional Jacobian, vectorised over poses.

For joint velocities of unit norm, ``||qd|| = 1``, the end-effector velocities ``v = J qd`` fill the
*velocity ellipsoid* ``v^T (J J^T)^-1 v = 1``. For joint torques of unit norm, the forces balanced
at the end-effector fill the *force ellipsoid* ``f^T (J J^T) f = 1``. For unit torques, with the
robot at rest (no velocity terms) the end-effector accelerations ``a = J B^-1 tau`` fill the
*dynamic manipulability ellipsoid* ``a^T (J B^-1 B^-T J^T)^-1 a = 1``.

With the singular value decomposition ``J = U diag(sigma) V^T``, the velocity ellipsoid has axes
``U`` and semi-axes ``sigma``; the force ellipsoid has the same axes and semi-axes ``1/sigma``, so
along each axis the two semi-axes multiply to 1. The dynamic ellipsoid has the axes and semi-axes of
the SVD of ``J B^-1``. (The semi-axes are the square roots of the eigenvalues of the inverse of each
quadratic form's matrix, not the singular values of that matrix.)
"""

from dataclasses import dataclass

import numpy as np

from .errors import ScaraValueError
from .robot import TASKS, Scara
from .validate import choice, int_index, real_array, real_scalar, show

__all__ = ["Ellipsoid", "ellipsoid", "KINDS"]

KINDS = ("velocity", "force", "dynamic")


@dataclass(frozen=True)
class Ellipsoid:
    """Ellipsoids at a stack of poses.

    Attributes
    ----------
    centre : (..., m) array
        End-effector position (task coordinates selected by ``task``), m.
    axes : (..., m, m) array
        Unit directions of the semi-axes, as columns.
    semi_axes : (..., m) array
        Semi-axis lengths in decreasing order: m/s per rad/s (velocity), N per N m (force), m/s^2
        per N m (dynamic); ``inf`` where the force ellipsoid is unbounded (at a singularity). The
        force ellipsoid's axes are the velocity ellipsoid's in reverse order.
    kind, task : str
    """

    centre: np.ndarray
    axes: np.ndarray
    semi_axes: np.ndarray
    kind: str
    task: str

    @property
    def matrix(self):
        """The quadratic form's matrix ``M`` with ``u^T M u = 1`` on the surface, (..., m, m)."""
        with np.errstate(divide="ignore"):
            inv2 = 1.0 / self.semi_axes**2
        return np.einsum("...ik,...k,...jk->...ij", self.axes, inv2, self.axes)

    def surface(self, n=24, scale=1.0):
        """Points of the surface (3-D tasks) or outline (2-D), ``(..., n, n, 3)`` or ``(..., n, 2)``, m.

        Parameters
        ----------
        n : int
            Resolution, in ``[2, 10000]``.
        scale : float
            Drawing scale (> 0): semi-axis ``s`` is drawn as ``scale * s`` metres.

        Returns
        -------
        ndarray
            ``(..., n, n, 3)`` surface points (3-D tasks) or ``(..., n, 2)`` outline points (2-D), m.

        Raises
        ------
        scara.errors.ScaraValueError
            If ``scale`` is not a real number in its range, or ``n`` is not an integer in its range.
        """
        n = int_index(n, "n", 2, 10_000)
        scale = real_scalar(scale, "scale", positive=True)
        m = self.semi_axes.shape[-1]
        r = np.where(np.isfinite(self.semi_axes), self.semi_axes, np.nan) * scale
        if m == 2:
            a = np.linspace(0, 2 * np.pi, n)
            unit = np.stack([np.cos(a), np.sin(a)], axis=-1)
        elif m == 3:
            u, v = np.meshgrid(np.linspace(0, 2 * np.pi, n), np.linspace(0, np.pi, n))
            unit = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1)
        else:
            raise ScaraValueError(f"surface needs a 2-D or 3-D task, got {m}-D")
        pts = np.einsum("...ij,...j,...kj->...ki" if m == 2 else "...ij,...j,...klj->...kli", self.axes, r, unit)
        return pts + (self.centre[..., None, :] if m == 2 else self.centre[..., None, None, :])


def ellipsoid(robot, q, kind="velocity", task="xyz"):
    """Velocity, force or dynamic manipulability ellipsoid at poses ``q``.

    Parameters
    ----------
    robot : Scara
    q : array_like, (..., 4)
        Joint positions.
    kind : {"velocity", "force", "dynamic"}
    task : {"xy", "xyz"}
        Rows of the positional Jacobian: the horizontal plane or 3-D position.

    Returns
    -------
    Ellipsoid

    Raises
    ------
    scara.errors.ScaraValueError
        If ``q`` is not a real array of its shape and range, or ``task`` or ``kind`` are not among
        their options.

    Examples
    --------
    >>> from scara import Scara
    >>> e = ellipsoid(Scara(), [0.0, 1.2, 0.5, 0.0])
    >>> f = ellipsoid(Scara(), [0.0, 1.2, 0.5, 0.0], kind="force")
    >>> bool(np.allclose(e.semi_axes * f.semi_axes[::-1], 1.0))
    True
    """
    if not isinstance(robot, Scara):
        raise ScaraValueError(f"robot must be a Scara, got {show(robot)} ({type(robot).__name__})")
    kind = choice(kind, "kind", KINDS)
    task = choice(task, "task", ("xy", "xyz"))
    q = real_array(q, "q", shape=(..., 4))
    J = robot.task_jacobian(q, task)
    centre = robot.fkine(q)[..., : len(TASKS[task]), 3]
    if kind == "dynamic":
        B = robot.inertia(q)
        J = np.swapaxes(np.linalg.solve(B, np.swapaxes(J, -1, -2)), -1, -2)  # J B^-1 (B symmetric)
    U, s, _ = np.linalg.svd(J)
    if kind == "force":
        with np.errstate(divide="ignore"):
            s = np.where(s > 1e-12 * s[..., :1], 1.0 / s, np.inf)
        U, s = U[..., ::-1], s[..., ::-1]
    return Ellipsoid(centre=centre, axes=U, semi_axes=s, kind=kind, task=task)
