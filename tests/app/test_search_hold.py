"""Holding in the design search (app/search_hold.py, thesis §9.2): a gripper whose fingers
press disks above their equator, with no palm, holds them against gravity towards where
the palm would be only by friction: the cone of a contact whose normal lies alpha below
the horizontal reaches up only when tan(alpha) < mu (the motor's grip made large, so that
force never limits). A candidate that touches as planned but does not hold fails the
search; the opt-out ``search: {hold: false}`` judges by first contact alone, as before."""

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from shapecli import tolerances as tol
from shapecli.app.search import MARGIN_CAP, run_search, screen
from shapecli.checks.hold import Hold
from shapecli.checks.shortfall import hold_shortfall
from shapecli.cli import app
from shapecli.config import load_text
from shapecli.config.search import parse_search_space
from shapecli.errors import TaskError
from tests.helpers import SEARCHED_GRIPPER, write_task

NO_PALM = SEARCHED_GRIPPER.replace("  palm: {height: PALM, half_width: 40, thickness: 6}\n", "")
NO_PALM = NO_PALM.replace("contact_angle_deg: 30", "contact_angle_deg: {search: [ANGLES]}")


def gripper(friction=0.5, angles="0, 45", hold=None):
    """The palmless gripper at ``friction``, its joint's x, contact angle and start free."""
    text = NO_PALM.replace("ANGLES", angles)
    text += f"simulation: {{friction: {friction}, motor: {{grip: 1000}}}}\n"
    if hold is not None:
        text += f"search: {{hold: {str(hold).lower()}}}\n"
    return parse_search_space(text, "g.yaml")


def test_a_candidate_that_touches_but_does_not_hold_fails_and_one_that_holds_passes():
    """At mu = 0.5 the disks are held up to alpha = atan(0.5) = 26.57 deg: just below it
    the candidate passes, just above it every contact passes its check but no force in the
    cones points up, so every load's margin is 0 and its hold shortfall 1; at mu = 0.7
    (tan 30 deg = 0.577 < 0.7) the 30 deg candidate holds."""
    edge = math.degrees(math.atan(0.5))
    space = gripper()
    below = screen(space, [40.0, edge - 0.5, 20.0])
    above = screen(space, [40.0, edge + 0.5, 20.0])
    assert below.passed and below.objective < 0 and below.epsilon > 0
    assert not above.passed and above.objective == pytest.approx(1.0, abs=1e-9)
    assert "disks: disk r = 15 at (0, 15) is not held under gravity" in above.failures[0]
    assert "at friction 0.5" in above.failures[0] and "6 of 6 objects" in above.failures[0]
    assert screen(gripper(friction=0.7), [40.0, 30.0, 20.0]).passed


def test_the_opt_out_judges_by_first_contact_alone():
    """``search: {hold: false}``: the candidate that does not hold passes, scored minus its
    margin (capped), with no epsilon nor pushes; the margin is the one the holding search
    sees, which adds its epsilon's and its pushes' shares."""
    edge = math.degrees(math.atan(0.5))
    values = [40.0, edge + 0.5, 20.0]
    off = screen(gripper(hold=False), values)
    on = screen(gripper(friction=0.7), values)  # held: the same contacts and margin
    assert off.passed and off.objective == -min(off.margin, MARGIN_CAP)
    assert math.isnan(off.epsilon) and "epsilon" not in off.to_dict()
    assert math.isnan(off.pushes) and "pushes" not in off.to_dict()
    assert on.passed and on.margin == off.margin and 0.0 < on.pushes <= 1.0
    bonus = tol.SEARCH_EPSILON_WEIGHT * on.epsilon + tol.SEARCH_PUSH_WEIGHT * on.pushes
    assert on.objective == pytest.approx(-(on.margin + bonus))


def test_a_range_where_nothing_holds_fails_the_search_unless_it_opts_out():
    """Contact angles 27-35 deg: every candidate touches as planned but none holds at
    mu = 0.5; with the opt-out the same search passes."""
    runs = {
        hold: run_search(
            space, lambda b, s=space: [screen(s, x) for x in b], seed=0, budget=12, polish=False
        )
        for hold, space in (
            (True, gripper(angles="27, 35")),
            (False, gripper(angles="27, 35", hold=False)),
        )
    }
    held, free = runs[True], runs[False]
    assert not any(e.passed for e in held.evaluations)
    made = [e for e in held.evaluations if e.objective <= 1.0]  # touched as planned
    assert made and all("not held under gravity" in e.failures[0] for e in made)
    assert free.best.passed
    # the same candidates where both touch as planned: held ones fail, the opt-out passes
    same = {e.values: e for e in free.evaluations}
    assert all(same[e.values].passed for e in made if e.values in same)


