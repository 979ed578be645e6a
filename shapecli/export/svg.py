"""SVG of a planar part in true units, for laser cutters and drawings (issue "Exports").

Hand-written: ``width``/``height`` carry the unit (``mm`` or ``in``) and the viewBox is in
the same unit, so one user unit is one millimetre (inch) in Inkscape and in a browser. The
drawing is one group whose transform flips y (SVG's y points down) and moves the part into
the viewBox, so the path coordinates are the part's own workspace coordinates. The outline
is one path with ``fill-rule="evenodd"`` (holes cut); the working (contact) edge is a
separate, differently coloured path; the joint centre is a small cross. Coordinates keep
``SVG_DECIMALS`` decimals (1e-7 units, inside the issue's 1e-6 round-trip bar).
"""

from __future__ import annotations

import numpy as np

__all__ = ["to_svg", "to_svg_assembly", "SVG_DECIMALS"]

SVG_DECIMALS = 7
# Margin round the part, as a fraction of its larger extent.
MARGIN = 0.05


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


def to_svg_assembly(parts, name: str, units: str, annotations=(), what="assembly") -> str:
    """Several parts (``(id, Part)`` pairs, e.g. two fingers and the palm) in one SVG, each
    its own group of paths, in the shared workspace coordinates."""
    allp = np.concatenate([np.concatenate(p.polygons) for _, p in parts])
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    pad = MARGIN * float(np.max(hi - lo))
    x0, y1 = lo[0] - pad, hi[1] + pad
    width = float(hi[0] - lo[0] + 2 * pad)
    height = float(hi[1] - lo[1] + 2 * pad)

    def xy(p) -> str:
        return f"{_fmt(p[0])},{_fmt(p[1])}"

    stroke = 0.002 * max(width, height)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{_fmt(width)}{units}" '
        f'height="{_fmt(height)}{units}" viewBox="0 0 {_fmt(width)} {_fmt(height)}">',
        f"  <title>{name}: {what}, units {units}</title>",
    ]
    for group, part in parts:
        prefix = "" if len(parts) == 1 else f"{group}-"
        outline = " ".join("M " + " L ".join(xy(p) for p in poly) + " Z" for poly in part.polygons)
        lines += [
            f'  <g id="{group}" transform="translate({_fmt(-x0)} {_fmt(y1)}) scale(1 -1)">',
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
        if annotations and group == parts[0][0]:
            mark = 0.008 * max(width, height)
            lines.append('  <g id="annotations" fill="none" stroke="#2ca02c">')
            for label, pts in annotations:
                for p in pts:
                    lines.append(
                        f'    <circle cx="{_fmt(p[0])}" cy="{_fmt(p[1])}" r="{_fmt(mark)}" '
                        f'stroke-width="{_fmt(stroke)}"/>'
                    )
                x, y = pts[len(pts) // 2]
                # text is drawn un-flipped: undo the group's y flip locally
                lines.append(
                    f'    <text x="{_fmt(x + 2 * mark)}" y="{_fmt(-y)}" '
                    f'transform="scale(1 -1)" font-size="{_fmt(4 * mark)}" '
                    f'fill="#2ca02c" stroke="none">{_escape(label)}</text>'
                )
            lines.append("  </g>")
        lines.append("  </g>")
    lines.append("</svg>")
    return "\n".join(lines) + "\n"


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
