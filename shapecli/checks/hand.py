"""The hand's first-contact checks (thesis §8.2): finger 0 closed on
every sphere, cylinder and prism of every grasp, sampled and between (the user's meshes:
:mod:`shapecli.checks.hand_mesh`); the finger's whole body closed on them too, its sector
of the palm and the fingers' solids against each other. Each object's verdict is a
:class:`shapecli.checks.hand_object.HandObjectCheck`."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.body import body_first_touch
from shapecli.checks.first_contact3d import first_touch_boxes, first_touch_spheres
from shapecli.checks.hand_mesh import mesh_checks
from shapecli.checks.hand_object import (
    HandObjectCheck,
    sector_overrun_deg,
    sector_reason,
    unreached,
)
from shapecli.geometry.polyline import angle_between
from shapecli.geometry.se3 import rz
from shapecli.targets.hand_frame import FINGER_AZIMUTHS, strip_name, strip_of
from shapecli.targets.hand_objects import BoxObjects, MeshObjects

__all__ = [
    "HandSetting",
    "PatchFit",
    "first_contact_checks",
    "patch_fit",
    "surface_fit_errors",
]


@dataclass(frozen=True)
class HandSetting:
    """What the hand's checks need of a task: finger 0's joint, the task's size and units,
    the objects to close on (:mod:`shapecli.targets.mlab_hand`), how many fingers and how
    many configurations the first touches are screened on."""

    mechanism: object
    size: float
    objects: list
    fingers: int
    units: str = ""
    grid: int = tol.FIRST_CONTACT_GRID  # configurations screened (coarser: the search)

    @classmethod
    def of(cls, task) -> HandSetting:
        """The setting of a resolved hand task."""
        return cls(
            task.mechanism, task.size, task.hand.objects, int(task.hand_spec.fingers), task.units
        )


def surface_fit_errors(surface, strips) -> tuple[NDArray, NDArray]:
    """The fitted surface at every strip sample: point errors (along x) and normal errors
    (deg), in strip order."""
    points = np.concatenate([s.shape for s in strips] or [np.zeros((0, 3))])
    normals = np.concatenate([s.shape_normals for s in strips] or [np.zeros((0, 3))])
    on = surface.point(points[:, 1], points[:, 2])
    point_error = np.abs(on[:, 0] - points[:, 0])
    normal_error = np.degrees(angle_between(surface.normal(points[:, 1], points[:, 2]), normals))
    return point_error, normal_error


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


def patch_fit(surface, patch) -> PatchFit:
    pts = patch.shape.reshape(-1, 3)
    nrm = patch.shape_normals.reshape(-1, 3)
    on = surface.point(pts[:, 1], pts[:, 2])
    normal = np.degrees(angle_between(surface.normal(pts[:, 1], pts[:, 2]), nrm))
    return PatchFit(patch, float(normal.max()), float(np.abs(on[:, 0] - pts[:, 0]).max()))


def first_contact_checks(setting, surface, body=None) -> list[HandObjectCheck]:
    """Finger 0 closed on every object of ``setting.objects`` (a :class:`HandSetting`).

    With ``body`` (:func:`shapecli.checks.body.finger_body`: the finger solid and points on
    its boundary) an object the rest of the part reaches first fails, and where a closed
    finger leaves its sector of the palm the fingers' solids are intersected (a collision
    fails); without it leaving the sector fails (the conservative screen)."""
    checks = _surface_checks(setting, surface)
    if body is None:
        return [_fail_on_sector(c) for c in checks]
    solid, points = body
    checks = _body_checks(setting, points, checks)
    return _collision_checks(setting, solid, checks)


def _fail_on_sector(check: HandObjectCheck) -> HandObjectCheck:

    overrun = check.extra.get("sector_overrun_deg", 0.0)
    if not check.ok or not overrun > 0.0:
        return check
    neighbour = "the other pinching finger" if check.kind == "prism" else "the fingers beside it"
    return replace(check, ok=False, reason=sector_reason(overrun, neighbour))


def _finger_configurations(setting, checks: list[HandObjectCheck], k: int) -> list[float]:
    """Each finger's configuration when closed on the object of ``checks[k]``: its own
    strip's first touch where the grasp has one per finger ("NAME.fingerJ"), a pinch's
    finger 0 where it first touches the prism (t_min if it misses), else the same t."""
    fingers = setting.fingers
    check = checks[k]
    grasp = strip_of(check.family, check.finger)
    if grasp == check.family:  # one strip for every finger
        return [check.t] * fingers
    index = sum(1 for c in checks[:k] if c.family == check.family)
    out = []
    for j in range(fingers):
        mine = [c for c in checks if c.family == strip_name(grasp, j)]
        if mine:
            out.append(mine[index].t)
        elif check.kind == "prism":
            f0 = check.extra.get("finger0")
            out.append(math.radians(f0["t_deg"]) if f0 else setting.mechanism.travel[0])
        else:
            out.append(check.t)
    return out


def _collision_checks(setting, solid, checks: list[HandObjectCheck]) -> list[HandObjectCheck]:
    """Where the sector screen flags a closed finger, intersect the fingers' solids at
    their configurations: an overlap of more than ``COLLISION_VOLUME_REL`` x size^3 fails."""

    fingers = setting.fingers
    limit = tol.COLLISION_VOLUME_REL * setting.size**3
    out = list(checks)
    for k, c in enumerate(checks):
        if not c.ok or not c.extra.get("sector_overrun_deg", 0.0) > 0.0 or fingers == 1:
            continue
        ts = _finger_configurations(setting, checks, k)
        placed = [
            _placed(solid, setting.mechanism, t, 2 * math.pi * j / 3)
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
                    f"{'cubic units' if not setting.units else setting.units + '^3'}): they collide"
                ),
            )
    return out


def _placed(solid, mechanism, t: float, phi: float):
    """The finger solid at configuration t, turned to azimuth phi about the palm's axis."""

    A = mechanism.pose(t)
    Rz = rz(phi)
    M = np.hstack([Rz @ A[:3, :3], (Rz @ A[:3, 3])[:, None]])
    return solid.transform(M.tolist())


