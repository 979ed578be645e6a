"""A drawing sheet (:class:`shapecli.export.sheet.Sheet`) as an SVG document.

``width``/``height`` carry the sheet's unit; the viewBox is in tenths of a millimetre
(:data:`shapecli.export.svg.USER_UNITS`), so that every font size is many user units
(librsvg lays text out at the user unit's size, and garbles fonts far below it). Each view
is a group whose transform scales it to the viewBox and flips y (SVG's y points down), so
its path coordinates are the finger's own in the sheet's unit; the dimensions and leaders
are a group in the sheet's coordinates; the texts are in user units at the top level.
"""

from __future__ import annotations

import numpy as np

from shapecli.export.sheet import Sheet, mark_segments
from shapecli.export.svg import FONT_FAMILY, USER_UNITS, _escape, _fmt

__all__ = ["GRASP_COLOURS", "sheet_svg"]

# a grasp's stretch of the centre line, by its index (the DXF's true colours too)
GRASP_COLOURS = ("#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22")


def _path(points, closed: bool) -> str:
    d = "M " + " L ".join(f"{_fmt(p[0])},{_fmt(p[1])}" for p in points)
    return d + (" Z" if closed else "")


def _segments_path(segments) -> str:
    return " ".join(_path(s, False) for s in segments)


def sheet_svg(sheet: Sheet, name: str) -> str:
    units = sheet.units
    u = USER_UNITS[units]
    width, height = sheet.size
    stroke = sheet.stroke
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{_fmt(width)}{units}" '
        f'height="{_fmt(height)}{units}" viewBox="0 0 {_fmt(u * width)} {_fmt(u * height)}" '
        f'font-family="{FONT_FAMILY}">',
        f"  <title>{_escape(name)}: finger drawing, units {units}</title>",
    ]
    for v in sheet.views:
        dx, dy = v.offset
        out.append(
            f'  <g id="{v.name}" transform="translate({_fmt(u * dx)},{_fmt(u * (height - dy))}) '
            f'scale({_fmt(u)},{_fmt(-u)})" fill="none" stroke="black" '
            f'stroke-width="{_fmt(stroke)}">'
        )
        if v.polygons:
            d = " ".join(_path(p, True) for p in v.polygons)
            out.append(f'    <path id="{v.name}-outline" d="{d}" fill-rule="evenodd"/>')
        grasps = 0
        for key, _, pts in v.lines:
            if key == "centre-line":
                style = 'stroke="red"'
            elif key.startswith("cut-"):  # a section's cutting plane: thin, dash-dot
                dash = ",".join(_fmt(k * stroke) for k in (8, 2, 1, 2))
                style = f'stroke="gray" stroke-dasharray="{dash}"'
            else:  # a grasp's stretch of the centre line
                colour = GRASP_COLOURS[grasps % len(GRASP_COLOURS)]
                grasps += 1
                style = f'stroke="{colour}" stroke-width="{_fmt(3 * stroke)}"'
            out.append(f'    <path id="{key}" d="{_path(pts, False)}" {style}/>')
        for key, _, at in v.marks:
            colour = "blue" if key == "joint" else "black"
            d = _segments_path(mark_segments(np.asarray(at), sheet.mark_size))
            out.append(f'    <path id="{key}" d="{d}" stroke="{colour}"/>')
        out.append("  </g>")
    sheet_frame = f'transform="translate(0,{_fmt(u * height)}) scale({_fmt(u)},{_fmt(-u)})"'
    out.append(
        f'  <g id="dimensions" {sheet_frame} fill="none" stroke="black" '
        f'stroke-width="{_fmt(0.5 * stroke)}">'
    )
    for dim in sheet.dimensions:
        lines, heads = dim.parts(sheet.arrow)
        out.append(f'    <path id="dim-{dim.id}-lines" d="{_segments_path(lines)}"/>')
        heads_d = " ".join(_path(h, True) for h in heads)
        out.append(f'    <path id="dim-{dim.id}-arrows" d="{heads_d}" fill="black"/>')
    out.append("  </g>")
    leaders = [t.placed.leader for t in sheet.texts if t.placed.leader is not None]
    out.append(
        f'  <g id="leaders" {sheet_frame} fill="none" stroke="black" '
        f'stroke-width="{_fmt(0.5 * stroke)}">'
    )
    if leaders:
        out.append(f'    <path d="{_segments_path(leaders)}"/>')
    out.append("  </g>")
    texts = sheet.texts + [d.text for d in sheet.dimensions if d.text is not None]
    for group in ("title", "label", "dimension", "note"):
        out.append(f'  <g id="{group}s" fill="black">')
        for t in texts:
            if t.role == group:
                p = t.placed
                anchor = "" if p.align == "start" else f' text-anchor="{p.align}"'
                out.append(
                    f'    <text id="{t.id}" x="{_fmt(u * p.x)}" y="{_fmt(u * (height - p.y))}" '
                    f'font-size="{_fmt(u * t.size)}"{anchor}>{_escape(t.text)}</text>'
                )
        out.append("  </g>")
    out += ["</svg>", ""]
    return "\n".join(out)
