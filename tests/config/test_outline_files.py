"""DXF outlines read to their true size: ellipses (whole, and as arcs in a chain), bulged
polylines, circles and arcs, each against facts the reader does not compute -- closed-form
areas, ezdxf's own geometry of the entity (its construction ellipse, a polyline's arcs as
ezdxf explodes them), the curve densely sampled -- and flattened within the stated
tolerance; degenerate entities refused with the file, the entity and the reason."""

from __future__ import annotations

import math
import re

import ezdxf
import numpy as np
import pytest
import shapely
from ezdxf.math import ConstructionEllipse

from shapecli import tolerances as tol
from shapecli.config.outline_files import OutlineFileError, read_dxf
from shapecli.geometry.polygon import signed_area
from tests.helpers import synth_outline_task


def drawing(path, add, insunits: int = 4):
    """A DXF file with the entities ``add(msp, attribs)`` puts on layer OUTLINE."""
    doc = ezdxf.new("R2010", setup=False)
    doc.header["$INSUNITS"] = insunits
    doc.layers.add("OUTLINE")
    add(doc.modelspace(), {"layer": "OUTLINE"})
    doc.saveas(path)
    return path


def read(path, units: str = "mm"):
    return read_dxf(path, path.name, "OUTLINE", None, units)


def gap_to(outline: np.ndarray, curve: np.ndarray) -> float:
    """The largest distance from the curve's points to the outline's boundary."""
    ring = shapely.LinearRing(outline)
    return float(np.max(shapely.distance(shapely.points(curve), ring)))


def bound(extent: float) -> float:
    """The stated flattening tolerance on a layer of this extent (plus rounding)."""
    return tol.OUTLINE_FLATTEN_REL * extent * (1 + 1e-9)


ELLIPSE = {"center": (3.0, -2.0), "major_axis": (8 * math.cos(0.4), 8 * math.sin(0.4))}


def test_a_whole_ellipse_is_its_curve_flattened_within_the_tolerance(tmp_path):
    path = drawing(
        tmp_path / "e.dxf", lambda m, a: m.add_ellipse(**ELLIPSE, ratio=0.45, dxfattribs=a)
    )
    v = read(path)
    exact = ConstructionEllipse(ELLIPSE["center"], ELLIPSE["major_axis"], ratio=0.45)
    # every vertex on the ellipse: (u/a)^2 + (w/b)^2 = 1 in its axes
    axis = np.asarray(exact.major_axis)[:2] / 8
    d = v - np.asarray(ELLIPSE["center"])
    u, w = d @ axis, d @ np.array([-axis[1], axis[0]])
    assert np.allclose((u / 8) ** 2 + (w / 3.6) ** 2, 1, atol=1e-12)
    # the curve (ezdxf's, densely) within the tolerance of the chords; inscribed area
    dense = np.array([(p.x, p.y) for p in exact.vertices(np.linspace(0, 2 * np.pi, 20001))])
    extent = float(np.max(np.ptp(dense, axis=0)))
    assert gap_to(v, dense) <= bound(extent)
    area, perimeter = math.pi * 8 * 3.6, float(shapely.LinearRing(dense).length)
    assert 0 < area - abs(signed_area(v)) <= perimeter * bound(extent)
    assert len(v) < 600  # few enough edges for the first-contact check


