"""The grasp protocol (sim/protocol.py): pushes move a misplaced object to its plan."""

import json

import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from shapecli.cli import app  # noqa: E402


@pytest.mark.slow
def test_a_misplaced_disk_is_pushed_to_its_planned_centre(shipped, tmp_path):
    """--offset: disks placed a fifth of their radius off their plan along x are pushed
    back by the mirrored fingers: each settles within 1 % of its radius of its planned
    centre, and is held."""
    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
    for target in design["targets"]:
        target["objects"] = [o for o in target["objects"] if o["sampled"]][::16]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["simulate", str(path), "--offset", "0.2", "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)["summary"]
    assert summary["objects"] >= 2 and summary["offset"] == 0.2
    assert summary["max_settled_offset"] <= 0.01
