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
worker's first read of the environment and probe).

Goals (issue 14): >= 1.8x from 1 to 2 workers on an idle 2-core machine; per-point overhead of
a 1-worker sweep against the bare compare loop <= 5%. The rows of every sweep are checked equal
to the serial sweep's. FLIP is off everywhere (``flip=False``): it is ~85% of a compare's time
and runs its own threads, so with it the ratios would measure FLIP's scheduling, not the sweep's.
Run: python bench/sweep.py [--points 40] [--size 192]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import dask
import distributed
import envmap
import numpy as np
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


def compare_loaded(loaded: envmap.scene_io.SceneFile) -> dict:
    scene, camera, options = loaded
    options = {k: v for k, v in options.items() if k not in ("probe", "threads")}
    return envmap.compare(scene, camera, probe=loaded.probe.probe, threads=1, flip=False,
                          **options).stats  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", type=int, default=40)
    parser.add_argument("--size", type=int, default=192)
    args = parser.parse_args()
    grid = {f"/objects/{SPHERE}/center": centers(args.points)}
    documents = [edited(c, args.size) for c in grid[f"/objects/{SPHERE}/center"]]
    print(describe())
    print(f"{args.points} points, {args.size} x {args.size} pixels, 1 render thread per point\n")

    # Each configuration runs the first half of the points, then all of them: the difference
    # is the cost of the second half, free of what a run pays once (a scheduler round trip, the
    # check of the grid, each worker's first read of the environment and probe).
    half = args.points // 2
    axis = f"/objects/{SPHERE}/center"
    halves = ({axis: grid[axis][:half]}, grid)
    totals: dict[str, tuple[float, float]] = {}

    def timed(name: str, run) -> list:
        seconds, out = [], []
        for g in halves:
            start = time.perf_counter()
            out = run(g)
            seconds.append(time.perf_counter() - start)
        totals[name] = (seconds[0], seconds[1])
        return out

    def bare_loop(g: dict) -> list:
        return [compare_loaded(loaded[k]) for k in range(len(g[axis]))]

    def load_loop(g: dict) -> list:
        return [compare_loaded(envmap.load_scene(documents[k], base_dir=ROOM.parent))
                for k in range(len(g[axis]))]  # fmt: skip

    loaded = [envmap.load_scene(d, base_dir=ROOM.parent) for d in documents]
    bare = timed("bare compare", bare_loop)
    timed("load + compare", load_loop)
    options = {"width": args.size, "height": args.size, "threads": 1, "flip": False}
    serial = timed("sweep, serial", lambda g: envmap.sweep(ROOM, g, executor="serial", **options))
    assert [row["stats"] for row in serial.rows] == bare
    for workers in (1, 2):
        # As envmap.sweep configures the LocalClusters it starts (sweep_runner.py).
        with (
            dask.config.set({"distributed.scheduler.worker-saturation": float("inf")}),
            (
                distributed.LocalCluster(
                    n_workers=workers, threads_per_worker=1, dashboard_address=":0"
                )
            ) as cluster,
        ):
            address = cluster.scheduler_address
            # One point per worker first: each worker's import of envmap, paid once a session.
            envmap.sweep(ROOM, {axis: grid[axis][:workers]}, scheduler=address, **options)
            name = f"sweep, {workers} worker{'s' if workers > 1 else ''}"
            swept = timed(name, lambda g, a=address: envmap.sweep(ROOM, g, scheduler=a, **options))
        assert swept.rows == serial.rows, "a Dask sweep's rows differ from the serial sweep's"

    rest = args.points - half
    per_point = {name: (t[1] - t[0]) / rest for name, t in totals.items()}
    floor = per_point["bare compare"]
    print(f"{'configuration':<18}{'s, all points':>14}{'ms / point':>12}{'vs bare':>10}")
    for name, (_, total) in totals.items():
        ms = 1000 * per_point[name]
        print(f"{name:<18}{total:>14.2f}{ms:>12.1f}{per_point[name] / floor:>10.2f}")
    speedup = per_point["sweep, 1 worker"] / per_point["sweep, 2 workers"]
    overhead = per_point["sweep, 1 worker"] / floor - 1
    print(f"\n1 -> 2 workers: {speedup:.2f}x per point (goal >= 1.8x on an idle 2-core machine)")
    print(
        f"1-worker sweep against the bare compare loop: {100 * overhead:+.1f}% per point (goal <= 5%)"
    )
    total_overhead = totals["sweep, 1 worker"][1] / totals["bare compare"][1] - 1
    print(
        f"  (the whole {args.points}-point run, once-per-run costs included: {100 * total_overhead:+.1f}%)"
    )


if __name__ == "__main__":
    main()
