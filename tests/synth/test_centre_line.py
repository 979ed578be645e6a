"""The finger's centre line (synth/centre_line.py): strips in the joint's plane solved and
bridged as the planar finger's, the lead joining the lowest strip."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from shapecli.synth.spatial import solve_strip
from shapecli.targets.family import ContactFamily
from tests.helpers import ROOT


@pytest.mark.slow
def test_centre_line_strips_are_solved_and_bridged_as_the_planar_finger(tmp_path):
    """The hand's strips lie in finger 0's joint plane: their chosen start and bridge are
    those of the same problem posed as a planar task (a revolute at (2, -0.5) in x-z).
    The hand is tasks/mlab_hand.resolved.yaml's with the spheres alone, the fingertip's start left
    to the bridge (the planar task's grasps), its contact where its cone's offset puts it."""
    from shapecli.config import load_task, parse_task, resolve
    from shapecli.synth import synthesize
    from shapecli.synth.centre_line import in_joint_plane, solve_centre_line
    from shapecli.targets.cone import planned_elevation
    from tests.helpers import ROOT

    shipped = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    cylinders = shipped.index("    - type: prismatic_fingertip")
    spheres = shipped.index("    - type: circular_fingertip")
    pinch = shipped.index("    - type: pinch")
    fingertip = re.sub(r"      start_deg: [^\n]*\n", "", shipped[spheres:pinch], count=1)
    fingertip, held = re.subn(r"      height: [^\n]*\n", "      height: 2.2\n", fingertip, count=1)
    assert held == 1
    text = shipped[:cylinders] + fingertip
    (tmp_path / "spheres.yaml").write_text(text)
    hand = load_task(tmp_path / "spheres.yaml")
    elevation = hand.hand_spec.grasps[0].elevation_deg  # the searched one
    tip = planned_elevation(hand.hand_spec.grasps[1])  # -15 raised in its friction cone
    assert len(hand.families) == 2
    assert all(in_joint_plane(hand.mechanism, f, hand.size) for f in hand.families)
    centre = solve_centre_line(hand.mechanism, hand.families, hand.starts, hand.size)
    text = (
        (ROOT / "tasks" / "mlab_planar_spheres.yaml")
        .read_text()
        .replace("contact_angle_deg: 30,", f"contact_angle_deg: {elevation!r},")
        .replace("height: 2.5, contact_angle_deg: -15", f"height: 2.2, contact_angle_deg: {tip!r}")
        .replace("travel_deg: [-90, 120]", "travel_deg: [-60, 90]")  # the start search's grid
    )
    model, lines = parse_task(text, "planar")
    planar = synthesize(resolve(model, "planar", lines))
    assert centre.starts[0] == 0.0
    # the same to the start search's tolerance (BRIDGE_START_XTOL x the travel, 2.6e-8 rad):
    # the planar problem here is posed about (0, 0), there about (2, -0.5)
    assert centre.starts[1] == pytest.approx(planar.starts[1], abs=1e-6)
    (bridge,) = centre.bridges
    pb = planar.bridges[0]
    assert bridge.points[:, 1] == pytest.approx(0.0, abs=1e-15)
    assert np.allclose(bridge.points[:, [0, 2]], pb.points, atol=1e-6)
    assert np.allclose(bridge.normals[:, [0, 2]], pb.normals, atol=1e-5)
    # a strip off the plane is not bridged

    fam = hand.families[0]
    moved = ContactFamily.from_polyline("off", fam.points + [0.0, 0.1, 0.0], fam.normals, 10)
    assert not in_joint_plane(hand.mechanism, moved, hand.size)


@pytest.mark.slow
def test_the_lead_joins_the_lowest_strip_g2_and_recedes_from_the_palm():
    """Below the enveloping strip (the shipped finger's outline reaches z = 0.3 in) the
    centre line follows the lead: it meets the strip's start with the same point, tangent
    and curvature (G2), reaches the outline's bottom, turns lead_deg from the strip's
    tangent there, and stays behind the strip's tangent line (away from the palm)."""

    from shapecli.config import load_task
    from shapecli.geometry.profile import ProfileCurve
    from shapecli.synth.bridge import end_jet
    from shapecli.synth.centre_line import joint_plane, lead_in

    task = load_task(ROOT / "tasks" / "mlab_hand.resolved.yaml")
    k = [f.name for f in task.families].index("enveloping")
    strip = solve_strip(task.mechanism, task.families[k], math.radians(0.0), task.size)
    lead = lead_in(
        task.mechanism, "enveloping", strip.shape, strip.shape_normals, 0.3, math.radians(10)
    )
    origin, e1, e2 = joint_plane(task.mechanism)
    E = np.stack([e1, e2], 1)
    pl, nl = (lead.points - origin) @ E, lead.normals @ E
    ps, ns = (strip.shape - origin) @ E, strip.shape_normals @ E
    # both jets estimated from the sampled polylines (splines through them): the quintic's
    # exact G2 junction shows to 2e-5 rad in the tangent and 1 % in the curvature
    a, b = end_jet(pl, nl, at_end=True), end_jet(ps, ns, at_end=False)
    assert np.allclose(a.point, b.point, atol=1e-12)
    assert math.acos(min(1.0, float(a.tangent @ b.tangent))) <= 1e-4
    assert a.curvature == pytest.approx(b.curvature, rel=2e-2)
    # near-osculating the 0.75 in sphere, where the strip starts (3.3 % flatter at the
    # searched elevation, 27.06 deg; within 1 % at 26.16 deg)
    assert b.curvature == pytest.approx(1 / 0.75, rel=5e-2)
    assert lead.points[0, 2] == pytest.approx(0.3) and np.all(lead.points[:, 1] == 0.0)
    start = end_jet(pl, nl, at_end=False)
    assert math.degrees(math.acos(float(start.tangent @ b.tangent))) == pytest.approx(
        10.0, abs=1e-2
    )
    # behind the tangent line of the strip's start: the outward normal points at the palm
    away = -b.side * np.array([-b.tangent[1], b.tangent[0]])
    assert np.min((pl - b.point) @ away) >= -1e-3 and np.max((pl - b.point) @ away) > 0.1
    assert ProfileCurve(pl, nl).length == pytest.approx(lead.length, rel=1e-3)
