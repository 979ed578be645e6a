"""An outline target's outline from an SVG file: the element with the task's id, at its true
size (the root's width and height with their units, its viewBox and preserveAspectRatio, the
transforms of the element and its groups), y turned up.

The shapes read are ``<path>`` (every command, absolute and relative: lines, quadratic and
cubic Béziers, elliptical arcs), ``<polygon>``, a ``<polyline>`` that returns to its start,
``<rect>`` (with rounded corners: rx and ry as SVG 2 resolves them), ``<circle>`` and
``<ellipse>``; each is read as the path SVG 2 defines for it, and its curves are flattened to
chords within ``OUTLINE_FLATTEN_REL`` of the element's extent where it is drawn (each
curve's chord count from a bound on its second derivative, the transforms' largest stretch
included). Every problem is an :class:`~shapecli.config.outline_files.OutlineFileError`
naming the file, the element and the reason.
"""

from __future__ import annotations

import math
import re
from itertools import pairwise
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.config.outline_files import (
    MM,
    OutlineFileError,
    clean_polygon,
    drop_repeats,
    outer_outline,
    point_text,
)
from shapecli.geometry.flatten import bezier_steps, chord_steps

__all__ = ["read_svg", "svg_viewport"]

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
# one unit in millimetres (CSS: 96 px to the inch); "m" too, though CSS has none
_SVG_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "pt": 25.4 / 72, "pc": 25.4 / 6}
_SVG_MM["px"] = 25.4 / 96
# a length inside the drawing: user units (px) per unit
_USER = {"": 1.0, **{unit: mm / _SVG_MM["px"] for unit, mm in _SVG_MM.items()}}
_TRANSFORM_ARGS = {
    "matrix": (6,),
    "translate": (1, 2),
    "scale": (1, 2),
    "rotate": (1, 3),
    "skewX": (1,),
    "skewY": (1,),
}
_SHAPES = ("path", "polygon", "polyline", "rect", "circle", "ellipse")


def _length(text: str | None, file: str, what: str) -> float:
    """The drawing's width or height with its unit, in millimetres."""
    found = re.fullmatch(rf"\s*({_NUMBER.pattern})\s*([a-z%]*)\s*", text or "")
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


def _numbers(text: str, refuse, what: str) -> list[float]:
    """The numbers of a list attribute (points, viewBox, a transform's arguments),
    separated by spaces or commas (or by nothing before a sign or point, as SVG allows)."""
    found, at = [], 0
    for m in _NUMBER.finditer(text):
        if text[at : m.start()].strip(" \t\r\n,"):
            break
        found.append(float(m[0]))
        at = m.end()
    else:
        if not text[at:].strip(" \t\r\n,"):
            return found
    raise refuse(f"{what} {text!r}: expected numbers separated by spaces or commas")


def _user_length(element, name: str, refuse, default: float | None) -> float | None:
    """A length attribute in user units (a bare number, or with a unit: 1 mm is 96 / 25.4
    user units); ``default`` where it is missing or ``auto``."""
    text = element.get(name)
    if text is None or text.strip() == "auto":
        return default
    found = re.fullmatch(rf"\s*({_NUMBER.pattern})\s*([a-zA-Z%]*)\s*", text)
    if found is None or found[2] not in _USER:
        why = "a share of the viewport, not read" if found and found[2] == "%" else "not read"
        raise refuse(
            f"{name}={text!r}: {why}; expected a number (user units) or a length in mm, cm, "
            "in, pt, pc or px"
        )
    return float(found[1]) * _USER[found[2]]


