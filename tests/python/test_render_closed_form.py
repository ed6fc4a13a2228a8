"""Renders against closed forms written independently in numpy (float64).

Camera rays from the formula of issue 3, ray-sphere intersection, normals, reflection,
Snell's law, the exact Fresnel equations, the lat-long lookup of docs/conventions.md and the
OpenGL sphere-map texgen are all re-derived here; none of envmap's code computes a reference.
"""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from helpers import latlong_nearest, look_at_directions

W = H = 256
EYE = np.array([0.0, 0.0, 4.0])
TARGET = np.array([0.0, 0.0, 0.0])
UP = np.array([0.0, 1.0, 0.0])
FOV = 40.0
CENTER = np.array([0.1, -0.05, 0.0])
RADIUS = 1.0
MAP_W, MAP_H = 64, 32


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _frame() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    back = _normalize(EYE - TARGET)
    right = _normalize(np.cross(UP, back))
    return right, np.cross(back, right), back


def _primary_directions(w: int = W, h: int = H) -> np.ndarray:
    return look_at_directions(EYE, TARGET, FOV, w, h, UP)


def _sphere_hits(d: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(hit mask, t, cos of incidence) of the unit rays d from EYE against the sphere."""
    oc = EYE - CENTER
    b = d @ oc
    disc = b * b - (oc @ oc - RADIUS**2)
    hit = disc > 0
    t = -b - np.sqrt(np.where(hit, disc, 0.0))
    n = _normalize(EYE + t[..., None] * d - CENTER)
    cos_i = -np.sum(n * d, axis=-1)
    return hit, t, cos_i


@pytest.fixture
def latlong(rng: np.random.Generator) -> tuple[np.ndarray, envmap.LatLongMap]:
    image = rng.uniform(0.0, 1.0, size=(MAP_H, MAP_W, 3)).astype(np.float32)
    return image.astype(np.float64), envmap.LatLongMap(image)


def _camera() -> envmap.Camera:
    return envmap.Camera.look_at(EYE, TARGET, UP, FOV, W, H)


# Pixels judged: not on the silhouette (cos of incidence >= 0.1, where float32 hit points are
# well conditioned) and with every lookup at least 0.01 texel from a texel edge (float32
# directions are good to ~1e-6 rad, i.e. ~1e-5 texel here, so a nearest lookup that close to
# an edge may legitimately fall either way). The reference is then exact up to float32
# rounding of values in [0, 1]: 1e-4.
EDGE_MARGIN = 0.01
COS_MARGIN = 0.1
TOLERANCE = 1e-4


def _assert_close(image: np.ndarray, reference: np.ndarray, judged: np.ndarray, what: str) -> None:
    diff = np.abs(image - reference).max(axis=-1)
    worst = np.unravel_index(np.argmax(np.where(judged, diff, 0)), diff.shape)
    assert diff[judged].max() <= TOLERANCE, (
        f"{what}: max |render - numpy| = {diff[judged].max():.3g} at pixel {worst[::-1]}: "
        f"render {image[worst]} vs numpy {reference[worst]}"
    )


def test_mirror_sphere_and_background_match_closed_form(latlong) -> None:
    texels, env = latlong
    scene = envmap.Scene(env)
    scene.add_sphere(CENTER, RADIUS, envmap.Mirror(tint=(1.0, 0.75, 0.5)))
    image = envmap.render(scene, _camera(), filter="nearest").image
    assert image.shape == (H, W, 3) and image.dtype == np.float32

    d = _primary_directions()
    hit, t, cos_i = _sphere_hits(d)
    n = _normalize(EYE + t[..., None] * d - CENTER)
    r = d - 2 * np.sum(n * d, axis=-1, keepdims=True) * n
    reflected, edge_r = latlong_nearest(texels, r)
    background, edge_b = latlong_nearest(texels, d)
    reference = np.where(hit[..., None], reflected * [1.0, 0.75, 0.5], background)
    edge = np.where(hit, edge_r, edge_b)
    judged = (edge >= EDGE_MARGIN) & (~hit | (cos_i >= COS_MARGIN))
    # The silhouette band (grazing rays, and misses passing within that band) is not judged.
    judged &= hit | (np.abs(np.linalg.norm(np.cross(d, EYE - CENTER), axis=-1) - RADIUS) > 0.02)
    assert judged[hit].mean() > 0.9 and judged[~hit].mean() > 0.9, "too many pixels excluded"
    _assert_close(image, reference, judged & hit, "mirror")
    _assert_close(image, reference, judged & ~hit, "background")


@pytest.mark.parametrize("ior", [1.5, 2.417])
def test_glass_sphere_matches_single_interface_closed_form(latlong, ior: float) -> None:
    texels, env = latlong
    tint = np.array([0.9, 1.0, 0.8])
    scene = envmap.Scene(env)
    scene.add_sphere(CENTER, RADIUS, envmap.Glass(ior=ior, tint=tuple(tint)))
    image = envmap.render(scene, _camera(), filter="nearest").image

    d = _primary_directions()
    hit, t, cos_i = _sphere_hits(d)
    n = _normalize(EYE + t[..., None] * d - CENTER)
    r = d - 2 * np.sum(n * d, axis=-1, keepdims=True) * n
    eta, n1, n2 = 1.0 / ior, 1.0, ior
    k = 1 - eta**2 * (1 - cos_i**2)  # > 0 always when entering a denser medium
    cos_t = np.sqrt(k)
    transmitted = eta * d + (eta * cos_i - cos_t)[..., None] * n
    rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t)
    rp = (n1 * cos_t - n2 * cos_i) / (n1 * cos_t + n2 * cos_i)
    f = 0.5 * (rs**2 + rp**2)
    lr, edge_r = latlong_nearest(texels, r)
    lt, edge_t = latlong_nearest(texels, transmitted)
    reference = f[..., None] * lr + (1 - f)[..., None] * tint * lt
    judged = hit & (cos_i >= COS_MARGIN) & (np.minimum(edge_r, edge_t) >= EDGE_MARGIN)
    assert judged[hit].mean() > 0.85, "too many pixels excluded"
    _assert_close(image, reference, judged, f"glass ior {ior}")


# ---- fixed-function: per-vertex texgen interpolated, against per-pixel envmap mode ----

TRI = np.array([[-1.6, -1.2, -0.3], [1.7, -1.0, 0.2], [0.1, 1.5, -0.4]])
# Strongly different vertex normals: the triangle stands for a coarse piece of a curved surface.
TRI_NORMALS = _normalize(np.array([[-0.6, -0.5, 1.0], [0.7, -0.4, 1.0], [0.0, 0.8, 0.6]]))


def _triangle_scene(env: envmap.LatLongMap) -> envmap.Scene:
    scene = envmap.Scene(env)
    texture = np.linspace(0, 1, 16 * 16 * 3, dtype=np.float32).reshape(16, 16, 3)
    material = envmap.Phong(color=(1, 1, 1), texture=texture, texgen="sphere")
    scene.add_mesh(TRI, [[0, 1, 2]], material, normals=TRI_NORMALS)
    return scene


def _barycentrics(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Möller-Trumbore: (inside mask, barycentric weights (w0, w1, w2)) of rays from EYE."""
    e1, e2 = TRI[1] - TRI[0], TRI[2] - TRI[0]
    q = np.cross(d, e2)
    det = q @ e1
    s = EYE - TRI[0]
    u = (q @ s) / det
    rq = np.cross(s, e1)
    v = (d @ rq) / det
    w = np.stack([1 - u - v, u, v], axis=-1)
    return (w > 1e-4).all(axis=-1), w


def _eye_from_world() -> np.ndarray:
    right, true_up, back = _frame()
    m = np.eye(4)
    m[:3, :3] = np.stack([right, true_up, back])
    m[:3, 3] = -m[:3, :3] @ EYE
    return m


def _sphere_map_st(eye_position: np.ndarray, eye_normal: np.ndarray) -> np.ndarray:
    """GL_SPHERE_MAP (s, t): u = unit eye -> point, r = u - 2 n (n.u), m = 2 |r + (0,0,1)|."""
    u = _normalize(eye_position)
    r = u - 2 * np.sum(eye_normal * u, axis=-1, keepdims=True) * eye_normal
    m = 2 * np.sqrt(r[..., 0] ** 2 + r[..., 1] ** 2 + (r[..., 2] + 1) ** 2)
    return np.stack([r[..., 0] / m + 0.5, r[..., 1] / m + 0.5], axis=-1)


def test_fixed_function_interpolates_vertex_texgen_and_envmap_mode_does_not(latlong) -> None:
    _, env = latlong
    scene = _triangle_scene(env)
    w, h = 96, 96
    camera = envmap.Camera.look_at(EYE, TARGET, UP, FOV, w, h)
    fixed = envmap.render(scene, camera, mode="fixed-function", aovs=["uv"])
    per_pixel = envmap.render(scene, camera, mode="envmap", aovs=["uv"])

    view = _eye_from_world()
    eye_vertices = TRI @ view[:3, :3].T + view[:3, 3]
    eye_normals = TRI_NORMALS @ view[:3, :3].T
    vertex_st = _sphere_map_st(eye_vertices, eye_normals)  # (3, 2)
    d = _primary_directions(w, h)
    inside, bary = _barycentrics(d)
    assert inside.mean() > 0.3
    interpolated = bary @ vertex_st
    # float32 texgen and barycentrics of values in [0, 1]: 1e-5.
    err = np.abs(fixed["uv"] - interpolated).max(axis=-1)[inside]
    assert err.max() < 1e-5, (
        f"fixed-function uv vs barycentric interpolation: max error {err.max():.3g}"
    )

    # Per pixel, envmap mode evaluates the texgen at the hit with the interpolated normal.
    points = np.einsum("...k,kc->...c", bary, eye_vertices)
    normals = _normalize(np.einsum("...k,kc->...c", bary, eye_normals))
    exact = _sphere_map_st(points, normals)
    err = np.abs(per_pixel["uv"] - exact).max(axis=-1)[inside]
    assert err.max() < 1e-5, f"envmap-mode uv vs per-pixel sphere map: max error {err.max():.3g}"

    # The report's point: interpolating the texgen across a large triangle is not the
    # per-pixel sphere map. With these normals the two differ by a good part of the texture.
    gap = np.abs(per_pixel["uv"] - fixed["uv"]).max(axis=-1)[inside]
    print(f"per-vertex vs per-pixel (s, t): max {gap.max():.4f}, mean {gap.mean():.4f}")
    assert gap.max() > 0.05 and gap.mean() > 0.01, (gap.max(), gap.mean())
    # ... and so do the images (the texture is a ramp, so different (s, t) read different colours).
    image_gap = np.abs(per_pixel.image - fixed.image).max(axis=-1)[inside]
    assert image_gap.mean() > 0.005, image_gap.mean()
