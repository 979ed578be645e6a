"""How sharply a planar design bends (thesis §9.2: curvature constraints "in a very similar
fashion to tangential constraints"; a part is cut or printed by a tool of some radius,
which cannot make a concave radius smaller than its own): the working profile's smallest
radius of curvature convex towards the objects and concave (a hollow), with where (the
point at t = 0, its arc length along the profile and its piece), and the same for the rest
of the part's outline (the plate's back edge, web, hub, bore and flange).

The profile's curvature is its spline's (:class:`shapecli.geometry.profile.ProfileCurve`,
the curve the verifier and the part builder use) at its points. The outline is polygons:
at each vertex the circle through it and its neighbours gives the radius, and a vertex
that turns more than ``tol.OUTLINE_CORNER_DEG`` is a corner (radius 0) where two pieces
meet. An inside corner is reported, not held to ``min_radius``: a cutter leaves a fillet
of its radius there, material added at a junction of the plate, away from the working
edge; a concave curve (the bore, a hollow of the back edge) it cannot make.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.shortfall import excess_shortfall
from shapecli.diagnostics import Diagnostic, failure, warning
from shapecli.geometry.profile import ProfileCurve

__all__ = [
    "Bend",
    "OutlineCurvature",
    "PlanarCurvature",
    "ProfileCurvature",
    "outline_curvature",
    "profile_curvature",
]


def _num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


@dataclass(frozen=True)
class Bend:
    """The tightest bend one way: its radius (inf where the curve never bends that way),
    the point (x, y) at t = 0 (None then), and on the working profile its arc length ``s``
    from the profile's first point and the piece (family or bridge) it lies on."""

    radius: float
    at: tuple[float, float] | None = None
    s: float | None = None
    piece: str | None = None
    piece_kind: str | None = None  # family or bridge

    def where(self, u: str) -> str:
        """Where it is, as the report says it."""
        text = f"at ({self.at[0]:.4g}, {self.at[1]:.4g})"
        if self.s is not None:
            text += f", s {self.s:.4g} {u} along the profile ({self.piece_kind} {self.piece})"
        return text


def _least(bend: NDArray, points: NDArray) -> tuple[float, int | None]:
    """The smallest radius 1 / bend over the points that bend (> 0) and its index."""
    if not bend.size:
        return math.inf, None
    i = int(np.argmax(bend))
    if not bend[i] > 0:
        return math.inf, None
    return 1.0 / float(bend[i]), i


@dataclass(frozen=True)
class ProfileCurvature:
    """The working profile's smallest convex (towards the objects) and concave radii."""

    convex: Bend
    concave: Bend

    def to_dict(self) -> dict:
        out: dict = {}
        for name, b in (("convex", self.convex), ("concave", self.concave)):
            out[f"{name}_radius"] = _num(b.radius)
            out[f"{name}_at"] = None if b.at is None else list(b.at)
            out[f"{name}_s"] = b.s
            out[f"{name}_piece"] = None if b.piece is None else {b.piece_kind: b.piece}
        return out


def profile_curvature(
    points: NDArray, normals: NDArray, pieces: list[tuple[str, str, int, int]] = ()
) -> ProfileCurvature:
    """The smallest convex and concave radius of curvature of a working profile (points and
    outward normals (n, 2) at t = 0), at its points; ``pieces`` (kind, name, start, stop)
    name the piece each lies on (the design's segments: a family or a bridge)."""
    points = np.asarray(points, dtype=float)
    curve = ProfileCurve(points, normals)
    k = curve.convex_curvature(curve.u)

    def bend(sign: float) -> Bend:
        radius, i = _least(sign * k, points)
        if i is None:
            return Bend(math.inf)
        kind, piece = next(((k, n) for k, n, a, b in pieces if a <= i < b), ("piece", "profile"))
        at = (float(points[i, 0]), float(points[i, 1]))
        return Bend(radius, at, float(curve.u[i]), piece, kind)

    return ProfileCurvature(bend(1.0), bend(-1.0))


@dataclass(frozen=True)
class OutlineCurvature:
    """The part outline's smallest convex and concave radii away from its working edge
    (corners apart) and its corners: how many turn towards the material (convex) and
    where the inside (concave) ones are."""

    convex: Bend
    concave: Bend
    convex_corners: int
    concave_corners: tuple[tuple[float, float], ...]

    def to_dict(self) -> dict:
        return {
            "convex_radius": _num(self.convex.radius),
            "convex_at": None if self.convex.at is None else list(self.convex.at),
            "concave_radius": _num(self.concave.radius),
            "concave_at": None if self.concave.at is None else list(self.concave.at),
            "convex_corners": self.convex_corners,
            "concave_corners": [list(c) for c in self.concave_corners],
            "corner_deg": tol.OUTLINE_CORNER_DEG,
        }


