"""The simulated world's settings: MuJoCo built with its ``MjSpec`` API, SI units, and the
contact settings that keep friction-held objects from creeping (an elliptic friction cone,
a high ``impratio``).

Defaults follow the published grasp studies, so the numbers compare: an object of 0.05 kg
(Fit2Form), friction 0.5 between finger and object (GraspIt!'s plastic-plastic 0.3 and
plastic-rubber 1.0 bracket it), gravity held for 0.5 s in each of six directions
(DexGraspNet: 100 steps), and pushes of 1.5 N in the plane's four directions (Fit2Form).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "FINGER_RGBA",
    "OBJECT_RGBA",
    "PALM_RGBA",
    "SimSettings",
    "contact_params",
    "limit_params",
    "metres_per_unit",
    "new_spec",
    "settings_of",
]

# every geom keeps MuJoCo's default contact bits (contype = conaffinity = 1): anything
# collides with the palm and the fingers, and the palm and the fingers do not collide
# with each other by the model's <contact><exclude> pairs (sim/drive.py: exclude_pairs)
FINGER_RGBA = (0.30, 0.45, 0.75, 1.0)
OBJECT_RGBA = (0.95, 0.55, 0.15, 1.0)
PALM_RGBA = (0.6, 0.6, 0.6, 1.0)
# MuJoCo's friction is soft: under a steady tangential load a friction-held object creeps
# even in the elliptic cone (a disk held below its equator rises ~1 mm/s); the noslip
# solver's passes after each step remove that slip where friction can hold it
NOSLIP_ITERATIONS = 10
# the noslip passes need more of the arena than MuJoCo's default for a finger of hundreds
# of convex pieces (its first contacts: ~300)
ARENA_BYTES = 64 << 20


@dataclass(frozen=True)
class SimSettings:
    """How a grasp is simulated: friction (finger-object; palm-object, NaN: the same), the
    object's mass (kg), the motor's stall torque as the grip it makes at the planned
    contact (N) or as a torque (N m, NaN: from the grip), its springs' stiffness (N m/rad,
    NaN: geared rigidly on a planar gripper, the model's default on the hand), the timestep
    (s), how long the fingers close and how long each gravity direction is held (s),
    gravity (m/s^2), the push on the object in each direction of the plane (N, Fit2Form's
    1.5 N, over a tenth of a hold), the object's placement error (a share of its radius
    along x; 0: where planned; a spatial object also turned by ``turn_deg`` about the
    palm's normal) and gravity while closing (``auto``, ``none`` or a
    direction such as ``-y``)."""

    friction: float = 0.5
    object_mass: float = 0.05
    grip_force: float = 2.0
    timestep: float = 5e-4
    close_s: float = 0.6
    hold_s: float = 0.5
    gravity: float = 9.81
    push_force: float = 1.5
    density: float = 1240.0  # kg/m^3: a printed part (PLA, solid)
    offset: float = 0.0  # the object placed this share of its size off its plan, along x
    impratio: float = 10.0
    palm_friction: float = math.nan
    stall_torque: float = math.nan
    stiffness: float = math.nan
    closing_gravity: str = "auto"
    turn_deg: float = 0.0  # a spatial object turned this much about the palm's normal
    servo: bool = False  # the motor a position servo (its force limited to the stall torque)

    @property
    def palm(self) -> float:
        """The palm-object friction."""
        return self.friction if math.isnan(self.palm_friction) else self.palm_friction

    def to_dict(self) -> dict:
        """The settings as simulation.json records them (unset values left out)."""
        return {k: v for k, v in vars(self).items() if not (isinstance(v, float) and math.isnan(v))}


# the task's `simulation` section (shapecli.config.simulation) -> SimSettings' names
_SECTION = {
    "friction": "friction",
    "palm_friction": "palm_friction",
    "object_mass": "object_mass",
    "density": "density",
    "timestep": "timestep",
    "close_s": "close_s",
    "hold_s": "hold_s",
    "push": "push_force",
    "offset": "offset",
    "turn_deg": "turn_deg",
    "closing_gravity": "closing_gravity",
}
_MOTOR = {
    "grip": "grip_force",
    "stall_torque": "stall_torque",
    "stiffness": "stiffness",
    "servo": "servo",
}


def settings_of(section: dict | None, **overrides) -> SimSettings:
    """The settings a design file's ``simulation`` section gives (defaults where it has
    none), then ``overrides`` (SimSettings' names; None: not given). A motor's torque
    given one way (grip or stall torque) replaces the other."""
    values: dict = {}
    section = section or {}
    for key, name in _SECTION.items():
        if section.get(key) is not None:
            values[name] = section[key]
    for key, name in _MOTOR.items():
        if (section.get("motor") or {}).get(key) is not None:
            values[name] = section["motor"][key]
    given = {k: v for k, v in overrides.items() if v is not None}
    if "grip_force" in given:
        values["stall_torque"] = math.nan
    if "stall_torque" in given:
        values.pop("grip_force", None)
    return SimSettings(**{**values, **given})


def metres_per_unit(units: str) -> float:
    """One task unit in metres (a design in no unit is read as millimetres)."""
    return {"mm": 1e-3, "in": 0.0254, "m": 1.0}.get(units, 1e-3)


def new_spec(settings: SimSettings):
    """An empty MjSpec with the settings' timestep, no gravity (the protocol turns it on),
    the elliptic friction cone and the noslip solver."""
    import mujoco

    spec = mujoco.MjSpec()
    spec.compiler.degree = False  # joint ranges in radians, as the mechanisms' travels
    spec.option.timestep = settings.timestep
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = settings.impratio
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.noslip_iterations = NOSLIP_ITERATIONS
    spec.memory = ARENA_BYTES
    return spec


def contact_params(settings: SimSettings) -> dict:
    """A geom's (or an equality's) contact softness, stiff enough for millimetre parts:
    MuJoCo's default (a 20 ms time constant) lets a 2 N grip sink a finger a millimetre
    into a disk; four timesteps, the impedance reached within 0.5 mm, keep it to
    hundredths of one."""
    return {"solref": [4 * settings.timestep, 1.0], "solimp": [0.95, 0.99, 5e-4, 0.5, 2.0]}


def limit_params(settings: SimSettings) -> dict:
    """A joint limit's softness: MuJoCo's default (a 20 ms time constant) lets the stall
    torque drive a finger 5-9 deg past its stop. Two timesteps, MuJoCo's stiffest stable
    time constant, critically damped, with a contact's impedance (:func:`contact_params`;
    its width in rad, or m on a slide): a finger closing at full speed into its stop runs
    past it by at most a quarter of a degree on the shipped designs, and rests under
    0.02 deg past it under the stall torque."""
    return {
        "solref_limit": [2 * settings.timestep, 1.0],
        "solimp_limit": contact_params(settings)["solimp"],
    }
