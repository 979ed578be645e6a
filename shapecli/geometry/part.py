"""From a planar design's working profile to a part: a plate with a hub or a flange.

The working profile (the contact edge, at t = 0, in task units) is closed into a strip by a
back edge offset along -n by ``back_offset``; a revolute mechanism adds a hub round the
joint, joined to the strip by a web (the fan from the joint to the back edge), with a
bore; other mechanisms get a mounting flange behind the middle of the strip. The 2D
outline is built with manifold3d's CrossSection booleans and extruded to a solid, which is
watertight by construction (its status and volume are checked anyway).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.errors import PartError
from shapecli.geometry.polyline import signed_area
from shapecli.geometry.profile import ProfileCurve
from shapecli.geometry.web import arm_or_fan, routed_arm

__all__ = ["Part", "build_part", "signed_area"]

# Segments of the hub and bore circles: a 1 mm bore then deviates from a circle by
# r (1 - cos(pi / 128)) = 1.5e-4 of its radius.
CIRCLE_SEGMENTS = 128


@dataclass(frozen=True)
class Part:
    """A planar part: its outline (outer contours and holes) and the solid.

    Attributes
    ----------
    polygons : list of (m, 2) float
        The outline's contours (counter-clockwise outer, clockwise holes), task units.
    working_edge : (n, 2) float
        The contact edge (the design's profile), task units.
    joint : (2,) float or None
        The revolute joint's centre.
    bore_radius : float
    thickness : float
    area : float
        Outline area (task units squared).
    hub_radius : float
        The hub's radius round the joint (0: none); the STEP writer draws it as an arc.
    """

    polygons: list[NDArray[np.float64]]
    working_edge: NDArray[np.float64]
    joint: NDArray[np.float64] | None
    bore_radius: float
    thickness: float
    area: float
    cross_section: object
    hub_radius: float = 0.0

    def solid(self):
        """The extruded manifold3d solid (z from 0 to ``thickness``)."""
        import manifold3d

        solid = manifold3d.Manifold.extrude(self.cross_section, self.thickness)
        if solid.status() != manifold3d.Error.NoError or solid.volume() <= 0:
            raise PartError("thickness", f"extrusion failed ({solid.status()})")
        return solid


def _min_back_radius(points: NDArray, normals: NDArray) -> tuple[float, int]:
    """Smallest radius of curvature whose centre lies behind the working edge (on -n)."""

    curve = ProfileCurve(points, normals)
    d1, d2 = curve.d1(curve.u), curve.d2(curve.u)
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    speed = np.linalg.norm(d1, axis=1)
    kappa = cross / speed**3  # > 0: the centre is on the left of the direction of travel
    left = np.stack([-d1[:, 1], d1[:, 0]], -1) / speed[:, None]
    centre_behind = np.sign(kappa) * np.sum(left * normals, axis=1) < 0
    radius = np.where(
        centre_behind & (np.abs(kappa) > 0), 1.0 / np.maximum(np.abs(kappa), 1e-300), np.inf
    )
    k = int(np.argmin(radius))
    return float(radius[k]), k


def build_part(
    points: NDArray,
    normals: NDArray,
    part,
    joint: NDArray | None,
    size: float,
    keep_out=None,
) -> Part:
    """Build the part outline for a working profile.

    Parameters
    ----------
    points, normals : (n, 2) float
        The working profile at t = 0 and its outward normals.
    part : shapecli.config.PartModel
    joint : (2,) float or None
        The revolute joint's centre (hub and bore), or None (flange).
    size : float
        The task's size (tolerance of the working-edge check).
    keep_out : manifold3d.CrossSection, optional
        Where the part must not be at t = 0 (what the palm sweeps in its frame, grown by the
        clearance: :mod:`shapecli.geometry.sweep`). A web that enters it is routed round it
        (:func:`shapecli.geometry.web.routed_arm`); a strip, hub or flange that enters it
        cannot be, and is refused.

    Raises
    ------
    PartError
        A back offset that would fold the plate, a bore wider than its hub, a hub/web
        or flange that covers the working edge, or a part that cannot be kept out of
        ``keep_out``.
    """
    import manifold3d

    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    w = part.back_offset
    radius, k = _min_back_radius(points, normals)
    if w >= radius:
        x, y = points[k]
        raise PartError(
            "back_offset",
            f"{w:g} is not less than the working edge's smallest radius of curvature behind "
            f"it ({radius:.4g} at ({x:.4g}, {y:.4g})): the plate would fold over itself; "
            f"expected a back offset below {radius:.4g}",
        )
    back = points - w * normals
    strip = np.concatenate([points, back[::-1]])
    if signed_area(strip) < 0:
        strip = strip[::-1]
    shapes = [manifold3d.CrossSection([strip.tolist()])]
    bore = 0.0
    if joint is not None and part.hub_radius > 0:
        joint = np.asarray(joint, dtype=float)
        shapes.append(
            manifold3d.CrossSection.circle(part.hub_radius, CIRCLE_SEGMENTS).translate(tuple(joint))
        )
        web = arm_or_fan(points, back, joint, part.hub_radius, size)
        if keep_out is not None:
            web = _clear_web(shapes, web, joint, part, keep_out, size)
        shapes.append(web)
        if part.bore_diameter > 0:
            if part.bore_diameter >= 2 * part.hub_radius:
                raise PartError(
                    "bore_diameter",
                    f"{part.bore_diameter:g} does not fit in the hub (radius "
                    f"{part.hub_radius:g}); expected less than {2 * part.hub_radius:g}",
                )
            bore = 0.5 * part.bore_diameter
    elif joint is None and part.flange_length > 0:
        mid = len(back) // 2
        n_mid = normals[mid] / np.linalg.norm(normals[mid])
        side = np.array([-n_mid[1], n_mid[0]]) * 0.5 * part.flange_width
        root = back[mid] + 0.5 * w * n_mid  # inside the strip, so the union is one piece
        tip = back[mid] - part.flange_length * n_mid
        tab = np.array([root - side, root + side, tip + side, tip - side])
        if signed_area(tab) < 0:
            tab = tab[::-1]
        shapes.append(manifold3d.CrossSection([tab.tolist()]))
    section = manifold3d.CrossSection.batch_boolean(shapes, manifold3d.OpType.Add)
    if keep_out is not None and _overlap(section, keep_out, size):
        key = "flange_length" if joint is None else "back_offset"
        raise PartError(
            key,
            "the part enters the palm over the configurations it uses (the plate behind the "
            "working edge or its tab, not the web); expected a smaller "
            f"{key.replace('_', ' ')} or a palm clear of the finger",
        )
    if bore > 0:
        section = section - manifold3d.CrossSection.circle(bore, CIRCLE_SEGMENTS).translate(
            tuple(joint)
        )
    polygons = [np.asarray(p, dtype=float) for p in section.to_polygons()]
    _check_working_edge(
        points, polygons, size, "hub_radius" if joint is not None else "flange_length"
    )
    return Part(
        polygons=polygons,
        working_edge=points,
        joint=None if joint is None else np.asarray(joint, dtype=float),
        bore_radius=bore,
        thickness=part.thickness,
        area=float(section.area()),
        cross_section=section,
        hub_radius=float(part.hub_radius) if joint is not None else 0.0,
    )


def _overlap(a, b, size: float) -> bool:
    return (a ^ b).area() > tol.PART_OVERLAP_REL * size**2


def _clear_web(shapes, web, joint, part, keep_out, size: float):
    """The web, routed round ``keep_out`` when the straight one enters it."""
    import manifold3d

    if not _overlap(web, keep_out, size):
        return web
    strip, hub = shapes
    for key, piece in (("back_offset", strip), ("hub_radius", hub)):
        if _overlap(piece, keep_out, size):
            raise PartError(
                key,
                f"the {'hub' if key == 'hub_radius' else 'plate behind the working edge'} "
                "enters the palm over the configurations the finger uses, so no web can "
                "route round it; expected a palm clear of the joint (or a smaller "
                f"{key.replace('_', ' ')})",
            )
    arm = routed_arm(strip, joint, part.hub_radius, 0.5 * part.back_offset, keep_out, size)
    if arm is None or _overlap(arm, keep_out, size):
        raise PartError(
            "hub_radius",
            "the web from the hub to the plate crosses the palm over the configurations "
            "the finger uses, and no route round the palm was found; expected a joint "
            "farther from the palm's edge",
        )
    return manifold3d.CrossSection.batch_boolean([arm, hub], manifold3d.OpType.Add)


def _check_working_edge(points: NDArray, polygons, size: float, key: str) -> None:
    """Every working-edge point must stay on the part's boundary, not inside it."""
    vertices = np.concatenate(polygons)
    from scipy.spatial import cKDTree

    d, _ = cKDTree(vertices).query(points)
    # the outline's vertices are the profile's points, up to the 2D booleans' rounding
    bad = np.flatnonzero(d > tol.WORKING_EDGE_KEPT_REL * size)
    if bad.size:
        x, y = points[bad[0]]
        raise PartError(
            key,
            f"the {'hub and web cover' if key == 'hub_radius' else 'flange covers'} the working "
            f"edge near ({x:.4g}, {y:.4g}); expected it behind the edge (set it to 0 or change "
            "back_offset)",
        )
