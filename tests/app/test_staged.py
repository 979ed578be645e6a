"""The grasp-by-grasp search of a hand specification (shapecli.app.staged), on the MLab
specification with a stand-in screen whose optimum is known (the real screen takes ~2 s a
candidate: `make bench-search` runs it)."""

from __future__ import annotations

import math

import pytest
import yaml

from shapecli.app.search import Evaluation
from shapecli.app.staged import STAGED_SHARE, grasp_stages, run_staged_search, stage_shares
from shapecli.config.search import load_search_space, parse_search_space
from tests.helpers import ROOT

SPEC = ROOT / "tasks" / "mlab_hand.yaml"
# the enveloping elevation, the heights, the passing starts and the fingertip cone's normal
# offset of tasks/mlab_hand.resolved.yaml, as the stand-in's optimum (by parameter)
TARGET = {
    "hand.grasps[0].elevation_deg": 26.437587211262695,
    "hand.grasps[1].height": 2.1115119327791034,
    "hand.grasps[1].start_deg": -12.472422614693642,
    "hand.grasps[2].height": 3.231303591839969,
    "hand.grasps[2].normal_offset_deg": 8.236440021289567,
    "hand.grasps[2].start_deg": -10.110416021198034,
}
# the share of its range within which a parameter passes: the starts' windows are as narrow
# as the real ones; the cone's offset passes wherever the contacts hold (here: within half
# its range), the heights within a tenth of theirs
PASS_SHARE = {
    "hand.grasps[2].normal_offset_deg": 0.5,
    "hand.grasps[1].height": 0.1,
    "hand.grasps[2].height": 0.1,
}
ELEVATION = TARGET["hand.grasps[0].elevation_deg"]
START1 = TARGET["hand.grasps[1].start_deg"]


def _one_per_grasp():
    """The specification with its fingertip cone's offset and the heights written in (the
    resolved values): one free parameter a grasp, the stages whose retries and moves the
    tests below count."""
    text = SPEC.read_text()
    for free, name in (
        ("normal_offset_deg: {search: auto}", "hand.grasps[2].normal_offset_deg"),
        ("height: {search: [1.9, 2.4]}", "hand.grasps[1].height"),
        ("height: {search: [2.9, 3.4]}", "hand.grasps[2].height"),
    ):
        assert free in text, free
        text = text.replace(free, f"{free.split(':')[0]}: {TARGET[name]}")
    return parse_search_space(text, str(SPEC))


def _stand_in(log):
    """Scores a candidate of a stage (or of the whole specification) by its distance from
    TARGET in shares of each range, passing within 0.2 % of them (0.04 deg of a 20 deg
    start range, as narrow as the real windows); records which space and grasps each batch
    saw."""

    def evaluate(xs, space):
        grasps = [space.grasp_of(p) for p in space.parameters]
        names = [p.name for p in space.parameters]
        widths = [hi - lo for lo, hi in space.bounds]
        count = len(yaml.safe_load(space.text)["hand"]["grasps"])
        log.append((tuple(grasps), count, len(xs)))
        out = []
        for x in xs:
            miss = max(_miss(v, n, w) for v, n, w in zip(x, names, widths, strict=True))
            ok = miss < 2e-3
            out.append(Evaluation(tuple(x), miss, ok, -miss if ok else 0.0))
        return out

    return evaluate


def _miss(value: float, name: str, width: float) -> float:
    """How far ``value`` is from TARGET's, in shares of 2e-3 / PASS_SHARE of its range
    (passing below 2e-3)."""
    return abs(value - TARGET[name]) / width * 2e-3 / PASS_SHARE.get(name, 2e-3)


def _alike(xs):
    """Grasp 0's stage: every value passes alike (its own stage cannot tell them apart)."""
    return [Evaluation(tuple(x), -0.5, True, 0.5) for x in xs]


