"""The hand design: the finger's working surface with its proof, and its JSON form
(docs/conventions.md §4)."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.body import finger_body
from shapecli.checks.contact_curvature import (
    contact_bends,
    contact_curvature_bounds,
    contact_curvature_failures,
    contact_curvature_section,
    contact_curvature_shortfall,
)
from shapecli.checks.curvature import surface_curvature
from shapecli.checks.hand import (
    HandSetting,
    first_contact_checks,
    patch_fit,
    surface_fit_errors,
)
from shapecli.checks.hand_hold import hand_holds, hold_summary, hold_warnings
from shapecli.checks.hand_object import summary_rows
from shapecli.checks.hold_conditions import HoldConditions
from shapecli.checks.margin import HandMargin, hand_margin
from shapecli.checks.touch_spread import touch_spreads
from shapecli.design.file import SCHEMA
from shapecli.design.file_text import design_text
from shapecli.diagnostics import Diagnostic, failure
from shapecli.targets.hand_objects import MeshObjects

__all__ = [
    "HandDesign",
    "finger_file",
    "hand_design",
    "hand_holds_of",
    "hold_section",
    "mesh_section",
    "surface_section",
]


@dataclass(frozen=True)
class HandDesign:
    """The finger's working surface with its proof (docs/conventions.md §4, spatial)."""

    name: str
    units: str
    mechanism: dict
    hand: dict
    size: float
    strips: list
    bridges: list
    surface: object
    surface_point_error: NDArray[np.float64]
    surface_normal_error_deg: NDArray[np.float64]
    patches: list = field(default_factory=list)
    first_contact: list = field(default_factory=list)
    stage_times: dict = field(default_factory=dict)
    angular: bool = True
    margin: HandMargin | None = None
    simulation: dict | None = None  # the task's `simulation` section, for `shapecli simulate`
    meshes: list = field(default_factory=list)  # MeshObjects: the user's objects checked
    holds: list | None = None  # the holding analysis (checks.hand_hold.ObjectHold) or None
    min_radius: float | None = None  # the task's: the smallest concave radius allowed
    # the bounded sphere grasps' curvature at their planned contacts (checks.contact_curvature)
    contact_bends: list = field(default_factory=list)

    @cached_property
    def curvature(self):
        """The working surface's tightest bends (:mod:`shapecli.checks.curvature`)."""
        return surface_curvature(self.surface)

    @property
    def curvature_shortfall(self) -> float:
        """How far the concave radius falls below ``min_radius`` plus how far the bounded
        grasps' contacts exceed their curvature bounds (0: neither; :mod:`shapecli.checks.
        shortfall`)."""
        bend = 0.0 if self.min_radius is None else self.curvature.shortfall(self.min_radius)
        return bend + contact_curvature_shortfall(self.contact_bends)

    @property
    def curvature_passed(self) -> bool:
        """Whether the concave radius reaches the task's ``min_radius`` (or it has none) and
        every bounded grasp's contacts are within their curvature bound."""
        if any(not b.ok for b in self.contact_bends):
            return False
        return self.min_radius is None or not self.curvature.too_tight(self.min_radius)

    @property
    def strip_normal_error_deg(self) -> float:
        return float(max((s.normal_error_deg.max() for s in self.strips), default=0.0))

    @property
    def max_normal_error_deg(self) -> float:
        """Worst normal error of the surface at every strip sample and patch point."""
        values = [float(self.surface_normal_error_deg.max(initial=0.0))]
        return max(values + [p.normal_error_deg for p in self.patches])

    @property
    def max_position_error(self) -> float:
        values = [float(self.surface_point_error.max(initial=0.0))]
        return max(values + [p.point_error for p in self.patches])

    @property
    def first_contact_failed(self) -> int:
        return sum(not c.ok for c in self.first_contact)

    @property
    def surface_passed(self) -> bool:
        """Whether the strips and the fitted surface meet their limits."""
        return (
            self.strip_normal_error_deg <= tol.STRIP_NORMAL_DEG
            and self.max_normal_error_deg <= tol.SURFACE_NORMAL_DEG
            and self.max_position_error <= tol.SURFACE_POSITION_REL * self.size
        )

    @property
    def passed(self) -> bool:
        return self.surface_passed and self.first_contact_failed == 0 and self.curvature_passed

    @property
    def diagnostics(self) -> list[Diagnostic]:
        """What the checks found: each limit the surface exceeds and the objects whose
        first contact fails (:mod:`shapecli.diagnostics`)."""
        out = []
        limits = (
            ("strip normal error", self.strip_normal_error_deg, tol.STRIP_NORMAL_DEG, "deg"),
            ("surface normal error", self.max_normal_error_deg, tol.SURFACE_NORMAL_DEG, "deg"),
            (
                "surface position error",
                self.max_position_error,
                tol.SURFACE_POSITION_REL * self.size,
                self.units,
            ),
        )
        for what, value, limit, unit in limits:
            if value > limit:
                out.append(
                    failure("checks", "", f"max {what} {value:.3g} {unit} exceeds {limit:.3g}")
                )
        failed = [c for c in self.first_contact if not c.ok]
        if failed:
            first = failed[0]
            out.append(
                failure(
                    "checks",
                    "",
                    f"{len(failed)} of {len(self.first_contact)} objects fail their first "
                    f"contact; first: {first.grasp} {first.size_label}"
                    f" = {first.size:.6g}: {first.reason}",
                )
            )
        if self.min_radius is not None:
            out += self.curvature.diagnostics(self.min_radius, self.units)
        return (
            out
            + contact_curvature_failures(self.contact_bends, self.units)
            + (  # one finger alone holds nothing: no grasp to warn of
                hold_warnings(self.holds, self.simulation, self.units)
                if self.hand.get("fingers", 3) > 1
                else []
            )
        )

    @property
    def warnings(self) -> list[str]:
        """The diagnostics as the report and design.json print them."""
        return [str(d) for d in self.diagnostics]

    def summary_rows(self) -> list[dict]:
        return summary_rows(self.first_contact)

    def surface_fit_rows(self) -> list[dict]:
        """Per strip: the worst normal and point error of the fitted surface at its samples
        (the quality bar: 0.25 deg and 0.01 in, reported per grasp type)."""
        return [
            {
                "family": s.name,
                "max_normal_error_deg": float(
                    self.surface_normal_error_deg[k : k + len(s.l)].max()
                ),
                "max_position_error": float(self.surface_point_error[k : k + len(s.l)].max()),
            }
            for s, k in zip(self.strips, self._offsets(), strict=True)
        ]

    def to_dict(self) -> dict:
        return {
            "schema": SCHEMA,
            "name": self.name,
            "units": self.units,
            "size": self.size,
            "method": "exact",
            "mechanism": self.mechanism,
            "hand": self.hand,
            "surface": surface_section(self.surface),
            "families": [
                {
                    "name": s.name,
                    "samples": [
                        {
                            "l": float(s.l[i]),
                            "point": s.points[i].tolist(),
                            "normal": s.normals[i].tolist(),
                            "t": float(s.t[i]),
                            "t_deg": math.degrees(s.t[i]),
                            "shape_point": s.shape[i].tolist(),
                            "strip_normal_error_deg": float(s.normal_error_deg[i]),
                            "normal_error_deg": float(self.surface_normal_error_deg[k + i]),
                            "position_error": float(self.surface_point_error[k + i]),
                        }
                        for i in range(len(s.l))
                    ],
                }
                for s, k in zip(self.strips, self._offsets(), strict=True)
            ],
            "bridges": [b.to_dict() for b in self.bridges],
            "patches": [p.to_dict() for p in self.patches],
            "targets": [
                {
                    "name": fam,
                    "objects": [c.to_dict() for c in self.first_contact if c.family == fam],
                }
                for fam in dict.fromkeys(c.family for c in self.first_contact)
            ],
            "checks": {
                "passed": self.passed,
                "strip_normal_error_deg": self.strip_normal_error_deg,
                "max_normal_error_deg": self.max_normal_error_deg,
                "max_position_error": self.max_position_error,
                "tolerances": {
                    "strip_normal_error_deg": tol.STRIP_NORMAL_DEG,
                    "normal_error_deg": tol.SURFACE_NORMAL_DEG,
                    "position_error": tol.SURFACE_POSITION_REL * self.size,
                    "first_contact_normal_deg": tol.FIRST_CONTACT_3D_NORMAL_DEG,
                },
                "surface_fit": self.surface_fit_rows(),
                "first_contact_summary": [
                    {
                        k: None if isinstance(v, float) and math.isnan(v) else v
                        for k, v in row.items()
                    }
                    for row in self.summary_rows()
                ],
                "first_contact": [c.to_dict() for c in self.first_contact],
                **({} if self.margin is None else {"margin": self.margin.to_dict()}),
                **({} if self.holds is None else {"hold": hold_section(self.holds)}),
                "curvature": self._curvature_dict(),
                "touch_spread": touch_spreads(self.first_contact),
                **(
                    {"contact_curvature": contact_curvature_section(self.contact_bends)}
                    if self.contact_bends
                    else {}
                ),
                "stage_times_s": self.stage_times,
                "warnings": list(self.warnings),
            },
            **({} if self.simulation is None else {"simulation": self.simulation}),
            **({"meshes": [mesh_section(m) for m in self.meshes]} if self.meshes else {}),
        }

    def _curvature_dict(self) -> dict:
        """design.json's ``checks.curvature``: the tightest bends, and the task's
        ``min_radius`` with its verdict when it has one."""
        out = self.curvature.to_dict()
        if self.min_radius is not None:
            out.update(min_radius=self.min_radius, passed=self.curvature_passed)
        return out

    def _offsets(self) -> list[int]:
        out, k = [], 0
        for s in self.strips:
            out.append(k)
            k += len(s.l)
        return out

    def to_json(self, as_dict: dict | None = None) -> str:

        return design_text(as_dict or self.to_dict())


