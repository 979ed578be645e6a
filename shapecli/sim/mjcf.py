"""A planar gripper as a MuJoCo model file (MJCF; issue "Physics check", export): the palm,
the finger plates as convex collision pieces (inline meshes, metres), joints limited to the
travel, the fingers on one motor, as ``shapecli simulate`` builds them."""

from __future__ import annotations

from shapecli.sim.planar import PlanarGripper, gripper_spec, planar_objects, stall_torque
from shapecli.sim.world import SimSettings

__all__ = ["gripper_mjcf"]


def gripper_mjcf(design: dict, part_model, settings: SimSettings | None = None) -> bytes:
    """The MJCF (XML) bytes of a planar gripper's design file: the motor's stall torque
    gives the settings' grip force at the first sampled disk's planned contact."""
    settings = settings or SimSettings()
    gripper = PlanarGripper.of(design, part_model)
    disks = planar_objects(design)
    torque = stall_torque(gripper, disks[0] if disks else None, settings)
    spec = gripper_spec(gripper, None, settings, torque)
    spec.modelname = design["name"]
    spec.compile()  # refuse a model MuJoCo would not load
    return spec.to_xml().encode()
