"""The spatial revolute joint (mechanisms/revolute3d.py): the MLab finger's axis closes it
towards the palm (docs/conventions.md §6)."""

from __future__ import annotations

import numpy as np
import pytest

from shapecli.geometry.se2 import apply
from tests.helpers import spatial_mechanisms


def test_revolute3d_closes_the_mlab_finger_towards_the_palm():
    """docs/conventions.md §6: axis R_z(phi)(0, -1, 0) through the rim: t > 0 turns the upright
    finger towards the palm's centre."""
    finger = spatial_mechanisms()["revolute3d"]
    tip = np.array([2.0, 0.0, 3.0])
    moved = apply(finger.pose(0.3), tip)
    assert moved[0] < 2.0 and moved[1] == pytest.approx(0.0, abs=1e-15)
    assert np.linalg.norm(moved - [2, 0, 0.25]) == pytest.approx(2.75, rel=1e-14)
