"""``shapecli synth`` of a task with free parameters: the seeded search, its progress, the
verification of the best candidates, the search's record and the resolved task file."""

from __future__ import annotations

import sys

import typer

from shapecli import tolerances as tol
from shapecli.app.pipeline import Options, run
from shapecli.app.search import (
    UNMADE,
    VERIFY_CANDIDATES,
    Evaluator,
    run_search,
    search_section,
)
from shapecli.app.search_hold import search_holds
from shapecli.app.search_probe import probe_beyond
from shapecli.app.search_sim import simulated, simulates
from shapecli.app.staged import grasp_stages, run_staged_search
from shapecli.cli.options import fail
from shapecli.cli.root import EXIT_CHECK_FAILED
from shapecli.config import locate
from shapecli.errors import SchedulerError, ShapeError
from shapecli.sim import has_mujoco

__all__ = ["SearchProgress", "record", "search_and_verify", "search_lines"]


class SearchProgress:
    """A rich progress bar with the best objective so far on a terminal; a line per
    generation otherwise (CI logs); nothing when quiet."""

    def __init__(self, budget: int, quiet: bool) -> None:
        self.quiet, self.bar = quiet, None
        if not quiet and sys.stderr.isatty():
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

            self.bar = Progress(
                TextColumn("search"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("best {task.fields[best]}, passing {task.fields[passing]}"),
                console=Console(stderr=True),
            )
            self.bar.start()
            self.task = self.bar.add_task("search", total=budget, best="-", passing=0)

    def __call__(self, result) -> None:
        best = min(e.objective for e in result.evaluations)
        passing = sum(e.passed for e in result.evaluations)
        if self.bar is not None:
            self.bar.update(
                self.task, completed=len(result.evaluations), best=f"{best:.4g}", passing=passing
            )
        elif not self.quiet:
            typer.echo(
                f"  search: {len(result.evaluations)} evaluations, best objective {best:.4g}, "
                f"{passing} passing",
                err=True,
            )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def search_and_verify(space, options: Options, seed, budget, time_limit, jobs, scheduler, quiet):
    """Search ``space``, then run the full pipeline on the best screened candidates until
    one passes (or on the best one when none passed). Returns (task, outcome, values,
    result, verified)."""

    progress = SearchProgress(budget, quiet)
    try:
        with Evaluator(space, jobs, scheduler) as evaluate:
            if grasp_stages(space) is not None:  # a hand: grasp by grasp
                result = run_staged_search(
                    space, evaluate, seed, budget, time_limit, on_batch=progress
                )
            else:
                result = run_search(
                    space,
                    evaluate,
                    seed=seed,
                    budget=budget,
                    time_limit=time_limit,
                    on_batch=progress,
                )
            ranked = result.ranked()  # the probes past the ranges are not candidates
            best = ranked[0] if ranked else None
            if best is not None and not best.passed and best.objective < UNMADE:
                result.beyond = probe_beyond(space, best.values, evaluate)
    except SchedulerError as e:
        raise fail(str(e)) from None
    finally:
        progress.close()
    if not ranked:
        raise fail(f"{space.source}: the search stopped before any candidate was evaluated")
    if ranked[0].objective >= UNMADE:
        why = "; ".join(ranked[0].failures)
        raise fail(
            f"{space.source}: no candidate in the ranges can be made "
            f"({len(ranked)} tried); the first: {why}",
            EXIT_CHECK_FAILED,
        )
    passing = [e for e in ranked if e.passed][:VERIFY_CANDIDATES]
    verified, first, problem, held = 0, None, "", None
    for candidate in passing or ranked[:1]:
        task = space.task_at(candidate.values)
        verified += 1
        if not passing and search_holds(task):
            result.why_not_simulated = "no candidate passed the screen"
        try:
            outcome = run(task, options)
        except ShapeError as e:  # the best failing candidate's part cannot be built
            problem = locate(task, e)
            continue
        if outcome.design.passed:
            found = (task, outcome, candidate.values)
            if not passing or not _simulated(result, task, found, jobs):
                return *found, result, verified
            held = held or found  # the best that passes in full, should none hold in MuJoCo
            if len(result.simulated) >= tol.SEARCH_SIM_CANDIDATES:
                break
            continue
        first = first or (task, outcome, candidate.values)
    if held is not None:
        return *held, result, verified
    if first is None:
        raise fail(
            f"{space.source}: no candidate in the ranges passes, and the best cannot be "
            f"built: {problem}",
            EXIT_CHECK_FAILED,
        )
    return *first, result, verified  # none passes in full: the best screened one


def _simulated(result, task, found, jobs: int) -> bool:
    """Whether a candidate that passes in full is closed on in MuJoCo and drops an object
    (:mod:`shapecli.app.search_sim`; its run kept in ``result.simulated``): False when it
    holds, when the simulation refuses the design, or when the task is not simulated."""
    if not simulates(task):
        if search_holds(task) and not has_mujoco():
            result.why_not_simulated = "the sim extra (MuJoCo) is not installed"
        return False
    run = simulated(found[1].design_dict, jobs)
    result.simulated = [*(result.simulated or []), {"values": list(found[2]), **run}]
    return run["held"] is False


def record(space, outcome, task, values, result, seed: int, verified: int, budget: int) -> None:
    """Put the search's section into design.json and the resolved task file beside it."""
    design_dict = outcome.design_dict
    passed = outcome.design.passed
    design_dict["search"] = search_section(space, result, values, seed, verified, budget, passed)
    outcome.files["design.json"] = outcome.design.to_json(design_dict).encode()
    header = (
        f"# {space.source} with the values chosen by `shapecli synth --seed {seed} --budget "
        f"{budget}` written in; `shapecli synth` of this file makes the same design without "
        "searching.\n"
    )
    outcome.files[f"{task.name}.resolved.yaml"] = (header + space.text_at(values)).encode()


def search_lines(space, values, result, verified: int, passed: bool) -> list[str]:
    """The report's search lines: what was searched, what was chosen, how it ended."""
    stages = getattr(result, "stages", None) or []
    lines = [
        f"  search: {result.screened} candidates screened in {result.seconds:.1f} s "
        f"(stopped: {result.stopped}), {sum(e.passed for e in result.evaluations)} passed the "
        f"screen; {verified} verified in full",
    ]
    runs, why_not = getattr(result, "simulated", None), getattr(result, "why_not_simulated", "")
    if runs:
        lines.append(_simulation_line(runs, values))
    elif why_not:
        lines.append(f"    not verified in MuJoCo: {why_not}")
    for k, stage in enumerate(stages):
        moved = stage.get("moved", 0)
        later = stages[k + 1]["grasp"] if k + 1 < len(stages) else None
        room = stages[k + 1].get("claim_free") if later is not None else None
        then = ", then searched together with it" if moved > 1 else ""
        if room is not None:  # the second move: where the strips leave the later grasp room
            then = f", then where the strips leave it room: {room[0]:.4g} .. {room[1]:.4g}"
        seen = "alone with those before it" if later is not None else "with every grasp"
        lines.append(
            f"    grasp {stage['grasp']} {seen}: {stage['evaluations']} candidates"
            f"{_searches(stage)}, best "
            f"{'passes' if stage['passed'] else 'fails'} ({', '.join(stage['parameters'])})"
            + (
                f"; moved {moved}x where grasp {later} found no room (to another of its "
                f"passing values{then})"
                if moved
                else ""
            )
        )
    if stages:
        lines.append(f"    then all grasps together: {len(result.evaluations)} candidates")
    for p, v in zip(space.parameters, values, strict=True):
        lines.append(
            f"    {p.name} = {v:.6g}  (searched {p.lo:g} .. {p.hi:g}, line {p.line}"
            f"{_at_end(p, v, passed)})"
        )
    if not passed:
        best = result.best
        if best is not None and best.passed:
            lines.append(
                f"    the {verified} best screened candidates fail their full check (every "
                "object, the whole part); the best is written: see its failures above"
            )
        else:
            why = "; ".join(best.failures) if best is not None else "none screened"
            lines.append(f"    no candidate in the ranges passes; the best fails: {why}")
        lines += _where_to_look(result.beyond, best)
    return lines


def _where_to_look(probes, best) -> list[str]:
    """The probes past the ranges' ends (:mod:`shapecli.app.search_probe`): the values
    that pass the screen, else those that come nearer passing than the best did."""
    if not probes:
        return []
    head = "    where to look (each value screened past its range, the others at the best's):"
    passing = [p for p in probes if p.passed]
    if passing:
        ends: dict = {}
        for p in passing:  # the nearest passing value past each end
            ends.setdefault(p.parameter, {}).setdefault(p.end, p.value)
        return [head] + [
            f"      {name} passes the screen "
            + " and ".join(f"past its {end} end at {v:.6g}" for end, v in found.items())
            + ": widen its range and search again"
            for name, found in ends.items()
        ]
    nearer = [p for p in probes if best is not None and p.objective < best.objective]
    if nearer:
        p = min(nearer, key=lambda p: p.objective)
        return [
            head,
            f"      none passes; {p.parameter} = {p.value:.6g} (past its {p.end} end) comes "
            f"nearest (objective {p.objective:.4g}, the best's {best.objective:.4g}): widen "
            "that range first",
        ]
    return [head, "      none passes or comes nearer: the ranges are not what stops it"]


def _at_end(parameter, value: float, passed: bool = True) -> str:
    """A note where the chosen value presses against an end of its range
    (:meth:`~shapecli.config.search.FreeParameter.end_pressed`): the range, not the
    objective, stopped it there."""
    end = parameter.end_pressed(value, passed)
    if end is None:
        return ""
    if getattr(parameter, "cone", False):
        if passed:
            return (
                f"; at the cone's {end} edge: a wider cone (more friction, or a larger "
                "normal_tolerance_deg) may do better"
            )
        return f"; near the cone's {end} edge: nothing passed inside the cone"
    if passed:
        return f"; at its {end} end: the range stopped the search, a wider one may do better"
    return f"; near its {end} end: nothing passed inside the range, it may pass past it"


def _searches(stage: dict) -> str:
    """How many searches a stage took, where it searched again (it had not passed)."""
    n = stage.get("searches", 1)
    return f" in {n} searches" if n > 1 else ""


def _simulation_line(runs: list[dict], values) -> str:
    """The report's line on the candidates closed on in MuJoCo and the chosen one's result."""
    mine = next((r for r in runs if tuple(r["values"]) == tuple(values)), None)
    seconds = sum(r["seconds"] for r in runs)
    head = f"    MuJoCo: {len(runs)} of the best closed on in {seconds:.0f} s"
    if mine is None:
        return f"{head}; the chosen one was not simulated"
    if mine["held"] is None:
        return f"{head}; the chosen one is not simulated: {mine['why']}"
    line = (
        f"{head}; the chosen one holds {mine['held_gravity']} of {mine['simulated']} objects "
        f"under gravity in all six directions, {mine['success']} in every test (each grasp's "
        f"smallest, middle and largest; friction {mine['friction']:g})"
    )
    if mine["held"] is not False:
        return line
    # none held every object (else one that did was chosen): say where it drops them
    short = [
        f"{axis} {n} of {mine['simulated']}"
        for axis, n in mine.get("gravity_held", {}).items()
        if n < mine["simulated"]
    ]
    return (
        f"{line}\n      not held in MuJoCo (none of the {len(runs)} closed on held every "
        f"object): gravity {', '.join(short)} held; `shapecli simulate` of the design "
        "closes on every sampled object"
    )
