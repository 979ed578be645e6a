"""The graded score of a failing design (shapecli.checks.shortfall) that the design search
follows: zero when passing, more the further an object misses its limits."""

from __future__ import annotations

import math

from shapecli import tolerances as tol
from shapecli.checks.shortfall import excess_shortfall, mean_shortfall, object_shortfall


def test_shortfall_grows_with_the_decades_over_the_limit():
    assert excess_shortfall(0.4, 0.5) == 0.0
    assert excess_shortfall(0.5, 0.5) == 0.0
    just = excess_shortfall(0.5000001, 0.5)
    assert abs(just - tol.SHORTFALL_FLOOR) < 1e-6  # any failure weighs the floor
    one = excess_shortfall(5.0, 0.5)  # one decade over
    spread = 1.0 - tol.SHORTFALL_FLOOR
    assert abs(one - (tol.SHORTFALL_FLOOR + spread / tol.SHORTFALL_DECADES)) < 1e-12
    assert just < one < excess_shortfall(50.0, 0.5) < 1.0
    assert excess_shortfall(0.5 * 10**tol.SHORTFALL_DECADES * 10, 0.5) == 1.0
    assert excess_shortfall(math.nan, 0.5) == 1.0


def test_an_object_scores_its_worst_error_and_unmeasured_failures_count_fully():
    assert object_shortfall(True, (5.0, 7.0)) == 0.0
    assert object_shortfall(False, (0.5, 10.0)) == excess_shortfall(10.0, 1.0)
    # failed with every error inside its limit (the palm or the body first): no error to
    # follow, counts as a full failure; so does a never-touched object (NaN errors)
    assert object_shortfall(False, (0.5, 0.2)) == 1.0
    assert object_shortfall(False, (math.nan, math.nan)) == 1.0
    assert mean_shortfall([0.0, 1.0, 0.5]) == 0.5
    assert mean_shortfall([]) == 0.0
