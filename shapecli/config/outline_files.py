"""An outline target's outline, read: a polygon from the task file, a closed outline from a
DXF file (ezdxf: LWPOLYLINE, POLYLINE, SPLINE, CIRCLE, ARC, ELLIPSE and LINE, closed or
chained end to end, on one layer; ``$INSUNITS`` honoured) or an SVG element by id (its true
size from the root's width and height units). Curves are flattened to chords
(``OUTLINE_FLATTEN_REL``). Where a file holds an outline with holes (a nut's bore), the
outer outline is the object. Every problem is an :class:`OutlineFileError` naming the file,
the element and the reason.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.polygon import signed_area, signed_distance

__all__ = ["OutlineFileError", "clean_polygon", "read_dxf", "read_svg"]

# one unit in millimetres
MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}
_SVG_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "pt": 25.4 / 72, "pc": 25.4 / 6}
_SVG_MM["px"] = 25.4 / 96  # CSS: 96 px to the inch
_DXF_KINDS = ("LWPOLYLINE", "POLYLINE", "SPLINE", "CIRCLE", "ARC", "ELLIPSE", "LINE")


class OutlineFileError(ValueError):
    """An outline that cannot be read: ``file`` (as the task gives it), ``element`` (a
    layer, an entity, an id) and ``reason``."""

    def __init__(self, file: str, element: str, reason: str) -> None:
        super().__init__(f"{file}: {element}: {reason}" if file else f"{element}: {reason}")
        self.file, self.element, self.reason = file, element, reason


def _fmt(p, unit: str = "") -> str:
    return f"({p[0]:.6g}, {p[1]:.6g}){' ' + unit if unit else ''}"


def clean_polygon(v: NDArray, file: str, element: str, unit: str) -> NDArray[np.float64]:
    """A simple polygon from closed-outline vertices: repeated vertices (and the closing
    one) dropped; refused when degenerate or self-intersecting."""
    from shapely.geometry import Polygon
    from shapely.validation import explain_validity

    v = np.asarray(v, dtype=float)
    extent = float(np.max(np.ptp(v, axis=0))) if len(v) else 0.0
    keep = np.linalg.norm(v - np.roll(v, 1, axis=0), axis=1) > tol.OUTLINE_DUPLICATE_REL * extent
    v = v[keep] if keep.any() else v[:1]
    if len(v) < 3:
        raise OutlineFileError(file, element, f"{len(v)} distinct vertices; expected 3 or more")
    if abs(float(signed_area(v))) <= 1e-12 * extent**2:
        raise OutlineFileError(file, element, "zero area: its vertices lie on one line")
    poly = Polygon(v)
    if not poly.is_valid:
        why = explain_validity(poly)
        found = re.search(r"\[([-0-9.eE+]+)\s+([-0-9.eE+]+)\]", why)
        where = f" at {_fmt((float(found[1]), float(found[2])), unit)}" if found else ""
        kind = why.split("[")[0].strip().lower() or "invalid"
        raise OutlineFileError(file, element, f"{kind}{where}; expected a simple outline")
    return v


def _outer(loops: list[NDArray], file: str, element: str) -> NDArray:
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
                    f"open path: it ends at {_fmt(line[-1])}, {gap:.4g} from its start "
                    f"{_fmt(line[0])}; expected a closed outline",
                )
        loops.append(line[:-1])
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


def read_dxf(path: Path, shown: str, layer: str | None, units: str | None, task_units: str):
    """The closed outline on ``layer`` of a DXF file, in the task's units."""
    import ezdxf
    from ezdxf import bbox
    from ezdxf import path as dxf_path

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
    if layer is not None and not any(lay.dxf.name.lower() == layer.lower() for lay in doc.layers):
        names = ", ".join(sorted(lay.dxf.name for lay in doc.layers))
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
    loops, pieces = [], []
    for e in entities:
        pts = [
            (v.x, v.y) for v in dxf_path.make_path(e).flattening(tol.OUTLINE_FLATTEN_REL * extent)
        ]
        pts = np.asarray(pts, dtype=float)
        name = f"{e.dxftype()} #{e.dxf.handle}"
        closed = e.dxftype() == "CIRCLE" or bool(getattr(e, "closed", False))
        closed = closed or (e.dxftype() == "POLYLINE" and e.is_closed)
        if len(pts) >= 2 and (closed or np.linalg.norm(pts[-1] - pts[0]) <= close):
            loops.append(pts[:-1] if np.linalg.norm(pts[-1] - pts[0]) <= close else pts)
        elif len(pts) >= 2:
            pieces.append((pts, name))
    loops += _chain(pieces, close, shown, element)
    outer = _outer(loops, shown, element)
    return clean_polygon(outer * scale, shown, element, task_units)


