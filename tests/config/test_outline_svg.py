"""SVG outlines read to their true size: every shape (rect with rounded corners, circle,
ellipse, polygon, paths with arcs, Béziers and relative commands), transforms and the
viewBox fitted into width and height in each unit, against facts the reader does not
compute -- closed-form areas, the curve densely sampled, and resvg's rendering of the same
file (area, centroid and second moments of its pixels) -- and flattened within the stated
tolerance; degenerate shapes refused with the file, the element and the reason."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest
import resvg_py
import shapely
from PIL import Image

from shapecli import tolerances as tol
from shapecli.config.outline_files import OutlineFileError
from shapecli.config.outline_svg import read_svg
from shapecli.geometry.polygon import signed_area
from tests.helpers import synth_outline_task

SIZE = 'width="40mm" height="40mm" viewBox="0 0 40 40"'


def svg_text(body: str, size: str = SIZE) -> str:
    return f'<svg xmlns="http://www.w3.org/2000/svg" {size}>{body}</svg>'


def read(tmp_path, body: str, size: str = SIZE, ident: str = "a", units: str = "mm"):
    path = tmp_path / "s.svg"
    path.write_text(svg_text(body, size))
    return read_svg(path, path.name, ident, units)


def moments(v: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """A polygon's area, centroid and second central moments (per unit area)."""
    poly = shapely.Polygon(v)
    c = np.array(poly.centroid.coords[0])
    tri = shapely.constrained_delaunay_triangles(poly)  # exact: sum over triangles
    m = np.zeros((2, 2))
    for t in shapely.get_parts(tri):
        p = np.array(t.exterior.coords[:3]) - c
        a = abs(float(signed_area(p)))
        m += a / 12 * (p.T @ p + np.outer(p.sum(0), p.sum(0)))
    return poly.area, c, m / poly.area


def rendered(text: str, px_per_mm: float = 20.0) -> tuple[float, np.ndarray, np.ndarray]:
    """resvg's rendering: the covered area (mm^2), its centroid and second central moments,
    in millimetres from the viewport's top left, y up."""
    png = resvg_py.svg_to_bytes(svg_string=text, dpi=25.4 * px_per_mm)
    alpha = np.asarray(Image.open(io.BytesIO(bytes(png))).convert("RGBA"), dtype=float)[..., 3]
    w = alpha / 255.0
    rows, cols = np.indices(w.shape)
    x, y = (cols + 0.5) / px_per_mm, -(rows + 0.5) / px_per_mm
    area = w.sum()
    c = np.array([(w * x).sum(), (w * y).sum()]) / area
    dx, dy = x - c[0], y - c[1]
    m = np.array([[(w * dx * dx).sum(), (w * dx * dy).sum()], [0, (w * dy * dy).sum()]]) / area
    m[1, 0] = m[0, 1]
    return area / px_per_mm**2, c, m


def assert_like_resvg(v: np.ndarray, text: str):
    """The outline covers what resvg draws: area within 0.3 %, centroid and the square
    root of the second moments within 0.2 % of the size (resvg's anti-aliasing and its own
    curve flattening are good to ~2e-4)."""
    area, c, m = moments(v)
    r_area, r_c, r_m = rendered(text)
    size = float(np.max(np.ptp(v, axis=0)))
    assert abs(area - r_area) <= 3e-3 * r_area, (area, r_area)
    assert np.linalg.norm(c - r_c) <= 2e-3 * size, (c, r_c)
    assert np.max(np.abs(m - r_m)) <= 4e-3 * size**2 / 12, (m, r_m)


def gap_to(v: np.ndarray, curve: np.ndarray) -> float:
    return float(np.max(shapely.distance(shapely.points(curve), shapely.LinearRing(v))))


def bound(v: np.ndarray) -> float:
    return tol.OUTLINE_FLATTEN_REL * float(np.max(np.ptp(v, axis=0))) * (1 + 1e-9)


def ellipse_points(c, rx, ry, n=20000):
    """An axis-aligned ellipse, densely."""
    a = np.linspace(0, 2 * np.pi, n)
    return c + np.stack([rx * np.cos(a), ry * np.sin(a)], 1)


