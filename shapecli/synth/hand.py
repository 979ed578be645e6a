"""Spatial synthesis of the MLab Hand's finger (issue "Spatial synthesis"; thesis §8.2.3).

Stages: every grasp's strip on finger 0 (exact ODE, :mod:`shapecli.synth.spatial`), one
working surface through all strips (:mod:`shapecli.geometry.surface`), the surface checked at every
strip sample (point and normal), then the first-contact check: finger 0 closed on every
sphere of every grasp, sampled and between (:mod:`shapecli.checks.first_contact3d`). By the hand's
symmetry (objects on the palm's axis) fingers 1 and 2 make the same contacts turned by
120 and 240 deg.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.polyline import angle_between

__all__ = ["HandDesign", "SphereCheck", "first_contact_checks", "summary_rows", "synthesize_hand"]


@dataclass(frozen=True)
class SphereCheck:
    """One sphere's simulated first contact on finger 0 against its plan."""

    family: str
    grasp: str
    radius: float
    centre: NDArray[np.float64]
    sampled: bool
    t: float
    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    planned_point: NDArray[np.float64]
    planned_normal: NDArray[np.float64]
    normal_error_deg: float
    through_centre_deg: float
    point_error: float
    ok: bool
    reason: str
    axis: NDArray[np.float64] | None = None
    kind: str = ""  # "sphere", "cylinder" or "prism" (set from ``axis`` when empty)
    extra: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        def f(x):
            return float(x) if math.isfinite(x) else None

        return {
            "family": self.family,
            "grasp": self.grasp,
            "type": self.kind or ("sphere" if self.axis is None else "cylinder"),
            **({} if self.axis is None or self.kind else {"axis": self.axis.tolist()}),
            "center": self.centre.tolist(),
            ("side" if self.kind == "prism" else "radius"): self.radius,
            **self.extra,
            "sampled": self.sampled,
            "ok": self.ok,
            "t_deg": f(math.degrees(self.t)) if math.isfinite(self.t) else None,
            "point": [f(x) for x in self.point],
            "normal": [f(x) for x in self.normal],
            "planned_point": self.planned_point.tolist(),
            "planned_normal": self.planned_normal.tolist(),
            "normal_error_deg": f(self.normal_error_deg),
            "through_centre_deg": f(self.through_centre_deg),
            "point_error": f(self.point_error),
            "reason": self.reason,
        }


@dataclass(frozen=True)
class HandDesign:
    """The finger's working surface with its proof (DESIGN.md §4, spatial)."""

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
    warnings: list = field(default_factory=list)
    angular: bool = True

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
    def passed(self) -> bool:
        return (
            self.strip_normal_error_deg <= tol.STRIP_NORMAL_DEG
            and self.max_normal_error_deg <= tol.SURFACE_NORMAL_DEG
            and self.max_position_error <= tol.SURFACE_POSITION_REL * self.size
            and self.first_contact_failed == 0
        )

    def summary_rows(self) -> list[dict]:
        return summary_rows(self.first_contact)

    def surface_fit_rows(self) -> list[dict]:
        """Per strip: the worst normal and point error of the fitted surface at its samples
        (the issue's bar: 0.25 deg and 0.01 in, reported per grasp type)."""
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
        verts, faces = self.surface.mesh(*tol.SURFACE_EXPORT_GRID)
        return {
            "schema": "shapecli.design/1",
            "name": self.name,
            "units": self.units,
            "size": self.size,
            "method": "exact",
            "mechanism": self.mechanism,
            "hand": self.hand,
            "surface": {
                "vertices": verts.tolist(),
                "faces": faces.tolist(),
                "outline": list(self.surface.outline),
                "taper": None if self.surface.taper is None else list(self.surface.taper),
                "knots_y": self.surface.knots_y.tolist(),
                "knots_z": self.surface.knots_z.tolist(),
                "coefficients": self.surface.coefficients.tolist(),
            },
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
                "first_contact_summary": self.summary_rows(),
                "first_contact": [c.to_dict() for c in self.first_contact],
                "stage_times_s": self.stage_times,
                "warnings": list(self.warnings),
            },
        }

    def _offsets(self) -> list[int]:
        out, k = [], 0
        for s in self.strips:
            out.append(k)
            k += len(s.l)
        return out

    def to_json(self, as_dict: dict | None = None) -> str:
        import json

        return json.dumps(as_dict or self.to_dict(), indent=1, allow_nan=False) + "\n"


