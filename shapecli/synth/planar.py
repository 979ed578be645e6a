"""A planar profile from its contact families (docs/conventions.md §2; thesis §4-§6): each family
solved by the configuration ODE (:mod:`shapecli.synth.ode`), the families joined by G2
bridges (:mod:`shapecli.synth.bridge`), and the joined profile checked: two families on
the same orbit with different normals, or a bridge crossing the profile, are errors.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.diagnostics import Diagnostic
from shapecli.errors import ConflictingFamilies, InfeasibleFamily, SelfIntersection
from shapecli.geometry.polyline import angle_between, segment_crossings
from shapecli.synth.bridge import bridge_between, end_jet
from shapecli.synth.bridge_start import choose_start
from shapecli.synth.ode import FamilySolution, solve_family

__all__ = ["PlanarSolution", "join_pieces", "profile_pieces", "solve_families"]


@dataclass(frozen=True)
class PlanarSolution:
    """Every family of a task solved, in task order, joined by G2 bridges.

    Attributes
    ----------
    families : list of FamilySolution
    starts : list of float
        The start configuration each family was solved from (given or chosen).
    bridges : list of Bridge
        ``bridges[k]`` joins ``families[k]`` to ``families[k + 1]``.
    """

    families: list[FamilySolution]
    starts: list[float] = field(default_factory=list)
    bridges: list = field(default_factory=list)

    @property
    def diagnostics(self) -> list[Diagnostic]:
        return [d for f in self.families for d in f.diagnostics]

    def pieces(self) -> list[tuple[str, str, NDArray, NDArray]]:
        return profile_pieces(self.families, self.bridges)

    @property
    def profile_points(self) -> NDArray[np.float64]:
        return join_pieces([p[2] for p in self.pieces()])

    @property
    def profile_normals(self) -> NDArray[np.float64]:
        return join_pieces([p[3] for p in self.pieces()])


def profile_pieces(families, bridges) -> list[tuple[str, str, NDArray, NDArray]]:
    """The profile's pieces in order: (kind, name, points, normals), kind "family" or
    "bridge"; ``bridges[k]`` joins families k and k + 1, sharing their junction points.
    ``families`` are anything with ``name``, ``profile`` and ``profile_normals``."""
    out = []
    for k, fam in enumerate(families):
        out.append(("family", fam.name, fam.profile, fam.profile_normals))
        if k < len(bridges):
            b = bridges[k]
            out.append(("bridge", b.name, b.points, b.normals))
    return out


def join_pieces(arrays: list[NDArray]) -> NDArray[np.float64]:
    """Concatenate profile pieces that share their junction points (kept once)."""
    return np.concatenate([arrays[0]] + [a[1:] for a in arrays[1:]])


def solve_families(mechanism, families, starts, size: float, solve=None) -> PlanarSolution:
    """Solve every family in order, bridge them, and check the joined profile.

    ``solve`` is the per-family solver, :func:`shapecli.synth.ode.solve_family` (exact) by
    default, or the
    vector-field method's (:func:`shapecli.synth.field.solve_family`). A family without a
    start configuration (``starts[k] is None``) starts where the bridge from the
    previous family bends least (:mod:`shapecli.synth.bridge`); the first feasible of the
    best candidates is kept.

    Raises
    ------
    InfeasibleFamily, SelfIntersection
        From :func:`solve_family`, or a bridge that crosses the profile.
    ConflictingFamilies
        Two families' profiles cross: they ask for different normals on one motion orbit
        (thesis §5, "inconsistent constraints").
    """
    solve = solve or solve_family
    solutions: list[FamilySolution] = []
    used: list[float] = []
    bridges = []
    for fam, start in zip(families, starts, strict=True):
        chosen = start is None
        scale = None
        if solutions:
            prev = solutions[-1]
            j0 = end_jet(prev.profile, prev.profile_normals, at_end=True)
        if chosen:
            candidates, scale = choose_start(mechanism, j0, fam, prev.name)
            sol, start = _solve_from_candidates(solve, mechanism, fam, candidates, size)
        else:
            sol = solve(mechanism, fam, start, size)
        if solutions:
            j1 = end_jet(sol.profile, sol.profile_normals, at_end=False)
            if j1.side != j0.side:
                raise InfeasibleFamily(
                    fam.name,
                    0,
                    f"its profile's outward side is opposite to that of family '{prev.name}' "
                    "when the profile is followed in task order, so no bridge can join them",
                    "reverse the order of this family's points (and normals)",
                )
            spacing = min(
                float(np.min(np.linalg.norm(np.diff(p, axis=0), axis=1)))
                for p in (prev.profile[-3:], sol.profile[:3])
            )
            bridges.append(bridge_between(prev.name, fam.name, j0, j1, spacing, chosen, scale))
        solutions.append(sol)
        used.append(start)
    _check_families_agree(solutions, size)
    solution = PlanarSolution(families=solutions, starts=used, bridges=bridges)
    if bridges:
        _check_bridges(solution, size)
    return solution


def _solve_from_candidates(solve, mechanism, family, candidates, size: float):
    """Solve ``family`` from the first candidate start that is feasible."""
    error = None
    for t2 in itertools.islice(candidates, tol.BRIDGE_START_TRIES):
        try:
            return solve(mechanism, family, t2, size), t2
        except (InfeasibleFamily, SelfIntersection) as e:
            error = e
    raise InfeasibleFamily(
        family.name,
        getattr(error, "sample", 0),
        "no start configuration near the smoothest bridges from the previous family makes "
        f"the whole family feasible (the best one fails with: {error})",
        "give this family a start (start_deg or start) in the task file",
    )


def _check_families_agree(solutions: list[FamilySolution], size: float) -> None:
    for a in range(len(solutions)):
        for b in range(a + 1, len(solutions)):
            fa, fb = solutions[a], solutions[b]
            for i, j, point in segment_crossings(
                fa.profile, fb.profile, tol=tol.INTERSECT_TOL_REL * size
            ):
                angle = float(angle_between(fa.profile_normals[i], fb.profile_normals[j]))
                if angle > tol.CONFLICT_ANGLE:
                    raise ConflictingFamilies(
                        fa.name,
                        int(np.searchsorted(fa.l, fa.profile_l[i])),
                        fb.name,
                        int(np.searchsorted(fb.l, fb.profile_l[j])),
                        (float(point[0]), float(point[1])),
                        math.degrees(angle),
                    )


def _check_bridges(solution: PlanarSolution, size: float) -> None:
    """A bridge must not cross itself or any other piece of the profile."""
    pieces = solution.pieces()
    for k, (kind, name, points, _) in enumerate(pieces):
        if kind != "bridge":
            continue
        hits = segment_crossings(points, tol=tol.INTERSECT_TOL_REL * size)
        others = [(pieces[m][1], pieces[m][2]) for m in range(len(pieces)) if m != k]
        for other_name, other in others:
            # junction points are shared with the neighbouring pieces: drop those segments
            a = points[1:-1] if len(points) > 3 else points
            found = segment_crossings(a, other, tol=tol.INTERSECT_TOL_REL * size)
            hits += [(i, j, p, other_name) for i, j, p in found]
        if hits:
            hit = hits[0]
            x, y = hit[2]
            what = f"the profile of '{hit[3]}'" if len(hit) > 3 else "itself"
            raise SelfIntersection(
                name.split(" -> ")[-1],
                0,
                0,
                (float(x), float(y)),
                message=f"the bridge {name} crosses {what} near ({x:.6g}, {y:.6g}); give the "
                "later family a start (start_deg or start) that places it clear of the other",
            )