SHAPES = {
    # body, closed-form area in mm^2 (40 mm on 40 units: 1 mm a unit)
    "rect": ('<rect id="a" x="2" y="3" width="20" height="10"/>', 200.0),
    "rounded rect": (
        '<rect id="a" x="2" y="3" width="20" height="10" rx="3"/>',
        200 - (4 - math.pi) * 9,
    ),
    "rounded rect rx ry": (
        '<rect id="a" x="2" y="3" width="20" height="10" rx="4" ry="2"/>',
        200 - (4 - math.pi) * 8,
    ),
    "rect ry over half": (  # rx = ry = 30, clamped to 10 and 5: a stadium
        '<rect id="a" x="2" y="3" width="20" height="10" ry="30"/>',
        200 - (4 - math.pi) * 50,
    ),
    "circle": ('<circle id="a" cx="20" cy="18" r="9"/>', math.pi * 81),
    "ellipse": ('<ellipse id="a" cx="20" cy="18" rx="12" ry="5"/>', math.pi * 60),
    "ellipse ry only": ('<ellipse id="a" cx="20" cy="18" ry="5"/>', math.pi * 25),
    "polygon": ('<polygon id="a" points="2,2 30,2 30 2.5e1 6,20"/>', 528.0),
    "polygon signs as separators": (
        '<polygon id="a" points="10,-5 30-5 20,10" transform="translate(0 10)"/>',
        150.0,
    ),
    "path arcs": (
        '<path id="a" d="M 5 20 A 10 10 0 0 1 25 20 a 10 10 0 0 1 -20 0 z"/>',
        100 * math.pi,
    ),
    # a hump up (2/3 x 20 x 9) on a 34 x 15 box, a smooth (t) dip into it (2/3 x 14 x 9)
    "path quadratic": ('<path id="a" d="M 2 20 Q 12 2 22 20 t 14 0 v 15 H 2 Z"/>', 546.0),
    "path cubic": (
        '<path id="a" d="m 2 20 c 0 -15 20 -15 20 0 s 10 -10 10 0 v 15 h -30 z"/>',
        None,
    ),
    "path relative lines": ('<path id="a" d="m 5 5 h 20 v 10 h -20 z"/>', 200.0),
    "path hole": (
        '<path id="a" d="M 2 2 H 38 V 38 H 2 Z M 10 10 v 5 h 5 z" fill-rule="evenodd"/>',
        None,
    ),
}


@pytest.mark.parametrize("case", SHAPES, ids=list(SHAPES))
def test_each_shape_is_what_resvg_draws_at_its_closed_form_area(tmp_path, case):
    body, area = SHAPES[case]
    v = read(tmp_path, body)
    if area is not None:  # inscribed: under the true area by at most perimeter x sagitta
        perimeter = float(shapely.LinearRing(v).length)
        assert -1e-9 <= area - abs(signed_area(v)) <= perimeter * bound(v), case
    if case == "path hole":  # the outer outline is the object (its hole drawn by resvg)
        assert np.isclose(abs(signed_area(v)), 36**2)
        return
    assert_like_resvg(v, svg_text(body))


def test_curves_lie_on_the_curve_and_within_the_tolerance(tmp_path):
    # a circle, a rounded rect's corners and an ellipse: every vertex on the curve, the
    # curve within the stated sagitta of the chords
    v = read(tmp_path, '<circle id="a" cx="20" cy="18" r="9"/>')
    centre = np.array([20.0, -18.0])  # y turned up
    assert np.allclose(np.linalg.norm(v - centre, axis=1), 9, rtol=1e-13)
    assert gap_to(v, ellipse_points(centre, 9, 9)) <= bound(v)
    assert len(v) == 456  # four quarters of 114 chords (454 for one piece)
    v = read(tmp_path, '<ellipse id="a" cx="20" cy="18" rx="12" ry="5"/>')
    u = v - centre
    assert np.allclose((u[:, 0] / 12) ** 2 + (u[:, 1] / 5) ** 2, 1, atol=1e-13)
    assert gap_to(v, ellipse_points(centre, 12, 5)) <= bound(v)
    v = read(tmp_path, '<rect id="a" x="2" y="3" width="20" height="10" rx="4" ry="2"/>')
    corner = np.array([22 - 4, -(3 + 2)])  # the top right corner's centre
    q = v[(v[:, 0] > corner[0]) & (v[:, 1] > corner[1])]
    assert len(q) > 10
    assert np.allclose(((q - corner) / [4, 2]) ** 2 @ [1, 1], 1, atol=1e-13)


def _bezier(controls, n=20001):
    t = np.linspace(0, 1, n)[:, None]
    d = len(controls) - 1
    return sum(
        math.comb(d, k) * t**k * (1 - t) ** (d - k) * np.array(p) for k, p in enumerate(controls)
    )


