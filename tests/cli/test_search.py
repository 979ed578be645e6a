"""`shapecli synth` of a task with free parameters (cli/search.py): only synth searches, a
searched gripper passes with more margin than the tuned one, a specification no design meets
is reported."""

import json

import numpy as np
import pytest

from shapecli.cli import app
from shapecli.config import load_text
from shapecli.errors import TaskError
from tests.helpers import SEARCHED_GRIPPER, TASKS, write_task


def test_only_synth_searches(runner, tmp_path):
    """plot refuses a free parameter (pointing to the resolved file); validate checks the
    file at the ranges' middle."""
    path = write_task(tmp_path, SEARCHED_GRIPPER.replace("PALM", "0"))
    result = runner.invoke(app, ["plot", str(path), "--out", str(tmp_path / "p.png")])
    assert result.exit_code == 2
    assert f"{path}:5: mechanism.center[0]: a free parameter" in result.stderr
    checked = runner.invoke(app, ["validate", str(path)])
    assert checked.exit_code == 0 and "ok (2 free parameters for synth to search)" in checked.stdout
    with pytest.raises(TaskError, match="resolved.yaml"):
        load_text(SEARCHED_GRIPPER.replace("PALM", "0"), "g.yaml")


@pytest.mark.slow
def test_a_searched_gripper_passes_with_more_margin_than_the_tuned_one(runner, tmp_path):
    """The joint's x and the start left free: the search's design passes every check in
    full, with a larger margin than the shipped scale-invariant gripper's hand-placed joint
    (40, -15) and start 20 deg; the resolved file reproduces it without searching."""
    path = write_task(tmp_path, SEARCHED_GRIPPER.replace("PALM", "0"))
    out = tmp_path / "o"
    result = runner.invoke(
        app, ["synth", str(path), "--out", str(out), "--budget", "40", "--seed", "1"]
    )
    assert result.exit_code == 0, result.output
    design = json.loads((out / "design.json").read_text())
    assert design["checks"]["passed"]
    search = design["search"]
    assert search["seed"] == 1 and search["evaluations"] == 40
    assert [p["path"] for p in search["parameters"]] == [
        "mechanism.center[0]",
        "targets[0].start_deg",
    ]
    x, start = (p["value"] for p in search["parameters"])
    assert 25 <= x <= 60 and -20 <= start <= 90
    assert len(search["objective_history"]) >= 2
    spread = search["screen_s"]
    assert 0 < spread["median"] <= spread["max"] and spread["mean"] <= spread["max"]
    shipped = (
        (TASKS / "scale_invariant_gripper.yaml").read_text().replace("samples: 40", "samples: 6")
    )
    tuned = write_task(tmp_path, shipped, "tuned.yaml")
    assert (
        runner.invoke(
            app, ["synth", str(tuned), "--out", str(tmp_path / "t"), "--no-export"]
        ).exit_code
        == 0
    )
    tuned_margin = json.loads((tmp_path / "t" / "design.json").read_text())["checks"]["margin"]
    assert design["checks"]["margin"]["value"] > tuned_margin["value"] > 0
    assert "mechanism.center[0] = " in result.stdout and "search: 40 candidates" in result.stdout
    # the resolved file: the same design without searching
    resolved = out / "searched-gripper.resolved.yaml"
    again = runner.invoke(
        app, ["synth", str(resolved), "--out", str(tmp_path / "r"), "--no-export"]
    )
    assert again.exit_code == 0, again.output
    redo = json.loads((tmp_path / "r" / "design.json").read_text())
    assert "search" not in redo
    assert (
        np.max(np.abs(np.subtract(redo["profile"]["points"], design["profile"]["points"]))) <= 1e-9
    )
    assert redo["checks"]["margin"] == design["checks"]["margin"]


def test_a_specification_no_design_meets_is_reported(runner, tmp_path):
    """The joint inside the smallest disk's reach: every candidate's finger crosses its
    mirror image or misses; exit 1, the best candidate written, the reason printed."""
    text = SEARCHED_GRIPPER.replace("PALM", "0").replace("{search: [25, 60]}", "{search: [1, 4]}")
    path = write_task(tmp_path, text)
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(path), "--out", str(out), "--budget", "20"])
    assert result.exit_code == 1, result.output
    assert "no candidate in the ranges passes; the best fails:" in result.stdout
    design = json.loads((out / "design.json").read_text())
    assert design["checks"]["passed"] is False
    assert design["search"]["passing_screened"] == 0
    assert design["search"]["simulation"] == {
        "verified": False,
        "why": "no candidate passed the screen",
    }
    assert (out / "searched-gripper.resolved.yaml").exists()


