"""Finger drawings of a hand design, SVG and DXF in true units (issue "Parts a maker can
build"): one sheet with the views laid out side by side.

- **Side view** (the finger's centre plane, looking along the joint axis): the finger
  solid's section there, the working surface's centre line x = F(c, z) evaluated from the
  file's spline (``centre-line``), each grasp's stretch of it labelled, the joint marked.
- **View from the palm** (looking along x): the solid's silhouette, showing the outline's
  width and its taper, and the hub.
- **Cross-sections** at the heights where each grasp touches (the median height of its
  strip), each labelled with the grasp and its height.
- **Dimensions** a machinist needs: overall length (z), width (y), thickness, the joint's
  position and the bore.

Each view is a group whose transform places it on the sheet and flips y (SVG's y points
down), so its path coordinates are the finger's own (x, z), (y, z) or (x, y) at t = 0. The
DXF has one layer per view (``SIDE``, ``CENTRE_LINE``, ``PALM_VIEW``, ``SECTIONS``,
``DIMENSIONS``) with the same layout and ``$INSUNITS`` set.
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.export.dxf import INSUNITS
from shapecli.export.svg import _fmt
from shapecli.geometry.finger_solid import finger_solid
from shapecli.geometry.surface import HeightSurface

__all__ = ["FingerViews", "drawing_dxf", "drawing_svg", "finger_views", "scaled_views"]

# a view's title: its height (of the sheet's larger side), and one character's width in
# heights (for spacing the titles of narrow sections)
TITLE_REL = 0.02
TITLE_CHAR = 0.6
# samples of the centre line along z (its chords then deviate from the spline by < 1e-6 in
# on the shipped finger: h^2 kappa / 8 with h ~ 0.003 in, kappa < 1.5 /in)
CENTRE_LINE_SAMPLES = 801


@dataclass
class View:
    """One view: its polygons, polylines and marks in its own 2D coordinates."""

    name: str
    title: str
    polygons: list = field(default_factory=list)
    lines: list = field(default_factory=list)  # (id, label, (n, 2))
    marks: list = field(default_factory=list)  # (label, (2,))
    offset: NDArray = field(default_factory=lambda: np.zeros(2))
    height: float | None = None  # a section's z

    def bounds(self) -> tuple[NDArray, NDArray]:
        pts = np.concatenate([*self.polygons, *(p for _, _, p in self.lines)])
        return pts.min(axis=0), pts.max(axis=0)


@dataclass
class FingerViews:
    """The laid-out sheet: views with their offsets, and the dimension notes."""

    views: list
    notes: list
    size: tuple[float, float]
    text: float  # the titles' height


def _slice(solid, rows, height: float) -> list[NDArray]:
    """The solid's section by the plane w = height after the rotation ``rows`` (3 x 3)."""
    turned = solid.transform(np.hstack([np.asarray(rows, float), np.zeros((3, 1))]).tolist())
    return [np.asarray(p, dtype=float) for p in turned.slice(height).to_polygons()]


