"""Text on a drawing sheet: each text's box estimated from its font size, and labels placed
greedily where their box meets no other box and no drawn line.

A text of n characters at font size s (the SVG's ``font-size``, the em) is estimated as a box
``n * CHAR_WIDTH * s`` wide, from ``DESCENT * s`` below its baseline to ``ASCENT * s``
above it. ``CHAR_WIDTH`` = 0.65 em is conservative for the sheets' fonts: DejaVu Sans (the
widest of the listed families) has digits of 0.636 em and averages 0.48-0.55 em a character
on these labels; Arial and Helvetica are narrower; only runs of capitals such as W or M
are wider. Its ink lies between 0.21 em below the baseline and 0.76 em above it
(0.93 with accents on capitals).

Coordinates are the sheet's, y up. :class:`Occupancy` holds what is already on the sheet
(boxes and line segments); :func:`place` tries candidate positions round an anchor (16
directions at growing distances, a leader line from the anchor when the box is not beside
it) and takes the cheapest whose box, grown by the occupancy's padding, meets nothing drawn
and whose leader crosses no box: the cost is the distance, plus a charge for leaving the
frame (the sheet then grows) and for each drawn line the leader crosses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "ASCENT",
    "CHAR_WIDTH",
    "DESCENT",
    "Occupancy",
    "Placed",
    "aligned_box",
    "place",
    "text_box",
]

CHAR_WIDTH = 0.65
ASCENT = 0.9
DESCENT = 0.25
# candidate directions round an anchor, and distances (in font sizes) from it
DIRECTIONS = 16
RADII = np.array([0.4, 0.8, 1.3, 2.0, 3.0, 4.0, 5.5, 7.0, 9.0, 12.0, 16.0, 21.0, 28.0])
# a leader is drawn when the box's nearest point is farther than this (font sizes)
LEADER_FROM = 1.0
# costs, in font sizes: a box outside the frame, a drawn line crossed by the leader, a
# radian away from the preferred direction
OUTSIDE_COST = 8.0
CROSSING_COST = 12.0
TURN_COST = 0.6


def text_box(text: str, size: float, x: float, y: float) -> NDArray[np.float64]:
    """[x0, y0, x1, y1] of a text whose baseline starts at (x, y)."""
    return np.array([x, y - DESCENT * size, x + len(text) * CHAR_WIDTH * size, y + ASCENT * size])


@dataclass
class Placed:
    """Where a text went: its baseline's ``x`` (at its start, middle or end: ``align``) and
    ``y``, its box [x0, y0, x1, y1] and its leader ((2, 2) from the anchor, or None)."""

    x: float
    y: float
    box: NDArray
    leader: NDArray | None = None
    align: str = "start"

    def shift(self, by: NDArray) -> None:
        self.x, self.y, self.box = self.x + by[0], self.y + by[1], self.box + np.tile(by, 2)
        if self.leader is not None:
            self.leader = self.leader + by


def aligned_box(text: str, size: float, x: float, y: float, align: str) -> NDArray:
    """The box of a text whose baseline's start, middle or end (``align``) is at (x, y)."""
    w = len(text) * CHAR_WIDTH * size
    x0 = x - {"start": 0.0, "middle": 0.5, "end": 1.0}[align] * w
    return text_box(text, size, x0, y)


def _hits(segments: NDArray, boxes: NDArray) -> NDArray[np.bool_]:
    """(c, m): whether segment j (m, 2, 2) meets box i (c, 4)."""
    out = np.zeros((len(boxes), len(segments)), dtype=bool)
    if not len(segments) or not len(boxes):
        return out
    a, b = segments[:, 0], segments[:, 1]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    near = (
        (lo[None, :, 0] <= boxes[:, None, 2])
        & (hi[None, :, 0] >= boxes[:, None, 0])
        & (lo[None, :, 1] <= boxes[:, None, 3])
        & (hi[None, :, 1] >= boxes[:, None, 1])
    )
    i, j = np.nonzero(near)
    if i.size:
        corners = boxes[i][:, [[0, 1], [2, 1], [2, 3], [0, 3]]]  # (k, 4, 2)
        d = (b - a)[j]
        rel = corners - a[j][:, None, :]
        side = d[:, None, 0] * rel[..., 1] - d[:, None, 1] * rel[..., 0]
        out[i, j] = (side.min(axis=1) <= 0) & (side.max(axis=1) >= 0)
    return out


