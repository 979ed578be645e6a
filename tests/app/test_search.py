"""The design search (app/search.py): a seeded differential evolution that finds the known
optimum of an analytic objective and of parallel jaws, the same candidates for the same
seed whatever the jobs, candidates ranked, stopped with what was screened, a hand's
screened on its sampled spheres, the polish, a candidate's text in block style."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from shapecli import tolerances as tol
from shapecli.app.search import (
    POLISH_TOL,
    UNMADE,
    Evaluation,
    Evaluator,
    run_search,
    screen,
)
from shapecli.config.search import parse_search_space
from tests.helpers import SEARCHED_GRIPPER


def test_the_search_finds_a_known_optimum():
    """An analytic objective on two free parameters: the passing region is the disk of
    radius 0.5 about (0.3, -0.2) and the margin falls off from its centre, so the optimum
    is (0.3, -0.2) with margin 0.25."""
    space = SimpleNamespace(parameters=[None, None], bounds=[(-1.0, 1.0), (-1.0, 1.0)])

    def evaluate(batch):
        out = []
        for x, y in batch:
            r2 = (x - 0.3) ** 2 + (y + 0.2) ** 2
            margin = 0.25 - r2
            passed = margin > 0
            out.append(Evaluation((x, y), -margin if passed else 1 + r2, passed, margin))
        return out

    result = run_search(space, evaluate, seed=3, budget=2000, patience=30)
    best = result.best
    assert best.passed and np.allclose(best.values, (0.3, -0.2), atol=1e-2)
    assert best.margin == pytest.approx(0.25, abs=1e-4)
    assert result.history == sorted(result.history, reverse=True)  # best so far, per generation
    again = run_search(space, evaluate, seed=3, budget=2000, patience=30)
    assert again.best.values == best.values and len(again.evaluations) == len(result.evaluations)


JAWS = """\
name: jaws
units: mm
mechanism: {type: prismatic, direction: [-1, 0], travel: [-10, 60]}
targets:
  - {type: disk_scale, name: disks, radius: [10, 25], samples: 6, start: 58,
     contact_angle_deg: {search: [10, 40]}}
gripper:
  fingers: 2
  axis_x: 0
  palm: {height: 0, half_width: 60, thickness: 6}
