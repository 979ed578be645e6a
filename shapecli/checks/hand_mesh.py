"""The hand's first-contact check on a user's mesh (thesis §8.2, §9.2): finger 0 closed on
every instance's facets (:func:`shapecli.checks.first_contact_mesh.first_touch_meshes`),
the touch against the plan within the facets round it."""

from __future__ import annotations

import math

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.first_contact_mesh import first_touch_meshes
from shapecli.checks.hand_object import HandObjectCheck, sector_overrun_deg, unreached
from shapecli.geometry.polyline import angle_between
from shapecli.targets.hand_objects import MeshObjects

__all__ = ["mesh_checks"]


def mesh_checks(setting, surface, obj: MeshObjects, sector_verts) -> list[HandObjectCheck]:
    """Finger 0 closed on every instance of a user's mesh (each as the finger that makes
    the strip sees it), its first touch on the facets against the plan. A faceted object
    is first touched at a vertex, an edge or a face near the planned point of the smooth
    surface it tessellates, not at it: the touch passes within the facets round the planned
    point (``obj.facets``: their longest edge) beyond the surface's point limit, and the
    finger's normal there within the facets' turn from the plan (``obj.facet_deg``) beyond
    the normal limit."""
    limit = tol.FIRST_CONTACT_3D_NORMAL_DEG
    out = []
    lifts = np.stack([np.zeros_like(obj.lifts), np.zeros_like(obj.lifts), obj.lifts], -1)
    touches = first_touch_meshes(
        setting.mechanism, surface, obj.mesh, obj.scales, lifts, grid_size=setting.grid
    )
    for i, touch in enumerate(touches):
        t = float(touch.t)
        if math.isfinite(t):
            ne = math.degrees(float(angle_between(touch.normal, obj.planned_normals[i])))
            pe = float(np.linalg.norm(touch.point - obj.planned_points[i]))
        else:
            ne = pe = math.nan
        facet = float(obj.facets[i])
        point_limit = tol.SURFACE_POSITION_REL * setting.size + facet
        normal_limit = limit + obj.facet_deg
        reason = unreached("object", bool(touch.overlapping), t)
        if not reason and (ne > normal_limit or pe > point_limit):
            reason = (
                f"first touched ({touch.feature}) {pe:.3g} from the planned point, normal "
                f"{ne:.3g} deg off the plan (limits within its facets there: {point_limit:.3g} "
                f"and {normal_limit:.3g} deg)"
            )
        out.append(
            HandObjectCheck(
                obj.family,
                obj.grasp,
                float(obj.scales[i]),
                obj.centres[i],
                bool(obj.sampled[i]),
                t,
                touch.point,
                touch.normal,
                obj.planned_points[i],
                obj.planned_normals[i],
                ne,
                math.nan,
                pe,
                reason == "",
                reason,
                None,
                "mesh",
                {
                    "finger": obj.finger,
                    "sector_overrun_deg": sector_overrun_deg(setting, sector_verts, t),
                    "mesh": obj.label,
                    "scale": float(obj.scales[i]),
                    "lift": float(obj.lifts[i]),
                    "feature": touch.feature or None,
                    "facet": facet,
                    "facet_deg": obj.facet_deg,
                },
            )
        )
    return out
