"""Finger drawings of a hand design, SVG and DXF in true units: one sheet with the views
laid out side by side, in the unit the sheet is written in (every number on it too).

- **Side view** (the finger's centre plane, looking along the joint axis): the finger
  solid's section there, the working surface's centre line x = F(c, z) evaluated from the
  file's spline (``centre-line``), each grasp's stretch of it labelled (grasps touching the
  same stretch share one label), the joint and the hand frame's origin marked, and where
  each section is cut (lettered).
- **View from the palm** (looking along x): the solid's silhouette, showing the outline's
  width and its taper, and the hub.
- **Cross-sections** at the heights where each grasp touches (the median height of its
  strip), each titled with its height and the grasps cut there.
- **Dimensions**: the overall length and the width on the palm view, the thickness at the
  tip (the slab as built: the part's thickness, less where the surface is sharply convex)
  and the joint's position from the frame's origin on the side view; the notes repeat them
  with the thickness asked for, its range along the finger and the hub radius.

Labels are placed by :mod:`shapecli.export.labels` (no two texts overlap, none crosses a
drawn line, the sheet grows to hold them); :mod:`shapecli.export.sheet_svg` and
:mod:`shapecli.export.sheet_dxf` write the same sheet.
"""

from __future__ import annotations

import re

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.design.file import DesignFile, as_design_file
from shapecli.export.labels import CHAR_WIDTH, Placed, place, text_box
from shapecli.export.sheet import Dimension, Sheet, View
from shapecli.export.sheet_dxf import sheet_dxf
from shapecli.export.sheet_svg import sheet_svg
from shapecli.export.svg import MIN_FONT
from shapecli.geometry.finger_solid import back_offsets, finger_solid
from shapecli.geometry.units import UNIT_SCALE

__all__ = ["drawing_dxf", "drawing_svg", "finger_views"]

# titles' and notes' font size, of the finger's length; labels' and dimensions', of that
# (at least MIN_FONT, 1 mm)
TEXT_REL = 0.026
LABEL_REL = 0.75
# samples of the centre line along z (its chords then deviate from the spline by < 1e-6 in
# on the shipped finger: h^2 kappa / 8 with h ~ 0.003 in, kappa < 1.5 /in)
CENTRE_LINE_SAMPLES = 801
# decimals of the dimensions' values, by unit
DECIMALS = {"mm": 2, "in": 3}


def _slice(solid, rows, height: float, scale: float) -> list[NDArray]:
    """The solid's section by the plane w = height after the rotation ``rows`` (3 x 3)."""
    turned = solid.transform(np.hstack([np.asarray(rows, float), np.zeros((3, 1))]).tolist())
    return [np.asarray(p, dtype=float) * scale for p in turned.slice(height).to_polygons()]


def _merged(names: list[str]) -> str:
    """One label for grasps on the same stretch: ``pinch (finger1, finger2)``."""
    if len(names) == 1:
        return names[0]
    heads = {n.rpartition(".")[0] for n in names}
    if len(heads) == 1 and "" not in heads:
        return f"{heads.pop()} ({', '.join(n.rpartition('.')[2] for n in names)})"
    return ", ".join(names)


def _side_view(design, surface, solid, s: float):
    y0, y1, z0, z1 = surface.outline
    c = 0.5 * (y0 + y1)
    side = View("side-view", "side view (centre plane)")
    side.polygons = _slice(solid, [[1, 0, 0], [0, 0, 1], [0, -1, 0]], -c, s)
    z = np.linspace(z0, z1, CENTRE_LINE_SAMPLES)
    centre = np.stack([surface.point(np.full_like(z, c), z)[:, 0], z], -1) * s
    side.lines.append(("centre-line", None, centre))
    stretches: dict = {}
    heights: dict = {}
    for fam in design.families:
        zs = fam.shape_points[:, 2]
        keep = (z >= zs.min()) & (z <= zs.max())
        if keep.sum() >= 2:
            stretches.setdefault(keep.tobytes(), (keep, []))[1].append(fam.name)
        heights.setdefault(fam.name.split(".")[0], float(np.median(zs)))
    for keep, names in stretches.values():  # the id: the grasps' names, XML-safe
        key = "grasp-" + re.sub(r"[^\w.-]", "-", "_".join(names))
        side.lines.append((key, _merged(names), centre[keep]))
    joint = design.mechanism.point[[0, 2]] * s
    side.marks.append(("joint", "joint", joint))
    side.marks.append(("origin", "W origin", np.zeros(2)))
    return side, heights


