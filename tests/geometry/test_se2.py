"""SE(2) stacks (geometry/se2.py)."""

import numpy as np

from shapecli.geometry.se2 import rotation


def test_rotation_helper_is_counter_clockwise():
    assert np.allclose(rotation(np.pi / 2) @ [1, 0], [0, 1])
