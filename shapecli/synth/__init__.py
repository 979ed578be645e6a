"""Shape synthesis: from contact families to the effector's profile or surface (thesis §5-§8).

:func:`synthesize` is the one entry: a planar task's families solved by the configuration
ODE (:mod:`shapecli.synth.ode`, or the thesis's vector-field method :mod:`shapecli.synth.field`)
and joined (:mod:`shapecli.synth.planar`); a hand task's strips and working surface
(:mod:`shapecli.synth.hand`). The checks of the result are :mod:`shapecli.checks`'.

The solvers' modules load when first used (``synthesize`` or a name below, PEP 562): a
task file loads (``config.resolve`` builds a :class:`Task`, in ``synth.task``) without them,
so ``shapecli validate`` starts sooner.
"""

from __future__ import annotations

from importlib import import_module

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

# the solvers' names, by the module each is from (loaded on first use: see the docstring)
_LAZY = {
    "FamilySolution": "shapecli.synth.ode",
    "solve_family": "shapecli.synth.ode",
    "HandSolution": "shapecli.synth.hand",
    "PlanarSolution": "shapecli.synth.planar",
    "solve_families": "shapecli.synth.planar",
}


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
    # the solvers load here, not with the package: a task file loads without them
    from functools import partial

    from shapecli.synth import field
    from shapecli.synth.hand import synthesize_hand
    from shapecli.synth.ode import solve_family
    from shapecli.synth.planar import solve_families

    if task.hand is not None:
        return synthesize_hand(task)
    solve = (
        partial(field.solve_family, interpolation=interpolation)
        if method == "field"
        else solve_family
    )
    return solve_families(task.mechanism, task.families, task.starts, task.size, solve)