def _near_30_deg(band: float):
    """A stand-in where grasp 0's stage passes every value alike but grasp 1 passes only
    with grasp 0's value within ``band`` deg of 30 deg and its start at TARGET's."""
    passing = _stand_in([])

    def evaluate(xs, stage):
        grasps = [stage.grasp_of(p) for p in stage.parameters]
        if grasps == [0]:
            return _alike(xs)
        if 1 not in grasps:
            return passing(xs, stage)
        data = yaml.safe_load(stage.text)["hand"]["grasps"]
        out = []
        for x in xs:
            x0 = x[0] if 0 in grasps else data[0]["elevation_deg"]
            x1 = x[grasps.index(1)]
            off = max(0.0, abs(x0 - 30.0) - band) / 20.0  # 0 within the band
            miss = abs(x1 - START1) / 20.0 + off
            ok = off == 0.0 and miss < 2e-3
            out.append(Evaluation(tuple(x), -0.5 if ok else 1.0 + miss, ok, 0.5 if ok else 0.0))
        return out

    return evaluate


def test_a_specification_is_searched_grasp_by_grasp_then_whole():
    space = load_search_space(SPEC)
    assert grasp_stages(space) == [0, 1, 2]
    log = []
    result = run_staged_search(space, _stand_in(log), seed=0, budget=300)
    # each stage sees its grasp's parameter alone on the task cut to the grasps before it;
    # the last one every grasp (the pinch and the lying cylinders after it: auto)
    stage_batches = [(g, n) for g, n, _ in log if len(set(g)) == 1]
    assert {g for g, _ in stage_batches} == {(0,), (1, 1), (2, 2, 2)}
    assert all(n == (g[0] + 1 if g[0] < 2 else 5) for g, n in stage_batches)
    assert [s["grasp"] for s in result.stages] == [0, 1, 2]
    assert all(s["passed"] for s in result.stages)
    # ... then the whole specification, from the staged values
    assert all(n == 5 for g, n, _ in log if len(set(g)) == 3)
    best = result.best
    assert best.passed
    for v, p, (lo, hi) in zip(best.values, space.parameters, space.bounds, strict=True):
        assert _miss(v, p.name, hi - lo) < 2e-3
    assert sum(n for *_, n in log) <= 300
    # every candidate's screen time, the stages' included
    assert len(result.screen_seconds) == result.screened == sum(n for *_, n in log)
    # the same seed gives the same search
    again = run_staged_search(space, _stand_in([]), seed=0, budget=300)
    assert [e.values for e in again.evaluations] == [e.values for e in result.evaluations]