def surface_section(surface) -> dict:
    """design.json's ``surface``: its mesh for viewers, and the spline itself (knots and
    coefficients), from which every export rebuilds the finger."""
    verts, faces = surface.mesh(*tol.SURFACE_EXPORT_GRID)
    return {
        "vertices": verts.tolist(),
        "faces": faces.tolist(),
        "outline": list(surface.outline),
        "taper": None if surface.taper is None else list(surface.taper),
        "knots_y": surface.knots_y.tolist(),
        "knots_z": surface.knots_z.tolist(),
        "coefficients": surface.coefficients.tolist(),
    }


def hold_section(holds) -> dict:
    """design.json's ``checks.hold``: the holding analysis per grasp (objects, held under
    gravity in all six directions, against the four pushes, the least epsilon) and per
    sampled object (each load's verdict, margin and the force it needs)."""
    return {
        "summary": hold_summary(holds),
        "objects": [h.to_dict() for h in holds],
    }


def mesh_section(objects) -> dict:
    """One row of design.json's ``meshes``: a mesh grasp's object as its strip's finger sees
    it (finger 0's frame, on the palm at scale 1; each checked instance's scale and lift
    are its first-contact row's), so that the file alone re-checks and simulates it."""
    m = objects.mesh
    return {
        "family": objects.family,
        "file": objects.label,
        "finger": objects.finger,
        "digest": m.digest,
        "repairs": list(m.repairs),
        "vertices": m.vertices.tolist(),
        "faces": m.faces.tolist(),
    }


