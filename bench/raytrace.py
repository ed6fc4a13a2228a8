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
roulette disabled. Mitsuba's dielectric picks reflection or refraction at random, as envmap's
``fresnel="sample"``; envmap's default ``split`` follows both: the images agree in expectation. And
a path cut by max_depth reads the map in envmap (energy is conserved) but ends black in Mitsuba,
which differs visibly in the teapot's long internal-reflection chains at depth 8, hence the
agreement check at depth 32, where neither cut matters.

Timings are the best of three warm runs (scene loading, BVH builds and the LLVM variant's JIT
compilation excluded: each renderer renders once before it is timed). Both use every core.
"Paths/s" counts camera samples (pixels x spp) per second. envmap renders glass both ways
(``fresnel=``): ``split``, its Whitted tracer, follows both branches of every Fresnel split (a
noise-free image at 1 spp, more rays per path); ``sample`` follows one branch per sample,
reflection with probability F, as Mitsuba's dielectric does: the same work per path as Mitsuba,
so its paths/s row is the equal-work comparison. Neither renderer reports how many rays it
casts, so the script re-traces the same pixel rays in numpy (spheres) and embreex (the teapot)
under each rule (split: every branch of weight >= 1e-3, counted; sample: one branch, its
expected count, i.e. every branch weighted by the probability of taking it; both up to depth
interactions plus one ray) and prints rays/s beside paths/s. The sample rule's count is then
measured in both renderers (spheres only): cut at k interactions, with only a white background
shining (Mitsuba: a constant emitter; envmap: an emissive enclosure and a black map, since its
cut paths read the map), the image mean is the fraction of paths that left within k
interactions, and 1 + the sum over k = 1..depth of the fractions still inside is the rays per
path. The three agree within 2e-3 rays per path (numpy's is an expectation, the renderers' one draw
of 512^2 paths; Mitsuba also jitters its camera rays inside the pixel).

Agreement: at 128 x 128 and depth 32, Mitsuba renders two independent estimates A, B with n samples each,
doubling n until its noise (mean |A - B| / 2 over the image, relative to the image mean) is
below 1%; envmap renders 256 stratified samples per pixel. The images agree if the mean
relative difference of envmap from (A + B) / 2 is within twice Mitsuba's noise; otherwise the
script says the speed comparison is void.

Profile: envmap's per-stage timers (``RenderResult.profile``, render_profile.h's RenderProfile) of one
speed run per mode: CPU ns (summed over threads) per path for generating and intersecting the
primary rays and for shading, split into the secondary rays' intersection (the wavefront's
rounds; with the count per path and the time per ray), the batched map reads (time per read) and
the rest (the shading steps: surface points, lobes, Fresnel, and any shadow rays).