def test_a_stage_gets_the_budget_in_proportion_to_its_free_parameters():
    """The staged share of the budget is split by the stages' free parameters: the
    specification's stages have one, two (the pad's height and start) and three (the
    sphere pad's height, cone offset and start); with one a grasp they share it evenly."""
    space = load_search_space(SPEC)
    stages = grasp_stages(space)
    total = int(300 * STAGED_SHARE)
    assert stage_shares(space, stages, 300) == [total // 6, total // 3, total // 2]
    even = _one_per_grasp()
    assert stage_shares(even, grasp_stages(even), 300) == [total // 3] * 3
    # never fewer than two a stage, however small the budget
    assert stage_shares(space, stages, 3) == [2, 2, 2]


def test_a_stage_writes_the_earlier_grasps_values_in():
    space = load_search_space(SPEC)
    fixed = {
        ("hand", "grasps", 0, "elevation_deg"): 26.5,
        ("hand", "grasps", 1, "height"): 2.1,
        ("hand", "grasps", 1, "start_deg"): -11.25,
    }
    stage = space.cut_to_grasps(3, fixed)
    data = yaml.safe_load(stage.text)
    assert len(data["hand"]["grasps"]) == 3
    assert data["hand"]["grasps"][0]["elevation_deg"] == 26.5
    assert data["hand"]["grasps"][1]["height"] == 2.1
    assert data["hand"]["grasps"][1]["start_deg"] == -11.25
    assert [p.name for p in stage.parameters] == [
        "hand.grasps[2].height",
        "hand.grasps[2].normal_offset_deg",
        "hand.grasps[2].start_deg",
    ]


def test_a_task_with_parameters_outside_its_grasps_is_searched_at_once():

    text = SPEC.read_text().replace("palm_radius: 2\n", "palm_radius: {search: [1.9, 2.1]}\n")
    space = parse_search_space(text, "spec.yaml")
    assert any(space.grasp_of(p) is None for p in space.parameters)
    assert grasp_stages(space) is None


@pytest.mark.slow
def test_a_stage_that_does_not_pass_searches_again_while_the_budget_leaves_room():
    """Grasp 1's stand-in never passes: its stage searches 1 + STAGE_RETRIES times (its
    share each, the last one what is left of it once the later stage's share and a quarter
    of the polish's are kept: half a share); the others once; the later stage still passes,
    and the whole run keeps to its budget. With grasp 2 failing too, the last stage gets no
    retry: the budget leaves it none (only the polish's quarter)."""
    from shapecli.app.staged import STAGE_RETRIES

    space = _one_per_grasp()
    passing = _stand_in([])

    def failing(*grasps):
        def evaluate(xs, stage):
            out = passing(xs, stage)
            if any(stage.grasp_of(p) in grasps for p in stage.parameters):
                return [Evaluation(e.values, 1.0 + e.objective, False, -math.inf) for e in out]
            return out

        return evaluate

    budget = 300
    result = run_staged_search(space, failing(1), seed=0, budget=budget)
    searches = {s["grasp"]: s["searches"] for s in result.stages}
    assert searches == {0: 1, 1: 1 + STAGE_RETRIES, 2: 1}
    assert result.stages[1]["evaluations"] == 60 + 60 + 30  # the last retry: half a share
    assert not result.stages[1]["passed"] and result.stages[2]["passed"]
    assert len(result.evaluations) >= 30 and result.screened <= budget
    both = run_staged_search(space, failing(1, 2), seed=0, budget=budget)
    searches = {s["grasp"]: s["searches"] for s in both.stages}
    assert searches == {0: 1, 1: 1 + STAGE_RETRIES, 2: 1}
    assert not both.stages[2]["passed"] and both.screened <= budget


def test_a_stage_searches_with_the_one_before_where_moving_it_is_not_enough(monkeypatch):
    """Grasp 1 passes only where grasp 0's value is within 1 deg of 30 deg, which grasp 0's
    own stage cannot see (all its values pass alike) and its least-like candidate misses;
    where the strips cannot tell where grasp 1 has room (here: made so), the two grasps'
    parameters are then searched together, and both stages' values are the pair found."""
    monkeypatch.setattr("shapecli.app.staged.claim_free", lambda stage, at=None: None)
    space = _one_per_grasp()
    evaluate = _near_30_deg(1.0)
    # the joint search of the two grasps' values needs its share of 500 to close in
    result = run_staged_search(space, evaluate, seed=0, budget=500)
    stage0, stage1 = result.stages[0], result.stages[1]
    assert stage1["searches"] == 3 and stage1["passed"]
    assert abs(stage0["values"][0] - 30.0) < 1.0 and stage0["moved"] == 2
    assert abs(stage1["values"][0] - START1) < 2e-3 * 20
    assert result.best.passed and abs(result.best.values[0] - 30.0) < 1.0


def test_a_stage_with_no_room_left_by_the_one_before_moves_that_one():
    """Grasp 1 passes only where grasp 0's value is near an end of its range (below 22 or
    above 38 deg), which grasp 0's own stage cannot see (all its values pass alike): when
    grasp 1's stage fails, grasp 0 moves to its passing candidate least like its first
    choice, and grasp 1 passes there."""
    space = _one_per_grasp()
    passing = _stand_in([])

    def evaluate(xs, stage):
        grasps = [stage.grasp_of(p) for p in stage.parameters]
        if grasps == [0]:
            return _alike(xs)
        data = yaml.safe_load(stage.text)["hand"]["grasps"]
        x0 = data[0]["elevation_deg"] if len(grasps) < 3 else None
        out = passing(xs, stage)
        if grasps == [1] and not (x0 < 22 or x0 > 38):
            return [Evaluation(e.values, 1.0 + e.objective, False, -math.inf) for e in out]
        return out

    first = run_staged_search(space, evaluate, seed=0, budget=300)
    stage0, stage1 = first.stages[0], first.stages[1]
    assert stage0.get("moved") == 1 and stage1["searches"] == 2 and stage1["passed"]
    assert stage0["values"][0] < 22 or stage0["values"][0] > 38
    assert first.stages[2]["passed"]


def test_a_stage_moves_the_one_before_where_the_strips_leave_it_room(monkeypatch):
    """Grasp 1 passes only where grasp 0's value is within 3 deg of 30 deg (its least-like
    candidate, at an end of the range, misses that); the strips say where grasp 1 has room
    (stand-in: a window round grasp 1's target start, at grasp 0's values within 3 deg of
    30 deg only): the second retry moves grasp 0 to one of those and searches grasp 1
    within that window, where it passes."""
    space = _one_per_grasp()
    asked = []

    def free(stage, at=None):
        x0 = yaml.safe_load(stage.text)["hand"]["grasps"][0]["elevation_deg"]
        asked.append(x0)
        return [START1 - 0.3, START1 + 0.3] if abs(x0 - 30.0) <= 3.0 else []

    monkeypatch.setattr("shapecli.app.staged.claim_free", free)
    evaluate = _near_30_deg(3.0)
    result = run_staged_search(space, evaluate, seed=0, budget=400)
    stage0, stage1 = result.stages[0], result.stages[1]
    assert len(asked) > 1  # several of grasp 0's passing values looked at
    assert stage1["passed"] and stage1["searches"] == 3
    lo, hi = stage1["claim_free"]
    assert lo <= START1 <= hi and hi - lo < 1.2  # the window and a grid step round it
    assert abs(stage0["values"][0] - 30.0) <= 3.0 and stage0["moved"] == 2
    assert result.best.passed


def test_the_strips_leave_the_cylinder_pad_a_window_around_its_found_start():
    """shapecli.app.claim_scan on the MLab specification's cylinder stage at the found
    elevation and pad height: no strip lies inside another grasp's objects for pad starts
    in a window about 3 deg wide (at 2.0 in up it was 1.5) that holds the start the search
    found, and only there; the stage of two parameters (the pad's height and start) scans
    its start with the height where it is given, and finds the same window."""
    from shapecli.app.claim_scan import claim_free, narrowed, scanned

    space = _one_per_grasp()
    stage = space.cut_to_grasps(2, {space.parameters[0].path: ELEVATION})
    assert [p.name for p in stage.parameters] == ["hand.grasps[1].start_deg"]
    free = claim_free(stage)
    assert free and min(free) <= START1 <= max(free)
    assert 0.5 < max(free) - min(free) < 4.0
    both = load_search_space(SPEC)
    stage2 = both.cut_to_grasps(2, {both.parameters[0].path: ELEVATION})
    names = [p.name for p in stage2.parameters]
    assert names == ["hand.grasps[1].height", "hand.grasps[1].start_deg"]
    assert scanned(stage2) == 1
    height = TARGET["hand.grasps[1].height"]
    assert claim_free(stage2, (height, 0.0)) == free
    cut = narrowed(stage2, free)
    assert cut.bounds[0] == stage2.bounds[0]  # the height's range kept
    assert cut.bounds[1][0] <= min(free) and max(free) <= cut.bounds[1][1] < stage2.bounds[1][1]
