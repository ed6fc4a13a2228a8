"""Benchmark: envmap's raytrace mode against Mitsuba 3 on the same scenes, in the same run.

Scenes (envmap.builtin_comparisons): ``glass_teapot`` (ior 1.5, Newell's teapot at level 10, smooth
normals) and ``two_mirror_spheres``, and, as a control for the glass, ``glass_sphere_true``, in
the built-in sky (a 1024 x 512 lat-long map). Speed: 512 x 512, 1 sample per pixel, depth 8.

Translation to Mitsuba (variant ``scalar_rgb``, and ``llvm_ad_rgb`` where it runs): envmap.to_mitsuba
(docs/mitsuba.md): the same look-at camera (``perspective``, ``fov_axis="y"``, box pixel filter),
the lat-long map as an ``envmap`` emitter (Mitsuba reads lat-long maps in our orientation; it
puts texel rows at j / (H - 1) instead of (j + 0.5) / H, a sub-texel shift), spheres as
``sphere`` shapes with a perfect mirror (``conductor``, material ``none``), the teapot as the very
world-space triangles and vertex normals envmap renders, with a ``dielectric`` BSDF of the same
ior. Depth: envmap's max_depth counts surface interactions (8), a path then reads the map;
Mitsuba's ``path`` integrator counts path segments, so it runs with max_depth = 9 and Russian
roulette disabled. Mitsuba's dielectric picks reflection or refraction at
random where envmap's Whitted tracer follows both: the images agree in expectation only. And
a path cut by max_depth reads the map in envmap (energy is conserved) but ends black in Mitsuba,
which differs visibly in the teapot's long internal-reflection chains at depth 8, hence the
agreement check at depth 32, where neither cut matters.

Timings are the best of three warm runs (scene loading, BVH builds and the LLVM variant's JIT
compilation excluded: each renderer renders once before it is timed). Both use every core.
"Paths/s" counts camera samples (pixels x spp) per second. The work per path differs for glass:
envmap's Whitted tracer follows both branches of every Fresnel split (a noise-free image at
1 spp), Mitsuba one random branch per sample. Neither renderer reports how many rays it casts,
so the script counts them by re-tracing the same pixel rays in numpy (spheres) and embreex
(the teapot) under each renderer's rules (envmap: every branch of weight >= 1e-3, up to depth
interactions plus one ray; Mitsuba: one branch picked with probability F, up to depth + 1 rays;
a random draw of its expectation), and prints rays/s beside paths/s.

Agreement: at 128 x 128 and depth 32, Mitsuba renders two independent estimates A, B with n samples each,
doubling n until its noise (mean |A - B| / 2 over the image, relative to the image mean) is
below 1%; envmap renders 256 stratified samples per pixel. The images agree if the mean
relative difference of envmap from (A + B) / 2 is within twice Mitsuba's noise; otherwise the
script says the speed comparison is void.

Profile: envmap's per-stage timers (``RenderResult.profile``, render.h's RenderProfile) of one
speed run: CPU ns (summed over threads) per path for generating and intersecting the primary
rays and for shading (here: every secondary ray, its intersection and the map lookups), and the
shading time per counted ray. Run: python bench/raytrace.py
"""

from __future__ import annotations

import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import envmap
import numpy as np
from envmap import builtin_comparisons
from machine import describe

SPEED_SIZE, CHECK_SIZE, DEPTH, CHECK_DEPTH, ENV_WIDTH = 512, 128, 8, 32, 1024
SCENES = ("glass_teapot", "two_mirror_spheres", "glass_sphere_true")
NOISE_TARGET = 0.01


def _best(run: Callable[[], Any], repeats: int = 3) -> float:
    run()  # warm-up: BVH build, JIT compilation, page faults
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def _mitsuba_scene(name: str, size: int, depth: int) -> dict[str, Any]:
    """The Mitsuba scene dict of comparison scene `name`: envmap.to_mitsuba, the one place that
    translates our scenes (camera, map, shapes, materials, depth; docs/mitsuba.md)."""
    scene, camera, options, _ = builtin_comparisons.build(name, size, size, ENV_WIDTH)
    options = {**options, "mode": "raytrace", "filter": "bilinear", "spp": 1, "max_depth": depth}
    return envmap.to_mitsuba(scene, camera, options)