def test_elliptical_arcs_and_a_line_chain_into_one_outline(tmp_path):
    # the upper half of an ellipse (ezdxf's parameters 0 .. pi), a lower quarter, and the
    # other lower quarter mirrored (extrusion -z: its minor axis points down, so its
    # parameters 0 .. pi/2 run clockwise in the world); then a D: half an ellipse closed by
    # its major axis
    def add(m, a):
        m.add_ellipse((0, 0), (10, 0), ratio=0.4, start_param=0, end_param=math.pi, dxfattribs=a)
        m.add_ellipse(
            (0, 0), (10, 0), 0.4, start_param=math.pi, end_param=1.5 * math.pi, dxfattribs=a
        )
        m.add_ellipse(
            (0, 0),
            (10, 0),
            0.4,
            start_param=0,
            end_param=0.5 * math.pi,
            dxfattribs={**a, "extrusion": (0, 0, -1)},
        )

    path = drawing(tmp_path / "whole.dxf", add)
    v = read(path)
    assert np.allclose((v[:, 0] / 10) ** 2 + (v[:, 1] / 4) ** 2, 1, atol=1e-12)
    assert np.isclose(v[:, 1].min(), -4) and np.isclose(v[:, 0].max(), 10)
    assert 0 < math.pi * 40 - abs(signed_area(v)) <= 2 * math.pi * 10 * bound(20)
    # the mirrored quarter is where ezdxf's own geometry says (x >= 0, y <= 0)
    doc = ezdxf.readfile(path)
    mirrored = [e for e in doc.modelspace() if e.dxf.extrusion.z < 0][0]
    ends = np.array([mirrored.start_point, mirrored.end_point])[:, :2]
    assert np.allclose(sorted(ends.tolist()), [[0, -4], [10, 0]], atol=1e-12)

    def d_shape(m, a):
        m.add_ellipse((0, 0), (10, 0), ratio=0.4, start_param=0, end_param=math.pi, dxfattribs=a)
        m.add_line((-10, 0), (10, 0), dxfattribs=a)

    v = read(drawing(tmp_path / "d.dxf", d_shape))
    assert 0 < math.pi * 20 - abs(signed_area(v)) <= math.pi * 10 * bound(20)
    assert np.isclose(v[:, 1].min(), 0, atol=1e-12) and 0 <= 4 - v[:, 1].max() <= bound(20)


@pytest.mark.parametrize("extrusion", [(0, 0, 1), (0, 0, -1)], ids=["up", "mirrored"])
def test_circles_and_arcs_lie_on_their_circles_at_the_drawings_scale(tmp_path, extrusion):
    # mirrored (extrusion -z), the arc's OCS x is the world's -x and its y the world's y:
    # 0 .. 180 deg is still the upper half, walked the other way
    def add(m, a):
        m.add_arc((0, 0), 5, 0, 180, dxfattribs={**a, "extrusion": extrusion})  # a D ...
        m.add_line((-5, 0), (5, 0), dxfattribs=a)
        m.add_circle((0, 2), 1, dxfattribs=a)  # ... with a bore (a hole: ignored)

    path = drawing(tmp_path / "d.dxf", add, insunits=1)  # inches
    v = read(path, units="mm")
    r = np.linalg.norm(v, axis=1)
    on_arc = v[:, 1] > 1e-9
    assert np.allclose(r[on_arc], 5 * 25.4, rtol=1e-13) and v[:, 1].min() > -1e-9
    true = math.pi * (5 * 25.4) ** 2 / 2
    assert 0 < true - abs(signed_area(v)) <= math.pi * 5 * 25.4 * bound(10 * 25.4)
    arc = next(e for e in ezdxf.readfile(path).modelspace() if e.dxftype() == "ARC")
    ends = 25.4 * np.array([arc.start_point, arc.end_point])[:, :2]  # ezdxf's, in the world
    assert np.allclose(sorted(ends.tolist()), [[-127, 0], [127, 0]], atol=1e-9)
    assert float(np.max(shapely.distance(shapely.points(ends), shapely.LinearRing(v)))) < 1e-9
    # a circle by itself: 454 chords (the tolerance's count)
    v = read(drawing(tmp_path / "c.dxf", lambda m, a: m.add_circle((3, 3), 7, dxfattribs=a)))
    assert len(v) == 454 and np.allclose(np.linalg.norm(v - 3, axis=1), 7, rtol=1e-14)


def _exploded(path) -> list:
    """ezdxf's own pieces of the file's polylines: LINEs and ARCs in the world."""
    doc = ezdxf.readfile(path)
    return [piece for e in doc.modelspace() for piece in e.virtual_entities()]