def _transform(text: str | None, refuse) -> NDArray:
    """An SVG transform attribute as a 3x3 matrix (the list's first transform outermost)."""
    m = np.eye(3)
    text = text or ""
    at = 0
    for found in re.finditer(r"([A-Za-z]+)\s*\(([^)]*)\)", text):
        name = found[1]
        if text[at : found.start()].strip(" \t\r\n,") or name not in _TRANSFORM_ARGS:
            raise refuse(
                f"transform {text!r}: expected matrix, translate, scale, rotate, skewX, skewY"
            )
        at = found.end()
        a = _numbers(found[2], refuse, f"transform {name}")
        if len(a) not in _TRANSFORM_ARGS[name]:
            counts = " or ".join(str(k) for k in _TRANSFORM_ARGS[name])
            raise refuse(f"transform {found[0]!r}: {len(a)} numbers; expected {counts}")
        t = np.eye(3)
        if name == "matrix":
            t[:2] = np.array(a).reshape(3, 2).T
        elif name == "translate":
            t[:2, 2] = [a[0], a[1] if len(a) > 1 else 0.0]
        elif name == "scale":
            t[0, 0], t[1, 1] = a[0], a[1] if len(a) > 1 else a[0]
        elif name == "rotate":
            c, s = math.cos(math.radians(a[0])), math.sin(math.radians(a[0]))
            t[:2, :2] = [[c, -s], [s, c]]
            if len(a) == 3:  # about (cx, cy): translate(cx, cy) rotate(a) translate(-cx, -cy)
                t[:2, 2] = np.array(a[1:]) - t[:2, :2] @ np.array(a[1:])
        else:
            k = math.tan(math.radians(a[0]))
            t[0 if name == "skewX" else 1, 1 if name == "skewX" else 0] = k
        m = m @ t
    if text[at:].strip(" \t\r\n,"):
        raise refuse(f"transform {text!r}: expected matrix, translate, scale, rotate, skewX, skewY")
    return m


def svg_viewport(root, file: str) -> NDArray[np.float64]:
    """The 3x3 matrix from the root's user units to millimetres, y turned up: the viewBox
    fitted into width x height as preserveAspectRatio says (default xMidYMid meet: one
    scale, centred), its origin the viewport's top left; without a viewBox a user unit is
    a CSS pixel."""
    width = _length(root.get("width"), file, "width")
    height = _length(root.get("height"), file, "height")
    px = _SVG_MM["px"]
    view = root.get("viewBox")
    if view is None:
        return np.array([[px, 0.0, 0.0], [0.0, -px, 0.0], [0.0, 0.0, 1.0]])

    def refuse(reason: str) -> OutlineFileError:
        return OutlineFileError(file, "<svg> viewBox", reason)

    box = _numbers(view, refuse, "viewBox")
    if len(box) != 4 or not (box[2] > 0 and box[3] > 0):
        raise refuse(f"{view!r}: expected min-x min-y width height, width and height > 0")
    ox, oy, vw, vh = box
    sx, sy, tx, ty = width / vw, height / vh, 0.0, 0.0
    words = (root.get("preserveAspectRatio") or "xMidYMid meet").split()
    words = words[1:] if words[:1] == ["defer"] else words
    align = re.fullmatch(r"x(Min|Mid|Max)Y(Min|Mid|Max)", words[0]) if words else None
    if (
        not words
        or len(words) > 2
        or (words[0] != "none" and align is None)
        or words[1:] not in ([], ["meet"], ["slice"])
    ):
        raise OutlineFileError(
            file,
            "<svg> preserveAspectRatio",
            f"{root.get('preserveAspectRatio')!r}: expected none or xMinYMin ... xMaxYMax, "
            "then meet or slice",
        )
    if align is not None:
        share = {"Min": 0.0, "Mid": 0.5, "Max": 1.0}
        sx = sy = (max if words[1:] == ["slice"] else min)(sx, sy)
        tx, ty = share[align[1]] * (width - vw * sx), share[align[2]] * (height - vh * sy)
    return np.array([[sx, 0.0, tx - ox * sx], [0.0, -sy, -(ty - oy * sy)], [0.0, 0.0, 1.0]])


def _ellipse_arcs(c: complex, rx: float, ry: float) -> list:
    """The closed path SVG 2 defines for a circle or ellipse: four quarter arcs from
    (cx + rx, cy), clockwise on the screen."""
    from svg.path import Arc, Close, Move

    r = complex(rx, ry)
    at = [c + rx, c + 1j * ry, c - rx, c - 1j * ry, c + rx]
    arcs = [Arc(at[k], r, 0.0, False, True, at[k + 1]) for k in range(4)]
    return [Move(at[0]), *arcs, Close(at[4], at[0])]


