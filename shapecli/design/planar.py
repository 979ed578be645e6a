"""A planar design (PlanarDesign): a synthesised effector with its proof, and its JSON form
(docs/conventions.md §4)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.contact_curvature import (
    CurvatureBound,
    contact_curvature_failures,
    contact_curvature_section,
    contact_curvature_shortfall,
)
from shapecli.checks.grasp import summarize
from shapecli.checks.hand_hold import hold_summary, hold_warnings
from shapecli.checks.margin import Margin
from shapecli.checks.profile_curvature import PlanarCurvature
from shapecli.design.file import SCHEMA
from shapecli.design.file_text import design_text
from shapecli.design.planar_failures import first_contact_failures, part_clearance_failures
from shapecli.design.stability_file import STABILITY_KEY
from shapecli.diagnostics import Diagnostic, failure, warning
from shapecli.synth.planar import join_pieces, profile_pieces

__all__ = [
    "FamilyRecord",
    "PlanarDesign",
    "SCHEMA",
    "design_from_solution",
    "first_contact_failures",
    "local_diagnostics",
    "nanmax",
    "part_clearance_failures",
]


@dataclass(frozen=True)
class FamilyRecord:
    """One family of the design with its per-sample plan and local verification."""

    name: str
    start: float
    l: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    t: np.ndarray
    shape: np.ndarray
    shape_normals: np.ndarray
    profile: np.ndarray
    profile_normals: np.ndarray
    verified_t: np.ndarray
    crossings: np.ndarray
    normal_error_deg: np.ndarray
    position_error: np.ndarray


@dataclass(frozen=True)
class PlanarDesign:
    """A synthesised planar design.

    Attributes
    ----------
    name, units : str
    mechanism : dict
        The task's mechanism section with defaults filled in (task-file units).
    angular : bool
        Whether t is an angle (then ``t`` values are radians; ``t_deg`` is added in JSON).
    size : float, task units
        The task's size (relative tolerances scale with it).
    families : list of FamilyRecord
    diagnostics : tuple of Diagnostic
        The checks' findings (:mod:`shapecli.diagnostics`); ``warnings`` is their text.
    tolerances : dict
        The pass/fail limits the checks were held to.
    """

    name: str
    units: str
    mechanism: dict
    angular: bool
    size: float
    families: list[FamilyRecord]
    diagnostics: tuple[Diagnostic, ...] = ()
    tolerances: dict = field(default_factory=dict)
    method: str = "exact"
    export: dict = field(default_factory=dict)
    bridges: list = field(default_factory=list)
    targets: list = field(default_factory=list)
    first_contact: list = field(default_factory=list)
    gripper: dict | None = None
    part_clearance: list = field(default_factory=list)
    part_routed: bool = True
    margin: Margin | None = None
    simulation: dict | None = None  # the task's `simulation` section, for `shapecli simulate`
    # the task's `grasp_stability` section, for `shapecli simulate` (design/stability_file.py)
    stability: dict | None = None
    # the whole part the clearance check built (geometry.part.Part, in the design's units,
    # with the task's part dimensions): the part export writes, built once (None: unchecked)
    part: object = field(default=None, repr=False, compare=False)
    # the holding analysis of a gripper's sampled objects (checks.planar_hold; None: none)
    holds: list | None = None
    # how sharply the profile and the part's outline bend (checks.profile_curvature)
    curvature: PlanarCurvature | None = None
    # the bounded disk targets' curvature at their planned contacts (checks.contact_curvature)
    contact_bends: list = field(default_factory=list)

    def pieces(self) -> list[tuple[str, str, np.ndarray, np.ndarray]]:
        """The profile's pieces in order (:func:`shapecli.synth.planar.profile_pieces`)."""
        return profile_pieces(self.families, self.bridges)

    @property
    def profile_points(self) -> np.ndarray:
        return join_pieces([p[2] for p in self.pieces()])

    @property
    def profile_normals(self) -> np.ndarray:
        return join_pieces([p[3] for p in self.pieces()])

    @property
    def first_contact_failed(self) -> int:
        return sum(not c.ok for c in self.first_contact)

    @property
    def part_clearance_failed(self) -> int:
        return sum(not c.ok for c in self.part_clearance)

    @property
    def curvature_shortfall(self) -> float:
        """How far a concave radius falls below the task's ``min_radius`` plus how far the
        bounded disk targets' contacts exceed their bounds (0: neither;
        :mod:`shapecli.checks.shortfall`)."""
        bend = 0.0 if self.curvature is None else self.curvature.shortfall
        return bend + contact_curvature_shortfall(self.contact_bends)

    @property
    def warnings(self) -> list[str]:
        """The diagnostics as the report and design.json print them."""
        return [str(d) for d in self.diagnostics]

    def with_first_contact(self, checks: list) -> PlanarDesign:
        """This design with its first-contact checks (:mod:`shapecli.checks.grasp`)."""
        return replace(
            self,
            first_contact=list(checks),
            diagnostics=self.diagnostics + tuple(first_contact_failures(checks)),
        )

    def with_holds(self, holds: list) -> PlanarDesign:
        """This design with its holding analysis (:mod:`shapecli.checks.planar_hold`), and a
        warning where it drops an object under gravity."""
        found = tuple(hold_warnings(holds, self.simulation, self.units))
        return replace(self, holds=list(holds), diagnostics=self.diagnostics + found)

    def with_curvature(
        self, curvature: PlanarCurvature, part=None, bends: list = ()
    ) -> PlanarDesign:
        """This design with its curvature record (:mod:`shapecli.checks.profile_curvature`;
        a concave radius below the task's ``min_radius`` fails it); ``part``: the part its
        outline was measured on, as the export builds it (kept for the export); ``bends``:
        its bounded disk targets' planned contacts (:mod:`shapecli.checks.
        contact_curvature`; one over its bound fails it)."""
        found = curvature.diagnostics(self.units) + contact_curvature_failures(bends, self.units)
        return replace(
            self,
            curvature=curvature,
            part=part if part is not None else self.part,
            contact_bends=list(bends),
            diagnostics=self.diagnostics + tuple(found),
        )

    def with_margin(self, margin: Margin) -> PlanarDesign:
        """This design with its margin (:mod:`shapecli.checks.margin`)."""
        return replace(self, margin=margin)

    def with_part_clearance(self, rows: list, problem=None, part=None) -> PlanarDesign:
        """This design with its whole part's clearance (:mod:`shapecli.checks.part`);
        ``problem``: the failure that kept the part from being routed round the palm;
        ``part``: the part measured, where it is the part export builds."""
        extra = () if problem is None else (problem,)
        return replace(
            self,
            part_clearance=list(rows),
            part_routed=problem is None,
            part=part,
            diagnostics=self.diagnostics + extra + tuple(part_clearance_failures(rows)),
        )

    def _all(self, attr: str) -> np.ndarray:
        return np.concatenate([getattr(f, attr) for f in self.families])

    @property
    def missed(self) -> int:
        return int(np.sum(self._all("crossings") == 0))

    @property
    def max_normal_error_deg(self) -> float:
        return nanmax(self._all("normal_error_deg"))

    @property
    def max_position_error(self) -> float:
        return nanmax(self._all("position_error"))

    @property
    def max_t_disagreement(self) -> float:
        """Largest |verified t - planned t| (rad or length): the solver and the verifier agree.
        A revolute travel of a full turn or more puts the part in one pose at t and t + 2 pi,
        so angles are compared as poses (the difference wrapped to [-pi, pi])."""
        d = self._all("verified_t") - self._all("t")
        if self.angular:
            d = np.remainder(d + np.pi, 2 * np.pi) - np.pi
        return nanmax(np.abs(d))

    @property
    def local_passed(self) -> bool:
        """Every constraint met at its planned configuration (verification 1)."""
        return (
            self.missed == 0
            and self.max_normal_error_deg <= self.tolerances["normal_error_deg"]
            and self.max_position_error <= self.tolerances["position_error"]
        )

    @property
    def passed(self) -> bool:
        """The local check, every object's first contact (verifications 1 and 2) and the
        whole part's clearance on the way to each, every concave radius at least the
        task's ``min_radius`` and every bounded disk target's contacts within it."""
        return (
            self.local_passed
            and self.first_contact_failed == 0
            and self.part_clearance_failed == 0
            and self.part_routed
            and (self.curvature is None or self.curvature.passed)
            and all(b.ok for b in self.contact_bends)
        )

    def piece_ranges(self) -> list[tuple[str, str, int, int]]:
        """(kind, name, start, stop) of the pieces in the joined profile (``family`` or
        ``bridge``; neighbours share one point)."""
        out = []
        start = 0
        for kind, name, points, _ in self.pieces():
            out.append((kind, name, start, start + len(points)))
            start += len(points) - 1
        return out

    def _segments(self) -> list[dict]:
        """Index ranges of the pieces in the joined profile (neighbours share one point)."""
        out = []
        for kind, name, start, stop in self.piece_ranges():
            seg = {kind: name, "start": start, "stop": stop}
            if kind == "bridge":
                b = next(b for b in self.bridges if b.name == name)
                seg.update(bending=b.bending, length=b.length, start_chosen=b.start_chosen)
            out.append(seg)
        return out

    def summary_rows(self) -> list[dict]:
        """Per target: objects checked, failed and the worst errors (design.json's summary)."""
        kinds = {t.name: t.kind for t in self.targets}
        return [{**row, "type": kinds.get(row["target"])} for row in summarize(self.first_contact)]

    def to_dict(self) -> dict[str, Any]:
        return {
            "schema": SCHEMA,
            "name": self.name,
            "units": self.units,
            "method": self.method,
            "mechanism": self.mechanism,
            "profile": {
                "points": self.profile_points.tolist(),
                "normals": self.profile_normals.tolist(),
                "segments": self._segments(),
            },
            "families": [self._family_dict(f) for f in self.families],
            "export": self.export,
            "gripper": self.gripper,
            "targets": [
                {
                    "name": t.name,
                    "type": t.kind,
                    "families": [f.name for f in t.families],
                    "objects": [o.to_dict() for o in t.objects],
                    **({} if t.cone is None else {"contact_cone": t.cone}),
                    **_curvature_key(t),
                }
                for t in self.targets
            ],
            "checks": {
                "passed": self.passed,
                "max_normal_error_deg": _json_float(self.max_normal_error_deg),
                "max_position_error": _json_float(self.max_position_error),
                "max_t_disagreement": _json_float(self.max_t_disagreement),
                "missed": self.missed,
                "tolerances": self.tolerances,
                "first_contact_summary": self.summary_rows(),
                "first_contact_tolerances": {
                    "normal_error_deg": tol.FIRST_CONTACT_NORMAL_DEG,
                    "point_error_rel": tol.FIRST_CONTACT_POINT_REL,
                },
                "first_contact": [c.to_dict(self.angular) for c in self.first_contact],
                **self._part_clearance_dict(),
                **({} if self.margin is None else {"margin": self.margin.to_dict()}),
                **({} if self.holds is None else {"hold": self._hold_dict()}),
                **({} if self.curvature is None else {"curvature": self.curvature.to_dict()}),
                **(
                    {"contact_curvature": contact_curvature_section(self.contact_bends)}
                    if self.contact_bends
                    else {}
                ),
                "warnings": list(self.warnings),
            },
            **({} if self.simulation is None else {"simulation": self.simulation}),
            **({} if self.stability is None else {STABILITY_KEY: self.stability}),
        }

    def _hold_dict(self) -> dict:
        """design.json's ``checks.hold``: the holding analysis per target (objects, held
        under gravity in all six directions, against the four pushes, the least epsilon)
        and per sampled object (each load's verdict, margin and the force it needs)."""
        return {
            "summary": hold_summary(self.holds),
            "objects": [h.to_dict() for h in self.holds],
        }

    def _part_clearance_dict(self) -> dict:
        """design.json's record of the whole part's clearance (absent when not checked)."""
        if not self.part_clearance:
            return {}
        rows = self.part_clearance
        return {
            "part_clearance": {
                "checked": len(rows),
                "failed": self.part_clearance_failed,
                "max_palm_overlap": max(r.palm for r in rows),
                "max_finger_overlap": max(r.other_finger for r in rows),
                "max_object_overlap": max(r.object_overlap for r in rows),
                "overlap_limit": rows[0].limit,
                "kept_out_of_palm": self.part_routed,
                "failures": [r.to_dict() for r in rows if not r.ok],
            }
        }

    def _family_dict(self, f: FamilyRecord) -> dict[str, Any]:
        samples = []
        for i in range(len(f.l)):
            s = {
                "l": float(f.l[i]),
                "point": f.points[i].tolist(),
                "normal": f.normals[i].tolist(),
                "t": float(f.t[i]),
            }
            if self.angular:
                s["t_deg"] = math.degrees(f.t[i])
            s.update(
                shape_point=f.shape[i].tolist(),
                verified_t=_json_float(f.verified_t[i]),
                crossings=int(f.crossings[i]),
                normal_error_deg=_json_float(f.normal_error_deg[i]),
                position_error=_json_float(f.position_error[i]),
            )
            samples.append(s)
        out = {"name": f.name, "start": f.start}
        if self.angular:
            out["start_deg"] = math.degrees(f.start)
        out["samples"] = samples
        return out

    def to_json(self, as_dict: dict | None = None) -> str:
        """The design file's text; pass ``as_dict`` when :meth:`to_dict` was already made."""
        return design_text(as_dict or self.to_dict())


