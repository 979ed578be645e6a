"""Drawings read as a maker's tools read them: the SVGs rendered by resvg (each text present,
inside its box, nothing drawn across it), their texts' boxes from the SVG's own text
elements, the DXFs by ezdxf (its auditor, the extents, the DIMENSION entities' measurements)
and the planar DXF's contour as a laser cutter follows it."""

import io
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import ezdxf
import numpy as np
import pytest
from ezdxf import bbox

from shapecli import tolerances as tol
from shapecli.export import export_bytes, export_files, part_for_design
from shapecli.export.labels import ASCENT, CHAR_WIDTH, DESCENT
from shapecli.export.sheet_dxf import DXF_TEXT
from shapecli.geometry.finger_solid import back_offsets
from shapecli.geometry.surface import HeightSurface
from tests.helpers import GOLDEN_TASKS

resvg_py = pytest.importorskip("resvg_py")

NS = "{http://www.w3.org/2000/svg}"
# a number in a text, not a digit of a name (finger1)
NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?")
# the font every render uses: matplotlib's own DejaVu Sans (the widest listed family)
FONT = Path(__import__("matplotlib").get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"


@pytest.fixture(scope="module")
def hand(shipped):
    """The MLab Hand's design and its drawing (with the finger's STL) in inches and in mm."""
    design = shipped.outcome("mlab_hand.resolved").design_dict
    files = {u: export_files(design, None, ["svg", "dxf", "stl"], u) for u in ("in", "mm")}
    return design, files


@pytest.fixture(scope="module")
def planar(shipped):
    """Annotated planar SVGs and DXFs (part and assembly), in mm and in inches."""
    out = {}
    for name in ("climbing_cam", "scale_invariant_gripper"):
        task, design = shipped.task(name), shipped.outcome(name).design_dict
        for units in ("mm", "in"):
            files = export_files(design, task.export.part, ["svg", "dxf"], units, annotate=True)
            out.update({(units, k): v for k, v in files.items()})
    return out


def _texts(root) -> list[tuple[str, str, np.ndarray]]:
    """(id, text, box [x0, y0, x1, y1] in user units, y down) of every text element, its box
    estimated as the drawings state: CHAR_WIDTH em a character, ASCENT/DESCENT em."""
    out = []
    for t in root.iter(f"{NS}text"):
        x, y, size = (float(t.get(k)) for k in ("x", "y", "font-size"))
        w = len(t.text) * CHAR_WIDTH * size
        x0 = x - {"start": 0.0, "middle": 0.5, "end": 1.0}[t.get("text-anchor", "start")] * w
        out.append(
            (t.get("id"), t.text, np.array([x0, y - ASCENT * size, x0 + w, y + DESCENT * size]))
        )
    return out


def _transform(text: str | None, matrix: np.ndarray) -> np.ndarray:
    for op, args in re.findall(r"(translate|scale)\(([^)]*)\)", text or ""):
        a, b = (float(v) for v in re.split(r"[ ,]+", args.strip()))
        step = (
            np.array([[1, 0, a], [0, 1, b], [0, 0, 1.0]])
            if op == "translate"
            else np.diag([a, b, 1.0])
        )
        matrix = matrix @ step
    return matrix


def _segments(node, matrix=None) -> list[np.ndarray]:
    """Every straight segment of the paths (M/L/Z), in user units."""
    matrix = _transform(node.get("transform"), np.eye(3) if matrix is None else matrix)
    out = []
    if node.tag == f"{NS}path":
        for run in re.split(r"M ", node.get("d"))[1:]:
            pts = np.array(
                [[float(v) for v in p.split(",")] for p in re.findall(r"[-\d.e]+,[-\d.e]+", run)]
            )
            if run.strip().endswith("Z"):
                pts = np.vstack([pts, pts[:1]])
            pts = pts @ matrix[:2, :2].T + matrix[:2, 2]
            out.append(np.stack([pts[:-1], pts[1:]], axis=1))
    for child in node:
        out += _segments(child, matrix)
    return out


def _crosses(segments: np.ndarray, box: np.ndarray) -> bool:
    """Whether any segment (m, 2, 2) meets the box (Liang-Barsky clipping)."""
    p, d = segments[:, 0], segments[:, 1] - segments[:, 0]
    lo, hi = np.zeros(len(p)), np.ones(len(p))
    for k, (a, b) in enumerate(((box[0], box[2]), (box[1], box[3]))):
        with np.errstate(divide="ignore", invalid="ignore"):
            t0, t1 = (a - p[:, k]) / d[:, k], (b - p[:, k]) / d[:, k]
        flat = d[:, k] == 0
        inside = (p[:, k] >= a) & (p[:, k] <= b)
        lo = np.where(flat, np.where(inside, lo, 2.0), np.maximum(lo, np.minimum(t0, t1)))
        hi = np.where(flat, np.where(inside, hi, -1.0), np.minimum(hi, np.maximum(t0, t1)))
    return bool(np.any(lo <= hi))


def _svgs(hand, planar) -> dict[str, str]:
    out = {f"{u}-mlab-hand-drawing": f["mlab-hand-drawing.svg"] for u, f in hand[1].items()}
    out.update({f"{u}-{k}": v for (u, k), v in planar.items() if k.endswith(".svg")})
    return {k: v.decode() for k, v in out.items()}


@pytest.mark.slow
def test_the_mm_drawing_has_no_inch_value(hand):
    """Every text of the mm sheet is the inch sheet's with each length times 25.4, and the
    overall length is the mm finger's (95.7 mm)."""
    design, files = hand
    sheets = {
        u: {i: t for i, t, _ in _texts(ET.fromstring(f["mlab-hand-drawing.svg"]))}
        for u, f in files.items()
    }
    assert sheets["mm"].keys() == sheets["in"].keys()
    for key, text in sheets["mm"].items():
        assert not re.search(r"\d\s*in\b|\bin[,)]|\bin$", text), text
        mm = np.array([float(v) for v in NUMBER.findall(text)])
        inch = np.array([float(v) for v in NUMBER.findall(sheets["in"][key])])
        # 4 significant digits (notes, titles) or 2 and 3 decimals (dimensions) each
        assert mm == pytest.approx(25.4 * inch, rel=1e-3, abs=0.02), (text, sheets["in"][key])
    import trimesh

    finger = trimesh.load(io.BytesIO(files["mm"]["mlab-hand.stl"]), file_type="stl")
    length = finger.extents[2]
    assert length == pytest.approx(95.7, abs=0.1)
    (note,) = [t for k, t in sheets["mm"].items() if t.startswith("overall length")]
    assert float(NUMBER.findall(note)[0]) == pytest.approx(length, abs=0.05)
    assert "mm" in note and sheets["mm"]["dim-length"] == f"{length:.2f}".rstrip("0").rstrip(".")
    doc = ezdxf.read(io.StringIO(files["mm"]["mlab-hand-drawing.dxf"].decode()))
    for e in doc.modelspace().query("TEXT"):
        assert not re.search(r"\d\s*in\b|\bin[,)]|\bin$", e.dxf.text), e.dxf.text


@pytest.mark.slow
def test_no_two_text_boxes_overlap_and_none_leaves_the_sheet_or_meets_a_line(hand, planar):
    """In every SVG (the hand's sheets, the planar parts' annotated ones): each font size at
    least 8 user units, the texts' boxes inside the viewBox, apart, and crossed by no path."""
    for name, svg in _svgs(hand, planar).items():
        root = ET.fromstring(svg)
        _, _, width, height = (float(v) for v in root.get("viewBox").split())
        texts = _texts(root)
        if not texts:
            continue
        # fonts of many user units: librsvg lays text out at the user unit's size
        sizes = [float(t.get("font-size")) for t in root.iter(f"{NS}text")]
        assert min(sizes) >= 8, name
        boxes = np.array([b for _, _, b in texts])
        assert np.all(boxes[:, :2] >= 0) and np.all(boxes[:, 2] <= width), name
        assert np.all(boxes[:, 3] <= height), name
        apart = (
            (boxes[:, None, 2] <= boxes[None, :, 0])
            | (boxes[:, None, 0] >= boxes[None, :, 2])
            | (boxes[:, None, 3] <= boxes[None, :, 1])
            | (boxes[:, None, 1] >= boxes[None, :, 3])
        )
        np.fill_diagonal(apart, True)
        assert apart.all(), (name, [texts[i][1] for i in np.argwhere(~apart)[0]])
        segments = np.concatenate(_segments(root))
        for _, text, box in texts:
            assert not _crosses(segments, box), (name, text)


def _render(svg: str, dpi: float) -> np.ndarray:
    png = resvg_py.svg_to_bytes(
        svg_string=svg,
        background="#ffffff",
        dpi=dpi,
        skip_system_fonts=True,
        font_files=[str(FONT)],
    )
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(bytes(png))).convert("L"), dtype=float)