def finger_views(design: dict, solid=None) -> FingerViews:
    """The finger's drawing views from a hand design file (its spline, joint and part);
    ``solid``: finger 0's solid when already built from them."""
    surface = HeightSurface.from_dict(design["surface"])
    mech, part = design["mechanism"], design["hand"]["part"]
    if solid is None:
        solid = finger_solid(surface, mech, part, tol.FINGER_MESH_GRID)
    y0, y1, z0, z1 = surface.outline
    c = 0.5 * (y0 + y1)
    joint = np.asarray(mech["point"], dtype=float)
    # side view: (x, z); the rotation (x, y, z) -> (x, z, -y) keeps the solid's handedness
    side = View("side-view", "side view (centre plane)")
    side.polygons = _slice(solid, [[1, 0, 0], [0, 0, 1], [0, -1, 0]], -c)
    z = np.linspace(z0, z1, CENTRE_LINE_SAMPLES)
    x = surface.point(np.full_like(z, c), z)[:, 0]
    centre = np.stack([x, z], -1)
    side.lines.append(("centre-line", "working surface, centre line", centre))
    heights = {}
    for fam in design.get("families", []):
        zs = np.array([s["shape_point"][2] for s in fam["samples"]])
        keep = (z >= zs.min()) & (z <= zs.max())
        if keep.sum() >= 2:
            side.lines.append((f"grasp-{fam['name']}", fam["name"], centre[keep]))
        heights.setdefault(fam["name"].split(".")[0], float(np.median(zs)))
    side.marks.append(("joint", joint[[0, 2]]))
    # from the palm: (y, z) silhouette, looking along x
    palm = View("palm-view", "view from the palm")
    turned = solid.transform([[0, 1, 0, 0], [0, 0, 1, 0], [1, 0, 0, 0]])
    palm.polygons = [np.asarray(p, dtype=float) for p in turned.project().to_polygons()]
    # sections at the grasps' heights: (x, y)
    sections = []
    length = z1 - z0
    for name, h in sorted(heights.items(), key=lambda kv: kv[1]):
        if any(abs(h - v.height) < 0.02 * length for v in sections):
            continue
        polygons = [np.asarray(p, dtype=float) for p in solid.slice(h).to_polygons()]
        if not polygons:
            continue
        letter = chr(ord("A") + len(sections))
        view = View(f"section-{letter}", f"{letter}-{letter}: z {h:.4g}, {name}", polygons)
        view.height = h
        sections.append(view)
        # where the section is cut, on the side view: a line across it, lettered
        xs = np.concatenate(polygons)[:, 0]
        reach = 0.1 * (xs.max() - xs.min())
        cut = np.array([[xs.min() - reach, h], [xs.max() + reach, h]])
        side.lines.append((f"cut-{letter}", f"{letter}-{letter}", cut))
    (lo, hi) = solid.bounding_box()[:3], solid.bounding_box()[3:]
    units = design["units"]
    notes = [
        f"overall length {hi[2] - lo[2]:.4g} {units} (z {lo[2]:.4g} .. {hi[2]:.4g})",
        f"width {hi[1] - lo[1]:.4g} {units}, thickness {float(part['thickness']):.4g} {units}",
        f"joint at x {joint[0]:.4g}, z {joint[2]:.4g} {units}, axis along y; hub radius "
        f"{float(part['hub_radius']):.4g} {units}",
        "all views at t = 0 (the finger upright), in the hand's frame W",
    ]
    text = TITLE_REL * 1.3 * length
    views = _lay_out([side, palm, *sections], 0.15 * length, text)
    width = max(v.offset[0] + (v.bounds()[1] - v.bounds()[0])[0] for v in views)
    height = max(v.offset[1] + (v.bounds()[1] - v.bounds()[0])[1] for v in views)
    return FingerViews(views, notes, (float(width + 0.15 * length), float(height)), text)


def scaled_views(views: FingerViews, scale: float) -> FingerViews:
    """The sheet in other units (every coordinate times ``scale``; notes as written)."""
    out = []
    for v in views.views:
        out.append(
            View(
                v.name,
                v.title,
                [p * scale for p in v.polygons],
                [(k, label, p * scale) for k, label, p in v.lines],
                [(label, p * scale) for label, p in v.marks],
                v.offset * scale,
                None if v.height is None else v.height * scale,
            )
        )
    size = (views.size[0] * scale, views.size[1] * scale)
    return FingerViews(out, views.notes, size, views.text * scale)


def _lay_out(views: list[View], gap: float, title: float) -> list[View]:
    """Side view and palm view in a row, the sections in a row above them; each view's
    offset moves its lower-left corner there (a margin of ``gap`` round everything)."""
    x = gap
    row_top = gap
    for v in views[:2]:
        lo, hi = v.bounds()
        v.offset = np.array([x, gap]) - lo
        x += (hi - lo)[0] + gap
        row_top = max(row_top, gap + (hi - lo)[1])
    x = gap
    for v in views[2:]:
        lo, hi = v.bounds()
        v.offset = np.array([x, row_top + 2 * gap]) - lo
        x += max((hi - lo)[0], TITLE_CHAR * title * len(v.title)) + gap
    # text lines take room above the top row
    return views


def _path(points: NDArray, closed: bool) -> str:
    d = "M " + " L ".join(f"{_fmt(p[0])},{_fmt(p[1])}" for p in points)
    return d + (" Z" if closed else "")


