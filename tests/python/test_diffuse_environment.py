"""Diffuse and Phong surfaces lit by the environment (issues 12 and 13): the white furnace in
every mode, a sphere under one bright texel against a numpy quadrature of the clamped cosine
(raytrace within Monte Carlo noise, envmap within SH9's truncation bound for a point source),
and bit-identical raytrace output for 1 and 2 threads."""

from __future__ import annotations

import envmap
import numpy as np
import pytest

ALBEDO = np.array([0.3, 0.5, 0.8], np.float32)
BLACK = envmap.Light(ambient=(0, 0, 0), diffuse=(0, 0, 0), specular=(0, 0, 0))


def _camera(size: int = 24) -> envmap.Camera:
    return envmap.Camera.look_at((0, 0, 4), (0, 0, 0), (0, 1, 0), 33.0, size, size)


def _sphere_scene(env: np.ndarray, material: object) -> envmap.Scene:
    scene = envmap.Scene(env)
    scene.add_sphere((0, 0, 0), 1.0, material)
    scene.light = BLACK
    return scene


def _object_pixels(result: envmap.RenderResult) -> np.ndarray:
    """Pixels whose centre and 8 neighbours' centres hit the object: with spp > 1 a silhouette
    pixel's samples also see the background."""
    hit = np.pad(np.isfinite(result.aovs["depth"]), 1)
    inner = np.ones_like(hit[1:-1, 1:-1])
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            inner &= hit[1 + dy : hit.shape[0] - 1 + dy, 1 + dx : hit.shape[1] - 1 + dx]
    return inner


@pytest.mark.parametrize("mode", ["envmap", "fixed-function"])
@pytest.mark.parametrize("material", [envmap.Diffuse(tuple(ALBEDO)), envmap.Phong(tuple(ALBEDO))])
def test_white_furnace_sh_modes(mode: str, material: object) -> None:
    radiance = np.array([0.7, 1.3, 2.0], np.float32)
    scene = _sphere_scene(np.ones((8, 16, 3), np.float32) * radiance, material)
    r = envmap.render(scene, _camera(), mode=mode, aovs=["depth"])
    hit = _object_pixels(r)
    assert hit.sum() > 80
    np.testing.assert_allclose(
        r.image[hit], np.broadcast_to(ALBEDO * radiance, r.image[hit].shape), rtol=1e-5
    )


@pytest.mark.parametrize("max_depth", [1, 8])
def test_white_furnace_raytrace(max_depth: int) -> None:
    radiance = np.array([0.7, 1.3, 2.0], np.float32)
    scene = _sphere_scene(np.ones((8, 16, 3), np.float32) * radiance, envmap.Diffuse(tuple(ALBEDO)))
    r = envmap.render(
        scene, _camera(), mode="raytrace", spp=64, max_depth=max_depth, aovs=["depth"]
    )
    hit = _object_pixels(r)
    pixels = r.image[hit] / (ALBEDO * radiance)
    # The mean of ~450 pixels x 64 samples, each estimate ~ 1 with a spread well below 1.
    stderr = pixels.std(axis=0) / np.sqrt(pixels.shape[0])
    print("furnace ratio", pixels.mean(axis=0), "stderr", stderr)
    assert np.all(np.abs(pixels.mean(axis=0) - 1.0) < 4 * stderr + 1e-4)
    assert np.all(np.abs(pixels - 1.0) < 0.5)


# One bright texel in a black lat-long map, read with filter="nearest" so the radiance is
# piecewise constant over texels (the quadrature below integrates exactly that).
H, W = 16, 32
TEXEL = (5, 9)  # (row, column)
BRIGHT = 40.0


def _texel_map() -> np.ndarray:
    env = np.zeros((H, W, 3), np.float32)
    env[TEXEL] = BRIGHT
    return env


