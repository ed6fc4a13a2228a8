"""Probes: parallax-corrected lookup directions against numpy closed forms, validation, and the
envmap mode reading a probe."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from ggx_reference import cube_texels
from helpers import sky_latlong


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _unit(rng: np.random.Generator, n: int) -> np.ndarray:
    return _normalize(rng.normal(size=(n, 3)))


def test_box_lookup_is_direction_to_exit_point(rng: np.random.Generator) -> None:
    lo, hi, at = np.array([-2.0, -1, -3]), np.array([3.0, 2, 1]), np.array([0.5, 0.25, -1])
    probe = envmap.Probe(sky_latlong(), at, parallax="box", proxy=(tuple(lo), tuple(hi)))
    p = lo + (hi - lo) * rng.uniform(size=(2000, 3))
    d = _unit(rng, 2000)
    # Lagarde & Zanuttini: the exit distance is the smallest of the three slab exits.
    t = np.min((np.where(d > 0, hi, lo) - p) / d, axis=-1)
    exit_point = p + t[:, None] * d
    keep = np.linalg.norm(exit_point - at, axis=-1) > 0.5
    got = _normalize(probe.lookup_direction(p, d).astype(np.float64))
    want = _normalize(exit_point - at)
    # float32 arithmetic on coordinates ~3 with exit points >= 0.5 away: ~1e-6.
    err = np.linalg.norm(got - want, axis=-1)[keep].max()
    assert err < 1e-5, err
    # Outside the box: uncorrected.
    assert np.allclose(probe.lookup_direction((10, 0, 0), (0, 1, 0)), (0, 1, 0))


def test_sphere_lookup_is_direction_to_exit_point(rng: np.random.Generator) -> None:
    c, r, at = np.array([1.0, -0.5, 2]), 3.0, np.array([1.5, 0, 2.5])
    probe = envmap.Probe(sky_latlong(), tuple(at), parallax="sphere", proxy=(tuple(c), r))
    p = c + 0.99 * r * _unit(rng, 2000) * rng.uniform(size=(2000, 1)) ** (1 / 3)
    d = _unit(rng, 2000)
    pc = p - c
    b = np.sum(pc * d, axis=-1)
    t = -b + np.sqrt(b * b - (np.sum(pc * pc, axis=-1) - r * r))
    exit_point = p + t[:, None] * d
    keep = np.linalg.norm(exit_point - at, axis=-1) > 0.5
    got = _normalize(probe.lookup_direction(p, d).astype(np.float64))
    err = np.linalg.norm(got - _normalize(exit_point - at), axis=-1)[keep].max()
    assert err < 1e-5, err
    assert np.allclose(probe.lookup_direction((20, 0, 0), (0, 0, 1)), (0, 0, 1))
    none = envmap.Probe(sky_latlong(), (0, 0, 0))
    assert np.allclose(none.lookup_direction(p, d), d, atol=1e-7)
    assert probe.parallax == "sphere" and probe.proxy[1] == pytest.approx(3.0)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"parallax": "cube"}, "parallax"),
        ({"parallax": "box"}, "proxy"),
        ({"parallax": "box", "proxy": ((0, 0, 0), (1, 0, 1))}, "proxy"),
        ({"parallax": "box", "proxy": ((0, 0, 0), (1, np.nan, 1))}, "proxy max"),
        ({"parallax": "sphere", "proxy": ((0, 0, 0), 0.0)}, "proxy"),
        ({"parallax": "sphere", "proxy": ((0, 0, 0), -1)}, "proxy"),
        ({"parallax": "none", "proxy": ((0, 0, 0), 1)}, "proxy"),
    ],
)
def test_bad_probe_raises_naming_field(kwargs: dict, field: str) -> None:
    with pytest.raises(envmap.InvalidInputError, match=field):
        envmap.Probe(sky_latlong(), (0, 0, 0), **kwargs)


def test_bad_at_and_map() -> None:
    with pytest.raises(envmap.InvalidInputError, match="at"):
        envmap.Probe(sky_latlong(), (np.nan, 0, 0))
    with pytest.raises(envmap.InvalidInputError, match="cubemap"):
        envmap.Probe(np.zeros((6, 4, 4, 3)), (0, 0, 0))


def test_envmap_mode_reads_the_probe() -> None:
    scene = envmap.Scene(sky_latlong())
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    camera = envmap.Camera.look_at((0, 0.3, 4), (0, 0, 0), fov_y=40, width=32, height=32)
    plain = envmap.render(scene, camera, filter="nearest", aovs=("object_id",))
    # The scene's own map as a probe without parallax: bit-identical.
    same = envmap.render(
        scene, camera, filter="nearest", probe=envmap.Probe(scene.environment, (0, 5, 0))
    ).image
    assert np.array_equal(same, plain.image)
    # A uniform probe: object pixels read it, the background still shows the scene's map.
    grey = envmap.LatLongMap(np.full((4, 8, 3), 0.5, dtype=np.float32))
    image = envmap.render(
        scene, camera, filter="nearest", probe=envmap.Probe(grey, (0, 5, 0))
    ).image
    obj = plain["object_id"] >= 0
    assert np.all(image[obj] == 0.5)
    assert np.array_equal(image[~obj], plain.image[~obj])
    with pytest.raises(envmap.InvalidInputError, match="probe"):
        envmap.render(scene, camera, probe="box")  # type: ignore[arg-type]
    with pytest.raises(envmap.InvalidInputError, match="probe"):
        envmap.render(scene, camera, mode="raytrace", probe=envmap.Probe(grey, (0, 5, 0)))


def _gradient_cube(size: int = 16) -> envmap.CubeMap:
    """A cube map whose radiance varies smoothly with direction (1 + 0.5 x + 0.3 y + 0.2 z),
    so a lookup read in another direction reads another value."""
    d, _ = cube_texels(size)
    value = 1 + 0.5 * d[..., 0] + 0.3 * d[..., 1] + 0.2 * d[..., 2]
    return envmap.CubeMap(np.repeat(value[..., None], 3, -1).astype(np.float32))


def test_rough_lobes_read_the_probe_prefiltered_at_the_corrected_direction() -> None:
    # A rough mirror sphere seen head-on through one pixel: n.v = 1, R = +z from (0, 0, 1).
    # With a box probe captured at `at`, the lookup direction is the box exit point minus `at`
    # (Lagarde & Zanuttini), computed here by hand, and the split sum reads the probe's
    # prefiltered map there: prefilter_ggx with the renderer's settings (6 levels, 256 samples;
    # a 16^2 cube is prefiltered as it is) times the DFG albedo at (n.v = 1, alpha).
    alpha, at, box = 0.5, np.array([0.5, 0.2, 0.0]), ((-3.0, -3.0, -3.0), (3.0, 3.0, 3.0))
    probe_map = _gradient_cube()
    scene = envmap.Scene(np.ones((4, 8, 3), np.float32))
    scene.add_sphere((0, 0, 0), 1.0, envmap.RoughMirror(alpha))
    camera = envmap.Camera.look_at((0, 0, 6), (0, 0, 0), (0, 1, 0), 0.02, 1, 1)
    probe = envmap.Probe(probe_map, at, "box", box)
    pixel = envmap.render(scene, camera, mode="envmap", probe=probe).image[0, 0]

    corrected = np.array([0.0, 0.0, 3.0]) - at  # exit of (0, 0, 1) + t (0, 0, 1) from the box
    prefiltered = probe_map.prefilter_ggx(levels=6, samples=256)
    weight = float(envmap.dfg(1.0, alpha).sum())
    expected = prefiltered.lookup(corrected[None], alpha)[0] * weight
    np.testing.assert_allclose(pixel, expected, rtol=2e-4)
    # The correction matters here: the uncorrected direction reads a value 10x farther away.
    uncorrected = prefiltered.lookup(np.array([[0.0, 0.0, 1.0]]), alpha)[0] * weight
    assert np.abs(uncorrected - expected).max() > 10 * np.abs(pixel - expected).max() + 1e-3
    # And without a probe the scene's map (constant 1) is read: the DFG albedo itself.
    plain = envmap.render(scene, camera, mode="envmap").image[0, 0]
    np.testing.assert_allclose(plain, weight, rtol=2e-3)
