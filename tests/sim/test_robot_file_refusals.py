"""Robot files of designs MuJoCo cannot take: a linkage, a part too small for MuJoCo's
least inertia; each refused with the reason (exit 2, nothing written)."""

from __future__ import annotations

import pytest

from shapecli.cli import app
from shapecli.design.part import part_for_design

mujoco = pytest.importorskip("mujoco")


@pytest.mark.slow
def test_a_linkage_design_is_refused_robot_files_with_the_reason(shipped, runner, tmp_path):
    folder, _ = shipped.synth("trammel_example")
    for flag in ("--mjcf", "--urdf"):
        out = tmp_path / flag.strip("-")
        result = runner.invoke(
            app, ["export", str(folder / "design.json"), flag, "--out", str(out)]
        )
        assert result.exit_code == 2, result.output
        assert "the elliptic_trammel mechanism is not modelled in MuJoCo or URDF" in result.output
        assert "expected a revolute or prismatic joint" in result.output
        assert not out.exists() or not any(out.iterdir())


@pytest.mark.slow
def test_a_model_too_small_for_mujoco_is_refused_with_the_reason(shipped, runner, tmp_path):
    """The revolute stability finger is 0.95 mm across and 0.1 mm thick: its inertia is
    under MuJoCo's least value. (Its outline's triangulation also has a sliver piece, 4e-9
    of its extent squared, which the model leaves out: MuJoCo would refuse its mesh.)"""
    folder, _ = shipped.synth("stability_revolute")
    design = folder / "design.json"
    result = runner.invoke(app, ["export", str(design), "--mjcf", "--out", str(tmp_path)])
    assert result.exit_code == 2, result.output
    assert "MuJoCo refuses the model: Error: error 'inertia must have positive" in result.output
    assert "is the task in its true units?" in result.output
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_the_model_leaves_out_the_slivers_of_a_fingers_triangulation(shipped):
    from shapecli import tolerances as tol
    from shapecli.config import design_part_model
    from shapecli.design.file import read_design
    from shapecli.geometry.convex import convex_pieces
    from shapecli.geometry.polyline import signed_area
    from shapecli.sim.planar import PlanarGripper

    folder, _ = shipped.synth("stability_revolute")
    design = read_design(folder / "design.json")
    gripper = PlanarGripper.of(design, design_part_model(design))
    part, _ = part_for_design(design, design_part_model(design))
    every = convex_pieces([p for p in part.polygons if signed_area(p) > 0])
    smallest = min(abs(signed_area(p)) for p in gripper.pieces) / gripper.size**2
    assert len(gripper.pieces) == len(every) - 1
    assert smallest > 100 * tol.SIM_PIECE_AREA_REL  # the next piece up is a real one (1.6e-5)
