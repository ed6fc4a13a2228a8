"""Inside and outside of glass decided as Mitsuba 3 decides it (raytrace_renderer.h): a glass
torus with smooth vertex normals, rendered by envmap's raytrace mode and by Mitsuba 3's path
tracer (``scalar_rgb``, ``dielectric`` BSDF), agrees within Mitsuba's noise.

The torus is coarse (16 x 8 segments, analytic vertex normals), so the shading normal differs
from the facet's by up to ~20 degrees and the side a ray arrives from differs between the two
near every silhouette, and paths that enter twice or leave twice occur. Mitsuba decides by
the shading normal and scales radiance by (n1/n2)^2 at every transmission, which no longer
cancels on such paths; envmap as it was before issue 11 (geometric side, no scale) puts the
block means of this test 5 standard errors (rms) from Mitsuba's, deciding by the shading side
alone 3.7, both 1.2 (noise: 1).

Light trapped by total internal reflection circulates in a torus for many bounces: a path cut
by max_depth reads the map in envmap but ends black in Mitsuba. So envmap runs at its largest
depth (64) and Mitsuba unlimited, with Russian roulette from depth 65 (unbiased). The map is
smooth (linear in the direction), so Mitsuba's half-texel row convention (bench/raytrace.py)
and the filters do not matter.
"""

from __future__ import annotations

from pathlib import Path

import envmap
import mitsuba as mi
import numpy as np

SIZE, BLOCK, IOR, DEPTH = 48, 4, 1.5, 64
EYE, TARGET, UP, FOV = (0.0, 1.6, 2.6), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 45.0


def _torus(
    major: float = 1.0, minor: float = 0.4, nu: int = 16, nv: int = 8
) -> tuple[np.ndarray, ...]:
    """(vertices, unit outward normals, counter-clockwise triangles) of a torus around y."""
    u, v = np.meshgrid(
        np.arange(nu) * 2 * np.pi / nu, np.arange(nv) * 2 * np.pi / nv, indexing="ij"
    )
    normal = np.stack([np.cos(v) * np.sin(u), np.sin(v), np.cos(v) * np.cos(u)], axis=-1)
    centre = np.stack([major * np.sin(u), np.zeros_like(u), major * np.cos(u)], axis=-1)
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")

    def index(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return (a % nu) * nv + (b % nv)

    a, b, c, d = index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)
    triangles = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)]).reshape(-1, 3)
    vertices = (centre + minor * normal).reshape(-1, 3)
    return vertices, normal.reshape(-1, 3), triangles


def _smooth_map(width: int = 256) -> np.ndarray:
    """A lat-long map linear in the direction (docs/conventions.md), 0.3 to 1 per channel."""
    u, v = np.meshgrid(
        (np.arange(width) + 0.5) / width, (np.arange(width // 2) + 0.5) / (width // 2)
    )
    theta, phi = np.pi * v, 2 * np.pi * u
    d = np.stack([np.sin(phi) * np.sin(theta), np.cos(theta), -np.cos(phi) * np.sin(theta)], -1)
    return (0.3 + 0.35 * (1.0 + d)).astype(np.float32)


def _write_ply(path: Path, vertices: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> None:
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\n"
        + "".join(f"property float {c}\n" for c in ("x", "y", "z", "nx", "ny", "nz"))
        + f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    face = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    face["n"], face["v"] = 3, faces
    path.write_bytes(
        header.encode("ascii")
        + np.hstack([vertices, normals]).astype("<f4").tobytes()
        + face.tobytes()
    )


def _mitsuba(
    tmp: Path,
    environment: np.ndarray,
    torus: tuple[np.ndarray, ...],
    spp: int,
    seeds: tuple[int, ...] = (1, 2),
) -> np.ndarray:
    """Independent Mitsuba estimates (len(seeds), SIZE, SIZE, 3): unlimited depth, Russian
    roulette after DEPTH + 1 path segments (DEPTH interactions)."""
    mi.set_variant("scalar_rgb")
    envmap.imwrite(tmp / "map.exr", environment)
    _write_ply(tmp / "torus.ply", *torus)
    scene = mi.load_dict(
        {
            "type": "scene",
            "integrator": {"type": "path", "max_depth": -1, "rr_depth": DEPTH + 1},
            "sensor": {
                "type": "perspective",
                "fov_axis": "y",
                "fov": FOV,
                "to_world": mi.ScalarTransform4f().look_at(origin=EYE, target=TARGET, up=UP),
                "film": {
                    "type": "hdrfilm",
                    "width": SIZE,
                    "height": SIZE,
                    "rfilter": {"type": "box"},
                    "pixel_format": "rgb",
                },
                "sampler": {"type": "independent", "sample_count": spp},
            },
            "environment": {"type": "envmap", "filename": str(tmp / "map.exr")},
            "torus": {
                "type": "ply",
                "filename": str(tmp / "torus.ply"),
                "face_normals": False,
                "bsdf": {"type": "dielectric", "int_ior": IOR, "ext_ior": 1.0},
            },
        }
    )
    return np.stack(
        [np.asarray(mi.render(scene, spp=spp, seed=s), dtype=np.float64)[..., :3] for s in seeds]
    )


def _blocks(image: np.ndarray) -> np.ndarray:
    n = SIZE // BLOCK
    return image.reshape(n, BLOCK, n, BLOCK, 3).mean(axis=(1, 3, 4))  # grey block means


def test_a_glass_torus_agrees_with_mitsuba(tmp_path: Path) -> None:
    torus, environment = _torus(), _smooth_map()
    scene = envmap.Scene(envmap.LatLongMap(environment))
    scene.add_mesh(torus[0], torus[2], envmap.Glass(ior=IOR), normals=torus[1])
    camera = envmap.Camera.look_at(EYE, TARGET, UP, FOV, SIZE, SIZE)
    ours = envmap.render(
        scene,
        camera,
        mode="raytrace",
        spp=16,
        max_depth=DEPTH,
        filter="bilinear",
        aovs=["object_id"],
    )
    assert (ours.aovs["object_id"] >= 0).mean() > 0.3  # the torus fills much of the image
    a, b = _mitsuba(tmp_path, environment, torus, spp=128)
    reference = (a + b) / 2
    # Blocks showing the torus: (A - B) / 2 has the standard deviation of the reference's block
    # means there (the background's is ~0).
    on = _blocks(ours.aovs["object_id"][..., None].repeat(3, -1) >= 0) > 0
    sigma = np.sqrt(np.mean(((_blocks(a) - _blocks(b))[on] / 2) ** 2))
    z = (_blocks(ours.image.astype(np.float64)) - _blocks(reference))[on] / sigma
    rms = float(np.sqrt(np.mean(z**2)))
    print(
        f"{on.sum()} blocks, sigma {sigma:.4f}, rms z {rms:.2f}, largest |z| {np.abs(z).max():.1f}"
    )
    assert rms < 1.8  # pure noise: 1; ours 1.55, the geometric side 5.9
    # No block is more than 2% off (the largest, ~1%, at silhouettes: light trapped by TIR for
    # more than 64 interactions, which Mitsuba follows on and envmap reads the map for).
    relative = np.abs(_blocks(ours.image.astype(np.float64)) - _blocks(reference)) / _blocks(
        reference
    )
    assert relative[on].max() < 0.02
    # And per pixel: the mean difference is Mitsuba's noise, no more.
    noise = np.abs(a - b).mean() / 2
    assert np.abs(ours.image - reference).mean() < 1.5 * noise