def _on_pieces(v: np.ndarray, pieces) -> np.ndarray:
    """Each vertex's distance to the nearest exploded piece (a line segment or an arc's
    circle where the arc is)."""
    best = np.full(len(v), np.inf)
    for p in pieces:
        if p.dxftype() == "LINE":
            a, b = np.array(p.dxf.start)[:2], np.array(p.dxf.end)[:2]
            u = np.clip(((v - a) @ (b - a)) / ((b - a) @ (b - a)), 0, 1)
            d = np.linalg.norm(v - (a + u[:, None] * (b - a)), axis=1)
        else:
            c = np.array(p.ocs().to_wcs(p.dxf.center))[:2]
            d = np.abs(np.linalg.norm(v - c, axis=1) - p.dxf.radius)
            dense = np.array([(q.x, q.y) for q in p.flattening(1e-4 * p.dxf.radius)])
            near = shapely.distance(shapely.points(v), shapely.LineString(dense))
            d = np.where(near < 1e-3 * p.dxf.radius, d, np.inf)
        best = np.minimum(best, d)
    return best


STADIUM = [(0, 0, 0), (20, 0, 1), (20, 10, 0), (0, 10, 1)]  # bulge 1: half circles
BITE = [(0, 0, 0), (20, 0, 0), (20, 10, 0), (14, 10, -1), (6, 10, 0), (0, 10, 0)]


@pytest.mark.parametrize(
    ("points", "area", "attribs"),
    [
        (STADIUM, 200 + 25 * math.pi, {}),
        (STADIUM, 200 + 25 * math.pi, {"extrusion": (0, 0, -1), "elevation": 2.0}),
        (BITE, 200 - 8 * math.pi, {}),  # a half disk of radius 4 bitten out of the top
    ],
    ids=["stadium", "mirrored stadium", "bite"],
)
def test_bulged_polylines_are_their_arcs(tmp_path, points, area, attribs):
    for kind in ("lwpolyline", "polyline2d"):

        def add(m, a, kind=kind):
            if kind == "lwpolyline":
                m.add_lwpolyline(points, format="xyb", close=True, dxfattribs={**a, **attribs})
            else:  # a POLYLINE's elevation is a point (0, 0, z)
                at = {**attribs, "elevation": (0, 0, attribs["elevation"])} if attribs else {}
                m.add_polyline2d(points, format="xyb", close=True, dxfattribs={**a, **at})

        path = drawing(tmp_path / f"{kind}.dxf", add)
        v = read(path)
        pieces = _exploded(path)
        assert np.max(_on_pieces(v, pieces)) < 1e-12 * 30, kind
        extent = 30 if points is STADIUM else 20
        perimeter = float(shapely.LinearRing(v).length)
        assert 0 <= abs(area - abs(signed_area(v))) <= perimeter * bound(extent), kind
        # concave arcs too: the chords' ends are on the arc, its middle within the bound
        arcs = [p for p in pieces if p.dxftype() == "ARC"]
        dense = np.concatenate([[(q.x, q.y) for q in p.flattening(1e-6)] for p in arcs])
        assert gap_to(v, dense) <= bound(extent), kind
        if attribs:  # mirrored: ezdxf puts it at x <= 0
            assert v[:, 0].max() <= 5 + 1e-9 and v[:, 0].min() < -20


def test_a_spline_within_the_tolerance(tmp_path):
    fit = [(0, 0), (10, -3), (20, 0), (20, 8), (10, 12), (0, 8)]

    def add(m, a):
        m.add_spline(fit + [fit[0]], dxfattribs=a).closed = False

    path = drawing(tmp_path / "s.dxf", add)
    v = read(path)
    spline = next(iter(ezdxf.readfile(path).modelspace()))
    curve = np.array(
        [(p.x, p.y) for p in spline.construction_tool().points(np.linspace(0, 1, 5001))]
    )
    # ezdxf's adaptive flattening measures the gap at each step's middle
    assert gap_to(v, curve) <= 2 * bound(float(np.max(np.ptp(curve, axis=0))))


