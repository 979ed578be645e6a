"""`shapecli export` on every shipped design, planar and hand: each applicable format is
written from design.json alone and read back by an independent reader (export/files.py:
export_files, the registered formats)."""

import io
import json
import re
import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
import pytest
import trimesh

from shapecli.cli import app
from shapecli.config import EXPORT_FORMATS
from shapecli.errors import ExportError
from shapecli.export import HAND_FORMATS, export_files
from shapecli.export.glb import Y_UP_FROM_Z_UP
from shapecli.export.step import step_solids
from shapecli.export.units import METRES, UNIT_SCALE
from shapecli.geometry.surface import HeightSurface
from tests.helpers import SHIPPED, SPATIAL, read_glb

ALL = sorted(SHIPPED + SPATIAL)


def _export(runner, folder, out, *flags):
    result = runner.invoke(app, ["export", str(folder / "design.json"), "--out", str(out), *flags])
    assert result.exit_code == 0, result.output
    return {p.name: p.read_bytes() for p in out.iterdir()}


@pytest.mark.slow
@pytest.mark.parametrize("path", ALL, ids=lambda p: p.stem)
def test_every_design_exports_every_applicable_format(path, shipped, runner, tmp_path):
    folder, _ = shipped.synth(path.stem)
    design = json.loads((folder / "design.json").read_text())
    hand = design.get("hand") is not None
    formats = HAND_FORMATS if hand else EXPORT_FORMATS
    files = _export(runner, folder, tmp_path, *(f"--{f}" for f in formats))
    name, units = design["name"], design["units"]
    # meshes are written in millimetres whatever the design's unit (STL has none)
    stl = trimesh.load(io.BytesIO(files[f"{name}.stl"]), file_type="stl")
    to_mm = UNIT_SCALE[(units, "mm")]
    assert stl.is_watertight and stl.volume > 0
    if f"{name}.3mf" in files:
        solid = trimesh.load(io.BytesIO(files[f"{name}.3mf"]), file_type="3mf")
        assert solid.volume == pytest.approx(stl.volume, rel=1e-6)
    step = files[f"{name}.step"]
    solids, volume, valid = step_solids(step, units)
    # a hand's B-rep is built from its mesh's grid (8e-5 apart on the MLab finger; the
    # read-back's tessellation), a planar part's from its outline's curves
    rel = 3e-3 if hand else 5e-3
    assert solids == 1 and valid and volume * to_mm**3 == pytest.approx(stl.volume, rel=rel)
    if hand:  # a B-rep with the spline's own surface, not the faceted fallback
        assert b"B_SPLINE_SURFACE_WITH_KNOTS" in step and len(step) < 2_000_000
    else:
        assert b"B_SPLINE_CURVE_WITH_KNOTS" in step
    if not hand:  # curves, not the outline's thousands of segments: the hub an arc
        assert len(step) < 300_000
        if design["mechanism"]["type"] == "revolute" and design["export"]["part"]["hub_radius"]:
            assert step.count(b"CIRCLE(") >= 2  # the bore and the hub's arc
    drawing = f"{name}-drawing" if hand else name
    ET.fromstring(files[f"{drawing}.svg"])
    doc = ezdxf.read(io.StringIO(files[f"{drawing}.dxf"].decode()))
    assert doc.header["$INSUNITS"] == {"mm": 4, "in": 1}[units]
    nodes = read_glb(files[f"{name}.glb"])
    lo = np.min([v[0] for v in nodes.values()], axis=0)
    hi = np.max([v[1] for v in nodes.values()], axis=0)
    # the scene holds every part: at least finger 0, in metres (both float32: 1e-7 m), a
    # hand's turned from W's Z-up to glTF's Y-up
    turn = Y_UP_FROM_Z_UP if hand else np.eye(3)
    corners = trimesh.bounds.corners(stl.bounds) @ turn.T * METRES["mm"]
    assert np.all(lo <= corners.min(0) + 1e-7)
    assert np.all(hi >= corners.max(0) - 1e-7)
    # synth's own exports are the same bytes as export's, from the file alone
    for written in folder.iterdir():
        if written.suffix in (".stl", ".svg") and written.name in files:
            assert files[written.name] == written.read_bytes(), written.name


