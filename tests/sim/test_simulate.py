"""`shapecli simulate` on shipped grippers: the settled contact against the plan, gravity in
six directions, the file contract (issue "Physics check")."""

import json

import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from shapecli.cli import app  # noqa: E402
from shapecli.config import design_part_model  # noqa: E402
from shapecli.sim.planar import PlanarGripper, planar_objects, simulate_object  # noqa: E402
from shapecli.sim.world import SimSettings  # noqa: E402


def _runs(shipped, name: str, every: int = 4):
    design = shipped.outcome(name).design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    disks = planar_objects(design)[::every]
    assert len(disks) >= 4
    return [(disk, simulate_object(gripper, disk, SimSettings())) for disk in disks]


def test_the_scale_invariant_grasp_settles_on_the_planned_contacts_and_holds(shipped):
    """Every fourth sampled disk: the grasp settles under the motor's stall torque within 2 %
    of the disk's radius of the planned contacts, and holds under gravity in each of six
    directions."""
    for disk, run in _runs(shipped, "scale_invariant_gripper"):
        assert run.closed, disk
        assert run.settled_contact_error <= 0.02, (disk, run.settled_contacts)
        assert run.success, (disk, run.gravity)


def test_the_pose_invariant_fingers_centre_the_disk_and_hold_it(shipped):
    """Every fourth disk, placed off the centre line: the fingers push it to the centre
    line (settled contacts mirror images to 1 % of its radius, so not the planned
    off-centre ones, which are each finger's own first touch) and hold it in all six
    directions."""
    for disk, run in _runs(shipped, "pose_invariant_gripper"):
        (x0, y0), (x1, y1) = run.settled_contacts
        assert abs(x0 + x1) <= 0.01 * disk["radius"] and abs(y0 - y1) <= 0.01 * disk["radius"]
        assert run.success, (disk, run.gravity)


def test_simulate_writes_its_report_and_refuses_a_hand(shipped, tmp_path):
    """The command writes simulation.json (objects and summary as --json prints them);
    a hand's design file is refused (exit 2), nothing written."""
    design = dict(shipped.outcome("scale_invariant_gripper").design_dict)
    for target in design["targets"]:  # two disks keep it short
        target["objects"] = [o for o in target["objects"] if o["sampled"]][:4]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["simulate", str(path), "--json"])
    assert result.exit_code == 0, result.output
    printed = json.loads(result.stdout)
    written = json.loads((tmp_path / "simulation.json").read_text())
    assert printed == written
    assert written["summary"]["objects"] == 2 == len(written["objects"])
    row = written["objects"][0]
    for key in ("target", "object", "finger", "success", "settled_contact_error"):
        assert key in row
    assert set(row["gravity"]) == {"+x", "-x", "+y", "-y", "+z", "-z"}
    hand = tmp_path / "hand"
    hand.mkdir()
    (hand / "design.json").write_text(
        json.dumps({"hand": {}, "mechanism": {"type": "revolute3d"}, "units": "in"})
    )
    refused = CliRunner().invoke(app, ["simulate", str(hand / "design.json")])
    assert refused.exit_code == 2
    assert "hand designs are not simulated yet" in refused.output
    assert not (hand / "simulation.json").exists()
