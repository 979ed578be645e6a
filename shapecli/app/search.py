"""Design search (thesis §9.2): a task file's free parameters
(:mod:`shapecli.config.search`) chosen so that every object passes every check, with the
largest margin (:mod:`shapecli.checks.margin`).

The search is scipy's differential evolution: derivative-free and global over a box of
ranges, seeded (the same seed gives the same design), and its generations are evaluated as
one batch each (``updating="deferred"``), so candidates run in parallel on a process pool
or a Dask cluster and the result does not depend on how many jobs there are. It needs no
dependency beyond scipy; CMA-ES would need ``cma`` and gains little on the few (2-10)
bounded parameters a task leaves free.

Each candidate is **screened** and scored (:mod:`shapecli.app.search_screen`: the
objective).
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

from shapecli.app.search_screen import MARGIN_CAP, PART_UNBUILT, UNMADE, Evaluation, screen
from shapecli.app.search_sim import simulation_section
from shapecli.app.workers import ignore_sigint
from shapecli.errors import SchedulerError

__all__ = [
    "MARGIN_CAP",
    "PART_UNBUILT",
    "UNMADE",
    "Evaluation",
    "Evaluator",
    "SearchResult",
    "Stop",
    "compass_polish",
    "run_search",
    "screen",
    "search_section",
]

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