def _length(text: str | None, file: str, what: str) -> float:
    """An SVG length with its unit, in millimetres."""
    found = re.fullmatch(
        r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-z%]*)\s*", text or ""
    )
    if text is None or found is None:
        raise OutlineFileError(
            file, f"<svg> {what}", "missing; expected the drawing's size with units, like 100mm"
        )
    unit = found[2]
    if not unit:
        raise OutlineFileError(
            file,
            f"<svg> {what}",
            f"{text!r} has no units, so the drawing has no true size; expected units "
            "(mm, cm, in, pt, pc, px)",
        )
    if unit not in _SVG_MM:
        raise OutlineFileError(
            file, f"<svg> {what}", f"unknown units {unit!r}; expected mm, cm, m, in, pt, pc, px"
        )
    return float(found[1]) * _SVG_MM[unit]


def _transform(text: str | None) -> NDArray:
    """An SVG transform attribute as a 3x3 matrix."""
    m = np.eye(3)
    for name, args in re.findall(r"(\w+)\s*\(([^)]*)\)", text or ""):
        a = [float(x) for x in re.split(r"[\s,]+", args.strip()) if x]
        t = np.eye(3)
        if name == "matrix":
            t[:2] = np.array(a).reshape(3, 2).T
        elif name == "translate":
            t[:2, 2] = [a[0], a[1] if len(a) > 1 else 0.0]
        elif name == "scale":
            t[0, 0], t[1, 1] = a[0], a[1] if len(a) > 1 else a[0]
        elif name == "rotate":
            c, s = math.cos(math.radians(a[0])), math.sin(math.radians(a[0]))
            r = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
            if len(a) == 3:
                r = (
                    _transform(f"translate({a[1]},{a[2]})")
                    @ r
                    @ _transform(f"translate({-a[1]},{-a[2]})")
                )
            t = r
        elif name in ("skewX", "skewY"):
            k = math.tan(math.radians(a[0]))
            t[0 if name == "skewX" else 1, 1 if name == "skewX" else 0] = k
        m = m @ t
    return m


# curves of radius at least half the outline's extent e: chords of k e have a sagitta of at
# most OUTLINE_FLATTEN_REL x e
_CHORD = math.sqrt(4 * tol.OUTLINE_FLATTEN_REL)


