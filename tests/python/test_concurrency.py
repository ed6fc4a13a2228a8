"""Threads, cancellation and determinism.

- Eight Python threads rendering (every mode) and converting (every layout) at once, on one
  shared scene and one shared map, give bit-identical results to the same jobs run serially.
  The jobs release the GIL, so they really do overlap in the C++ core.
- A render or conversion cancelled mid-way (its progress callback raises) propagates the
  callback's exception and leaves the scene and map usable: the next job equals a fresh one.
- The same scene renders bit-identically across runs and across thread counts 1, 2 and 0 (all).
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import envmap
import numpy as np
import pytest
from envmap import environments

THREADS = 8


@pytest.fixture(scope="module")
def world() -> tuple[envmap.Scene, envmap.LatLongMap, envmap.CubeMap]:
    """A glass sphere, a mirror torus and a Phong floor in a procedural sky, shared by all."""
    sky = envmap.LatLongMap(environments.sky(64))
    scene = envmap.Scene(sky)
    scene.add_sphere((-0.8, 0.0, 0.0), 0.7, envmap.Glass(ior=1.5))
    scene.add_torus(0.6, 0.2, envmap.Mirror(), transform=envmap.transform.translate((0.9, 0, 0)))
    scene.add_plane((6, 6), envmap.Phong(color=(0.6, 0.5, 0.4)), role="environment",
                    transform=envmap.transform.translate((0, -0.8, 0)))  # fmt: skip
    return scene, sky, sky.to_cube(16)


def _camera(size: int = 40) -> envmap.Camera:
    return envmap.Camera.look_at((0, 1, 4), (0, 0, 0), (0, 1, 0), 50, size, size)


def _jobs(world: tuple) -> dict[str, Callable[[], np.ndarray]]:
    scene, sky, cube = world
    camera = _camera()
    dirs = np.random.default_rng(7).normal(size=(2000, 3)).astype(np.float32)
    return {
        "envmap": lambda: envmap.render(scene, camera, mode="envmap", filter="trilinear").image,
        "fixed-function": lambda: envmap.render(scene, camera, mode="fixed-function").image,
        "raytrace": lambda: envmap.render(scene, camera, mode="raytrace", spp=2).image,
        "compare-error": lambda: envmap.compare(scene, camera).error,
        "to_cube": lambda: sky.to_cube(24).data,
        "to_sphere": lambda: sky.to_sphere(32).data,
        "cube_to_latlong": lambda: cube.to_latlong(48).data,
        "sample": lambda: sky.sample(dirs, filter="trilinear", cone_angle=0.05),
    }


def test_eight_threads_equal_serial(world: tuple) -> None:
    jobs = _jobs(world)
    serial = {name: np.array(job()) for name, job in jobs.items()}
    # Every thread runs every job, each starting at a different one, so all jobs overlap.
    names = list(jobs)
    order = [names[k:] + names[:k] for k in range(THREADS)]

    def worker(k: int) -> list[tuple[str, np.ndarray]]:
        return [(name, np.array(jobs[name]())) for name in order[k % len(order)]]

    with ThreadPoolExecutor(THREADS) as pool:
        results = [r for rs in pool.map(worker, range(THREADS)) for r in rs]
    assert len(results) == THREADS * len(jobs)
    for name, result in results:
        assert np.array_equal(result, serial[name], equal_nan=True), (
            f"{name}: threaded result differs from serial, max |diff| "
            f"{np.nanmax(np.abs(result - serial[name]))}"
        )


class Stop(Exception):
    """Raised by a progress callback to cancel a job."""


def _cancel_midway(job: Callable[[Callable[[float], None]], object]) -> float:
    """Runs job(progress) with a callback that raises at its first call; returns the fraction
    the job had reached then (the callback is first called 50 ms in, while it runs)."""
    seen: list[float] = []

    def progress(fraction: float) -> None:
        seen.append(fraction)
        raise Stop

    with pytest.raises(Stop):
        job(progress)
    return seen[0]


def _cancel_some_size(
    make_job: Callable[[int], Callable[[Callable[[float], None] | None], object]],
    sizes: tuple[int, ...],
) -> int:
    """The first size whose job is cancelled mid-way (fraction < 1 at the first progress
    call). Whether a job outlives the first 50 ms poll depends on the machine's speed, so
    the test grows the job until it does rather than trusting one size."""
    for size in sizes:
        if _cancel_midway(make_job(size)) < 1.0:
            return size
    pytest.fail(f"every job finished before its first progress call (sizes {sizes})")


def test_cancelled_render_leaves_scene_usable(world: tuple) -> None:
    scene, _, _ = world

    def make_render(size: int) -> Callable[[Callable[[float], None] | None], np.ndarray]:
        camera = _camera(size)
        return lambda progress=None: (
            envmap.render(scene, camera, mode="raytrace", spp=4, progress=progress).image
        )

    size = _cancel_some_size(make_render, (160, 320, 640))
    fresh = make_render(size)(None)
    _cancel_midway(make_render(size))
    assert np.array_equal(make_render(size)(None), fresh), "a render after a cancelled one differs"


def test_cancelled_conversion_leaves_map_usable(world: tuple) -> None:
    _, sky, _ = world

    def make_conversion(size: int) -> Callable[[Callable[[float], None] | None], np.ndarray]:
        return lambda progress=None: sky.to_cube(size, progress=progress).data.copy()

    size = _cancel_some_size(make_conversion, (512, 1024, 2048))
    fresh = make_conversion(size)(None)
    _cancel_midway(make_conversion(size))
    assert np.array_equal(make_conversion(size)(None), fresh)


def test_cancel_one_while_others_render(world: tuple) -> None:
    """Cancelling one thread's render does not disturb renders running beside it."""
    scene, _, _ = world
    camera = _camera(96)
    fresh = envmap.render(scene, camera, mode="raytrace").image

    def worker(k: int) -> np.ndarray | None:
        if k == 0:
            _cancel_midway(
                lambda p: envmap.render(scene, camera, mode="raytrace", spp=4, progress=p)
            )
            return None
        return envmap.render(scene, camera, mode="raytrace").image

    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(worker, range(4)))
    for image in results[1:]:
        assert np.array_equal(image, fresh)


@pytest.mark.parametrize("mode", ["envmap", "fixed-function", "raytrace"])
def test_bit_identical_across_runs_and_thread_counts(world: tuple, mode: str) -> None:
    scene, _, _ = world
    camera = _camera(72)
    images = {
        (threads, run): envmap.render(scene, camera, mode=mode, spp=2, threads=threads).image
        for threads in (1, 2, 0)
        for run in (0, 1)
    }
    reference = images[(1, 0)]
    assert np.isfinite(reference).all() and reference.std() > 0.01  # a real image, not a blank
    for key, image in images.items():
        diff = np.abs(image - reference)
        assert np.array_equal(image, reference), (
            f"threads={key[0]} run {key[1]}: {np.count_nonzero(diff)} values differ, max {diff.max()}"
        )