def outline_curvature(polygons, working_edge: NDArray, size: float) -> OutlineCurvature:
    """The curvature of a part's outline (``polygons``: outer contours counter-clockwise,
    holes clockwise, as :func:`shapecli.geometry.part.build_part` gives them) at its
    vertices other than the working edge's inner points (``working_edge``: the profile,
    measured on its spline by :func:`profile_curvature`); ``size`` the task's (the
    tolerance that finds the working edge's points in the outline)."""
    from scipy.spatial import cKDTree

    inner = np.asarray(working_edge, dtype=float)[1:-1]
    tree = cKDTree(inner) if len(inner) else None
    keep = tol.WORKING_EDGE_KEPT_REL * size
    bends, turns, places = [], [], []  # per vertex: 1 / radius (0: none), corner turn
    for p in polygons:
        v = np.asarray(p, dtype=float)
        a, c = np.roll(v, 1, 0), np.roll(v, -1, 0)
        e1, e2 = v - a, c - v
        cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        # the circle through a, v, c has radius |e1| |e2| |c - a| / (2 |e1 x e2|); > 0:
        # convex (a left turn: the material lies on the left of outer contours and holes)
        chord = np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)
        chord *= np.linalg.norm(c - a, axis=1)
        turn = np.degrees(np.arctan2(cross, np.sum(e1 * e2, axis=1)))
        corner = np.abs(turn) > tol.OUTLINE_CORNER_DEG
        # a corner's neighbours' circles pass through the corner, which the booleans put on
        # a chord of the curve it cuts, not on the curve: they measure no curve
        smooth = ~(corner | np.roll(corner, 1) | np.roll(corner, -1))
        mask = np.ones(len(v), bool) if tree is None else tree.query(v)[0] > keep
        bend = np.divide(2.0 * cross, chord, out=np.zeros_like(cross), where=chord > 0)
        bends.append(np.where(smooth, bend, 0.0)[mask])
        turns.append(np.where(corner, turn, 0.0)[mask])
        places.append(v[mask])
    bend, turn = np.concatenate(bends), np.concatenate(turns)
    points = np.concatenate(places)
    corner = turn != 0.0

    def least(sign: float) -> Bend:
        radius, i = _least(sign * bend, points)
        if i is None:
            return Bend(math.inf)
        return Bend(radius, (float(points[i, 0]), float(points[i, 1])))

    return OutlineCurvature(
        least(1.0),
        least(-1.0),
        int(np.sum(corner & (turn > 0))),
        tuple((float(x), float(y)) for x, y in points[corner & (turn < 0)]),
    )


@dataclass(frozen=True)
class PlanarCurvature:
    """A planar design's curvature record: its working profile's, its part outline's
    (None where the part was not built) and the task's ``min_radius`` (None: reported
    only) that every concave radius must reach."""

    profile: ProfileCurvature
    outline: OutlineCurvature | None = None
    min_radius: float | None = None

    def _concave(self) -> list[tuple[str, Bend]]:
        out = [("working profile", self.profile.concave)]
        if self.outline is not None:
            out.append(("part outline", self.outline.concave))
        return out

    @property
    def too_tight(self) -> list[tuple[str, Bend]]:
        """The concave bends tighter than ``min_radius`` (none without one)."""
        if self.min_radius is None:
            return []
        return [(w, b) for w, b in self._concave() if b.radius < self.min_radius]

    @property
    def passed(self) -> bool:
        return not self.too_tight

    @property
    def shortfall(self) -> float:
        """0 when every concave radius reaches ``min_radius``, else the graded shortfall of
        the tightest (:func:`shapecli.checks.shortfall.excess_shortfall` of min_radius over
        it)."""
        tight = self.too_tight
        if not tight:
            return 0.0
        return excess_shortfall(self.min_radius, min(b.radius for _, b in tight))

    def diagnostics(self, units: str) -> list[Diagnostic]:
        """A failure per region (the working profile, the part outline) whose concave
        radius is below ``min_radius``, located; a warning for the outline's inside
        corners, which a cutter of that radius fillets."""
        out = []
        for what, b in self.too_tight:
            kind, name = ("part", "outline") if what == "part outline" else ("checks", "")
            if b.piece_kind == "family":
                kind, name = "family", b.piece
            out.append(
                failure(
                    kind,
                    name,
                    f"the {what}'s concave radius {b.radius:.4g} {units} {b.where(units)} is "
                    f"below min_radius {self.min_radius:.4g} {units} by "
                    f"{self.min_radius - b.radius:.3g} {units}",
                )
            )
        if self.min_radius is not None and self.outline and self.outline.concave_corners:
            x, y = self.outline.concave_corners[0]
            out.append(
                warning(
                    "part",
                    "outline",
                    f"{len(self.outline.concave_corners)} inside corners (first at "
                    f"({x:.4g}, {y:.4g})) where the plate's pieces meet: a tool of radius "
                    f"{self.min_radius:.4g} {units} leaves a fillet of its radius there",
                )
            )
        return out

    def to_dict(self) -> dict:
        out = self.profile.to_dict()
        if self.outline is not None:
            out["part"] = self.outline.to_dict()
        if self.min_radius is not None:
            out["min_radius"] = self.min_radius
            out["passed"] = self.passed
        return out
