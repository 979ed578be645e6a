"""A drawing sheet (:class:`shapecli.export.sheet.Sheet`) as DXF (ezdxf), with the SVG's
content at the same places: one layer per kind of line (``SIDE``, ``PALM_VIEW``,
``SECTIONS`` outlines; ``CENTRE_LINE``, ``GRASPS``, ``CUT_LINES`` dash-dot; ``JOINT`` and
``DATUM`` marks), texts on ``TITLES``, ``LABELS`` (with their leaders) and ``NOTES``, and
the dimensions as DIMENSION entities on ``DIMENSIONS`` (rendered, measuring their own
definition points). A TEXT's height is its cap height: ``DXF_TEXT`` of the SVG's font size
(DejaVu Sans's capitals are 0.73 em), so the notes' pitch, 1.2 font sizes, is 1.5 of it.
"""

from __future__ import annotations

import numpy as np

from shapecli.export.dxf import INSUNITS, write_dxf
from shapecli.export.sheet import EXT_BEYOND, EXT_OFFSET, Sheet, mark_segments
from shapecli.export.sheet_svg import GRASP_COLOURS

__all__ = ["DXF_TEXT", "sheet_dxf"]

DXF_TEXT = 0.8
# layers: their colour (AutoCAD colour index) and lineweight (hundredths of a mm), as the
# SVG draws them
LAYERS = {
    "SIDE": (7, 25),
    "PALM_VIEW": (7, 25),
    "SECTIONS": (7, 25),
    "CENTRE_LINE": (1, 25),
    "GRASPS": (3, 70),
    "CUT_LINES": (8, 18),
    "JOINT": (5, 25),
    "DATUM": (7, 25),
    "TITLES": (7, 18),
    "LABELS": (7, 13),
    "NOTES": (7, 18),
    "DIMENSIONS": (7, 13),
}
TEXT_LAYERS = {"title": "TITLES", "label": "LABELS", "note": "NOTES"}
# ezdxf's DASHDOT pattern length (its units)
DASHDOT_LENGTH = 3.556


def sheet_dxf(sheet: Sheet, name: str) -> str:
    import ezdxf
    from ezdxf import colors
    from ezdxf.enums import TextEntityAlignment

    align = {
        "start": TextEntityAlignment.LEFT,
        "middle": TextEntityAlignment.CENTER,
        "end": TextEntityAlignment.RIGHT,
    }

    doc = ezdxf.new("R2010", setup=["linetypes"])
    doc.header["$INSUNITS"] = INSUNITS[sheet.units]
    doc.header["$MEASUREMENT"] = 1 if sheet.units == "mm" else 0
    for layer, (colour, weight) in LAYERS.items():
        doc.layers.add(layer, color=colour, lineweight=weight)
    doc.layers.get("CUT_LINES").dxf.linetype = "DASHDOT"
    msp = doc.modelspace()
    grasps = 0
    for v in sheet.views:
        layer = {"side-view": "SIDE", "palm-view": "PALM_VIEW"}.get(v.name, "SECTIONS")
        for poly in v.polygons:
            msp.add_lwpolyline((poly + v.offset).tolist(), close=True, dxfattribs={"layer": layer})
        for key, _, pts in v.lines:
            attribs = {"layer": "CENTRE_LINE"}
            if key.startswith("cut-"):
                attribs = {"layer": "CUT_LINES", "ltscale": 13 * sheet.stroke / DASHDOT_LENGTH}
            elif key.startswith("grasp-"):
                colour = GRASP_COLOURS[grasps % len(GRASP_COLOURS)]
                rgb = tuple(int(colour[k : k + 2], 16) for k in (1, 3, 5))
                attribs = {"layer": "GRASPS", "true_color": colors.rgb2int(rgb)}
                grasps += 1
            msp.add_lwpolyline((pts + v.offset).tolist(), dxfattribs=attribs)
        for key, _, at in v.marks:
            layer = "JOINT" if key == "joint" else "DATUM"
            for a, b in mark_segments(np.asarray(at) + v.offset, sheet.mark_size):
                msp.add_line(tuple(a), tuple(b), dxfattribs={"layer": layer})
    for t in sheet.texts:
        layer = TEXT_LAYERS[t.role]
        p = t.placed
        entity = msp.add_text(t.text, height=DXF_TEXT * t.size, dxfattribs={"layer": layer})
        entity.set_placement((p.x, p.y), align=align[p.align])
        if p.leader is not None:
            msp.add_line(*(tuple(q) for q in p.leader), dxfattribs={"layer": "LABELS"})
    for dim in sheet.dimensions:
        _dimension(msp, sheet, dim)
    return write_dxf(doc)


def _dimension(msp, sheet: Sheet, dim) -> None:
    size = dim.text.size
    override = {
        "dimtxt": DXF_TEXT * size,
        "dimasz": sheet.arrow,
        "dimexo": EXT_OFFSET * sheet.arrow,
        "dimexe": EXT_BEYOND * sheet.arrow,
        "dimgap": 0.2 * size,
        "dimdec": sheet.decimals,
        "dimzin": 8,  # no trailing zeros
        "dimdsep": ord("."),
        "dimtih": 1,  # the text horizontal, inside and outside
        "dimtoh": 1,
        "dimtad": 0,
    }
    attribs = {"layer": "DIMENSIONS"}
    p1, p2 = tuple(dim.p1), tuple(dim.p2)
    if dim.aligned:
        distance = float((dim.base - dim.p1) @ dim.across)
        style = msp.add_aligned_dim(p1, p2, distance, override=override, dxfattribs=attribs)
    else:
        angle = float(np.degrees(np.arctan2(dim.along[1], dim.along[0])))
        style = msp.add_linear_dim(
            tuple(dim.base), p1, p2, angle=angle, override=override, dxfattribs=attribs
        )
    box = dim.text.placed.box
    style.set_location((0.5 * (box[0] + box[2]), 0.5 * (box[1] + box[3])), leader=False)
    style.render()
