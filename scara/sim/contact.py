"""An elastically compliant plane: the contact environment of the force-control chapter.

The plane passes through a point ``p0`` with unit normal ``n`` pointing out of the material, into the
free space where the robot works. The end-effector at ``p`` penetrates it by

``delta = (p0 - p) . n``   (m, > 0 inside the material),

and while ``delta > 0`` the plane pushes the end-effector back along ``n`` with a spring and a damper:

``h_f = max(0, K_e delta - D_e (pd . n)) n``   (N),

and zero when apart. The ``max`` keeps the damper from pulling: a plane only pushes. The plane is
frictionless (no force along it) and exerts no moment.

Sign convention: :func:`plane_environment` returns, as every environment of the engine does, the wrench
the plane exerts **on the end-effector** (``SimResult.h``). The force-control chapter follows the
textbook (Siciliano et al., *Robotics: Modelling, Planning and Control*, ch. 9) and speaks of the
contact force ``f_e = -h_f``, the force the end-effector exerts **on the plane**, so that pushing into
the plane is ``f_e = K_e delta (-n)``: for the book's plane (a ceiling, ``n = -z0``), pushing up with
40 N is ``f_e = [0, 0, 40]`` N, the report's reference.

The default plane (:class:`Plane`) is horizontal, 1 cm below the start of the report's path
(``z = 0.52`` m), with the material above: the path starts 1 cm inside it, leaves it near 2.5 s, enters
it again as it climbs to 0.647 m (8.5-17.5 s, up to 13.7 cm deep) and touches it at the end.
"""

from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import _numba_cache  # first: chooses where numba caches
from ..errors import ScaraValueError
from ..loop_interface import ENV_SIG
from ..validate import real_array, real_scalar

__all__ = ["Plane", "plane_environment", "plane_force", "PLANE_PARAMS", "point_spring"]

PLANE_PARAMS = 8
"""Length of the flat parameters of :func:`plane_environment`: ``[p0 (3), n (3), K_e, D_e]``."""


@njit(ENV_SIG, cache=_numba_cache.ENABLED)
def plane_environment(t, q, qd, x, xd, params, h):
    """Wrench of a compliant plane on the end-effector (signature :data:`~scara.loop_interface.ENV_SIG`).

    ``params = [p0_x, p0_y, p0_z, n_x, n_y, n_z, K_e, D_e]`` (m, unit vector, N/m, N s/m).

    Its arguments are every environment's, documented once with
    :data:`scara.loop_interface.ENV_SIG` (the table in :mod:`scara.loop_interface`).
    """
    delta = 0.0
    rate = 0.0
    for i in range(3):
        delta += (params[i] - x[i]) * params[3 + i]
        rate += xd[i] * params[3 + i]
    f = 0.0
    if delta > 0.0:
        f = params[6] * delta - params[7] * rate
        if f < 0.0:
            f = 0.0
    for i in range(3):
        h[i] = f * params[3 + i]
        h[3 + i] = 0.0


@njit(ENV_SIG, cache=_numba_cache.ENABLED)
def point_spring(t, q, qd, x, xd, params, h):
    """A spring from a point to the end-effector (signature :data:`~scara.loop_interface.ENV_SIG`).

    ``params = [p_x, p_y, p_z, K_s, f_max]``: the force on the end-effector is ``K_s (p - x)`` (N), its
    magnitude capped at ``f_max``; ``K_s = 0`` releases it. A hand dragging the tip through a rubber band.

    Its arguments are every environment's, documented once with
    :data:`scara.loop_interface.ENV_SIG` (the table in :mod:`scara.loop_interface`).
    """
    f0 = params[3] * (params[0] - x[0])
    f1 = params[3] * (params[1] - x[1])
    f2 = params[3] * (params[2] - x[2])
    norm = np.sqrt(f0 * f0 + f1 * f1 + f2 * f2)
    scale = 1.0
    if norm > params[4]:
        scale = params[4] / norm
    h[0] = scale * f0
    h[1] = scale * f1
    h[2] = scale * f2
    for i in range(3, 6):
        h[i] = 0.0


def _vec3(name, value):
    return np.array(real_array(value, name, shape=(3,)))