@pytest.mark.slow
def test_every_text_renders_inside_its_box(hand, planar):
    """resvg renders each text with ink inside its box and none outside the boxes (so not
    garbled, not clipped), and nothing else inside a text's box (no line across it)."""
    for name, svg in _svgs(hand, planar).items():
        root = ET.fromstring(svg)
        texts = _texts(root)
        _, _, width, height = (float(v) for v in root.get("viewBox").split())
        if not texts:
            assert (_render(svg, 96) < 128).any(), name  # drawn at all
            continue
        # the smallest font 16 px high (a user unit is 0.1 mm)
        small = min(b[3] - b[1] for _, _, b in texts) / (ASCENT + DESCENT)
        dpi = 16 / (small / 254)
        full = _render(svg, dpi)
        for node in list(root.iter()):
            for child in list(node):
                if child.tag in (f"{NS}path", f"{NS}circle"):
                    node.remove(child)
        only = _render(ET.tostring(root, encoding="unicode"), dpi)
        px = full.shape[1] / width
        assert full.shape == only.shape and abs(full.shape[0] / height - px) < 1e-2 * px
        ink = only < 160
        covered = np.zeros_like(ink)
        for _, text, box in texts:
            i0, j0 = int(np.floor(box[1] * px)) - 1, int(np.floor(box[0] * px)) - 1
            i1, j1 = int(np.ceil(box[3] * px)) + 1, int(np.ceil(box[2] * px)) + 1
            covered[max(i0, 0) : i1, max(j0, 0) : j1] = True
            inner = ink[i0 + 2 : i1 - 2, j0 + 2 : j1 - 2]
            cols = np.flatnonzero(inner.any(axis=0))
            assert cols.size, (name, text)  # present
            # DejaVu Sans fills 0.48-0.55 of the estimate's 0.65 em a character
            assert cols[-1] - cols[0] >= 0.5 * (box[2] - box[0]) * px, (name, text)
            inside = (slice(i0 + 2, i1 - 2), slice(j0 + 2, j1 - 2))
            assert np.abs(full[inside] - only[inside]).max() <= 24, (name, text)
        assert not (ink & ~covered).any(), name  # no ink outside the boxes


