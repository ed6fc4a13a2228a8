"""Benchmark: prefiltering for glossy environment mapping (docs/glossy.md).

SH9 of a 4096 x 2048 RGB float32 lat-long map: ``envmap.sh_irradiance(map)`` (each texel's
basis integral in closed form, double sums, on every core) against a vectorised numpy
implementation of the usual projection in the same run (the basis at each texel centre times the
texel's solid angle, float64, in blocks of rows). The two differ by the midpoint rule's
O(1/H^2) in the l = 2 terms, far below the agreement printed. Goal (issue 13): <= 20 ms on 2
cores. Times are the best of a few runs; quote them with the machine line (its load average).
Run: python bench/prefilter.py
"""

from __future__ import annotations

import platform
import time
from collections.abc import Callable
from typing import Any

import envmap
import numpy as np
from machine import describe

WIDTH, HEIGHT, ROWS = 4096, 2048, 64


def latlong_dirs(theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    s = np.sin(theta)
    return np.stack([np.sin(phi) * s, np.cos(theta) + 0 * phi, -np.cos(phi) * s], -1)


def source_map() -> np.ndarray:
    """A sky with a sun and ripples, so every coefficient is non-trivial."""
    theta = (np.arange(HEIGHT) + 0.5) / HEIGHT * np.pi
    phi = (np.arange(WIDTH) + 0.5) / WIDTH * 2 * np.pi
    d = latlong_dirs(theta[:, None], phi[None, :]).astype(np.float32)
    sun = np.exp(200 * (d @ np.float32([0.3, 0.8, 0.52]) - 1))
    ripple = 0.2 * np.sin(23 * d[..., 0]) * np.sin(17 * d[..., 1])
    return (0.5 + 0.4 * d + (ripple + 50 * sun)[..., None]).astype(np.float32)


def numpy_sh9(texels: np.ndarray) -> np.ndarray:
    """(9, 3): sum over texels of L Y(centre) Omega, vectorised over blocks of ROWS rows."""
    h, w = texels.shape[:2]
    phi = (np.arange(w) + 0.5) / w * 2 * np.pi
    out = np.zeros((9, 3))
    k0, k1 = 0.5 / np.sqrt(np.pi), np.sqrt(3 / (4 * np.pi))
    k2, k20, k22 = np.sqrt(15 / (4 * np.pi)), np.sqrt(5 / (16 * np.pi)), np.sqrt(15 / (16 * np.pi))
    for j in range(0, h, ROWS):
        rows = np.arange(j, min(j + ROWS, h))
        theta = (rows + 0.5) / h * np.pi
        omega = 2 * np.pi / w * (np.cos(rows * np.pi / h) - np.cos((rows + 1) * np.pi / h))
        d = latlong_dirs(theta[:, None], phi[None, :])
        x, y, z = d[..., 0], d[..., 1], d[..., 2]
        basis = np.stack(
            [np.full_like(x, k0), k1 * y, k1 * z, k1 * x, k2 * x * y, k2 * y * z,
             k20 * (3 * z * z - 1), k2 * x * z, k22 * (x * x - y * y)], -1,
        )  # fmt: skip
        out += np.einsum("hwk,h,hwc->kc", basis, omega, texels[rows], optimize=True)
    return out


def best_of(runs: int, work: Callable[[], Any]) -> tuple[float, Any]:
    best, result = float("inf"), None
    for _ in range(runs):
        start = time.perf_counter()
        result = work()
        best = min(best, time.perf_counter() - start)
    return best, result


def main() -> None:
    print(f"machine: {describe()}")
    print(
        f"versions: Python {platform.python_version()}, numpy {np.__version__}, envmap {envmap.__version__}"
    )
    texels = source_map()
    m = envmap.LatLongMap(texels)
    print(f"source: {WIDTH} x {HEIGHT} x 3 float32 lat-long map\n")
    ours_t, ours = best_of(7, lambda: envmap.sh_irradiance(m))
    one_t, _ = best_of(3, lambda: envmap.sh_irradiance(m, threads=1))
    theirs_t, theirs = best_of(2, lambda: numpy_sh9(texels))
    print(f"{'task':<36}{'envmap':>10}{'numpy':>11}{'ratio':>9}")
    print(
        f"{'SH9 of a 4096x2048 map':<36}{ours_t * 1e3:>8.1f}ms{theirs_t * 1e3:>9.0f}ms{theirs_t / ours_t:>8.1f}x"
    )
    print(f"{'  (envmap on 1 thread)':<36}{one_t * 1e3:>8.1f}ms")
    rel = np.abs(ours - theirs).max() / np.abs(theirs).max()
    print(f"\nagreement: max |envmap - numpy| / max |numpy| = {rel:.1e}")


if __name__ == "__main__":
    main()
