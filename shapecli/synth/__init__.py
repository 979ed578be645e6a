"""Shape synthesis: from contact families to the effector's profile (thesis §5-§8)."""

from shapecli.synth.planar import FamilySolution, PlanarSolution, solve_family, solve_task

__all__ = [
    "METHODS",
    "FamilySolution",
    "PlanarSolution",
    "solve_family",
    "solve_task",
    "synthesize",
]


METHODS = ("exact", "field")


def synthesize(task, method: str = "exact", interpolation: str = "rbf"):
    """Solve a resolved task, verify every constraint locally, return the Design.

    Parameters
    ----------
    method : {"exact", "field"}
        The exact ODE solver (DESIGN.md §2) or the thesis's vector-field method (§7.1).
    interpolation : {"rbf", "linear"}
        The field method's interpolation of the loci.

    Raises the solver's domain errors (:mod:`shapecli.errors`) for infeasible tasks.
    """
    from functools import partial

    from shapecli.design import design_from_solution
    from shapecli.verify import verify_local

    if method == "field":
        from shapecli.synth import field

        solution = solve_task(task, partial(field.solve_family, interpolation=interpolation))
    else:
        solution = solve_task(task)
    profile = [(f.profile, f.profile_normals) for f in solution.families]
    checks = [
        verify_local(task.mechanism, profile, f.points, f.normals, task.size)
        for f in solution.families
    ]
    return design_from_solution(task, solution, checks, method)
