"""DXF of a planar part (ezdxf), with named layers and the length unit in the header."""

from __future__ import annotations

import io

__all__ = ["to_dxf", "LAYERS"]

# $INSUNITS codes of the DXF reference: 1 = inches, 4 = millimetres.
INSUNITS = {"in": 1, "mm": 4}
LAYERS = {"OUTLINE": 7, "WORKING_EDGE": 1, "JOINT": 5}


def to_dxf(part, name: str, units: str) -> str:
    """The part as DXF text: the outline as closed polylines (layer OUTLINE), the working
    edge as a polyline through the profile points (WORKING_EDGE), the joint as a point
    (JOINT)."""
    import ezdxf

    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = INSUNITS[units]
    doc.header["$MEASUREMENT"] = 1 if units == "mm" else 0
    for layer, color in LAYERS.items():
        doc.layers.add(layer, color=color)
    msp = doc.modelspace()
    for poly in part.polygons:
        msp.add_lwpolyline(poly.tolist(), close=True, dxfattribs={"layer": "OUTLINE"})
    msp.add_lwpolyline(part.working_edge.tolist(), dxfattribs={"layer": "WORKING_EDGE"})
    if part.joint is not None:
        msp.add_point(tuple(part.joint), dxfattribs={"layer": "JOINT"})
    stream = io.StringIO()
    doc.write(stream)
    return stream.getvalue()
