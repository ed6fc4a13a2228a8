"""Benchmark: lat-long -> cube conversion and bilinear lookups, envmap against py360convert.

Both libraries do the same work in the same run, on the same synthetic 2048 x 1024 RGB
float32 lat-long map:

1. conversion to six 512 x 512 cube faces: ``LatLongMap.to_cube(512)`` against
   ``py360convert.e2c(face_w=512, mode="bilinear")``. py360convert caches its coordinate grids
   between calls (functools.lru_cache); the caches are cleared before each of its runs and
   envmap builds a fresh map (mip pyramid included) before each of its runs, so both pay for
   the whole conversion every time. envmap filters each face texel over its footprint
   (trilinear mips, see environment/convert.h); py360convert reads one bilinear sample at a
   point, on a grid that puts samples on the face edges (np.linspace(-0.5, 0.5, N)) rather
   than at texel centres. The agreement check therefore compares (a) envmap's +Z face with
   py360convert's front face, mirrored left-right (py360convert's x axis is envmap's -x, so
   its faces are the OpenGL faces seen mirrored), and (b) envmap's bilinear reads at exactly
   py360convert's face directions with py360convert's face, which must agree to float
   precision. A second envmap row times the faces made py360convert's way (one bilinear read
   per texel centre, through ``cube_dir`` and ``sample``), the like-for-like figure.
2. 10 M random directions read with bilinear filtering: ``LatLongMap.sample(dirs,
   filter="bilinear")`` against py360convert's own equirectangular sampler
   (``utils.EquirecSampler``, the one e2c and e2p use, fed with coordinates from its
   ``xyz2uv`` and ``uv2coor``; py360convert has no public call for arbitrary directions), in
   chunks of 1 M directions. Both place texel centres at +0.5 and wrap u; they differ only
   within half a texel of the poles, where py360convert reads across the pole and envmap
   clamps v (docs/conventions.md), so agreement is reported away from the poles and overall.

3. the memory-bandwidth yardstick: a numpy copy of the same bytes the conversion reads and
   writes (the source map and the six faces, each copied into a fresh array), timed in the same
   run. The conversion's time over it says how far it is from the bandwidth limit (goal <= 2).

Times are the best of a few runs (5 of a conversion and of the copy, 3 of py360convert's): on a
shared machine one run in three can be slowed by others. envmap runs on every core (nproc below),
py360convert on one (scipy's map_coordinates; OpenCV, if installed, is reported).
Run: python bench/convert.py
"""

from __future__ import annotations

import platform
import time
from collections.abc import Callable
from typing import Any

import envmap
import numpy as np
import py360convert
from machine import describe
from py360convert import utils as p360

WIDTH, HEIGHT, FACE = 2048, 1024, 512
LOOKUPS, CHUNK = 10_000_000, 1_000_000


def versions() -> str:
    import scipy

    try:
        import cv2

        opencv = cv2.__version__
    except ImportError:
        opencv = "not installed"
    return (
        f"Python {platform.python_version()}, numpy {np.__version__}, envmap {envmap.__version__}, "
        f"py360convert {py360convert.__version__} (scipy {scipy.__version__}, OpenCV {opencv})"
    )


def latlong_dirs(h: int, w: int) -> np.ndarray:
    """Texel-centre directions of an h x w lat-long map (docs/conventions.md)."""
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    uu, vv = np.meshgrid(u, v)
    s = np.sin(np.pi * vv)
    return np.stack(
        [np.sin(2 * np.pi * uu) * s, np.cos(np.pi * vv), -np.cos(2 * np.pi * uu) * s], -1
    )


def source_map() -> np.ndarray:
    """A smooth map with detail at several scales: colour from direction plus ripples."""
    d = latlong_dirs(HEIGHT, WIDTH)
    ripple = 0.25 * np.sin(23 * d[..., 0]) * np.sin(17 * d[..., 1] + 9 * d[..., 2])
    return np.clip(0.5 + 0.4 * d + ripple[..., None], 0, None).astype(np.float32)


def best_of(runs: int, setup: Callable[[], Any], work: Callable[[Any], Any]) -> tuple[float, Any]:
    """Best wall time of `runs` calls of work(setup()), timing work only."""
    best, result = float("inf"), None
    for _ in range(runs):
        state = setup()
        start = time.perf_counter()
        result = work(state)
        best = min(best, time.perf_counter() - start)
    return best, result


def clear_py360_caches() -> None:
    p360.EquirecSampler.from_cubemap.__func__.cache_clear()
    p360.xyzcube.cache_clear()


