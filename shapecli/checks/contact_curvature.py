"""A per-contact curvature bound (thesis §9.2: a curvature constraint "in a very similar
fashion to tangential constraints"): at each sampled sphere's (a hand) or disk's (a planar
target) planned contact, the finger may be hollow (concave towards the object) at most
``max_rel`` times the object's curvature 1 / r, so that an object meant to be touched at a
point is not cradled (osculated, ``max_rel`` 1) or wrapped; or its hollow curvature must
be ``equals`` (1 / length; 0 a flat pad, negative convex) within ``CURVATURE_EQUALS_REL``
of the object's curvature.

The planned contacts of a grasp's (a target's) sampled objects are its strip's (family's)
samples, in order (the shape points, in finger 0's frame). A hand surface's hollow
curvature there is minus its smaller principal curvature (:func:`shapecli.checks.
curvature.principal_curvatures`: negative where it bulges towards the sphere), a planar
profile's minus its signed curvature (:meth:`shapecli.geometry.profile.ProfileCurve.
convex_curvature`) at the point nearest the sample; a convex finger always passes.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from shapecli.checks.curvature import principal_curvatures
from shapecli.checks.shortfall import excess_shortfall, mean_shortfall
from shapecli.diagnostics import Diagnostic, failure
from shapecli.geometry.profile import ProfileCurve
from shapecli.targets.hand_objects import RoundObjects
from shapecli.targets.mlab_hand import grasp_family

__all__ = [
    "CURVATURE_EQUALS_REL",
    "ContactBend",
    "CurvatureBound",
    "contact_bends",
    "planar_contact_bends",
    "contact_curvature_bounds",
    "contact_curvature_failures",
    "contact_curvature_section",
    "contact_curvature_shortfall",
]


# an exact curvature is met within this share of the object's curvature 1 / r: the fitted
# surface's curvature at a contact is within ~2 % of the exact strip's (the MLab cradle
# osculates its 0.75 in sphere to 0.4-1.6 %), the planar profile's within 1e-5
CURVATURE_EQUALS_REL = 0.05


@dataclass(frozen=True)
class CurvatureBound:
    """A contact's curvature constraint: at most ``max_rel`` of the object's, and/or
    exactly ``equals`` (1 / length, hollow positive), either None for none."""

    max_rel: float | None = None
    equals: float | None = None

    @classmethod
    def of(cls, value) -> CurvatureBound:
        """From design.json's form (a mapping) or a model's; a bare number is a ``max_rel``
        (the checks' callers' shorthand: a task file's bare number, an exact curvature, is
        the config model's ``equals`` before it gets here)."""
        if isinstance(value, CurvatureBound):
            return value
        if isinstance(value, bool):
            raise TypeError("a curvature bound is a number or a mapping, not a bool")
        if isinstance(value, int | float):
            return cls(float(value))
        get = value.get if isinstance(value, Mapping) else lambda k: getattr(value, k, None)
        max_rel, equals = get("max_rel"), get("equals")
        return cls(
            None if max_rel is None else float(max_rel), None if equals is None else float(equals)
        )

    def to_dict(self) -> dict:
        return {
            k: v for k, v in (("max_rel", self.max_rel), ("equals", self.equals)) if v is not None
        }


@dataclass(frozen=True)
class ContactBend:
    """One sampled object's planned contact: its strip or family and sample, the object's
    radius, where the contact is on the finger (a hand surface's (y, z) in finger 0's
    frame, a planar profile's (x, y) at t = 0), the finger's hollow curvature there
    (1 / length; negative: convex) and the bound."""

    family: str
    sample: int
    radius: float
    at: tuple[float, float]
    hollow: float
    max_rel: float | None
    kind: str = "sphere"  # or disk (planar)
    equals: float | None = None  # the exact hollow curvature asked (1 / length)

    def where(self, units: str) -> str:
        a, b = self.at
        if self.kind == "sphere":
            return f"y {a:.4g}, z {b:.4g} {units}"
        return f"({a:.4g}, {b:.4g})"

    @property
    def rel(self) -> float:
        """The finger's hollow curvature over the object's (r times it)."""
        return self.hollow * self.radius

    @property
    def miss(self) -> float:
        """How far the hollow curvature is from ``equals``, over the object's (0: none)."""
        return 0.0 if self.equals is None else abs(self.hollow - self.equals) * self.radius

    @property
    def over_bound(self) -> bool:
        """Hollower than ``max_rel`` of the object's curvature (never without a bound)."""
        return self.max_rel is not None and not self.rel <= self.max_rel

    @property
    def off_exact(self) -> bool:
        """Further from ``equals`` than ``CURVATURE_EQUALS_REL`` (never without one)."""
        return self.equals is not None and not self.miss <= CURVATURE_EQUALS_REL

    @property
    def ok(self) -> bool:
        return not (self.over_bound or self.off_exact)

    def to_dict(self) -> dict:
        return {
            "sample": self.sample,
            "radius": self.radius,
            "at": list(self.at),
            "hollow_curvature": self.hollow,
            "rel": self.rel,
            **({} if self.equals is None else {"miss": self.miss}),
            "ok": self.ok,
        }


def contact_curvature_bounds(hand: Mapping) -> dict[str, CurvatureBound]:
    """The bound of each sphere grasp that has one (a ``hand`` section in its task-file
    form, as design.json keeps it): family name -> its :class:`CurvatureBound`."""
    out = {}
    for i, g in enumerate(hand.get("grasps") or []):
        bound = g.get("curvature")
        if bound is not None:
            out[grasp_family(g.get("name"), g["type"], i)] = CurvatureBound.of(bound)
    return out


def contact_bends(surface, shape_points: Mapping, objects, bounds: Mapping) -> list:
    """A :class:`ContactBend` per sampled sphere of each bounded grasp: ``shape_points``
    the strips' sample points on the surface (family -> (k, 3)), ``objects`` the check
    objects (:class:`shapecli.targets.hand_objects.RoundObjects` of spheres are read),
    ``bounds`` :func:`contact_curvature_bounds`."""
    out = []
    for obj in objects:
        if not isinstance(obj, RoundObjects) or obj.axes is not None:
            continue  # spheres only (config refuses a bound on cylinders)
        if obj.family not in bounds:
            continue
        radii = np.asarray(obj.radii, dtype=float)[np.asarray(obj.sampled, dtype=bool)]
        points = np.asarray(shape_points[obj.family], dtype=float)
        if len(points) != len(radii):
            raise ValueError(
                f"{obj.family}: {len(radii)} sampled spheres for {len(points)} strip samples"
            )
        k = principal_curvatures(surface, points[:, 1], points[:, 2])
        bound = CurvatureBound.of(bounds[obj.family])
        out += [
            ContactBend(
                obj.family,
                i,
                float(radii[i]),
                (float(points[i, 1]), float(points[i, 2])),
                float(-k[i, 0]),
                bound.max_rel,
                equals=bound.equals,
            )
            for i in range(len(radii))
        ]
    return out


def planar_contact_bends(points, normals, shape_points: Mapping, targets) -> list:
    """A :class:`ContactBend` (kind ``disk``) per sampled disk (finger 0) of each target
    with a bound (``targets``: the design's target plans or the file's records, each with
    ``name``, ``max_rel`` and ``objects``), on the working profile (``points``,
    ``normals`` at t = 0); ``shape_points`` each family's sample points at t = 0. The
    profile's curvature is taken at its point nearest each sample (Newton on the spline
    from the nearest vertex)."""
    bounded = [t for t in targets if t.max_rel is not None or t.curvature_equals is not None]
    if not bounded:
        return []
    curve = ProfileCurve(points, normals)
    out = []
    for target in bounded:
        disks = [o for o in target.objects if o.sampled and o.finger == 0]
        for family in dict.fromkeys(o.family for o in disks):
            mine = [o for o in disks if o.family == family]
            samples = np.asarray(shape_points[family], dtype=float)
            if len(samples) != len(mine):
                raise ValueError(f"{family}: {len(mine)} sampled disks for {len(samples)} samples")
            u = _nearest(curve, samples)
            hollow = -curve.convex_curvature(u)
            out += [
                ContactBend(
                    family,
                    i,
                    float(o.shape.radius),
                    (float(samples[i, 0]), float(samples[i, 1])),
                    float(hollow[i]),
                    None if target.max_rel is None else float(target.max_rel),
                    "disk",
                    target.curvature_equals,
                )
                for i, o in enumerate(mine)
            ]
    return out


def _nearest(curve: ProfileCurve, q: np.ndarray) -> np.ndarray:
    """The profile parameter nearest each point of ``q`` (k, 2): from the nearest vertex,
    Newton on (C(u) - q) . C'(u) = 0, kept within the profile."""
    i = np.argmin(np.linalg.norm(curve.points[None, :, :] - q[:, None, :], axis=2), axis=1)
    u = curve.u[i]
    for _ in range(4):
        r, d1, d2 = curve.spline(u) - q, curve.d1(u), curve.d2(u)
        step = np.sum(r * d1, axis=1) / (np.sum(d1 * d1, axis=1) + np.sum(r * d2, axis=1))
        u = np.clip(u - step, 0.0, curve.length)
    return u


def contact_curvature_failures(bends: list, units: str) -> list[Diagnostic]:
    """One failure per grasp (target) whose finger is hollower than its bound, or not the
    exact curvature asked, at some sampled object's planned contact: how many, and the
    first, located on the finger."""
    out = []
    for family in dict.fromkeys(b.family for b in bends):
        mine = [b for b in bends if b.family == family]
        failed = [b for b in mine if not b.ok]
        if not failed:
            continue
        b = failed[0]
        where = f"r = {b.radius:.4g} {units} at {b.where(units)}"
        if b.equals is None or b.over_bound:
            message = (
                f"{len(failed)} of {len(mine)} sampled {b.kind}s meet a finger hollower than "
                f"max_rel {b.max_rel:g} of their curvature; first: {where}, the finger's hollow "
                f"curvature {b.hollow:.4g} /{units} is {b.rel:.3g} of the {b.kind}'s, over the "
                f"bound by {b.rel - b.max_rel:.3g}"
            )
        else:
            message = (
                f"{len(failed)} of {len(mine)} sampled {b.kind}s meet a finger whose hollow "
                f"curvature is not the {b.equals:g} /{units} asked (within "
                f"{CURVATURE_EQUALS_REL:g} of the {b.kind}'s curvature); first: {where}, "
                f"{b.hollow:.4g} /{units}, off by {b.miss:.3g} of the {b.kind}'s"
            )
        out.append(failure("grasp" if b.kind == "sphere" else "target", family, message))
    return out


def contact_curvature_shortfall(bends: list) -> float:
    """The mean over the constrained objects of each one's shortfall (0 passing; else the
    decades its ratio exceeds the bound by, or its miss of the exact curvature exceeds
    ``CURVATURE_EQUALS_REL`` by, the larger; :mod:`shapecli.checks.shortfall`)."""
    return mean_shortfall(
        max(
            0.0 if b.max_rel is None else excess_shortfall(b.rel, b.max_rel),
            excess_shortfall(b.miss, CURVATURE_EQUALS_REL) if b.equals is not None else 0.0,
        )
        for b in bends
    )


def contact_curvature_section(bends: list) -> list[dict]:
    """design.json's ``checks.contact_curvature``: per bounded grasp, its bound, the
    sampled spheres checked and failed, the largest ratio and every sphere's row."""
    out = []
    for family in dict.fromkeys(b.family for b in bends):
        mine = [b for b in bends if b.family == family]
        out.append(
            {
                "family": family,
                "max_rel": mine[0].max_rel,
                **({} if mine[0].equals is None else {"equals": mine[0].equals}),
                "checked": len(mine),
                "failed": sum(not b.ok for b in mine),
                "largest_rel": max(b.rel for b in mine),
                "objects": [b.to_dict() for b in mine],
            }
        )
    return out
