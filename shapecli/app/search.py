"""Design search (thesis §9.2): a task file's free parameters
(:mod:`shapecli.config.search`) chosen so that every object passes every check, with the
largest margin (:mod:`shapecli.checks.margin`).

The search is scipy's differential evolution: derivative-free and global over a box of
ranges, seeded (the same seed gives the same design), and its generations are evaluated as
one batch each (``updating="deferred"``), so candidates run in parallel on a process pool
or a Dask cluster and the result does not depend on how many jobs there are. It needs no
dependency beyond scipy; CMA-ES would need ``cma`` and gains little on the few (2-10)
bounded parameters a task leaves free.

Each candidate is **screened**: synthesised, checked locally, closed on its *sampled*
objects only and, when those pass, its whole part closed on them too (:func:`screen`).
Objective: a candidate that cannot be made scores ``UNMADE``; a gripper whose objects fail
their first contact 3 + their mean shortfall (:mod:`shapecli.checks.shortfall`: how many
decades each misses its limits by; its part, checked only after, counts as failing), 1
more if a family fails its local check (its part unchecked too: 4 at least); one whose
part fails (first contacts passing) 1 + its part rows' mean shortfall (by their
overlaps), 2 when the part cannot be built; its curvature's shortfall (min_radius, a
contact's bound; at most 1) added to each; a hand 1 + its objects', its surface's and its
curvature's shortfalls; one whose contacts pass but which does not hold every
sampled object under gravity, its hold shortfall (0..1; :mod:`shapecli.app.search_hold`);
one that passes scores minus its margin (at most 1), a share of its holding epsilon and
the share of the pushes it holds.
Differential evolution spends ``GLOBAL_SHARE`` of the budget; a compass search from its
best spends the rest (:func:`compass_polish`); a hand specification whose free parameters
belong to several grasps is searched grasp by grasp instead (:mod:`shapecli.app.staged`).
The best candidates are then **verified** by the
full pipeline (:func:`shapecli.app.pipeline.run`: every object, the part), best first,
until one passes.
"""

from __future__ import annotations

import math
import statistics
import time
from dataclasses import dataclass, field

from shapecli import tolerances as tol
from shapecli.app.search_hold import holding
from shapecli.app.search_sim import simulation_section
from shapecli.app.workers import ignore_sigint
from shapecli.checks.shortfall import excess_shortfall, mean_shortfall, object_shortfall
from shapecli.design import build_design, close_on_targets
from shapecli.design.derive import solved_derived
from shapecli.design.hand import hand_design
from shapecli.errors import SchedulerError, ShapeError, TaskError
from shapecli.targets.hand_objects import screen_objects

__all__ = [
    "Evaluation",
    "Evaluator",
    "SearchResult",
    "Stop",
    "compass_polish",
    "run_search",
    "screen",
    "search_section",
]

# objective of a candidate the task loader or the solver refuses: above every graded
# failure (a planar one's at most 1 + 2 for its part unchecked + 1 for its first contacts
# + 1 for its local check + 1 for its curvature, capped)
UNMADE = 7.0
# ... and of one whose profile makes its first contacts but whose part cannot be built
# (export.part): as bad as a part that overlaps everything, better than a first contact
# missed
PART_UNBUILT = 2.0
# a passing candidate's margin counts up to this (an infinite margin: nothing to keep clear)
MARGIN_CAP = 1.0
# candidates per generation (at least 5 per free parameter)
POPULATION = 20
# verified best-first until one passes, at most this many
VERIFY_CANDIDATES = 5
# differential evolution gets this share of the budget; the rest polishes its best by a
# compass search (the MLab hand's starts pass only within ~0.1 deg: a global search lands
# near such a window, a local one finds it)
GLOBAL_SHARE = 0.6
# the compass search's first step and the step it stops at (of each parameter's range)
POLISH_STEP = 0.125
POLISH_TOL = 1e-3


