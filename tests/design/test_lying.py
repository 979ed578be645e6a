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
    """Finger k's first touch of the cylinders through x (deg) from ``t_of(k, x, r)`` (NaN:
    it never touches), its contact on the circle at 30 deg above the axis; returns the
    calls made, (finger, x) each."""
    calls = []

    def touch(mechanism, surface, x0, r, finger):
        x = np.broadcast_to(x0, r.shape).astype(float)
        calls.append((finger, x.copy()))
        psi = math.radians(30.0)
        point = np.stack([x + r * math.cos(psi), 0 * r, r + r * math.sin(psi)], -1)
        return SimpleNamespace(t=np.radians(t_of(finger, x, r)), point=point)

    monkeypatch.setattr(lying, "_touch", touch)
    return calls


def _steep(finger, x, r):
    """Finger 0 at -40 x deg, finger 1 at 60 e^(8 x) - 100 r deg: a gap steep on one side
    of its root and flat on the other, where plain false position keeps one end for tens
    of rounds (its root on either side of the palm's axis over r 0.5..1)."""
    return -40.0 * x if finger == 0 else 60.0 * np.exp(8.0 * x) - 100.0 * r


def test_the_axis_is_where_the_two_touches_meet(monkeypatch):
    """Closed forms (:func:`_steep`): the root of the two touches' difference to
    TOGETHER_DEG at every axis radius at once, in a handful of rounds (Illinois: plain
    false position needs over 40 touches here); finger 0's elevation is then measured with
    the cylinders at the found axis, linear between its radii."""
    from shapecli.targets.hand_grasps import along_radius

    calls = _fake_touches(monkeypatch, _steep)
    grasp = _grasp()
    found = lying.axis_from_first_touch(None, None, grasp, 3, palm_radius=2.0)
    x = np.array(found.axis_x)
    assert len(x) == lying.AXIS_RADII  # at evenly spaced radii, linear between
    r = np.linspace(0.5, 1.0, len(x))
    assert np.abs(_steep(0, x, r) - _steep(1, x, r)).max() <= lying.TOGETHER_DEG
    assert (x < 0).any() and (x > 0).any()
    assert len(calls) <= 30
    finger, at = calls[-1]  # finger 0's elevation: its touch at the found axis
    samples = np.linspace(0.5, 1.0, grasp.samples)
    assert finger == 0 and np.allclose(at, along_radius(found, found.axis_x, samples))
    assert found.elevation_deg == pytest.approx([30.0] * grasp.samples, abs=1e-12)


def test_a_finger_that_cannot_reach_the_far_end_brings_it_nearer(monkeypatch):
    """Finger 0 never touches a cylinder further than 0.3 towards it (the first far end,
    2 r / 3, lies beyond): the bracket's far end is halved back until it touches and the
    root, 0.2, is found."""

    def t_of(finger, x, r):
        if finger == 0:
            return np.where(x <= 0.3, -40.0 * x, np.nan)
        return 40.0 * x - 16.0 + 0 * r

    _fake_touches(monkeypatch, t_of)
    found = lying.axis_from_first_touch(None, None, _grasp(), 3, palm_radius=2.0)
    assert found.axis_x == pytest.approx([0.2] * lying.AXIS_RADII, abs=1e-3)


def test_no_axis_where_finger_0_always_comes_first(monkeypatch):
    """Finger 0 ahead wherever the cylinder lies: a located error naming the radius, the
    range tried and the gap at its ends, asking for axis_x."""
    _fake_touches(monkeypatch, lambda k, x, r: (-50.0 if k == 0 else 10.0) + 0 * x)
    with pytest.raises(InfeasibleFamily) as err:
        lying.axis_from_first_touch(None, None, _grasp(), 3, palm_radius=2.0)
    text = str(err.value)
    assert "'logs.finger0', sample 0" in text
    assert "lying cylinder r = 0.5: fingers 0 and 1 do not first touch it at one" in text
    assert "anywhere from x 0 to -1.5 (their touches -60 and -60 deg apart" in text
    assert "give axis_x" in text


def test_a_finger_that_never_touches_is_named(monkeypatch):
    """Finger 1 never touches the cylinders on the palm's axis: the error says so (not a
    NaN gap)."""
    _fake_touches(monkeypatch, lambda k, x, r: -40.0 * x if k == 0 else np.nan + 0 * x)
    with pytest.raises(InfeasibleFamily) as err:
        lying.axis_from_first_touch(None, None, _grasp(), 3, palm_radius=2.0)
    assert "finger 1 never touches it within its travel with its axis at x 0" in str(err.value)


def test_finger_0_is_pending_until_its_elevation_is_found():
    """``finger0: auto`` forbids a written elevation, so the default number means not yet
    found and a list the one found; a named or omitted finger0 is never pending."""
    from shapecli.targets.hand_grasps import finger0_pending

    assert finger0_pending(_grasp())
    assert not finger0_pending(_grasp(elevation_deg=(20.0, 21.0)))
    assert not finger0_pending(_grasp(finger0="enveloping"))
    assert not finger0_pending(_grasp(finger0=None))


def test_finger_0_found_needs_fingers_1_and_2_elevation_given():
    """``finger0: auto`` with fingers 1 and 2's elevation omitted (it would default to
    finger 0's, which is found only on the finger made with theirs): a clear error at the
    grasp, naming the key it expects."""
    import yaml

    from shapecli.config.load import load_text
    from shapecli.errors import TaskError
    from tests.helpers import ROOT

    data = yaml.safe_load((ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text())
    lying_grasp = data["hand"]["grasps"][4]
    for key in ("oblique_elevation_deg", "offset"):
        del lying_grasp[key]
    lying_grasp.update(axis_x=0.3, oblique_start_deg=-30.0)
    with pytest.raises(TaskError) as err:
        load_text(yaml.safe_dump(data, sort_keys=False), "lying.yaml")
    text = str(err.value)
    assert "hand.grasps[4]: finger0: auto: fingers 1 and 2 cannot take finger 0's" in text
    assert "expected oblique_elevation_deg (a value or auto)" in text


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


@pytest.mark.slow
def test_finger0_auto_never_names_a_grasp(tmp_path):
    """``finger0: auto`` is found, not a grasp's name: with the enveloping grasp named
    ``auto`` finger 0 still gets its own found contacts to check (it shared that grasp's
    strip, unchecked at the found axis, before)."""
    from shapecli.config import load_task
    from shapecli.design.derive import derived_task
    from tests.helpers import ROOT

    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    assert text.count("name: enveloping") == 1
    path = tmp_path / "auto.yaml"
    path.write_text(text.replace("name: enveloping", "name: auto"))
    task = derived_task(load_task(path))
    grasp = next(g for g in task.hand_spec.grasps if g.type == "prismatic_enveloping")
    assert isinstance(grasp.elevation_deg, tuple) and len(grasp.elevation_deg) == grasp.samples
    assert any(o.family == "lying.finger0" for o in task.hand.objects)
