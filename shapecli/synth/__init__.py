"""Shape synthesis: from contact families to the effector's profile (thesis §5-§8)."""

from shapecli.synth.planar import FamilySolution, PlanarSolution, solve_family, solve_task

__all__ = [
    "METHODS",
    "check_targets",
    "FamilySolution",
    "PlanarSolution",
    "solve_family",
    "solve_task",
    "synthesize",
]


METHODS = ("exact", "field")


def synthesize(task, method: str = "exact", interpolation: str = "rbf", first_contact: bool = True):
    """Solve a resolved task, verify every constraint locally, return the Design.

    Parameters
    ----------
    method : {"exact", "field"}
        The exact ODE solver (DESIGN.md §2) or the thesis's vector-field method (§7.1).
    interpolation : {"rbf", "linear"}
        The field method's interpolation of the loci.
    first_contact : bool
        Run the first-contact check of the task's grasp targets (verification 2).

    Raises the solver's domain errors (:mod:`shapecli.errors`) for infeasible tasks.
    """
    from functools import partial

    from shapecli.design.planar import design_from_solution
    from shapecli.checks.local import verify_local

    if getattr(task, "hand", None) is not None:
        from shapecli.synth.hand import synthesize_hand

        return synthesize_hand(task)
    if method == "field":
        from shapecli.synth import field

        solution = solve_task(task, partial(field.solve_family, interpolation=interpolation))
    else:
        solution = solve_task(task)
    profile = [(points, normals) for _, _, points, normals in solution.pieces()]
    checks = [
        verify_local(task.mechanism, profile, f.points, f.normals, task.size)
        for f in solution.families
    ]
    design = design_from_solution(task, solution, checks, method)
    if task.targets and first_contact:
        design = design.with_first_contact(check_targets(task.mechanism, design))
    return design


def check_targets(mechanism, design) -> list:
    """The first-contact check of every object instance of a design's targets."""
    from shapecli.checks.grasp import GripperGeometry, check_objects

    instances = [o for t in design.targets for o in t.objects]
    pieces = [(name, points, normals) for _, name, points, normals in design.pieces()]
    return check_objects(mechanism, pieces, instances, GripperGeometry.from_dict(design.gripper))
