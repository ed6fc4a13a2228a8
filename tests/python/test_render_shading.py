"""Lighting, texture environment, ray-cone filtering and primary hits against independent oracles:
the OpenGL lighting equation written out in numpy, embreex for hits, a supersampled reference for
the ray-cone mip selection."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh

EYE = np.array([0.3, 0.2, 4.0])
TARGET = np.array([0.0, 0.0, 0.0])
UP = np.array([0.0, 1.0, 0.0])
FOV = 40.0
W, H = 80, 64
TRI = np.array([[-1.6, -1.2, -0.3], [1.7, -1.0, 0.2], [0.1, 1.5, -0.4]])
TRI_NORMALS = np.array([[-0.6, -0.5, 1.0], [0.7, -0.4, 1.0], [0.0, 0.8, 0.6]])
TRI_NORMALS /= np.linalg.norm(TRI_NORMALS, axis=1, keepdims=True)
KD, KS, SHININESS = np.array([0.8, 0.5, 0.3]), np.array([0.6, 0.6, 0.9]), 12.0
LIGHT = envmap.Light(
    position=(2.0, 3.0, 3.0), ambient=(0.1, 0.15, 0.2), diffuse=(0.9, 0.8, 0.7), specular=(1, 1, 1)
)


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _view() -> np.ndarray:
    back = _normalize(EYE - TARGET)
    right = _normalize(np.cross(UP, back))
    m = np.eye(4)
    m[:3, :3] = np.stack([right, np.cross(back, right), back])
    m[:3, 3] = -m[:3, :3] @ EYE
    return m


def _directions(w: int = W, h: int = H) -> np.ndarray:
    v = _view()[:3, :3]
    i, j = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    th = np.tan(np.radians(FOV) / 2)
    x, y = (2 * i / w - 1) * th * w / h, (1 - 2 * j / h) * th
    return _normalize(x[..., None] * v[0] + y[..., None] * v[1] - v[2])


def _barycentrics(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    e1, e2 = TRI[1] - TRI[0], TRI[2] - TRI[0]
    q = np.cross(d, e2)
    det = q @ e1
    s = EYE - TRI[0]
    u, v = (q @ s) / det, (d @ np.cross(s, e1)) / det
    w = np.stack([1 - u - v, u, v], axis=-1)
    return (w > 1e-4).all(axis=-1), w


def _gl_lighting(
    p: np.ndarray, n: np.ndarray, light_pos: np.ndarray, to_viewer: np.ndarray
) -> np.ndarray:
    """OpenGL 1.x: Ka La + Kd Ld max(n.l, 0) + [n.l > 0] Ks Ls max(n.h, 0)^s, h = |l + v|."""
    light = LIGHT
    l_dir = _normalize(light_pos - p)
    ndl = np.sum(n * l_dir, axis=-1, keepdims=True)
    h = _normalize(l_dir + to_viewer)
    ndh = np.maximum(np.sum(n * h, axis=-1, keepdims=True), 0)
    spec = np.where(ndl > 0, ndh**SHININESS, 0) * KS * np.array(light.specular)
    return KD * np.array(light.ambient) + KD * np.array(light.diffuse) * np.maximum(ndl, 0) + spec


def _scene(material: envmap.Phong) -> envmap.Scene:
    # A black map: these check the point light's lighting equation (Phong is lit by the map too).
    scene = envmap.Scene(envmap.LatLongMap(np.zeros((4, 8, 3), np.float32)))
    scene.add_mesh(TRI, [[0, 1, 2]], material, normals=TRI_NORMALS)
    scene.light = LIGHT
    return scene


def _camera(w: int = W, h: int = H) -> envmap.Camera:
    return envmap.Camera.look_at(EYE, TARGET, UP, FOV, w, h)


def _reference_fixed_function() -> tuple[np.ndarray, np.ndarray]:
    """Per-vertex lighting in eye space (non-local viewer, clamped), interpolated."""
    view = _view()
    pe = TRI @ view[:3, :3].T + view[:3, 3]
    ne = TRI_NORMALS @ view[:3, :3].T
    light_eye = view[:3, :3] @ np.array(LIGHT.position) + view[:3, 3]
    vertex = np.clip(_gl_lighting(pe, ne, light_eye, np.array([0.0, 0.0, 1.0])), 0, 1)
    inside, bary = _barycentrics(_directions())
    return inside, bary @ vertex


def _reference_per_pixel() -> tuple[np.ndarray, np.ndarray]:
    """Per-pixel lighting in world space with the true (local) viewer, unclamped."""
    d = _directions()
    inside, bary = _barycentrics(d)
    p = bary @ TRI
    n = _normalize(bary @ TRI_NORMALS)
    return inside, _gl_lighting(p, n, np.array(LIGHT.position), _normalize(EYE - p))


PHONG = {"color": tuple(KD), "specular": tuple(KS), "shininess": SHININESS}


def test_fixed_function_lighting_is_gouraud_of_the_gl_equation() -> None:
    image = envmap.render(_scene(envmap.Phong(**PHONG)), _camera(), mode="fixed-function").image
    inside, reference = _reference_fixed_function()
    err = np.abs(image - reference).max(axis=-1)[inside]
    # float32 lighting of values in [0, 1]; powers up to 12 amplify rounding a little: 1e-5.
    assert err.max() < 1e-5, f"max error {err.max():.3g}"
    # The clamp and the specular highlight are exercised, not just the diffuse ramp.
    assert reference[inside].max() > 0.5


def test_envmap_mode_lights_per_pixel_with_a_local_viewer() -> None:
    image = envmap.render(_scene(envmap.Phong(**PHONG)), _camera(), mode="envmap").image
    inside, reference = _reference_per_pixel()
    err = np.abs(image - reference).max(axis=-1)[inside]
    assert err.max() < 1e-4, f"max error {err.max():.3g}"  # a power of 12 of float32 dot products
    _, gouraud = _reference_fixed_function()
    assert np.abs(reference - gouraud).max(axis=-1)[inside].max() > 0.05  # the modes differ here


TEXEL = np.array([0.2, 0.6, 0.9, 0.25], dtype=np.float32)
BLEND = np.array([1.0, 0.5, 0.0])


@pytest.mark.parametrize("texenv", ["modulate", "decal", "blend"])
@pytest.mark.parametrize("mode", ["fixed-function", "envmap"])
def test_texture_environment_combines_as_opengl(texenv: str, mode: str) -> None:
    # A 1 x 1 RGBA texture reads Ct = TEXEL everywhere (sphere-map texgen, clamped).
    texture = TEXEL.reshape(1, 1, 4)
    material = envmap.Phong(
        **PHONG, texture=texture, texgen="sphere", texenv=texenv, blend_color=tuple(BLEND)
    )
    image = envmap.render(_scene(material), _camera(), mode=mode).image
    inside, cf = _reference_fixed_function() if mode == "fixed-function" else _reference_per_pixel()
    ct, at = TEXEL[:3].astype(np.float64), float(TEXEL[3])
    expected = {
        "modulate": cf * ct,
        "decal": cf * (1 - at) + ct * at,
        "blend": cf * (1 - ct) + BLEND * ct,
    }[texenv]
    err = np.abs(image - expected).max(axis=-1)[inside]
    assert err.max() < 1e-4, f"{texenv}: max error {err.max():.3g}"


def _bumpy_sphere(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    rings, segments = 24, 48
    theta = np.linspace(0, np.pi, rings + 1)
    phi = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    r = 1 + 0.08 * rng.uniform(-1, 1, size=t.shape)
    v = np.stack([r * np.sin(t) * np.sin(p), r * np.cos(t), r * np.sin(t) * np.cos(p)], -1).reshape(
        -1, 3
    )
    idx = []
    for a in range(rings):
        for b in range(segments):
            i0, i1 = a * segments + b, a * segments + (b + 1) % segments
            j0, j1 = i0 + segments, i1 + segments
            idx += [[i0, j0, j1], [i0, j1, i1]]
    return v, np.array(idx)


def test_primary_hits_on_a_mesh_agree_with_embreex(rng: np.random.Generator) -> None:
    vertices, indices = _bumpy_sphere(rng)
    scene = envmap.Scene(envmap.LatLongMap(np.ones((4, 8, 3), np.float32)))
    scene.add_mesh(vertices, indices, envmap.Mirror())
    result = envmap.render(scene, _camera(), aovs=["depth", "object_id"])

    oracle = rtcore_scene.EmbreeScene()
    TriangleMesh(oracle, vertices.astype(np.float32), indices.astype(np.int32))
    d = _directions().reshape(-1, 3).astype(np.float32)
    o = np.broadcast_to(EYE.astype(np.float32), d.shape).copy()
    out = oracle.run(o, d, output=1)
    hit = (out["geomID"] != -1).reshape(H, W)
    ours = result["object_id"] == 0
    # Hit/miss may differ only where a ray grazes the silhouette: allow a handful of pixels.
    assert (hit != ours).sum() <= 3, (hit != ours).sum()
    both = hit & ours
    depth = out["tfar"].reshape(H, W)
    err = np.abs(result["depth"][both] - depth[both])
    assert both.sum() > 1000 and err.max() < 1e-4, f"max depth difference {err.max():.3g}"


def test_trilinear_ray_cones_stop_a_curved_mirror_sparkling(rng: np.random.Generator) -> None:
    # A noisy map seen in a small mirror sphere: each pixel's reflected cone spans many texels.
    noise = rng.uniform(0, 1, size=(256, 512, 3)).astype(np.float32)
    scene = envmap.Scene(envmap.LatLongMap(noise))
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    camera = envmap.Camera.look_at((0, 0, 4), (0, 0, 0), (0, 1, 0), 35.0, 48, 48)
    # The truth, as the pixel's box-filtered average: many samples, each bilinear.
    truth = envmap.render(scene, camera, filter="bilinear", spp=256).image
    ids = envmap.render(scene, camera, aovs=["object_id"])["object_id"]
    # Interior of the sphere: the silhouette band's cones are not modelled as well by anyone.
    inner = ids == 0
    for _ in range(2):
        inner[1:-1, 1:-1] &= inner[:-2, 1:-1] & inner[2:, 1:-1] & inner[1:-1, :-2] & inner[1:-1, 2:]
    errors = {}
    for filt in ("bilinear", "trilinear"):
        image = envmap.render(scene, camera, filter=filt).image
        errors[filt] = float(np.abs(image - truth)[inner].mean())
    print(errors)
    # Trilinear with the ray-cone footprint is far closer to the averaged truth than the
    # point-sampled bilinear lookup, which aliases (sparkles).
    assert errors["trilinear"] < 0.5 * errors["bilinear"], errors


def _bilinear_repeat(texture: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """OpenGL-style lookup: (0, 0) bottom-left, t = 1 the top row, texel centres at +0.5, repeat."""
    h, w = texture.shape[:2]
    x = (uv[..., 0] % 1.0) * w - 0.5
    y = (1 - uv[..., 1] % 1.0) * h - 0.5
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    ax, ay = (x - x0)[..., None], (y - y0)[..., None]

    def tex(i: np.ndarray, j: np.ndarray) -> np.ndarray:
        return texture[j % h, i % w]

    top = tex(x0, y0) * (1 - ax) + tex(x0 + 1, y0) * ax
    bottom = tex(x0, y0 + 1) * (1 - ax) + tex(x0 + 1, y0 + 1) * ax
    return top * (1 - ay) + bottom * ay


@pytest.mark.parametrize("mapping", ["uv", "spherical"])
def test_surface_mapped_texture_on_an_exact_sphere(rng: np.random.Generator, mapping: str) -> None:
    texture = rng.uniform(0, 1, size=(8, 16, 3)).astype(np.float32)
    scene = envmap.Scene(envmap.LatLongMap(np.zeros((4, 8, 3), np.float32)))
    center = np.array([0.2, -0.1, 0.0])
    material = envmap.Phong(texture=texture, mapping=mapping, texenv="decal")
    scene.add_sphere(center, 1.0, material)
    w, h = 64, 64
    result = envmap.render(scene, _camera(w, h), aovs=["uv", "object_id"])

    d = _directions(w, h)
    oc = EYE - center
    b = d @ oc
    disc = b * b - (oc @ oc - 1.0)
    hit = disc > 0.05  # away from the silhouette
    t = -b - np.sqrt(np.maximum(disc, 0))
    q = EYE + t[..., None] * d - center  # object space: the sphere's own frame, unit radius
    if (
        mapping == "uv"
    ):  # geometry/shapes.h make_uv_sphere: (phi / 2 pi, 1 - theta / pi), phi from +z to +x
        u = np.arctan2(q[..., 0], q[..., 2]) % (2 * np.pi) / (2 * np.pi)
        v = 1 - np.arccos(np.clip(q[..., 1], -1, 1)) / np.pi
    else:  # material/texture_mapping.h, full sphere about the object-space ORIGIN, axis +z:
        p = q + center  # (atan2(y, x) / 2 pi, polar angle / pi) of the object-space point
        u = np.arctan2(p[..., 1], p[..., 0]) % (2 * np.pi) / (2 * np.pi)
        v = np.arctan2(np.hypot(p[..., 0], p[..., 1]), p[..., 2]) / np.pi
    uv = np.stack([u, v], axis=-1)
    judged = hit & (np.minimum(u, 1 - u) > 1e-3)  # the u = 0 | 1 seam may land on either side
    assert judged.sum() > 1000 and (result["object_id"][hit] == 0).all()
    err = np.abs(result["uv"] - uv).max(axis=-1)[judged]
    assert err.max() < 1e-5, f"uv: max error {err.max():.3g}"
    # Decal with an RGB texture shows the texture itself, bilinear at (u, v).
    expected = _bilinear_repeat(texture.astype(np.float64), uv)
    err = np.abs(result.image - expected).max(axis=-1)[judged]
    assert err.max() < 1e-4, f"texture: max error {err.max():.3g}"
