"""A gripper or the MLab Hand as a MuJoCo model file (MJCF; issue "Physics check", export):
the palm, the fingers as convex collision pieces (inline meshes, metres), joints limited to
the travel, the motor, as ``shapecli simulate`` builds them without an object."""

from __future__ import annotations

from shapecli.sim.planar import PlanarGripper, gripper_spec, planar_objects, stall_torque
from shapecli.sim.world import SimSettings

__all__ = ["gripper_mjcf", "hand_mjcf"]


def gripper_mjcf(design: dict, part_model, settings: SimSettings | None = None) -> bytes:
    """The MJCF (XML) bytes of a planar gripper's design file: the motor's stall torque
    gives the settings' grip force at the first sampled disk's planned contact."""
    settings = settings or SimSettings()
    gripper = PlanarGripper.of(design, part_model)
    disks = planar_objects(design)
    torque = stall_torque(gripper, disks[0] if disks else None, settings)
    return _xml(gripper_spec(gripper, None, settings, torque), design["name"])


def hand_mjcf(design: dict, settings: SimSettings | None = None) -> bytes:
    """The MJCF bytes of a hand design: the palm disk, the three fingers on their joints,
    each driven from the motor's shaft through a spring (thesis §8: one motor, compliantly
    coupled); the stall torque gives the settings' grip force at the first sampled
    object's centre."""
    from shapecli.sim.hand import hand_objects, hand_spec, hand_torque

    settings = settings or SimSettings()
    objects = hand_objects(design)
    torque = hand_torque(design, objects[0] if objects else None, settings)
    return _xml(hand_spec(design, None, settings, torque), design["name"])


def _xml(spec, name: str) -> bytes:
    spec.modelname = name
    spec.compile()  # refuse a model MuJoCo would not load
    return spec.to_xml().encode()
