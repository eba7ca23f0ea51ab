"""The compliant plane: its force law, its validation, and how the engine applies it."""

import numpy as np
import pytest

from scara import Scara
from scara.errors import ScaraValueError
from scara.experiments import interaction as fc
from scara.sim.contact import Plane, plane_environment, plane_force


def _env(plane, x, xd):
    h = np.zeros(6)
    z4 = np.zeros(4)
    plane_environment(0.0, z4, z4, np.append(x, 0.0), np.append(xd, 0.0), plane.as_array(), h)
    return h


def test_plane_validation():
    assert Plane(normal=(0, 3, 4)).normal == pytest.approx((0.0, 0.6, 0.8))
    for kw, word in [({"stiffness": 0.0}, "stiffness"), ({"stiffness": -5.0}, "stiffness"),
                     ({"normal": (0, 0, 0)}, "normal"), ({"damping": -1.0}, "damping"),
                     ({"point": (1, 2)}, "point"), ({"stiffness": np.nan}, "stiffness")]:
        with pytest.raises(ScaraValueError, match=word):
            Plane(**kw)


def test_force_law_inside_outside_and_never_pulling():
    plane = Plane(point=(0, 0, 0.5), normal=(0, 0, -1), stiffness=4000.0, damping=50.0)
    # 2 mm into the ceiling, at rest: pushed down by K_e delta = 8 N
    h = _env(plane, [0.3, 0.1, 0.502], [0, 0, 0])
    assert h == pytest.approx([0, 0, -8.0, 0, 0, 0])
    # moving further in at 0.1 m/s: the damper adds D_e * 0.1 = 5 N
    assert _env(plane, [0.3, 0.1, 0.502], [0, 0, 0.1])[2] == pytest.approx(-13.0)
    # leaving fast: the damper would pull (8 - 50 * 0.5 < 0): the force is zero, not negative
    assert np.all(_env(plane, [0.3, 0.1, 0.502], [0, 0, -0.5]) == 0.0)
    # outside, whatever the speed
    assert np.all(_env(plane, [0.3, 0.1, 0.499], [0, 0, 1.0]) == 0.0)
    # frictionless: sliding along the plane changes nothing
    assert _env(plane, [0.3, 0.1, 0.502], [1.0, -2.0, 0])[2] == pytest.approx(-8.0)


def test_tilted_plane_matches_numpy_law():
    rng = np.random.default_rng(7)
    plane = Plane(point=(0.5, 0.2, 0.55), normal=(0.3, -0.2, 1.0), stiffness=2500.0, damping=30.0)
    x = rng.uniform([0.3, 0.0, 0.45], [0.7, 0.4, 0.65], size=(200, 3))
    xd = rng.normal(scale=0.3, size=(200, 3))
    f = plane_force(plane, x, xd)
    inside = plane.penetration(x) > 0
    assert 20 < inside.sum() < 180
    for k in range(200):
        h = _env(plane, x[k], xd[k])
        assert -h[:3] == pytest.approx(f[k], abs=1e-12)
        # the plane pushes along its normal only, out of the material
        assert h[:3] @ np.asarray(plane.normal) >= 0.0
        assert np.linalg.norm(np.cross(h[:3], plane.normal)) < 1e-9
    assert np.all(np.linalg.norm(f[~inside], axis=1) == 0.0)


def test_check_force():
    plane = Plane()  # ceiling: pushing up is pushing into it
    assert plane.check_force([0, 0, 40]).tolist() == [0.0, 0.0, 40.0]
    with pytest.raises(ScaraValueError, match="along the plane"):
        plane.check_force([5, 0, 40])
    with pytest.raises(ScaraValueError, match="pulls away"):
        plane.check_force([0, 0, -40])
    with pytest.raises(ScaraValueError, match="non-zero"):
        plane.check_force([0, 0, 0])
    tilted = Plane(normal=(0, -1, -1))
    assert tilted.check_force([0, 20, 20]) is not None


def test_engine_applies_the_plane_sign_and_zero_out_of_contact():
    """Along the whole path under impedance control: force only in contact, pushing into the plane."""
    r = fc.impedance_control()
    plane = fc.make_plane()
    f = r.extras["f_e"]
    depth = plane.penetration(r.x[:, :3])
    assert np.all(f[depth <= 0] == 0.0)
    # the end-effector pushes into the ceiling: f_e along -n = +z0, never the other way, no tangential part
    assert np.all(f[:, 2] >= 0.0) and np.all(f[:, :2] == 0.0)
    # contact and separation both happen along the path
    assert (depth > 0).mean() > 0.2 and (depth < 0).mean() > 0.2
    # f_e = max(0, K_e delta + D_e delta_dot) recomputed from the logged states
    xd = np.einsum("nij,nj->ni", Scara().analytic_jacobian(r.q), r.qd)
    assert np.allclose(f, plane_force(plane, r.x, xd), atol=1e-9)
    # the result's wrench is the environment's on the tip: the opposite of f_e
    assert np.array_equal(r.h[:, :3], -f)
