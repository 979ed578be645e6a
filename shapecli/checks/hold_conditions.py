"""The conditions a grasp is held under (thesis §9.2's force question, the physics check's
settings): friction, the object's mass, the motor, gravity and the pushes, from a task's
``simulation`` section; shared by the hand's and the planar gripper's holding analyses."""

from __future__ import annotations

import math
from dataclasses import dataclass

from shapecli import tolerances as tol
from shapecli.geometry.units import METRES

__all__ = ["HoldConditions"]


@dataclass(frozen=True)
class HoldConditions:
    """What the object is held against (a task's ``simulation`` section, as the physics
    check reads it): finger and palm friction, the object's mass (kg), the motor's grip
    force (N; a gripper's at the planned contact, the hand's at the object's centre) or
    its stall torque (N m; a slide's N; NaN: from the grip), whether it is geared rigidly
    to the fingers (no springs: a gripper without ``motor.stiffness``; the hand has
    springs), gravity (m/s^2), the pushes (N), whether they are loads at all (the design
    search's screen asks gravity alone) and one task unit in metres."""

    friction: float = 0.5
    palm_friction: float = 0.5
    mass: float = 0.05
    grip_force: float = 2.0
    stall_torque: float = math.nan
    geared: bool = True
    gravity: float = tol.HOLD_GRAVITY
    push: float = tol.HOLD_PUSH_N
    metres: float = 1e-3
    pushes: bool = True

    @classmethod
    def of(cls, section, units: str = "mm") -> HoldConditions:
        """From a task's ``simulation`` section (a mapping; None: the defaults) and the
        design's units."""
        s = dict(section or {})
        motor = dict(s.get("motor") or {})
        friction = float(s.get("friction", cls.friction))
        palm = s.get("palm_friction")
        stall = motor.get("stall_torque")
        return cls(
            friction=friction,
            palm_friction=friction if palm is None else float(palm),
            mass=float(s.get("object_mass", cls.mass)),
            grip_force=float(motor.get("grip") or cls.grip_force),
            stall_torque=math.nan if stall is None else float(stall),
            geared=motor.get("stiffness") is None,
            push=float(s.get("push", cls.push)),
            metres=METRES.get(units, 1.0 if units == "m" else 1e-3),
        )
