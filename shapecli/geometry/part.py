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
from shapecli.errors import ShapeError
from shapecli.geometry.profile import ProfileCurve

__all__ = ["PartError", "Part", "build_part"]

# Segments of the hub and bore circles: a 1 mm bore then deviates from a circle by
# r (1 - cos(pi / 128)) = 1.5e-4 of its radius.
CIRCLE_SEGMENTS = 128


class PartError(ShapeError):
    """A part that cannot be built with the requested parameters."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(f"export.part.{key}: {message}")
        self.key = key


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
    """

    polygons: list[NDArray[np.float64]]
    working_edge: NDArray[np.float64]
    joint: NDArray[np.float64] | None
    bore_radius: float
    thickness: float
    area: float
    cross_section: object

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


def build_part(points: NDArray, normals: NDArray, part, joint: NDArray | None, size: float) -> Part:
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

    Raises
    ------
    PartError
        A back offset that would fold the plate, a bore wider than its hub, or a hub/web
        or flange that covers the working edge.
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
        shapes.append(_web(points, back, joint, part.hub_radius, size))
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
    )


def _web(points: NDArray, back: NDArray, joint: NDArray, hub_radius: float, size: float):
    """What joins the hub to the strip: the fan from the joint to the back edge when the
    joint is behind the working edge, else an arm from the hub to the strip's nearer end
    (a finger whose working face looks towards its joint, e.g. a pick-up tool's)."""
    import manifold3d

    fan = np.concatenate([joint[None], back])
    if signed_area(fan) < 0:
        fan = fan[::-1]
    if not _fan_crosses_edge(points, fan, size):
        return manifold3d.CrossSection([fan.tolist()], manifold3d.FillRule.NonZero)
    from scipy.spatial import ConvexHull

    end = 0 if np.linalg.norm(points[0] - joint) <= np.linalg.norm(points[-1] - joint) else -1
    toward = points[end] - joint
    perp = np.array([-toward[1], toward[0]]) / np.linalg.norm(toward)
    corners = np.stack(
        [joint + hub_radius * perp, joint - hub_radius * perp, points[end], back[end]]
    )
    hull = corners[ConvexHull(corners).vertices]
    return manifold3d.CrossSection([hull.tolist()])


def _fan_crosses_edge(points: NDArray, fan: NDArray, size: float) -> bool:
    """Whether the fan polygon reaches over any working-edge point (even-odd test)."""
    from matplotlib.path import Path

    inside = Path(fan).contains_points(points[1:-1], radius=-tol.FAN_INSIDE_REL * size)
    return bool(np.any(inside))


def signed_area(poly: NDArray) -> float:
    """Shoelace area of a closed polygon (n, 2): positive when counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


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