Time to 1% mean relative error (glass sphere, two mirror spheres; 256 x 256, depth 32 as in the
agreement check, so that neither renderer's depth cut matters): each renderer renders at 1, 2,
4, ... spp (best of three timed runs after a warm one, bench/convergence.py) until its mean
relative error against the reference is below 1%; the time is interpolated on log-log axes
between the last render above and the first below. The reference is envmap split at 1024
stratified spp: it is deterministic for a given sample pattern, so its only error is the pixel
integral of the stratified samples, which falls much faster than Monte Carlo noise (its 256-spp
render differs from it by about 0.01%, printed); Mitsuba at 2 x 4096 spp differed from it by
0.13% on the glass sphere at 128 x 128, its own noise (0.04% on the mirrors), so both converge to the
same image well below the 1% target. split's
first render is often below 1% already (only the pixel antialiasing is left), and its time is
then that 1-spp render's. Run: python bench/raytrace.py
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import envmap
import numpy as np
from convergence import error_curve, first_below, mean_relative_error, time_to_error
from envmap import builtin_comparisons
from machine import describe

# Dr.Jit's LLVM backend needs LLVM >= 15 (Debian 12's default aborts): Debian's libllvm19.
os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so")

SPEED_SIZE, CHECK_SIZE, DEPTH, CHECK_DEPTH, ENV_WIDTH = 512, 128, 8, 32, 1024
SCENES = ("glass_teapot", "two_mirror_spheres", "glass_sphere_true")
CONVERGENCE_SCENES, CONVERGENCE_SIZE = ("glass_sphere_true", "two_mirror_spheres"), 256
NOISE_TARGET = ERROR_TARGET = 0.01
REFERENCE_SPP, MAX_SPP = 1024, 4096
MIN_BRANCH_WEIGHT = 1e-3  # raytrace_renderer.h's kMinBranchWeight
EXPECTED_CUT = 1e-6  # branches left out of the sample rule's expected ray count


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


def _count_rays(name: str, camera_dirs: np.ndarray, eye: np.ndarray) -> tuple[int, float]:
    """Rays intersected for one sample per pixel under the two rules of raytrace_renderer.h,
    re-traced in numpy/embreex: (split, sample). Split (envmap's Whitted tracer): every Fresnel
    branch of weight >= MIN_BRANCH_WEIGHT, counted. Sample (envmap's fresnel="sample" and
    Mitsuba's path tracer): one branch, reflection with probability F; its expected count, each
    branch counted with the probability of taking it, which is its split weight (branches below
    EXPECTED_CUT are dropped: at most EXPECTED_CUT * (DEPTH + 1) rays each). Both: up to DEPTH
    interactions and one more ray."""
    geometry = _Geometry(name)
    o, d = np.broadcast_to(eye, camera_dirs.shape).copy(), camera_dirs.copy()
    w, split_rays, sample_rays = np.ones(len(d)), 0, 0.0
    for depth in range(DEPTH + 1):
        split_rays += int(np.count_nonzero(w >= MIN_BRANCH_WEIGHT))  # weights only fall
        sample_rays += float(w.sum())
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
        keep_r, keep_t = w * f >= EXPECTED_CUT, ~tir & (w * (1 - f) >= EXPECTED_CUT)
        o = np.concatenate([r_o[keep_r], t_o[keep_t]])
        d = np.concatenate([reflected[keep_r], transmitted[keep_t]])
        w = np.concatenate([(w * f)[keep_r], (w * (1 - f))[keep_t]])
    return split_rays, sample_rays


def _rays_from_escapes(escaped: list[float]) -> float:
    """Rays per path from escaped[k - 1], the fraction of paths that left the scene when cut at
    k interactions (k = 1..DEPTH): ray k is cast iff the path has not left through rays
    0..k-1, and the camera ray always is."""
    return 1.0 + sum(1.0 - e for e in escaped)


def _measured_rays(mi: Any, name: str) -> tuple[float, float]:
    """Rays per path of the sample rule as the renderers trace them (envmap fresnel="sample",
    Mitsuba's current variant), at SPEED_SIZE, 1 spp: the fraction of paths that leave the
    scene within k interactions is the image mean at max_depth k when only what lies beyond
    the scene shines, white. Mitsuba: a constant emitter (its path tracer ends a path cut by
    max_depth black). envmap: a black map and an emissive enclosure, since a cut path reads
    the map. Exact only where every path that leaves has weight 1 (mirrors, one sphere)."""
    scene, camera, _, _ = builtin_comparisons.build(name, SPEED_SIZE, SPEED_SIZE, 64)
    scene.environment = envmap.LatLongMap(np.zeros((4, 8, 3), np.float32))
    scene.add_sphere((0, 0, 0), 1e3, envmap.Emissive((1, 1, 1)), role="environment")
    ours = [
        float(envmap.render(scene, camera, mode="raytrace", max_depth=k, fresnel="sample").image.mean())
        for k in range(1, DEPTH + 1)
    ]  # fmt: skip
    theirs = []
    for k in range(1, DEPTH + 1):  # Mitsuba's max_depth counts path segments: k of them
        description = _mitsuba_scene(name, SPEED_SIZE, DEPTH)
        description["integrator"] = {**description["integrator"], "max_depth": k, "rr_depth": k}
        description["environment"] = {"type": "constant", "radiance": 1.0}
        theirs.append(float(_mitsuba_render(mi, mi.load_dict(description), 1).mean()))
    return _rays_from_escapes(ours), _rays_from_escapes(theirs)


def _mitsuba_render(mi: Any, scene: Any, spp: int, seed: int = 0) -> np.ndarray:
    return np.asarray(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)[..., :3]


def _ours(
    name: str, size: int, spp: int, depth: int, fresnel: str = "split", seed: int = 0
) -> tuple[Callable[[], np.ndarray], int]:
    return _ours_result(name, size, spp, depth, fresnel, seed)[0], size * size * spp


def _ours_result(
    name: str, size: int, spp: int, depth: int, fresnel: str = "split", seed: int = 0
) -> tuple[Callable[[], np.ndarray], Any]:
    """(run() -> image, result() -> the whole RenderResult with its profile)."""
    scene, camera, options, _ = builtin_comparisons.build(name, size, size, ENV_WIDTH)
    options = {**options, "spp": spp, "max_depth": depth, "filter": "bilinear"}
    options = {**options, "fresnel": fresnel, "seed": seed}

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


def _modes(name: str) -> tuple[str, ...]:
    """envmap's fresnel modes worth timing on scene `name`: both where it has glass (they are the
    same on mirrors)."""
    return ("split", "sample") if any(_Geometry(name).glass) else ("split",)


def _speed(mi: Any, variants: list[str], name: str) -> None:
    """Paths/s and rays/s of envmap (split; sample where there is glass) and of each Mitsuba
    variant at SPEED_SIZE, 1 spp, DEPTH; the ray counts; the agreement check."""
    print(f"\n{name}")
    modes = _modes(name)
    eye, dirs = _pixel_rays(name, SPEED_SIZE)
    paths = SPEED_SIZE * SPEED_SIZE
    split_rays, sample_rays = _count_rays(name, dirs, eye)
    rays = {"split": split_rays, "sample": sample_rays}
    print(f"  rays per pixel (re-traced in numpy/embreex): split {split_rays / paths:.3f} "
          f"(counted), sample {sample_rays / paths:.3f} (expected; Mitsuba's rule too)")  # fmt: skip
    if name != "glass_teapot" and variants:  # the teapot: paths that leave weigh 1/ior^2 or more
        mi.set_variant(variants[-1])
        ours_measured, theirs_measured = _measured_rays(mi, name)
        print(f"  rays per pixel of the sample rule, measured by the renderers (escapes by depth):"
              f" envmap {ours_measured:.3f}, Mitsuba {variants[-1]} {theirs_measured:.3f}")  # fmt: skip
    seconds = {}
    for mode in modes:
        seconds[mode] = _best(_ours(name, SPEED_SIZE, 1, DEPTH, mode)[0])
        print(f"  envmap {mode:<13} {seconds[mode] * 1e3:8.1f} ms  {paths / seconds[mode] / 1e6:6.2f} "
              f"M paths/s  {rays[mode] / seconds[mode] / 1e6:6.2f} M rays/s")  # fmt: skip
    for mode in modes:
        p = _ours_result(name, SPEED_SIZE, 1, DEPTH, mode)[1]().profile
        rest = p["shade_ns"] - p["secondary_intersect_ns"] - p["lookup_ns"]
        print(f"  profile {mode} (CPU ns per path): generated {p['generate_ns'] / p['rays']:.1f}, "
              f"primary intersected {p['intersect_ns'] / p['rays']:.1f}, shaded "
              f"{p['shade_ns'] / p['rays']:.1f} = secondary rays intersected "
              f"{p['secondary_intersect_ns'] / p['rays']:.1f} ({p['secondary_rays'] / p['rays']:.3f} "
              f"a path, {p['secondary_intersect_ns'] / max(p['secondary_rays'], 1):.1f} ns each) "
              f"+ map reads {p['lookup_ns'] / p['rays']:.1f} "
              f"({p['lookup_ns'] / max(p['lookups'], 1):.1f} ns each) + shading steps "
              f"{rest / p['rays']:.1f}")  # fmt: skip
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
        versus = ", ".join(
            f"{mode} {theirs / seconds[mode]:.2f}x the paths/s, "
            f"{(rays[mode] / seconds[mode]) / (sample_rays / theirs):.2f}x the rays/s"
            for mode in modes
        )
        print(f"  mitsuba {variant:<12} {theirs * 1e3:8.1f} ms  {paths / theirs / 1e6:6.2f} "
              f"M paths/s  {sample_rays / theirs / 1e6:6.2f} M rays/s   envmap {versus}")  # fmt: skip
    if fastest is None:
        return
    mi.set_variant(variants[-1])  # the agreement check needs many samples: the fastest
    agree, line = _agreement(mi, name)
    print(line)
    if agree:
        print("  envmap vs Mitsuba's fastest CPU variant: "
              + ", ".join(f"{mode} {fastest / seconds[mode]:.2f}x" for mode in modes)
              + " the paths/s")  # fmt: skip
    else:
        print("  the images do not agree within Mitsuba's noise: the speed comparison is void")


def _time_to_error(mi: Any, variants: list[str], name: str) -> None:
    """Seconds to reach ERROR_TARGET mean relative error at CONVERGENCE_SIZE, CHECK_DEPTH (where
    neither renderer's depth cut matters) against envmap split at REFERENCE_SPP."""
    size = CONVERGENCE_SIZE
    reference = _ours(name, size, REFERENCE_SPP, CHECK_DEPTH)[0]()
    quarter = _ours(name, size, REFERENCE_SPP // 4, CHECK_DEPTH)[0]()
    print(f"\n{name}: reference envmap split {REFERENCE_SPP} spp; its {REFERENCE_SPP // 4}-spp "
          f"render differs from it by {mean_relative_error(quarter, reference):.3%}")  # fmt: skip
    Runner = Callable[[int], Callable[[], np.ndarray]]

    def ours(mode: str) -> Runner:
        return lambda spp: _ours(name, size, spp, CHECK_DEPTH, mode, seed=spp)[0]

    def theirs(variant: str) -> Runner:  # sets the variant: call it just before its curve
        mi.set_variant(variant)
        scene = mi.load_dict(_mitsuba_scene(name, size, CHECK_DEPTH))
        return lambda spp: lambda: _mitsuba_render(mi, scene, spp, seed=spp)

    renderers: dict[str, Callable[[], Runner]] = {
        **{f"envmap {mode}": lambda mode=mode: ours(mode) for mode in _modes(name)},
        **{f"mitsuba {variant}": lambda variant=variant: theirs(variant) for variant in variants},
    }
    times: dict[str, float | None] = {}
    for label, runner in renderers.items():
        points = error_curve(runner(), reference, ERROR_TARGET, MAX_SPP)
        times[label] = time_to_error(points, ERROR_TARGET)
        below = first_below(points, ERROR_TARGET)
        curve = ", ".join(f"{p.spp}: {p.error:.2%}" for p in points)
        reached = (
            f"{times[label]:7.3f} s (first below at {below.spp} spp, {below.seconds:.3f} s)"
            if below
            else f"not reached by {MAX_SPP} spp"
        )
        print(f"  {label:<20} {reached}   error by spp: {curve}")
    for ours in (label for label in times if label.startswith("envmap")):
        for theirs in (label for label in times if label.startswith("mitsuba")):
            if times[ours] and times[theirs]:
                print(f"  {ours} / {theirs}: {times[ours] / times[theirs]:.3f} of the time "
                      f"(Mitsuba's time / envmap's: {times[theirs] / times[ours]:.2f}x)")  # fmt: skip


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
        _speed(mi, variants, name)
    print(f"\ntime to {ERROR_TARGET:.0%} mean relative error, {CONVERGENCE_SIZE}x{CONVERGENCE_SIZE}, "
          f"depth {CHECK_DEPTH}, spp 1, 2, 4, ... (best of 3 runs after a warm one)")  # fmt: skip
    for name in CONVERGENCE_SCENES:
        _time_to_error(mi, variants, name)
    print(f"machine after the runs: {describe()}")


if __name__ == "__main__":
    main()
