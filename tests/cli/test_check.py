"""`shapecli check`: the first contact and the whole part re-run from a design file alone,
planar and hand; a tampered file fails, a file that is not a design is refused."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shapecli.cli import app


@pytest.fixture
def gripper_design(shipped):
    return shipped.synth("scale_invariant_gripper")[0]


def test_check_reruns_the_first_contact_from_the_design_file(runner, gripper_design):
    result = runner.invoke(app, ["check", str(gripper_design / "design.json"), "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    stored = json.loads((gripper_design / "design.json").read_text())["checks"]
    assert report["passed"] is True
    (row,) = report["summary"]
    assert row["objects"] == 314 and row["failed"] == 0
    assert row["max_normal_error_deg"] == pytest.approx(
        stored["first_contact_summary"][0]["max_normal_error_deg"], rel=1e-6
    )


def test_check_fails_a_tampered_profile(runner, gripper_design, tmp_path):
    design = json.loads((gripper_design / "design.json").read_text())
    pts = np.asarray(design["profile"]["points"])
    # bulge the profile's middle towards the disks by 0.2 mm
    mid = len(pts) // 2
    n = np.asarray(design["profile"]["normals"])
    bump = 0.2 * np.exp(-(((np.arange(len(pts)) - mid) / 10.0) ** 2))
    design["profile"]["points"] = (pts + bump[:, None] * n).tolist()
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 1
    assert "FAIL disks / disks, finger 0" in result.stdout
    assert "objects fail their first contact" in result.stderr


def test_check_rejects_a_file_that_is_not_a_design(runner, tmp_path):
    path = tmp_path / "x.json"
    path.write_text('{"name": "x"}')
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 2
    assert "not a shapecli design file" in result.stderr


@pytest.mark.slow
def test_check_reruns_the_whole_part_from_the_design_file(shipped, runner, tmp_path):
    """`shapecli check DESIGN.json` rebuilds the part from the file and closes it again: the
    shipped design passes; the same file with a hub big enough to enter the palm fails
    (exit 1) with the overlap, its first contacts still passing."""
    out, _ = shipped.synth("pose_invariant_gripper")
    good = runner.invoke(app, ["check", str(out / "design.json"), "--json"])
    assert good.exit_code == 0, good.output
    record = json.loads(good.stdout)["part_clearance"]
    assert record["checked"] > 0 and record["failed"] == 0
    design = json.loads((out / "design.json").read_text())
    design["export"]["part"]["hub_radius"] = 7.0
    bad = tmp_path / "design.json"
    bad.write_text(json.dumps(design))
    result = runner.invoke(app, ["check", str(bad)])
    assert result.exit_code == 1, result.output
    assert "whole part: FAIL" in result.stdout and "enters the palm" in result.stdout
    assert "fail their first contact" not in result.stderr
    assert "does not reach" in result.stderr


@pytest.mark.slow
def test_check_reruns_a_hand_design_from_its_file(runner, mlab_synth, tmp_path):
    """`shapecli check` rebuilds the joint, the surface (with its taper) and every object
    from design.json alone, gets synth's first touches back, and fails a tampered file."""
    out, _ = mlab_synth
    result = runner.invoke(app, ["check", str(out / "design.json"), "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["passed"] is True and report["max_t_change_deg"] <= 1e-9
    assert {r["grasp"] for r in report["summary"]} == {
        "circular_enveloping",
        "circular_fingertip",
        "prismatic_fingertip",
        "pinch",
        "prismatic_enveloping",
    }
    assert sum(r["objects"] for r in report["summary"]) == 1088
    design = json.loads((out / "design.json").read_text())
    # the finger's surface 0.05 in nearer the palm: every contact lands off its plan
    design["surface"]["coefficients"] = (
        np.asarray(design["surface"]["coefficients"]) - 0.05
    ).tolist()
    bad = tmp_path / "moved.json"
    bad.write_text(json.dumps(design))
    result = runner.invoke(app, ["check", str(bad)])
    assert result.exit_code == 1
    assert "objects fail their first contact" in result.stderr


def test_check_reruns_a_grippers_holding_analysis_from_its_file(runner, gripper_design):
    """The holding analysis of the re-run first contacts is the file's (checks.hold), in
    the report and in --json."""
    path = gripper_design / "design.json"
    recorded = json.loads(path.read_text())["checks"]["hold"]
    result = runner.invoke(app, ["check", str(path), "--json"])
    assert result.exit_code == 0, result.output
    again = json.loads(result.stdout)["hold"]
    assert again["summary"] == recorded["summary"]
    assert [o["loads"] for o in again["objects"]] == [o["loads"] for o in recorded["objects"]]
    text = runner.invoke(app, ["check", str(path)]).output
    assert "40 of 40 held under gravity in all six directions" in text


def test_quiet_check_prints_only_its_warnings(runner, shipped, gripper_design):
    """--quiet: nothing for a design the re-run finds nothing in; the pick-up tool's holding
    warning (its lifted disk held by its weight on the fingers alone) on stderr, exit 0;
    the report and --json carry it too."""
    clean = runner.invoke(app, ["check", str(gripper_design / "design.json"), "-q"])
    assert clean.exit_code == 0 and clean.stdout == "" and clean.stderr == ""
    path = shipped.synth("pickup_tool")[0] / "design.json"
    warned = runner.invoke(app, ["check", str(path), "-q"])
    assert warned.exit_code == 0 and warned.stdout == ""
    (line,) = warned.stderr.splitlines()
    said = "warning: holding analysis: lift: disk r = 15 at (0, 15) is not held under gravity"
    assert line.startswith(f"{path}: {said}")
    report = runner.invoke(app, ["check", str(path)])
    assert report.stdout.splitlines()[-1].startswith(said)
    printed = json.loads(runner.invoke(app, ["check", str(path), "--json"]).stdout)
    assert [f"warning: {w}" for w in printed["warnings"]] == [line.split(": ", 1)[1]]


def test_check_names_every_curvature_failure(runner, gripper_design, tmp_path):
    """A file whose ``min_radius`` (30 mm) is wider than both its working profile's hollow
    (21.9 mm) and its bore (2.5 mm): `check` fails (exit 1) naming both, as synth does."""
    design = json.loads((gripper_design / "design.json").read_text())
    design["checks"]["curvature"]["min_radius"] = 30.0
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 1
    assert "2 curvature failures" in result.stderr
    assert "family 'disks': the working profile's concave radius 21.91 mm" in result.stderr
    assert "part 'outline': the part outline's concave radius 2.5 mm" in result.stderr
