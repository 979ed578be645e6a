"""Mechanisms: A(0) = I, SE(2) structure, motion field = d/dt of the pose (thesis §3.1)."""

import numpy as np
import pytest

from shapecli.mechanisms import PoseTable, Prismatic, Revolute, inverse_pose
from shapecli.mechanisms.base import apply

MECHANISMS = [
    Revolute(center=(3.0, -2.0), travel=(-1.0, 2.0)),
    Prismatic(direction=(0.6, -0.8), travel=(-5.0, 5.0)),
    PoseTable(
        t=(-2.0, -1.0, 0.0, 1.5, 3.0, 4.0),
        xy=((1.0, 2.0), (1.5, 2.2), (2.0, 2.0), (3.0, 1.0), (3.5, 0.0), (3.6, -1.0)),
        theta=(0.3, 0.2, 0.0, -0.4, -0.9, -1.1),
        travel=(-2.0, 4.0),
    ),
]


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


def test_revolute_is_counter_clockwise_about_center():
    mech = Revolute(center=(1.0, 1.0), travel=(-np.pi, np.pi))
    moved = apply(mech.pose(np.pi / 2), np.array([2.0, 1.0]))
    assert np.allclose(moved, [1.0, 2.0])
    assert np.allclose(apply(mech.pose(0.7), np.array([1.0, 1.0])), [1.0, 1.0])


def test_pose_table_reproduces_a_sampled_revolute():
    """A poses table sampled from a revolute joint is that joint, to spline accuracy."""
    c = np.array([2.0, -1.0])
    t = np.linspace(-1.0, 2.0, 61)
    ref = Revolute(center=tuple(c), travel=(-1.0, 2.0))
    frames = ref.pose(t)
    table = PoseTable(
        t=tuple(t), xy=tuple(map(tuple, frames[:, :2, 2])), theta=tuple(t), travel=(-1.0, 2.0)
    )
    ts = np.linspace(-0.9, 1.9, 200)
    assert np.max(np.abs(table.pose(ts) - ref.pose(ts))) < 1e-6
    p = np.random.default_rng(0).uniform(-3, 3, (200, 2))
    assert np.max(np.abs(table.velocity(p, ts) - ref.velocity(p, ts))) < 1e-5


def test_pose_table_normalises_to_identity_at_zero():
    table = PoseTable(
        t=(-1.0, 0.0, 1.0, 2.0),
        xy=((5, 5), (6, 5), (7, 6), (8, 8)),
        theta=(0.1, 0.5, 0.9, 1.0),
        travel=(-1.0, 2.0),
    )
    assert np.allclose(table.pose(0.0), np.eye(3), atol=1e-15)
