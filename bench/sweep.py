"""Benchmark: envmap.sweep on 1 and 2 Dask workers against a bare compare loop, in one run.

The room of examples/compare_room_probe_box.json (box-parallax probe), its mirror sphere at
``--points`` positions from the floor to the probe's centre, ``--size`` pixels square. Every
configuration renders with one thread per point, so workers are the only parallelism:

- ``bare compare``: ``envmap.compare`` on scenes read beforehand (reading not timed): the work
  itself, the floor of any sweep on one core;
- ``load + compare``: what one writes by hand: edit the document, ``load_scene`` it (the
  environment made and the probe read from the disk cache at every point), compare;
- ``sweep, serial``: ``envmap.sweep(executor="serial")``;
- ``sweep, 1 worker`` / ``2 workers``: ``envmap.sweep(scheduler=...)`` on LocalClusters started
  beforehand (their start-up, seconds, is not timed: it is paid once per session), each
  worker's first point (its import of envmap) run before the timing.

Each configuration runs the first half of the points, then all of them; the difference is the
time per point of the second half, free of what a run pays once (the check of the grid, each
worker's first read of the environment and probe). ``--repeat`` rounds each run every
configuration in turn; the best round counts for each. Beside wall time, the CPU time of the
process and its children (scheduler, client, nannies, workers): the cost of the work itself,
which the machine's other load changes far less than the wall time.

Goals (issue 14): >= 1.8x from 1 to 2 workers on an idle 2-core machine; per-point overhead of
a 1-worker sweep against the bare compare loop <= 5%. The rows of every sweep are checked equal
to the serial sweep's. FLIP is off everywhere (``flip=False``): it is ~85% of a compare's time
and runs its own threads, so with it the ratios would measure FLIP's scheduling, not the sweep's.
Run: python bench/sweep.py [--points 40] [--size 384] [--repeat 3]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import time
from pathlib import Path

import dask
import distributed
import envmap
import numpy as np
import psutil
from machine import describe

ROOM = Path(__file__).resolve().parents[1] / "examples" / "compare_room_probe_box.json"
SPHERE = 36


def centers(count: int) -> list[list[float]]:
    floor, probe = np.array([1.2, -0.2, -1.0]), np.array([0.0, 1.0, 0.0])
    return [[float(v) for v in floor + (probe - floor) * t] for t in np.linspace(0, 1, count)]


def edited(center: list[float], size: int) -> dict:
    document = json.loads(ROOM.read_text())
    document["objects"][SPHERE]["center"] = center
    document["camera"]["width"] = document["camera"]["height"] = size
    return document


def cpu_seconds() -> float:
    """CPU seconds used so far by this process (its threads include the LocalClusters'
    schedulers) and all its children (the nannies and workers): what a configuration costs,
    which, unlike wall time, another process's work on the machine does not change."""
    processes = [psutil.Process()]
    processes += processes[0].children(recursive=True)
    total = 0.0
    for process in processes:
        with contextlib.suppress(psutil.NoSuchProcess):
            times = process.cpu_times()
            total += times.user + times.system
    return total