class _Geometry:
    """The scene's world-space geometry for counting rays: exact spheres in numpy, meshes
    through embreex (an independent Embree binding). Returns per ray (t, smooth normal,
    geometric normal, object id); t = inf on a miss."""

    def __init__(self, name: str) -> None:
        description = builtin_comparisons.scene_description(name, 8, 8, 64)
        scene = builtin_comparisons.build(name, 8, 8, 64)[0]
        self.glass = [o["material"]["type"] == "glass" for o in description["objects"]]
        self.ior = [o["material"].get("ior", 1.0) for o in description["objects"]]
        self.spheres = [(k, np.array(o["center"]), o["radius"])
                        for k, o in enumerate(description["objects"]) if o["type"] == "sphere"]  # fmt: skip
        self.mesh = None
        for k, o in enumerate(description["objects"]):
            if o["type"] == "teapot":
                from embreex import rtcore_scene
                from embreex.mesh_construction import TriangleMesh

                mesh = envmap.geometry.teapot_mesh(o["level"])
                m = scene.transform(k)
                v = mesh.vertices @ m[:3, :3].T + m[:3, 3]
                normals = mesh.normals @ np.linalg.inv(m[:3, :3])
                self.mesh = (k, v, mesh.indices, normals / np.linalg.norm(normals, axis=1)[:, None])
                self.embree = rtcore_scene.EmbreeScene()
                TriangleMesh(self.embree, v.astype(np.float32), mesh.indices)

    def intersect(self, o: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, ...]:
        n = len(o)
        t, ns, ng, ids = np.full(n, np.inf), np.zeros((n, 3)), np.zeros((n, 3)), np.full(n, -1)
        for k, c, r in self.spheres:
            oc = o - c
            b = np.sum(d * oc, axis=1)
            disc = b * b - (np.sum(oc * oc, axis=1) - r * r)
            root = np.sqrt(np.maximum(disc, 0))
            near, far = -b - root, -b + root
            tk = np.where(
                (disc > 0) & (near > 1e-9), near, np.where((disc > 0) & (far > 1e-9), far, np.inf)
            )
            closer = tk < t
            t[closer], ids[closer] = tk[closer], k
            normal = (o + np.where(np.isfinite(tk), tk, 0)[:, None] * d - c) / r
            ns[closer] = ng[closer] = normal[closer]
        if self.mesh is not None and n:
            k, v, tri, vn = self.mesh
            hit = self.embree.run(o.astype(np.float32), d.astype(np.float32), output=1)
            tm = np.where(hit["geomID"] >= 0, hit["tfar"], np.inf)
            closer = tm < t
            prim, u, w = hit["primID"][closer], hit["u"][closer], hit["v"][closer]
            corners = tri[prim]
            smooth = ((1 - u - w)[:, None] * vn[corners[:, 0]] + u[:, None] * vn[corners[:, 1]]
                      + w[:, None] * vn[corners[:, 2]])  # fmt: skip
            geometric = np.cross(
                v[corners[:, 1]] - v[corners[:, 0]], v[corners[:, 2]] - v[corners[:, 0]]
            )
            t[closer], ids[closer] = tm[closer], k
            ns[closer] = smooth / np.linalg.norm(smooth, axis=1)[:, None]
            ng[closer] = geometric / np.linalg.norm(geometric, axis=1)[:, None]
        return t, ns, ng, ids


