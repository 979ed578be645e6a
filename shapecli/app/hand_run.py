"""A hand's run on two processes: the same design and the same files as the one-process
:func:`shapecli.app.pipeline.run`, sooner.

The finger's STEP needs only the fitted surface, so a worker process builds it while this
one checks the finger on every object (the two longest stages, seconds each); the renders,
which need the checks, are then shared between the worker and this process. The worker is
spawned (not forked: the solver's numerical libraries run threads) when the run starts and
imports Open CASCADE while the finger is synthesised.
"""

from __future__ import annotations

import time

from shapecli.design import build_design
from shapecli.design.hand import finger_file
from shapecli.export import export_files
from shapecli.export.units import has_ocp
from shapecli.plot.hand import render_files, render_grasps
from shapecli.synth import synthesize

__all__ = ["run_hand"]

# of a hand's renders (one per grasp type), the share the worker makes after its STEP (on
# the MLab hand the STEP there and the checks and STL here take about as long)
WORKER_RENDER_SHARE = 0.2


def _start_worker() -> None:
    """The worker leaves Ctrl-C to the parent and runs one BLAS thread, as the parent does
    during the run: two processes on two cores, not four threads."""
    from threadpoolctl import threadpool_limits

    from shapecli.app.executors import ignore_sigint

    ignore_sigint()
    threadpool_limits(limits=1)


def _warm() -> None:
    """Import what the worker's jobs need while the parent synthesises."""
    if has_ocp():
        import shapecli.export.step_finger  # noqa: F401  (Open CASCADE: ~1 s to import)
    import shapecli.plot.hand  # noqa: F401


def _step(finger: dict) -> dict[str, bytes]:
    return export_files(finger, None, ("step",))


def run_hand(task, options):
    """(design, design_dict, files, synthesised-at): ``task`` (a resolved hand task, its
    ``auto`` values derived) synthesised, checked and exported on this process and one
    worker (the STEP and the render share are the only jobs to hand out)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from threadpoolctl import threadpool_limits

    pool = ProcessPoolExecutor(
        max_workers=1,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_start_worker,
    )
    try:
        with threadpool_limits(limits=1):  # one BLAS thread each, as the worker
            warm = pool.submit(_warm)
            solution = synthesize(task, options.method, options.interpolation)
            step = pool.submit(_step, finger_file(task, solution.surface)) if has_ocp() else None
            design = build_design(task, solution, options.method, True)
            solved = time.perf_counter()
            design_dict = design.to_dict()
            files = {"design.json": design.to_json(design_dict).encode()}
            grasps = render_grasps(design)
            there = grasps[len(grasps) - round(WORKER_RENDER_SHARE * len(grasps)) :]
            renders = pool.submit(render_files, task, design, design_dict, set(there))
            mesh = export_files(design_dict, None, ("stl",))
            here = render_files(task, design, design_dict, set(grasps) - set(there))
            warm.result()
            name = design_dict["name"]
            files[f"{name}.stl"] = mesh.pop(f"{name}.stl")
            if step is not None:
                files.update(step.result())
            files.update(mesh)
            made = {**here, **renders.result()}
            files.update({f"{name}-{g}.png": made[f"{name}-{g}.png"] for g in grasps})
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return design, design_dict, files, solved