def summary_rows(checks: list[SphereCheck]) -> list[dict]:
    """Per strip: objects checked, failures, worst errors (NaN-safe: a never-touched object
    counts as failed and does not hide the others' errors)."""

    def worst(values) -> float:
        finite = [v for v in values if math.isfinite(v)]
        return max(finite) if finite else math.nan

    out = []
    for fam in dict.fromkeys(c.family for c in checks):
        mine = [c for c in checks if c.family == fam]
        out.append(
            {
                "family": fam,
                "grasp": mine[0].grasp,
                "objects": len(mine),
                "failed": sum(not c.ok for c in mine),
                "max_normal_error_deg": worst(c.normal_error_deg for c in mine),
                "max_through_centre_deg": worst(c.through_centre_deg for c in mine),
                "max_point_error": worst(c.point_error for c in mine),
            }
        )
    return out


def synthesize_hand(task) -> HandDesign:
    """Strips, surface, surface check and first contact for a ``hand`` task."""
    from shapecli.errors import InfeasibleFamily
    from shapecli.geometry.surface import SurfaceError, fit_surface
    from shapecli.synth.centre_line import solve_centre_line
    from shapecli.synth.spatial import solve_patch, solve_strip

    times = {"targets": task.hand.seconds}  # planned when the task was loaded
    started = time.perf_counter()
    centre = solve_centre_line(task.mechanism, task.families, task.starts, task.size)
    for fam, start in zip(task.families, centre.starts, strict=True):
        if start is None:
            raise InfeasibleFamily(
                fam.name,
                0,
                "it lies off the finger's centre plane, so no bridge can choose its start",
                "give this grasp a start_deg",
            )
    strips = [
        solve_strip(task.mechanism, fam, start, task.size)
        for fam, start in zip(task.families, centre.starts, strict=True)
    ]
    patches = [
        solve_patch(name, task.mechanism, P, N, t0) for name, P, N, t0 in task.hand.patches or []
    ]
    times["strips"] = time.perf_counter() - started
    hand = task.model.hand
    bridges = list(centre.bridges)
    lead = _lead(task, strips, hand)
    if lead is not None:
        bridges.insert(0, lead)
    points = np.concatenate([s.shape for s in strips] or [np.zeros((0, 3))])
    normals = np.concatenate([s.shape_normals for s in strips] or [np.zeros((0, 3))])
    # the fit's pieces: the strips, the bridges joining the centre-line strips
    # (synth.centre_line) and each patch row (fixed lam), each a curve of its own for the
    # knots' turning measure
    pieces = (
        [(s.shape, s.shape_normals) for s in strips]
        + [(b.points, b.normals) for b in bridges]
        + [row for p in patches for row in zip(p.shape, p.shape_normals, strict=True)]
    )
    fit_points = np.concatenate([p for p, _ in pieces])
    fit_normals = np.concatenate([n for _, n in pieces])
    groups = np.concatenate([np.full(len(p), k) for k, (p, _) in enumerate(pieces)])
    half = 0.5 * hand.outline.width
    z_span = hand.outline.z or (float(fit_points[:, 2].min()), float(fit_points[:, 2].max()))
    mark = time.perf_counter()
    try:
        surface = fit_surface(
            fit_points,
            fit_normals,
            (-half, half, *z_span),
            tuple(hand.surface.intervals),
            hand.surface.smoothing,
            task.size,
            taper=hand.outline.taper(z_span),
            groups=groups,
            crown=_crown(strips, task.hand.crowns),
            crown_curvature=(
                0.0 if hand.surface.crown_radius is None else 1.0 / hand.surface.crown_radius
            ),
            # the lead keeps the strip's curvature only at the junction: let it jump there
            breaks=() if lead is None else (float(lead.points[-1, 2]),),
        )
    except SurfaceError as e:
        raise _located_surface_error(e, [p for p, _ in pieces], strips, bridges, patches) from None
    on = surface.point(points[:, 1], points[:, 2])
    point_error = np.abs(on[:, 0] - points[:, 0])
    normal_error = np.degrees(angle_between(surface.normal(points[:, 1], points[:, 2]), normals))
    patch_fits = [_patch_fit(surface, p) for p in patches]
    times["surface fit"] = time.perf_counter() - mark
    mark = time.perf_counter()
    from shapecli.checks.body import finger_body

    body = finger_body(
        surface, task.model.mechanism.model_dump(mode="json"), hand.part.model_dump(mode="json")
    )
    checks = first_contact_checks(task, surface, body)
    times["verification"] = time.perf_counter() - mark
    design = HandDesign(
        name=task.name,
        units=task.units,
        mechanism=task.model.mechanism.model_dump(mode="json"),
        hand=hand.model_dump(mode="json"),
        size=task.size,
        strips=strips,
        bridges=bridges,
        patches=patch_fits,
        surface=surface,
        surface_point_error=point_error,
        surface_normal_error_deg=normal_error,
        first_contact=checks,
        stage_times=times,
    )
    failed = [c for c in checks if not c.ok]
    if failed:
        design.warnings.append(
            f"{len(failed)} of {len(checks)} objects fail their first contact; first: "
            f"{failed[0].grasp} {'side' if failed[0].kind == 'prism' else 'r'} = "
            f"{failed[0].radius:.6g}: {failed[0].reason}"
        )
    return design


