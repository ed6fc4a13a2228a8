"""Where a sweep's points run: in this process, on a Dask cluster, or on any Executor.

Points go out in batches (tasks) of about :data:`TASK_SECONDS` of work each, sized from the
time the points already finished took: the first task of each worker holds one point, so a
slow point is measured before many are bundled, and while points remain every worker has at
least two tasks to take, so the last ones are shared out. A task is a pure function of its
points: if a worker dies, Dask runs its task again elsewhere, and the caller keeps the first
row of each point it gets (a row is the same wherever it was computed).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import math
import os
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from envmap.errors import InvalidInputError
from envmap.sweep_worker import PointResult, Task, run_batch

__all__ = ["EXECUTORS", "TASK_SECONDS", "run_points"]

EXECUTORS = ("dask", "serial")
"""The executors named by a string; any ``concurrent.futures.Executor`` is accepted too."""

TASK_SECONDS = 0.2
"""The work a task is made to hold: Dask spends about a millisecond on each task, and between
two tasks a worker waits for a round trip to the scheduler (tens of milliseconds on a busy
machine)."""


def cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def run_points(
    task: Task,
    todo: Sequence[int],
    on_result: Callable[[PointResult], None],
    *,
    executor: Any = "dask",
    workers: int | None = None,
    scheduler: str | None = None,
    threads: int | None = None,
) -> None:
    """Computes the points ``todo`` of ``task`` and calls ``on_result`` (in this process) with
    each as it finishes. ``threads`` (None: chosen per executor) is each point's render
    threads."""
    if scheduler is not None and executor != "dask":
        raise InvalidInputError(f"scheduler={scheduler!r} goes with executor='dask'")
    if scheduler is not None and workers is not None:
        raise InvalidInputError(
            f"workers={workers} is the size of a local cluster; scheduler={scheduler!r} has its own"
        )
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise InvalidInputError(f"workers: expected a whole number >= 1, got {workers!r}")
    if executor == "serial":
        task = _with_threads(task, 0 if threads is None else threads)
        for index in todo:
            for result in run_batch(task, [index]):
                on_result(result)
        return
    if executor == "dask":
        with _dask(workers, scheduler) as (pool, count, default_threads):
            task = _with_threads(task, default_threads if threads is None else threads)
            _run_pool(pool, count, task, todo, on_result)
        return
    if isinstance(executor, cf.Executor):
        count = workers or getattr(executor, "_max_workers", None) or cores()
        _run_pool(executor, count, _with_threads(task, threads or 0), todo, on_result)
        return
    raise InvalidInputError(
        f'executor: expected "dask", "serial" or a concurrent.futures.Executor, got {executor!r}'
    )


def _with_threads(task: Task, threads: int) -> Task:
    from dataclasses import replace

    return replace(task, threads=threads)


@contextlib.contextmanager
def _dask(workers: int | None, scheduler: str | None) -> Iterator[tuple[cf.Executor, int, int]]:
    """A Dask executor, its worker count and the render threads per point: a LocalCluster of
    ``workers`` single-threaded processes (closed on exit), or a client of ``scheduler``."""
    try:
        import distributed
    except ImportError:
        raise InvalidInputError(
            "executor='dask' needs dask and distributed (pip install 'envmap[dask]'); "
            "executor='serial' runs in this process"
        ) from None
    with contextlib.ExitStack() as stack:
        if scheduler is not None:
            try:
                client = stack.enter_context(distributed.Client(scheduler, timeout="10s"))
            except OSError as exc:
                raise InvalidInputError(f"scheduler {scheduler}: cannot connect: {exc}") from None
            count = max(1, len(client.scheduler_info().get("workers", {})))
            threads = 0
        else:
            count = workers or cores()
            import dask

            # Send each worker its tasks as they are submitted (not one at a time, which
            # leaves it idle for a round trip between two of them): a sweep's tasks are few
            # and of equal priority.
            with dask.config.set({"distributed.scheduler.worker-saturation": float("inf")}):
                cluster = stack.enter_context(
                    distributed.LocalCluster(
                        n_workers=count,
                        threads_per_worker=1,
                        processes=True,
                        # Any free port: the scheduler's HTTP server starts whatever the
                        # dashboard, and 8787 may belong to another cluster (a warning then).
                        dashboard_address=":0",
                    )
                )
            client = stack.enter_context(distributed.Client(cluster))
            threads = max(1, cores() // count)  # the renderer's threads, not more than the cores
        yield client.get_executor(pure=False), count, threads


def _run_pool(
    pool: cf.Executor,
    workers: int,
    task: Task,
    todo: Sequence[int],
    on_result: Callable[[PointResult], None],
) -> None:
    pending = deque(todo)
    in_flight: dict[cf.Future, list[int]] = {}
    seconds = points = 0.0

    def next_batch() -> list[int]:
        size = 1 if not points else max(1, math.ceil(TASK_SECONDS / max(seconds / points, 1e-6)))
        size = min(size, max(1, len(pending) // (2 * workers)))
        return [pending.popleft() for _ in range(min(size, len(pending)))]

    try:
        while pending or in_flight:
            while pending and len(in_flight) < 2 * workers:
                batch = next_batch()
                in_flight[pool.submit(run_batch, task, batch)] = batch
            done, _ = cf.wait(in_flight, return_when=cf.FIRST_COMPLETED)
            for future in done:
                batch = in_flight.pop(future)
                try:
                    results = future.result()
                except Exception as exc:  # a task that failed on every try (e.g. killed workers)
                    message = f"the task failed: {type(exc).__name__}: {exc}"
                    results = [_failed(task, index, message) for index in batch]
                for result in results:
                    seconds += result.seconds
                    points += 1
                    on_result(result)
    finally:
        for future in in_flight:
            future.cancel()


def _failed(task: Task, index: int, message: str) -> PointResult:
    row: dict[str, Any] = {"index": index}
    row.update(zip(task.grid.pointers, task.grid.point(index)))
    row["error"] = message
    return PointResult(index, row, None, 0.0)
