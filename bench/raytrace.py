"""Benchmark: envmap's raytrace mode against Mitsuba 3 on the same scenes, in the same run.

Scenes (envmap.compare_scenes): ``glass_teapot`` (ior 1.5, Newell's teapot at level 10, smooth
normals) and ``two_mirror_spheres``, and, as a control for the glass, ``glass_sphere_true``, in
the built-in sky (a 1024 x 512 lat-long map). Speed: 512 x 512, 1 sample per pixel, depth 8.

Translation to Mitsuba (variant ``scalar_rgb``, and ``llvm_ad_rgb`` where it runs): the same
look-at camera (``perspective``, ``fov_axis="y"``, box pixel filter), the same lat-long EXR as an
``envmap`` emitter (Mitsuba reads lat-long maps in our orientation; it puts texel rows at
j / (H - 1) instead of (j + 0.5) / H, a sub-texel shift), spheres as ``sphere`` shapes with a
perfect mirror (``conductor``, material ``none``), the teapot as a PLY of the very triangles and
vertex normals envmap renders, placed by the same matrix, with a ``dielectric`` BSDF of the same
ior. Depth: envmap's max_depth counts surface interactions (8), a path then reads the map;
Mitsuba's ``path`` integrator counts path segments, so it runs with max_depth = 9 and Russian
roulette disabled (rr_depth above it). Mitsuba's dielectric picks reflection or refraction at
random where envmap's Whitted tracer follows both: the images agree in expectation only. And
a path cut by max_depth reads the map in envmap (energy is conserved) but ends black in Mitsuba,
which differs visibly in the teapot's long internal-reflection chains at depth 8, hence the
agreement check at depth 32, where neither cut matters.

Timings are the best of three warm runs (scene loading, BVH builds and the LLVM variant's JIT
compilation excluded: each renderer renders once before it is timed). Both use every core.
"Paths/s" counts camera samples (pixels x spp) per second: neither renderer reports how many
rays it casts. Note the work differs for glass: envmap's Whitted tracer follows both branches of
every Fresnel split (a noise-free image at 1 spp), Mitsuba one random branch per sample.

Agreement: at 128 x 128 and depth 32, Mitsuba renders two independent estimates A, B with n samples each,
doubling n until its noise (mean |A - B| / 2 over the image, relative to the image mean) is
below 1%; envmap renders 256 stratified samples per pixel. The images agree if the mean
relative difference of envmap from (A + B) / 2 is within twice Mitsuba's noise; otherwise the
script says the speed comparison is void. Run: python bench/raytrace.py
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import envmap
import numpy as np
from envmap import compare_scenes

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


def _write_ply(path: Path, vertices: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> None:
    """A binary little-endian PLY with per-vertex normals."""
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\n"
        + "".join(f"property float {c}\n" for c in ("x", "y", "z", "nx", "ny", "nz"))
        + f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    vertex = np.hstack([vertices, normals]).astype("<f4")
    face = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    face["n"], face["v"] = 3, faces
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(vertex.tobytes())
        f.write(face.tobytes())


def _mitsuba_scene(mi: Any, name: str, size: int, folder: Path, depth: int) -> dict[str, Any]:
    """The Mitsuba scene dict of comparison scene `name` (see the module docstring)."""
    description = compare_scenes.scene_description(name, size, size, ENV_WIDTH)
    scene = compare_scenes.build(name, size, size, ENV_WIDTH)[0]
    env_path = folder / f"{name}_env.exr"
    envmap.imwrite(env_path, np.asarray(scene.environment.data))
    t = mi.ScalarTransform4f
    c = description["camera"]
    out: dict[str, Any] = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": depth + 1, "rr_depth": depth + 10},
        "sensor": {
            "type": "perspective",
            "fov_axis": "y",
            "fov": c["fov_y"],
            "to_world": t().look_at(origin=c["eye"], target=c["target"], up=c["up"]),
            "film": {
                "type": "hdrfilm",
                "width": size,
                "height": size,
                "rfilter": {"type": "box"},
                "pixel_format": "rgb",
            },
            "sampler": {"type": "independent", "sample_count": 1},
        },
        "environment": {"type": "envmap", "filename": str(env_path)},
    }
    for k, obj in enumerate(description["objects"]):
        kind = obj["material"]["type"]
        bsdf = (
            {"type": "conductor", "material": "none"}
            if kind == "mirror"
            else {"type": "dielectric", "int_ior": obj["material"]["ior"], "ext_ior": 1.0}
        )
        if obj["type"] == "sphere":
            out[f"shape{k}"] = {"type": "sphere", "center": obj["center"],
                                "radius": obj["radius"], "bsdf": bsdf}  # fmt: skip
        else:
            mesh = envmap.geometry.teapot_mesh(obj["level"])
            ply = folder / f"{name}_{k}.ply"
            _write_ply(ply, mesh.vertices, mesh.normals, mesh.indices)
            matrix = scene.transform(k)
            out[f"shape{k}"] = {"type": "ply", "filename": str(ply), "bsdf": bsdf,
                                "to_world": t(matrix.tolist()), "face_normals": False}  # fmt: skip
    return out


def _mitsuba_render(mi: Any, scene: Any, spp: int, seed: int = 0) -> np.ndarray:
    return np.asarray(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)[..., :3]


def _ours(name: str, size: int, spp: int, depth: int) -> tuple[Callable[[], np.ndarray], int]:
    scene, camera, options, _ = compare_scenes.build(name, size, size, ENV_WIDTH)
    options = {**options, "spp": spp, "max_depth": depth, "filter": "bilinear"}

    def run() -> np.ndarray:
        return envmap.render(scene, camera, mode="raytrace", **options)

    return run, size * size * spp


def _agreement(mi: Any, name: str, folder: Path) -> tuple[bool, str]:
    ours = _ours(name, CHECK_SIZE, 256, CHECK_DEPTH)[0]().astype(np.float64)
    scene = mi.load_dict(_mitsuba_scene(mi, name, CHECK_SIZE, folder, CHECK_DEPTH))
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
    print(f"envmap {envmap.__version__}, Mitsuba {mi.__version__}, {platform.machine()}, "
          f"{os.cpu_count()} cores; {SPEED_SIZE}x{SPEED_SIZE}, 1 spp, depth {DEPTH}")  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for name in SCENES:
            print(f"\n{name}")
            run, paths = _ours(name, SPEED_SIZE, 1, DEPTH)
            ours = _best(run)
            print(
                f"  envmap raytrace      {ours * 1e3:8.1f} ms  {paths / ours / 1e6:7.2f} M paths/s"
            )
            fastest = None
            for variant in variants:
                try:
                    mi.set_variant(variant)
                    scene = mi.load_dict(_mitsuba_scene(mi, name, SPEED_SIZE, folder, DEPTH))
                    theirs = _best(lambda scene=scene: _mitsuba_render(mi, scene, 1))
                except Exception as exc:  # a variant that cannot run here (no LLVM)
                    print(f"  mitsuba {variant:<12} unavailable: {exc}")
                    continue
                fastest = theirs if fastest is None else min(fastest, theirs)
                print(f"  mitsuba {variant:<12} {theirs * 1e3:8.1f} ms  "
                      f"{paths / theirs / 1e6:7.2f} M paths/s  envmap is {theirs / ours:5.2f}x")  # fmt: skip
            if fastest is None:
                continue
            mi.set_variant(variants[-1])  # the agreement check needs many samples: the fastest
            agree, line = _agreement(mi, name, folder)
            print(line)
            if agree:
                print(f"  envmap vs Mitsuba's fastest CPU variant: {fastest / ours:.2f}x faster")
            else:
                print(
                    "  the images do not agree within Mitsuba's noise: the speed comparison is void"
                )


if __name__ == "__main__":
    main()
