"""Lying cylinders laid where the fingers touch them together (shapecli/design/lying.py):
the axis found against closed forms of the fingers' first touches, on the MLab finger
against first touches computed apart, and what it says when there is no such axis."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from shapecli.design import lying
from shapecli.errors import InfeasibleFamily
from shapecli.spec import Spec


def _grasp(**changes):
    fields = {
        "type": "prismatic_enveloping",
        "name": "logs",
        "radius": (0.5, 1.0),
        "samples": 6,
        "axis_x": "auto",
        "finger0": "auto",
        "elevation_deg": 20.0,
    }
    return Spec({**fields, **changes})


def _fake_touches(monkeypatch, t_of):
    """Finger k's first touch of the cylinders through x (deg) from ``t_of(k, x, r)``; its
    contact on the circle at 30 deg above the axis (finger 0's elevation follows)."""

    def touch(mechanism, surface, x0, r, finger):
        x = np.broadcast_to(x0, r.shape)
        psi = math.radians(30.0)
        point = np.stack([x + r * math.cos(psi), 0 * r, r + r * math.sin(psi)], -1)
        return SimpleNamespace(t=np.radians(t_of(finger, x, r)), point=point)

    monkeypatch.setattr(lying, "_touch", touch)


def test_the_axis_is_where_the_two_touches_meet(monkeypatch):
    """Closed forms: finger 0 touches at -40 x deg, finger 1 at 30 (x - r / 2)^3 / r - 10:
    the root of their difference to TOGETHER_DEG, for every radius at once."""

    def t_of(finger, x, r):
        return -40.0 * x if finger == 0 else 30.0 * (x - 0.5 * r) ** 3 / r - 10.0 - 20.0 * r

    _fake_touches(monkeypatch, t_of)
    found = lying.axis_from_first_touch(None, None, _grasp(), 3, palm_radius=2.0)
    x = np.array(found.axis_x)
    assert len(x) == lying.AXIS_RADII  # at evenly spaced radii, linear between
    r = np.linspace(0.5, 1.0, len(x))
    assert np.abs(t_of(0, x, r) - t_of(1, x, r)).max() <= lying.TOGETHER_DEG
    assert found.elevation_deg == pytest.approx([30.0] * 6, abs=1e-12)


def test_no_axis_where_finger_0_always_comes_first(monkeypatch):
    """Finger 0 ahead wherever the cylinder lies: a located error naming the radius, the
    range tried and the gap at its ends, asking for axis_x."""
    _fake_touches(monkeypatch, lambda k, x, r: (-50.0 if k == 0 else 10.0) + 0 * x)
    with pytest.raises(InfeasibleFamily) as err:
        lying.axis_from_first_touch(None, None, _grasp(), 3, palm_radius=2.0)
    text = str(err.value)
    assert "'logs.finger0', sample 0" in text
    assert "do not first touch the lying cylinder r = 0.5 at one configuration" in text
    assert "give axis_x" in text


@pytest.mark.slow
def test_the_mlab_lying_cylinders_are_met_by_every_finger_at_once(shipped):
    """tasks/mlab_hand.resolved.yaml (axis_x: auto): on the finger made without the lying
    strips, each finger's first touch computed apart is within TOGETHER_DEG of the others'
    at the radii the axis was solved at, within 0.05 deg at the samples between (on the
    palm's axis fingers 1 and 2 come over 30 deg first); finger 0's plan is its touch;
    made with fingers 1 and 2's strips the design's touch spread stays under 0.05 deg."""
    from shapecli.checks.first_contact3d import first_touch_spheres
    from shapecli.targets.hand_frame import to_finger0
    from shapecli.targets.hand_grasps import along_radius

    task = shipped.derived("mlab_hand.resolved")
    grasp = next(g for g in task.hand_spec.grasps if g.type == "prismatic_enveloping")
    without = shipped.solution("mlab_hand.resolved").surface
    assert len(grasp.axis_x) == lying.AXIS_RADII and min(grasp.axis_x) > 0  # towards finger 0

    def touches(x0, r):
        centres = np.stack([np.broadcast_to(x0, r.shape), 0 * r, r], -1)
        axes = np.broadcast_to([0.0, 1.0, 0.0], centres.shape)
        out = []
        for finger in (0, 1, 2):
            c, a = to_finger0(finger, centres, axes)
            out.append(first_touch_spheres(task.mechanism, without, c, r, axes=a))
        return out

    at = np.linspace(*grasp.radius, lying.AXIS_RADII)  # where the axis was solved for
    t = np.degrees([s.t for s in touches(np.asarray(grasp.axis_x), at)])
    assert np.ptp(t, axis=0).max() <= lying.TOGETHER_DEG + 1e-9
    r = np.linspace(*grasp.radius, grasp.samples)  # the samples: the axis linear between
    x = along_radius(grasp, grasp.axis_x, r)
    t = np.degrees([s.t for s in touches(x, r)])
    assert np.ptp(t, axis=0).max() < 0.05
    on_axis = np.degrees([s.t for s in touches(0.0, r)])
    assert (on_axis[0] - on_axis[1]).min() > 30.0
    finger0 = next(o for o in task.hand.objects if o.family == "lying.finger0")
    sampled = finger0.planned_points[finger0.sampled]
    assert np.abs(sampled - touches(x, r)[0].point).max() < 1e-9
    rows = shipped.outcome("mlab_hand.resolved").design_dict["checks"]["touch_spread"]
    (spread,) = [row["largest_spread_deg"] for row in rows if row["grasp"] == "lying"]
    assert spread < 0.05
