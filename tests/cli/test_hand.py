"""`shapecli synth` on the spatial hand tasks: the file contract, re-checked from the files."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shapecli.cli import app
from tests.helpers import ROOT, SPATIAL


@pytest.fixture
def mlab(shipped):
    """`shapecli synth tasks/mlab_hand.resolved.yaml`: its output folder and stdout."""
    return shipped.synth("mlab_hand.resolved")


@pytest.mark.slow
def test_spatial_tasks_are_shipped():
    assert {p.stem for p in SPATIAL} == {
        "mlab_hand.resolved",
        "spatial_revolute_example",
        "spatial_contacts_example",
    }


def _step_data(step: bytes) -> bytes:
    return step.split(b"DATA;", 1)[1]  # the header holds the time it was written


@pytest.mark.slow
def test_two_processes_write_the_files_one_writes(mlab, shipped):
    """synth --jobs 2 makes the STEP and some renders in a worker process
    (:mod:`shapecli.app.hand_run`): every file is the one-process run's (design.json but
    its stage times, the STEP but its header's time stamp)."""
    out, _ = mlab
    serial = shipped.outcome("mlab_hand.resolved").files
    assert sorted(serial) == sorted(p.name for p in out.iterdir() if p.suffix != ".yaml")
    for name, data in serial.items():
        written = (out / name).read_bytes()
        if name == "design.json":
            a, b = json.loads(written), json.loads(data)
            a["checks"].pop("stage_times_s"), b["checks"].pop("stage_times_s")
            assert a == b
        elif name.endswith(".step"):
            assert _step_data(written) == _step_data(data)
        else:
            assert written == data, name


@pytest.mark.slow
def test_mlab_hand_meets_the_bars_and_prints_its_stages(mlab):
    out, text = mlab
    design = json.loads((out / "design.json").read_text())
    checks = design["checks"]
    assert checks["passed"] is True
    assert checks["strip_normal_error_deg"] <= 1e-6  # exact strips, before fitting
    assert checks["max_normal_error_deg"] <= 0.25 and checks["max_position_error"] <= 0.01
    # the fit's worst per strip (per grasp type), in the file and the summary
    fits = {r["family"]: r for r in checks["surface_fit"]}
    assert set(fits) == {f["name"] for f in design["families"]}
    assert all(r["max_normal_error_deg"] <= 0.25 for r in fits.values())
    assert all(r["max_position_error"] <= 0.01 for r in fits.values())
    assert "worst per strip:" in text and "lying.finger1 " in text
    assert checks["tolerances"]["position_error"] <= 0.01  # the bar: 0.01 in
    # one row per strip: the pinch has one per finger, the lying cylinders one per finger
    # (finger 0's on the enveloping strip)
    rows = checks["first_contact_summary"]
    assert sorted(r["grasp"] for r in rows) == sorted(
        ["circular_enveloping", "circular_fingertip", "prismatic_fingertip"]
        + ["pinch"] * 2
        + ["prismatic_enveloping"] * 3
    )
    count = {"pinch": 193, "prismatic_enveloping": 77}
    for row in rows:
        assert row["objects"] == count.get(row["grasp"], 157)
        assert row["failed"] == 0
        assert row["max_normal_error_deg"] <= 0.5 and row["max_through_centre_deg"] <= 0.5
    # the contact geometry asked of each object type, to the simulation's precision
    # (where the enveloping cradle osculates the smallest objects -- spheres, and the lying
    # cylinders finger 0 meets with the same strip -- the touch's position is ill-conditioned)
    worst = {}
    for r in rows:
        key = "lying.finger0" if r["family"] == "lying.finger0" else r["grasp"]
        worst[key] = max(worst.get(key, 0.0), r["max_through_centre_deg"])
    assert worst["prismatic_fingertip"] <= 1e-4 and worst["pinch"] <= 1e-4
    assert worst["prismatic_enveloping"] <= 1e-4  # fingers 1 and 2 on the flanks
    assert max(worst["circular_enveloping"], worst["lying.finger0"]) <= 1e-2
    assert worst["circular_fingertip"] <= 1e-2
    for stage in ("targets", "strips", "surface fit", "verification", "export"):
        assert stage in text
    # the thesis's sizes are among the checked spheres
    by_grasp = {}
    for t in design["targets"]:
        for o in t["objects"]:
            by_grasp.setdefault(o["grasp"], []).append(o.get("radius", o.get("side")))
    env, tip = np.sort(by_grasp["circular_enveloping"]), np.sort(by_grasp["circular_fingertip"])
    cyl = np.sort(by_grasp["prismatic_fingertip"])
    assert env[0] == pytest.approx(0.75) and env[-1] == pytest.approx(1.5)
    assert tip[0] == pytest.approx(0.375) and tip[-1] == pytest.approx(0.75)
    assert cyl[0] == pytest.approx(0.125) and cyl[-1] == pytest.approx(0.625)
    assert np.diff(env).max() <= 0.005 and np.diff(tip).max() <= 0.003  # every size between
    assert np.diff(cyl).max() <= 0.0033
    sides = np.sort(by_grasp["pinch"])
    assert sides[0] == pytest.approx(0.25) and sides[-1] == pytest.approx(1.0)
    lying = np.unique(by_grasp["prismatic_enveloping"])  # each size once per finger
    assert lying[0] == pytest.approx(0.75) and lying[-1] == pytest.approx(1.0)
    assert len(by_grasp["prismatic_enveloping"]) == 3 * len(lying) == 3 * 77
    # the thesis's sizes (Fig. 37-39) are checked sizes, not only bracketed by them
    for sizes, thesis in [
        (env, (0.75, 1.125, 1.5)),
        (cyl, (0.125, 0.25, 0.5)),
        (sides, (0.25, 0.5, 1.0)),
    ]:
        assert all(np.min(np.abs(sizes - v)) <= 1e-9 for v in thesis)