def _lead(task, strips, hand):
    """The centre line's lead into its lowest strip (:func:`shapecli.synth.centre_line.lead_in`)
    where the task's outline reaches below every centre-line strip and bridge; else None."""
    from shapecli.synth.centre_line import in_joint_plane, lead_in

    if hand.outline.z is None:
        return None
    on = [
        s
        for s, f in zip(strips, task.families, strict=True)
        if in_joint_plane(task.mechanism, f, task.size)
    ]
    if not on:
        return None
    low = min(on, key=lambda s: float(s.shape[:, 2].min()))
    z_low = float(hand.outline.z[0])
    if z_low >= float(low.shape[:, 2].min()) - tol.VERIFY_POSITION_REL * task.size:
        return None
    return lead_in(
        task.mechanism,
        low.name,
        low.shape,
        low.shape_normals,
        z_low,
        math.radians(hand.surface.lead_deg),
    )


def _located_surface_error(error, pieces, strips, bridges, patches):
    """The fit's refusal, naming the strip (and sample), bridge or patch it concerns."""
    from shapecli.errors import InfeasibleFamily
    from shapecli.geometry.surface import SurfaceError

    names = (
        [s.name for s in strips]
        + [f"bridge {b.name}" for b in bridges]
        + [f"patch {p.name}" for p in patches for _ in p.shape]
    )
    index = getattr(error, "index", None)
    if index is not None:
        ends = np.cumsum([len(p) for p in pieces])
        k = int(np.searchsorted(ends, index, side="right"))
        sample = index - (int(ends[k - 1]) if k else 0)
        if k < len(strips):  # a strip: located at its grasp or contact in the task file
            return InfeasibleFamily(
                strips[k].name,
                sample,
                str(error),
                "move this grasp's contacts, its start, or the finger's outline",
            )
        return SurfaceError(f"hand.outline: {names[k]}: {error}")
    return SurfaceError(f"hand.outline: {error}")


@dataclass(frozen=True)
class PatchFit:
    """An explicit patch (:class:`shapecli.synth.spatial.PatchSolution`) and how the fitted
    surface holds it: worst normal (deg) and point errors over its grid."""

    patch: object
    normal_error_deg: float
    point_error: float

    def to_dict(self) -> dict:
        p = self.patch
        return {
            "name": p.name,
            "t_deg": np.degrees(p.t).tolist(),
            "shape": p.shape.tolist(),
            "gradient_residual": p.gradient_residual,
            "mapped_normal_error_deg": float(p.normal_error_deg.max()),
            "normal_error_deg": self.normal_error_deg,
            "position_error": self.point_error,
        }


def _patch_fit(surface, patch) -> PatchFit:
    pts = patch.shape.reshape(-1, 3)
    nrm = patch.shape_normals.reshape(-1, 3)
    on = surface.point(pts[:, 1], pts[:, 2])
    normal = np.degrees(angle_between(surface.normal(pts[:, 1], pts[:, 2]), nrm))
    return PatchFit(patch, float(normal.max()), float(np.abs(on[:, 0] - pts[:, 0]).max()))