def _svg_loops(element, tag: str, file: str, label: str):
    """Closed loops (user units) of one SVG shape element."""
    from svg.path import Close, Line, Move, parse_path

    get = element.get
    if tag in ("polygon", "polyline"):
        nums = [float(x) for x in re.split(r"[\s,]+", (get("points") or "").strip()) if x]
        pts = np.array(nums[: len(nums) // 2 * 2]).reshape(-1, 2)
        gap = np.linalg.norm(pts[-1] - pts[0]) if len(pts) >= 2 else math.inf
        if tag == "polyline" and gap > tol.OUTLINE_CLOSE_REL * float(np.max(np.ptp(pts, 0))):
            raise OutlineFileError(file, label, "open path: a polyline that does not close")
        return [pts]
    if tag == "rect":
        x, y = float(get("x", 0)), float(get("y", 0))
        w, h = float(get("width", 0)), float(get("height", 0))
        return [np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]])]
    if tag in ("circle", "ellipse"):
        cx, cy = float(get("cx", 0)), float(get("cy", 0))
        rx = float(get("r") or get("rx") or 0)
        ry = float(get("r") or get("ry") or 0)
        n = max(16, math.ceil(2 * math.pi * max(rx, ry) / (_CHORD * 2 * min(rx, ry))))
        a = np.linspace(0, 2 * math.pi, n, endpoint=False)
        return [np.stack([cx + rx * np.cos(a), cy + ry * np.sin(a)], 1)]
    if tag != "path":
        raise OutlineFileError(
            file, label, f"a <{tag}>; expected a path, polygon, rect, circle or ellipse"
        )
    segments = list(parse_path(get("d") or ""))
    coarse = np.array([(p.real, p.imag) for g in segments for p in (g.start, g.end)] or [(0, 0)])
    extent = float(np.max(np.ptp(coarse, axis=0)))
    chord = _CHORD * extent
    loops, current, closed = [], [], False

    def finish():
        if not current:
            return
        pts = np.array(current)
        if not closed and np.linalg.norm(pts[-1] - pts[0]) > tol.OUTLINE_CLOSE_REL * extent:
            raise OutlineFileError(
                file,
                label,
                f"open path: it ends at {_fmt(pts[-1])}, "
                f"{float(np.linalg.norm(pts[-1] - pts[0])):.4g} from its start; expected a "
                "closed outline (end it with z)",
            )
        loops.append(pts)

    for seg in segments:
        if isinstance(seg, Move):
            finish()
            current, closed = [(seg.start.real, seg.start.imag)], False
            continue
        if isinstance(seg, Close):
            closed = True
            continue
        if isinstance(seg, Line):
            ts = np.array([1.0])
        else:
            n = max(4, math.ceil(seg.length(error=1e-6) / max(chord, 1e-300)))
            ts = np.linspace(0.0, 1.0, n + 1)[1:]
        current += [(seg.point(t).real, seg.point(t).imag) for t in ts]
    finish()
    if not loops:
        raise OutlineFileError(file, label, "an empty path")
    return loops


def read_svg(path: Path, shown: str, ident: str, task_units: str):
    """The closed outline of the element ``ident`` of an SVG file, in the task's units
    (y turned up)."""
    import xml.etree.ElementTree as ET

    if not path.is_file():
        raise OutlineFileError(shown, "file", "no such file")
    try:
        root = ET.parse(path).getroot()
    except OSError:
        raise OutlineFileError(shown, "file", "no such file or not readable") from None
    except ET.ParseError as e:
        raise OutlineFileError(shown, "file", f"not an SVG file ({e})") from None
    if root.tag.rsplit("}", 1)[-1] != "svg":
        raise OutlineFileError(shown, "file", f"not an SVG file (its root is <{root.tag}>)")
    width, height = (
        _length(root.get("width"), shown, "width"),
        _length(root.get("height"), shown, "height"),
    )
    box = [float(x) for x in re.split(r"[\s,]+", (root.get("viewBox") or "").strip()) if x]
    if len(box) == 4 and box[2] > 0 and box[3] > 0:
        ox, oy, sx, sy = box[0], box[1], width / box[2], height / box[3]
    else:
        ox, oy, sx, sy = 0.0, 0.0, _SVG_MM["px"], _SVG_MM["px"]
    parents = {child: parent for parent in root.iter() for child in parent}
    found = next((e for e in root.iter() if e.get("id") == ident), None)
    if found is None:
        ids = [e.get("id") for e in root.iter() if e.get("id")]
        listed = ", ".join(ids[:12]) + (" ..." if len(ids) > 12 else "") if ids else "none"
        raise OutlineFileError(
            shown, f"id {ident!r}", f"no element with this id; the file's ids: {listed}"
        )
    tag = found.tag.rsplit("}", 1)[-1]
    label = f"<{tag} id={ident!r}>"
    matrix, node = np.eye(3), found
    while node is not None:
        matrix = _transform(node.get("transform")) @ matrix
        node = parents.get(node)
    loops = _svg_loops(found, tag, shown, label)
    out = []
    for pts in loops:
        xy = (matrix[:2, :2] @ pts.T).T + matrix[:2, 2]
        mm = np.stack([(xy[:, 0] - ox) * sx, -(xy[:, 1] - oy) * sy], 1)
        out.append(mm / MM[task_units])
    return clean_polygon(_outer(out, shown, label), shown, label, task_units)