def _object(margins):
    loads = tuple(
        Hold(f"gravity {axis}", m >= 1.0, m, 1.0 / m if m else math.inf, math.nan)
        for axis, m in zip(("+x", "-x", "+y", "-y", "+z", "-z"), margins, strict=True)
    )
    return SimpleNamespace(held_gravity=min(margins) >= 1.0, loads=loads)


def test_the_hold_shortfall_is_the_mean_of_one_minus_each_objects_worst_gravity_margin():
    held = _object([5.0, 5.0, 3.0, np.inf, 2.0, 2.0])
    near = _object([5.0, 5.0, 0.9, np.inf, 2.0, 0.95])
    hopeless = _object([0.0] * 6)
    assert hold_shortfall([held]) == 0.0
    assert hold_shortfall([held, near]) == pytest.approx((0.0 + 0.1) / 2)
    assert hold_shortfall([near, hopeless, held]) == pytest.approx((0.1 + 1.0 + 0.0) / 3)


def test_the_search_section_is_a_task_key_and_no_free_value():
    """``search:`` at the top of a task file is its settings (no free parameter there);
    an unknown setting is refused."""
    text = SEARCHED_GRIPPER.replace("PALM", "0") + "search: {hold: false}\n"
    space = parse_search_space(text, "g.yaml")
    assert [p.name for p in space.parameters] == ["mechanism.center[0]", "targets[0].start_deg"]
    assert space.task_at(space.midpoint()).search.hold is False
    with pytest.raises(TaskError, match="holds"):
        load_text(
            SEARCHED_GRIPPER.replace("PALM", "0")
            .replace("{search: [25, 60]}", "40")
            .replace("      search: auto", "      20")
            + "search: {holds: false}\n",
            "g.yaml",
        )


@pytest.mark.slow
def test_synth_records_whether_the_chosen_design_held_in_mujoco(runner, tmp_path):
    """A holding search closes its chosen design on in MuJoCo (each target's smallest,
    middle and largest disk) and says so in design.json; the opt-out does not."""
    pytest.importorskip("mujoco")
    records = {}
    for hold in (True, False):
        text = SEARCHED_GRIPPER.replace("PALM", "0") + f"search: {{hold: {str(hold).lower()}}}\n"
        path = write_task(tmp_path, text, f"g{hold}.yaml")
        out = tmp_path / f"o{hold}"
        args = ["synth", str(path), "--out", str(out), "--budget", "12", "--seed", "1"]
        result = runner.invoke(app, args)
        assert result.exit_code == 0, result.output
        records[hold] = json.loads((out / "design.json").read_text())["search"]
    sim = records[True]["simulation"]
    assert sim["verified"] and sim["held"] is True
    run = sim["candidates"][0]
    assert run["simulated"] == 3 and run["held_gravity"] == 3
    assert "simulation" not in records[False] and "epsilon" not in records[False]["best_screened"]


@pytest.mark.slow
def test_a_candidate_dropping_an_object_in_mujoco_gives_way_to_the_next(monkeypatch):
    """The best candidate that passes in full is closed on in MuJoCo; where it drops an
    object the next one is, and the first that holds is chosen (the simulation stood in for:
    the best 'drops', the next 'holds'); without MuJoCo the best is chosen, and the
    search section says it was not verified."""
    import shapecli.cli.search as cli_search
    from shapecli.app.pipeline import Options
    from shapecli.app.search import search_section

    space = parse_search_space(SEARCHED_GRIPPER.replace("PALM", "0"), "g.yaml")
    runs = []

    def fake(design_dict, jobs):
        runs.append(design_dict["mechanism"]["center"][0])
        return {"held": len(runs) > 1, "simulated": 3, "held_gravity": 3, "seconds": 0.0}

    monkeypatch.setattr(cli_search, "simulated", fake)
    monkeypatch.setattr(cli_search, "simulates", lambda task: True)
    options = Options(export=False)
    task, outcome, values, result, verified = cli_search.search_and_verify(
        space, options, 1, 12, None, 1, None, True
    )
    ranked = [e for e in result.ranked() if e.passed]
    assert len(runs) == 2 and verified == 2 and outcome.design.passed
    assert tuple(values) == ranked[1].values  # the best dropped an object
    assert runs == [ranked[0].values[0], ranked[1].values[0]]
    section = search_section(space, result, values, 1, verified)["simulation"]
    assert section["verified"] and section["held"] and len(section["candidates"]) == 2

    monkeypatch.setattr(cli_search, "simulates", lambda task: False)
    monkeypatch.setattr(cli_search, "has_mujoco", lambda: False)
    *_, values, result, verified = cli_search.search_and_verify(
        space, options, 1, 12, None, 1, None, True
    )
    assert tuple(values) == ranked[0].values and verified == 1
    section = search_section(space, result, values, 1, verified)["simulation"]
    assert section == {"verified": False, "why": "the sim extra (MuJoCo) is not installed"}


