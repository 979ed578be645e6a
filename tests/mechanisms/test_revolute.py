"""The revolute joint (mechanisms/revolute.py)."""

import numpy as np

from shapecli.geometry.se2 import apply
from shapecli.mechanisms import (
    Revolute,
)


def test_revolute_is_counter_clockwise_about_center():
    mech = Revolute(center=(1.0, 1.0), travel=(-np.pi, np.pi))
    moved = apply(mech.pose(np.pi / 2), np.array([2.0, 1.0]))
    assert np.allclose(moved, [1.0, 2.0])
    assert np.allclose(apply(mech.pose(0.7), np.array([1.0, 1.0])), [1.0, 1.0])