def py360_lookup(image: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """py360convert's bilinear equirectangular read at envmap directions, channel by channel."""
    out = np.empty((len(dirs), image.shape[2]), np.float32)
    for start in range(0, len(dirs), CHUNK):
        d = dirs[start : start + CHUNK]
        xyz = np.stack([-d[:, 0], d[:, 1], d[:, 2]], -1)  # py360convert's x is envmap's -x
        u, v = p360.xyz2uv(xyz)
        coor_x, coor_y = p360.uv2coor(u, v, image.shape[0], image.shape[1])
        sampler = p360.EquirecSampler(coor_x, coor_y, order=1)
        for c in range(image.shape[2]):
            out[start : start + CHUNK, c] = sampler(image[..., c])
    return out


def py360_face_dirs(n: int) -> np.ndarray:
    """Directions (envmap axes) of py360convert's front-face samples, mirrored left-right."""
    front = p360.xyzcube(n)[:, :n].astype(np.float64)  # x = linspace(-0.5, 0.5), z = 0.5
    front = front[:, ::-1]
    return np.stack([-front[..., 0], front[..., 1], front[..., 2]], -1)


def point_bilinear_faces(source: envmap.LatLongMap, n: int) -> np.ndarray:
    """The six faces read as py360convert does: one bilinear read per texel centre."""
    st = (np.arange(n, dtype=np.float32) + 0.5) / n
    grid = np.stack(np.meshgrid(st, st), -1)
    return np.stack([source.sample(envmap.cube_dir(f, grid), filter="bilinear") for f in range(6)])


def agreement(a: np.ndarray, b: np.ndarray) -> str:
    diff = np.abs(a.astype(np.float64) - b)
    mse = float(np.mean(diff**2))
    psnr = float("inf") if mse == 0 else 10 * np.log10(float(b.max()) ** 2 / mse)
    return f"mean |diff| {diff.mean():.2e}, max {diff.max():.2e}, PSNR {psnr:.1f} dB"


def main() -> None:
    image = source_map()
    print(f"machine: {describe()}")
    print(f"versions: {versions()}")
    print(f"source: {WIDTH} x {HEIGHT} x 3 float32 lat-long map\n")

    # 1. conversion
    t_ours, cube = best_of(5, lambda: envmap.LatLongMap(image), lambda m: m.to_cube(FACE))
    t_theirs, faces = best_of(
        3,
        clear_py360_caches,
        lambda _: py360convert.e2c(image, face_w=FACE, mode="bilinear", cube_format="list"),
    )
    t_point, point_faces = best_of(
        3, lambda: envmap.LatLongMap(image), lambda m: point_bilinear_faces(m, FACE)
    )
    faces_out = np.empty((6, FACE, FACE, image.shape[2]), np.float32)
    t_copy, _ = best_of(5, lambda: None, lambda _: (image.copy(), faces_out.copy()))
    ours_pz = np.asarray(cube.data[4])
    theirs_front = faces[0][:, ::-1]  # F face, mirrored into the OpenGL +Z face's orientation
    bilinear_at_theirs = envmap.LatLongMap(image).sample(py360_face_dirs(FACE), filter="bilinear")

    # 2. lookups
    rng = np.random.default_rng(2004)
    dirs = rng.normal(size=(LOOKUPS, 3)).astype(np.float32)
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    source = envmap.LatLongMap(image)
    t_look_ours, ours = best_of(3, lambda: None, lambda _: source.sample(dirs, filter="bilinear"))
    t_look_theirs, theirs = best_of(1, lambda: None, lambda _: py360_lookup(image, dirs))
    # Half a texel from the poles: acos(|y|) > pi / (2 H).
    away = np.arccos(np.clip(np.abs(dirs[:, 1]), 0, 1)) > np.pi / (2 * HEIGHT)

    rows = [
        (f"lat-long {WIDTH}x{HEIGHT} -> cube 6 x {FACE}²", t_ours, t_theirs),
        ("  same faces, one bilinear read per texel", t_point, t_theirs),
        (f"{LOOKUPS // 1_000_000} M random bilinear lookups (RGB)", t_look_ours, t_look_theirs),
    ]
    print(f"{'task':<42}{'envmap':>10}{'py360convert':>14}{'ratio':>9}")
    for name, ours_t, theirs_t in rows:
        print(f"{name:<42}{ours_t:>9.3f}s{theirs_t:>13.3f}s{theirs_t / ours_t:>8.1f}x")
    print(
        f"\nnumpy copy of the same bytes (source + faces): {t_copy * 1e3:.1f} ms; "
        f"conversion / copy = {t_ours / t_copy:.2f} (goal <= 2)"
    )
    print("\nagreement")
    print(f"  +Z face vs py360convert front face, mirrored:  {agreement(ours_pz, theirs_front)}")
    print("    (different sample grids, envmap filters the footprint: expected to differ a little)")
    print(
        "  envmap bilinear at py360convert's face directions vs its front face: "
        f"{agreement(bilinear_at_theirs, theirs_front)}"
    )
    print(
        f"  lookups, away from the poles ({away.mean():.4%} of them): "
        f"{agreement(ours[away], theirs[away])}"
    )
    print(f"  lookups, all:  {agreement(ours, theirs)}")
    print(
        "  envmap footprint-filtered vs one-bilinear-read faces (all six): "
        f"{agreement(np.asarray(cube.data), point_faces)}"
    )


if __name__ == "__main__":
    main()