def compare_loaded(loaded: envmap.scene_io.SceneFile) -> dict:
    scene, camera, options = loaded
    options = {k: v for k, v in options.items() if k not in ("probe", "threads")}
    return envmap.compare(scene, camera, probe=loaded.probe.probe, threads=1, flip=False,
                          **options).stats  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", type=int, default=40)
    parser.add_argument("--size", type=int, default=384)
    parser.add_argument("--repeat", type=int, default=3, help="rounds; the best of them counts")
    args = parser.parse_args()
    grid = {f"/objects/{SPHERE}/center": centers(args.points)}
    documents = [edited(c, args.size) for c in grid[f"/objects/{SPHERE}/center"]]
    print(describe())
    print(
        f"{args.points} points, {args.size} x {args.size} pixels, 1 render thread per point, "
        f"best of {args.repeat} interleaved rounds\n"
    )

    # Each configuration runs the first half of the points, then all of them: the difference
    # is the cost of the second half, free of what a run pays once (a scheduler round trip, the
    # check of the grid, each worker's first read of the environment and probe).
    half = args.points // 2
    axis = f"/objects/{SPHERE}/center"
    halves = ({axis: grid[axis][:half]}, grid)
    loaded = [envmap.load_scene(d, base_dir=ROOM.parent) for d in documents]
    options = {"width": args.size, "height": args.size, "threads": 1, "flip": False}

    def bare_loop(g: dict) -> list:
        return [compare_loaded(loaded[k]) for k in range(len(g[axis]))]

    def load_loop(g: dict) -> list:
        return [compare_loaded(envmap.load_scene(documents[k], base_dir=ROOM.parent))
                for k in range(len(g[axis]))]  # fmt: skip

    with contextlib.ExitStack() as stack:
        # As envmap.sweep configures the LocalClusters it starts (sweep_runner.py); both stay
        # up for the whole run so that the rounds below can interleave every configuration.
        stack.enter_context(
            dask.config.set({"distributed.scheduler.worker-saturation": float("inf")})
        )
        runs: dict[str, object] = {
            "bare compare": bare_loop,
            "load + compare": load_loop,
            "sweep, serial": lambda g: envmap.sweep(ROOM, g, executor="serial", **options),
        }
        for workers in (1, 2):
            cluster = stack.enter_context(
                distributed.LocalCluster(
                    n_workers=workers, threads_per_worker=1, dashboard_address=":0"
                )
            )
            address = cluster.scheduler_address
            # One point per worker first: each worker's import of envmap, paid once a session.
            envmap.sweep(ROOM, {axis: grid[axis][:workers]}, scheduler=address, **options)
            name = f"sweep, {workers} worker{'s' if workers > 1 else ''}"
            runs[name] = lambda g, a=address: envmap.sweep(ROOM, g, scheduler=a, **options)

        # --repeat rounds, each running every configuration on both halves in turn, so that a
        # slow spell of the machine hits all configurations alike; the best of the rounds counts
        # for each (configuration, half): the run the machine's other work disturbed least.
        best = {name: [float("inf"), float("inf")] for name in runs}
        best_cpu = {name: [float("inf"), float("inf")] for name in runs}
        outputs: dict[str, object] = {}
        for _ in range(args.repeat):
            for name, run in runs.items():
                for index, g in enumerate(halves):
                    cpu, start = cpu_seconds(), time.perf_counter()
                    outputs[name] = run(g)
                    best[name][index] = min(best[name][index], time.perf_counter() - start)
                    best_cpu[name][index] = min(best_cpu[name][index], cpu_seconds() - cpu)
        totals = {name: (t[0], t[1]) for name, t in best.items()}

    bare = outputs["bare compare"]
    serial = outputs["sweep, serial"]
    assert [row["stats"] for row in serial.rows] == bare
    for workers in ("sweep, 1 worker", "sweep, 2 workers"):
        assert outputs[workers].rows == serial.rows, "a Dask sweep's rows differ from the serial's"

    rest = args.points - half
    per_point = {name: (t[1] - t[0]) / rest for name, t in totals.items()}
    cpu_per_point = {name: (t[1] - t[0]) / rest for name, t in best_cpu.items()}
    floor, cpu_floor = per_point["bare compare"], cpu_per_point["bare compare"]
    print(f"{'':<18}{'wall time':^36}{'CPU time':^22}")
    print(
        f"{'configuration':<18}{'s, all points':>14}{'ms / point':>12}{'vs bare':>10}"
        f"{'ms / point':>12}{'vs bare':>10}"
    )
    for name, (_, total) in totals.items():
        ms, cpu_ms = 1000 * per_point[name], 1000 * cpu_per_point[name]
        print(
            f"{name:<18}{total:>14.2f}{ms:>12.1f}{per_point[name] / floor:>10.2f}"
            f"{cpu_ms:>12.1f}{cpu_per_point[name] / cpu_floor:>10.2f}"
        )
    speedup = per_point["sweep, 1 worker"] / per_point["sweep, 2 workers"]
    overhead = per_point["sweep, 1 worker"] / floor - 1
    print(f"\n1 -> 2 workers: {speedup:.2f}x per point (goal >= 1.8x on an idle 2-core machine)")
    print(
        f"1-worker sweep against the bare compare loop: {100 * overhead:+.1f}% per point (goal <= 5%)"
    )
    cpu_overhead = cpu_per_point["sweep, 1 worker"] / cpu_floor - 1
    print(
        f"  in CPU time of all processes (scheduler, client, workers): {100 * cpu_overhead:+.1f}%"
        " per point"
    )
    total_overhead = totals["sweep, 1 worker"][1] / totals["bare compare"][1] - 1
    print(
        f"  (the whole {args.points}-point run, once-per-run costs included: {100 * total_overhead:+.1f}%)"
    )


if __name__ == "__main__":
    main()