def _pixel_rays(name: str, size: int) -> tuple[np.ndarray, np.ndarray]:
    """(eye, unit directions (size * size, 3)) of the pixel-centre camera rays (camera.h)."""
    c = builtin_comparisons.scene_description(name, size, size, 64)["camera"]
    eye, target = np.array(c["eye"]), np.array(c["target"])
    back = (eye - target) / np.linalg.norm(eye - target)
    right = np.cross(c["up"], back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    i, j = np.meshgrid(np.arange(size) + 0.5, np.arange(size) + 0.5)
    th = np.tan(np.radians(c["fov_y"]) / 2)
    d = (2 * i / size - 1)[..., None] * th * right + (1 - 2 * j / size)[..., None] * th * up - back
    return eye, (d / np.linalg.norm(d, axis=-1, keepdims=True)).reshape(-1, 3)


def _count_rays(name: str, camera_dirs: np.ndarray, eye: np.ndarray, whitted: bool) -> int:
    """Rays intersected for one sample per pixel, by the rules of raytrace_renderer.h (whitted:
    every Fresnel branch of weight >= 1e-3; up to max_depth interactions and one more ray) or
    by Mitsuba's path tracer (one random branch, chosen with probability F; up to max_depth + 1
    rays). The count for Mitsuba is one random draw of its expected value."""
    geometry, rng = _Geometry(name), np.random.default_rng(1)
    o, d = np.broadcast_to(eye, camera_dirs.shape).copy(), camera_dirs.copy()
    w, rays = np.ones(len(d)), 0
    for depth in range(DEPTH + 1):
        rays += len(d)
        t, ns, ng, ids = geometry.intersect(o, d)
        live = np.isfinite(t)
        if depth == DEPTH or not live.any():
            break
        o, d, w, t, ns, ng, ids = o[live], d[live], w[live], t[live], ns[live], ng[live], ids[live]
        q = o + t[:, None] * d
        front = np.sum(ng * d, axis=1) < 0
        n = np.where(front[:, None], ns, -ns)
        facing = np.where(front[:, None], ng, -ng)
        offset = 1e-4 * np.maximum.reduce([np.ones(len(t)), np.abs(q).max(1), np.abs(o).max(1), t])
        cos_i = np.clip(-np.sum(n * d, axis=1), 0, 1)
        reflected = d + 2 * cos_i[:, None] * n
        glass = np.asarray(geometry.glass)[ids]
        ior = np.asarray(geometry.ior)[ids]
        eta = np.where(front, 1 / ior, ior)
        sin2 = eta**2 * (1 - cos_i**2)
        tir = ~glass | (sin2 > 1)  # mirrors reflect everything, like TIR
        cos_t = np.sqrt(np.maximum(1 - sin2, 0))
        n1, n2 = np.where(front, 1.0, ior), np.where(front, ior, 1.0)
        with np.errstate(invalid="ignore", divide="ignore"):
            rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t)
            rp = (n1 * cos_t - n2 * cos_i) / (n1 * cos_t + n2 * cos_i)
        f = np.where(tir, 1.0, 0.5 * (rs**2 + rp**2))
        transmitted = eta[:, None] * d + (eta * cos_i - cos_t)[:, None] * n
        r_o, t_o = q + (offset[:, None] * facing), q - (offset[:, None] * facing)
        if whitted:
            keep_r, keep_t = w * f >= 1e-3, ~tir & (w * (1 - f) >= 1e-3)
            o = np.concatenate([r_o[keep_r], t_o[keep_t]])
            d = np.concatenate([reflected[keep_r], transmitted[keep_t]])
            w = np.concatenate([(w * f)[keep_r], (w * (1 - f))[keep_t]])
        else:
            pick = tir | (rng.random(len(f)) < f)
            o, d = (
                np.where(pick[:, None], r_o, t_o),
                np.where(pick[:, None], reflected, transmitted),
            )
    return int(rays)


def _mitsuba_render(mi: Any, scene: Any, spp: int, seed: int = 0) -> np.ndarray:
    return np.asarray(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)[..., :3]


def _ours(name: str, size: int, spp: int, depth: int) -> tuple[Callable[[], np.ndarray], int]:
    return _ours_result(name, size, spp, depth)[0], size * size * spp


def _ours_result(
    name: str, size: int, spp: int, depth: int
) -> tuple[Callable[[], np.ndarray], Any]:
    """(run() -> image, result() -> the whole RenderResult with its profile)."""
    scene, camera, options, _ = builtin_comparisons.build(name, size, size, ENV_WIDTH)
    options = {**options, "spp": spp, "max_depth": depth, "filter": "bilinear"}

    def result() -> Any:
        return envmap.render(scene, camera, mode="raytrace", **options)

    return (lambda: result().image), result


def _agreement(mi: Any, name: str) -> tuple[bool, str]:
    ours = _ours(name, CHECK_SIZE, 256, CHECK_DEPTH)[0]().astype(np.float64)
    scene = mi.load_dict(_mitsuba_scene(name, CHECK_SIZE, CHECK_DEPTH))
    spp = 256
    while True:
        a, b = _mitsuba_render(mi, scene, spp, seed=1), _mitsuba_render(mi, scene, spp, seed=2)
        reference = (a + b) / 2
        scale = reference.mean()
        noise = np.abs(a - b).mean() / 2 / scale
        if noise < NOISE_TARGET or spp >= 16384:
            break
        spp *= 2
    diff = np.abs(ours - reference).mean() / scale
    agree = noise < NOISE_TARGET and diff <= 2 * noise
    return agree, (
        f"  agreement at {CHECK_SIZE}x{CHECK_SIZE}: Mitsuba 2 x {spp} spp, noise {noise:.2%}; "
        f"envmap 256 spp differs by {diff:.2%} of the mean -> {'AGREE' if agree else 'DISAGREE'}"
    )