def test_a_value_chosen_at_an_end_of_its_range_is_said_to_press_against_it():
    from types import SimpleNamespace

    from shapecli.cli.search import search_lines
    from shapecli.config.search import FreeParameter

    def parameter(name, lo, hi):
        return FreeParameter((name,), lo, hi, 7, (0, 0))

    space = SimpleNamespace(
        parameters=[parameter("a", 0.0, 80.0), parameter("b", -40.0, 90.0), parameter("c", 0, 1)]
    )
    result = SimpleNamespace(screened=3, seconds=1.0, stopped="polished", evaluations=[])
    lines = search_lines(space, [79.995, -39.8, 0.5], result, 1, True)
    assert lines[1] == (
        "    a = 79.995  (searched 0 .. 80, line 7; at its upper end: the range stopped the "
        "search, a wider one may do better)"
    )
    assert lines[2] == "    b = -39.8  (searched -40 .. 90, line 7)"  # 1e-3 of 130: 0.13
    assert lines[3] == "    c = 0.5  (searched 0 .. 1, line 7)"
    # nothing passed: 5 % of the span from an end presses against it
    failed = SimpleNamespace(**vars(result), best=None, beyond=[])
    lines = search_lines(space, [76.5, -39.8, 0.5], failed, 1, False)
    assert lines[1].endswith(
        "near its upper end: nothing passed inside the range, it may pass past it)"
    )
    assert space.parameters[0].to_dict(76.5, passed=False)["at_end"] == "upper"
    assert "at_end" not in space.parameters[0].to_dict(76.5, passed=True)


@pytest.mark.slow
def test_a_search_that_finds_nothing_says_which_range_to_widen(runner, tmp_path):
    """The cone gripper at its stated normal with its joint's x searched in 35 .. 60: no
    candidate passes there, the best presses against 35, yet the probes past the range find
    passing joints beyond both ends (x = 81 passes at full check: the x range, not the
    task, is what fails)."""
    text = (TASKS / "cone_gripper.yaml").read_text()
    text = text.replace("center: [40, -15]", "center: [{search: [35, 60]}, -15]")
    text = text.replace(
        "normal_offset_deg: [{search: auto}, {search: auto}]", "normal_offset_deg: 0"
    )
    assert "search: auto" not in text
    path = write_task(tmp_path, text)
    out = tmp_path / "o"
    options = ["--budget", "40", "--seed", "0", "--no-export"]
    result = runner.invoke(app, ["synth", str(path), "--out", str(out), *options])
    assert result.exit_code == 1, result.output
    assert "where to look" in result.stdout
    assert "mechanism.center[0] passes the screen past its" in result.stdout
    design = json.loads((out / "design.json").read_text())
    beyond = design["search"]["beyond_ranges"]
    assert {(b["path"], b["end"]) for b in beyond if b["passed"]} >= {
        ("mechanism.center[0]", "upper")
    }
    wide = write_task(tmp_path, text.replace("[35, 60]", "[35, 90]"), "wide.yaml")
    again = runner.invoke(app, ["synth", str(wide), "--out", str(tmp_path / "w"), *options])
    assert again.exit_code == 0, again.output


def test_a_chosen_design_that_mujoco_drops_says_where():
    """When none of the best candidates closed on in MuJoCo holds every object, the report
    says which gravity directions drop them and points to `shapecli simulate`; a chosen
    one that holds gets the one line."""
    from shapecli.cli.search import _simulation_line

    run = {"values": [1.0], "held": False, "simulated": 15, "held_gravity": 14, "success": 7}
    run |= {"friction": 0.5, "seconds": 29.0}
    run["gravity_held"] = {"+x": 15, "-x": 15, "+y": 14, "-y": 14, "+z": 15, "-z": 15}
    text = _simulation_line([run, {**run, "values": [2.0]}], (1.0,))
    head, tail = text.split("\n")
    assert "the chosen one holds 14 of 15 objects under gravity" in head
    assert "none of the 2 closed on held every object" in tail
    assert "gravity +y 14 of 15, -y 14 of 15 held" in tail and "shapecli simulate" in tail
    held = {**run, "held": True, "held_gravity": 15, "gravity_held": {"+x": 15}}
    assert "\n" not in _simulation_line([held], (1.0,))