@dataclass(frozen=True)
class Evaluation:
    """One screened candidate: its values, objective, whether it passed, its margin and,
    when it failed, why (the first failures' messages)."""

    values: tuple[float, ...]
    objective: float
    passed: bool
    margin: float
    failures: tuple[str, ...] = ()
    seconds: float = 0.0
    epsilon: float = math.nan  # the least holding epsilon (NaN: not analysed)
    pushes: float = math.nan  # the pushes' share held (search_hold.HoldVerdict; NaN: none)

    def to_dict(self) -> dict:
        held = {"epsilon": self.epsilon} if math.isfinite(self.epsilon) else {}
        if math.isfinite(self.pushes):
            held["pushes"] = self.pushes
        return {
            "values": list(self.values),
            "objective": self.objective,
            "passed": self.passed,
            "margin": self.margin if math.isfinite(self.margin) else None,
            **held,
            "failures": list(self.failures),
        }


@dataclass
class SearchResult:
    """The screened evaluations in order, the best objective after each generation, why the
    search stopped, and its time (s)."""

    evaluations: list[Evaluation] = field(default_factory=list)
    history: list[float] = field(default_factory=list)
    stopped: str = ""
    seconds: float = 0.0
    # where nothing passed: candidates past the ranges' ends (shapecli.app.search_probe)
    beyond: list = field(default_factory=list)
    # the best candidates closed on in MuJoCo before one was chosen (app.search_sim), or
    # None: not simulated (the task does not judge by holding, or no MuJoCo: ``why``)
    simulated: list[dict] | None = None
    why_not_simulated: str = ""

    def ranked(self) -> list[Evaluation]:
        """Distinct candidates, best objective first (ties: the earlier)."""
        seen, out = set(), []
        for e in sorted(self.evaluations, key=lambda e: e.objective):
            if e.values not in seen:
                seen.add(e.values)
                out.append(e)
        return out

    @property
    def screened(self) -> int:
        """How many candidates were screened (a staged search: its stages' too)."""
        return len(self.evaluations)

    @property
    def screen_seconds(self) -> list[float]:
        """Each screened candidate's own time (s, on its worker's one core)."""
        return [e.seconds for e in self.evaluations]

    @property
    def best(self) -> Evaluation | None:
        ranked = self.ranked()
        return ranked[0] if ranked else None


class Stop(Exception):
    """The search stops early (budget, time limit, Ctrl-C): ``reason`` says which."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


def screen(space, values) -> Evaluation:
    """Screen one candidate of a :class:`shapecli.config.search.SearchSpace` (pure: the
    same values give the same evaluation), on one BLAS thread: the same arithmetic whatever
    ``--jobs``, and parallel candidates do not oversubscribe the cores."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return _screened(space, values)


def _screened(space, values) -> Evaluation:

    started = time.perf_counter()
    values = tuple(float(v) for v in values)

    def done(
        objective, passed=False, margin=-math.inf, failures=(), epsilon=math.nan, pushes=math.nan
    ):
        seconds = time.perf_counter() - started
        return Evaluation(
            values, objective, passed, margin, tuple(failures), seconds, epsilon, pushes
        )

    try:
        task, solution = solved_derived(space.task_at(values))
        if task.hand is not None:
            objects = screen_objects(task.hand.objects)
            design = hand_design(task, solution, objects, tol.SEARCH_CONTACT_GRID)
            return _judged(done, design, holding(task, design, objects))
        design = build_design(task, solution, "exact", first_contact=False)
    except (TaskError, ShapeError) as e:
        return done(UNMADE, failures=[str(e).splitlines()[0]])
    local_failed = not design.local_passed
    if task.targets:
        # the whole part, once the profile passes, on a coarser sweep
        step = tol.SEARCH_PART_STEP_REL * task.size
        try:
            design = close_on_targets(task, design, True, not local_failed, step)
        except ShapeError as e:  # a part the task's dimensions cannot build
            return done(PART_UNBUILT, failures=[str(e).splitlines()[0]])
    failed = design.first_contact_failed + design.part_clearance_failed
    bend = design.curvature_shortfall  # a concave radius below the task's min_radius
    if local_failed or failed or not design.part_routed or bend:
        reasons = [str(d) for d in design.diagnostics if d.level == "failure"][:3]
        # the curvature's shortfall (a profile's and a contact's, each up to 1) capped at 1:
        # the tiers 1 + part and 3 + first contacts stay apart
        score = 1.0 + _planar_shortfall(design, not local_failed) + float(local_failed)
        score += min(bend, 1.0)
        return done(score, failures=reasons)
    return _passing(done, design, holding(task, design))


