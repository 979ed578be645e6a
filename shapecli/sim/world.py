"""The simulated world's settings (issue "Physics check"): MuJoCo built with its ``MjSpec``
API, SI units, and the contact settings that keep friction-held objects from creeping
(an elliptic friction cone, a high ``impratio``).

Defaults follow the peers the issue names, so the numbers compare: an object of 0.05 kg
(Fit2Form), friction 0.5 between finger and object (GraspIt!'s plastic-plastic 0.3 and
plastic-rubber 1.0 bracket it), gravity held for 0.5 s in each of six directions
(DexGraspNet: 100 steps), and pushes of 1.5 N in the plane's four directions (Fit2Form).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "FINGER",
    "OBJECT",
    "PALM",
    "SimSettings",
    "contact_params",
    "metres_per_unit",
    "new_spec",
]

FINGER, OBJECT, PALM = 1, 2, 4  # contact bits: fingers and the palm touch objects only


@dataclass(frozen=True)
class SimSettings:
    """How a grasp is simulated: friction (finger-object and palm-object), the object's
    mass (kg), the grip (the normal force the motor's stall torque gives at the planned
    contact, N), the timestep (s), how long the fingers close and how long each gravity
    direction is held (s), gravity (m/s^2), the push on the object in each direction of
    the plane (N, Fit2Form's 1.5 N, over a tenth of a hold), the object's placement error
    (a share of its radius along x; 0: where planned)."""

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


def metres_per_unit(units: str) -> float:
    """One task unit in metres (a design in no unit is read as millimetres)."""
    return {"mm": 1e-3, "in": 0.0254, "m": 1.0}.get(units, 1e-3)


def new_spec(settings: SimSettings):
    """An empty MjSpec with the settings' timestep, no gravity (the protocol turns it on)
    and the elliptic friction cone."""
    import mujoco

    spec = mujoco.MjSpec()
    spec.compiler.degree = False  # joint ranges in radians, as the mechanisms' travels
    spec.option.timestep = settings.timestep
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = settings.impratio
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    return spec


def contact_params(settings: SimSettings) -> dict:
    """A geom's (or an equality's) contact softness, stiff enough for millimetre parts:
    MuJoCo's default (a 20 ms time constant) lets a 2 N grip sink a finger a millimetre
    into a disk; four timesteps, the impedance reached within 0.5 mm, keep it to
    hundredths of one."""
    return {"solref": [4 * settings.timestep, 1.0], "solimp": [0.95, 0.99, 5e-4, 0.5, 2.0]}
