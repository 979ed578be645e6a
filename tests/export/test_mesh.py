"""Exports read back by independent readers: trimesh (STL, 3MF), XML (SVG), ezdxf (DXF)."""

import io
import json
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import trimesh

from shapecli.app.pipeline import synthesize_design
from shapecli.cli import app
from shapecli.config import PartModel, spec_of
from shapecli.errors import PartError
from shapecli.export import export_bytes, part_for_design
from tests.helpers import GOLDEN, GOLDEN_TASKS, ROOT, make_task, svg_of

SVG_NS = "{http://www.w3.org/2000/svg}"


@pytest.fixture
def design_of(shipped):
    """A shipped task and its design file's dict (synthesised once per session)."""
    return lambda name: (shipped.task(name), shipped.outcome(name).design_dict)


def _svg_paths(text):
    root = ET.fromstring(text)
    out = {}
    for path in root.iter(f"{SVG_NS}path"):
        runs = re.split(r"M ", path.get("d"))[1:]
        out[path.get("id")] = [
            np.array(
                [[float(v) for v in xy.split(",")] for xy in re.findall(r"[-0-9.]+,[-0-9.]+", r)]
            )
            for r in runs
        ]
    return root, out


def test_plate_volume_matches_the_analytic_volume(design_of):
    """A straight chamfer of length L, plate width w, thickness h, no flange: V = L w h."""
    _, design = design_of("prismatic_jaw")
    part_model = spec_of(PartModel(thickness=10, back_offset=5, flange_length=0))
    part, _ = part_for_design(design, part_model)
    edge = np.asarray(design["profile"]["points"])
    length = np.linalg.norm(edge[-1] - edge[0])
    mesh = trimesh.load(io.BytesIO(export_bytes(part, "stl", "jaw", "mm")), file_type="stl")
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    assert abs(mesh.volume - length * 5 * 10) <= 1e-3 * length * 5 * 10


@pytest.mark.parametrize("name", ["climbing_cam", "scale_invariant_finger", "prismatic_jaw"])
def test_stl_and_3mf_are_the_same_watertight_solid(name, design_of):
    task, design = design_of(name)
    part, _ = part_for_design(design, task.export.part)
    stl = trimesh.load(io.BytesIO(export_bytes(part, "stl", name, "mm")), file_type="stl")
    three = trimesh.load(io.BytesIO(export_bytes(part, "3mf", name, "mm")), file_type="3mf")
    three = three.to_geometry() if hasattr(three, "to_geometry") else three.dump(concatenate=True)
    assert stl.is_watertight and stl.is_winding_consistent
    # STL stores float32 vertices (7 significant digits)
    assert stl.volume == pytest.approx(part.area * part.thickness, rel=1e-6)
    assert three.volume == pytest.approx(stl.volume, rel=1e-6)


def test_svg_is_in_true_units_and_carries_the_profile(design_of):
    task, design = design_of("climbing_cam")
    part, _ = part_for_design(design, task.export.part)
    text = export_bytes(part, "svg", "climbing-cam", "mm").decode()
    root, paths = _svg_paths(text)
    width = float(root.get("width").removesuffix("mm"))
    # the viewBox in tenths of a millimetre (fonts of many user units); the paths in mm
    assert root.get("width").endswith("mm")
    assert float(root.get("viewBox").split()[2]) == pytest.approx(10 * width, rel=1e-7)
    (edge,) = paths["working-edge"]
    assert np.max(np.abs(edge - np.asarray(design["profile"]["points"]))) <= 1e-6
    assert len(paths["outline"]) == 2  # the plate and the bore
    assert width > np.ptp(edge[:, 0])
    assert "joint" in paths
    # no full-page background rectangle that a laser cutter would cut
    assert not list(root.iter(f"{SVG_NS}rect"))