def _variant_runs(variant: str) -> bool:
    """Whether a Mitsuba variant renders here: tried in a child process, since a broken LLVM
    aborts the process rather than raising."""
    code = (
        f"import mitsuba as mi; mi.set_variant({variant!r}); "
        "mi.render(mi.load_dict({'type': 'scene', 'sphere': {'type': 'sphere'}, "
        "'sensor': {'type': 'perspective', 'film': {'type': 'hdrfilm', 'width': 8, 'height': 8}},"
        " 'emitter': {'type': 'constant'}, 'integrator': {'type': 'path'}}), spp=1)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=300)
    return proc.returncode == 0


def main() -> None:
    try:
        import mitsuba as mi
    except ImportError:
        print("Mitsuba 3 is not installed (pip install 'envmap[bench]'); nothing to compare.")
        return
    variants = []
    for variant in ("scalar_rgb", "llvm_ad_rgb"):
        if variant in mi.variants() and _variant_runs(variant):
            variants.append(variant)
        else:
            print(f"Mitsuba variant {variant} does not run here; skipped")
    print(f"machine: {describe()}")
    print(f"envmap {envmap.__version__}, Mitsuba {mi.__version__}; "
          f"{SPEED_SIZE}x{SPEED_SIZE}, 1 spp, depth {DEPTH}")  # fmt: skip
    for name in SCENES:
        print(f"\n{name}")
        run, paths = _ours(name, SPEED_SIZE, 1, DEPTH)
        ours = _best(run)
        eye, dirs = _pixel_rays(name, SPEED_SIZE)
        our_rays, their_rays = (_count_rays(name, dirs, eye, w) for w in (True, False))
        print(f"  rays per pixel (counted in numpy/embreex): envmap {our_rays / paths:.2f}, "
              f"Mitsuba {their_rays / paths:.2f}")  # fmt: skip
        print(f"  envmap raytrace      {ours * 1e3:8.1f} ms  {paths / ours / 1e6:6.2f} M paths/s"
              f"  {our_rays / ours / 1e6:6.2f} M rays/s")  # fmt: skip
        p = _ours_result(name, SPEED_SIZE, 1, DEPTH)[1]().profile
        print(f"  profile (CPU ns per path): generated {p['generate_ns'] / p['rays']:.1f}, "
              f"primary intersected {p['intersect_ns'] / p['rays']:.1f}, shaded "
              f"{p['shade_ns'] / p['rays']:.1f} (secondary rays and lookups: "
              f"{p['shade_ns'] / max(our_rays - paths, 1):.1f} per secondary ray)")  # fmt: skip
        fastest = None
        for variant in variants:
            try:
                mi.set_variant(variant)
                scene = mi.load_dict(_mitsuba_scene(name, SPEED_SIZE, DEPTH))
                theirs = _best(lambda scene=scene: _mitsuba_render(mi, scene, 1))
            except Exception as exc:  # a variant that cannot run here
                print(f"  mitsuba {variant:<12} unavailable: {exc}")
                continue
            fastest = theirs if fastest is None else min(fastest, theirs)
            rate = (our_rays / ours) / (their_rays / theirs)
            print(f"  mitsuba {variant:<12} {theirs * 1e3:8.1f} ms  {paths / theirs / 1e6:6.2f} "
                  f"M paths/s  {their_rays / theirs / 1e6:6.2f} M rays/s   envmap: "
                  f"{theirs / ours:.2f}x the paths/s, {rate:.2f}x the rays/s")  # fmt: skip
        if fastest is None:
            continue
        mi.set_variant(variants[-1])  # the agreement check needs many samples: the fastest
        agree, line = _agreement(mi, name)
        print(line)
        if agree:
            print(f"  envmap vs Mitsuba's fastest CPU variant: {fastest / ours:.2f}x the paths/s")
        else:
            print("  the images do not agree within Mitsuba's noise: the speed comparison is void")


if __name__ == "__main__":
    main()