def _crown(strips, crowns):
    """The surface fit's curvature-across rows for the strips that ask for one (pinch)."""
    picked = [(s, k) for s, k in zip(strips, crowns or [None] * len(strips), strict=True) if k]
    if not picked:
        return None
    points = np.concatenate([s.shape for s, _ in picked])
    normals = np.concatenate([s.shape_normals for s, _ in picked])
    kappa = np.concatenate([np.full(len(s.shape), k) for s, k in picked])
    return points, kappa, normals[:, 1] / -normals[:, 0]


def _sector_overrun_deg(task, verts: NDArray, t: float, side: float | None = None) -> float:
    """How far (deg) finger 0's working surface (``verts`` (n, 3) at t = 0) at
    configuration t reaches past its own sector of the palm (|azimuth| <= 180 deg /
    fingers; with ``side`` +-1 only towards that side's neighbour): where it does, the
    identical fingers beside it, turned by the same t, can collide with it (0: clear)."""
    from shapecli.mechanisms.base import apply

    fingers = int(task.model.hand.fingers)
    if fingers == 1 or not math.isfinite(t):
        return 0.0
    X = apply(task.mechanism.pose(t), verts)
    azimuth = np.arctan2(X[:, 1], X[:, 0])
    azimuth = np.abs(azimuth) if side is None else side * azimuth
    return float(max(0.0, np.degrees(azimuth).max() - 180.0 / fingers))


def first_contact_checks(task, surface, body=None) -> list[SphereCheck]:
    """Finger 0 closed on every object of ``task.hand.objects`` (``task``: anything with
    ``mechanism``, ``size``, ``hand.objects`` and ``model.hand.fingers``).

    With ``body`` (:func:`shapecli.checks.body.finger_body`: the finger solid and points on
    its boundary) an object the rest of the part reaches first fails, and where a closed
    finger leaves its sector of the palm the fingers' solids are intersected (a collision
    fails); without it leaving the sector fails (the conservative screen)."""
    checks = _surface_checks(task, surface)
    if body is None:
        return [_fail_on_sector(c) for c in checks]
    solid, points = body
    checks = _body_checks(task, points, checks)
    return _collision_checks(task, solid, checks)


def _fail_on_sector(check: SphereCheck) -> SphereCheck:
    from dataclasses import replace

    overrun = check.extra.get("sector_overrun_deg", 0.0)
    if not check.ok or not overrun > 0.0:
        return check
    neighbour = "the other pinching finger" if check.kind == "prism" else "the fingers beside it"
    return replace(check, ok=False, reason=_sector_reason(overrun, neighbour))


def _finger_configurations(task, checks: list[SphereCheck], k: int) -> list[float]:
    """Each finger's configuration when closed on the object of ``checks[k]``: its own
    strip's first touch where the grasp has one per finger ("NAME.fingerJ"), a pinch's
    finger 0 where it first touches the prism (t_min if it misses), else the same t."""
    fingers = int(task.model.hand.fingers)
    check = checks[k]
    base, _, own = check.family.rpartition(".finger")
    if not (base and own.isdigit()):
        return [check.t] * fingers
    index = sum(1 for c in checks[:k] if c.family == check.family)
    out = []
    for j in range(fingers):
        mine = [c for c in checks if c.family == f"{base}.finger{j}"]
        if mine:
            out.append(mine[index].t)
        elif check.kind == "prism":
            f0 = check.extra.get("finger0")
            out.append(math.radians(f0["t_deg"]) if f0 else task.mechanism.travel[0])
        else:
            out.append(check.t)
    return out


def _collision_checks(task, solid, checks: list[SphereCheck]) -> list[SphereCheck]:
    """Where the sector screen flags a closed finger, intersect the fingers' solids at
    their configurations: an overlap of more than ``COLLISION_VOLUME_REL`` x size^3 fails."""
    from dataclasses import replace

    fingers = int(task.model.hand.fingers)
    limit = tol.COLLISION_VOLUME_REL * task.size**3
    out = list(checks)
    for k, c in enumerate(checks):
        if not c.ok or not c.extra.get("sector_overrun_deg", 0.0) > 0.0 or fingers == 1:
            continue
        ts = _finger_configurations(task, checks, k)
        placed = [
            _placed(solid, task.mechanism, t, 2 * math.pi * j / 3)
            for j, t in enumerate(ts)
            if math.isfinite(t)
        ]
        worst, pair = 0.0, None
        for a in range(len(placed)):
            for b in range(a + 1, len(placed)):
                v = float((placed[a] ^ placed[b]).volume())
                if v > worst:
                    worst, pair = v, (a, b)
        if worst > limit:
            out[k] = replace(
                c,
                ok=False,
                reason=(
                    f"closed on it, fingers {pair[0]} and {pair[1]} overlap ({worst:.3g} "
                    f"{'cubic units' if not task.units else task.units + '^3'}): they collide"
                ),
            )
    return out


