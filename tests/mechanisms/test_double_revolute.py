"""Two revolute joints in series (mechanisms/double_revolute.py)."""

from __future__ import annotations

import numpy as np

from shapecli.geometry.se2 import apply
from shapecli.geometry.se3 import axis_rotation
from tests.helpers import spatial_mechanisms


def test_double_revolute_is_the_series_composition():
    mech = spatial_mechanisms()["double_revolute"]
    t = 0.8
    # carry the second axis with the first link, then turn about it by ratio t
    A1 = mech.first.pose(t)
    k2 = A1[:3, :3] @ np.asarray(mech.second.axis)
    c2 = apply(A1, np.asarray(mech.second.point))
    R2 = axis_rotation(k2, 0.5 * t)
    p = np.array([1.0, 2.0, 3.0])
    expected = c2 + R2 @ (apply(A1, p) - c2)
    assert np.allclose(apply(mech.pose(t), p), expected, atol=1e-14)