def _planar_shortfall(design, part_checked: bool) -> float:
    """How far a gripper's candidate is from passing (:mod:`shapecli.checks.shortfall`),
    first contacts first: with an object missing its first contact, or a family failing
    its local check (its whole part not checked then: counted as failing, 2), 2 + its
    objects' mean shortfall against the check's limits; else its whole-part clearance
    rows' mean shortfall (0..1), each graded by its largest overlap over the check's
    limit (``PART_SHORTFALL_DECADES``: the search follows a hub or a plate out of the
    palm), at least the floor when the part cannot be kept out."""
    if design.first_contact_failed or not part_checked:
        return 2.0 + mean_shortfall(
            object_shortfall(
                c.ok,
                (
                    c.normal_error_deg / tol.FIRST_CONTACT_NORMAL_DEG,
                    c.point_error / (tol.FIRST_CONTACT_POINT_REL * c.instance.shape.size),
                ),
            )
            for c in design.first_contact
        )
    part = mean_shortfall(
        object_shortfall(r.ok, (r.overlap / r.limit,), tol.PART_SHORTFALL_DECADES)
        for r in design.part_clearance
    )
    return part if design.part_routed else max(part, tol.SHORTFALL_FLOOR)


def _judged(done, design, hold=None):
    """A hand candidate, closed on its sampled objects: 1 + its objects' mean shortfall +
    the surface's (how far it misses its strips; :mod:`shapecli.checks.shortfall`), or
    minus its margin (:func:`shapecli.checks.margin.hand_margin`: the check's slack); a
    concave radius below the task's min_radius adds its shortfall."""
    bend = design.curvature_shortfall
    if design.first_contact_failed or not design.surface_passed or bend:
        reasons = [str(d) for d in design.diagnostics if d.level == "failure"][:3]
        point_limit = tol.SURFACE_POSITION_REL * design.size
        objects = mean_shortfall(
            object_shortfall(c.ok, c.limit_shares(design.size)) for c in design.first_contact
        )
        surface = max(
            excess_shortfall(design.strip_normal_error_deg, tol.STRIP_NORMAL_DEG),
            excess_shortfall(design.max_normal_error_deg, tol.SURFACE_NORMAL_DEG),
            excess_shortfall(design.max_position_error, point_limit),
        )
        return done(1.0 + objects + surface + bend, failures=reasons)
    return _passing(done, design, hold)


def _passing(done, design, hold=None):
    """A candidate whose contacts pass scores minus its margin (infinite without one:
    capped); with ``hold`` (:func:`shapecli.app.search_hold.holding`) it passes only when
    it holds every object under gravity, else scores its hold shortfall (0..1: between
    failing and passing), and its least epsilon and the share of the pushes it holds add to
    its margin."""
    margin = design.margin.value if design.margin is not None else math.inf
    if hold is None:
        return done(-min(margin, MARGIN_CAP), True, margin)
    verdict = hold()
    if not verdict.held:
        return done(verdict.shortfall, failures=verdict.failures, epsilon=verdict.epsilon)
    return done(
        -verdict.margin(margin, MARGIN_CAP),
        True,
        margin,
        epsilon=verdict.epsilon,
        pushes=verdict.pushes,
    )


