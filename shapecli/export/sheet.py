"""A drawing sheet as the SVG and DXF writers draw it (:mod:`shapecli.export.sheet_svg`,
:mod:`shapecli.export.sheet_dxf`): views placed on the sheet, texts (titles, labels with
their leaders, notes) and linear dimensions, all in the sheet's own unit with y up, so that
both files carry the same content at the same places.

A view holds its geometry in its own 2D coordinates (the finger's (x, z), (y, z) or (x, y));
``offset`` moves it onto the sheet. A dimension measures the distance between two points
along a direction (``along``): horizontal, vertical or along the points themselves (aligned),
with its dimension line through ``base``; its extension lines start ``EXT_OFFSET`` arrow
sizes off the points and run ``EXT_BEYOND`` past the dimension line (the DXF's DIMEXO and
DIMEXE).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from shapecli.export.labels import Occupancy, Placed, place, text_box

__all__ = ["Dimension", "Sheet", "Text", "View", "dimension_value", "fmt_number", "mark_segments"]

# extension lines: their gap from the measured point and their run past the dimension line,
# in arrow sizes; an arrow's width over its length
EXT_OFFSET = 0.5
EXT_BEYOND = 0.8
ARROW_WIDTH = 0.35


def fmt_number(value: float, decimals: int) -> str:
    """``value`` rounded to ``decimals``, trailing zeros dropped (the DXF's DIMZIN 8)."""
    text = f"{value:.{decimals}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


@dataclass
class View:
    """One view: its polygons, polylines and marks in its own 2D coordinates."""

    name: str
    title: str
    polygons: list = field(default_factory=list)
    lines: list = field(default_factory=list)  # (id, label, (n, 2))
    marks: list = field(default_factory=list)  # (id, label, (2,))
    offset: NDArray = field(default_factory=lambda: np.zeros(2))
    height: float | None = None  # a section's z

    def points(self) -> NDArray:
        marks = [np.asarray(at, dtype=float)[None] for _, _, at in self.marks]
        return np.concatenate([*self.polygons, *(p for _, _, p in self.lines), *marks])

    def bounds(self) -> tuple[NDArray, NDArray]:
        pts = self.points()
        return pts.min(axis=0), pts.max(axis=0)


@dataclass
class Text:
    """A text on the sheet: ``role`` is title, note, label or dimension."""

    id: str
    text: str
    size: float
    role: str
    placed: Placed


@dataclass
class Dimension:
    """The distance from ``p1`` to ``p2`` along ``along`` (a unit vector), drawn with its
    dimension line through ``base``; ``aligned``: ``along`` is p1 -> p2 itself."""

    id: str
    p1: NDArray
    p2: NDArray
    along: NDArray
    base: NDArray
    aligned: bool = False
    text: Text | None = None

    @property
    def across(self) -> NDArray:
        return np.array([-self.along[1], self.along[0]])

    @property
    def value(self) -> float:
        return dimension_value(self.p1, self.p2, self.along)

    def ends(self) -> tuple[NDArray, NDArray]:
        """The dimension line's ends (the arrows' tips)."""
        n = self.across
        return tuple(p + float((self.base - p) @ n) * n for p in (self.p1, self.p2))

    def parts(self, arrow: float) -> tuple[NDArray, NDArray]:
        """(lines (k, 2, 2): the extension lines, the dimension line and, for a short one,
        the arrows' tails; arrowheads (2, 3, 2): each tip and its two back corners)."""
        n, u = self.across, self.along
        q1, q2 = self.ends()
        lines = []
        for p, q in ((self.p1, q1), (self.p2, q2)):
            d = q - p
            run = float(np.linalg.norm(d))
            if run > EXT_OFFSET * arrow:
                side = d / run
                lines.append([p + EXT_OFFSET * arrow * side, q + EXT_BEYOND * arrow * side])
        span = float((q2 - q1) @ u)
        sign = 1.0 if span >= 0 else -1.0
        inside = abs(span) > 3.0 * arrow
        heads = []
        # arrows inside, pointing out to the ends; or outside, pointing in, with tails
        for q, out_dir in ((q1, -sign * u), (q2, sign * u)):
            tip_dir = out_dir if inside else -out_dir
            back = q - tip_dir * arrow
            heads.append(
                [q, back + 0.5 * ARROW_WIDTH * arrow * n, back - 0.5 * ARROW_WIDTH * arrow * n]
            )
            if not inside:
                lines.append([q, q + out_dir * 2.0 * arrow])
        lines.append([q1, q2])
        return np.asarray(lines, dtype=float), np.asarray(heads, dtype=float)

    def segments(self, arrow: float) -> NDArray:
        """Every line drawn, the arrowheads' sides included, (k, 2, 2)."""
        lines, heads = self.parts(arrow)
        sides = np.stack([heads, np.roll(heads, -1, axis=1)], axis=2).reshape(-1, 2, 2)
        return np.concatenate([lines, sides])

    def shift(self, by: NDArray) -> None:
        self.p1, self.p2, self.base = self.p1 + by, self.p2 + by, self.base + by


def dimension_value(p1, p2, along) -> float:
    return abs(float((np.asarray(p2) - np.asarray(p1)) @ np.asarray(along)))


@dataclass
class Sheet:
    """Everything drawn, in ``units`` (y up, the lower left corner at 0); ``size`` (w, h)."""

    units: str
    views: list
    texts: list = field(default_factory=list)
    dimensions: list = field(default_factory=list)
    size: tuple = (0.0, 0.0)
    stroke: float = 0.0
    arrow: float = 0.0
    decimals: int = 3
    notes_pitch: float = 0.0

    def add_text(self, id_: str, text: str, size: float, role: str, placed: Placed) -> Text:
        item = Text(id_, text, size, role, placed)
        self.texts.append(item)
        return item

    def drawn_segments(self) -> NDArray:
        """Every line of the views and dimensions on the sheet, (k, 2, 2)."""
        out = []
        for v in self.views:
            for poly in v.polygons:
                p = poly + v.offset
                out.append(np.stack([p, np.roll(p, -1, axis=0)], axis=1))
            for _, _, pts in v.lines:
                p = pts + v.offset
                out.append(np.stack([p[:-1], p[1:]], axis=1))
            for _, _, at in v.marks:
                out.append(mark_segments(np.asarray(at) + v.offset, self.mark_size))
        out += [d.segments(self.arrow) for d in self.dimensions]
        return np.concatenate(out) if out else np.empty((0, 2, 2))

    @property
    def mark_size(self) -> float:
        return 4.0 * self.stroke

    def occupancy(self, pad: float) -> Occupancy:
        occ = Occupancy(pad)
        occ.add_segments(self.drawn_segments())
        for t in self.texts:
            occ.take(t.placed)
        return occ

    def place_dimension_text(self, dim: Dimension, occ: Occupancy, size: float) -> None:
        """The measurement's text beside its dimension line: along it (middle first), then
        past its ends, on either side."""
        text = fmt_number(dim.value, self.decimals)
        box = text_box(text, size, 0.0, 0.0)
        half = 0.5 * np.array([box[2] - box[0], box[3] - box[1]])
        q1, q2 = dim.ends()
        n, u = dim.across, dim.along
        if float((q2 - q1) @ u) < 0:
            u = -u
        span = float(np.linalg.norm(q2 - q1))
        off_n = occ.pad + 0.4 * size + abs(n) @ half
        off_u = occ.pad + 2.5 * self.arrow + abs(u) @ half
        spots = []
        for t in (0.5, 0.35, 0.65, 0.2, 0.8):
            for s in (1.0, -1.0):
                spots.append(q1 + t * (q2 - q1) + s * off_n * n)
        for end, sign in ((q2, 1.0), (q1, -1.0)):
            spots.append(end + sign * off_u * u)
            for s in (1.0, -1.0):
                spots.append(end + sign * off_u * u + s * off_n * n)
        if span < 4.0 * (abs(u) @ half) + 6.0 * self.arrow:  # short: the text outside
            spots = spots[10:] + spots[:10]
        centre = 0.5 * (q1 + q2)
        placed = place(occ, text, size, centre, centres=spots, align="middle")
        dim.text = Text(f"dim-{dim.id}", text, size, "dimension", placed)

    def finish(self, margin: float) -> None:
        """Move everything so that the lower left corner of all of it is ``margin`` from
        the sheet's corner, and size the sheet to hold it all with that margin."""
        pts = [self.drawn_segments().reshape(-1, 2)]
        texts = self.texts + [d.text for d in self.dimensions if d.text is not None]
        pts += [t.placed.box.reshape(2, 2) for t in texts]
        allp = np.concatenate(pts)
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        by = margin - lo
        for v in self.views:
            v.offset = v.offset + by
        for t in texts:
            t.placed.shift(by)
        for d in self.dimensions:
            d.shift(by)
        self.size = (float(hi[0] - lo[0] + 2 * margin), float(hi[1] - lo[1] + 2 * margin))


def mark_segments(at: NDArray, size: float) -> NDArray:
    """A cross of arm ``size`` at ``at``: two segments."""
    x, y = at
    return np.array([[[x - size, y], [x + size, y]], [[x, y - size], [x, y + size]]])
