"""A gripper's assembly (export/assembly.py): both fingers and the palm, one STEP solid per part."""

from __future__ import annotations

import pytest

from shapecli.cli import app
from tests.helpers import ROOT


@pytest.fixture
def gripper_design(shipped):
    """`shapecli synth tasks/scale_invariant_gripper.yaml`'s output folder."""
    return shipped.synth("scale_invariant_gripper")[0]


def test_assembly_exports_hold_both_fingers_and_the_palm(gripper_design):
    import trimesh

    svg = (gripper_design / "scale-invariant-gripper-assembly.svg").read_text()
    for group in ('id="finger-0"', 'id="finger-1"', 'id="palm"'):
        assert group in svg
    mesh = trimesh.load(gripper_design / "scale-invariant-gripper-assembly.stl")
    bodies = mesh.split(only_watertight=False)
    assert len(bodies) >= 3
    part = trimesh.load(gripper_design / "scale-invariant-gripper.stl")
    # finger 1 is finger 0 mirrored about x = 0: the assembly's x range is symmetric
    lo, hi = mesh.bounds[:, 0]
    assert lo == pytest.approx(-hi, abs=1e-6)
    # finger 0 reaches farthest right: its web routed round the palm's end beside the hub
    # round the joint at x = 40
    assert hi == pytest.approx(part.bounds[1, 0], abs=1e-6) and hi >= 40.0 + 7.0
    total = sum(b.volume for b in bodies if b.is_watertight)
    palm = 80.0 * 6.0 * 8.0
    assert total == pytest.approx(2 * part.volume + palm, rel=1e-6)


@pytest.mark.slow
def test_step_assembly_is_one_solid_per_part(runner, tmp_path):
    import trimesh

    from shapecli.export.step import step_solids

    text = (ROOT / "tasks" / "scale_invariant_gripper.yaml").read_text()
    task = tmp_path / "g.yaml"
    task.write_text(text.replace("formats: [svg, stl]", "formats: [stl, step]"))
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(task), "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    solids, volume, valid = step_solids(
        (out / "scale-invariant-gripper-assembly.step").read_bytes()
    )
    assert solids == 3 and valid
    mesh = trimesh.load(out / "scale-invariant-gripper-assembly.stl")
    stl_volume = sum(b.volume for b in mesh.split(only_watertight=False))
    assert volume == pytest.approx(stl_volume, rel=1e-3)
