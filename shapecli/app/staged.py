"""A hand specification searched grasp by grasp (thesis §8.2.2: the
finger's regions, proximal to distal, each shaped for its grasp).

A hand's grasps lie along the finger in task order, and a grasp's strip is bridged from
the one before, so a later grasp's free start only makes sense once the earlier ones are
placed; searched all at once, the narrow windows in which each start passes (0.1-0.2 deg)
multiply. Stage k therefore searches grasp k's free parameters (:func:`run_search`:
differential evolution, then the compass polish) on the specification cut to grasps
0..k (:meth:`SearchSpace.cut_to_grasps`; the last stage: every grasp), the earlier
grasps' values fixed at their stages' best; then the whole specification is polished
from the staged values (:func:`compass_polish`). The stages share ``STAGED_SHARE`` of the
budget in proportion to their free parameters (:func:`stage_shares`); a stage that does
not pass searches again (``STAGE_RETRIES``): with the stage before it moved to another of
its passing values, then with it moved where the strips leave this stage the most room
and this stage's range cut to that room (:mod:`shapecli.app.claim_scan`), or, where the
strips cannot tell, with both stages' parameters free; the first stage with another seed.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from shapecli.app.claim_scan import claim_free, narrowed, scanned
from shapecli.app.search import SearchResult, Stop, compass_polish, run_search

__all__ = ["StagedResult", "grasp_stages", "run_staged_search", "stage_shares"]

STAGED_SHARE = 0.6
# a stage whose best candidate fails searches again this many times (its share of the
# budget each, or what is left of it down to half, while the later stages' shares and a
# quarter of the polish's are left)
STAGE_RETRIES = 2
# within a stage a passing candidate's margin (the hand's: its check slack) counts up to
# this: enough that its contacts keep clear of the limits (so the objects between the
# screened ones pass too), no more: maximised on the first grasps alone it drives their
# values where the later grasps cannot pass
STAGE_MARGIN_CAP = 0.25
# a stage's second retry looks at this many of the stage before's passing values for the
# one where the strips leave it the most room (shapecli.app.claim_scan)
CLAIM_SCAN_CANDIDATES = 8


@dataclass
class StagedResult(SearchResult):
    """A :class:`SearchResult` over the whole specification (the staged values and the
    polish's candidates), with each stage's record."""

    stages: list[dict] = field(default_factory=list)
    every: list = field(default_factory=list)  # every candidate, the stages' included

    @property
    def screened(self) -> int:
        return len(self.every)

    @property
    def screen_seconds(self) -> list[float]:
        return [e.seconds for e in self.every]


def _capped(e):
    """A stage's view of a candidate: a passing one's margin counts up to
    ``STAGE_MARGIN_CAP`` (the stage's grasps alone would be pushed to the edge of what the
    later grasps allow; the polish of the whole hand takes the margin further)."""
    if e.passed and e.objective < -STAGE_MARGIN_CAP:
        return replace(e, objective=-STAGE_MARGIN_CAP)
    return e


def _least_like(candidates: list, had: list, bounds: list):
    """Of ``candidates`` (value tuples), the one farthest, in shares of each range, from the
    nearest of ``had`` (None when every candidate is one of those)."""
    widths = [max(hi - lo, 1e-300) for lo, hi in bounds]

    def distance(x):
        return min(max(abs(a - b) / w for a, b, w in zip(x, h, widths, strict=True)) for h in had)

    best = max(candidates, key=distance, default=None)
    return best if best is not None and distance(best) > 0.0 else None


def _claim_guided(candidates: list, before, fixed: dict, stage_at, own=None):
    """A stage's second retry: of the stage before's passing values (up to
    ``CLAIM_SCAN_CANDIDATES``, spread over them), the one at which the strips leave this
    stage the most room (:func:`shapecli.app.claim_scan.claim_free`; a stage of several
    parameters: along its start, the others at ``own``, its best so far), with that room:
    (values, free values of this stage's start); None when the strips cannot tell or
    leave it none (the two stages are then searched together)."""
    best = None
    for values in _spread(candidates, CLAIM_SCAN_CANDIDATES):
        at = {**fixed, **{p.path: v for p, v in zip(before.parameters, values, strict=True)}}
        free = claim_free(stage_at(at), own)
        if free is None:
            return None
        if free and (best is None or len(free) > len(best[1])):
            best = (values, free)
    return best


def _spread(candidates: list, count: int) -> list:
    """Up to ``count`` of ``candidates`` (value tuples), distinct, evenly spread over them
    in sorted order (the ends included)."""
    distinct = sorted(set(candidates))
    if len(distinct) <= count:
        return distinct
    picks = np.linspace(0, len(distinct) - 1, count).round().astype(int)
    return [distinct[k] for k in dict.fromkeys(picks.tolist())]


def _halted(stopped: str) -> bool:
    """Whether a search stopped on Ctrl-C or its time limit (the run stops with it)."""
    return stopped == "interrupted" or stopped.startswith("time limit")


def grasp_stages(space) -> list[int] | None:
    """The grasps with free parameters, in task order, where the search can go grasp by
    grasp: every free parameter belongs to a grasp and at least two grasps have some."""
    grasps = [space.grasp_of(p) for p in space.parameters]
    if any(g is None for g in grasps) or len(set(grasps)) < 2:
        return None
    return sorted(set(grasps))


def stage_shares(space, stages: list[int], budget: int) -> list[int]:
    """Each stage's evaluations: ``STAGED_SHARE`` of the budget, split in proportion to the
    stages' free parameters (a stage of three parameters gets three times a stage of one:
    differential evolution needs a population per dimension), at least 2 each."""
    dims = [sum(1 for p in space.parameters if space.grasp_of(p) == g) for g in stages]
    total = int(budget * STAGED_SHARE)
    return [max(2, total * d // sum(dims)) for d in dims]


def run_staged_search(
    space, evaluate_batch, seed: int = 0, budget: int = 400, time_limit=None, on_batch=None
) -> StagedResult:
    """Search ``space`` grasp by grasp, then polish it whole. ``evaluate_batch(xs, space)``
    screens candidates of ``space`` (a stage's or the whole one's); ``on_batch(result)``
    gets, after each batch, a result whose ``evaluations`` are every candidate so far
    (stages included, as the budget counts them)."""
    started = time.perf_counter()
    stages = grasp_stages(space)
    result = StagedResult()
    seen = result.every  # every evaluation, for the progress and the budget
    shares = stage_shares(space, stages, budget)
    # a retry leaves room for the later stages and a quarter of the polish's share
    reserve = max(1, int(budget * (1.0 - STAGED_SHARE) / 4))
    fixed: dict = {}
    stopped = ""

    def report(batch):
        seen.extend(batch)
        if on_batch is not None:
            on_batch(SearchResult(evaluations=list(seen)))

    owns: list = []  # per stage done: its space, its own parameters free
    passing: list[list] = []  # per stage done: its passing candidates' values
    chosen: list[list] = []  # per stage done: the values it has been fixed at

    def stage_at(g, values):
        # the last stage sees the grasps after it too (nothing left to search in them,
        # but their auto values follow from the finger and can fail it)
        return space.cut_to_grasps(None if g == stages[-1] else g + 1, values)

    def room(i):
        """What a retry of stage i may screen: its share, or less where the later stages'
        shares and the reserve would not be left (a retry of half a share or more is run)."""
        return min(shares[i], budget - len(seen) - sum(shares[i + 1 :]) - reserve)

    def move(k, values):
        """Stage k fixed at other values (a later stage found no room at its first)."""
        chosen[k].append(tuple(values))
        fixed.update({p.path: v for p, v in zip(owns[k].parameters, values, strict=True)})
        result.stages[k]["values"] = list(values)
        result.stages[k]["moved"] = result.stages[k].get("moved", 0) + 1

    for i, g in enumerate(stages):
        stage = own = stage_at(g, fixed)  # own: this stage's parameters alone are free
        left = None if time_limit is None else time_limit - (time.perf_counter() - started)

        def screened(xs, where=lambda: stage):
            batch = evaluate_batch(xs, where())
            report(batch)
            return [_capped(e) for e in batch]

        each = shares[i]
        found = run_search(stage, screened, seed=seed, budget=each, time_limit=left)
        found_in = stage  # the space whose parameters found's values are
        tries, spaces = [found], [stage]
        window = None  # the range the strips left this stage (its second retry)
        # a stage that has not passed searches again: first with the stage before it moved
        # to its passing candidate least like the ones it has had (an earlier grasp's value
        # can leave this one no room), then with that stage's parameters searched again
        # together with this one's; the first stage with another seed (a start passes in a
        # window of ~0.1 deg that one search of its share can miss)
        while (
            found.best is not None
            and not found.best.passed
            and len(tries) <= STAGE_RETRIES
            and room(i) >= max(2, each // 2)
            and not _halted(tries[-1].stopped)
        ):
            other = guided = None
            if i and len(tries) == 1:
                other = _least_like(passing[i - 1], chosen[i - 1], owns[i - 1].bounds)
            elif i:
                guided = _claim_guided(
                    passing[i - 1],
                    owns[i - 1],
                    fixed,
                    lambda f, g=g: stage_at(g, f),
                    tries[-1].best.values,
                )
            if other is not None:
                move(i - 1, other)
                stage = stage_at(g, fixed)
            elif guided is not None:  # where the strips leave this grasp room
                move(i - 1, guided[0])
                stage = narrowed(stage_at(g, fixed), guided[1])
                window = list(stage.bounds[scanned(stage)])
            elif i:  # the stage before and this one together, on this one's grasps
                before = {p.path for p in owns[i - 1].parameters}
                stage = stage_at(g, {k: v for k, v in fixed.items() if k not in before})
            left = None if time_limit is None else time_limit - (time.perf_counter() - started)
            again = run_search(
                stage, screened, seed=seed + len(tries), budget=room(i), time_limit=left
            )
            tries.append(again)
            spaces.append(stage)
            if i or (again.best is not None and again.best.objective < found.best.objective):
                found, found_in = again, stage
        best = found.best
        if best is None:
            stopped = found.stopped
            break
        values = dict(zip((p.path for p in found_in.parameters), best.values, strict=True))
        fixed.update(values)
        if i and all(p.path in values for p in owns[i - 1].parameters):
            # searched together with the stage before: that one's values move with it
            move(i - 1, [values[p.path] for p in owns[i - 1].parameters])
        best = replace(best, values=tuple(values[p.path] for p in own.parameters))
        owns.append(own)
        paths = [p.path for p in own.parameters]
        passing.append(
            [
                e.values
                for f, sp in zip(tries, spaces, strict=True)
                if [p.path for p in sp.parameters] == paths
                for e in f.evaluations
                if e.passed
            ]
        )
        chosen.append([best.values])
        result.stages.append(
            {
                "grasp": g,
                "parameters": [p.name for p in own.parameters],
                "values": list(best.values),
                "evaluations": sum(len(f.evaluations) for f in tries),
                "searches": len(tries),
                "best_objective": best.objective,
                "passed": best.passed,
                "stopped": found.stopped,
                **({} if window is None else {"claim_free": window}),
            }
        )
        if _halted(tries[-1].stopped):
            stopped = tries[-1].stopped
            break
    # the whole specification from the staged values (a grasp not reached: its midpoint)
    x = tuple(float(fixed.get(p.path, 0.5 * (p.lo + p.hi))) for p in space.parameters)

    def run_batch(xs):
        room = budget - len(seen)
        if room <= 0:
            raise Stop(f"budget of {budget} evaluations")
        try:
            batch = evaluate_batch(xs[:room], space)
        except KeyboardInterrupt:
            raise Stop("interrupted") from None
        result.evaluations.extend(batch)
        result.history.append(min(e.objective for e in result.evaluations))
        report(batch)
        return batch

    def check_time():
        if time_limit is not None and time.perf_counter() - started > time_limit:
            raise Stop(f"time limit of {time_limit:g} s")

    try:
        run_batch([x])
        if not stopped:
            compass_polish(space.bounds, run_batch, result, check_time)
            stopped = "polished"
    except Stop as stop:
        stopped = stopped or stop.reason
    except KeyboardInterrupt:
        stopped = "interrupted"
    result.stopped = stopped or "polished"
    result.seconds = time.perf_counter() - started
    return result