def test_beziers_within_the_tolerance_of_the_curve(tmp_path):
    v = read(tmp_path, '<path id="a" d="M 2 30 C 2 10 22 10 22 30 Q 12 40 2 30 z"/>')
    flip = np.array([1.0, -1.0])
    cubic = _bezier([(2, 30), (2, 10), (22, 10), (22, 30)]) * flip
    quad = _bezier([(22, 30), (12, 40), (2, 30)]) * flip
    assert gap_to(v, np.concatenate([cubic, quad])) <= bound(v)
    # every vertex is on the curve (the chords' ends are curve points)
    dense = shapely.MultiLineString([cubic, quad])
    assert float(np.max(shapely.distance(shapely.points(v), dense))) < 1e-6


TRANSFORMED = {
    "group translate rotate": (
        '<g transform="translate(20 20) rotate(30)"><rect id="a" x="-8" y="-3" width="16" '
        'height="6" rx="2"/></g>'
    ),
    "nested groups and scale": (
        '<g transform="translate(4,4)"><g transform="scale(1.5 0.75)">'
        '<ellipse id="a" cx="10" cy="20" rx="8" ry="6" transform="rotate(20 10 20)"/></g></g>'
    ),
    "skew and matrix": (
        '<g transform="matrix(0.9 0.2 -0.1 1.1 3 2)"><path id="a" transform="skewX(15)" '
        'd="M 5 5 h 20 q 5 10 0 20 h -20 z"/></g>'
    ),
}


@pytest.mark.parametrize("case", TRANSFORMED, ids=list(TRANSFORMED))
def test_transforms_place_the_outline_where_resvg_draws_it(tmp_path, case):
    v = read(tmp_path, TRANSFORMED[case])
    assert_like_resvg(v, svg_text(TRANSFORMED[case]))


def test_a_transformed_circle_is_the_ellipse_its_transform_makes(tmp_path):
    # scale(2, 0.5) then the circle: an ellipse 2r x r/2, its chords still within the
    # tolerance of the final outline (the transform's stretch counted)
    v = read(tmp_path, '<g transform="scale(2 0.5)"><circle id="a" cx="10" cy="40" r="8"/></g>')
    exact = ellipse_points(np.array([20.0, -20.0]), 16, 4)
    assert gap_to(v, exact) <= bound(v)
    assert np.allclose(((v - [20, -20]) / [16, 4]) ** 2 @ [1, 1], 1, atol=1e-12)


UNITS = {
    "mm": ('width="40mm" height="20mm" viewBox="0 0 80 40"', 0.5),
    "cm": ('width="4cm" height="2cm" viewBox="0 0 80 40"', 0.5),
    "in": ('width="2in" height="1in" viewBox="0 0 80 40"', 25.4 / 40),
    "px": ('width="160px" height="80px" viewBox="0 0 80 40"', 2 * 25.4 / 96),
    "pt": ('width="120pt" height="60pt" viewBox="0 0 80 40"', 1.5 * 25.4 / 72),
    "no viewBox": ('width="80px" height="40px"', 25.4 / 96),
    "meet": ('width="40mm" height="40mm" viewBox="0 0 80 40"', 0.5),  # centred: y + 10 mm
    "slice": (
        'width="40mm" height="40mm" viewBox="0 0 80 40" preserveAspectRatio="xMinYMax slice"',
        1.0,
    ),
    "none": ('width="40mm" height="40mm" viewBox="0 0 80 40" preserveAspectRatio="none"', None),
}


@pytest.mark.parametrize("case", UNITS, ids=list(UNITS))
def test_the_viewbox_and_units_give_the_true_size(tmp_path, case):
    size, mm_per_unit = UNITS[case]
    body = '<rect id="a" x="10" y="6" width="20" height="10"/>'
    v = read(tmp_path, body, size)
    if mm_per_unit is None:  # stretched: 0.5 mm a unit across, 1 mm down
        assert np.allclose(np.ptp(v, axis=0), [10, 10])
    else:
        assert np.allclose(np.ptp(v, axis=0), [20 * mm_per_unit, 10 * mm_per_unit], rtol=1e-12)
    if case in ("meet", "slice", "none"):
        assert_like_resvg(v, svg_text(body, size))
    in_inches = read(tmp_path, body, size, units="in")
    assert np.allclose(in_inches * 25.4, v, rtol=1e-12)


def test_units_inside_the_drawing_are_user_units(tmp_path):
    # 1 mm in an attribute is 96 / 25.4 user units (CSS px), as a renderer reads it
    body = '<circle id="a" cx="5mm" cy="0.5in" r="2mm"/>'
    v = read(tmp_path, body, 'width="100px" height="100px" viewBox="0 0 100 100"')
    assert np.allclose(np.ptp(v, axis=0), 4.0, rtol=1e-4)
    assert np.allclose(v.mean(axis=0), [5.0, -12.7], atol=1e-3)