BAD = {
    "zero-radius circle": (
        lambda m, a: m.add_circle((0, 0), 0, dxfattribs=a),
        ["CIRCLE #", "radius 0", "zero-radius circle"],
    ),
    "flat ellipse": (
        lambda m, a: m.add_ellipse((0, 0), (10, 0), ratio=1e-12, dxfattribs=a),
        ["ELLIPSE #", "minor axis", "degenerate ellipse"],
    ),
    "zero-span arc": (
        lambda m, a: m.add_arc((0, 0), 5, 30, 30, dxfattribs=a),
        ["ARC #", "zero-length arc"],
    ),
    "zero-length line": (
        lambda m, a: m.add_line((1, 1), (1, 1), dxfattribs=a),
        ["LINE #", "of zero size"],
    ),
    "polyface": (
        lambda m, a: m.add_polyface(dxfattribs=a).append_face([(0, 0), (1, 0), (1, 1)]),
        ["POLYLINE #", "polyface mesh"],
    ),
    "open bulge": (
        lambda m, a: m.add_lwpolyline([(0, 0, 0.5), (20, 0, 0)], format="xyb", dxfattribs=a),
        ["LWPOLYLINE #", "open path"],
    ),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_degenerate_entities_name_the_file_the_entity_and_the_reason(tmp_path, case):
    add, words = BAD[case]

    def both(m, a):  # beside a good square (the layer's extent)
        m.add_lwpolyline([(-20, -20), (20, -20), (20, 20), (-20, 20)], close=True, dxfattribs=a)
        add(m, a)

    path = drawing(tmp_path / "bad.dxf", both)
    with pytest.raises(OutlineFileError) as e:
        read(path)
    assert e.value.file == "bad.dxf" and e.value.element.startswith("layer 'OUTLINE'")
    text = str(e.value)
    for word in words:
        assert word in text, text


def test_the_cli_refuses_a_degenerate_entity_with_exit_2(runner, tmp_path):
    drawing(tmp_path / "flat.dxf", BAD["flat ellipse"][0])
    result = synth_outline_task(runner, tmp_path, {"dxf": "flat.dxf", "layer": "OUTLINE"})
    assert result.exit_code == 2, result.output
    assert "flat.dxf: layer 'OUTLINE', ELLIPSE #" in result.output
    assert "degenerate ellipse" in result.output and not (tmp_path / "out").exists()


def test_a_layer_left_out_of_the_layer_table_is_the_entities_own(tmp_path):
    """ezdxf (and other writers) may put entities on a layer the drawing's table does not
    list: the layer is found by its entities; one on no entity and not in the table is
    refused naming the layers there are."""
    doc = ezdxf.new("R2010", setup=False)
    doc.header["$INSUNITS"] = 4
    doc.modelspace().add_lwpolyline(
        [(0, 0), (10, 0), (10, 5), (0, 5)], close=True, dxfattribs={"layer": "PART"}
    )
    path = tmp_path / "untabled.dxf"
    doc.saveas(path)
    outline = read_dxf(path, path.name, "part", None, "mm")
    assert abs(signed_area(outline)) == pytest.approx(50.0)
    with pytest.raises(
        OutlineFileError, match="no such layer; the drawing's layers: 0, Defpoints, PART"
    ):
        read_dxf(path, path.name, "OUTLINE", None, "mm")


@pytest.mark.parametrize(
    "vertices, said",
    [
        ([[-5, 0], [5, 0], [-5, 8], [5, 8]], "self-intersection at (0, 4) mm"),  # no net area
        ([[0, 0], [1, 1], [2, 2], [3, 3]], "zero area: its vertices lie on one line"),
    ],
)
def test_a_crossing_outline_whose_lobes_cancel_is_not_called_flat(vertices, said):
    from shapecli.config.outline_files import clean_polygon

    with pytest.raises(OutlineFileError, match=re.escape(said)):
        clean_polygon(np.array(vertices, float), "task.yaml", "polygon", "mm")