search: {hold: false}  # the derived optimum is the contacts' margin's alone
"""


@pytest.mark.slow
def test_the_search_finds_the_derived_optimum_of_parallel_jaws():
    """Two jaws sliding along x onto disks of radius 10-25 on the palm, touched at the
    contact angle a. The profile makes contact r at p(r) = r (cos a, 1 + sin a) plus its
    travel s(r), with s' = -(1 + sin a) / cos a (the jaw's normal must be the disk's), so
    the jaw is straight; closed on the smallest disk its lowest point is 10 (1 + sin a)
    above the palm and its point nearest the axis (the largest disk's) 25 cos a -
    15 (1 + sin a) / cos a from it. The margin is the smaller gap (over the task's size):
    largest where the palm gap equals the finger gap, 2 (25 cos a - 15 (1 + sin a) / cos a),
    and the fingers cross beyond sin a = 0.4."""
    from scipy.optimize import brentq

    def gaps(a):
        palm = 10 * (1 + math.sin(a))
        finger = 2 * (25 * math.cos(a) - 15 * (1 + math.sin(a)) / math.cos(a))
        return palm, finger

    best = math.degrees(brentq(lambda a: gaps(a)[0] - gaps(a)[1], 0.1, 0.4))
    space = parse_search_space(JAWS, "jaws.yaml")
    at = screen(space, [best])
    assert at.passed
    assert not screen(space, [math.degrees(math.asin(0.4)) + 0.2]).passed  # the fingers cross
    result = run_search(space, lambda b: [screen(space, x) for x in b], seed=0, budget=200)
    # to the polish's resolution (POLISH_TOL of the 30 deg range: 0.03 deg); the margin
    # falls off by at most 4 x itself per radian either side of the kink (the finger gap
    resolution = POLISH_TOL * 30.0
    assert result.best.values[0] == pytest.approx(best, abs=resolution)  # deg
    assert result.best.margin == pytest.approx(at.margin, rel=5 * math.radians(resolution))
    assert result.best.margin <= at.margin * (1 + 1e-9)  # none beats the derived optimum


@pytest.mark.slow
def test_the_same_seed_gives_the_same_candidates_on_one_two_jobs_or_a_cluster():
    import distributed

    space = parse_search_space(SEARCHED_GRIPPER.replace("PALM", "0"), "g.yaml")
    runs = []
    for jobs in (1, 2):
        with Evaluator(space, jobs) as evaluate:
            runs.append(run_search(space, evaluate, seed=5, budget=24))
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        with Evaluator(space, scheduler=cluster.scheduler_address) as evaluate:
            runs.append(run_search(space, evaluate, seed=5, budget=24))
    for other in runs[1:]:
        assert [e.values for e in other.evaluations] == [e.values for e in runs[0].evaluations]
        assert [e.objective for e in other.evaluations] == [
            e.objective for e in runs[0].evaluations
        ]
    other = run_search(space, lambda b: [screen(space, x) for x in b], seed=6, budget=24)
    assert [e.values for e in other.evaluations] != [e.values for e in runs[0].evaluations]


def test_candidates_are_ranked_made_and_failing_below_passing():
    """Objective: a candidate the solver refuses UNMADE, one whose objects fail their first
    contact 3 + their share, a passing one minus its margin, SEARCH_EPSILON_WEIGHT x its
    least epsilon and SEARCH_PUSH_WEIGHT x the share of the pushes it holds (all: the
    disks are held)."""
    text = SEARCHED_GRIPPER.replace("PALM", "0").replace(
        "{search: [25, 60]}", "{search: [-100, 100]}"
    )
    space = parse_search_space(text, "g.yaml")
    refused = screen(space, [0.0, 20.0])  # the family leaves the travel
    crossing = screen(space, [5.0, 20.0])  # the fingers cross on the smallest disks
    good = screen(space, [40.0, 20.0])
    assert refused.objective == UNMADE and "leaves the travel" in refused.failures[0]
    assert 3 < crossing.objective < 4 and "cross each other" in crossing.failures[0]
    bonus = tol.SEARCH_EPSILON_WEIGHT * good.epsilon + tol.SEARCH_PUSH_WEIGHT * good.pushes
    assert good.passed and good.objective == pytest.approx(-(good.margin + bonus))
    assert good.pushes == 1.0
    assert good.margin > 0 and good.epsilon > 0
    assert not refused.passed and math.isinf(refused.margin)


def test_ctrl_c_and_the_limits_stop_with_what_was_screened():
    space = SimpleNamespace(parameters=[None], bounds=[(0.0, 1.0)])
    calls = []
    interrupt = [3]  # Ctrl-C during this call

    def evaluate(batch):
        calls.append(len(batch))
        if len(calls) == interrupt[0]:
            raise KeyboardInterrupt
        return [Evaluation(tuple(x), 1.0 + x[0], False, -math.inf) for x in batch]

    result = run_search(space, evaluate, seed=0, budget=1000)
    assert result.stopped == "interrupted"
    assert len(result.evaluations) == sum(calls[:2]) and len(result.history) == 2
    calls.clear()
    interrupt[0] = 0  # never again
    capped = run_search(space, evaluate, seed=0, budget=30, polish=False)
    assert capped.stopped == "budget of 30 evaluations" and len(capped.evaluations) == 30
    polished = run_search(space, evaluate, seed=0, budget=30)  # 18 global, then the polish
    assert polished.stopped == "polished" and 18 < len(polished.evaluations) <= 30
    assert polished.best.values == (0.0,)  # the bound: 1 + x is least there
    calls.clear()
    timed = run_search(space, evaluate, seed=0, time_limit=0.0)  # the first generation runs
    assert timed.stopped == "time limit of 0 s" and len(timed.evaluations) == calls[0] == 20


HAND = """\
name: searched-hand
units: in
mechanism: {type: revolute3d, point: [2, 0, -0.5], axis: [0, -1, 0], travel_deg: [-60, 90]}
hand:
  palm_radius: 2
  fingers: 1
  outline: {width: 0.8, z: [{search: [0.3, 0.9]}, 2.1]}
  grasps:
    - {type: circular_enveloping, name: enveloping, radius: [0.75, 1.5], samples: 30,
       elevation_deg: {search: [10, 40]}}
search: {hold: false}
"""


def test_a_part_in_the_palm_scores_by_its_overlap_and_below_a_missed_first_contact():
    """The joint moved down below the palm (its y searched): at -8 the smallest disks are
    touched by the wrong part of the finger (first contact fails: 3 + its objects'
    shortfall); at -9 .. -13 every first contact passes but the hub enters the palm, by
    less the lower it sits (1 + the part rows' shortfall, falling with the overlap); at -14
    it passes. The search, and its probes past a range, follow the hub out of the palm."""
    text = SEARCHED_GRIPPER.replace("PALM", "0").replace(
        "center: [{search: [25, 60]}, -15]", "center: [40, {search: [-20, 0]}]"
    )
    space = parse_search_space(text, "g.yaml")
    missed = screen(space, [-8.0, 20.0])
    assert not missed.passed and 3 < missed.objective < 4
    assert "fail their first contact" in missed.failures[0]
    hub = [screen(space, [y, 20.0]) for y in (-9.0, -11.0, -13.0)]
    assert all(not e.passed and "the hub enters the palm" in e.failures[0] for e in hub)
    scores = [e.objective for e in hub]
    assert 1 < scores[2] < scores[1] < scores[0] < 2
    assert screen(space, [-14.0, 20.0]).passed


def test_a_hand_candidate_is_screened_on_its_sampled_spheres():
    """A hand's free parameters (the outline's base, the grasp's elevation): a candidate is
    closed on its sampled spheres and those between its first two and last two samples (36
    of the 117 the full check closes on) and scored by its margin when they all pass."""
    space = parse_search_space(HAND, "hand.yaml")
    good = screen(space, [0.3, 40.0])
    assert good.passed and good.objective == pytest.approx(-good.margin) and 0 < good.margin < 1
    low = screen(space, [0.5, 20.0])  # the smallest spheres touch the finger's base first
    assert not low.passed and 1 < low.objective < 2 and "of 36 objects fail" in low.failures[0]
    outside = screen(space, [0.9, 10.0])  # contacts below the outline
    assert outside.objective == UNMADE and "outside the finger's outline" in outside.failures[0]
    # judged by holding, one finger touches right but holds nothing: it pushes each sphere
    # across the palm
    held = parse_search_space(HAND.replace("search: {hold: false}\n", ""), "hand.yaml")
    alone = screen(held, [0.3, 40.0])
    assert not alone.passed and 0 < alone.objective <= 1
    assert "not held under gravity" in alone.failures[0]


def test_the_polish_finds_a_narrow_window_the_global_search_lands_near():
    """A design that passes only within 0.003 of 0.602 (as the MLab Hand's starts do,
    ~0.1 deg of a 10 deg range), failing candidates graded by their distance to it:
    differential evolution alone, on the whole budget, lands near the window; with the
    compass search polishing its best for the last 40 %, the search passes, and the polish
    is deterministic too."""
    space = SimpleNamespace(parameters=[None], bounds=[(0.0, 1.0)])

    def evaluate(batch):
        out = []
        for (x,) in batch:
            off = abs(x - 0.602)
            margin = 0.0015 - off
            passed = margin > 0
            out.append(Evaluation((x,), -margin if passed else 1 + off, passed, margin))
        return out

    alone = run_search(space, evaluate, seed=0, budget=60, polish=False)
    assert not alone.best.passed and abs(alone.best.values[0] - 0.602) < 0.05
    polished = run_search(space, evaluate, seed=0, budget=60)
    assert polished.best.passed and len(polished.evaluations) <= 60
    assert polished.stopped in ("polished", "budget of 60 evaluations")
    again = run_search(space, evaluate, seed=0, budget=60)
    assert [e.values for e in again.evaluations] == [e.values for e in polished.evaluations]


def test_a_candidate_whose_family_leaves_the_travel_is_made_where_the_travel_may_widen():
    """The refused candidate above, with ``widen_travel: true``: screened as a gripper,
    its travel's start widened below -20 deg (the family runs back past it)."""
    text = (
        SEARCHED_GRIPPER.replace("PALM", "0")
        .replace("{search: [25, 60]}", "{search: [-100, 100]}")
        .replace("  travel_deg: [-20, 90]\n", "  travel_deg: [-20, 90]\n  widen_travel: true\n")
    )
    space = parse_search_space(text, "g.yaml")
    widened = screen(space, [0.0, 20.0])
    assert widened.objective < UNMADE
    assert not any("leaves the travel" in f for f in widened.failures)
    from shapecli.design.derive import derived_task

    task = derived_task(space.task_at((0.0, 20.0)))
    lo, hi = (math.degrees(t) for t in task.mechanism.travel)
    assert lo < -20 and hi == pytest.approx(90)


def test_a_free_parameter_in_block_style_is_written_in_its_place():
    """`{search: ...}` written as a block mapping (as yaml.safe_dump writes it): the value
    replaces it on its own line, the keys after it keep their indentation and every line
    its number."""
    import yaml

    data = yaml.safe_load(JAWS)
    text = yaml.safe_dump(data, sort_keys=False)
    assert "contact_angle_deg:\n    search:\n" in text
    space = parse_search_space(text, "block.yaml")
    (p,) = space.parameters
    resolved = space.text_at([12.5])
    assert resolved.count("\n") == text.count("\n")
    again = yaml.safe_load(resolved)
    assert again["targets"][0]["contact_angle_deg"] == 12.5
    assert {k: v for k, v in again["targets"][0].items() if k != "contact_angle_deg"} == {
        k: v for k, v in data["targets"][0].items() if k != "contact_angle_deg"
    }
    assert space.task_at([12.5]).name == "jaws"
