"""Shape synthesis: from contact families to the effector's profile (thesis §5-§8)."""

from shapecli.synth.planar import FamilySolution, PlanarSolution, solve_family, solve_task

__all__ = ["FamilySolution", "PlanarSolution", "solve_family", "solve_task", "synthesize"]


def synthesize(task):
    """Solve a resolved task exactly, verify every constraint locally, return the Design.

    Raises the solver's domain errors (:mod:`shapecli.errors`) for infeasible tasks.
    """
    from shapecli.design import design_from_solution
    from shapecli.verify import verify_local

    solution = solve_task(task)
    profile = [(f.profile, f.profile_normals) for f in solution.families]
    checks = [
        verify_local(task.mechanism, profile, f.points, f.normals, task.size)
        for f in solution.families
    ]
    return design_from_solution(task, solution, checks)
