"""An outline target's outline, read: a polygon from the task file or a closed outline from
a DXF file (ezdxf: LWPOLYLINE and POLYLINE with their bulges' arcs, SPLINE, CIRCLE, ARC,
ELLIPSE and LINE, closed or chained end to end, on one layer; ``$INSUNITS`` honoured); an
SVG element is read by :mod:`shapecli.config.outline_svg`. Curves are flattened to chords
within ``OUTLINE_FLATTEN_REL`` of the layer's extent, from their exact geometry (ezdxf's
construction ellipse, the bulge's arc), not from Bézier approximations of it. Where a file
holds an outline with holes (a nut's bore), the outer outline is the object. Every problem
is an :class:`OutlineFileError` naming the file, the element and the reason.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.flatten import bulge_arc, chord_steps
from shapecli.geometry.polygon import signed_area, signed_distance

__all__ = [
    "OutlineFileError",
    "clean_polygon",
    "drop_repeats",
    "outer_outline",
    "point_text",
    "read_dxf",
]

# one unit in millimetres
MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}
_DXF_KINDS = ("LWPOLYLINE", "POLYLINE", "SPLINE", "CIRCLE", "ARC", "ELLIPSE", "LINE")


class OutlineFileError(ValueError):
    """An outline that cannot be read: ``file`` (as the task gives it), ``element`` (a
    layer, an entity, an id) and ``reason``."""

    def __init__(self, file: str, element: str, reason: str) -> None:
        super().__init__(f"{file}: {element}: {reason}" if file else f"{element}: {reason}")
        self.file, self.element, self.reason = file, element, reason


def point_text(p, unit: str = "") -> str:
    """A point as the messages print it: (x, y) to 6 digits, with its unit."""
    return f"({p[0]:.6g}, {p[1]:.6g}){' ' + unit if unit else ''}"


def drop_repeats(v: NDArray) -> NDArray[np.float64]:
    """A closed outline's vertices without those that repeat the one before (the last
    before the first too): within ``OUTLINE_DUPLICATE_REL`` of its extent, as where a
    closed polyline repeats its start or flattened curves meet."""
    v = np.asarray(v, dtype=float).reshape(-1, 2)
    extent = float(np.max(np.ptp(v, axis=0))) if len(v) else 0.0
    keep = np.linalg.norm(v - np.roll(v, 1, axis=0), axis=1) > tol.OUTLINE_DUPLICATE_REL * extent
    return v[keep] if keep.any() else v[:1]


def clean_polygon(v: NDArray, file: str, element: str, unit: str) -> NDArray[np.float64]:
    """A simple polygon from closed-outline vertices: repeated vertices (and the closing
    one) dropped; refused when degenerate or self-intersecting."""
    from shapely.geometry import Polygon
    from shapely.validation import explain_validity

    v = drop_repeats(v)
    extent = float(np.max(np.ptp(v, axis=0))) if len(v) else 0.0
    if len(v) < 3:
        raise OutlineFileError(file, element, f"{len(v)} distinct vertices; expected 3 or more")
    poly = Polygon(v)
    if abs(float(signed_area(v))) <= 1e-12 * extent**2:
        # on one line: no spread across the vertices' main direction (a crossing outline's
        # two lobes may cancel its signed area without being flat)
        across = np.linalg.svd(v - v.mean(axis=0), compute_uv=False)[-1]
        if across <= 1e-12 * extent * math.sqrt(len(v)):
            raise OutlineFileError(file, element, "zero area: its vertices lie on one line")
        if poly.is_valid:  # a sliver folded back on itself
            raise OutlineFileError(file, element, "zero area: its outline encloses nothing")
    if not poly.is_valid:
        why = explain_validity(poly)
        found = re.search(r"\[([-0-9.eE+]+)\s+([-0-9.eE+]+)\]", why)
        where = f" at {point_text((float(found[1]), float(found[2])), unit)}" if found else ""
        kind = why.split("[")[0].strip().lower() or "invalid"
        raise OutlineFileError(file, element, f"{kind}{where}; expected a simple outline")
    return v


def outer_outline(loops: list[NDArray], file: str, element: str) -> NDArray:
    """The outer outline of closed loops: the largest, the others inside it (holes)."""
    areas = [abs(float(signed_area(v))) for v in loops]
    k = int(np.argmax(areas))
    outer = loops[k]
    for j, v in enumerate(loops):
        if j != k and signed_distance(v[:1], outer)[0][0] > 0:
            raise OutlineFileError(
                file,
                element,
                f"{len(loops)} separate closed outlines; expected one (with holes inside "
                "it at most): put each object on its own layer or element",
            )
    return outer


def _chain(pieces: list[tuple[NDArray, str]], close: float, file: str, element: str):
    """Closed loops from open polylines joined end to end (either direction)."""
    loops = []
    pieces = list(pieces)
    while pieces:
        line, name = pieces.pop(0)
        while np.linalg.norm(line[-1] - line[0]) > close:
            for j, (other, _) in enumerate(pieces):
                if np.linalg.norm(other[0] - line[-1]) <= close:
                    line = np.concatenate([line, other[1:]])
                elif np.linalg.norm(other[-1] - line[-1]) <= close:
                    line = np.concatenate([line, other[::-1][1:]])
                else:
                    continue
                pieces.pop(j)
                break
            else:
                gap = float(np.linalg.norm(line[-1] - line[0]))
                raise OutlineFileError(
                    file,
                    f"{element}, {name}",
                    f"open path: it ends at {point_text(line[-1])}, {gap:.4g} from its start "
                    f"{point_text(line[0])}; expected a closed outline",
                )
        loops.append(drop_repeats(line[:-1]))  # its end is its start
    return loops


def _dxf_scale(doc, file: str, override: str | None) -> float:
    """Millimetres per drawing unit, from $INSUNITS (or ``override`` where it is 0)."""
    from ezdxf import units

    code = int(doc.header.get("$INSUNITS", 0))
    if code == 0:
        if override is None:
            raise OutlineFileError(
                file,
                "$INSUNITS",
                "the drawing declares no units ($INSUNITS = 0); give object.units (mm, cm, m "
                "or in)",
            )
        return MM[override]
    try:
        return float(units.conversion_factor(code, units.MM))
    except (KeyError, IndexError, TypeError, ValueError):
        raise OutlineFileError(
            file, "$INSUNITS", f"unknown units ($INSUNITS = {code}); expected a length unit"
        ) from None


def _ellipse_points(e, sagitta: float, tiny: float, refuse) -> NDArray:
    """A CIRCLE's, ARC's or ELLIPSE's points in the world's x, y: ezdxf's construction
    ellipse (the entity's exact curve, its OCS turned into the world's) at equal steps of
    its parameter, each chord within ``sagitta`` of it (|c''| is at most the major
    radius). Refused (``refuse(reason)``) where it is degenerate: a radius or minor axis of
    at most ``tiny``, or a zero span."""
    from ezdxf.math import ConstructionEllipse

    kind = e.dxftype()
    if kind == "ELLIPSE":
        major = float(np.linalg.norm(np.asarray(e.dxf.major_axis, dtype=float)))
        minor = major * float(e.dxf.ratio)
        if not minor > tiny:
            raise refuse(
                f"minor axis {minor:.4g} (major {major:.4g}, ratio {float(e.dxf.ratio):.4g}): "
                "a degenerate ellipse; expected one with an area"
            )
        ell = e.construction_tool()
    else:
        radius = float(e.dxf.radius)
        if not radius > tiny:
            raise refuse(f"radius {radius:.4g}: a zero-radius {kind.lower()}")
        angles = (0.0, 360.0) if kind == "CIRCLE" else (e.dxf.start_angle, e.dxf.end_angle)
        ell = ConstructionEllipse.from_arc(e.dxf.center, radius, e.dxf.extrusion, *angles)
        major = radius
    span = float(ell.param_span)
    if not span > 0:
        raise refuse("its start and end are one point: a zero-length arc")
    n = max(chord_steps(span, major, sagitta), math.ceil(8 * span / (2 * math.pi)))
    params = ell.start_param + span * np.arange(n + 1) / n
    return np.array([(v.x, v.y) for v in ell.vertices(params)], dtype=float)


def _bulged_points(ocs_xyb: NDArray, closed: bool, elevation: float, ocs, sagitta: float):
    """An LWPOLYLINE's or 2D POLYLINE's points in the world's x, y: its vertices (OCS x, y
    and bulge) joined by straight segments and bulges' arcs (within ``sagitta``), back to
    the first where it is closed."""
    from ezdxf.math import Vec3

    v = np.asarray(ocs_xyb, dtype=float)
    pairs = len(v) if closed else len(v) - 1
    out = [v[:1, :2]]
    for k in range(pairs):
        out.append(bulge_arc(v[k, :2], v[(k + 1) % len(v), :2], float(v[k, 2]), sagitta))
    pts = np.concatenate(out)
    world = ocs.points_to_wcs([Vec3(x, y, elevation) for x, y in pts])
    return np.array([(w.x, w.y) for w in world], dtype=float)


def _entity_points(e, sagitta: float, tiny: float, refuse) -> NDArray:
    """One outline entity's points in order (the world's x, y), its curves flattened to
    chords within ``sagitta`` of them."""
    kind = e.dxftype()
    if kind == "LINE":
        return np.array([e.dxf.start, e.dxf.end], dtype=float)[:, :2]
    if kind in ("CIRCLE", "ARC", "ELLIPSE"):
        return _ellipse_points(e, sagitta, tiny, refuse)
    if kind == "LWPOLYLINE":
        xyb = np.array(list(e.get_points("xyb")), dtype=float).reshape(-1, 3)
        return _bulged_points(xyb, bool(e.closed), float(e.dxf.elevation), e.ocs(), sagitta)
    if kind == "POLYLINE":
        if not (e.is_2d_polyline or e.is_3d_polyline):
            raise refuse("a polygon or polyface mesh; expected a 2D or 3D polyline")
        # a spline-fit polyline's frame (its control points, flag 16) is not on the curve
        verts = [v for v in e.vertices if not v.dxf.flags & 16]
        xyb = np.array(
            [
                (v.dxf.location.x, v.dxf.location.y, v.dxf.bulge if e.is_2d_polyline else 0.0)
                for v in verts
            ],
            dtype=float,
        ).reshape(-1, 3)
        if e.is_3d_polyline:  # its vertices are world points
            pts = xyb[:, :2]
            return np.concatenate([pts, pts[:1]]) if e.is_closed else pts
        elevation = float(e.dxf.elevation.z)
        return _bulged_points(xyb, bool(e.is_closed), elevation, e.ocs(), sagitta)
    # SPLINE: ezdxf's adaptive flattening of the B-spline itself to this distance
    return np.array([(v.x, v.y) for v in e.flattening(sagitta)], dtype=float)


def read_dxf(path: Path, shown: str, layer: str | None, units: str | None, task_units: str):
    """The closed outline on ``layer`` of a DXF file, in the task's units."""
    import ezdxf
    from ezdxf import bbox

    if not path.is_file():
        raise OutlineFileError(shown, "file", "no such file")
    try:
        doc = ezdxf.readfile(str(path))
    except OSError:  # ezdxf's word for a file that is no DXF too
        raise OutlineFileError(shown, "file", "not a DXF file, or not readable") from None
    except ezdxf.DXFError as e:
        raise OutlineFileError(shown, "file", f"not a DXF file ({e})") from None
    scale = _dxf_scale(doc, shown, units) / MM[task_units]
    element = f"layer {layer!r}" if layer else "modelspace"
    # a layer is the table's or any entity's (a drawing may leave a layer out of its table)
    layers = {lay.dxf.name for lay in doc.layers} | {e.dxf.layer for e in doc.modelspace()}
    if layer is not None and not any(name.lower() == layer.lower() for name in layers):
        names = ", ".join(sorted(layers))
        raise OutlineFileError(shown, element, f"no such layer; the drawing's layers: {names}")
    entities = [
        e
        for e in doc.modelspace()
        if e.dxftype() in _DXF_KINDS and (layer is None or e.dxf.layer.lower() == layer.lower())
    ]
    if not entities:
        raise OutlineFileError(
            shown, element, f"empty: no outline entities ({', '.join(_DXF_KINDS)}) on it"
        )
    box = bbox.extents(entities)
    extent = float(max(box.size.x, box.size.y))
    if not extent > 0:
        raise OutlineFileError(shown, element, "its entities have no extent")
    close = tol.OUTLINE_CLOSE_REL * extent
    sagitta = tol.OUTLINE_FLATTEN_REL * extent
    tiny = tol.OUTLINE_DUPLICATE_REL * extent
    loops, pieces = [], []
    for e in entities:
        name = f"{e.dxftype()} #{e.dxf.handle}"

        def refuse(reason: str, name: str = name) -> OutlineFileError:
            return OutlineFileError(shown, f"{element}, {name}", reason)

        pts = _entity_points(e, sagitta, tiny, refuse)
        if len(pts) < 2 or not float(np.max(np.ptp(pts, axis=0))) > tiny:
            raise refuse("of zero size (its points coincide); expected a line or curve")
        if np.linalg.norm(pts[-1] - pts[0]) <= close:
            loops.append(drop_repeats(pts[:-1]))
        else:
            pieces.append((pts, name))
    loops += _chain(pieces, close, shown, element)
    outer = outer_outline(loops, shown, element)
    return clean_polygon(outer * scale, shown, element, task_units)