@pytest.mark.slow
def test_a_hand_design_exports_its_finger_and_assembly(shipped, runner, tmp_path):
    folder, _ = shipped.synth("mlab_hand.resolved")
    files = _export(runner, folder, tmp_path, "--stl", "--glb", "--units", "mm")
    finger = trimesh.load(io.BytesIO(files["mlab-hand.stl"]), file_type="stl")
    inches = export_files(json.loads((folder / "design.json").read_text()), None, ["stl"], "in")
    inches = trimesh.load(io.BytesIO(inches["mlab-hand.stl"]), file_type="stl")
    assert finger.volume == pytest.approx(inches.volume * 25.4**3, rel=1e-6)  # float32 STL
    nodes = read_glb(files["mlab-hand.glb"])
    assert set(nodes) == {"finger-0", "finger-1", "finger-2", "palm"}
    lo, hi = nodes["finger-0"]
    corners = trimesh.bounds.corners(inches.bounds) @ Y_UP_FROM_Z_UP.T * 0.0254
    assert np.allclose(lo, corners.min(0), atol=1e-7)  # float32 files
    assert np.allclose(hi, corners.max(0), atol=1e-7)


@pytest.mark.slow
def test_a_format_no_exporter_has_is_refused(shipped):
    design = shipped.outcome("mlab_hand.resolved").design_dict
    with pytest.raises(ExportError, match="format 'pdf' does not apply to a hand design"):
        export_files(design, None, ["stl", "pdf"])


@pytest.mark.slow
def test_the_finger_drawing_is_in_true_units_and_carries_the_surface(shipped, runner, tmp_path):
    """The side view's centre line is the fitted spline's x = F(c, z) on the centre plane
    (at its vertices and between them, within 1e-4 in); the DXF has a layer per view."""
    folder, _ = shipped.synth("mlab_hand.resolved")
    design = json.loads((folder / "design.json").read_text())
    files = _export(runner, folder, tmp_path, "--svg", "--dxf")
    assert set(files) == {"mlab-hand-drawing.svg", "mlab-hand-drawing.dxf"}
    root = ET.fromstring(files["mlab-hand-drawing.svg"])
    ns = "{http://www.w3.org/2000/svg}"
    width, height = root.get("width"), root.get("height")
    assert width.endswith("in") and height.endswith("in")
    # one user unit is 0.1 mm: 254 an inch (the font sizes many user units)
    box = [float(v) for v in root.get("viewBox").split()]
    assert box[:2] == [0, 0]
    assert box[2:] == pytest.approx([254 * float(width[:-2]), 254 * float(height[:-2])], rel=1e-7)
    paths = {p.get("id"): p.get("d") for p in root.iter(f"{ns}path")}
    xz = np.array(
        [
            [float(v) for v in pair.split(",")]
            for pair in re.findall(r"[-\d.]+,[-\d.]+", paths["centre-line"])
        ]
    )
    surface = HeightSurface.from_dict(design["surface"])
    y0, y1, z0, z1 = surface.outline
    mid = 0.5 * (xz[1:] + xz[:-1])
    for pts in (xz, mid):
        exact = surface.point(np.full(len(pts), 0.5 * (y0 + y1)), pts[:, 1])[:, 0]
        assert np.max(np.abs(pts[:, 0] - exact)) <= 1e-4
    assert xz[0, 1] == pytest.approx(z0) and xz[-1, 1] == pytest.approx(z1)
    groups = {g.get("id") for g in root.iter(f"{ns}g")}
    assert {"side-view", "palm-view", "section-A", "dimensions"} <= groups
    doc = ezdxf.read(io.StringIO(files["mlab-hand-drawing.dxf"].decode()))
    assert doc.header["$INSUNITS"] == 1
    layers = {e.dxf.layer for e in doc.modelspace()}
    assert {"SIDE", "CENTRE_LINE", "PALM_VIEW", "SECTIONS", "DIMENSIONS"} <= layers
    texts = " ".join(e.dxf.text for e in doc.modelspace().query("TEXT"))
    assert "overall length" in texts and "joint at x 2" in texts


def test_every_registered_planar_format_has_a_writer():
    from shapecli.export import EXPORTERS, PLANAR_FORMATS
    from shapecli.formats import FORMATS, file_units

    assert set(EXPORTERS) | {"glb"} == set(PLANAR_FORMATS)  # the scene: export_files's
    assert file_units("a.stl", "in") == "mm" and file_units("a.stl", "in", "in") == "in"
    assert file_units("a.step", "in") == "in" and file_units("a.glb", "in", "mm") == "m"
    assert file_units("a-meshes/finger0.stl", "mm") == "m" and file_units("a.png", "mm") is None
    assert {f.units for f in FORMATS.values()} == {"mesh", "design", "metres"}