def _dxfs(hand, planar):
    out = {f"{u}-mlab-hand-drawing": f["mlab-hand-drawing.dxf"] for u, f in hand[1].items()}
    out.update({f"{u}-{k}": v for (u, k), v in planar.items() if k.endswith(".dxf")})
    return {k: ezdxf.read(io.StringIO(v.decode())) for k, v in out.items()}


@pytest.mark.slow
def test_every_dxf_passes_the_auditor_and_its_extents_hold_every_entity(hand, planar):
    docs = _dxfs(hand, planar)
    assert any("assembly" in k for k in docs) and any("drawing" in k for k in docs)
    for name, doc in docs.items():
        auditor = doc.audit()
        assert not auditor.has_errors and not auditor.has_fixes, (name, auditor.errors)
        lo, hi = np.array(doc.header["$EXTMIN"])[:2], np.array(doc.header["$EXTMAX"])[:2]
        assert np.all(hi > lo) and np.all(np.abs(lo) < 1e6), name  # set, not the 1e20 default
        size = float(np.max(hi - lo))
        for e in doc.modelspace():
            box = bbox.extents([e])
            assert np.all(np.array(box.extmin)[:2] >= lo - 1e-9 * size), (name, e.dxftype())
            assert np.all(np.array(box.extmax)[:2] <= hi + 1e-9 * size), (name, e.dxftype())
        whole = bbox.extents(doc.modelspace())
        assert np.allclose(np.array(whole.extmin)[:2], lo) and np.allclose(
            np.array(whole.extmax)[:2], hi
        )


def _near(points: np.ndarray, polylines) -> np.ndarray:
    """Each point's distance to the nearest of the polylines' segments."""
    segs = np.concatenate([np.stack([p[:-1], p[1:]], axis=1) for p in polylines])
    a, d = segs[:, 0], segs[:, 1] - segs[:, 0]
    t = np.clip(np.einsum("kmi,mi->km", points[:, None] - a, d) / np.einsum("mi,mi->m", d, d), 0, 1)
    return np.linalg.norm(points[:, None] - (a + t[..., None] * d), axis=-1).min(axis=1)


