"""The first-touch bracket's refinement (checks.first_contact.first_touch_configuration):
each obstacle's touch to the tolerance, on smooth, kinked and flat gaps, in a few probes
where the gap is smooth and never many more than bisection's where it is not."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapecli import tolerances as tol
from shapecli.checks.first_contact import first_touch_configuration

GRID = np.linspace(0.0, 1.0, 65)
WIDTH = tol.FIRST_CONTACT_TOL_REL * (GRID[-1] - GRID[0])
BISECTION = math.ceil(math.log2((GRID[1] - GRID[0]) / WIDTH))  # probes from a grid step

GAPS = {  # (gap of t, its root, most probes)
    "smooth": (
        lambda t, r: (r - t) * (1.0 + 3.0 * (r - t) ** 2) + 0.2 * (r - t) ** 2,
        0.4111111,
        8,
    ),
    # a kink just before the touch: the nearest point jumps there
    "kinked": (lambda t, r: (r - t) + 5.0 * np.maximum(r - 0.003 - t, 0.0), 0.2521, 10),
    # a gap as flat as a cube before the touch
    "flat": (
        lambda t, r: np.where(t < r, (r - t) ** 3, 0.5 * (r - t)),
        0.7023456789,
        BISECTION + 8,
    ),
}


@pytest.mark.parametrize("name", GAPS)
def test_a_touch_is_found_to_the_tolerance_in_few_probes(name):
    gap, root, most = GAPS[name]
    probes = []

    def counted(t):
        probes.append(t)
        return gap(t, root)

    screened = (root - GRID)[None, :]  # the grid's exact sign
    t, found, overlapping = first_touch_configuration(GRID, screened, counted)
    assert found.all() and not overlapping.any()
    assert abs(float(t[0]) - root) <= WIDTH
    assert len(probes) <= most


def test_no_touch_and_an_overlap_are_left_alone():
    screened = np.array([np.ones(GRID.size), -np.ones(GRID.size)])
    t, found, overlapping = first_touch_configuration(GRID, screened, lambda t: np.ones(2))
    assert not found.any() and overlapping.tolist() == [False, True]
    assert np.all(np.isfinite(t))
