"""One object's first-contact check on the hand (thesis §8.2): the record every grasp's check
gives (:class:`HandObjectCheck`), the per-strip summary of them, and the verdict helpers the
grasps' checks share (not reached, past the finger's sector of the palm)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.se2 import apply
from shapecli.targets.hand_frame import strip_of

__all__ = [
    "strips_by_grasp",
    "HandObjectCheck",
    "sector_overrun_deg",
    "sector_reason",
    "summary_rows",
    "unreached",
]


@dataclass(frozen=True)
class HandObjectCheck:
    """One object's (a sphere, an upright or lying cylinder, a pinched prism) simulated first
    contact on finger 0 against its plan."""

    family: str
    grasp: str
    size: float  # a sphere's or a cylinder's radius, a prism's side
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

    @property
    def object_type(self) -> str:
        """What the object is: "sphere", "cylinder", "prism" or "mesh"."""
        return self.kind or ("sphere" if self.axis is None else "cylinder")

    @property
    def touches(self) -> bool:
        """Whether the finger reaches the object: a first contact within its travel, with a
        point and a normal (a finger closed into another first has neither)."""
        return (
            math.isfinite(self.t)
            and bool(np.all(np.isfinite(self.point)))
            and bool(np.all(np.isfinite(self.normal)))
        )

    @property
    def finger(self) -> int:
        """The finger whose strip this object checks (0 unless the grasp has one per
        finger)."""
        return int(self.extra.get("finger", 0))

    @property
    def size_label(self) -> str:
        """What :attr:`size` is, as reports name it: a prism's side, a mesh's scale, else
        the radius."""
        return {"prism": "side", "mesh": "scale"}.get(self.kind, "r")

    def limit_shares(self, size: float) -> tuple[float, float, float]:
        """Its normal error, off-geometry angle and point error, each over the check's
        limit (NaN where it has none to measure): > 1 fails."""
        normal = tol.FIRST_CONTACT_3D_NORMAL_DEG
        # a mesh's facets widen its limits (:func:`mesh_checks`)
        facet, facet_deg = self.extra.get("facet", 0.0), self.extra.get("facet_deg", 0.0)
        return (
            self.normal_error_deg / (normal + facet_deg),
            self.through_centre_deg / normal,
            self.point_error / (tol.SURFACE_POSITION_REL * size + facet),
        )

    def to_dict(self) -> dict:
        def f(x):
            return float(x) if math.isfinite(x) else None

        return {
            "family": self.family,
            "grasp": self.grasp,
            "type": self.object_type,
            **({} if self.axis is None or self.kind else {"axis": self.axis.tolist()}),
            "center": self.centre.tolist(),
            **(
                {}
                if self.kind == "mesh"
                else {("side" if self.kind == "prism" else "radius"): self.size}
            ),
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


def summary_rows(checks: list[HandObjectCheck]) -> list[dict]:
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


def sector_overrun_deg(setting, verts: NDArray, t: float, side: float | None = None) -> float:
    """How far (deg) finger 0's working surface (``verts`` (n, 3) at t = 0) at
    configuration t reaches past its own sector of the palm (|azimuth| <= 180 deg /
    fingers; with ``side`` +-1 only towards that side's neighbour): where it does, the
    identical fingers beside it, turned by the same t, can collide with it (0: clear)."""

    fingers = setting.fingers
    if fingers == 1 or not math.isfinite(t):
        return 0.0
    X = apply(setting.mechanism.pose(t), verts)
    azimuth = np.arctan2(X[:, 1], X[:, 0])
    azimuth = np.abs(azimuth) if side is None else side * azimuth
    return float(max(0.0, np.degrees(azimuth).max() - 180.0 / fingers))


def unreached(what: str, overlapping: bool, t: float) -> str:
    """Why an object is not even reached ("" when it is): it overlaps the open finger, or
    is never touched."""
    if overlapping:
        return f"the {what} already overlaps the open finger at t_min"
    if not math.isfinite(t):
        return f"the finger never touches the {what} within its travel"
    return ""


def sector_reason(overrun: float, neighbour: str) -> str:
    return (
        f"closed on it, the finger reaches {overrun:.3g} deg past its sector of the palm: it "
        f"would collide with {neighbour}"
    )


def strips_by_grasp(checks) -> dict[str, list[list]]:
    """Per grasp: its strips' checks, finger by finger, each strip's in the checks' order
    (one list for a strip every finger shares)."""
    out: dict[str, dict[str, list]] = {}
    for c in checks:
        out.setdefault(strip_of(c.family, c.finger), {}).setdefault(c.family, []).append(c)
    return {g: list(by.values()) for g, by in out.items()}