def _placed(solid, mechanism, t: float, phi: float):
    """The finger solid at configuration t, turned to azimuth phi about the palm's axis."""
    from shapecli.targets.mlab_hand import rz

    A = mechanism.pose(t)
    Rz = rz(phi)
    M = np.hstack([Rz @ A[:3, :3], (Rz @ A[:3, 3])[:, None]])
    return solid.transform(M.tolist())


def _body_checks(task, body: NDArray, checks: list[SphereCheck]) -> list[SphereCheck]:
    """Fail the objects that the finger's body (:mod:`shapecli.checks.body`) enters before
    its working surface touches them."""
    from dataclasses import replace

    from shapecli.checks.body import body_first_touch

    out = list(checks)
    index = {}
    for k, c in enumerate(checks):
        index.setdefault(c.family, []).append(k)
    for obj in task.hand.objects:
        ks = index.get(obj.family, [])
        before = np.array([checks[k].t for k in ks])
        early = body_first_touch(task.mechanism, body, obj, before)
        for k, tb in zip(ks, early, strict=True):
            if math.isfinite(tb) and checks[k].ok:
                t = checks[k].t
                when = f"t = {math.degrees(t):.4g} deg" if math.isfinite(t) else "never"
                out[k] = replace(
                    checks[k],
                    ok=False,
                    reason=(
                        f"the finger's body (its back, sides, web or hub) reaches it at t = "
                        f"{math.degrees(tb):.4g} deg, before the working surface does ({when})"
                    ),
                )
    return out


def _surface_checks(task, surface) -> list[SphereCheck]:
    from shapecli.checks.first_contact3d import first_touch_spheres
    from shapecli.targets.mlab_hand import BoxObjects

    out = []
    limit = tol.FIRST_CONTACT_3D_NORMAL_DEG
    sector_verts = surface.grid(*tol.FIRST_CONTACT_3D_COARSE)[0].reshape(-1, 3)
    boxes = [o for o in task.hand.objects if isinstance(o, BoxObjects)]
    if boxes:
        out += _pinch_checks(task, surface, boxes, sector_verts)
    for obj in task.hand.objects:
        if isinstance(obj, BoxObjects):
            continue
        touch = first_touch_spheres(task.mechanism, surface, obj.centres, obj.radii, axes=obj.axes)
        for i in range(len(obj.radii)):
            t = float(touch.t[i])
            if math.isfinite(t):
                ne = math.degrees(float(angle_between(touch.normal[i], obj.planned_normals[i])))
                radial = obj.centres[i] - touch.point[i]
                if obj.axes is not None:  # a cylinder: towards its axis, square to it
                    radial = radial - float(radial @ obj.axes[i]) * obj.axes[i]
                tc = math.degrees(float(angle_between(touch.normal[i], radial)))
                pe = float(np.linalg.norm(touch.point[i] - obj.planned_points[i]))
            else:
                ne = tc = pe = math.nan
            overrun = _sector_overrun_deg(task, sector_verts, t)
            reason = _unreached(
                "sphere" if obj.axes is None else "cylinder", bool(touch.overlapping[i]), t
            )
            if not reason and (
                ne > limit or tc > limit or pe > tol.SURFACE_POSITION_REL * task.size
            ):
                reason = (
                    f"first touched {pe:.3g} from the planned point, normal {ne:.3g} deg off "
                    f"the plan and {tc:.3g} deg off the centre (limit {limit:g} deg)"
                )
            out.append(
                SphereCheck(
                    obj.family,
                    obj.grasp,
                    float(obj.radii[i]),
                    obj.centres[i],
                    bool(obj.sampled[i]),
                    t,
                    touch.point[i],
                    touch.normal[i],
                    obj.planned_points[i],
                    obj.planned_normals[i],
                    ne,
                    tc,
                    pe,
                    reason == "",
                    reason,
                    None if obj.axes is None else obj.axes[i],
                    "",
                    {
                        "sector_overrun_deg": overrun,
                        **({"finger": obj.finger} if obj.finger else {}),
                    },
                )
            )
    return out