def test_dxf_reads_back_with_layers_units_and_the_profile(design_of):
    import ezdxf

    task, design = design_of("climbing_cam")
    part, _ = part_for_design(design, task.export.part)
    doc = ezdxf.read(io.StringIO(export_bytes(part, "dxf", "climbing-cam", "mm").decode()))
    assert doc.header["$INSUNITS"] == 4
    assert {"OUTLINE", "WORKING_EDGE", "JOINT"} <= {layer.dxf.name for layer in doc.layers}
    msp = doc.modelspace()
    edges = msp.query('LWPOLYLINE[layer=="WORKING_EDGE"]')
    pts = np.array([p[:2] for p in edges[0].get_points()])
    assert np.max(np.abs(pts - np.asarray(design["profile"]["points"]))) <= 1e-9
    assert len(msp.query('LWPOLYLINE[layer=="OUTLINE"]')) == len(part.polygons)


def test_inch_task_exports_in_inches_and_converts_to_mm(runner, tmp_path):
    text = (ROOT / "tasks" / "climbing_cam.yaml").read_text()
    # the same cam drawn in inches: every length / 25.4
    task = make_task(
        {
            "name": "cam-in",
            "units": "in",
            "mechanism": {"type": "revolute", "center": [0, 0], "travel_deg": [-10, 140]},
            "contacts": [
                {
                    "name": "wall",
                    "points": [[0, 15 / 25.4], [0, 26 / 25.4]],
                    "normal": [-0.2334453638559054, 0.9723699203976766],
                }
            ],
            "export": {
                "formats": ["svg", "dxf"],
                "part": {
                    "thickness": 0.25,
                    "back_offset": 0.3,
                    "hub_radius": 0.25,
                    "bore_diameter": 0.16,
                },
            },
        }
    )
    assert "climbing" in text
    design = synthesize_design(task).to_dict()
    part_in, units = part_for_design(design, task.export.part)
    assert units == "in"
    root, paths = _svg_paths(export_bytes(part_in, "svg", "cam-in", "in").decode())
    assert root.get("width").endswith("in")
    part_mm, units = part_for_design(design, task.export.part, "mm")
    root_mm, paths_mm = _svg_paths(export_bytes(part_mm, "svg", "cam-in", "mm").decode())
    assert units == "mm" and root_mm.get("width").endswith("mm")
    assert np.allclose(paths_mm["working-edge"][0], 25.4 * paths["working-edge"][0], atol=1e-5)
    import ezdxf

    doc = ezdxf.read(io.StringIO(export_bytes(part_in, "dxf", "cam-in", "in").decode()))
    assert doc.header["$INSUNITS"] == 1


def test_back_offset_that_would_fold_the_plate_is_refused(design_of):
    task, design = design_of("climbing_cam")
    with pytest.raises(
        PartError,
        match=r"export.part.back_offset: 40 is not less than the "
        r"working edge's smallest radius of curvature behind it",
    ):
        part_for_design(design, spec_of(PartModel(back_offset=40)))


def test_hub_over_the_working_edge_is_refused(design_of):
    _, design = design_of("climbing_cam")
    with pytest.raises(
        PartError,
        match=r"export.part.hub_radius: the hub and web cover the "
        r"working edge",
    ):
        part_for_design(design, spec_of(PartModel(hub_radius=18, back_offset=2)))