@dataclass(frozen=True)
class Plane:
    """A compliant, frictionless plane (see the module docstring).

    Parameters
    ----------
    point : 3 floats
        A point of the undeformed surface, base frame, m. Default ``(0.766, 0.566, 0.51)``: 1 cm below the
        start of the report's path.
    normal : 3 floats
        Normal pointing out of the material (towards the robot's free side); normalised here, must not be
        zero. Default ``(0, 0, -1)``: the material is above, a ceiling.
    stiffness : float
        ``K_e``, N/m, > 0. Default 5000 N/m (40 N at 8 mm).
    damping : float
        ``D_e``, N s/m, >= 0. Default 20 N s/m.

    Examples
    --------
    >>> p = Plane(normal=(0, 0, -2))
    >>> p.normal, p.as_array()[6:].tolist()
    ((0.0, 0.0, -1.0), [5000.0, 20.0])
    """

    point: tuple = (0.76568542, 0.56568542, 0.51)
    normal: tuple = (0.0, 0.0, -1.0)
    stiffness: float = 5000.0
    damping: float = 20.0

    def __post_init__(self):
        p = _vec3("point", self.point)
        n = _vec3("normal", self.normal)
        norm = float(np.linalg.norm(n))
        if not norm > 1e-12:
            raise ScaraValueError(f"normal must be a non-zero vector, got {self.normal!r}")
        n = n / norm
        for name in ("stiffness", "damping"):
            object.__setattr__(self, name, real_scalar(getattr(self, name), name))
        if not self.stiffness > 0:
            raise ScaraValueError(f"stiffness must be > 0 N/m (a plane that pushes back), got {self.stiffness!r}")
        if self.damping < 0:
            raise ScaraValueError(f"damping must be >= 0 N s/m, got {self.damping!r}")
        object.__setattr__(self, "point", tuple(float(v) for v in p))
        object.__setattr__(self, "normal", tuple(float(v) for v in n))

    def as_array(self):
        """Flat parameters ``[p0 (3), n (3), K_e, D_e]`` (8,) for :func:`plane_environment`.

        Returns
        -------
        (8,) ndarray
            ``[p0 (3), n (3), K_e, D_e]``.
        """
        return np.array([*self.point, *self.normal, self.stiffness, self.damping])

    def penetration(self, p):
        """Depth ``(p0 - p) . n`` of points in the material, m (negative when apart).

        Parameters
        ----------
        p : (..., >= 3) array
            Points (extra columns such as ``phi`` are ignored), m.

        Returns
        -------
        ndarray
            Depth in the material, m, the points' leading shape.
        """
        p = np.asarray(p, dtype=float)[..., :3]
        return (np.asarray(self.point) - p) @ np.asarray(self.normal)

    def height(self, p):
        """Distance of points from the surface on the free side, m (``-penetration``).

        Parameters
        ----------
        p : (..., >= 3) array
            Points, m.

        Returns
        -------
        ndarray
            Height above the surface, m, the points' leading shape.
        """
        return -self.penetration(p)

    def check_force(self, f_d, tol=1e-9):
        """Validate a desired contact force exerted by the end-effector on the plane.

        A frictionless plane only resists pushes along its normal: ``f_d`` must be ``-|f_d| n``.

        Parameters
        ----------
        f_d : 3 floats
            The force, N.
        tol : float
            Relative tolerance on its component along the plane.

        Returns
        -------
        (3,) float array

        Raises
        ------
        ScaraValueError
            If ``f_d`` has a component along the plane (it cannot be produced), points out of the plane
            (pulling), or is zero.
        """
        f = _vec3("f_d", f_d)
        n = np.asarray(self.normal)
        push = -float(f @ n)
        tangential = f + push * n
        mag = float(np.linalg.norm(f))
        if mag == 0.0:
            raise ScaraValueError("f_d must be a non-zero force pushing into the plane, got [0, 0, 0]")
        if np.linalg.norm(tangential) > tol * max(mag, 1.0) + 1e-9:
            raise ScaraValueError(
                f"f_d = {f.tolist()} N has a component {tangential.round(6).tolist()} N along the plane, which a "
                f"frictionless plane (normal {list(self.normal)}) cannot produce"
            )
        if push <= 0:
            raise ScaraValueError(
                f"f_d = {f.tolist()} N pulls away from the plane (normal {list(self.normal)} points out of it): "
                "a plane can only be pushed, f_d must point into it"
            )
        return f


def plane_force(plane, x, xd):
    """Force the end-effector exerts on ``plane``, ``f_e = -h_f``, N (..., 3).

    The same law as :func:`plane_environment`, vectorised in numpy (for checks and plots).

    Parameters
    ----------
    plane : Plane
    x, xd : (..., >= 3) arrays
        End-effector positions (m) and velocities (m/s).

    Returns
    -------
    ndarray
        ``f_e``, ``(..., 3)``, N.
    """
    x = np.asarray(x, dtype=float)[..., :3]
    xd = np.asarray(xd, dtype=float)[..., :3]
    n = np.asarray(plane.normal)
    delta = (np.asarray(plane.point) - x) @ n
    f = np.where(delta > 0, np.maximum(0.0, plane.stiffness * delta - plane.damping * (xd @ n)), 0.0)
    return -f[..., None] * n