def _polylines(msp, layer):
    out = []
    for e in msp.query(f'LWPOLYLINE[layer=="{layer}"]'):
        pts = np.array([p[:2] for p in e.get_points()])
        out.append(np.vstack([pts, pts[:1]]) if e.closed else pts)
    return out


def _mark(msp, layer) -> np.ndarray:
    lines = msp.query(f'LINE[layer=="{layer}"]')
    assert len(lines) == 2
    mids = [0.5 * (np.array(e.dxf.start) + np.array(e.dxf.end))[:2] for e in lines]
    assert np.allclose(mids[0], mids[1])
    return mids[0]


@pytest.mark.slow
@pytest.mark.parametrize("units", ["in", "mm"])
def test_the_dxf_drawing_dimensions_measure_the_finger(hand, units):
    import trimesh

    design, files = hand
    s = 25.4 if units == "mm" else 1.0
    doc = ezdxf.read(io.StringIO(files[units]["mlab-hand-drawing.dxf"].decode()))
    msp = doc.modelspace()
    finger = trimesh.load(io.BytesIO(files[units]["mlab-hand.stl"]), file_type="stl")
    surface = HeightSurface.from_dict(design["surface"])
    front, normals = surface.grid(*tol.FINGER_MESH_GRID)
    part = design["hand"]["part"]
    tip = back_offsets(surface, front, float(part["thickness"]))[front.shape[0] // 2, -1] * s
    joint = np.asarray(design["mechanism"]["point"]) * s
    joint_at, origin_at = _mark(msp, "JOINT"), _mark(msp, "DATUM")
    side, palm = _polylines(msp, "SIDE"), _polylines(msp, "PALM_VIEW")
    size = finger.extents.max()
    found = {}
    for dim in msp.query("DIMENSION"):
        # linear dimensions along their angle (ezdxf writes an aligned one as a linear one
        # along its points)
        assert dim.dxf.layer == "DIMENSIONS" and dim.dimtype == 0
        p = np.array([dim.dxf.defpoint2, dim.dxf.defpoint3])[:, :2]
        value = dim.get_measurement()
        (mtext,) = doc.blocks[dim.dxf.geometry].query("MTEXT")
        decimals = 2 if units == "mm" else 3
        assert float(mtext.plain_text()) == pytest.approx(value, abs=0.6 * 10.0**-decimals)
        angle = dim.dxf.get("angle", 0.0)
        kind = {0.0: "horizontal", 90.0: "vertical"}.get(angle, "aligned")
        on_palm = _near(p, palm).max() < 1e-6 * size
        found.setdefault((kind, on_palm), []).append((value, p, angle))
    # length and width on the palm view, from its outline
    ((length, _, _),) = found[("vertical", True)]
    assert length == pytest.approx(finger.extents[2], rel=1e-6)
    ((width, _, _),) = found[("horizontal", True)]
    assert width == pytest.approx(finger.extents[1], rel=1e-6)
    # the thickness at the tip, between the side view's front and back, along them
    ((thickness, pt, angle),) = found[("aligned", False)]
    assert thickness == pytest.approx(tip, rel=1e-6) and thickness <= float(part["thickness"]) * s
    assert _near(pt, side).max() < 1e-5 * size
    d = pt[1] - pt[0]
    assert np.degrees(np.arctan2(d[1], d[0])) == pytest.approx(angle, abs=1e-9)
    # the joint from the origin of W: its x and its z, between the two marks
    for kind, k in (("horizontal", 0), ("vertical", 2)):
        ((value, p, _),) = found[(kind, False)]
        assert value == pytest.approx(abs(joint[k]), rel=1e-9)
        assert np.allclose(sorted(p.tolist()), sorted([joint_at.tolist(), origin_at.tolist()]))
    assert sum(len(v) for v in found.values()) == 5


@pytest.mark.slow
@pytest.mark.parametrize("units", ["in", "mm"])
def test_the_dxf_drawing_carries_the_svg_content(hand, units):
    """Every SVG text (titles, grasp names, section letters, the joint's, notes, dimension
    values) is in the DXF at the same place; the notes 1.5 x their height apart; the joint
    mark and the cut lines drawn."""
    _, files = hand
    root = ET.fromstring(files[units]["mlab-hand-drawing.svg"])
    u = 254.0 if units == "in" else 10.0
    height = float(root.get("viewBox").split()[3]) / u
    svg = [
        (t.text, float(t.get("x")) / u, height - float(t.get("y")) / u)
        for t in root.iter(f"{NS}text")
        if not (t.get("id") or "").startswith("dim-")
    ]
    doc = ezdxf.read(io.StringIO(files[units]["mlab-hand-drawing.dxf"].decode()))
    msp = doc.modelspace()
    dxf = []
    for e in msp.query("TEXT"):
        at = e.dxf.insert if e.dxf.get("halign", 0) == 0 else e.dxf.align_point
        dxf.append((e.dxf.text, at[0], at[1]))
    assert sorted(t[0] for t in svg) == sorted(t[0] for t in dxf)
    for text, x, y in svg:  # the same place (the SVG keeps 7 decimals of user units)
        assert any(t == text and abs(x - a) + abs(y - b) < 1e-6 for t, a, b in dxf), text
    dims = sorted(
        doc.blocks[d.dxf.geometry].query("MTEXT")[0].plain_text() for d in msp.query("DIMENSION")
    )
    assert dims == sorted(
        t.text for t in root.iter(f"{NS}text") if (t.get("id") or "").startswith("dim-")
    )
    labels = {e.dxf.text for e in msp.query('TEXT[layer=="LABELS"]')}
    assert {"A-A", "B-B", "C-C", "D-D", "joint", "pinch (finger1, finger2)", "enveloping"} <= labels
    assert len(_polylines(msp, "CUT_LINES")) == 4 and len(_polylines(msp, "GRASPS")) >= 4
    _mark(msp, "JOINT")
    notes = sorted(msp.query('TEXT[layer=="NOTES"]'), key=lambda e: -e.dxf.insert[1])
    assert len(notes) == 4 and notes[0].dxf.text.startswith("overall length")
    (h,) = {e.dxf.height for e in notes}
    pitch = -np.diff([e.dxf.insert[1] for e in notes])
    assert pitch == pytest.approx(np.full(3, 1.5 * h), rel=1e-9)
    # each text's own extents (ezdxf's font measure) inside the SVG's estimated box
    for e in msp.query("TEXT"):
        size = e.dxf.height / DXF_TEXT
        assert bbox.extents([e]).size.x <= len(e.dxf.text) * CHAR_WIDTH * size, e.dxf.text


@pytest.mark.parametrize("name", [*GOLDEN_TASKS, "scale_invariant_gripper"])
def test_the_planar_dxf_cuts_the_outer_contour_once(name, shipped):
    """WORKING_EDGE and OUTLINE's open polyline meet end to end at the same vertices and
    together are the outer contour: every vertex of either on the other, the same length
    and area (a stretch on both layers would add to the length); holes closed on OUTLINE."""
    task, design = shipped.task(name), shipped.outcome(name).design_dict
    part, units = part_for_design(design, task.export.part)
    doc = ezdxf.read(io.StringIO(export_bytes(part, "dxf", name, units).decode()))
    msp = doc.modelspace()
    (edge,) = msp.query('LWPOLYLINE[layer=="WORKING_EDGE"]')
    outline = msp.query('LWPOLYLINE[layer=="OUTLINE"]')
    (rest,) = [e for e in outline if not e.closed]
    assert sum(e.closed for e in outline) == len(part.polygons) - 1
    we = np.array([p[:2] for p in edge.get_points()])
    other = np.array([p[:2] for p in rest.get_points()])
    assert np.array_equal(we[-1], other[0]) and np.array_equal(other[-1], we[0])
    loop = np.vstack([we, other[1:]])
    outer = max(part.polygons, key=lambda p: abs(_area(p)))
    ring = np.vstack([outer, outer[:1]])
    size = float(np.ptp(outer, axis=0).max())
    assert _near(loop, [ring]).max() < 1e-9 * size and _near(outer, [loop]).max() < 1e-9 * size
    assert _length(loop) == pytest.approx(_length(ring), rel=1e-9)
    assert abs(_area(loop)) == pytest.approx(abs(_area(outer)), rel=1e-9)


def _length(p):
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


def _area(p):
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