def _unreached(what: str, overlapping: bool, t: float) -> str:
    """Why an object is not even reached ("" when it is): it overlaps the open finger, or
    is never touched."""
    if overlapping:
        return f"the {what} already overlaps the open finger at t_min"
    if not math.isfinite(t):
        return f"the finger never touches the {what} within its travel"
    return ""


def _sector_reason(overrun: float, neighbour: str) -> str:
    return (
        f"closed on it, the finger reaches {overrun:.3g} deg past its sector of the palm: it "
        f"would collide with {neighbour}"
    )


_FACES = ("+x", "-x", "+y", "-y", "+z", "-z")  # first_touch_boxes' face order, prism axes


def _pinch_checks(task, surface, boxes, sector_verts) -> list[SphereCheck]:
    """Fingers 1 and 2 closed on every prism (each as finger 0 on the turned prism), the
    two contact normals' opposition in W, and what finger 0 does: closed on the same
    prism, where it first touches it (or that it misses it within its travel)."""
    from shapecli.checks.first_contact3d import first_touch_boxes
    from shapecli.targets.mlab_hand import HandGeometry, rz

    geometry = HandGeometry()
    limit = tol.FIRST_CONTACT_3D_NORMAL_DEG
    touches = {
        o.family: first_touch_boxes(task.mechanism, surface, o.centres, o.half_sizes, o.box_axes)
        for o in boxes
    }
    world_normals = {
        o.family: touches[o.family].normal @ rz(geometry.azimuths[o.finger]).T for o in boxes
    }
    # finger 0 on the same prisms in W (the first pinch family's prisms turned back by phi)
    first = boxes[0]
    Rz = rz(geometry.azimuths[first.finger])
    world_centres = first.centres @ Rz.T
    world_axes = np.einsum("ij,kjl->kil", Rz, first.box_axes)
    finger0 = first_touch_boxes(
        task.mechanism, surface, world_centres, first.half_sizes, world_axes
    )
    out = []
    for o in boxes:
        touch = touches[o.family]
        partner = next((b for b in boxes if b.grasp == o.grasp and b.finger != o.finger), None)
        for i in range(len(o.sides)):
            t = float(touch.t[i])
            if math.isfinite(t):
                ne = math.degrees(float(angle_between(touch.normal[i], o.planned_normals[i])))
                pe = float(np.linalg.norm(touch.point[i] - o.planned_points[i]))
                other = None if partner is None else world_normals[partner.family][i]
                opp = (
                    math.degrees(float(angle_between(world_normals[o.family][i], -other)))
                    if other is not None and np.all(np.isfinite(other))
                    else math.nan
                )
            else:
                ne = pe = opp = math.nan
            # the finger beside it at the same configuration is the other pinching finger
            # (finger 1's is on its +y side, finger 2's on its -y side)
            side = 1.0 if o.finger == 1 else -1.0
            overrun = _sector_overrun_deg(task, sector_verts, t, side)
            t0 = float(finger0.t[i])
            extra = {
                "finger": o.finger,
                "sector_overrun_deg": overrun,
                "half_sizes": o.half_sizes[i].tolist(),
                "box_axes": o.box_axes[i].tolist(),
                "opposite_deg": None if not math.isfinite(opp) else opp,
                "face": _FACES[int(touch.face[i])] if math.isfinite(t) else None,
                "finger0": (
                    {"t_deg": math.degrees(t0), "face": _FACES[int(finger0.face[i])]}
                    if math.isfinite(t0)
                    else None
                ),
            }
            reason = _unreached("prism", bool(touch.overlapping[i]), t)
            off = ne > limit or pe > tol.SURFACE_POSITION_REL * task.size or not opp <= limit
            if not reason and off:
                reason = (
                    f"first touched {pe:.3g} from the planned point ({extra['face']} face), "
                    f"normal {ne:.3g} deg off the plan and {opp:.3g} deg from opposite the "
                    f"other finger's (limit {limit:g} deg)"
                )
            out.append(
                SphereCheck(
                    o.family,
                    o.grasp,
                    float(o.sides[i]),
                    o.centres[i],
                    bool(o.sampled[i]),
                    t,
                    touch.point[i],
                    touch.normal[i],
                    o.planned_points[i],
                    o.planned_normals[i],
                    ne,
                    opp,
                    pe,
                    reason == "",
                    reason,
                    None,
                    "prism",
                    extra,
                )
            )
    return out
