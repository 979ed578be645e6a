"""Where batch tasks run: one process, a local process pool, or a Dask cluster; each reports
every finished task to a progress object and, on Ctrl-C, returns the tasks that finished."""

from __future__ import annotations

from shapecli.app.batch import run_task
from shapecli.app.workers import ignore_sigint
from shapecli.errors import SchedulerError

__all__ = ["Interrupted", "run_in_pool", "run_on_cluster", "run_serial"]


class Interrupted(Exception):
    def __init__(self, finished) -> None:
        super().__init__("interrupted")
        self.finished = finished


def run_serial(todo, out_root, export, progress):
    """Every task in this process, in order (``--jobs 1``)."""
    results = []
    for item in todo:
        progress.start(item.name)
        results.append(run_task(item, out_root, export))
        progress.done(results[-1])
    return results


def run_in_pool(jobs, todo, out_root, export, progress):
    from concurrent.futures import ProcessPoolExecutor, as_completed

    results = []
    pool = ProcessPoolExecutor(max_workers=jobs, initializer=ignore_sigint)
    futures = [pool.submit(run_task, item, out_root, export) for item in todo]
    try:
        for future in as_completed(futures):
            results.append(future.result())
            progress.done(results[-1])
    except KeyboardInterrupt:
        for future in futures:
            future.cancel()
        pool.shutdown(wait=True)  # running tasks finish and land; queued ones do not start
        seen = {r.task for r in results}
        late = [f.result() for f in futures if f.done() and not f.cancelled()]
        raise Interrupted(results + [r for r in late if r.task not in seen]) from None
    pool.shutdown(wait=True)
    return results


def run_on_cluster(address, todo, out_root, export, progress):
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise SchedulerError(
            "--scheduler needs dask.distributed: pip install 'shapecli[distributed]'"
        ) from None

    results = []
    try:
        client = Client(address, timeout="3s")
    except OSError as e:
        raise SchedulerError(f"--scheduler {address}: cannot connect ({e})") from None
    with client:
        futures = client.map(run_task, todo, out_root=out_root, export=export, pure=False)
        try:
            for future in as_completed(futures):
                results.append(future.result())
                progress.done(results[-1])
        except KeyboardInterrupt:
            client.cancel(futures)
            raise Interrupted(results) from None
    return results
