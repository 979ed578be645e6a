"""Physics check (thesis §7.2): a design's grasps simulated in
MuJoCo -- close until the motor stalls, where the grasp settles against the plan, and
whether it holds under gravity in six directions. Needs the ``sim`` extra (``mujoco``).

A design file in, a report out (``simulate_design``); the command line writes it.
"""

from shapecli.sim.run import (
    FRICTION_STEPS,
    gravity_held,
    has_mujoco,
    simulate_design,
    simulation_plan,
)
from shapecli.sim.world import SimSettings

__all__ = [
    "FRICTION_STEPS",
    "SimSettings",
    "gravity_held",
    "has_mujoco",
    "simulate_design",
    "simulation_plan",
]