def finger_file(task, surface) -> dict:
    """The part of a hand's design file that its finger's exports read (name, units, joint,
    hand and surface), before the finger is checked: the STEP can be made beside the
    verification."""
    return {
        "schema": SCHEMA,
        "name": task.name,
        "units": task.units,
        "size": task.size,
        "mechanism": task.mechanism_spec.to_dict(),
        "hand": task.hand_spec.to_dict(),
        "surface": surface_section(surface),
    }


def hand_design(
    task, solution, objects: list | None = None, grid: int | None = None, hold: bool | None = None
) -> HandDesign:
    """Check a hand's synthesised finger (:class:`shapecli.synth.hand.HandSolution`): the
    surface at every strip sample and patch point, every object's first contact
    (``objects``: only these, and ``grid``: screened on that many configurations, e.g.
    the samples on a coarser grid when the design search screens), and whether the hand
    holds each sampled object it touches (``hold``; default: unless only some objects are
    checked, as the search's screen does)."""
    times = dict(solution.stage_times)
    mark = time.perf_counter()
    surface = solution.surface
    point_error, normal_error = surface_fit_errors(surface, solution.strips)
    patch_fits = [patch_fit(surface, p) for p in solution.patches]
    mechanism = task.mechanism_spec.to_dict()
    body = finger_body(surface, mechanism, task.hand_spec.part.to_dict())
    setting = HandSetting.of(task)
    if objects is not None:
        setting = replace(setting, objects=objects)
    if grid is not None:
        setting = replace(setting, grid=grid)
    checks = first_contact_checks(setting, surface, body)
    holds = None
    if hold if hold is not None else objects is None:
        holds = hand_holds(setting, checks, _conditions(task))
    times["verification"] = time.perf_counter() - mark
    return HandDesign(
        name=task.name,
        units=task.units,
        mechanism=mechanism,
        hand=task.hand_spec.to_dict(),
        size=task.size,
        strips=solution.strips,
        bridges=solution.bridges,
        patches=patch_fits,
        surface=surface,
        surface_point_error=point_error,
        surface_normal_error_deg=normal_error,
        first_contact=checks,
        stage_times=times,
        margin=hand_margin(task.mechanism, surface, checks, task.size) if checks else None,
        simulation=task.simulation.to_dict() if task.simulation is not None else None,
        meshes=[o for o in setting.objects if isinstance(o, MeshObjects)],
        holds=holds,
        min_radius=task.min_radius,
        contact_bends=contact_bends(
            surface,
            {s.name: s.shape for s in solution.strips},
            task.hand.objects,
            contact_curvature_bounds(task.hand_spec.to_dict()),
        ),
    )


def _conditions(task) -> HoldConditions:
    return HoldConditions.of(
        None if task.simulation is None else task.simulation.to_dict(), task.units
    )


def hand_holds_of(
    task, design: HandDesign, objects: list | None = None, screen: bool = False
) -> list:
    """The holding analysis of a checked hand design's sampled objects (``objects``: those
    it was closed on, as :func:`hand_design` took them): what :func:`hand_design` adds with
    ``hold``; with ``screen`` (the design search's, once a candidate's contacts pass)
    margins of 1 or more as lower bounds and the epsilons only when every object is held
    under gravity (:func:`shapecli.checks.hand_hold.hand_holds`)."""
    setting = HandSetting.of(task)
    if objects is not None:
        setting = replace(setting, objects=objects)
    return hand_holds(setting, design.first_contact, _conditions(task), screen=screen)
