"""The hand's checks (checks/hand.py): fingers whose solids collide fail, the sector
screen settled by the solids."""

import json
import math
from dataclasses import replace

import pytest

from shapecli.checks.body import finger_body
from shapecli.checks.hand import HandSetting, _collision_checks
from shapecli.cli import app
from tests.helpers import ROOT


@pytest.mark.slow
def test_the_sector_screen_is_settled_by_the_fingers_solids(shipped):
    """A closed finger flagged by the sector screen fails only if the fingers' solids
    really overlap: fully open (t_min) they do not, closed 30 deg past upright they do."""

    task, design = shipped.task("mlab_hand.resolved"), shipped.design("mlab_hand.resolved")
    solid, _ = finger_body(
        design.surface,
        task.mechanism_spec.to_dict(),
        task.hand_spec.part.to_dict(),
    )
    base = next(c for c in design.first_contact if c.grasp == "circular_enveloping")
    flagged = [
        replace(base, t=t, extra={"sector_overrun_deg": 1.0})
        for t in (task.mechanism.travel[0], math.radians(30.0))
    ]
    open_, closed = _collision_checks(HandSetting.of(task), solid, flagged)
    assert open_.ok
    assert not closed.ok and "they collide" in closed.reason


@pytest.mark.slow
def test_fingers_that_would_collide_fail_the_check(runner, tmp_path):
    """A 1 in wide finger with straight cross-sections (no crown, no narrower tip; the
    shipped task without its pinch, which needs the crown): closed on the smaller enveloped
    spheres and the smaller cylinders the fingers' solids overlap, and every failure says
    so. (With the crown the same width passes: the curled-back edges stay clear.)"""
    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    text = text[: text.index("    - type: pinch")]  # and the lying cylinders after it
    old = "width: 0.8, tip_width: 0.4, taper_z: [1.3, 1.6], z: [0.3, auto]"
    assert old in text
    text = text.replace(old, "width: 1.0")
    bad = tmp_path / "h.yaml"
    assert ", crown_radius: 0.173" in text
    bad.write_text(text.replace(", crown_radius: 0.173", ""))
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(bad), "--out", str(out), "--no-export"])
    assert result.exit_code == 1
    checks = json.loads((out / "design.json").read_text())["checks"]["first_contact"]
    # measured: 72 of 471 collide (spheres up to 0.84 in enveloped, cylinders up to
    # 0.29 in; the fingertip spheres, touched 10 deg below their equator, clear), and 6
    # large enveloped spheres are touched off their plan
    failed = [c for c in checks if not c["ok"]]
    collide = [c for c in failed if "overlap" in c["reason"] and "they collide" in c["reason"]]
    assert len(collide) >= 0.9 * len(failed)
    for grasp, largest in [
        ("circular_enveloping", 0.9),
        ("prismatic_fingertip", 0.35),  # the small ones: the pads meet round them
    ]:
        radii = [c["radius"] for c in collide if c["grasp"] == grasp]
        assert radii and max(radii) < largest
