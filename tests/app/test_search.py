"""The design search (shapecli.config.search, shapecli.app.search): free parameters in a task
file, a seeded differential evolution that finds the known optimum of an analytic objective
and a passing gripper with a larger margin than the hand-tuned one, the same design for the
same seed whatever the jobs, a resolved file that reproduces it, and a specification no
design meets reported as such."""

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from shapecli.app.search import POLISH_TOL, Evaluation, Evaluator, run_search, screen
from shapecli.cli import app
from shapecli.config import load_text
from shapecli.config.search import parse_search_space
from shapecli.errors import TaskError
from tests.helpers import TASKS

GRIPPER = """\
name: searched-gripper
units: mm
mechanism:
  type: revolute
  center: [{search: [25, 60]}, -15]   # the joint's x, placed by the search
  travel_deg: [-20, 90]
targets:
  - type: disk_scale
    name: disks
    radius: [15, 30]
    contact_angle_deg: 30
    samples: 6
    start_deg:
      search: auto
gripper:
  fingers: 2
  symmetry: mirror
  axis_x: 0
  palm: {height: PALM, half_width: 40, thickness: 6}
export:
  formats: [svg]
  part: {thickness: 8, back_offset: 6, hub_radius: 7, bore_diameter: 5}
"""


def _write(tmp_path, text, name="task.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_free_parameters_are_found_with_their_lines_and_ranges():
    space = parse_search_space(GRIPPER.replace("PALM", "0"), "g.yaml")
    names = [(p.name, p.lo, p.hi, p.line) for p in space.parameters]
    # auto: a start ranges over the travel
    assert names == [("mechanism.center[0]", 25, 60, 5), ("targets[0].start_deg", -20, 90, 14)]
    text = space.text_at([40.0, 20.0])
    assert "center: [40.0, -15]   # the joint's x" in text  # comments and lines kept
    assert text.count("\n") == GRIPPER.count("\n")
    task = load_text(text, "g.yaml")
    assert task.mechanism.center == (40.0, -15.0)


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("{search: [60, 25]}", "expected min < max, got [60, 25]"),
        ("{search: [1, two]}", "expected search: [min, max] with two numbers"),
        ("{search: auto}", "`search: auto` knows the range of a start"),
        ("{search: [25, 60], step: 1}", "a free parameter takes only `search`, got also step"),
    ],
)
def test_a_free_parameter_written_wrongly_is_a_located_error(value, expected, runner, tmp_path):
    text = GRIPPER.replace("PALM", "0").replace("{search: [25, 60]}", value)
    path = _write(tmp_path, text)
    result = runner.invoke(app, ["synth", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert f"{path}:5: mechanism.center[0]: {expected}" in result.stderr
    assert not (tmp_path / "o").exists()


def test_only_synth_searches(runner, tmp_path):
    """plot refuses a free parameter (pointing to the resolved file); validate checks the
    file at the ranges' middle."""
    path = _write(tmp_path, GRIPPER.replace("PALM", "0"))
    result = runner.invoke(app, ["plot", str(path), "--out", str(tmp_path / "p.png")])
    assert result.exit_code == 2
    assert f"{path}:5: mechanism.center[0]: a free parameter" in result.stderr
    checked = runner.invoke(app, ["validate", str(path)])
    assert checked.exit_code == 0 and "ok (2 free parameters for synth to search)" in checked.stdout
    with pytest.raises(TaskError, match="resolved.yaml"):
        load_text(GRIPPER.replace("PALM", "0"), "g.yaml")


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
def test_a_searched_gripper_passes_with_more_margin_than_the_tuned_one(runner, tmp_path):
    """The joint's x and the start left free: the search's design passes every check in
    full, with a larger margin than the shipped scale-invariant gripper's hand-placed joint
    (40, -15) and start 20 deg; the resolved file reproduces it without searching."""
    path = _write(tmp_path, GRIPPER.replace("PALM", "0"))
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
    tuned = _write(tmp_path, shipped, "tuned.yaml")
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


@pytest.mark.slow
def test_the_same_seed_gives_the_same_candidates_on_one_two_jobs_or_a_cluster():
    import distributed

    space = parse_search_space(GRIPPER.replace("PALM", "0"), "g.yaml")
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


def test_a_specification_no_design_meets_is_reported(runner, tmp_path):
    """The joint inside the smallest disk's reach: every candidate's finger crosses its
    mirror image or misses; exit 1, the best candidate written, the reason printed."""
    text = GRIPPER.replace("PALM", "0").replace("{search: [25, 60]}", "{search: [1, 4]}")
    path = _write(tmp_path, text)
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(path), "--out", str(out), "--budget", "20"])
    assert result.exit_code == 1, result.output
    assert "no candidate in the ranges passes; the best fails:" in result.stdout
    design = json.loads((out / "design.json").read_text())
    assert design["checks"]["passed"] is False
    assert design["search"]["passing_screened"] == 0
    assert (out / "searched-gripper.resolved.yaml").exists()


def test_candidates_are_ranked_made_and_failing_below_passing():
    """Objective: a candidate the solver refuses 3, one whose objects fail 1 + their share,
    a passing one minus its margin."""
    text = GRIPPER.replace("PALM", "0").replace("{search: [25, 60]}", "{search: [-100, 100]}")
    space = parse_search_space(text, "g.yaml")
    refused = screen(space, [0.0, 20.0])  # the family leaves the travel
    crossing = screen(space, [5.0, 20.0])  # the fingers cross on the smallest disks
    good = screen(space, [40.0, 20.0])
    assert refused.objective == 3.0 and "leaves the travel" in refused.failures[0]
    assert 1 < crossing.objective < 2 and "cross each other" in crossing.failures[0]
    assert good.passed and good.objective == pytest.approx(-good.margin) and good.margin > 0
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
"""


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
    assert outside.objective == 3.0 and "outside the finger's outline" in outside.failures[0]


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


def test_a_candidate_whose_family_leaves_the_travel_is_made_where_the_travel_may_widen():
    """The refused candidate above, with ``widen_travel: true``: screened as a gripper,
    its travel's start widened below -20 deg (the family runs back past it)."""
    text = (
        GRIPPER.replace("PALM", "0")
        .replace("{search: [25, 60]}", "{search: [-100, 100]}")
        .replace("  travel_deg: [-20, 90]\n", "  travel_deg: [-20, 90]\n  widen_travel: true\n")
    )
    space = parse_search_space(text, "g.yaml")
    widened = screen(space, [0.0, 20.0])
    assert widened.objective < 3.0
    assert not any("leaves the travel" in f for f in widened.failures)
    from shapecli.design.derive import derived_task

    task = derived_task(space.task_at((0.0, 20.0)))
    lo, hi = (math.degrees(t) for t in task.mechanism.travel)
    assert lo < -20 and hi == pytest.approx(90)