def drawing_svg(views: FingerViews, name: str, units: str) -> str:
    """The sheet as an SVG document: ``width``/``height`` in ``units``, viewBox the same."""
    width, height = views.size
    text = views.text
    height += text * (len(views.notes) + 2)
    stroke = 0.002 * max(width, height)
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{_fmt(width)}{units}" '
        f'height="{_fmt(height)}{units}" viewBox="0 0 {_fmt(width)} {_fmt(height)}">',
        f"  <title>{name}: finger drawing, units {units}</title>",
    ]
    for v in views.views:
        dx, dy = v.offset
        out.append(
            f'  <g id="{v.name}" transform="translate({_fmt(dx)},{_fmt(height - dy)}) '
            f'scale(1,-1)" fill="none" stroke="black" stroke-width="{_fmt(stroke)}">'
        )
        if v.polygons:
            d = " ".join(_path(p, True) for p in v.polygons)
            out.append(f'    <path id="{v.name}-outline" d="{d}" fill-rule="evenodd"/>')
        for k, (key, _, pts) in enumerate(v.lines):
            if key == "centre-line":
                style = f'stroke="red" stroke-width="{_fmt(stroke)}"'
            elif key.startswith("cut-"):  # a section's cutting plane: thin, dash-dot
                dash = f"{_fmt(8 * stroke)},{_fmt(2 * stroke)},{_fmt(stroke)},{_fmt(2 * stroke)}"
                style = f'stroke="gray" stroke-width="{_fmt(stroke)}" stroke-dasharray="{dash}"'
            else:  # a grasp's stretch of the centre line
                style = f'stroke="hsl({(70 * k) % 360},70%,40%)" stroke-width="{_fmt(3 * stroke)}"'
            out.append(f'    <path id="{key}" d="{_path(pts, False)}" {style}/>')
        for _, at in v.marks:
            s = 4 * stroke
            out.append(
                f'    <path id="{v.name}-joint" d="M {_fmt(at[0] - s)},{_fmt(at[1])} L '
                f"{_fmt(at[0] + s)},{_fmt(at[1])} M {_fmt(at[0])},{_fmt(at[1] - s)} L "
                f'{_fmt(at[0])},{_fmt(at[1] + s)}" stroke="blue"/>'
            )
        out.append("  </g>")
        lo, hi = v.bounds()
        tx, ty = dx + lo[0], height - (dy + hi[1]) - 0.5 * text
        out.append(
            f'  <text x="{_fmt(tx)}" y="{_fmt(ty)}" font-size="{_fmt(text)}">{v.title}</text>'
        )
        for _, label, pts in v.lines[1:]:
            mid = pts[len(pts) // 2]
            out.append(
                f'  <text x="{_fmt(dx + mid[0] + text)}" y="{_fmt(height - dy - mid[1])}" '
                f'font-size="{_fmt(0.6 * text)}">{label}</text>'
            )
    out.append('  <g id="dimensions">')
    for k, note in enumerate(views.notes):
        out.append(
            f'    <text x="{_fmt(text)}" y="{_fmt((k + 1.5) * text)}" '
            f'font-size="{_fmt(text)}">{note}</text>'
        )
    out += ["  </g>", "</svg>", ""]
    return "\n".join(out)


def drawing_dxf(views: FingerViews, name: str, units: str) -> str:
    """The sheet as DXF text: one layer per view, the same layout as the SVG's (y up)."""
    import ezdxf

    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = INSUNITS[units]
    doc.header["$MEASUREMENT"] = 1 if units == "mm" else 0
    msp = doc.modelspace()
    layers = {"side-view": "SIDE", "palm-view": "PALM_VIEW"}
    for k, layer in enumerate(("SIDE", "CENTRE_LINE", "GRASPS", "PALM_VIEW", "SECTIONS")):
        doc.layers.add(layer, color=k + 1)
    doc.layers.add("DIMENSIONS", color=7)
    width, height = views.size
    text = views.text
    for v in views.views:
        layer = layers.get(v.name, "SECTIONS")
        for poly in v.polygons:
            msp.add_lwpolyline((poly + v.offset).tolist(), close=True, dxfattribs={"layer": layer})
        for key, _, pts in v.lines:
            line_layer = "CENTRE_LINE" if key == "centre-line" else "GRASPS"
            msp.add_lwpolyline((pts + v.offset).tolist(), dxfattribs={"layer": line_layer})
        lo, hi = v.bounds()
        at = (v.offset + [lo[0], hi[1] + 0.5 * text]).tolist()
        msp.add_text(v.title, height=text, dxfattribs={"layer": "DIMENSIONS"}).set_placement(at)
    for k, note in enumerate(views.notes):
        msp.add_text(note, height=text, dxfattribs={"layer": "DIMENSIONS"}).set_placement(
            (text, -(k + 1.5) * text)
        )
    stream = io.StringIO()
    doc.write(stream)
    return stream.getvalue()
