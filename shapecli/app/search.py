"""Design search (thesis §9.2; issue "Design search"): a task file's free parameters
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
Objective: a candidate that cannot be made scores 3; one whose part cannot be built 2; one
that fails scores 1 + the share of its objects that fail (and 1 more if a family fails its
local check); one that passes scores minus its margin (at most 1). The best candidates are
then **verified** by the full pipeline (:func:`shapecli.app.pipeline.run`: every object,
the part), best first, until one passes.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

from shapecli import tolerances as tol
from shapecli.errors import ShapeError, TaskError

__all__ = [
    "Evaluation",
    "Evaluator",
    "SearchResult",
    "Stop",
    "run_search",
    "screen",
    "search_section",
]

# objective of a candidate the task loader or the solver refuses
UNMADE = 3.0
# ... and of one whose profile passes but whose part cannot be built (export.part)
PART_UNBUILT = 2.0
# a passing candidate's margin counts up to this (an infinite margin: nothing to keep clear)
MARGIN_CAP = 1.0
# candidates per generation (at least 5 per free parameter)
POPULATION = 20
# verified best-first until one passes, at most this many
VERIFY_CANDIDATES = 5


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

    def to_dict(self) -> dict:
        return {
            "values": list(self.values),
            "objective": self.objective,
            "passed": self.passed,
            "margin": self.margin if math.isfinite(self.margin) else None,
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

    def ranked(self) -> list[Evaluation]:
        """Distinct candidates, best objective first (ties: the earlier)."""
        seen, out = set(), []
        for e in sorted(self.evaluations, key=lambda e: e.objective):
            if e.values not in seen:
                seen.add(e.values)
                out.append(e)
        return out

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
    same values give the same evaluation)."""
    from shapecli.design import build_design, close_on_targets
    from shapecli.synth import synthesize

    started = time.perf_counter()
    values = tuple(float(v) for v in values)

    def done(objective, passed=False, margin=-math.inf, failures=()):
        return Evaluation(
            values, objective, passed, margin, tuple(failures), time.perf_counter() - started
        )

    try:
        task = space.task_at(values)
        if task.hand is not None:
            from shapecli.design.hand import hand_design
            from shapecli.targets.mlab_hand import sampled_only

            solution = synthesize(task)
            return _judged(done, hand_design(task, solution, sampled_only(task.hand.objects)))
        design = build_design(task, synthesize(task), "exact", first_contact=False)
    except (TaskError, ShapeError) as e:
        return done(UNMADE, failures=[str(e).splitlines()[0]])
    local_failed = not design.passed
    if task.targets:
        # the whole part, once the profile passes, on a coarser sweep
        step = tol.SEARCH_PART_STEP_REL * task.size
        try:
            design = close_on_targets(task, design, True, not local_failed, step)
        except ShapeError as e:  # a part the task's dimensions cannot build
            return done(PART_UNBUILT, failures=[str(e).splitlines()[0]])
    failed = design.first_contact_failed + design.part_clearance_failed
    total = max(len(design.first_contact), 1)
    if local_failed or failed or not design.part_routed:
        reasons = [str(d) for d in design.diagnostics if d.level == "failure"][:3]
        return done(1.0 + failed / total + float(local_failed), failures=reasons)
    return _passing(done, design)


def _judged(done, design):
    """A hand candidate, closed on its sampled objects: 1 + the share that fail (+1 when the
    surface misses its strips), or minus its margin (:func:`shapecli.checks.margin.edge_margin`)."""
    failed = design.first_contact_failed
    surface_failed = not design.surface_passed
    if failed or surface_failed:
        reasons = [str(d) for d in design.diagnostics if d.level == "failure"][:3]
        share = failed / max(len(design.first_contact), 1)
        return done(1.0 + share + float(surface_failed), failures=reasons)
    return _passing(done, design)


def _passing(done, design):
    """A passing candidate scores minus its margin (infinite without one: capped)."""
    margin = design.margin.value if design.margin is not None else math.inf
    return done(-min(margin, MARGIN_CAP), True, margin)


def run_search(
    space,
    evaluate_batch,
    seed: int = 0,
    budget: int = 400,
    time_limit: float | None = None,
    patience: int = 8,
    on_batch=None,
) -> SearchResult:
    """Differential evolution over ``space``'s ranges; ``evaluate_batch(list of value
    tuples) -> list of Evaluation`` screens one generation (in order). Stops at ``budget``
    evaluations, at the first generation that ends after ``time_limit`` seconds, after
    ``patience`` generations without a better passing candidate once one passes, or at
    Ctrl-C (the evaluations so far are kept). ``on_batch(result)`` is called after each
    generation."""
    from scipy.optimize import differential_evolution

    result = SearchResult()
    started = time.perf_counter()
    state = {"best": math.inf, "stale": 0}

    def mapper(_func, population):
        xs = [tuple(float(v) for v in x) for x in population]
        room = budget - len(result.evaluations)
        if room <= 0:
            raise Stop(f"budget of {budget} evaluations")
        try:
            batch = evaluate_batch(xs[:room])
        except KeyboardInterrupt:
            raise Stop("interrupted") from None
        result.evaluations.extend(batch)
        best = min(e.objective for e in result.evaluations)
        result.history.append(best)
        if best < state["best"] - 1e-9:
            state["best"], state["stale"] = best, 0
        else:
            state["stale"] += 1
        if on_batch is not None:
            on_batch(result)
        if len(batch) < len(xs):
            raise Stop(f"budget of {budget} evaluations")
        if time_limit is not None and time.perf_counter() - started > time_limit:
            raise Stop(f"time limit of {time_limit:g} s")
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
    result.seconds = time.perf_counter() - started
    return result


def _never_called(x):  # the mapper screens; differential_evolution needs a function
    raise AssertionError("candidates are screened by the mapper")


def search_section(space, result: SearchResult, chosen, seed: int, verified: int) -> dict:
    """design.json's ``search`` section: the free parameters with their chosen values, the
    evaluations, the best objective per generation, time and seed."""
    best = result.best
    return {
        "method": "differential_evolution (scipy), screened on the sampled objects",
        "seed": seed,
        "parameters": [p.to_dict(v) for p, v in zip(space.parameters, chosen, strict=True)],
        "evaluations": len(result.evaluations),
        "verified": verified,
        "stopped": result.stopped,
        "time_s": result.seconds,
        "objective_history": result.history,
        "best_screened": None if best is None else best.to_dict(),
        "passing_screened": sum(e.passed for e in result.evaluations),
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
            from shapecli.app.executors import SchedulerError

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

            from shapecli.app.executors import ignore_sigint

            self.pool = ProcessPoolExecutor(max_workers=self.jobs, initializer=ignore_sigint)
        return self

    def __call__(self, batch: list) -> list[Evaluation]:
        if self.client is not None:
            futures = self.client.map(screen, [self.space] * len(batch), batch, pure=False)
            return self.client.gather(futures)
        if self.pool is not None:
            return list(self.pool.map(screen, [self.space] * len(batch), batch))
        return [screen(self.space, x) for x in batch]

    def __exit__(self, *exc) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
        if self.client is not None:
            self.client.close()