def test_synth_writes_the_requested_exports_and_export_rewrites_them(runner, tmp_path):
    out = tmp_path / "cam"
    result = runner.invoke(
        app, ["synth", str(ROOT / "tasks" / "climbing_cam.yaml"), "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    for ext in ("svg", "dxf", "stl", "3mf"):
        assert (out / f"climbing-cam.{ext}").stat().st_size > 0
    design = json.loads((out / "design.json").read_text())
    assert design["export"]["part"]["bore_diameter"] == 4
    again = tmp_path / "again"
    result = runner.invoke(
        app,
        [
            "export",
            str(out / "design.json"),
            "--stl",
            "--svg",
            "--out",
            str(again),
            "--units",
            "in",
        ],
    )
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in again.iterdir()) == ["climbing-cam.stl", "climbing-cam.svg"]
    assert 'width="' in (again / "climbing-cam.svg").read_text()
    assert 'in" height' in (again / "climbing-cam.svg").read_text()


def test_export_of_a_bad_design_file_is_a_clear_error(runner, tmp_path):
    bad = tmp_path / "design.json"
    bad.write_text("{not json")
    result = runner.invoke(app, ["export", str(bad), "--svg"])
    assert result.exit_code == 2
    assert "not a shapecli design file" in result.stderr


NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


@pytest.mark.parametrize("name", GOLDEN_TASKS)
def test_svg_matches_its_golden_file(name, design_of):
    """Unintended geometry changes show here; regenerate with python -m tests.regenerate_golden.
    Numbers are compared to 1e-6 units (last-digit noise of the solver is not a change)."""
    new, old = svg_of(*design_of(name)), (GOLDEN / f"{name}.svg").read_text()
    assert NUMBER.sub("#", new) == NUMBER.sub("#", old)
    a = np.array([float(v) for v in NUMBER.findall(new)])
    b = np.array([float(v) for v in NUMBER.findall(old)])
    assert a.shape == b.shape and np.max(np.abs(a - b)) <= 1e-6


def test_stl_carries_the_working_edge(design_of):
    task, design = design_of("climbing_cam")
    part, _ = part_for_design(design, task.export.part)
    mesh = trimesh.load(io.BytesIO(export_bytes(part, "stl", "cam", "mm")), file_type="stl")
    from scipy.spatial import cKDTree

    bottom = mesh.vertices[np.abs(mesh.vertices[:, 2]) < 1e-9][:, :2]
    d, _ = cKDTree(bottom).query(np.asarray(design["profile"]["points"]))
    size = float(np.max(np.ptp(mesh.vertices, axis=0)))
    assert d.max() <= 1e-4 * size


@pytest.mark.parametrize("name", ["climbing_cam", "scale_invariant_finger", "prismatic_jaw"])
def test_step_is_one_valid_solid_with_the_stl_volume(name, design_of):
    from shapecli.export.step import step_solids

    task, design = design_of(name)
    part, units = part_for_design(design, task.export.part)
    solids, volume, valid = step_solids(export_bytes(part, "step", name, units))
    stl = trimesh.load(io.BytesIO(export_bytes(part, "stl", name, units)), file_type="stl")
    assert solids == 1 and valid
    assert abs(volume - stl.volume) <= 5e-3 * stl.volume


def test_step_working_edge_is_the_profile(design_of):
    from OCP.GeomAPI import GeomAPI_ProjectPointOnCurve
    from OCP.gp import gp_Pnt

    from shapecli.export.step import fit_working_edge

    _, design = design_of("climbing_cam")
    points = np.asarray(design["profile"]["points"])
    size = float(np.max(np.ptp(points, axis=0)))
    curve = fit_working_edge(points, size)
    far = max(
        GeomAPI_ProjectPointOnCurve(gp_Pnt(x, y, 0.0), curve).LowerDistance() for x, y in points
    )
    assert far <= 1e-4 * size


def test_step_in_inches_has_an_inch_length_unit(design_of):
    from shapecli.export.step import step_solids

    task, design = design_of("climbing_cam")
    part_in, units = part_for_design(design, task.export.part, "in")
    data = export_bytes(part_in, "step", "cam", units)
    assert b"CONVERSION_BASED_UNIT('INCH'" in data
    solids, volume, valid = step_solids(data, "in")
    assert solids == 1 and valid
    assert volume == pytest.approx(part_in.area * part_in.thickness, rel=5e-3)


def test_svg_annotations_mark_the_contacts_and_the_camming_angle(runner, tmp_path):
    out = tmp_path / "cam"
    runner.invoke(app, ["synth", str(ROOT / "tasks" / "climbing_cam.yaml"), "--out", str(out)])
    plain = (out / "climbing-cam.svg").read_text()
    assert 'id="annotations"' not in plain  # what a laser cutter gets by default
    result = runner.invoke(
        app,
        [
            "export",
            str(out / "design.json"),
            "--svg",
            "--annotate",
            "--out",
            str(tmp_path / "notes"),
        ],
    )
    assert result.exit_code == 0, result.output
    root = ET.parse(tmp_path / "notes" / "climbing-cam.svg").getroot()
    group = [g for g in root.iter(f"{SVG_NS}g") if g.get("id") == "annotations"][0]
    assert len(list(group.iter(f"{SVG_NS}circle"))) == 5
    label = next(group.iter(f"{SVG_NS}text")).text
    assert label == "wall (normal 13.5 deg from the contact line)"
