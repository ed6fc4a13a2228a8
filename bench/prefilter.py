"""Benchmark: prefiltering for glossy environment mapping (docs/glossy.md).

SH9 of a 4096 x 2048 RGB float32 lat-long map: ``envmap.sh_irradiance(map)`` (each texel's
basis integral in closed form, double sums, on every core) against a vectorised numpy
implementation of the usual projection in the same run (the basis at each texel centre times the
texel's solid angle, float64, in blocks of rows). The two differ by the midpoint rule's
O(1/H^2) in the l = 2 terms, far below the agreement printed. Goal (issue 13): <= 20 ms on 2
cores.

GGX prefiltering, Filament cmgen's default workload: a 256^2 RGB cube, 6 levels, 1024 samples per
texel (``CubeMap.prefilter_ggx``; levels 1-5 are 128^2 .. 8^2 faces, 134 M samples) against a
vectorised numpy implementation of the same filter (the same Hammersley half vectors and
filtered-importance-sampling mip levels, trilinear reads of per-face 2 x 2 box mips, float64;
its bilinear reads clamp at face edges instead of crossing them). numpy filters every
GGX_NUMPY_STRIDE-th texel of each level and its time is scaled by the texel count. Goal (issue 13):
<= 1 s on 2 cores (about 12 ns per sample per core); the goal line prints ns per sample.

The renderer's default prefilter (``prefiltered_environment()`` in prefilter.h): the 2048-wide
built-in sky converted to a 128^2 cube, then 6 levels of 256 samples. Times are the best of a few runs; quote them with the machine line (its load
average). Run: python bench/prefilter.py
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
GGX_SIZE, GGX_LEVELS, GGX_SAMPLES, GGX_NUMPY_STRIDE = 256, 6, 1024, 97
RENDER_SKY_WIDTH = 2048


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


def cube_dirs(n: int) -> np.ndarray:
    """(6, n, n, 3) unit texel-centre directions (the OpenGL cube table)."""
    c = (np.arange(n) + 0.5) / n * 2 - 1
    sc, tc = np.meshgrid(c, c)
    one = np.ones_like(sc)
    faces = [
        (one, -tc, -sc),
        (-one, -tc, sc),
        (sc, one, tc),
        (sc, -one, -tc),
        (sc, -tc, one),
        (-sc, -tc, -one),
    ]
    p = np.stack([np.stack(f, -1) for f in faces])
    return p / np.linalg.norm(p, axis=-1, keepdims=True)


def ggx_cube_source() -> np.ndarray:
    d = cube_dirs(GGX_SIZE)
    sun = np.exp(400 * (d @ np.array([0.3, 0.8, 0.52]) / np.linalg.norm([0.3, 0.8, 0.52]) - 1))
    return (0.5 + 0.4 * d + 1e3 * sun[..., None]).astype(np.float32)


def lobe_samples(alpha: float, n: int, texel_omega: float, levels: int) -> tuple[np.ndarray, ...]:
    """prefilter.h's Hammersley half vectors reflected about +z: (l, weight n.l, lod)."""
    i = np.arange(n)
    u1 = (i + 0.5) / n
    u2 = np.array([int(f"{k:032b}"[::-1], 2) for k in i]) / 2.0**32
    a2 = alpha * alpha
    cos2 = (1 - u1) / (1 + (a2 - 1) * u1)
    ch, sh, phi = np.sqrt(cos2), np.sqrt(1 - cos2), 2 * np.pi * u2
    h = np.stack([sh * np.cos(phi), sh * np.sin(phi), ch], -1)
    lv = 2 * ch[:, None] * h - [0, 0, 1]
    keep = lv[:, 2] > 0
    d = a2 / (np.pi * (cos2 * (a2 - 1) + 1) ** 2)
    lod = np.clip(0.5 * np.log2(4 / (n * d) / texel_omega) + 1, 0, levels - 1)
    return lv[keep], lv[keep, 2], lod[keep]