def run_search(
    space,
    evaluate_batch,
    seed: int = 0,
    budget: int = 400,
    time_limit: float | None = None,
    patience: int = 8,
    on_batch=None,
    polish: bool = True,
) -> SearchResult:
    """Differential evolution over ``space``'s ranges; ``evaluate_batch(list of value
    tuples) -> list of Evaluation`` screens one generation (in order). Stops at ``budget``
    evaluations, at the first generation that ends after ``time_limit`` seconds, after
    ``patience`` generations without a better passing candidate once one passes, or at
    Ctrl-C (the evaluations so far are kept). With ``polish`` differential evolution gets
    ``GLOBAL_SHARE`` of the budget and a compass search from its best the rest
    (:func:`compass_polish`). ``on_batch(result)`` is called after each batch."""
    from scipy.optimize import differential_evolution

    result = SearchResult()
    started = time.perf_counter()
    state = {"best": math.inf, "stale": 0}
    share = max(1, int(budget * GLOBAL_SHARE)) if polish else budget

    def run_batch(xs, limit):
        """Screen ``xs`` (up to ``limit`` evaluations in all); raises Stop at the limits."""
        room = limit - len(result.evaluations)
        if room <= 0:
            raise Stop(f"budget of {limit} evaluations")
        try:
            batch = evaluate_batch(xs[:room])
        except KeyboardInterrupt:
            raise Stop("interrupted") from None
        result.evaluations.extend(batch)
        result.history.append(min(e.objective for e in result.evaluations))
        if on_batch is not None:
            on_batch(result)
        return batch

    def check_time():
        if time_limit is not None and time.perf_counter() - started > time_limit:
            raise Stop(f"time limit of {time_limit:g} s")

    def mapper(_func, population):
        xs = [tuple(float(v) for v in x) for x in population]
        batch = run_batch(xs, share)
        best = result.history[-1]
        if best < state["best"] - 1e-9:
            state["best"], state["stale"] = best, 0
        else:
            state["stale"] += 1
        if len(batch) < len(xs):
            raise Stop(f"budget of {share} evaluations")
        check_time()
        if state["best"] < 0 and state["stale"] >= patience:
            raise Stop(f"no better design in {patience} generations")
        return [e.objective for e in batch]

    dims = len(space.parameters)
    try:
        differential_evolution(
            _never_called,
            space.bounds,
            seed=seed,
            popsize=max(5, int(math.ceil(POPULATION / max(dims, 1)))),
            maxiter=10_000,
            tol=0.0,
            atol=0.0,
            init="sobol" if dims > 1 else "latinhypercube",
            polish=False,
            updating="deferred",
            workers=mapper,
        )
        result.stopped = "converged"
    except Stop as stop:
        result.stopped = stop.reason
    except KeyboardInterrupt:  # between generations: keep what was screened
        result.stopped = "interrupted"
    # no polish after Ctrl-C; after a time limit it stops at its first round
    if polish and result.evaluations and result.stopped != "interrupted":
        try:
            compass_polish(space.bounds, lambda xs: run_batch(xs, budget), result, check_time)
            result.stopped = "polished"
        except Stop as stop:
            result.stopped = stop.reason
        except KeyboardInterrupt:
            result.stopped = "interrupted"
    result.seconds = time.perf_counter() - started
    return result


def compass_polish(bounds, run_batch, result: SearchResult, check_time) -> None:
    """Compass search from the best screened candidate: each round screens one step up and
    down every parameter (one batch: parallel), moves to the best if it is better, else
    halves the steps, until they are below ``POLISH_TOL`` of the ranges. Deterministic:
    it depends only on the evaluations so far."""
    lo = [float(a) for a, _ in bounds]
    hi = [float(b) for _, b in bounds]
    x = list(result.best.values)
    f = result.best.objective
    steps = [POLISH_STEP * (b - a) for a, b in zip(lo, hi, strict=True)]
    seen = {e.values: e for e in result.evaluations}
    while any(st > POLISH_TOL * (b - a) for st, a, b in zip(steps, lo, hi, strict=True)):
        check_time()
        around = []
        for i, st in enumerate(steps):
            for sign in (1.0, -1.0):
                y = list(x)
                y[i] = min(hi[i], max(lo[i], x[i] + sign * st))
                if tuple(y) != tuple(x) and tuple(y) not in around:
                    around.append(tuple(y))
        fresh = [y for y in around if y not in seen]
        if fresh:
            for e in run_batch(fresh):
                seen[e.values] = e
        scored = [seen[y] for y in around if y in seen]
        better = min(scored, key=lambda e: e.objective, default=None)
        if better is not None and better.objective < f - 1e-12:
            x, f = list(better.values), better.objective
        else:
            steps = [0.5 * st for st in steps]


