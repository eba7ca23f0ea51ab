"""Manipulability ellipsoids: the quadratic forms, reciprocity, and the sets they bound."""

import numpy as np
import pytest
from states import random_states

from scara import Scara, ScaraValueError
from scara.manipulability import ellipsoid


@pytest.fixture(scope="module")
def robot():
    return Scara()


@pytest.fixture(scope="module")
def poses():
    q, _, _ = random_states(50, seed=40)
    q[:, 1] = np.clip(np.abs(q[:, 1]), 0.2, np.pi - 0.2)  # away from the singularities
    return q


def test_velocity_ellipsoid_bounds_the_image_of_the_unit_sphere(robot, poses):
    """v = J qd with ||qd|| = 1 lies inside v^T M v <= 1, touching it where qd is in J's row space."""
    rng = np.random.default_rng(41)
    e = ellipsoid(robot, poses, "velocity")
    J = robot.task_jacobian(poses, "xyz")
    qd = rng.normal(size=(50, 500, 4))
    qd /= np.linalg.norm(qd, axis=-1, keepdims=True)
    v = np.einsum("nij,nkj->nki", J, qd)
    form = np.einsum("nki,nij,nkj->nk", v, e.matrix, v)
    assert form.max() <= 1 + 1e-12
    # along each axis the farthest image point sits at the semi-axis length
    for n in range(50):
        reach = np.abs(v[n] @ e.axes[n]).max(axis=0)
        assert np.all(reach <= e.semi_axes[n] * (1 + 1e-12))
    # the right singular vectors map onto the semi-axes exactly
    _, s, Vt = np.linalg.svd(J)
    assert np.allclose(np.linalg.norm(np.einsum("nij,nkj->nki", J, Vt[:, :3, :]), axis=-1), e.semi_axes)
    assert np.allclose(e.matrix, np.linalg.inv(J @ np.swapaxes(J, -1, -2)))


def test_force_ellipsoid_is_reciprocal(robot, poses):
    v = ellipsoid(robot, poses, "velocity")
    f = ellipsoid(robot, poses, "force")
    assert np.allclose(v.semi_axes * f.semi_axes[:, ::-1], 1.0, rtol=1e-12)
    assert np.allclose(np.abs(np.einsum("nij,nij->nj", v.axes, f.axes[:, :, ::-1])), 1.0)  # same directions
    J = robot.task_jacobian(poses, "xyz")
    assert np.allclose(f.matrix, J @ np.swapaxes(J, -1, -2))


def test_dynamic_ellipsoid_is_the_image_of_unit_torques(robot, poses):
    rng = np.random.default_rng(42)
    e = ellipsoid(robot, poses, "dynamic")
    J = robot.task_jacobian(poses, "xyz")
    B = robot.inertia(poses)
    tau = rng.normal(size=(50, 300, 4))
    tau /= np.linalg.norm(tau, axis=-1, keepdims=True)
    qdd = np.linalg.solve(B[:, None], tau[..., None])[..., 0]
    a = np.einsum("nij,nkj->nki", J, qdd)
    form = np.einsum("nki,nij,nkj->nk", a, e.matrix, a)
    assert form.max() <= 1 + 1e-10 and form.max() > 0.9  # bounded, and the bound is nearly reached


def test_singular_poses(robot):
    stretched = [0.3, 0.0, 0.5, 0.0]
    v = ellipsoid(robot, stretched, "velocity")
    f = ellipsoid(robot, stretched, "force")
    assert v.semi_axes[-1] < 1e-12  # flat: no velocity along the arm
    assert np.isinf(f.semi_axes[0])  # any force along the arm is balanced by the structure
    radial = np.array([np.cos(0.3), np.sin(0.3), 0.0])
    assert abs(abs(v.axes[:, -1] @ radial) - 1) < 1e-12


def test_semi_axes_in_the_plane_match_the_two_link_arm(robot):
    """Top view: the xy ellipse of the SCARA equals the planar two-link arm's."""
    q = np.array([0.4, 1.1, 0.5, 0.0])
    a1, a2 = robot.params.a1, robot.params.a2
    s1, s12, c1, c12 = np.sin(0.4), np.sin(1.5), np.cos(0.4), np.cos(1.5)
    J2 = np.array([[-a1 * s1 - a2 * s12, -a2 * s12], [a1 * c1 + a2 * c12, a2 * c12]])
    assert np.allclose(ellipsoid(robot, q, task="xy").semi_axes, np.linalg.svd(J2, compute_uv=False))


def test_bad_ellipsoid_input(robot):
    with pytest.raises(ScaraValueError, match="kind must be one of"):
        ellipsoid(robot, [0, 1, 0.5, 0], kind="acceleration")
    with pytest.raises(ScaraValueError, match=r"task must be one of \('xy', 'xyz'\), got 'xyzphi'"):
        ellipsoid(robot, [0, 1, 0.5, 0], task="xyzphi")