def _sections(solid, side: View, heights: dict, length: float, s: float) -> list[View]:
    """Sections at the grasps' heights (grasps within 2 % of the length share one), and
    their cut lines on the side view."""
    groups: list = []
    for name, h in sorted(heights.items(), key=lambda kv: kv[1]):
        if groups and abs(h - groups[-1][0]) < 0.02 * length:
            groups[-1][1].append(name)
        else:
            groups.append((h, [name]))
    sections = []
    for h, names in groups:
        polygons = [np.asarray(p, dtype=float) * s for p in solid.slice(h).to_polygons()]
        if not polygons:
            continue
        letter = chr(ord("A") + len(sections))
        title = f"{letter}-{letter}: z {h * s:.4g}, {', '.join(names)}"
        view = View(f"section-{letter}", title, polygons, height=h * s)
        sections.append(view)
        xs = np.concatenate(polygons)[:, 0]
        reach = 0.1 * (xs.max() - xs.min())
        cut = np.array([[xs.min() - reach, h * s], [xs.max() + reach, h * s]])
        side.lines.append((f"cut-{letter}", f"{letter}-{letter}", cut))
    return sections


def _lay_out(views: list[View], gap: float, title: float) -> None:
    """Side view and palm view in a row, the sections in a row above them, ``gap`` apart;
    each view's offset moves its lower-left corner there."""
    x, row_top = 0.0, 0.0
    for v in views[:2]:
        lo, hi = v.bounds()
        v.offset = np.array([x, 0.0]) - lo
        x += (hi - lo)[0] + gap
        row_top = max(row_top, (hi - lo)[1])
    x = 0.0
    for v in views[2:]:
        lo, hi = v.bounds()
        v.offset = np.array([x, row_top + gap]) - lo
        x += max((hi - lo)[0], CHAR_WIDTH * title * len(v.title)) + gap


def _extreme(points: NDArray, key: int, sign: float, tie: int, tie_sign: float) -> NDArray:
    """The point farthest along ``sign`` in coordinate ``key``, ties broken by ``tie``."""
    best = sign * points[:, key]
    pick = points[best >= best.max() - 1e-9 * max(1.0, abs(best).max())]
    return pick[np.argmax(tie_sign * pick[:, tie])]


def _dimensions(sheet: Sheet, side: View, palm: View, tip: NDArray, label: float):
    """Length and width on the palm view, the tip's thickness and the joint's position from
    the frame's origin on the side view (sheet coordinates)."""
    away = 3.0 * label
    ppts = np.concatenate(palm.polygons) + palm.offset
    (plo, phi) = ppts.min(axis=0), ppts.max(axis=0)
    low, high = _extreme(ppts, 1, -1, 0, 1), _extreme(ppts, 1, 1, 0, 1)
    left, right = _extreme(ppts, 0, -1, 1, -1), _extreme(ppts, 0, 1, 1, -1)
    x_, y_ = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    dims = [
        Dimension("length", low, high, y_, np.array([phi[0] + away, 0.0])),
        Dimension("width", left, right, x_, np.array([0.0, plo[1] - away])),
    ]
    front, back = tip + side.offset
    along = (back - front) / np.linalg.norm(back - front)
    normal = np.array([-along[1], along[0]])
    normal = normal if normal[1] >= 0 else -normal
    dims.append(Dimension("thickness", front, back, along, front + away * normal, aligned=True))
    joint = next(at for k, _, at in side.marks if k == "joint") + side.offset
    origin = next(at for k, _, at in side.marks if k == "origin") + side.offset
    slo, _ = side.bounds()
    slo = slo + side.offset
    dims.append(Dimension("joint-x", origin, joint, x_, np.array([0.0, slo[1] - away])))
    dims.append(Dimension("joint-z", origin, joint, y_, np.array([slo[0] - away, 0.0])))
    sheet.dimensions += dims


def _notes(design, solid, s: float, units: str, joint, built: NDArray) -> list[str]:
    """The notes: ``built`` is the slab's thickness along the finger (the sheet's unit)."""
    lo, hi = (np.asarray(solid.bounding_box()[:3]) * s, np.asarray(solid.bounding_box()[3:]) * s)
    part = design.hand.part

    def n(v):
        return f"{v:.4g}"

    return [
        f"overall length {n(hi[2] - lo[2])} {units} (z {n(lo[2])} .. {n(hi[2])}), "
        f"width {n(hi[1] - lo[1])} {units}",
        f"thickness {n(part.thickness * s)} {units} asked, built {n(built.min())} .. "
        f"{n(built.max())} {units} (less where the surface is sharply convex), "
        f"{n(built[-1])} {units} at the tip",
        f"joint at x {n(joint[0])}, z {n(joint[1])} {units} from the origin of W, axis along "
        f"y; hub radius {n(part.hub_radius * s)} {units}",
        "all views at t = 0 (the finger upright), in the hand's frame W",
    ]


