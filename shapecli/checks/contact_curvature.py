"""A per-contact curvature bound (thesis §9.2: a curvature constraint "in a very similar
fashion to tangential constraints"): at each sampled sphere's planned contact, the hand's
working surface may be hollow (concave towards the object) at most ``max_rel`` times the
sphere's curvature 1 / r, so that a sphere meant to be touched at a point is not cradled
(osculated, ``max_rel`` 1) or wrapped.

The planned contacts of a sphere grasp's sampled objects are its strip's samples, in
order (the shape points, in finger 0's frame); the surface's hollow curvature there is
minus its smaller principal curvature (:func:`shapecli.checks.curvature.
principal_curvatures`: negative where it bulges towards the sphere), so a convex surface
always passes.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from shapecli.checks.curvature import principal_curvatures
from shapecli.checks.shortfall import excess_shortfall, mean_shortfall
from shapecli.diagnostics import Diagnostic, failure
from shapecli.targets.hand_objects import RoundObjects
from shapecli.targets.mlab_hand import grasp_family

__all__ = [
    "ContactBend",
    "contact_bends",
    "contact_curvature_bounds",
    "contact_curvature_failures",
    "contact_curvature_section",
    "contact_curvature_shortfall",
]


@dataclass(frozen=True)
class ContactBend:
    """One sampled sphere's planned contact: its strip (``family``) and sample, the
    sphere's radius, where the contact is on the surface ((y, z), finger 0's frame), the
    surface's hollow curvature there (1 / length; negative: convex) and the bound."""

    family: str
    sample: int
    radius: float
    at: tuple[float, float]
    hollow: float
    max_rel: float

    @property
    def rel(self) -> float:
        """The surface's hollow curvature over the sphere's (r times it)."""
        return self.hollow * self.radius

    @property
    def ok(self) -> bool:
        return self.rel <= self.max_rel

    def to_dict(self) -> dict:
        return {
            "sample": self.sample,
            "radius": self.radius,
            "at": list(self.at),
            "hollow_curvature": self.hollow,
            "rel": self.rel,
            "ok": self.ok,
        }


def contact_curvature_bounds(hand: Mapping) -> dict[str, float]:
    """The bound of each sphere grasp that has one (a ``hand`` section in its task-file
    form, as design.json keeps it): family name -> ``max_rel``."""
    out = {}
    for i, g in enumerate(hand.get("grasps") or []):
        bound = g.get("curvature")
        if bound is not None:
            out[grasp_family(g.get("name"), g["type"], i)] = float(bound["max_rel"])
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
        out += [
            ContactBend(
                obj.family,
                i,
                float(radii[i]),
                (float(points[i, 1]), float(points[i, 2])),
                float(-k[i, 0]),
                bounds[obj.family],
            )
            for i in range(len(radii))
        ]
    return out


def contact_curvature_failures(bends: list, units: str) -> list[Diagnostic]:
    """One failure per grasp whose surface is hollower than its bound at some sampled
    sphere's planned contact: how many, and the first, located on the surface."""
    out = []
    for family in dict.fromkeys(b.family for b in bends):
        mine = [b for b in bends if b.family == family]
        failed = [b for b in mine if not b.ok]
        if not failed:
            continue
        b = failed[0]
        out.append(
            failure(
                "grasp",
                family,
                f"{len(failed)} of {len(mine)} sampled spheres meet a surface hollower than "
                f"max_rel {b.max_rel:g} of their curvature; first: r = {b.radius:.4g} {units} "
                f"at y {b.at[0]:.4g}, z {b.at[1]:.4g} {units}, the surface's hollow "
                f"curvature {b.hollow:.4g} /{units} is {b.rel:.3g} of the sphere's, over the "
                f"bound by {b.rel - b.max_rel:.3g}",
            )
        )
    return out


def contact_curvature_shortfall(bends: list) -> float:
    """The mean over the bounded spheres of each one's shortfall (0 passing; else the
    decades its ratio exceeds the bound by, :mod:`shapecli.checks.shortfall`)."""
    return mean_shortfall(excess_shortfall(b.rel, b.max_rel) for b in bends)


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
                "checked": len(mine),
                "failed": sum(not b.ok for b in mine),
                "largest_rel": max(b.rel for b in mine),
                "objects": [b.to_dict() for b in mine],
            }
        )
    return out