BAD = {
    "zero-radius circle": (
        '<circle id="a" cx="5" cy="5" r="0"/>',
        "<circle id='a'>",
        "zero-radius circle",
    ),
    "circle without r": ('<circle id="a" cx="5" cy="5"/>', "<circle id='a'>", "r 0"),
    "zero-radius ellipse": (
        '<ellipse id="a" cx="5" cy="5" rx="0" ry="4"/>',
        "<ellipse id='a'>",
        "zero-radius ellipse",
    ),
    "degenerate rect": ('<rect id="a" width="10" height="0"/>', "<rect id='a'>", "degenerate rect"),
    "negative corner": (
        '<rect id="a" width="10" height="5" rx="-1"/>',
        "<rect id='a'>",
        "negative corner",
    ),
    "percent width": (
        '<rect id="a" width="50%" height="5"/>',
        "<rect id='a'>",
        "share of the viewport",
    ),
    "odd points": ('<polygon id="a" points="0,0 10,0 10"/>', "<polygon id='a'>", "x, y pairs"),
    "bad points": (
        '<polygon id="a" points="0,0 10,0 x 5"/>',
        "<polygon id='a'>",
        "expected numbers",
    ),
    "open polyline": (
        '<polyline id="a" points="0,0 10,0 10,10"/>',
        "<polyline id='a'>",
        "open path",
    ),
    "bad transform": (
        '<g id="g" transform="spin(30)"><rect id="a" width="5" height="5"/></g>',
        "<g id='g'>",
        "expected matrix, translate",
    ),
    "transform arguments": (
        '<rect id="a" width="5" height="5" transform="rotate(1 2)"/>',
        "<rect id='a'>",
        "2 numbers; expected 1 or 3",
    ),
    "negative arc radius": (
        '<path id="a" d="M 5 20 A -10 10 0 0 1 25 20 z"/>',
        "<path id='a'>",
        "cannot be read as path data",
    ),
    "only moves": ('<path id="a" d="M 0 0 M 5 5"/>', "<path id='a'>", "an empty path"),
    "bad path data": ('<path id="a" d="M 0 0 L 5 x Z"/>', "<path id='a'>", "path data"),
    "a line": ('<line id="a" x1="0" y1="0" x2="5" y2="5"/>', "<line id='a'>", "a <line>; expected"),
    "nested svg": (
        '<svg id="inner" viewBox="0 0 10 10"><rect id="a" width="5" height="5"/></svg>',
        "<svg id='inner'>",
        "nested <svg>",
    ),
    "collapsing transform": (
        '<rect id="a" width="5" height="5" transform="scale(0)"/>',
        "<rect id='a'>",
        "no extent",
    ),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_degenerate_shapes_name_the_file_the_element_and_the_reason(tmp_path, case):
    body, element, reason = BAD[case]
    with pytest.raises(OutlineFileError) as e:
        read(tmp_path, body)
    assert e.value.file == "s.svg" and e.value.element == element, str(e.value)
    assert reason in e.value.reason, str(e.value)


@pytest.mark.parametrize(
    ("size", "element", "reason"),
    [
        ('width="40mm" height="40mm" viewBox="0 0 40"', "<svg> viewBox", "min-x min-y width"),
        ('width="40mm" height="40mm" viewBox="0 0 -4 4"', "<svg> viewBox", "width and height > 0"),
        (
            'width="40mm" height="40mm" viewBox="0 0 4 4" preserveAspectRatio="xMidYMid fit"',
            "<svg> preserveAspectRatio",
            "meet or slice",
        ),
    ],
)
def test_a_bad_viewbox_is_refused(tmp_path, size, element, reason):
    with pytest.raises(OutlineFileError) as e:
        read(tmp_path, '<rect id="a" width="5" height="5"/>', size)
    assert e.value.element == element and reason in e.value.reason, str(e.value)


def test_the_cli_refuses_a_zero_radius_ellipse_with_exit_2(runner, tmp_path):
    (tmp_path / "e.svg").write_text(svg_text('<ellipse id="egg" cx="5" cy="5" rx="4" ry="0"/>'))
    result = synth_outline_task(runner, tmp_path, {"svg": "e.svg", "id": "egg"})
    assert result.exit_code == 2, result.output
    assert "e.svg: <ellipse id='egg'>: rx 4, ry 0: a zero-radius ellipse" in result.output
    assert not (tmp_path / "out").exists()