def finger_views(design: DesignFile | dict, solid=None, units: str | None = None) -> Sheet:
    """The finger's drawing sheet from a hand design file (its spline, joint and part), in
    ``units`` (the design's own by default); ``solid``: finger 0's solid when already built
    from them."""
    design = as_design_file(design)
    surface = design.surface
    part = design.hand.part
    units = units or design.units
    s = UNIT_SCALE[(design.units, units)]
    if solid is None:
        solid = finger_solid(surface, design.mechanism.spec, part.spec, tol.FINGER_MESH_GRID)
    y0, y1, z0, z1 = surface.outline
    length = (z1 - z0) * s
    side, heights = _side_view(design, surface, solid, s)
    palm = View("palm-view", "view from the palm")
    turned = solid.transform([[0, 1, 0, 0], [0, 0, 1, 0], [1, 0, 0, 0]])
    palm.polygons = [np.asarray(p, dtype=float) * s for p in turned.project().to_polygons()]
    sections = _sections(solid, side, heights, (z1 - z0), s)
    label = max(TEXT_REL * LABEL_REL * length, MIN_FONT[units])
    text = label / LABEL_REL
    views = [side, palm, *sections]
    _lay_out(views, 0.15 * length, text)
    sheet = Sheet(units, views, stroke=0.0025 * length, arrow=0.8 * label)
    sheet.decimals = DECIMALS[units]
    # the slab's thickness (the solid's grid), and at the tip its front and back on the
    # centre plane
    front, normals = surface.grid(*tol.FINGER_MESH_GRID)
    offs = back_offsets(surface, front, part.thickness)
    mid = front.shape[0] // 2
    tip_back = front[mid, -1] - offs[mid, -1] * normals[mid, -1]
    tip = np.array([front[mid, -1, [0, 2]], tip_back[[0, 2]]]) * s
    _dimensions(sheet, side, palm, tip, label)
    # texts keep clear of lines by a margin and half the widest line (a grasp's stretch)
    occ = sheet.occupancy(0.15 * label + 1.5 * sheet.stroke)
    allp = sheet.drawn_segments().reshape(-1, 2)
    top = float(allp[:, 1].max()) + 0.1 * length
    frame = np.concatenate([allp.min(axis=0), allp.max(axis=0)]) + 0.06 * length * np.array(
        [-1, -1, 1, 1]
    )
    # the notes: a block above everything, 1.5 x their DXF height (1.2 font sizes) apart
    sheet.notes_pitch = 1.2 * text
    joint = next(at for k, _, at in side.marks if k == "joint")
    notes = _notes(design, solid, s, units, joint, offs[mid] * s)
    for k, note in enumerate(notes):
        y = top + (len(notes) - k) * sheet.notes_pitch
        box = text_box(note, text, float(frame[0]), y)
        sheet.add_text(f"note-{k + 1}", note, text, "note", occ.take(Placed(box[0], y, box)))
    frame[3] = top + (len(notes) + 1) * sheet.notes_pitch
    for dim in sheet.dimensions:
        sheet.place_dimension_text(dim, occ, label)
    _place_titles(sheet, occ, text)
    _place_labels(sheet, side, occ, label, frame)
    sheet.finish(0.05 * length)
    return sheet


def _place_titles(sheet: Sheet, occ, size: float) -> None:
    """Each view's title above it (left, centred, right), else below it."""
    for v in sheet.views:
        lo, hi = v.bounds()
        lo, hi = lo + v.offset, hi + v.offset
        w = len(v.title) * CHAR_WIDTH * size
        h = 1.15 * size
        spots = []
        for y in (hi[1] + 0.6 * size + 0.5 * h, lo[1] - 0.6 * size - 0.5 * h):
            for x in (lo[0] + 0.5 * w, 0.5 * (lo[0] + hi[0]), hi[0] - 0.5 * w):
                spots.append((x, y))
        placed = place(occ, v.title, size, spots[0], centres=spots)
        sheet.add_text(f"title-{v.name}", v.title, size, "title", placed)


def _place_labels(sheet: Sheet, side: View, occ, size: float, frame) -> None:
    """Section letters at their cut lines' ends, the marks' names, the grasps' names at
    their stretches' middles (towards the working side, -x)."""
    for key, label, pts in side.lines:
        if key.startswith("cut-"):
            placed = place(occ, label, size, pts[-1] + side.offset, frame, prefer=0.0)
            sheet.add_text(f"label-{key}", label, size, "label", placed)
    for key, label, at in side.marks:
        placed = place(occ, label, size, at + side.offset, frame, prefer=-0.75 * np.pi)
        sheet.add_text(f"label-{key}", label, size, "label", placed)
    for key, label, pts in side.lines:
        if key.startswith("grasp-"):
            at = pts[len(pts) // 2] + side.offset
            placed = place(occ, label, size, at, frame, prefer=np.pi)
            sheet.add_text(f"label-{key}", label, size, "label", placed)


def drawing_svg(sheet: Sheet, name: str, units: str | None = None) -> str:
    """The sheet as an SVG document (``units``: the sheet's own; kept for callers)."""
    return sheet_svg(sheet, name)


def drawing_dxf(sheet: Sheet, name: str, units: str | None = None) -> str:
    """The sheet as DXF text."""
    return sheet_dxf(sheet, name)
