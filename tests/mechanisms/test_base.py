"""The Mechanism protocol (mechanisms/base.py) on one mechanism of each kind: A(0) = I,
SE(2) and SE(3) structure, motion field = d/dt of the pose (thesis §3.1, docs/conventions.md
§3)."""

import numpy as np
import pytest

from shapecli.geometry.se2 import apply, inverse_pose
from tests.helpers import MECHANISMS, spatial_mechanisms


@pytest.mark.parametrize("mech", MECHANISMS, ids=lambda m: m.kind)
def test_identity_at_zero(mech):
    assert np.allclose(mech.pose(0.0), np.eye(3), atol=1e-15)


@pytest.mark.parametrize("mech", MECHANISMS, ids=lambda m: m.kind)
def test_pose_is_rigid_and_vectorised(mech):
    t = np.linspace(*mech.travel, 7).reshape(7, 1)
    A = mech.pose(t)
    assert A.shape == (7, 1, 3, 3)
    R = A[..., :2, :2]
    assert np.allclose(R @ np.swapaxes(R, -1, -2), np.eye(2), atol=1e-14)
    assert np.allclose(np.linalg.det(R), 1.0)
    assert np.allclose(A[..., 2, :], [0, 0, 1])
    assert np.allclose(inverse_pose(A) @ A, np.eye(3), atol=1e-13)


@pytest.mark.parametrize("mech", MECHANISMS, ids=lambda m: m.kind)
def test_velocity_matches_central_difference_of_pose(mech):
    rng = np.random.default_rng(1)
    lo, hi = mech.travel
    t = rng.uniform(lo + 0.1, hi - 0.1, 50)
    p = rng.uniform(-10, 10, (50, 2))
    h = 1e-5
    # The effector particle at p at configuration t is q = A(t)^-1 p; its velocity is
    # d/dt A(t) q, approximated by a central difference (error O(h^2) ~ 1e-10).
    q = apply(inverse_pose(mech.pose(t)), p)
    fd = (apply(mech.pose(t + h), q) - apply(mech.pose(t - h), q)) / (2 * h)
    assert np.max(np.abs(mech.velocity(p, t) - fd)) <= 1e-7


@pytest.mark.parametrize("name", ["revolute3d", "double_revolute", "poses3d"])
def test_reference_configuration_is_identity(name):
    mech = spatial_mechanisms()[name]
    assert np.allclose(mech.pose(0.0), np.eye(4), atol=1e-14)
    T = mech.pose(np.linspace(*mech.travel, 7))
    assert T.shape == (7, 4, 4)
    R = T[:, :3, :3]
    assert np.allclose(R @ np.swapaxes(R, 1, 2), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0)


@pytest.mark.parametrize("name", ["revolute3d", "double_revolute", "poses3d"])
def test_motion_field_is_the_pose_derivative(name):
    """v(p, t) = dA/dt A^-1 p by central differences (h = 1e-6: error ~h^2, round-off
    ~eps/h, both below 1e-8 here)."""
    mech = spatial_mechanisms()[name]
    rng = np.random.default_rng(5)
    p = rng.normal(size=(6, 3)) * 2.0
    h = 1e-6
    for t in (-0.7, 0.0, 0.4, 1.3):
        A_inv = inverse_pose(mech.pose(t))
        q = apply(A_inv, p)  # the effector points at p at configuration t
        fd = (apply(mech.pose(t + h), q) - apply(mech.pose(t - h), q)) / (2 * h)
        assert np.allclose(mech.velocity(p, np.full(len(p), t)), fd, atol=1e-7)
