"""The task file's ``simulation`` section: how `shapecli simulate` tests the design's grasps.
Every value has the peers' default (``shapecli.sim.world``); the section travels in design.json,
and the command's options override it."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from shapecli.config.types import Strict

__all__ = ["MotorModel", "SimulationModel"]


class MotorModel(Strict):
    """The motor that closes the fingers (thesis §7.2, eq. 16: tau_m and k_f).

    Its stall torque is given as the grip force it makes at each object's planned contact
    (``grip``) or as a torque (``stall_torque``; a prismatic joint's force); with
    ``stiffness`` a spring drives each finger (each then stops at its own first contact).
    """

    grip: float | None = Field(
        None,
        gt=0,
        le=1e4,
        description=(
            "N: the stall force at the planned contact (a gripper), at the object's centre "
            "from finger 0's joint (a hand) (default 2)"
        ),
    )
    stall_torque: float | None = Field(
        None, gt=0, le=1e4, description="N m (prismatic: N): the same torque for every object"
    )
    stiffness: float | None = Field(
        None,
        gt=0,
        le=1e6,
        description="N m/rad: a spring from the motor to each finger (the hand's default: "
        "the stall torque over 0.5 rad); none on a planar gripper: geared rigidly",
    )

    servo: bool = Field(
        False,
        description="a position servo commanded to the travel's end, its force limited to "
        "the stall torque (else a constant torque)",
    )

    @model_validator(mode="after")
    def _one_torque(self):
        if self.grip is not None and self.stall_torque is not None:
            raise ValueError("give grip or stall_torque, not both")
        return self


class SimulationModel(Strict):
    """How `shapecli simulate` tests the grasps, in SI units.

    Friction pairs, the object, the motor, the timestep and the protocol (close, hold under
    gravity in six directions, push).
    """

    friction: float = Field(0.5, ge=0, le=10, description="finger-object friction")
    palm_friction: float | None = Field(
        None, ge=0, le=10, description="palm-object friction (default: friction)"
    )
    object_mass: float = Field(0.05, gt=0, le=1e3, description="kg")
    density: float = Field(1240.0, gt=0, le=1e5, description="the fingers' kg/m^3 (PLA)")
    motor: MotorModel = Field(default_factory=MotorModel)
    timestep: float = Field(5e-4, gt=0, le=0.01, description="s")
    close_s: float = Field(0.6, gt=0, le=60, description="s: the fingers' closing time")
    hold_s: float = Field(0.5, gt=0, le=60, description="s: each gravity direction's hold")
    push: float = Field(1.5, ge=0, le=1e4, description="N: the push in each direction")
    offset: float = Field(
        0.0, ge=-1, le=1, description="each object placed this share of its radius off, along x"
    )
    turn_deg: float = Field(
        0.0,
        ge=-90,
        le=90,
        description="the hand's objects turned this much about the palm's normal (Fit2Form: "
        "10, 20, 30)",
    )
    closing_gravity: Literal["auto", "none", "+x", "-x", "+y", "-y", "+z", "-z"] = Field(
        "auto",
        description="gravity while the fingers close (auto: toward the palm for a disk_lift "
        "target, whose disk lies on the ground; none otherwise)",
    )