@pytest.mark.slow
def test_surface_from_the_file_holds_every_strip_sample(mlab):
    """Rebuild F(y, z) from design.json alone and re-measure the strips against it."""
    from shapecli.geometry.surface import HeightSurface

    out, _ = mlab
    design = json.loads((out / "design.json").read_text())
    s = design["surface"]
    surface = HeightSurface(
        np.asarray(s["knots_y"]),
        np.asarray(s["knots_z"]),
        np.asarray(s["coefficients"]),
        tuple(s["outline"]),
        None if s["taper"] is None else tuple(s["taper"]),
    )
    for fam in design["families"]:
        shape = np.array([x["shape_point"] for x in fam["samples"]])
        x = surface.point(shape[:, 1], shape[:, 2])[:, 0]
        assert np.max(np.abs(x - shape[:, 0])) <= 0.01
    verts = np.asarray(s["vertices"])
    assert np.allclose(surface.point(verts[:, 1], verts[:, 2]), verts, atol=1e-12)
    # the mesh keeps to the tapered outline: 0.8 in wide at the base, 0.4 in at the tip
    assert np.all(surface.inside(verts[:, 1], verts[:, 2], slack=1e-12))
    top = verts[:, 2] >= verts[:, 2].max() - 1e-12
    assert np.ptp(verts[top, 1]) == pytest.approx(0.4)
    assert np.ptp(verts[verts[:, 2] <= verts[:, 2].min() + 1e-12, 1]) == pytest.approx(0.8)
    # the bridges between the grasps are in the file and the surface follows them too
    names = [b["name"] for b in design["bridges"]]
    assert names == ["lead -> enveloping", "enveloping -> cylinders", "cylinders -> fingertip"]
    for bridge in design["bridges"]:
        bp = np.asarray(bridge["points"])
        assert np.max(np.abs(surface.point(bp[:, 1], bp[:, 2])[:, 0] - bp[:, 0])) <= 1e-3
    assert np.asarray(s["faces"]).max() < len(verts)


