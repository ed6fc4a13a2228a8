"""Benchmark: the envmap-mode render against bare Embree intersection, in the same run.

A mirror Utah teapot tessellated to >= 100k triangles, 1024 x 1024 pixels, 1 spp, in a
1024-wide lat-long sky, bilinear lookups. Timed, best of a few runs each:

- ``render``: ``envmap.render(mode="envmap")``: primary rays, intersection, shading normal,
  reflection, environment lookup, image assembly (everything a user waits for);
- (a) ``embreex``: the same 1 M primary rays (generated in numpy beforehand, outside its
  timing) intersected by embreex (an independent Embree binding), ``scene.run`` alone;
- (b) ``core intersect``: the same rays through our EmbreeScene::intersect_many on parallel
  chunks, timing the intersection alone (``envmap._core.intersect(..., timing=True)``): the
  ceiling Embree allows our render here.

Goals (issue 11, raising issue 3's 2x, 25% and 1.8x): render >= 3x embreex's bare intersection,
>= 0.8 of (b)'s rate, and >= 1.9x from 1 to 2 threads. Mrays/s counts primary rays (one per
pixel).

Profile: the render's own per-stage timers (``RenderResult.profile``, render_profile.h's RenderProfile:
ns per primary ray of CPU time summed over threads) for generating, intersecting and shading
the rays; shading includes the map lookups, which are also timed on their own: the render's
reflected directions (its ``direction`` AOV) read by one ``LatLongMap.sample`` call (wall
time per lookup). Run: python bench/render.py
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable

import envmap
import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh
from envmap import _core
from envmap.scene_io import make_environment
from machine import describe

SIZE, LEVEL, REPEATS = 1024, 40, 3


def best_of(run: Callable[[], float | None], repeats: int = REPEATS) -> float:
    """Seconds of the fastest run; `run` returns its own timing or None to be timed here."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        own = run()
        best = min(best, own if own is not None else time.perf_counter() - start)
    return best


def primary_rays(camera: envmap.Camera) -> tuple[np.ndarray, np.ndarray]:
    """The pixel-centre rays of scene/camera.h, as (n, 3) float32 origins and directions."""
    w, h = camera.width, camera.height
    tan_half = np.tan(np.radians(camera.fov_y) / 2)
    x = (2 * (np.arange(w) + 0.5) / w - 1) * tan_half * w / h
    y = (1 - 2 * (np.arange(h) + 0.5) / h) * tan_half
    right, up, back = (
        np.asarray(v, np.float64) for v in (camera.right, camera.true_up, camera.back)
    )
    d = x[None, :, None] * right + y[:, None, None] * up - back
    d = (d / np.linalg.norm(d, axis=-1, keepdims=True)).reshape(-1, 3).astype(np.float32)
    o = np.broadcast_to(np.asarray(camera.eye, np.float32), d.shape).copy()
    return o, d


def main() -> None:
    vertices, indices = (np.ascontiguousarray(a) for a in _core.teapot(LEVEL)[:2])
    scene = envmap.Scene(make_environment("sky", width=1024))
    scene.add_teapot(envmap.Mirror(), level=LEVEL)
    camera = envmap.Camera.look_at((0.0, 3.0, 6.5), (0.2, 1.4, 0.0), (0, 1, 0), 36.0, SIZE, SIZE)
    origins, directions = primary_rays(camera)
    rays = len(origins)

    def render(threads: int) -> Callable[[], None]:
        def run() -> None:
            envmap.render(scene, camera, mode="envmap", filter="bilinear", threads=threads)

        return run

    def embreex_run() -> None:
        embree.run(origins, directions, output=1)

    def core_intersect(threads: int) -> Callable[[], float]:
        return lambda: _core.intersect(
            vertices, indices, origins, directions, threads=threads, timing=True
        )[3]

    embree = rtcore_scene.EmbreeScene()
    TriangleMesh(embree, vertices, indices.astype(np.int32))
    ref = embree.run(origins, directions, output=1)
    t_core, prim_core, _ = _core.intersect(vertices, indices, origins, directions)
    hit = prim_core >= 0
    agree = np.mean(prim_core == ref["primID"])

    threads = min(2, os.cpu_count() or 1)
    times = {
        "render, 1 thread": best_of(render(1)),
        f"render, {threads} threads": best_of(render(threads)),
        "(b) core intersect, 1 thread": best_of(core_intersect(1)),
        f"(b) core intersect, {threads} threads": best_of(core_intersect(threads)),
        "(a) embreex intersect": best_of(embreex_run),
    }

    print(f"machine: {describe()}")
    print(
        f"envmap {envmap.__version__}, numpy {np.__version__}, Python {platform.python_version()}"
    )
    print(f"teapot level {LEVEL}: {len(indices)} triangles; {SIZE}x{SIZE} = {rays} primary rays, "
          f"{hit.mean():.1%} hit; primitive ids equal to embreex's on {agree:.4%} of rays; "
          f"max |t - t_embreex| on hits {np.abs(t_core[hit] - ref['tfar'][hit]).max():.2e}")  # fmt: skip
    print()
    print(f"{'':42}{'seconds':>10}{'Mrays/s':>10}")
    for name, seconds in times.items():
        print(f"{name:42}{seconds:>10.4f}{rays / seconds / 1e6:>10.2f}")
    render_n, core_n = (
        times[f"render, {threads} threads"],
        times[f"(b) core intersect, {threads} threads"],
    )
    print()
    print(f"{'ratio':58}{'value':>8}{'goal':>8}")
    rows = [
        (f"render ({threads} threads) vs embreex bare intersection", times["(a) embreex intersect"] / render_n, ">= 3"),
        (f"render vs core intersect-only, {threads} threads", core_n / render_n, ">= 0.8"),
        ("render scaling, 1 -> 2 threads", times["render, 1 thread"] / render_n, ">= 1.9"),
        ("core intersect scaling, 1 -> 2 threads", times["(b) core intersect, 1 thread"] / core_n, ""),
    ]  # fmt: skip
    for name, value, goal in rows:
        print(f"{name:58}{value:>8.2f}{goal:>8}")
    print_profile(scene, camera, threads)


def print_profile(scene: envmap.Scene, camera: envmap.Camera, threads: int) -> None:
    """The per-stage profile line (see the module docstring)."""
    result = envmap.render(
        scene, camera, mode="envmap", filter="bilinear", threads=threads, aovs=["direction"]
    )
    p = result.profile
    dirs = result["direction"].reshape(-1, 3)
    dirs = np.ascontiguousarray(dirs[np.linalg.norm(dirs, axis=1) > 0.5], dtype=np.float32)

    def look_up() -> None:
        scene.environment.sample(dirs, filter="bilinear")

    lookup = best_of(look_up)
    print()
    print(f"profile, ns per ray (CPU, summed over {threads} threads): generated "
          f"{p['generate_ns'] / p['rays']:.1f}, intersected {p['intersect_ns'] / p['rays']:.1f}, "
          f"shaded {p['shade_ns'] / p['rays']:.1f} (of which batched map reads "
          f"{p['lookup_ns'] / p['rays']:.1f}, {p['lookup_ns'] / max(p['lookups'], 1):.1f} ns each); "
          f"looked up alone "
          f"{lookup / len(dirs) * 1e9:.1f} ns per lookup (wall, one batch of {len(dirs)})")  # fmt: skip


if __name__ == "__main__":
    main()
