"""A disk_lift's one motion (sim/lift.py)."""

import pytest

pytest.importorskip("mujoco")

from shapecli.config import design_part_model  # noqa: E402
from shapecli.sim.planar import PlanarGripper  # noqa: E402
from shapecli.sim.world import SimSettings  # noqa: E402


@pytest.mark.slow
def test_the_pickup_tool_lifts_its_disk_off_the_ground_as_planned(shipped):
    """Thesis §6.2.3 (pickup_tool.yaml, its simulation section's 5 N grip): the disk lies
    on the ground under gravity, the fingers close under it and it rises along them to the
    planned lift (within 2 % of its radius), touched where the plan touches it (in the
    disk's frame) within 2 % of its radius all the way up; the lifted disk is a cradle's,
    held against its weight toward the ground."""
    from shapecli.sim.lift import lift_items, simulate_lift
    from shapecli.sim.world import settings_of

    design = shipped.outcome("pickup_tool").design_dict
    assert design["simulation"]["motor"]["grip"] == 5
    settings = settings_of(design["simulation"])
    (item,) = lift_items(design)
    run = simulate_lift(PlanarGripper.of(design, design_part_model(design)), item, settings)
    assert run.closed
    assert abs(run.lift["reached"] - run.lift["planned"]) <= 0.02 * item["radius"], run.lift
    assert run.lift["contact_error"] <= 0.02, run.lift
    assert run.settled_contact_error <= 0.02
    assert run.gravity["-y"]["held"]
    # 2 N: friction 0.5 jams the disk at the start of the lift (reported, not held)
    jammed = simulate_lift(PlanarGripper.of(design, design_part_model(design)), item, SimSettings())
    assert not jammed.closed and jammed.lift["reached"] < 0.2 * item["lift"] and not jammed.gravity
