"""DXF of a planar part (ezdxf), with named layers and the length unit in the header.

The part's outer contour is written once, in two open polylines that meet end to end at
the same vertices: the working (contact) edge on layer ``WORKING_EDGE`` (the profile's own
points) and the rest of the contour on ``OUTLINE``; holes (the bore) are closed polylines
on ``OUTLINE``; the joint's centre is a point on ``JOINT``. A maker cuts the layers
``OUTLINE`` and ``WORKING_EDGE`` together (every stretch of the contour is on exactly one
of them, so none is cut twice) and leaves ``JOINT`` off (the bore is on ``OUTLINE``).
Every DXF written here has ``$INSUNITS`` and its extents (``$EXTMIN``/``$EXTMAX``, from
:mod:`ezdxf.bbox`) set.
"""

from __future__ import annotations

import io

import numpy as np
from numpy.typing import NDArray

__all__ = ["LAYERS", "contour_split", "to_dxf", "write_dxf"]

# $INSUNITS codes of the DXF reference: 1 = inches, 4 = millimetres.
INSUNITS = {"in": 1, "mm": 4}
LAYERS = {"OUTLINE": 7, "WORKING_EDGE": 1, "JOINT": 5}


def write_dxf(doc) -> str:
    """The document as DXF text, its header's extents set to its modelspace's."""
    from ezdxf import bbox

    msp = doc.modelspace()
    box = bbox.extents(msp)
    if box.has_data:  # the layout's own extents: ezdxf copies them to the header on write
        msp.dxf.extmin, msp.dxf.extmax = box.extmin, box.extmax
        doc.header["$EXTMIN"], doc.header["$EXTMAX"] = box.extmin, box.extmax
    stream = io.StringIO()
    doc.write(stream)
    return stream.getvalue()


def _distance_to_polyline(points: NDArray, line: NDArray) -> NDArray[np.float64]:
    """Each point's (k, 2) distance to the polyline ``line`` (n, 2)."""
    a, b = line[:-1], line[1:]
    d = b - a
    t = np.einsum("kmi,mi->km", points[:, None] - a[None], d) / np.maximum(
        np.einsum("mi,mi->m", d, d), 1e-300
    )
    foot = a[None] + np.clip(t, 0.0, 1.0)[..., None] * d[None]
    return np.linalg.norm(points[:, None] - foot, axis=-1).min(axis=1)


def contour_split(polygons, edge: NDArray) -> tuple[int, NDArray]:
    """(the index of the outer contour, the rest of it): the contour's vertices from the
    working edge's last point round to its first, those two the edge's own points.

    The contour holds the edge's points up to the 2D booleans' rounding (and drops collinear
    ones); its vertices nearest the edge's ends split it in two, and the rest is the arc
    farther from the edge."""
    from scipy.spatial import cKDTree

    edge = np.asarray(edge, dtype=float)
    dist = [cKDTree(p).query(edge[[0, -1]])[0].max() for p in polygons]
    outer = int(np.argmin(dist))
    poly = np.asarray(polygons[outer], dtype=float)
    _, (i, j) = cKDTree(poly).query(edge[[0, -1]])
    m = len(poly)
    forward = poly[np.arange(i, i + (j - i) % m + 1) % m]  # i -> j along the contour
    backward = poly[np.arange(j, j + (i - j) % m + 1) % m]  # j -> i
    far_f = _distance_to_polyline(forward[1:-1], edge).max(initial=0.0)
    far_b = _distance_to_polyline(backward[1:-1], edge).max(initial=0.0)
    rest = backward if far_b >= far_f else forward[::-1]
    return outer, np.vstack([edge[-1:], rest[1:-1], edge[:1]])


def to_dxf(part, name: str, units: str) -> str:
    """The part as DXF text: its outer contour as the working edge (layer WORKING_EDGE,
    through the profile points) and the rest of the contour (OUTLINE), holes as closed
    polylines (OUTLINE), the joint as a point (JOINT)."""
    import ezdxf

    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = INSUNITS[units]
    doc.header["$MEASUREMENT"] = 1 if units == "mm" else 0
    for layer, color in LAYERS.items():
        doc.layers.add(layer, color=color)
    msp = doc.modelspace()
    outline = {"layer": "OUTLINE"}
    if len(part.working_edge) >= 2:
        outer, rest = contour_split(part.polygons, part.working_edge)
        msp.add_lwpolyline(part.working_edge.tolist(), dxfattribs={"layer": "WORKING_EDGE"})
        msp.add_lwpolyline(rest.tolist(), dxfattribs=outline)
    else:
        outer = -1
    for k, poly in enumerate(part.polygons):
        if k != outer:
            msp.add_lwpolyline(poly.tolist(), close=True, dxfattribs=outline)
    if part.joint is not None:
        msp.add_point(tuple(part.joint), dxfattribs={"layer": "JOINT"})
    return write_dxf(doc)
