"""Swept keep-outs (shapecli.geometry.sweep): the design search's coarse sweep, convex
hulls between poses far apart, holds the full sweep of finely sampled poses and is barely
bigger."""

import numpy as np

from shapecli.geometry.sweep import swept_hulls, swept_region
from shapecli.mechanisms import Prismatic, Revolute


def test_the_hull_sweep_holds_the_fine_sweep():
    palm = np.array([[-40.0, -6.0], [40.0, -6.0], [40.0, 0.0], [-40.0, 0.0]])
    for mechanism, used in (
        (Revolute(center=(45.0, -10.0), travel=(-0.7, 1.6)), (-0.7, 0.9)),
        (Prismatic(direction=(-1.0, 0.0), travel=(-10.0, 60.0)), (-10.0, 40.0)),
    ):
        fine = swept_region(mechanism.pose, used, palm, 0.3)
        coarse = swept_hulls(mechanism.pose, used, palm, 0.3, 3.0)
        assert (fine - coarse).area() <= 1e-6 * fine.area()
        assert coarse.area() <= 1.01 * fine.area()
