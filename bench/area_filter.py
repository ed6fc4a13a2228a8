"""Benchmark: the "area" filter (summed-area tables, environment/area_filter.h) against trilinear
and bilinear lookups, in the same run, on the same maps and directions.

A synthetic 2048 x 1024 RGB float32 lat-long map and its 512^2 cube; 1 M directions, either
random over the sphere (every lookup a cache miss: the worst case, and the summed-area table of
the lat-long map is 8 x its texels' bytes in doubles) or coherent (a 1000 x 1000 grid over a
90-degree patch, in row order, as a camera's rays come), read with cones of 2, 8 and 32 level-0
texels (``sample(dirs, filter, cone_angle=...)``, all cores).
Reported: lookups per second per filter, area's time over trilinear's (the ratio is the
figure; absolute rates depend on the machine), and the one-off build of each map's tables
against its mip pyramid (first area / trilinear lookup on a fresh map). Times are the best of
three runs. Run: python bench/area_filter.py
"""

from __future__ import annotations

import time
from collections.abc import Callable

import envmap
import numpy as np
from machine import describe

WIDTH, HEIGHT, FACE, LOOKUPS = 2048, 1024, 512, 1_000_000


def best(f: Callable[[], object], runs: int = 3) -> float:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def measure(
    m: envmap.LatLongMap | envmap.CubeMap, dirs: np.ndarray, cone: float
) -> dict[str, float]:
    """Best time of each filter's lookups of dirs at cone."""
    return {
        f: best(lambda f=f: m.sample(dirs, f, cone_angle=cone))
        for f in ("bilinear", "trilinear", "area")
    }


def first_lookup(make: Callable[[], envmap.LatLongMap | envmap.CubeMap], filt: str) -> float:
    """Time of the first lookup of a fresh map (it builds the tables or the pyramid)."""
    d = np.array([[0.0, 0.0, 1.0]], np.float32)
    times = []
    for _ in range(3):
        m = make()
        t = time.perf_counter()
        m.sample(d, filt, cone_angle=0.05)
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    print(f"machine: {describe()}")
    rng = np.random.default_rng(1)
    image = rng.uniform(0, 1, size=(HEIGHT, WIDTH, 3)).astype(np.float32)
    latlong = envmap.LatLongMap(image)
    cube = latlong.to_cube(FACE)
    grid = np.linspace(-1.0, 1.0, 1000, dtype=np.float32)
    gx, gy = np.meshgrid(grid, grid)
    coherent = np.stack([gx, gy + 0.3, np.ones_like(gx)], -1).reshape(-1, 3)
    directions = {"random": rng.normal(size=(LOOKUPS, 3)).astype(np.float32), "coherent": coherent}
    maps = {"latlong 2048x1024": latlong, f"cube {FACE}^2": cube}
    print(
        f"{'map':<18} {'dirs':<9} {'cone':>10} {'bilinear':>9} {'trilinear':>9} {'area':>9}  area time / trilinear"
    )
    for name, m in maps.items():
        m.sample(coherent[:10], "area", cone_angle=0.1)  # tables and mips built outside the timing
        m.sample(coherent[:10], "trilinear", cone_angle=0.1)
        for kind, dirs in directions.items():
            for texels in (2, 8, 32):
                t = measure(m, dirs, texels * m.texel_angle)
                rates = "".join(
                    f" {LOOKUPS / t[f] / 1e6:>9.1f}" for f in ("bilinear", "trilinear", "area")
                )
                print(
                    f"{name:<18} {kind:<9} {texels:>3} texels{rates}  {t['area'] / t['trilinear']:.2f}x"
                )
    print("(rates in M lookups/s)")
    print("one-off builds (first lookup of a fresh map):")
    for name, make in (
        ("latlong", lambda: envmap.LatLongMap(image)),
        ("cube", lambda: envmap.CubeMap(cube.data)),
    ):
        area, tri = first_lookup(make, "area"), first_lookup(make, "trilinear")
        print(
            f"  {name:<8} summed-area tables {area * 1e3:7.1f} ms, mip pyramid {tri * 1e3:7.1f} ms"
        )


if __name__ == "__main__":
    main()