def _crossings(leaders: NDArray, segments: NDArray) -> NDArray[np.int64]:
    """How many of ``segments`` (m, 2, 2) each leader (c, 2, 2) properly crosses."""
    if not len(segments) or not len(leaders):
        return np.zeros(len(leaders), dtype=np.int64)
    p, r = leaders[:, None, 0], (leaders[:, 1] - leaders[:, 0])[:, None]
    q, s = segments[None, :, 0], (segments[:, 1] - segments[:, 0])[None]
    denom = r[..., 0] * s[..., 1] - r[..., 1] * s[..., 0]
    qp = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[..., 0] * s[..., 1] - qp[..., 1] * s[..., 0]) / denom
        u = (qp[..., 0] * r[..., 1] - qp[..., 1] * r[..., 0]) / denom
    cross = (denom != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    return cross.sum(axis=1)


class Occupancy:
    """Boxes and line segments already on a sheet; ``pad`` keeps texts that far off them."""

    def __init__(self, pad: float):
        self.pad = pad
        self.boxes = np.empty((0, 4))
        self.segments = np.empty((0, 2, 2))

    def add_box(self, box) -> None:
        self.boxes = np.vstack([self.boxes, np.asarray(box, dtype=float)[None]])

    def add_polyline(self, points, closed: bool = False) -> None:
        pts = np.asarray(points, dtype=float)
        if closed:
            pts = np.vstack([pts, pts[:1]])
        self.add_segments(np.stack([pts[:-1], pts[1:]], axis=1))

    def add_segments(self, segments) -> None:
        self.segments = np.concatenate([self.segments, np.asarray(segments, dtype=float)])

    def free(self, boxes: NDArray) -> NDArray[np.bool_]:
        """Whether each box (c, 4), grown by the padding, meets no box and no segment."""
        grown = boxes + self.pad * np.array([-1.0, -1.0, 1.0, 1.0])
        clear = ~_hits(self.segments, grown).any(axis=1)
        if len(self.boxes):
            o = self.boxes
            apart = (
                (grown[:, None, 2] < o[None, :, 0])
                | (grown[:, None, 0] > o[None, :, 2])
                | (grown[:, None, 3] < o[None, :, 1])
                | (grown[:, None, 1] > o[None, :, 3])
            )
            clear &= apart.all(axis=1)
        return clear

    def take(self, placed: Placed) -> Placed:
        self.add_box(placed.box)
        if placed.leader is not None:
            self.add_segments(placed.leader[None])
        return placed


def _outside(boxes: NDArray, frame) -> NDArray[np.bool_]:
    x0, y0, x1, y1 = frame
    return (boxes[:, 0] < x0) | (boxes[:, 1] < y0) | (boxes[:, 2] > x1) | (boxes[:, 3] > y1)


def place(
    occupancy: Occupancy,
    text: str,
    size: float,
    anchor,
    frame=None,
    prefer: float = 0.0,
    centres=None,
    align: str = "start",
) -> Placed:
    """Put ``text`` near ``anchor``, and record it in ``occupancy``; or, given ``centres``
    (c, 2: box centres in order of preference), at the first free one, ``align``-ed, with
    no leader.

    ``prefer``: the direction (radians) to try first; ``frame`` [x0, y0, x1, y1]: leaving it
    costs (None: free). A label beside its anchor is aligned to the side facing it (its
    leader meets the text's end there), one above or below it is centred. Every text gets a
    place: when no candidate is free the last is taken (never seen on the shipped designs).
    """
    anchor = np.asarray(anchor, dtype=float)
    w, h = len(text) * CHAR_WIDTH * size, (ASCENT + DESCENT) * size
    if centres is None:
        turns = np.arange(DIRECTIONS) * 2 * np.pi / DIRECTIONS
        angle = (prefer + turns)[None, :]
        radius = (RADII * size)[:, None]
        ux, uy = np.cos(angle), np.sin(angle)
        # the box's side nearest the anchor at ``radius`` from it along (ux, uy)
        reach = radius + 0.5 * w * np.abs(ux) + 0.5 * h * np.abs(uy)
        centre = np.stack(np.broadcast_arrays(anchor[0] + reach * ux, anchor[1] + reach * uy), -1)
        centre = centre.reshape(-1, 2)
        cost = np.broadcast_to(
            radius / size + TURN_COST * np.minimum(turns, 2 * np.pi - turns)[None, :],
            (len(RADII), DIRECTIONS),
        ).ravel()
    else:
        centre = np.asarray(centres, dtype=float).reshape(-1, 2)
        cost = np.arange(len(centre), dtype=float) * 1e-3
    boxes = np.column_stack(
        [
            centre[:, 0] - 0.5 * w,
            centre[:, 1] - 0.5 * h,
            centre[:, 0] + 0.5 * w,
            centre[:, 1] + 0.5 * h,
        ]
    )
    ok = occupancy.free(boxes)
    if frame is not None:
        cost = cost + OUTSIDE_COST * _outside(boxes, frame)
    if centres is None:
        pad = occupancy.pad
        left, right = boxes[:, 2] < anchor[0], boxes[:, 0] > anchor[0]
        aligns = np.where(left, 2, np.where(right, 0, 1))  # end, start, middle
        below = boxes[:, 3] < anchor[1]
        attach = np.column_stack(
            [
                np.where(
                    left,
                    boxes[:, 2] + pad,
                    np.where(
                        right,
                        boxes[:, 0] - pad,
                        np.clip(anchor[0], centre[:, 0] - 0.3 * w, centre[:, 0] + 0.3 * w),
                    ),
                ),
                np.where(
                    left | right,
                    centre[:, 1],
                    np.where(below, boxes[:, 3] + pad, boxes[:, 1] - pad),
                ),
            ]
        )
        gap = np.linalg.norm(attach - anchor, axis=1)
        step = (attach - anchor) / np.maximum(gap, 1e-300)[:, None]
        start = anchor + step * np.minimum(0.3 * size, 0.5 * gap)[:, None]
        leaders = np.stack([start, attach], axis=1)
        drawn = gap > LEADER_FROM * size
        ok &= ~(_hits(leaders, occupancy.boxes).any(axis=0) & drawn)
        cost = cost + CROSSING_COST * _crossings(leaders, occupancy.segments) * drawn
    k = int(np.flatnonzero(ok)[np.argmin(cost[ok])]) if ok.any() else len(centre) - 1
    box = boxes[k]
    line = None
    if centres is None:
        align = ("start", "middle", "end")[aligns[k]]
        if drawn[k]:
            line = np.stack([anchor, attach[k]])
    x = {"start": box[0], "middle": centre[k, 0], "end": box[2]}[align]
    return occupancy.take(Placed(float(x), float(box[1] + DESCENT * size), box, line, align))