def nanmax(values: np.ndarray) -> float:
    """Largest finite value (NaN when there is none: every contact missed)."""
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else math.nan


def _json_float(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def design_from_solution(task, solution, checks, method: str = "exact") -> PlanarDesign:
    """Assemble a PlanarDesign from a solved task and the local checks of each family.

    Parameters
    ----------
    task : shapecli.config.Task
    solution : shapecli.synth.planar.PlanarSolution
    checks : list of shapecli.checks.local.ConstraintCheck, one per family
    """
    families = [
        FamilyRecord(
            name=f.name,
            start=start,
            l=f.l,
            points=f.points,
            normals=f.normals,
            t=f.t,
            shape=f.shape,
            shape_normals=f.shape_normals,
            profile=f.profile,
            profile_normals=f.profile_normals,
            verified_t=c.t,
            crossings=c.crossings,
            normal_error_deg=c.normal_error_deg,
            position_error=c.position_error,
        )
        for f, c, start in zip(solution.families, checks, solution.starts, strict=True)
    ]
    tolerances = {
        "normal_error_deg": tol.VERIFY_NORMAL_DEG,
        "position_error": tol.VERIFY_POSITION_REL * task.size,
    }
    return PlanarDesign(
        name=task.name,
        units=task.units,
        mechanism=task.mechanism_spec.to_dict(),
        angular=task.mechanism.angular,
        size=task.size,
        families=families,
        diagnostics=tuple(task.notes)
        + tuple(solution.diagnostics)
        + tuple(local_diagnostics(families, tolerances, task.units)),
        tolerances=tolerances,
        method=method,
        export=task.export.to_dict(),
        bridges=list(solution.bridges),
        targets=list(task.targets),
        gripper=task.gripper.to_dict() if task.gripper is not None else None,
        simulation=task.simulation.to_dict() if task.simulation is not None else None,
        stability=task.stability.to_dict() if task.stability is not None else None,
    )


def local_diagnostics(families: list[FamilyRecord], tolerances: dict, units: str):
    """What the local check (verification 1) found: contact points never passed through
    and error limits exceeded fail the design; points passed more than once warn."""
    out = []
    for fam in families:
        missed = np.flatnonzero(fam.crossings == 0)
        if missed.size:
            out.append(
                failure(
                    "family",
                    fam.name,
                    f"the profile never passes through {missed.size} of its contact points "
                    f"within the travel (first: sample {int(missed[0])})",
                )
            )
        multi = np.flatnonzero(fam.crossings > 1)
        if multi.size:
            out.append(
                warning(
                    "family",
                    fam.name,
                    f"{multi.size} contact points are passed through more than once during "
                    f"the travel (first: sample {int(multi[0])}); the planned one is the "
                    "crossing with the right normal",
                )
            )
    for what, attr, unit in (
        ("normal", "normal_error_deg", "deg"),
        ("position", "position_error", units),
    ):
        worst = nanmax(np.concatenate([getattr(f, attr) for f in families]))
        limit = tolerances[attr]
        if not math.isnan(worst) and worst > limit:
            message = f"max {what} error {worst:.3g} {unit} exceeds {limit:.3g} {unit}"
            out.append(failure("checks", "", message))
    return out


def _curvature_key(target) -> dict:
    """A target's curvature constraint as design.json keeps it (none: no key)."""
    bound = CurvatureBound(target.max_rel, target.curvature_equals).to_dict()
    return {"curvature": bound} if bound else {}
