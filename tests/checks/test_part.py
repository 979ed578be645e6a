"""Whole-part clearance of the planar grippers (checks/part.py): the exported part, closed on
each object, stays out of the palm and the other finger; a web that would cross the palm
is routed round it, a hub inside the palm is refused."""

import io
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest
import trimesh

from shapecli.checks.part import part_clearance
from shapecli.cli import app
from shapecli.design.part import finger_extent
from shapecli.geometry.part import build_part
from shapecli.geometry.sweep import palm_polygon
from shapecli.mechanisms import Revolute
from shapecli.targets.objects import Disk
from tests.helpers import TASKS

GRIPPERS = ["scale_invariant_gripper", "pose_invariant_gripper", "mlab_planar_spheres"]


def _mid_section(stl: bytes, thickness: float) -> np.ndarray:
    """The exported STL cut at mid-thickness by trimesh: the part's outline as segments
    (k, 2, 2), read back from the file."""
    mesh = trimesh.load(io.BytesIO(stl), file_type="stl")
    lines = trimesh.intersections.mesh_plane(mesh, [0, 0, 1], [0, 0, 0.5 * thickness])
    return np.asarray(lines)[:, :, :2]


def _overlaps_rectangle(segments: np.ndarray, lo, hi) -> bool:
    """Whether an outline (segments) overlaps the open rectangle [lo, hi]: an end inside
    it, an edge crossing its sides, or its centre inside the outline (ray parity)."""
    ends = segments.reshape(-1, 2)
    if np.any(np.all((ends > lo) & (ends < hi), axis=1)):
        return True
    a, b = segments[:, 0], segments[:, 1]
    for axis in (0, 1):
        for level in (lo[axis], hi[axis]):
            other = 1 - axis
            da, db = a[:, axis] - level, b[:, axis] - level
            cross = da * db < 0
            u = da[cross] / (da[cross] - db[cross])
            at = a[cross, other] + u * (b[cross, other] - a[cross, other])
            if np.any((at > lo[other]) & (at < hi[other])):
                return True
    centre = 0.5 * (np.asarray(lo) + np.asarray(hi))
    above = (a[:, 1] > centre[1]) != (b[:, 1] > centre[1])
    u = (centre[1] - a[above, 1]) / (b[above, 1] - a[above, 1])
    x = a[above, 0] + u * (b[above, 0] - a[above, 0])
    return bool(np.sum(x > centre[0]) % 2)


@pytest.mark.slow
@pytest.mark.parametrize("name", GRIPPERS + ["pickup_tool"])
def test_every_shipped_gripper_closes_without_its_part_entering_the_palm(shipped, name):
    outcome = shipped.outcome(name)
    design, task = outcome.design, shipped.task(name)
    assert design.part_clearance and design.part_clearance_failed == 0 and design.passed
    record = outcome.design_dict["checks"]["part_clearance"]
    assert record["max_palm_overlap"] == 0 and record["max_finger_overlap"] == 0
    # independently: the STL's outline, turned to every object's first contact, does not
    # overlap the palm's rectangle
    outline = _mid_section(outcome.files[f"{task.name}.stl"], task.export.part.thickness)
    palm = palm_polygon(outcome.design_dict["gripper"], 1e3)
    lo, hi = palm.min(axis=0), palm.max(axis=0)
    for t in sorted({c.t for c in design.first_contact if math.isfinite(c.t)}):
        A = task.mechanism.pose(np.array(t))
        placed = outline @ A[:2, :2].T + A[:2, 2]
        assert not _overlaps_rectangle(placed, lo, hi), math.degrees(t)


def test_the_straight_web_crossed_the_palm_and_the_routed_one_does_not(shipped):
    """scale_invariant_gripper's joint is under the palm's end: the straight arm from the
    hub crosses the palm (measured), the routed one goes round it."""
    task, outcome = (
        shipped.task("scale_invariant_gripper"),
        shipped.outcome("scale_invariant_gripper"),
    )
    d, design = outcome.design_dict, outcome.design
    points = np.asarray(d["profile"]["points"])
    normals = np.asarray(d["profile"]["normals"])
    extent = float(np.max(np.ptp(points, axis=0)))
    joint = np.asarray(d["mechanism"]["center"])
    straight = build_part(points, normals, task.export.part, joint, extent)
    rows = part_clearance(
        task.mechanism, straight.polygons, d["gripper"], design.first_contact, finger_extent(d)
    )
    assert all(not r.ok and r.palm > 1.0 for r in rows)  # mm^2: the arm through the corner
    assert "enters the palm" in rows[0].reason
    assert all(r.ok for r in design.part_clearance)


def test_a_hub_inside_the_palm_fails_the_design_with_the_reason(runner, tmp_path):
    """The previous release's pose-invariant gripper (hub radius 7: the hub inside the
    palm): still synthesised and written, but the design fails, naming the key, and the
    straight part's overlaps are measured."""
    text = (TASKS / "pose_invariant_gripper.yaml").read_text()
    old = "hub_radius: 3.25"
    assert old in text
    bad = tmp_path / "g.yaml"
    bad.write_text(text.replace(old, "hub_radius: 7"))
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 1, result.output
    assert "part 'hub_radius': the hub enters the palm" in result.stdout
    record = json.loads((tmp_path / "o" / "design.json").read_text())["checks"]
    assert record["passed"] is False
    assert record["part_clearance"]["kept_out_of_palm"] is False
    assert record["part_clearance"]["max_palm_overlap"] > 1.0  # mm^2


def test_overlaps_are_measured_against_geometry():
    """A square plate on a revolute joint: a disk inside its body overlaps by the disk's
    area, one touching its side from outside by nothing; a palm it swings into is met."""
    mech = Revolute(center=(0.0, 0.0), travel=(-1.0, 1.0))
    square = [np.array([[1.0, -0.5], [2.0, -0.5], [2.0, 0.5], [1.0, 0.5]])]

    def closed_on(center, t):
        shape = Disk(np.array(center), 0.3)
        return SimpleNamespace(t=t, instance=SimpleNamespace(target="d", finger=0, shape=shape))

    inside, outside = closed_on((1.5, 0.0), 0.0), closed_on((2.3, 0.0), 0.0)
    rows = part_clearance(mech, square, None, [inside, outside], 1.0)
    disk_area = 0.5 * 256 * (0.3 - 1e-4) ** 2 * math.sin(2 * math.pi / 256)  # the 256-gon's
    assert rows[0].object_overlap == pytest.approx(disk_area, rel=1e-7) and not rows[0].ok
    assert rows[1].object_overlap == 0 and rows[1].ok
    # a palm below the open plate: turning from t = -1 it sweeps through y < -0.9
    palm = {"axis_x": 0.0, "palm": {"height": -1.2, "half_width": 3.0, "thickness": 1.0}}
    rows = part_clearance(mech, square, palm, [closed_on((5.0, 5.0), 0.0)], 1.0)
    assert rows[0].palm > 0.01 and "enters the palm" in rows[0].reason
    later = part_clearance(
        Revolute(center=(0.0, 0.0), travel=(-0.2, 1.0)), square, palm, [closed_on((5, 5), 0)], 1.0
    )
    assert later[0].palm == 0 and later[0].ok
