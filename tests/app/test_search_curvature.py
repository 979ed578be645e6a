"""The design search's screen holds a candidate to the task's min_radius: a concave radius
below it fails the candidate, graded by its shortfall (checks/shortfall.py)."""

import math

import pytest
import yaml

from shapecli import tolerances as tol
from shapecli.app.search import screen
from shapecli.config.search import parse_search_space
from tests.app.test_search import HAND
from tests.design.test_planar_curvature import R, _jaw


def test_a_jaw_hollower_than_min_radius_fails_by_its_shortfall():
    """The hollow arc jaw (concave radius R whatever its free start) under min_radius
    1.1 R: every object touched as planned, the candidate fails by 1 + the shortfall of
    one decade's log10(1.1) (the profile's radius R to 1e-6)."""
    task = _jaw(True, 1.1 * R)
    task["contacts"][0]["start"] = {"search": [-1.0, 1.0]}
    space = parse_search_space(yaml.safe_dump(task, sort_keys=False), "jaw.yaml")
    e = screen(space, [0.3])
    spread = 1.0 - tol.SHORTFALL_FLOOR
    expect = 1.0 + tol.SHORTFALL_FLOOR + spread * math.log10(1.1) / tol.SHORTFALL_DECADES
    assert not e.passed and e.objective == pytest.approx(expect, rel=1e-5)
    assert e.failures[0].startswith("family 'arc': the working profile's concave radius")
    task["min_radius"] = 0.9 * R
    space = parse_search_space(yaml.safe_dump(task, sort_keys=False), "jaw.yaml")
    assert screen(space, [0.3]).passed


def test_a_hand_candidate_fails_a_cradle_tighter_than_min_radius():
    """The searched hand's passing candidate, its cradle round spheres of 0.75 in and more,
    fails under min_radius 5 in, scored among the failing (above 1)."""
    space = parse_search_space(HAND + "min_radius: 5\n", "hand.yaml")
    e = screen(space, [0.3, 40.0])
    assert not e.passed and 1.0 < e.objective < 2.0
    assert "working surface's concave radius" in e.failures[0]
    assert "below min_radius 5 in" in e.failures[0]


def test_a_hand_candidate_fails_a_contact_hollower_than_its_bound():
    """The same candidate under a bound on its grasp's curvature at the planned contacts:
    its cradle meets the smallest spheres at 0.71 of their curvature, so 0.65 fails it
    (by the mean shortfall of its spheres) and 1.2 passes it."""
    for bound, passes in ((0.65, False), (1.2, True)):
        text = HAND.replace("elevation_deg:", f"curvature: {{max_rel: {bound}}}, elevation_deg:")
        e = screen(parse_search_space(text, "hand.yaml"), [0.3, 40.0])
        assert e.passed is passes
        if not passes:
            assert 1.0 < e.objective < 2.0
            assert e.failures[0].startswith("grasp 'enveloping': 8 of 30 sampled spheres")