@pytest.mark.slow
def test_finger_and_hand_meshes_are_solids(mlab):
    import trimesh

    out, _ = mlab
    finger = trimesh.load(out / "mlab-hand.stl")
    assert finger.is_watertight and finger.is_winding_consistent and finger.volume > 0
    hand = trimesh.load(out / "mlab-hand-assembly.stl")
    bodies = hand.split(only_watertight=False)
    assert len(bodies) == 4  # three fingers and the palm
    palm = np.pi * 2.0**2 * 0.25 * 25.4**3  # a 2 in disk 0.25 in thick; meshes in mm
    assert hand.volume == pytest.approx(3 * finger.volume + palm, rel=2e-3)
    for fam in ("enveloping", "cylinders", "fingertip", "pinch", "lying"):
        assert (out / f"mlab-hand-{fam}.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_finger_step_reimports_as_one_solid_with_the_stl_volume(mlab):
    import trimesh

    from shapecli.export.step import step_solids

    out, _ = mlab
    solids, volume, valid = step_solids((out / "mlab-hand.step").read_bytes(), "in")
    assert solids == 1 and valid
    stl_mm = trimesh.load(out / "mlab-hand.stl").volume  # STL in millimetres
    assert volume * 25.4**3 == pytest.approx(stl_mm, rel=1e-2)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("      height: 3.0\n", ""), "missing height: the held spheres' centre above the palm"),
        (("radius: [0.75, 1.5]", "radius: [1.5, 0.75]"), r"\[1.5, 0.75\]: expected 0 < min < max"),
        (
            ("tip_width: 0.4", "tip_width: 1.2"),
            r"hand.outline.tip_width: 1.2: expected at most the width \(0.8\)",
        ),
        (("tip_width: 0.4, ", ""), r"hand.outline.taper_z: given without a tip_width"),
        (
            (
                "  grasps:",
                "  contacts:\n    - {name: c, points: [[1, 0, 1], [1, 0, 2]], "
                "normals: [[-1, 0, 0], [-1, 0, 0], [-1, 0, 0]]}\n  grasps:",
            ),
            r"hand.contacts\[0\].normals: 3 normals for 2 points: expected one each",
        ),
        (
            (
                "  grasps:",
                "  contacts:\n    - name: c\n      grid: {points: [[[1, 0, 1], [1, 0.1, 1], "
                "[1, 0.2, 1]], [[1, 0, 2], [1, 0.1, 2], [1, 0.2, 2]], [[1, 0, 3], [1, 0.1, 3], "
                "[1, 0.2, 3]]], normals: [[[-1, 0, 0], [-1, 0, 0], [-1, 0, 0]], [[-1, 0, 0], "
                "[-1, 0, 0], [-1, 0, 0]], [[-1, 0, 0], [-1, 0, 0], [-1, 0, 0]]]}\n  grasps:",
            ),
            r"hand.contacts\[0\]: a patch needs start_deg",
        ),
    ],
)
def test_bad_hand_tasks_are_clear_errors(runner, tmp_path, change, message):
    import re

    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    bad = tmp_path / "h.yaml"
    bad.write_text(text.replace(*change, 1))
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert re.search(message, result.stderr), result.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_hand_on_a_planar_mechanism_is_explained(runner, tmp_path):
    bad = tmp_path / "p.yaml"
    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    start = text.index("mechanism:")
    end = text.index("hand:")
    bad.write_text(
        text[:start] + "mechanism:\n  type: revolute\n  center: [2, 0]\n"
        "  travel_deg: [-60, 90]\n" + text[end:]
    )
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "the hand is spatial; expected a revolute3d mechanism" in result.stderr


def test_spatial_mechanism_without_a_hand_is_explained(runner, tmp_path):
    bad = tmp_path / "s.yaml"
    bad.write_text(
        "name: s\nmechanism:\n  type: revolute3d\n  point: [0, 0, 0]\n  axis: [0, 0, 1]\n"
        "  travel_deg: [-10, 10]\n"
    )
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "hand: missing; a spatial mechanism's task needs a hand section" in result.stderr