def _body_checks(setting, body: NDArray, checks: list[HandObjectCheck]) -> list[HandObjectCheck]:
    """Fail the objects that the finger's body (:mod:`shapecli.checks.body`) enters before
    its working surface touches them."""

    out = list(checks)
    index = {}
    for k, c in enumerate(checks):
        index.setdefault(c.family, []).append(k)
    for obj in setting.objects:
        ks = index.get(obj.family, [])
        before = np.array([checks[k].t for k in ks])
        early = body_first_touch(setting.mechanism, body, obj, before, setting.grid)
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


def _surface_checks(setting, surface) -> list[HandObjectCheck]:

    out = []
    limit = tol.FIRST_CONTACT_3D_NORMAL_DEG
    sector_verts = surface.grid(*tol.FIRST_CONTACT_3D_COARSE)[0].reshape(-1, 3)
    boxes = [o for o in setting.objects if isinstance(o, BoxObjects)]
    if boxes:
        out += _pinch_checks(setting, surface, boxes, sector_verts)
    for obj in setting.objects:
        if isinstance(obj, BoxObjects):
            continue
        if isinstance(obj, MeshObjects):
            out += mesh_checks(setting, surface, obj, sector_verts)
            continue
        touch = first_touch_spheres(
            setting.mechanism,
            surface,
            obj.centres,
            obj.radii,
            axes=obj.axes,
            grid_size=setting.grid,
        )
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
            overrun = sector_overrun_deg(setting, sector_verts, t)
            reason = unreached(
                "sphere" if obj.axes is None else "cylinder", bool(touch.overlapping[i]), t
            )
            if not reason and (
                ne > limit or tc > limit or pe > tol.SURFACE_POSITION_REL * setting.size
            ):
                reason = (
                    f"first touched {pe:.3g} from the planned point, normal {ne:.3g} deg off "
                    f"the plan and {tc:.3g} deg off the centre (limit {limit:g} deg)"
                )
            out.append(
                HandObjectCheck(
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


_FACES = ("+x", "-x", "+y", "-y", "+z", "-z")  # first_touch_boxes' face order, prism axes


def _pinch_checks(setting, surface, boxes, sector_verts) -> list[HandObjectCheck]:
    """Fingers 1 and 2 closed on every prism (each as finger 0 on the turned prism), the
    two contact normals' opposition in W, and what finger 0 does: closed on the same
    prism, where it first touches it (or that it misses it within its travel)."""

    limit = tol.FIRST_CONTACT_3D_NORMAL_DEG
    touches = {
        o.family: first_touch_boxes(
            setting.mechanism, surface, o.centres, o.half_sizes, o.box_axes, setting.grid
        )
        for o in boxes
    }
    world_normals = {
        o.family: touches[o.family].normal @ rz(FINGER_AZIMUTHS[o.finger]).T for o in boxes
    }
    # finger 0 on the same prisms in W (the first pinch family's prisms turned back by phi)
    first = boxes[0]
    Rz = rz(FINGER_AZIMUTHS[first.finger])
    world_centres = first.centres @ Rz.T
    world_axes = np.einsum("ij,kjl->kil", Rz, first.box_axes)
    finger0 = first_touch_boxes(
        setting.mechanism, surface, world_centres, first.half_sizes, world_axes, setting.grid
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
            overrun = sector_overrun_deg(setting, sector_verts, t, side)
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
            reason = unreached("prism", bool(touch.overlapping[i]), t)
            off = ne > limit or pe > tol.SURFACE_POSITION_REL * setting.size or not opp <= limit
            if not reason and off:
                reason = (
                    f"first touched {pe:.3g} from the planned point ({extra['face']} face), "
                    f"normal {ne:.3g} deg off the plan and {opp:.3g} deg from opposite the "
                    f"other finger's (limit {limit:g} deg)"
                )
            out.append(
                HandObjectCheck(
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
