"""A planar gripper in MuJoCo (sim/planar.py) on the shipped grippers: the settled contact
against the plan, gravity in six directions."""

import json

import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from shapecli.cli import app  # noqa: E402
from shapecli.config import design_part_model  # noqa: E402
from shapecli.sim.planar import PlanarGripper, planar_objects, simulate_object  # noqa: E402
from shapecli.sim.world import SimSettings  # noqa: E402
from tests.helpers import simulate_thesis_objects  # noqa: E402


def _runs(shipped, name: str, every: int = 8):
    design = shipped.outcome(name).design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    disks = planar_objects(design)[::every]
    assert len(disks) >= 4
    return [(disk, simulate_object(gripper, disk, SimSettings())) for disk in disks]


@pytest.mark.slow
def test_the_scale_invariant_grasp_settles_on_the_planned_contacts_and_holds(shipped):
    """Every eighth sampled disk: the grasp settles under the motor's stall torque within 2 %
    of the disk's radius of the planned contacts, and holds under gravity in each of six
    directions and against 1.5 N pushes in the plane's four."""
    for disk, run in _runs(shipped, "scale_invariant_gripper"):
        assert run.closed, disk
        assert run.settled_contact_error <= 0.02, (disk, run.settled_contacts)
        assert run.success, (disk, run.gravity)


@pytest.mark.slow
def test_the_pose_invariant_fingers_centre_the_disk_and_hold_it(shipped):
    """Every eighth disk, placed off the centre line: the fingers push it to the centre
    line (settled contacts mirror images to 1 % of its radius, so not the planned
    off-centre ones, which are each finger's own first touch), where each touches it
    where the plan does, seen from the disk (30 deg above its equator: the pose-invariant
    grasp), within 2 % of its radius; held in all six directions."""
    for disk, run in _runs(shipped, "pose_invariant_gripper"):
        (x0, y0), (x1, y1) = run.settled_contacts
        assert abs(x0 + x1) <= 0.01 * disk["radius"] and abs(y0 - y1) <= 0.01 * disk["radius"]
        assert run.settled_contact_error_object <= 0.02, (disk, run.settled_contacts)
        assert run.success, (disk, run.gravity)


@pytest.mark.slow
def test_friction_held_fingertip_disks_settle_where_planned(shipped):
    """mlab_planar_spheres' three smallest fingertip disks, touched 15 deg below their
    equator (the squeeze pushes them away from the palm; friction holds them): the fingers
    approach them slowly, so they are not knocked off their place, and the noslip solver
    keeps them from creeping. Each settles within 2 % of its radius of the planned
    contacts, seen from the plan and from the disk, and is held under gravity in all six
    directions. (Closed from the open travel's full speed, without noslip: 5.7-16 % seen
    from the disk, and they slipped.)"""
    design = shipped.outcome("mlab_planar_spheres").design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    tips = [d for d in planar_objects(design) if d["center"][1] > 2.0]
    for disk in sorted(tips, key=lambda d: d["radius"])[:3]:
        run = simulate_object(gripper, disk, SimSettings())
        assert run.settled_contact_error <= 0.02, (disk["radius"], run.settled_contacts)
        assert run.settled_contact_error_object <= 0.02, (disk["radius"], run.settled_contacts)
        assert all(g["held"] for g in run.gravity.values()), (disk["radius"], run.gravity)


@pytest.mark.slow
def test_a_fingertip_disk_held_below_its_centre_does_not_tip_out_of_the_plane(shipped):
    """mlab_planar_spheres' fingertip disks are touched 15 deg below their equator by two
    fingers alone: gravity across the plane pulls their centre off the line through the
    two contacts. The plate's edge meets the disk along a line across its thickness, which
    resists that twist (point contacts let the disk tip out within 0.1 s): the middle
    disk is held under gravity along +-z."""
    design = shipped.outcome("mlab_planar_spheres").design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    tips = [d for d in planar_objects(design) if d["center"][1] > 2.0]  # held 2.5 in up
    run = simulate_object(gripper, tips[len(tips) // 2], SimSettings())
    assert run.closed and run.gravity["+z"]["held"] and run.gravity["-z"]["held"], run.gravity


@pytest.mark.slow
def test_a_parallel_jaw_gripper_on_slides_holds_its_disks(tmp_path):
    """A prismatic gripper (jaws sliding towards the axis, disk_scale, contacts 20 deg
    above the equator): the thesis objects (smallest, middle, largest disk) settle within
    2 % of the radius of the plan and hold under gravity and pushes."""
    from shapecli.app.pipeline import run
    from tests.helpers import make_task

    task = make_task(
        {
            "name": "slides",
            "mechanism": {"type": "prismatic", "direction": [-1, 0], "travel": [-10, 60]},
            "targets": [
                {
                    "type": "disk_scale",
                    "name": "disks",
                    "radius": [10, 25],
                    "contact_angle_deg": 20,
                    "samples": 20,
                    "start": 45,
                }
            ],
            "gripper": {
                "fingers": 2,
                "axis_x": 0,
                "palm": {"height": 0, "half_width": 60, "thickness": 6},
            },
            "export": {"part": {"thickness": 8, "back_offset": 6, "flange_length": 12}},
        }
    )
    outcome = run(task)
    assert outcome.design.passed
    path = tmp_path / "design.json"
    path.write_bytes(outcome.files["design.json"])
    result = CliRunner().invoke(app, ["simulate", str(path), "--objects", "thesis", "--json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)["objects"]
    assert len(rows) == 3 and all(r["success"] for r in rows)
    assert max(r["settled_contact_error"] for r in rows) <= 0.02


@pytest.mark.slow
def test_the_cone_gripper_holds_its_disks(shipped, tmp_path):
    """tasks/cone_gripper.resolved.yaml, its contact normal chosen in its friction cone by
    the search: `shapecli simulate` holds the smallest, middle and largest disks under
    gravity in every direction and the pushes, settled within 2 % of their size, and the
    design's holding analysis says the same of every test; under other settings the
    analysis is not compared."""
    result, simulation = simulate_thesis_objects(shipped, "cone_gripper.resolved", tmp_path / "a")
    assert result.exit_code == 0, result.output
    rows = simulation["objects"]
    assert len(rows) == 3
    for row in rows:
        assert row["success"], row
        assert row["settled_contact_error_object"] <= 0.02
    (agreement,) = simulation["summary"]["analysis_agreement"]
    assert agreement["objects"] == 3
    assert agreement["gravity"] == {"agree": 18, "of": 18}
    assert agreement["pushes"] == {"agree": 12, "of": 12}
    assert "verdicts shared" in result.output
    other, simulation = simulate_thesis_objects(
        shipped, "cone_gripper.resolved", tmp_path / "b", "--friction", "0.3"
    )
    summary = simulation["summary"]
    assert "analysis_agreement" not in summary
    assert "friction 0.5 (simulated 0.3): not compared" in summary["analysis"], other.output