def numpy_ggx_level(
    mips: list[np.ndarray], normals: np.ndarray, alpha: float, samples: int
) -> np.ndarray:
    """The filtered radiance at unit directions (M, 3) from per-face mips [(6, n, n, 3)]."""
    n0 = mips[0].shape[1]
    lv, w, lod = lobe_samples(alpha, samples, 4 * np.pi / (6 * n0 * n0), len(mips))
    z = normals
    sign = np.where(z[:, 2] >= 0, 1.0, -1.0)
    a = -1 / (sign + z[:, 2])
    b = z[:, 0] * z[:, 1] * a
    t = np.stack([1 + sign * z[:, 0] ** 2 * a, sign * b, -sign * z[:, 0]], -1)
    bb = np.stack([b, sign + z[:, 1] ** 2 * a, -z[:, 1]], -1)
    d = (
        lv[None, :, 0:1] * t[:, None]
        + lv[None, :, 1:2] * bb[:, None]
        + lv[None, :, 2:3] * z[:, None]
    )
    ax = np.abs(d)
    face = np.where(
        (ax[..., 2] >= ax[..., 1]) & (ax[..., 2] >= ax[..., 0]),
        np.where(d[..., 2] < 0, 5, 4),
        np.where(
            ax[..., 1] >= ax[..., 0], np.where(d[..., 1] < 0, 3, 2), np.where(d[..., 0] < 0, 1, 0)
        ),
    )
    x, y, zz = d[..., 0], d[..., 1], d[..., 2]
    sc = np.choose(face, [-zz, zz, x, x, x, -x])
    tc = np.choose(face, [-y, -y, zz, -zz, -y, -y])
    ma = np.choose(face, [x, -x, y, -y, zz, -zz])
    s, tt = (sc / ma + 1) / 2, (tc / ma + 1) / 2

    def bilinear(level: int) -> np.ndarray:
        img = mips[level]
        n = img.shape[1]
        xf, yf = s * n - 0.5, tt * n - 0.5
        x0, y0 = np.floor(xf), np.floor(yf)
        fx, fy = (xf - x0)[..., None], (yf - y0)[..., None]
        i0, j0 = np.clip(x0, 0, n - 1).astype(int), np.clip(y0, 0, n - 1).astype(int)
        i1, j1 = np.clip(x0 + 1, 0, n - 1).astype(int), np.clip(y0 + 1, 0, n - 1).astype(int)
        top = img[face, j0, i0] * (1 - fx) + img[face, j0, i1] * fx
        bottom = img[face, j1, i0] * (1 - fx) + img[face, j1, i1] * fx
        return top * (1 - fy) + bottom * fy

    l0 = np.floor(lod).astype(int)
    value = np.zeros((*d.shape[:2], 3))
    for level in np.unique(l0):
        m = l0 == level
        frac = (lod - level)[m][None, :, None]
        lo = bilinear(level)[:, m]
        hi = bilinear(min(level + 1, len(mips) - 1))[:, m]
        value[:, m] = lo + frac * (hi - lo)
    return (value * w[None, :, None]).sum(1) / w.sum()


def numpy_ggx(faces: np.ndarray) -> tuple[float, np.ndarray, list[np.ndarray]]:
    """Seconds per full prefilter (scaled from every GGX_NUMPY_STRIDE-th texel), and the values."""
    mips = [faces.astype(np.float64)]
    while mips[-1].shape[1] > 1:
        f = mips[-1]
        mips.append(0.25 * (f[:, ::2, ::2] + f[:, 1::2, ::2] + f[:, ::2, 1::2] + f[:, 1::2, 1::2]))
    elapsed, done, total, values, picks = 0.0, 0, 0, [], []
    for k in range(1, GGX_LEVELS):
        dirs = cube_dirs(GGX_SIZE >> k).reshape(-1, 3)
        pick = np.arange(0, len(dirs), GGX_NUMPY_STRIDE)
        start = time.perf_counter()
        for c in range(0, len(pick), 16):
            values.append(
                numpy_ggx_level(
                    mips, dirs[pick[c : c + 16]], envmap.alpha_for_level(k, GGX_LEVELS), GGX_SAMPLES
                )
            )
        elapsed += time.perf_counter() - start
        done += len(pick)
        total += len(dirs)
        picks.append(pick)
    return elapsed * total / done, np.concatenate(values), picks