HAND = """\
name: screened-hand
units: in
mechanism: {type: revolute3d, point: [2, 0, -0.5], axis: [0, -1, 0], travel_deg: [-60, 90]}
hand:
  palm_radius: 2
  fingers: FINGERS
  outline: {width: 0.8, z: [0.3, 2.1]}
  grasps:
    - {type: circular_enveloping, name: enveloping, radius: [0.75, 1.5], samples: 10,
       elevation_deg: 30}
"""


@pytest.mark.slow
def test_the_screen_asks_the_loads_and_the_epsilons_only_of_a_hand_that_holds():
    """The screen's holding analysis: the six gravity loads and the four pushes (the full
    analysis's loads and verdicts; their margins below 1 the full's, from 1 on a lower
    bound of them: the screen reads a margin only up to 1), and the epsilons
    where every object is held (three fingers: the full analysis's least, and its value
    for each object that may be the least) or none (one finger holds nothing: NaN)."""
    from shapecli.design.derive import solved_derived
    from shapecli.design.hand import hand_design, hand_holds_of
    from shapecli.targets.hand_objects import screen_objects

    for fingers, held in ((3, True), (1, False)):
        task, solution = solved_derived(load_text(HAND.replace("FINGERS", str(fingers)), "h"))
        objects = screen_objects(task.hand.objects)
        design = hand_design(task, solution, objects, tol.SEARCH_CONTACT_GRID)
        full = hand_holds_of(task, design, objects)
        quick = hand_holds_of(task, design, objects, screen=True)
        assert all(h.held_gravity for h in full) is held and len(full) == 10
        # one finger alone holds nothing and is not warned of; three hold every sphere
        made = hand_design(task, solution, objects, hold=True)
        assert not [w for w in made.warnings if "holding" in w]
        for f, q in zip(full, quick, strict=True):
            assert [h.load for h in q.loads] == [h.load for h in f.loads]
            assert [h.held for h in q.loads] == [h.held for h in f.loads]
            for a, b in zip(q.loads, f.loads, strict=True):
                if b.margin < 1.0:  # solved on the whole cones, in another HiGHS batch
                    assert a.margin == pytest.approx(b.margin, rel=1e-9)
                else:
                    assert 1.0 <= a.margin <= b.margin * (1 + 1e-9)
            if not held:
                assert math.isnan(q.epsilon)
            elif not math.isnan(q.epsilon):  # given where it may be the least: the full's
                assert q.epsilon == f.epsilon
        if held:  # the screen's bounds are the pyramids', below the full analysis's
            assert any(
                a.margin < b.margin * (1 - 1e-6)
                for f, q in zip(full, quick, strict=True)
                for a, b in zip(q.loads, f.loads, strict=True)
            )
        if held:  # the least, which ranks the candidate, is the full analysis's
            least = min(h.epsilon for h in full)
            assert min(h.epsilon for h in quick if not math.isnan(h.epsilon)) == least
            left = [f for f, q in zip(full, quick, strict=True) if math.isnan(q.epsilon)]
            assert all(f.epsilon >= least for f in left)


def test_a_finger_closed_into_another_first_gives_no_contact():
    """A finger whose check has a first-touch configuration but no point or normal (fingers
    that collide before it reaches the object: a box mesh's first contact in a failing
    design) is left out of the object's holding analysis, not fed to the LP as NaN: here
    finger 0's check is every finger's (the grasp is three-fold), so the sphere is not
    grasped at all."""
    from dataclasses import replace

    from shapecli.design.derive import solved_derived
    from shapecli.design.hand import hand_design, hand_holds_of
    from shapecli.targets.hand_objects import screen_objects

    task, solution = solved_derived(load_text(HAND.replace("FINGERS", "3"), "h"))
    objects = screen_objects(task.hand.objects)
    design = hand_design(task, solution, objects, tol.SEARCH_CONTACT_GRID)
    checks = list(design.first_contact)
    k = next(i for i, c in enumerate(checks) if c.sampled and math.isfinite(c.t))
    nan = np.full(3, np.nan)
    checks[k] = replace(checks[k], point=nan, normal=nan, ok=False, reason="they collide")
    assert not checks[k].touches and math.isfinite(checks[k].t)
    full = hand_holds_of(task, design, objects)
    broken = hand_holds_of(task, replace(design, first_contact=tuple(checks)), objects)
    assert len(broken) == len(full)
    changed = [(a, b) for a, b in zip(full, broken, strict=True) if a.fingers != b.fingers]
    ((before, after),) = changed
    assert before.fingers == 3 and after.fingers == 0 and before.held_gravity
    assert not any(h.held for h in after.loads) and after.name == f"sphere r = {before.size:.4g}"