def _rect(element, refuse) -> list:
    """A rect's path (SVG 2): rx and ry each the other where one is missing (or auto),
    each at most half the side; four quarter arcs where both are over 0."""
    from svg.path import Arc, Close, Line, Move

    x, y = _user_length(element, "x", refuse, 0.0), _user_length(element, "y", refuse, 0.0)
    w, h = _user_length(element, "width", refuse, 0.0), _user_length(element, "height", refuse, 0.0)
    if not (w > 0 and h > 0):
        raise refuse(f"width {w:g}, height {h:g}: a degenerate rect; expected both over 0")
    rx, ry = _user_length(element, "rx", refuse, None), _user_length(element, "ry", refuse, None)
    rx, ry = (rx if rx is not None else ry), (ry if ry is not None else rx)
    rx, ry = rx or 0.0, ry or 0.0
    if rx < 0 or ry < 0:
        raise refuse(f"rx {rx:g}, ry {ry:g}: a negative corner radius; expected 0 or more")
    rx, ry = min(rx, w / 2), min(ry, h / 2)
    p = complex(x, y)
    if rx == 0 or ry == 0:
        corners = [p, p + w, p + w + 1j * h, p + 1j * h]
        return [Move(p), *(Line(a, b) for a, b in pairwise(corners)), Close(corners[-1], p)]
    r = complex(rx, ry)
    ends = [  # each side's start and end, clockwise on the screen from the top side
        (p + rx, p + w - rx),
        (p + w + 1j * ry, p + w + 1j * (h - ry)),
        (p + w - rx + 1j * h, p + rx + 1j * h),
        (p + 1j * (h - ry), p + 1j * ry),
    ]
    out = [Move(ends[0][0])]
    for k, (a, b) in enumerate(ends):
        out += [Line(a, b), Arc(b, r, 0.0, False, True, ends[(k + 1) % 4][0])]
    return [*out, Close(ends[0][0], ends[0][0])]


def _points(element, tag: str, refuse) -> list:
    """A polygon's (closed) or polyline's (open) path of straight segments."""
    from svg.path import Close, Line, Move

    nums = _numbers(element.get("points") or "", refuse, "points")
    if len(nums) % 2:
        raise refuse(f"points: {len(nums)} numbers; expected x, y pairs")
    pts = [complex(a, b) for a, b in zip(nums[::2], nums[1::2], strict=True)]
    if not pts:
        raise refuse("points: none; expected three or more")
    out = [Move(pts[0]), *(Line(a, b) for a, b in pairwise(pts))]
    return [*out, Close(pts[-1], pts[0])] if tag == "polygon" else out


def _segments(element, tag: str, refuse) -> list:
    """The element's path segments (svg.path's, in its user units)."""
    from svg.path import parse_path

    if tag == "path":
        try:
            return list(parse_path(element.get("d") or ""))
        except (ValueError, IndexError, KeyError) as e:  # a negative arc radius too
            raise refuse(f"d: cannot be read as path data ({e})") from None
    if tag in ("polygon", "polyline"):
        return _points(element, tag, refuse)
    if tag == "rect":
        return _rect(element, refuse)
    cx, cy = _user_length(element, "cx", refuse, 0.0), _user_length(element, "cy", refuse, 0.0)
    if tag == "circle":
        rx = ry = _user_length(element, "r", refuse, 0.0)
    else:  # SVG 2: a missing (or auto) radius is the other one
        rx, ry = (
            _user_length(element, "rx", refuse, None),
            _user_length(element, "ry", refuse, None),
        )
        rx, ry = (rx if rx is not None else ry) or 0.0, (ry if ry is not None else rx) or 0.0
    if not (rx > 0 and ry > 0):
        what = f"r {rx:g}" if tag == "circle" else f"rx {rx:g}, ry {ry:g}"
        raise refuse(f"{what}: a zero-radius {tag} (it draws nothing); expected a radius over 0")
    return _ellipse_arcs(complex(cx, cy), rx, ry)


def _segment_points(seg, sagitta: float) -> list[complex]:
    """The points after a segment's start up to its end: its chords within ``sagitta`` of
    it (one for a line or a degenerate arc)."""
    from svg.path import Arc, CubicBezier, QuadraticBezier

    def xy(z):
        return (z.real, z.imag)

    if isinstance(seg, QuadraticBezier):
        n = bezier_steps([xy(seg.start), xy(seg.control), xy(seg.end)], sagitta)
    elif isinstance(seg, CubicBezier):
        n = bezier_steps([xy(seg.start), xy(seg.control1), xy(seg.control2), xy(seg.end)], sagitta)
    elif isinstance(seg, Arc) and seg.start != seg.end and seg.radius.real and seg.radius.imag:
        r = max(abs(seg.radius.real), abs(seg.radius.imag)) * seg.radius_scale
        n = chord_steps(math.radians(seg.delta), r, sagitta)
    else:  # a line, a close, an arc SVG draws as a line
        return [seg.end]
    return [seg.point(k / n) for k in range(1, n)] + [seg.end]


