"""`shapecli simulate`'s lines for --verbose and --quiet: each failed test's reason (moved
past half the object's radius, or a finger let go), and the quiet summary of what failed."""

from __future__ import annotations

from shapecli.cli.tables import failed_tests, simulation_problems


def _row(name: str, gravity: dict, pushes: dict, radius: float = 10.0) -> dict:
    def test(offset):
        return {"held": offset is None, "offset": offset or 0.1}

    return {
        "target": "disks",
        "object": name,
        "radius": radius,
        "success": all(v is None for v in (*gravity.values(), *pushes.values())),
        "gravity": {k: test(v) for k, v in gravity.items()},
        "pushes": {k: test(v) for k, v in pushes.items()},
    }


def test_a_failed_test_says_how_far_the_object_moved_or_that_a_finger_let_go():
    row = _row("disk r = 10", {"+x": None, "-z": 7.0}, {"+y": 2.0})
    assert failed_tests(row, "mm") == [
        "gravity -z: moved 7 mm (more than half its size: 5 mm)",
        "push +y: a finger let go (moved 2 mm)",
    ]
    assert failed_tests(_row("disk r = 10", {"+x": None}, {}), "mm") == []


def test_quiet_names_how_many_objects_fail_and_the_first_ones_tests():
    held = _row("disk r = 10", {"+x": None}, {"+x": None})
    first = _row("disk r = 12", {"+x": 9.0, "-x": 9.0, "+y": 9.0, "-y": 9.0}, {})
    result = {"objects": [held, first, _row("disk r = 14", {"+z": 8.0}, {})]}
    (line,) = simulation_problems(result, "mm")
    assert line.startswith("2 of 3 objects not held in every test; first: disks disk r = 12: ")
    assert line.endswith("gravity +y: moved 9 mm (more than half its size: 5 mm); 1 more test")
    assert simulation_problems({"objects": [held]}, "mm") == []


def test_quiet_says_an_object_overlapping_a_finger_where_placed_was_not_simulated():
    placed = _row("cylinder r = 0.88", {}, {}) | {"success": False}
    placed["placed_overlap"] = {"body": "finger1", "depth": 0.0974}
    (line,) = simulation_problems({"objects": [placed]}, "in")
    assert line.endswith(
        "cylinder r = 0.88: overlaps finger1 by 0.0974 in where placed: not simulated"
    )


def test_the_summary_says_what_the_simulation_was_run_at():
    """Friction, the motor (its grip, or its stall torque where given; its springs where
    given), the pushes and the mass, from the settings simulation.json keeps."""
    from shapecli.cli.tables import simulation_table
    from shapecli.sim.world import SimSettings

    row = {
        **_row("disk r = 10", {"+x": None}, {"+x": None}),
        "first_contact_error": 0.01,
        "settled_contact_error": 0.01,
        "final_offset": 0.0,
        "penetration": 0.0,
    }
    cases = (
        (SimSettings(), "(friction 0.5, grip 2 N, pushes 1.5 N, object 0.05 kg)"),
        (SimSettings(grip_force=2.6, stiffness=3.342), "grip 2.6 N, springs 3.342 N m/rad,"),
        (SimSettings(stall_torque=0.4, friction=0.3), "(friction 0.3, stall torque 0.4 N m,"),
    )
    for settings, said in cases:
        summary = {"success": 1, "objects": 1, "max_settled_contact_error": 0.01}
        summary |= {"friction": settings.friction, "settings": settings.to_dict()}
        text = simulation_table({"objects": [row], "summary": summary}, "mm")
        assert said in text


def test_quiet_says_which_finger_left_an_object_untested():
    """An object a finger does not touch once it settles is not tested (no gravity or push
    rows): the line names the finger, not a file with no reason in it."""
    unclosed = _row("disk r = 9.6", {}, {}) | {"success": False}
    unclosed["settled_contacts"] = [[1.0, 2.0], None]
    (line,) = simulation_problems({"objects": [unclosed]}, "mm")
    assert line.endswith(
        "disks disk r = 9.6: not closed on: finger 1 does not touch it once it settles "
        "(no test run)"
    )
    lifted = unclosed | {"settled_contacts": [[1.0, 2.0], [3.0, 2.0]]}
    lifted["lift"] = {"planned": 15.0, "reached": 0.04, "contact_error": 0.0}
    (line,) = simulation_problems({"objects": [lifted]}, "mm")
    assert line.endswith("lifted 0.04 mm of the planned 15 mm (no test run)")
