"""`shapecli simulate`: the report it writes, the designs and files it refuses,
--friction-needed."""

import json

import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from shapecli.cli import app  # noqa: E402


@pytest.mark.slow
def test_simulate_writes_its_report_and_refuses_a_linkage(shipped, tmp_path):
    """The command writes simulation.json (objects and summary as --json prints them);
    a linkage's design file is refused (exit 2), nothing written."""
    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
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
    for key in ("target", "object", "finger", "success", "settled_contact_error", "radius"):
        assert key in row
    assert row["settled_contact_error_object"] <= 0.02  # the disk stays where placed
    assert set(row["gravity"]) == {"+x", "-x", "+y", "-y", "+z", "-z"}
    assert set(row["pushes"]) == {"+x", "-x", "+y", "-y"}
    assert (tmp_path / "simulation.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # two processes: the same rows, in the same order
    parallel = CliRunner().invoke(app, ["simulate", str(path), "--json", "--jobs", "2"])
    assert parallel.exit_code == 0, parallel.output
    assert json.loads(parallel.stdout)["objects"] == written["objects"]
    linkage = tmp_path / "linkage"
    linkage.mkdir()
    design["mechanism"] = {"type": "four_bar"}
    (linkage / "design.json").write_text(json.dumps(design))
    refused = CliRunner().invoke(app, ["simulate", str(linkage / "design.json")])
    assert refused.exit_code == 2
    assert "a four_bar mechanism is not simulated" in refused.output
    assert not (linkage / "simulation.json").exists()


@pytest.mark.slow
def test_a_hand_of_one_finger_is_refused_with_its_reason(shipped, tmp_path):
    """tasks/spatial_revolute_example.yaml's one finger has nothing to oppose it: simulate
    says so (exit 2) and writes nothing."""
    design = shipped.outcome("spatial_revolute_example").design_dict
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["simulate", str(path)])
    assert result.exit_code == 2
    assert "a hand of one finger holds nothing" in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["design.json"]


def test_a_file_that_is_not_a_design_is_refused(tmp_path):
    """JSON that is not a design file: exit 2 naming the file, no traceback, nothing
    written."""
    path = tmp_path / "design.json"
    path.write_text(json.dumps({"a": 1}))
    result = CliRunner().invoke(app, ["simulate", str(path)])
    assert result.exit_code == 2
    assert f"{path}: not a shapecli design file" in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["design.json"]


@pytest.mark.slow
def test_friction_needed_finds_the_least_friction_that_holds(shipped, tmp_path):
    """--friction-needed: without friction the scale-invariant grasp drops its disks when
    gravity is across the plane (they need about 0.08: their weight over the normal
    forces); simulated again with GraspIt!'s plastic-plastic 0.3 they hold, which each
    row and the target's summary say; the second round reports its progress."""
    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
    for target in design["targets"]:
        target["objects"] = [o for o in target["objects"] if o["sampled"]][:4]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    args = ["simulate", str(path), "--friction", "0", "--friction-needed"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 1, result.output  # not held without friction
    report = json.loads((tmp_path / "simulation.json").read_text())
    n = len(report["objects"])
    assert f"simulated {n} of {n} objects not held, again at friction 0.3" in result.stderr
    for row in report["objects"]:
        assert not row["gravity"]["+z"]["held"] and not row["gravity"]["-z"]["held"]
        assert 0.0 < row["friction_needed"] < 0.3
        assert row["friction_to_hold"] == 0.3
    assert report["summary"]["friction_to_hold"] == {"disks": 0.3}


@pytest.mark.parametrize("option", ["--mass", "--grip"])
@pytest.mark.parametrize("value", ["0", "-1"])
def test_a_massless_object_or_a_forceless_motor_is_refused_before_simulating(
    tmp_path, option, value
):
    """MuJoCo cannot move a massless object or drive a motor without force: refused at
    the option (exit 2, naming it), nothing written."""
    path = tmp_path / "design.json"
    path.write_text("{}")
    result = CliRunner().invoke(app, ["simulate", str(path), option, value])
    assert result.exit_code == 2, result.output
    assert option in result.output and "not above 0" in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["design.json"]


@pytest.mark.slow
def test_quiet_prints_what_fails_and_verbose_why(shipped, tmp_path):
    """The pick-up tool's lifted disk (held only by its weight on the fingers) fails its
    tests in MuJoCo: --quiet prints that alone on stderr (exit 1), --verbose each failed
    test's reason under the object's row."""
    path = shipped.synth("pickup_tool")[0] / "design.json"
    runner = CliRunner()
    quiet = runner.invoke(app, ["simulate", str(path), "-q", "--out", str(tmp_path / "q")])
    assert quiet.exit_code == 1 and quiet.stdout == ""
    (line,) = quiet.stderr.splitlines()
    assert line.startswith(f"{path}: 1 of 1 objects not held in every test; first: lift disk")
    verbose = runner.invoke(app, ["simulate", str(path), "-v", "--out", str(tmp_path / "v")])
    assert verbose.exit_code == 1
    lines = verbose.stdout.splitlines()
    row = next(k for k, s in enumerate(lines) if s.startswith("  disk r = 15"))
    assert lines[row + 1].startswith("    gravity ")
    assert "more than half its size" in verbose.stdout or "let go" in verbose.stdout
