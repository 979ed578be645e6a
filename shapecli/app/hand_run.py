"""A hand's run on two processes: the same design and the same files as the one-process
:func:`shapecli.app.pipeline.run`, sooner.

The finger's STEP needs only the fitted surface, so a worker process builds it while this
one checks the finger on every object (the two longest stages, seconds each); the renders,
which need the checks, are then shared between the worker and this process as each comes
free. The worker is spawned (not forked: the solver's numerical libraries run threads) when
the run starts and imports Open CASCADE while the task is derived and synthesised.
"""

from __future__ import annotations

import time

from shapecli.app.workers import ignore_sigint
from shapecli.design import build_design
from shapecli.design.derive import derived_task
from shapecli.design.hand import finger_file
from shapecli.export import export_files
from shapecli.export.units import has_ocp
from shapecli.plot.hand import render_files, render_grasps
from shapecli.synth import synthesize

__all__ = ["run_hand"]


def _start_worker() -> None:
    """The worker leaves Ctrl-C to the parent and runs one BLAS thread, as the parent does
    during the run: two processes on two cores, not four threads."""
    from threadpoolctl import threadpool_limits

    ignore_sigint()
    threadpool_limits(limits=1)


def _warm() -> None:
    """Import what the worker's jobs need while the parent derives and synthesises: Open
    CASCADE (its one library loads with the first ``OCP`` module: ~1.8 s), trimesh's
    modules the solid's mesh uses, matplotlib's 3D axes."""
    if has_ocp():
        import OCP.BRepAlgoAPI  # noqa: F401
        import trimesh.repair  # noqa: F401

        import shapecli.export.step_finger  # noqa: F401  (the warm-up is the point)
    import mpl_toolkits.mplot3d  # noqa: F401

    import shapecli.plot.hand  # noqa: F401  (the warm-up is the point)


def _step(finger: dict) -> dict[str, bytes]:
    return export_files(finger, None, ("step",))


def run_hand(task, options):
    """(design, design_dict, files, synthesised-at): ``task`` (a resolved hand task) derived
    (its ``auto`` values), synthesised, checked and exported on this process and one worker
    (the STEP and a share of the renders are the only jobs to hand out); the worker starts
    first, so that its imports overlap the derivation."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from threadpoolctl import threadpool_limits

    pool = ProcessPoolExecutor(
        max_workers=1,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_start_worker,
    )
    try:
        warm = pool.submit(_warm)
        task = derived_task(task)
        with threadpool_limits(limits=1):  # one BLAS thread each, as the worker
            solution = synthesize(task, options.method, options.interpolation)
            step = pool.submit(_step, finger_file(task, solution.surface)) if has_ocp() else None
            design = build_design(task, solution, options.method, True)
            solved = time.perf_counter()
            design_dict = design.to_dict()
            grasps = render_grasps(design)
            # the renders need the checks: the worker takes them from the last grasp back
            # once its STEP is done, this process from the first on, until they meet
            theirs = {
                g: pool.submit(render_files, task, design, design_dict, {g})
                for g in reversed(grasps)
            }
            files = {"design.json": design.to_json(design_dict).encode()}
            mesh = export_files(design_dict, None, ("stl",))
            made: dict = {}
            for g in grasps:
                if not theirs[g].cancel():  # the worker has it (or has it queued)
                    break
                made.update(render_files(task, design, design_dict, {g}))
            warm.result()
            name = design.name
            files[f"{name}.stl"] = mesh.pop(f"{name}.stl")
            if step is not None:
                files.update(step.result())
            files.update(mesh)
            for future in theirs.values():
                if not future.cancelled():
                    made.update(future.result())
            files.update({f"{name}-{g}.png": made[f"{name}-{g}.png"] for g in grasps})
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return design, design_dict, files, solved
