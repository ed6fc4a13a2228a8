"""The split sum in envmap mode (docs/glossy.md, "Split sum in envmap mode"): RoughMirror under a
constant environment shows the white-furnace albedo (the numpy integral of test_rough_materials.py
at normal view, the independent float64 DFG integral of test_dfg.py at every view angle);
RoughGlass shows its documented reflection + transmission weights; against the ray tracer's
converged image under a smooth sky the error is small for small alpha and grows with alpha and
toward grazing view."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from test_dfg import reference_dfg
from test_rough_materials import _ggx_albedo_normal_incidence, _normal_view

EYE = np.array([0.0, 0.0, 3.5])


def _sphere_view(size: int = 24) -> envmap.Camera:
    return envmap.Camera.look_at(tuple(EYE), (0, 0, 0), (0, 1, 0), 36.0, size, size)


def _n_dot_v(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The hit mask and n.v per pixel of the unit sphere at the origin (hit point = normal)."""
    hit = np.isfinite(normal).all(-1) & (np.abs(normal).sum(-1) > 0.5)
    v = EYE - normal
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    return hit, (normal * v).sum(-1)


def _render(material, env, camera, mode: str, **kw) -> envmap.RenderResult:
    scene = envmap.Scene(env)
    scene.add_sphere((0, 0, 0), 1.0, material)
    return envmap.render(scene, camera, mode=mode, **kw)


@pytest.mark.parametrize("alpha", [0.25, 0.5, 1.0])
def test_constant_map_gives_the_white_furnace_albedo(alpha: float) -> None:
    constant = np.full((2, 4, 3), 0.8, np.float32)
    normal_view = _render(envmap.RoughMirror(alpha), constant, _normal_view(), "envmap")
    expected = _ggx_albedo_normal_incidence(alpha)
    assert abs(normal_view.image.mean() / 0.8 - expected) < 2e-3
    r = _render(envmap.RoughMirror(alpha), constant, _sphere_view(), "envmap", aovs=("normal",))
    hit, mu = _n_dot_v(r["normal"])
    ys, xs = np.nonzero(hit & (mu > 0.05))
    for k in np.linspace(0, len(ys) - 1, 12).astype(int):
        y, x = ys[k], xs[k]
        albedo = reference_dfg(float(mu[y, x]), alpha).sum()
        assert abs(r.image[y, x].mean() / 0.8 - albedo) < 3e-3, (mu[y, x], r.image[y, x], albedo)


def test_conductor_and_glass_weights() -> None:
    constant = np.ones((2, 4, 3), np.float32)
    eta, k = np.array([0.2, 0.9, 1.1]), np.array([3.9, 2.4, 2.2])
    alpha = 0.4
    mirror = envmap.RoughMirror(alpha, eta=tuple(eta), k=tuple(k))
    r = _render(mirror, constant, _sphere_view(), "envmap", aovs=("normal",))
    hit, mu = _n_dot_v(r["normal"])
    f0 = ((eta - 1) ** 2 + k**2) / (
        (eta + 1) ** 2 + k**2
    )  # the conductor Fresnel at normal incidence
    sb = envmap.dfg(np.maximum(mu[hit], 0.01), alpha)
    expected = f0 * sb[:, :1] + sb[:, 1:]
    np.testing.assert_allclose(r.image[hit], expected, atol=2e-3)
    glass = _render(
        envmap.RoughGlass(1.5, alpha), constant, _sphere_view(), "envmap", aovs=("normal",)
    )
    sb = envmap.dfg(np.maximum(mu[hit], 0.01), alpha)
    reflected = 0.04 * sb[:, 0] + sb[:, 1]
    transmitted = 1 - envmap.fresnel(mu[hit], 1.0, 1.5)
    np.testing.assert_allclose(glass.image[hit].mean(-1), reflected + transmitted, atol=2e-3)


def _sky() -> envmap.LatLongMap:
    h, w = 64, 128
    theta = (np.arange(h) + 0.5) / h * np.pi
    phi = (np.arange(w) + 0.5) / w * 2 * np.pi
    d = np.stack(
        np.broadcast_arrays(
            np.sin(phi) * np.sin(theta)[:, None],
            np.cos(theta)[:, None],
            -np.cos(phi) * np.sin(theta)[:, None],
        ),
        -1,
    )
    sun = np.array([0.3, 0.8, 0.52]) / np.linalg.norm([0.3, 0.8, 0.52])
    glow = 4 * np.exp(8 * (d @ sun - 1))
    sky = np.array([0.2, 0.3, 0.5]) * (0.5 + np.maximum(d[..., 1:2], 0))
    return envmap.LatLongMap((sky + glow[..., None] * [1.0, 0.9, 0.7]).astype(np.float32))


BANDS = [(0.7, 1.01), (0.3, 0.7), (0.0, 0.3)]  # n.v: facing, oblique, grazing


def split_sum_errors(alpha: float, size: int = 32, spp: int = 512) -> list[float]:
    """Mean relative error |envmap - raytrace| / raytrace of a RoughMirror sphere per n.v band."""
    env, camera = _sky(), _sphere_view(size)
    e = _render(envmap.RoughMirror(alpha), env, camera, "envmap", aovs=("normal",))
    r = _render(envmap.RoughMirror(alpha), env, camera, "raytrace", spp=spp)
    hit, mu = _n_dot_v(e["normal"])
    err = np.abs(e.image - r.image).mean(-1) / np.maximum(r.image.mean(-1), 1e-3)
    return [float(err[hit & (mu >= lo) & (mu < hi)].mean()) for lo, hi in BANDS]


def test_error_against_raytrace_grows_with_alpha_and_grazing_view() -> None:
    errors = {alpha: split_sum_errors(alpha) for alpha in (0.05, 0.3, 0.7)}
    print(errors)
    assert max(errors[0.05]) < 0.06
    for band in range(3):
        assert errors[0.05][band] < errors[0.3][band] < errors[0.7][band] + 0.01
    assert errors[0.3][0] < errors[0.3][2] and errors[0.7][0] < errors[0.7][2]
