"""Benchmark: envmap's rough materials against Mitsuba 3's ``roughconductor`` / ``roughdielectric``.

Scenes: a rough mirror sphere (GGX alpha 0.2, Fresnel 1 = Mitsuba's material ``none``) and a
rough glass sphere (alpha 0.15, ior 1.5), radius 1 at the origin, in the built-in sky (a
lat-long map with a bright sun), seen by the same look-at camera (``perspective``,
``fov_axis="y"``, box filter), depth 8 (envmap's max_depth counts interactions; Mitsuba's ``path``
integrator counts segments, so it runs with max_depth 9 and Russian roulette off). Mitsuba
renders the scene envmap.to_mitsuba exports (the one translation, docs/mitsuba.md:
``roughconductor`` / ``roughdielectric`` ggx, an ``envmap`` emitter that it samples by
importance too) in the variant ``llvm_ad_rgb`` (needs DRJIT_LIBLLVM_PATH; ``scalar_rgb`` if it
is not available).

1. Speed: paths/s (camera samples per second, best of 2 warm runs) at equal spp and depth.
2. Equal-time noise: each renderer's error against wall time (bench/convergence.py: renders at
   1, 2, 4, ... spp, each the best of three timed runs after a warm one): envmap's up to SPP
   samples, Mitsuba's until one render takes longer than envmap's SPP-sample render; Mitsuba's
   error at that same wall time is interpolated between its two renders enclosing it (log-log).
   The error is the mean absolute difference from the renderer's own reference (REF_SPP
   samples, another seed) relative to its mean, so it measures noise alone (the agreement check
   below shows that both converge to the same image). Goal: envmap's error lower than
   Mitsuba's. The error at equal spp (per-sample efficiency of the estimators) is printed too.
3. Agreement: at depth 32 (where neither renderer's cut matters: envmap's cut paths read the
   map, Mitsuba's end black), 64 x 64, both at REF_SPP: the mean relative difference of the two
   images must be below 3 sqrt(2) times the larger renderer's noise, or the comparison is void.

Run: python bench/glossy.py [--quick]   (quick: 128 x 128, reference at 1024 spp)
The machine is shared while helpers work: quote the numbers as measured on a loaded machine.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Any

import envmap
import numpy as np
from convergence import error_at_time, error_curve, mean_relative_error
from machine import describe

os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so")

DEPTH, CHECK_DEPTH, CHECK_SIZE, SPP, ENV_WIDTH = 8, 32, 64, 16, 1024
EYE, FOV = (0.0, 0.4, 4.0), 36.0
SCENES: dict[str, Any] = {
    "rough mirror a=0.2": envmap.RoughMirror(0.2),
    "rough glass a=0.15": envmap.RoughGlass(1.5, 0.15),
}


def _timed(run: Any) -> tuple[float, np.ndarray]:
    start = time.perf_counter()
    image = run()
    return time.perf_counter() - start, image


class Envmap:
    def __init__(self, material: Any, size: int, sky: np.ndarray, depth: int = DEPTH) -> None:
        self.scene = envmap.Scene(envmap.LatLongMap(sky))
        self.scene.add_sphere((0, 0, 0), 1.0, material)
        self.camera = envmap.Camera.look_at(EYE, (0, 0, 0), (0, 1, 0), FOV, size, size)
        self.options = envmap.RenderOptions(mode="raytrace", max_depth=depth, filter="bilinear")

    def render(self, spp: int, seed: int = 0) -> np.ndarray:
        return np.asarray(envmap.render(self.scene, self.camera, self.options, spp=spp,
                                        seed=seed).image)  # fmt: skip


class Mitsuba:
    """The same scene through envmap.to_mitsuba, the one translation (docs/mitsuba.md)."""

    def __init__(self, mi: Any, ours: Envmap) -> None:
        self.mi = mi
        self.scene = mi.load_dict(envmap.to_mitsuba(ours.scene, ours.camera, ours.options))

    def render(self, spp: int, seed: int = 0) -> np.ndarray:
        image = self.mi.render(self.scene, spp=spp, seed=seed)
        return np.asarray(image, dtype=np.float32)[..., :3]


def _agree(mi: Any, material: Any, sky: np.ndarray, spp: int) -> bool:
    """Agreement at CHECK_DEPTH, where neither renderer's cut matters (envmap's cut paths read
    the map, Mitsuba's end black: 1.8 % brighter for envmap's rough glass at depth 8)."""
    ours = Envmap(material, CHECK_SIZE, sky, CHECK_DEPTH)
    theirs = Mitsuba(mi, ours)
    a, b = ours.render(spp, 21), theirs.render(spp, 21)
    noise = max(
        mean_relative_error(ours.render(spp, 22), a), mean_relative_error(theirs.render(spp, 22), b)
    ) / np.sqrt(2.0)
    difference = mean_relative_error(a, b)
    agrees = difference < 3.0 * np.sqrt(2.0) * noise
    print(f"  at depth {CHECK_DEPTH}, {CHECK_SIZE} x {CHECK_SIZE}, {spp} spp: means {a.mean():.4f} vs {b.mean():.4f}, "
          f"images differ by {difference:.4f} (relative), noise {noise:.4f}: "
          f"{'agree' if agrees else 'DISAGREE: the comparison is void'}")  # fmt: skip
    return agrees


def main() -> int:
    quick = "--quick" in sys.argv
    size, ref_spp = (128, 1024) if quick else (256, 4096)
    import mitsuba as mi

    try:
        mi.set_variant("llvm_ad_rgb")
    except (ImportError, AttributeError, RuntimeError):
        mi.set_variant("scalar_rgb")
    print(describe())
    print(
        f"Mitsuba {mi.__version__} ({mi.variant()}), {size} x {size}, depth {DEPTH}, reference {ref_spp} spp"
    )
    sky = np.asarray(envmap.environments.sky(ENV_WIDTH), dtype=np.float32)
    void = False
    for name, material in SCENES.items():
        ours = Envmap(material, size, sky)
        theirs = Mitsuba(mi, ours)
        ours.render(1), theirs.render(1)  # warm-up (BVH, JIT)
        t_ours = min(_timed(lambda r=ours, s=seed: r.render(SPP, s))[0] for seed in (1, 2))
        t_theirs = min(_timed(lambda r=theirs, s=seed: r.render(SPP, s))[0] for seed in (1, 2))
        paths = size * size * SPP
        ratio = t_theirs / t_ours
        print(f"\n{name}: envmap {paths / t_ours / 1e6:.2f} M paths/s, Mitsuba {paths / t_theirs / 1e6:.2f} "
              f"M paths/s at {SPP} spp: envmap {ratio:.2f}x")  # fmt: skip
        ref_ours, ref_theirs = ours.render(ref_spp, 7), theirs.render(ref_spp, 7)
        # Error against wall time (bench/convergence.py), envmap's curve up to SPP, Mitsuba's
        # until a render takes longer than envmap's SPP-sample one, so it encloses that time.
        curve_ours = error_curve(lambda spp, r=ours: lambda: r.render(spp, 11), ref_ours, 0.0, SPP)
        t_equal = min(curve_ours[-1].seconds, t_ours)  # the same work, timed five times
        curve_theirs = error_curve(lambda spp, r=theirs: lambda: r.render(spp, 11), ref_theirs,
                                   0.0, 64 * SPP, max_seconds=t_equal)  # fmt: skip
        e_ours = curve_ours[-1].error
        e_theirs_spp = next((p.error for p in curve_theirs if p.spp == SPP), None)
        if e_theirs_spp is None:  # Mitsuba took envmap's time before SPP samples
            e_theirs_spp = mean_relative_error(theirs.render(SPP, 11), ref_theirs)
        print(f"  equal spp ({SPP}): envmap error {e_ours:.4f}, Mitsuba error {e_theirs_spp:.4f}")
        e_theirs = error_at_time(curve_theirs, t_equal)
        print(f"  equal time ({t_equal:.3f} s, envmap {SPP} spp): envmap error {e_ours:.4f}, "
              f"Mitsuba error {e_theirs:.4f} (interpolated between its renders at "
              + ", ".join(f"{p.spp} spp {p.seconds:.3f} s" for p in curve_theirs[-2:])
              + f"); Mitsuba's error / envmap's {e_theirs / e_ours:.2f}, goal > 1: "
              f"{'met' if e_ours < e_theirs else 'NOT met'}")  # fmt: skip
        void |= not _agree(mi, material, sky, ref_spp)
    return 1 if void else 0


if __name__ == "__main__":
    raise SystemExit(main())
