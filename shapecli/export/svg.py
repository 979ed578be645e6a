"""SVG of a planar part in true units, for laser cutters and drawings.

Hand-written: ``width``/``height`` carry the unit (``mm`` or ``in``); the viewBox is in
tenths of a millimetre (``USER_UNITS``: 10 a millimetre, 254 an inch), so that the
annotations' font sizes (at least ``MIN_FONT``, 1 mm) are many user units (librsvg lays
text out at the user unit's size and garbles fonts far below it). The drawing is one group
per part whose transform scales it to the viewBox and flips y (SVG's y points down), so the
path coordinates are the part's own workspace coordinates in its unit. The outline is one
path (the outer contour from the working edge's end round to its start, the holes
closed); the working (contact) edge is a separate, differently coloured path, so every
stretch of the contour is drawn once, as a cutter cuts it; the joint centre is a small
cross. Coordinates keep
``SVG_DECIMALS`` decimals (1e-7 units, inside the 1e-6 round-trip bar). Annotation labels
are placed clear of the outline and of each other (:mod:`shapecli.export.labels`), the
sheet grown to hold them.
"""

from __future__ import annotations

import numpy as np

from shapecli.export.dxf import contour_split
from shapecli.export.labels import Occupancy, place

__all__ = ["FONT_FAMILY", "MIN_FONT", "SVG_DECIMALS", "USER_UNITS", "to_svg", "to_svg_assembly"]

SVG_DECIMALS = 7
# Margin round the part, as a fraction of its larger extent.
MARGIN = 0.05
# user units (of the viewBox) per unit: a user unit is 0.1 mm
USER_UNITS = {"mm": 10.0, "in": 254.0}
# the smallest font size, 1 mm (10 user units)
MIN_FONT = {"mm": 1.0, "in": 1.0 / 25.4}
# the texts' fonts: common sans faces, DejaVu Sans (the widest, which the text boxes are
# estimated for) where neither Arial nor Helvetica is installed
FONT_FAMILY = "Arial, Helvetica, DejaVu Sans, Liberation Sans, sans-serif"


def _fmt(v: float) -> str:
    text = f"{v:.{SVG_DECIMALS}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def to_svg(part, name: str, units: str, annotations=()) -> str:
    """The part as an SVG document (str). Lengths in ``units`` (``mm`` or ``in``).

    ``annotations``: (label, points (k, 2)) pairs -- where on the working edge a contact
    family's contacts are made -- drawn as small circles with the label, in a group of
    their own (``id="annotations"``) that a laser-cutter user can hide.
    """
    return to_svg_assembly([("part", part)], name, units, annotations, "part outline")