def _subpaths(segments: list, sagitta: float) -> list[tuple[NDArray, bool]]:
    """Each subpath's points (user units) and whether it is closed (ends with z)."""
    from svg.path import Close, Move

    out: list[tuple[list[complex], bool]] = []
    for seg in segments:
        if isinstance(seg, Move):
            out.append(([seg.end], False))
            continue
        if not out or out[-1][1]:  # drawn on after a z: a new subpath from where it ends
            out.append(([seg.start], False))
        pts = out[-1][0]
        pts += _segment_points(seg, sagitta)
        out[-1] = (pts, isinstance(seg, Close))
    return [(np.array([(z.real, z.imag) for z in pts]), closed) for pts, closed in out]


def _apply(matrix: NDArray, pts: NDArray) -> NDArray:
    return pts @ matrix[:2, :2].T + matrix[:2, 2]


def _placed(root, found, parents, file: str) -> NDArray:
    """The matrix from the element's user units to the root's: its own and its groups'
    transforms. Refused inside a nested <svg> (its own viewport is not read)."""
    matrix, node = np.eye(3), found
    while node is not None and node is not root:
        tag = node.tag.rsplit("}", 1)[-1]
        label = f"<{tag} id={node.get('id')!r}>" if node.get("id") else f"<{tag}>"
        if tag == "svg":
            raise OutlineFileError(
                file,
                label,
                "a nested <svg> viewport, not read; expected the element in the "
                "root's coordinates (inside groups)",
            )

        def refuse(reason: str, label: str = label) -> OutlineFileError:
            return OutlineFileError(file, label, reason)

        matrix = _transform(node.get("transform"), refuse) @ matrix
        node = parents.get(node)
    return matrix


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
    viewport = svg_viewport(root, shown)
    found = next((e for e in root.iter() if e.get("id") == ident), None)
    if found is None:
        ids = [e.get("id") for e in root.iter() if e.get("id")]
        listed = ", ".join(ids[:12]) + (" ..." if len(ids) > 12 else "") if ids else "none"
        raise OutlineFileError(
            shown, f"id {ident!r}", f"no element with this id; the file's ids: {listed}"
        )
    tag = found.tag.rsplit("}", 1)[-1]
    label = f"<{tag} id={ident!r}>"

    def refuse(reason: str) -> OutlineFileError:
        return OutlineFileError(shown, label, reason)

    if tag not in _SHAPES:
        raise refuse(f"a <{tag}>; expected a {', '.join(_SHAPES[:-1])} or {_SHAPES[-1]}")
    parents = {child: parent for parent in root.iter() for child in parent}
    matrix = viewport @ _placed(root, found, parents, shown)  # user units to mm, y up
    segments = _segments(found, tag, refuse)
    coarse = np.array(
        [(z.real, z.imag) for s in segments for z in map(s.point, np.linspace(0, 1, 9))]
    )
    if not len(coarse):
        raise refuse("an empty path")
    extent = float(np.max(np.ptp(_apply(matrix, coarse), axis=0)))
    stretch = float(np.linalg.norm(matrix[:2, :2], 2))  # its largest, mm per user unit
    if not (extent > 0 and stretch > 0):
        raise refuse("no extent where it is drawn: a degenerate shape or transform")
    loops = []
    for pts, closed in _subpaths(segments, tol.OUTLINE_FLATTEN_REL * extent / stretch):
        if len(pts) < 2:  # a bare move draws nothing
            continue
        mm = _apply(matrix, pts)
        gap = float(np.linalg.norm(mm[-1] - mm[0]))
        if not closed and gap > tol.OUTLINE_CLOSE_REL * extent:
            hint = "end it with z" if tag == "path" else "end it at its first point"
            raise refuse(
                f"open path: it ends at {point_text(mm[-1], 'mm')}, {gap:.4g} mm from its start; "
                f"expected a closed outline ({hint})"
            )
        mm = mm[:-1] if gap <= tol.OUTLINE_CLOSE_REL * extent else mm  # its end is its start
        loops.append(drop_repeats(mm / MM[task_units]))
    if not loops:
        raise refuse("an empty path")
    return clean_polygon(outer_outline(loops, shown, label), shown, label, task_units)
