"""Grasp targets: objects and the grasps wanted on them, turned into contact families
(thesis §6.2, §1.1, §8.2.2) and into the object instances the first-contact check uses."""

from __future__ import annotations

from dataclasses import replace

from shapecli.targets import crack, disk_lift, disk_pose, disk_scale, outline, spheres_planar
from shapecli.targets.cone import cone_record
from shapecli.targets.objects import Crack, Disk, ObjectInstance, Outline
from shapecli.targets.plan import CHECK_DENSITY, FamilySpec, TargetContext, TargetPlan

__all__ = [
    "CHECK_DENSITY",
    "PLANNERS",
    "Crack",
    "Disk",
    "FamilySpec",
    "ObjectInstance",
    "Outline",
    "TargetContext",
    "TargetPlan",
    "context_of",
    "plan_targets",
]

# target type -> plan(model, index, context) -> TargetPlan
PLANNERS = {
    "disk_scale": disk_scale.plan,
    "disk_pose": disk_pose.plan,
    "disk_lift": disk_lift.plan,
    "crack": crack.plan,
    "spheres_planar": spheres_planar.plan,
    "outline": outline.plan,
}


def context_of(gripper, mechanism, angular: bool) -> TargetContext:
    """The gripper geometry the targets refer to (``gripper``: the task's gripper Spec or
    None, ``mechanism``: its mechanism Spec)."""
    palm = gripper.palm if gripper is not None else None
    return TargetContext(
        palm_height=palm.height if palm is not None else 0.0,
        axis_x=gripper.axis_x if gripper is not None else 0.0,
        fingers=gripper.fingers if gripper is not None else 1,
        mechanism=mechanism,
        angular=angular,
    )


def plan_targets(targets, gripper, mechanism, angular: bool) -> list[TargetPlan]:
    """Every target (a Spec each, in file order), planned."""
    context = context_of(gripper, mechanism, angular)
    return [
        _with_cone(target, PLANNERS[target.type](target, index, context))
        for index, target in enumerate(targets)
    ]


def _with_cone(target, plan: TargetPlan) -> TargetPlan:
    """The plan with its contact's cone, where the target gives one (thesis §9.2)."""
    cone = cone_record(target)
    return plan if cone is None else replace(plan, cone=cone)
