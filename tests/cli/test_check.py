"""First contact on the smooth profile against analytic cases, and `shapecli check`."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from shapecli.checks.first_contact import TouchProfile, first_touch_disks, first_touch_half_planes
from shapecli.cli import app
from shapecli.mechanisms.revolute import Revolute
from tests.helpers import ROOT


def _arc(radius: float, a0: float, a1: float, n: int = 400):
    """A circular-arc finger about the origin, outward normals pointing away from it."""
    a = np.linspace(a0, a1, n)
    pts = radius * np.stack([np.cos(a), np.sin(a)], -1)
    return pts, pts / radius


def test_wall_contact_of_a_turning_arc_matches_geometry():
    """An arc of radius R centred at c = (2, 0) on a joint at the origin turns CCW into the
    wall y >= h: the first touch is where the arc's top, c' + (0, R) with c' = R(t) c,
    reaches y = h, i.e. 2 sin t + R = h -- independent of the polyline's vertices."""
    mech = Revolute(center=np.zeros(2), travel=(-0.5, 1.5))
    R, h = 1.0, 2.2
    pts, nrm = _arc(R, 0.0, math.pi, 300)
    pts = pts + [2.0, 0.0]
    profile = TouchProfile([(pts, nrm)])
    touch = first_touch_half_planes(mech, profile, np.array([[0.0, h]]), np.array([[0.0, -1.0]]))
    t_exact = math.asin((h - R) / 2.0)
    assert touch.t[0] == pytest.approx(t_exact, abs=1e-9 * 2.0)
    top = 2.0 * np.array([math.cos(t_exact), math.sin(t_exact)]) + [0.0, R]
    assert np.allclose(touch.point[0], top, atol=1e-7)
    assert np.allclose(touch.normal[0], [0.0, 1.0], atol=1e-7)


def test_disk_contact_of_a_turning_arc_matches_geometry():
    """The same arc closing on a disk: first touch when |R(t) c - q| = R + r."""
    mech = Revolute(center=np.zeros(2), travel=(-0.5, 1.5))
    R, r = 1.0, 0.5
    q = np.array([0.5, 2.5])
    pts, nrm = _arc(R, 0.0, math.pi, 300)
    profile = TouchProfile([(pts + [2.0, 0.0], nrm)])
    touch = first_touch_disks(mech, profile, q[None], np.array([r]))

    def gap(t):
        return np.hypot(*(2.0 * np.array([math.cos(t), math.sin(t)]) - q)) - (R + r)

    t_exact = brentq(gap, -0.5, 1.5, xtol=1e-15)
    assert touch.t[0] == pytest.approx(t_exact, abs=1e-9 * 2.0)
    c = 2.0 * np.array([math.cos(t_exact), math.sin(t_exact)])
    expected_point = c + R * (q - c) / np.linalg.norm(q - c)
    assert np.allclose(touch.point[0], expected_point, atol=1e-7)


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


def test_grasps_figure_shows_the_simulated_contacts(shipped):
    from shapecli.plot.planar import figures

    task = shipped.task("pose_invariant_gripper")
    design = shipped.design("pose_invariant_gripper")
    figs = figures(task, design)
    assert "grasps" in figs
    fig = figs["grasps"]
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert len(panels) == 4
    dots = [
        np.asarray(line.get_xydata())[0]
        for line in panels[0].get_lines()
        if line.get_marker() == "o"
    ]
    first = next(c for c in design.first_contact if c.instance.finger == 0)
    assert any(np.allclose(d, first.point) for d in dots)
    assert "OK" in panels[0].get_title()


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