def _texel_directions(sub: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """World directions and solid angles of a sub x sub grid over the bright texel, from the
    conventions' lat-long mapping: u = column / W, v = row / H, theta = v pi from +y,
    phi = 2 pi u, d = (sin(phi) sin(theta), cos(theta), -cos(phi) sin(theta))."""
    row, col = TEXEL
    v0, v1 = row / H, (row + 1) / H
    u0, u1 = col / W, (col + 1) / W
    t = (np.arange(sub) + 0.5) / sub
    theta_edges = np.pi * (v0 + (v1 - v0) * np.arange(sub + 1) / sub)
    theta = np.pi * (v0 + (v1 - v0) * t)
    phi = 2 * np.pi * (u0 + (u1 - u0) * t)
    omega_row = (np.cos(theta_edges[:-1]) - np.cos(theta_edges[1:])) * 2 * np.pi * (u1 - u0) / sub
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    d = np.stack([np.sin(ph) * np.sin(th), np.cos(th), -np.cos(ph) * np.sin(th)], -1).reshape(-1, 3)
    omega = np.repeat(omega_row, sub)
    return d, omega


def _exact_radiance(normals: np.ndarray) -> np.ndarray:
    d, omega = _texel_directions()
    irradiance = BRIGHT * (np.maximum(normals @ d.T, 0.0) * omega).sum(-1)
    return irradiance[..., None] / np.pi * ALBEDO


def test_one_texel_raytrace_matches_quadrature() -> None:
    scene = _sphere_scene(_texel_map(), envmap.Diffuse(tuple(ALBEDO)))
    r = envmap.render(
        scene,
        _camera(),
        mode="raytrace",
        filter="nearest",
        spp=1024,
        max_depth=1,
        aovs=["depth", "normal"],
    )
    hit = _object_pixels(r)
    expected = _exact_radiance(r.aovs["normal"][hit].astype(np.float64))
    got = r.image[hit]
    lit = expected[:, 0] > 1e-3
    assert lit.sum() > 50 and (~lit).sum() > 50  # both sides of the terminator are seen
    scale = expected.max()
    err = np.abs(got - expected) / scale
    print("raytrace one texel: max err", err.max(), "mean err", err.mean())
    assert err.mean() < 5e-3
    assert err.max() < 5e-2
    # The mean over the lit pixels is unbiased: it agrees to a few standard errors of the mean.
    assert abs(got[lit].sum() / expected[lit].sum() - 1.0) < 1e-2


def _sh9_truncation_bound() -> float:
    """max over t = n.w of |sum_{l<=2} A_l (2l+1)/(4 pi) P_l(t) - max(0, t)|: the SH9 irradiance
    error per unit of L * solid angle of a point source (Ramamoorthi & Hanrahan 2001)."""
    t = np.linspace(-1, 1, 200_001)
    a = [np.pi, 2 * np.pi / 3, np.pi / 4]
    p = [np.ones_like(t), t, 0.5 * (3 * t * t - 1)]
    approx = sum(a[ell] * (2 * ell + 1) / (4 * np.pi) * p[ell] for ell in range(3))
    return float(np.abs(approx - np.maximum(t, 0.0)).max())


@pytest.mark.parametrize("mode", ["envmap", "fixed-function"])
def test_one_texel_sh_within_truncation_bound(mode: str) -> None:
    scene = _sphere_scene(_texel_map(), envmap.Diffuse(tuple(ALBEDO)))
    r = envmap.render(scene, _camera(), mode=mode, filter="nearest", aovs=["depth", "normal"])
    hit = _object_pixels(r)
    normals = r.aovs["normal"][hit].astype(np.float64)
    expected = _exact_radiance(normals)
    _, omega = _texel_directions()
    # E per unit L Omega is off by at most the bound (+5%: the texel is not a point); radiance = / pi.
    bound = 1.05 * _sh9_truncation_bound() * BRIGHT * omega.sum() / np.pi * ALBEDO
    err = np.abs(r.image[hit] - expected)
    print(mode, "SH9 error max", err.max(axis=0), "bound", bound)
    # fixed-function interpolates per vertex: the tessellation's error is added (a few %).
    slack = 1.0 if mode == "envmap" else 1.5
    assert np.all(err <= slack * bound + 1e-5)
    assert err.max() > 0.1 * bound.max()  # the truncation is visible: the check is not vacuous


def test_raytrace_diffuse_bit_identical_for_thread_counts() -> None:
    scene = envmap.Scene(_texel_map() + 0.1)
    scene.add_sphere((0, 0, 0), 1.0, envmap.Diffuse(tuple(ALBEDO)))
    scene.add_sphere((1.5, 0, 0), 0.6, envmap.Phong((0.6, 0.6, 0.2), specular=(0.5, 0.5, 0.5)))
    images = [
        envmap.render(scene, _camera(16), mode="raytrace", spp=16, threads=t, seed=3).image
        for t in (1, 2)
    ]
    assert np.array_equal(images[0], images[1])
    assert np.all(np.isfinite(images[0]))


def test_irradiance_label_rule() -> None:
    lit = _sphere_scene(np.full((8, 16, 3), 0.5, np.float32), envmap.Diffuse(tuple(ALBEDO)))
    black = _sphere_scene(np.zeros((8, 16, 3), np.float32), envmap.Diffuse(tuple(ALBEDO)))
    for scene, label in ((lit, envmap.Label.IRRADIANCE), (black, envmap.Label.AGREE)):
        r = envmap.render(scene, _camera(16), mode="raytrace", aovs=["depth", "label", "flags"])
        hit = np.isfinite(r.aovs["depth"])
        assert np.all(r.aovs["label"][hit] == int(label))
        assert np.all(r.aovs["label"][~hit] == int(envmap.Label.BACKGROUND))
        assert np.all(
            r.aovs["flags"][hit] == (label.bit if label == envmap.Label.IRRADIANCE else 0)
        )


def test_mirror_seeing_a_diffuse_object_is_inter_only() -> None:
    # The diffuse sphere's own (continued) environment paths add no events to the mirror's pixel:
    # INTER, and no DEPTH even when those paths are cut by max_depth.
    scene = envmap.Scene(np.full((8, 16, 3), 0.5, np.float32))
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    scene.add_sphere((0, 0, 3.0), 1.0, envmap.Diffuse(tuple(ALBEDO)))
    camera = envmap.Camera.look_at((0, 0, 1.5), (0, 0, 0), (0, 1, 0), 10.0, 8, 8)
    r = envmap.render(scene, camera, mode="raytrace", max_depth=2, aovs=["label", "flags"])
    assert np.all(r.aovs["label"] == int(envmap.Label.INTER))
    assert np.all(r.aovs["flags"] == envmap.Label.INTER.bit)