def _never_called(x):  # the mapper screens; differential_evolution needs a function
    raise AssertionError("candidates are screened by the mapper")


def search_section(
    space,
    result: SearchResult,
    chosen,
    seed: int,
    verified: int,
    budget: int | None = None,
    passed: bool = True,
) -> dict:
    """design.json's ``search`` section: the free parameters with their chosen values
    (``at_end`` where one presses against its range; ``passed``: whether the chosen design
    passed), the evaluations, the best objective per generation, time and seed."""
    best = result.best
    stages = getattr(result, "stages", None)
    method = (
        "grasp by grasp (differential evolution then a compass search on the specification "
        "cut to each grasp), then a compass search on all, screened on the sampled objects"
        if stages is not None
        else "differential_evolution (scipy) then a compass search, screened on the sampled objects"
    )
    extra = {} if stages is None else {"stages": stages}
    runs, why_not = getattr(result, "simulated", None), getattr(result, "why_not_simulated", "")
    if runs is not None:
        extra["simulation"] = simulation_section(runs, chosen)
    elif why_not:
        extra["simulation"] = {"verified": False, "why": why_not}
    return {
        "method": method,
        "seed": seed,
        "budget": budget,
        "parameters": [p.to_dict(v, passed) for p, v in zip(space.parameters, chosen, strict=True)],
        "evaluations": result.screened,
        "verified": verified,
        "stopped": result.stopped,
        "time_s": result.seconds,
        "objective_history": result.history,
        "best_screened": None if best is None else best.to_dict(),
        "passing_screened": sum(e.passed for e in result.evaluations),
        "screen_s": _spread(result.screen_seconds),
        **({"beyond_ranges": [p.to_dict() for p in result.beyond]} if result.beyond else {}),
        **extra,
    }


def _spread(seconds: list[float]) -> dict | None:
    """Mean, median and largest of the candidates' screen times."""
    if not seconds:
        return None
    return {
        "mean": statistics.fmean(seconds),
        "median": statistics.median(seconds),
        "max": max(seconds),
    }


class Evaluator:
    """Screens generations of candidates in this process (``jobs`` 1), on a local process
    pool, or on a Dask cluster (``scheduler``); results come back in order. Use as a
    context manager (the pool is shut down on exit)."""

    def __init__(self, space, jobs: int = 1, scheduler: str | None = None) -> None:
        self.space, self.jobs, self.scheduler = space, jobs, scheduler
        self.pool = self.client = None

    def __enter__(self) -> Evaluator:
        if self.scheduler:
            try:
                from distributed import Client
            except ImportError:
                raise SchedulerError(
                    "--scheduler needs dask.distributed: pip install 'shapecli[distributed]'"
                ) from None
            try:
                self.client = Client(self.scheduler, timeout="3s")
            except OSError as e:
                raise SchedulerError(
                    f"--scheduler {self.scheduler}: cannot connect ({e})"
                ) from None
        elif self.jobs > 1:
            from concurrent.futures import ProcessPoolExecutor

            self.pool = ProcessPoolExecutor(max_workers=self.jobs, initializer=ignore_sigint)
        return self

    def __call__(self, batch: list, space=None) -> list[Evaluation]:
        """Screen ``batch`` of candidates of ``space`` (default: the evaluator's)."""
        space = space or self.space
        if self.client is not None:
            futures = self.client.map(screen, [space] * len(batch), batch, pure=False)
            return self.client.gather(futures)
        if self.pool is not None:
            return list(self.pool.map(screen, [space] * len(batch), batch))
        return [screen(space, x) for x in batch]

    def __exit__(self, *exc) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
        if self.client is not None:
            self.client.close()