def _labels(parts, annotations, size: float, mark: float, frame):
    """Each annotation's label placed clear of the parts' lines, the marks and each other."""

    occ = Occupancy(0.15 * size)
    for _, part in parts:
        for poly in part.polygons:
            occ.add_polyline(poly, closed=True)
        if len(part.working_edge) >= 2:
            occ.add_polyline(part.working_edge)
    for _, pts in annotations:
        for p in np.asarray(pts, dtype=float):
            occ.add_box(np.concatenate([p - mark, p + mark]))
    out = []
    for label, pts in annotations:
        anchor = np.asarray(pts, dtype=float)[len(pts) // 2]
        out.append(place(occ, label, size, anchor, frame, prefer=0.0))
    return out


def to_svg_assembly(parts, name: str, units: str, annotations=(), what="assembly") -> str:
    """Several parts (``(id, Part)`` pairs, e.g. two fingers and the palm) in one SVG, each
    its own group of paths, in the shared workspace coordinates."""
    allp = np.concatenate([np.concatenate(p.polygons) for _, p in parts])
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    extent = float(np.max(hi - lo))
    pad = MARGIN * extent
    mark = 0.008 * extent
    size = max(4 * mark, MIN_FONT[units])
    placed = []
    if annotations:
        frame = np.concatenate([lo - pad, hi + pad])
        placed = _labels(parts, annotations, size, mark, frame)
        boxes = np.array([p.box for p in placed]).reshape(-1, 2)
        lo, hi = np.minimum(lo, boxes.min(axis=0)), np.maximum(hi, boxes.max(axis=0))
    x0, y1 = lo[0] - pad, hi[1] + pad
    width = float(hi[0] - lo[0] + 2 * pad)
    height = float(hi[1] - lo[1] + 2 * pad)
    u = USER_UNITS[units]

    def xy(p) -> str:
        return f"{_fmt(p[0])},{_fmt(p[1])}"

    stroke = 0.002 * max(width, height)
    transform = f'transform="translate({_fmt(-u * x0)} {_fmt(u * y1)}) scale({_fmt(u)} {_fmt(-u)})"'
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{_fmt(width)}{units}" '
        f'height="{_fmt(height)}{units}" viewBox="0 0 {_fmt(u * width)} {_fmt(u * height)}">',
        f"  <title>{_escape(name)}: {what}, units {units}</title>",
    ]
    for group, part in parts:
        prefix = "" if len(parts) == 1 else f"{group}-"
        # every stretch of the contour drawn once (a cutter cuts each stroke): the outer
        # contour's rest beside the working edge, the holes closed
        outer, rest = (-1, None)
        if len(part.working_edge) >= 2:
            outer, rest = contour_split(part.polygons, part.working_edge)
        closed = [poly for k, poly in enumerate(part.polygons) if k != outer]
        outline = " ".join(
            ([] if rest is None else ["M " + " L ".join(xy(p) for p in rest)])
            + ["M " + " L ".join(xy(p) for p in poly) + " Z" for poly in closed]
        )
        lines += [
            f'  <g id="{group}" {transform}>',
            f'  <path id="{prefix}outline" d="{outline}" fill="none" fill-rule="evenodd" '
            f'stroke="#000000" stroke-width="{_fmt(stroke)}"/>',
        ]
        if len(part.working_edge):
            edge = "M " + " L ".join(xy(p) for p in part.working_edge)
            lines.append(
                f'  <path id="{prefix}working-edge" d="{edge}" fill="none" stroke="#d62728" '
                f'stroke-width="{_fmt(2 * stroke)}"/>'
            )
        if part.joint is not None:
            c = part.joint
            arm = 0.03 * max(width, height)
            lines.append(
                f'  <path id="{prefix}joint" d="M {xy((c[0] - arm, c[1]))} L '
                f"{xy((c[0] + arm, c[1]))} M {xy((c[0], c[1] - arm))} L "
                f'{xy((c[0], c[1] + arm))}" stroke="#1f77b4" stroke-width="{_fmt(stroke)}"/>'
            )
        lines.append("  </g>")
    if annotations:
        # the marks in the parts' frame; the texts in user units (font sizes of many units)
        lines.append(
            f'  <g id="annotations" fill="none" stroke="#2ca02c" font-family="{FONT_FAMILY}">'
        )
        lines.append(f"    <g {transform}>")
        for (_, pts), spot in zip(annotations, placed, strict=True):
            for p in pts:
                lines.append(
                    f'      <circle cx="{_fmt(p[0])}" cy="{_fmt(p[1])}" r="{_fmt(mark)}" '
                    f'stroke-width="{_fmt(stroke)}"/>'
                )
            if spot.leader is not None:
                lines.append(
                    f'      <path d="M {xy(spot.leader[0])} L {xy(spot.leader[1])}" '
                    f'stroke-width="{_fmt(0.5 * stroke)}"/>'
                )
        lines.append("    </g>")
        for (label, _), spot in zip(annotations, placed, strict=True):
            anchor = "" if spot.align == "start" else f' text-anchor="{spot.align}"'
            lines.append(
                f'    <text x="{_fmt(u * (spot.x - x0))}" y="{_fmt(u * (y1 - spot.y))}" '
                f'font-size="{_fmt(u * size)}"{anchor} fill="#2ca02c" stroke="none">'
                f"{_escape(label)}</text>"
            )
        lines.append("  </g>")
    lines.append("</svg>")
    return "\n".join(lines) + "\n"


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
