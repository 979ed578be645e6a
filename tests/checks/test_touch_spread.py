"""The fingers' first touches per object (checks/touch_spread.py): the largest spread of a
grasp's per-finger strips, none for a shared strip, NaN where a finger never touches."""

import math
from types import SimpleNamespace

import pytest

from shapecli.checks.touch_spread import touch_spreads


def _check(family, finger, t_deg, size, sampled=True):
    return SimpleNamespace(
        family=family,
        finger=finger,
        t=math.radians(t_deg),
        size=size,
        sampled=sampled,
        kind="cylinder",
        axis=None,
        size_label="r",
    )


def test_the_largest_spread_over_a_grasps_sampled_objects():
    checks = [
        _check("lying.finger0", 0, -1.0, 0.75),
        _check("lying.finger0", 0, -5.0, 0.9, sampled=False),
        _check("lying.finger0", 0, -9.0, 1.0),
        _check("lying.finger1", 1, -30.0, 0.75),
        _check("lying.finger1", 1, -80.0, 0.9, sampled=False),  # between samples: not counted
        _check("lying.finger1", 1, -50.0, 1.0),
        _check("lying.finger2", 2, -29.0, 0.75),
        _check("lying.finger2", 2, -80.0, 0.9, sampled=False),
        _check("lying.finger2", 2, -52.0, 1.0),
        _check("balls", 0, -3.0, 1.0),  # one strip every finger shares: all touch at once
    ]
    (row,) = touch_spreads(checks)
    assert row["grasp"] == "lying" and row["objects"] == 2
    assert row["largest_spread_deg"] == pytest.approx(43.0)
    assert row["at"] == "cylinder r = 1"
    assert row["fingers"] == pytest.approx({"0": -9.0, "1": -50.0, "2": -52.0})


def test_a_finger_that_never_touches_makes_the_spread_unknown():
    checks = [_check("g.finger0", 0, -1.0, 1.0), _check("g.finger1", 1, math.nan, 1.0)]
    (row,) = touch_spreads(checks)
    assert row["largest_spread_deg"] is None
    assert row["fingers"] == {"0": pytest.approx(-1.0), "1": None}


@pytest.mark.slow
def test_the_mlab_hand_records_its_lying_cylinders_touch_spread(shipped):
    """design.json's checks.touch_spread against the file's own first touches: the lying
    cylinders laid where the three fingers touch them at once (axis_x: auto; the spread
    the file's rows give), the pinch's two fingers alike."""
    data = shipped.outcome("mlab_hand.resolved").design_dict
    rows = {r["grasp"]: r for r in data["checks"]["touch_spread"]}
    assert set(rows) == {"lying", "pinch"}
    by_family: dict = {}
    for c in data["checks"]["first_contact"]:
        if c["family"].startswith("lying.") and c["sampled"]:
            by_family.setdefault(c["family"], []).append(c["t_deg"])
    spreads = [max(ts) - min(ts) for ts in zip(*by_family.values(), strict=True)]
    assert rows["lying"]["largest_spread_deg"] == pytest.approx(max(spreads), abs=1e-9)
    assert rows["lying"]["largest_spread_deg"] < 0.05
    assert rows["pinch"]["largest_spread_deg"] < 1e-6