@pytest.mark.slow
def test_batch_runs_hand_tasks_beside_planar_ones(runner, tmp_path):
    import shutil

    folder = tmp_path / "tasks"
    folder.mkdir()
    for name in ("spatial_revolute_example.yaml", "prismatic_jaw.yaml"):
        shutil.copy(ROOT / "tasks" / name, folder / name)
    out = tmp_path / "out"
    result = runner.invoke(app, ["batch", str(folder), "--out", str(out), "--jobs", "1"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert {t["task"]: t["status"] for t in summary["tasks"]} == {
        "spatial_revolute_example": "passed",
        "prismatic_jaw": "passed",
    }
    assert (out / "spatial_revolute_example" / "spatial-revolute-example.stl").exists()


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
    # measured: 96 of 471 collide (spheres up to 0.83 in enveloped and 0.44 in held,
    # cylinders up to 0.29 in), and nothing else fails
    failed = [c for c in checks if not c["ok"]]
    collide = [c for c in failed if "overlap" in c["reason"] and "they collide" in c["reason"]]
    assert len(collide) >= 0.9 * len(failed)
    for grasp, largest in [
        ("circular_enveloping", 0.9),
        ("circular_fingertip", 0.5),
        ("prismatic_fingertip", 0.35),  # the small ones: the pads meet round them
    ]:
        radii = [c["radius"] for c in collide if c["grasp"] == grasp]
        assert radii and max(radii) < largest


@pytest.mark.slow
def test_check_reruns_a_hand_design_from_its_file(runner, mlab, tmp_path):
    """`shapecli check` rebuilds the joint, the surface (with its taper) and every object
    from design.json alone, gets synth's first touches back, and fails a tampered file."""
    out, _ = mlab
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


@pytest.mark.slow
def test_the_shipped_pinch_is_planned_simulated_and_reported(mlab):
    """tasks/mlab_hand.yaml's pinch: two mirror strips on finger 0 (fingers 1 and 2), every
    prism of side 0.25-1 in closed on by both and touched where planned, the two normals
    opposite, and what finger 0 does (it closes on the prism's +x face afterwards), in
    design.json, the summary and a render."""
    out, text = mlab
    design = json.loads((out / "design.json").read_text())
    prisms = [c for c in design["checks"]["first_contact"] if c["type"] == "prism"]
    assert len(prisms) == 2 * 193 and {c["finger"] for c in prisms} == {1, 2}
    for c in prisms:
        assert {"side", "face", "opposite_deg", "finger0"} <= set(c)
        assert c["ok"] and c["reason"] == ""
        assert c["opposite_deg"] <= 0.5 and c["normal_error_deg"] <= 0.5
    by_side = {}
    for c in prisms:
        by_side.setdefault(c["side"], []).append(c)
    for pair in by_side.values():  # fingers 1 and 2 are mirror images: same t, same errors
        a, b = pair
        assert a["t_deg"] == pytest.approx(b["t_deg"], abs=1e-6)
        # finger 0 reaches the prism only after both pinching fingers have touched it
        assert a["finger0"]["t_deg"] > a["t_deg"]
    assert "pinch, finger 0" in text
    assert (out / "mlab-hand-pinch.png").exists()


@pytest.mark.slow
def test_explicit_strip_and_patch_are_solved_and_fitted(runner, tmp_path):
    """tasks/spatial_contacts_example.yaml: the patch was built from a known surface
    x = 0.55 + 0.12 (z - 1.2) + 0.15 y^2 met row by row at t = 0.25 (z - 1.2): the
    least-squares configuration field and the fitted surface give both back."""
    out = tmp_path / "o"
    task = ROOT / "tasks" / "spatial_contacts_example.yaml"
    result = runner.invoke(app, ["synth", str(task), "--out", str(out), "--no-export"])
    assert result.exit_code == 0, result.output
    design = json.loads((out / "design.json").read_text())
    assert design["checks"]["passed"] is True
    (patch,) = design["patches"]
    t = np.radians(np.asarray(patch["t_deg"]))
    z = np.linspace(1.2, 1.8, 5)
    # the contacts are rounded to 1e-6 in the file: t back to ~2e-5 rad
    assert np.abs(t - 0.25 * (z - 1.2)[:, None]).max() <= 5e-5
    assert patch["gradient_residual"] <= 1e-4 and patch["mapped_normal_error_deg"] <= 0.05
    shape = np.asarray(patch["shape"]).reshape(-1, 3)
    known = 0.55 + 0.12 * (shape[:, 2] - 1.2) + 0.15 * shape[:, 1] ** 2
    assert np.abs(shape[:, 0] - known).max() <= 1e-4  # the t error x ~2.3 in from the joint
    assert "patch side" in result.stdout and "no objects to close" in result.stdout


@pytest.mark.slow
def test_an_incompatible_patch_is_reported(runner, tmp_path):
    """The prismatic-fingertip line contact swept over cylinder sizes (docs/conventions.md §6
    item 3) as an explicit patch: every mapped contact stays in the finger's plane, so the
    patch's own surface is ~90 deg off its normals and the fitted finger cannot hold them."""
    rows = []
    normals = []
    for r in np.linspace(0.125, 0.5, 4):
        rows.append([[float(r), 0.0, float(z)] for z in (1.9, 2.0, 2.1)])
        normals.append([[-1.0, 0.0, 0.0]] * 3)
    text = (
        (ROOT / "tasks" / "spatial_contacts_example.yaml").read_text().split("  contacts:")[0]
        + "  contacts:\n    - name: line\n      start_deg: 0\n      grid:\n"
        + f"        points: {json.dumps(rows)}\n        normals: {json.dumps(normals)}\n"
    )
    task = tmp_path / "line.yaml"
    task.write_text(text)
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(task), "--out", str(out), "--no-export"])
    assert result.exit_code == 1, result.output
    design = json.loads((out / "design.json").read_text())
    (patch,) = design["patches"]
    assert patch["mapped_normal_error_deg"] >= 60.0
    assert design["checks"]["passed"] is False


