"""The elliptic trammel (mechanisms/elliptic_trammel.py)."""

import numpy as np

from shapecli.geometry.se2 import apply
from tests.helpers import MECHANISMS


def test_trammel_midpoint_traces_a_circle():
    mech = MECHANISMS[5]
    t = np.linspace(*mech.travel, 1001)
    m = mech.midpoint(t)
    r = np.linalg.norm(m - np.asarray(mech.origin), axis=1)
    assert np.max(np.abs(r - mech.length / 2)) <= 1e-12
    # and the rod's frame origin (moved by the pose from t = 0) is that midpoint
    moved = apply(mech.pose(t), mech.midpoint(0.0))
    assert np.max(np.abs(moved - m)) <= 1e-12
    # rod ends stay on their guides
    p1, p2 = mech.ends(t)
    assert np.allclose(p1[:, 1], mech.origin[1]) and np.allclose(p2[:, 0], mech.origin[0])