def ggx_sample_count(cube: envmap.CubeMap) -> int:
    """The bench workload's samples: those above the horizon, over levels 1..GGX_LEVELS-1."""
    n0 = cube.size
    total = 0
    for k in range(1, GGX_LEVELS):
        kept = len(
            lobe_samples(
                envmap.alpha_for_level(k, GGX_LEVELS),
                GGX_SAMPLES,
                4 * np.pi / (6 * n0 * n0),
                cube.mip_levels,
            )[1]
        )
        total += 6 * (GGX_SIZE >> k) ** 2 * kept
    return total


def render_prefilter(sky: envmap.LatLongMap, threads: int) -> envmap.PrefilteredMap:
    """The renderer's default prefilter of a map wider than 128 rows (prefilter.h)."""
    cube = sky.to_cube(128, threads=threads)
    return cube.prefilter_ggx(levels=6, samples=256, threads=threads)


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
    print(f"  agreement: max |envmap - numpy| / max |numpy| = {rel:.1e}")

    cube = envmap.CubeMap(ggx_cube_source())

    def work(threads: int) -> envmap.PrefilteredMap:
        return cube.prefilter_ggx(levels=GGX_LEVELS, samples=GGX_SAMPLES, threads=threads)

    ggx_t, pm = best_of(2, lambda: work(2))
    ggx_one_t, _ = best_of(1, lambda: work(1))
    numpy_t, numpy_values, picks = numpy_ggx(cube.data)
    ours_values = np.concatenate(
        [
            pm.level(k).data.reshape(-1, 3)[pick]
            for k, pick in zip(range(1, GGX_LEVELS), picks, strict=True)
        ]
    )
    name = f"GGX {GGX_SIZE}^2 cube, {GGX_LEVELS} levels, {GGX_SAMPLES} spp"
    print(f"{name:<36}{ggx_t * 1e3:>8.0f}ms{numpy_t * 1e3:>9.0f}ms{numpy_t / ggx_t:>8.1f}x")
    print(f"{'  (envmap on 1 thread)':<36}{ggx_one_t * 1e3:>8.0f}ms")
    samples = ggx_sample_count(cube)
    verdict = "met" if ggx_t <= 1.0 else "NOT met"
    print(
        f"  goal (issue 13) <= 1 s on 2 cores: {verdict} ({ggx_t:.2f} s; "
        f"{ggx_one_t / samples * 1e9:.1f} ns per sample on 1 thread, "
        f"{ggx_t * 2 / samples * 1e9:.1f} ns per sample per core on 2; {samples / 1e6:.0f} M samples)"
    )
    print(
        f"  numpy: every {GGX_NUMPY_STRIDE}th texel of levels 1-{GGX_LEVELS - 1}, time scaled by the texel count"
    )
    interior = np.abs(numpy_values - ours_values).max(-1) / np.abs(numpy_values).max()
    print(
        f"  agreement at those texels: median {np.median(interior):.1e}, 99th percentile "
        f"{np.percentile(interior, 99):.1e} of max |numpy| (numpy clamps at face edges)"
    )

    sky = envmap.LatLongMap(envmap.environments.sky(RENDER_SKY_WIDTH))
    render_t, _ = best_of(2, lambda: render_prefilter(sky, 2))
    render_one_t, _ = best_of(1, lambda: render_prefilter(sky, 1))
    print(f"{'renderer default (sky -> 128^2 cube)':<36}{render_t * 1e3:>8.0f}ms")
    print(f"{'  (envmap on 1 thread)':<36}{render_one_t * 1e3:>8.0f}ms")
    print(
        f"  {RENDER_SKY_WIDTH}-wide built-in sky converted to a 128^2 cube, then 6 levels of 256 "
        "samples (what prefiltered_environment() does for a render)"
    )


if __name__ == "__main__":
    main()
