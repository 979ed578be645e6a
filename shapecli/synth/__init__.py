"""Shape synthesis: from contact families to the effector's profile or surface (thesis §5-§8).

:func:`synthesize` is the one entry: a planar task's families solved by the configuration
ODE (:mod:`shapecli.synth.ode`, or the thesis's vector-field method :mod:`shapecli.synth.field`)
and joined (:mod:`shapecli.synth.planar`); a hand task's strips and working surface
(:mod:`shapecli.synth.hand`). The checks of the result are :mod:`shapecli.checks`'.
"""

from __future__ import annotations

from functools import partial

from shapecli.synth import field
from shapecli.synth.hand import HandSolution, synthesize_hand
from shapecli.synth.ode import FamilySolution, solve_family
from shapecli.synth.planar import PlanarSolution, solve_families
from shapecli.synth.task import Task

__all__ = [
    "METHODS",
    "FamilySolution",
    "HandSolution",
    "PlanarSolution",
    "Task",
    "solve_families",
    "solve_family",
    "synthesize",
]

METHODS = ("exact", "field")


def synthesize(task: Task, method: str = "exact", interpolation: str = "rbf"):
    """Solve a resolved task: a :class:`PlanarSolution`, or a :class:`HandSolution` for a
    hand task.

    Parameters
    ----------
    method : {"exact", "field"}
        The exact ODE solver (docs/conventions.md §2) or the thesis's vector-field method (§7.1).
    interpolation : {"rbf", "linear"}
        The field method's interpolation of the loci.

    Raises the solver's domain errors (:mod:`shapecli.errors`) for infeasible tasks.
    """
    if task.hand is not None:
        return synthesize_hand(task)
    solve = (
        partial(field.solve_family, interpolation=interpolation)
        if method == "field"
        else solve_family
    )
    return solve_families(task.mechanism, task.families, task.starts, task.size, solve)