@pytest.mark.slow
def test_the_finger_body_reaching_an_object_first_fails(runner, tmp_path):
    """A hub of radius 1.4 in makes the finger's body (the hub and the web, the hull of hub
    and plate) reach objects before the working surface does: the larger enveloped spheres
    (measured: from 1.27 in, touched with the finger opened furthest) and every lying
    cylinder of fingers 1 and 2 (their flanks are just above the hub) fail, each named; the
    fingertip spheres, far from the hub, pass."""
    text = (
        (ROOT / "tasks" / "mlab_hand.resolved.yaml")
        .read_text()
        .replace("hub_radius: 0.2", "hub_radius: 1.4")
    )
    bad = tmp_path / "hub.yaml"
    bad.write_text(text)
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(bad), "--out", str(out), "--no-export"])
    assert result.exit_code == 1
    checks = json.loads((out / "design.json").read_text())["checks"]["first_contact"]
    body = "the finger's body"
    env = [c for c in checks if c["grasp"] == "circular_enveloping" and not c["ok"]]
    assert len(env) >= 30 and all(body in c["reason"] for c in env)
    assert min(c["radius"] for c in env) >= 1.2
    flanks = [c for c in checks if c["family"] in ("lying.finger1", "lying.finger2")]
    assert len(flanks) == 2 * 77 and all(body in c["reason"] for c in flanks)
    assert all(c["ok"] for c in checks if c["grasp"] == "circular_fingertip")


@pytest.mark.slow
def test_the_finger_back_never_folds_onto_itself(mlab):
    """The slab's back (shapecli.geometry.finger_solid.back_offsets): behind every cross-section
    by at most 0.8 of the surface's smallest convex radius there, so no grid cell of the
    back turns over (its neighbours keep their order across and along the finger); the
    plain 0.2 in offset would fold across the crown (radius 0.173 in) and at the knuckle."""
    from shapecli import tolerances as tol
    from shapecli.geometry.finger_solid import back_offsets
    from shapecli.geometry.surface import HeightSurface

    out, _ = mlab
    s = json.loads((out / "design.json").read_text())["surface"]
    surface = HeightSurface(
        np.asarray(s["knots_y"]),
        np.asarray(s["knots_z"]),
        np.asarray(s["coefficients"]),
        tuple(s["outline"]),
        tuple(s["taper"]),
    )

    def folds(front, back):
        across = np.sum(np.diff(front, axis=0) * np.diff(back, axis=0), -1) <= 0
        along = np.sum(np.diff(front, axis=1) * np.diff(back, axis=1), -1) <= 0
        return int(across.sum()), int(along.sum())

    for grid in (tol.FINGER_MESH_GRID, (41, 801)):
        front, normals = surface.grid(*grid)
        t = back_offsets(surface, front, 0.2)
        assert folds(front, front - t[..., None] * normals) == (0, 0)
        assert 0.04 <= t.min() and t.max() <= 0.2  # at the knuckle: 0.8 x its radius
        plain_across, plain_along = folds(front, front - 0.2 * normals)
        assert plain_across > 0 and plain_along > 0


@pytest.mark.slow
def test_an_outline_from_z_up_to_auto_must_start_below_the_strips(runner, tmp_path):
    """`outline.z: [min, auto]` reaches from min to the highest strip; a min above every
    strip is a located error, exit 2, nothing written."""
    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    assert "z: [0.3, auto]}" in text
    bad = tmp_path / "h.yaml"
    bad.write_text(text.replace("z: [0.3, auto]}", "z: [3.5, auto]}"))
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(bad), "--out", str(out), "--no-export"])
    assert result.exit_code == 2
    assert "hand.outline.z: [3.5, auto]: the highest constraint is at" in result.stderr
    assert "expected min below it" in result.stderr and not out.exists()
