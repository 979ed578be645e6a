"""A table of poses (mechanisms/poses.py): a sampled revolute joint is that joint, normalised
to the identity at t = 0."""

import numpy as np

from shapecli.mechanisms import (
    PoseTable,
    Revolute,
)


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
