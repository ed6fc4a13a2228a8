"""Probe capture: with nothing local it is the environment's own cube conversion; in a room its
face centres show the walls' closed-form Diffuse shading; determinism; bad input."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from helpers import sky_latlong


def test_empty_scene_capture_equals_to_cube() -> None:
    # A source coarser than the capture everywhere (lat-long texel angles
    # (2 pi/32 pi/16 sin theta)^(1/2) >= 0.061 even at the poles, capture texels <= 2/32), so
    # to_cube reads one trilinear sub-texel per texel at the texel's angular size -- capture's
    # primary cone. Same directions, same lookups: equal to float rounding (1e-5).
    env = sky_latlong(32)
    reference = env.to_cube(32).data
    scene = envmap.Scene(env)
    cube = envmap.capture(scene, (0.1, 0.2, -0.3), 32, filter="trilinear")
    assert cube.data.shape == (6, 32, 32, 3)
    err = (np.abs(cube.data - reference) / (1 + np.abs(reference))).max()
    assert err < 1e-5, f"largest relative difference from to_cube: {err}"
    # Objects are invisible to a probe by default.
    scene.add_sphere((0.1, 0.2, -0.3), 0.5, envmap.Mirror())
    again = envmap.capture(scene, (0.1, 0.2, -0.3), 32, filter="trilinear")
    assert np.array_equal(again.data, cube.data)


def test_room_face_centres_show_diffuse_walls() -> None:
    lo, hi, at = np.array([-2.0, -1, -3]), np.array([2.0, 3, 1]), np.array([0.0, 1, -1])
    color = np.array([0.7, 0.5, 0.3])
    light_pos = np.array([1.0, 2.5, 0.5])
    ambient, diffuse = np.array([0.1, 0.2, 0.15]), np.array([0.9, 0.8, 1.0])
    # The point light's lighting equation alone: a black map and one interaction (Diffuse is
    # lit by the environment and inter-reflects; with max_depth 1 its path reads the black map).
    scene = envmap.Scene(np.zeros((8, 16, 3), np.float32))
    scene.add_box(tuple(lo), tuple(hi), envmap.Diffuse(tuple(color)), role="environment")
    scene.light = envmap.Light(
        position=tuple(light_pos), ambient=tuple(ambient), diffuse=tuple(diffuse)
    )
    n = 9  # odd: the centre texel looks along the face axis exactly
    cube = envmap.capture(scene, tuple(at), n, max_depth=1)
    # Face axes of the OpenGL table (+X -X +Y -Y +Z -Z), written out.
    axes = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    for face, axis in enumerate(axes):
        t = np.min([(np.where(axis > 0, hi, lo)[a] - at[a]) / axis[a] for a in range(3) if axis[a]])
        p = at + t * axis
        to_light = light_pos - p
        lambert = max(np.dot(-axis, to_light / np.linalg.norm(to_light)), 0.0)
        expected = color * (ambient + diffuse * lambert)
        # Float shading of one point: 1e-5.
        np.testing.assert_allclose(cube.data[face, n // 2, n // 2], expected, atol=1e-5)


def test_capture_sees_objects_when_asked() -> None:
    scene = envmap.Scene(sky_latlong(64))
    scene.add_box((-3, -3, -3), (3, 3, 3), envmap.Emissive((0.25, 0.5, 0.75)), role="environment")
    scene.add_sphere((1.5, 0, 0), 0.5, envmap.Mirror(0.5))
    hidden = envmap.capture(scene, (0, 0, 0), 5)
    seen = envmap.capture(scene, (0, 0, 0), 5, exclude_objects=False)
    # +X centre texel: the wall behind the sphere, or the sphere reflecting the -X wall at half.
    np.testing.assert_allclose(hidden.data[0, 2, 2], (0.25, 0.5, 0.75), rtol=1e-6)
    np.testing.assert_allclose(seen.data[0, 2, 2], (0.125, 0.25, 0.375), rtol=1e-6)


def test_deterministic_across_threads() -> None:
    scene = envmap.Scene(sky_latlong(64))
    scene.add_box((-3, -1, -3), (3, 3, 3), envmap.Diffuse(), role="environment")
    scene.add_sphere((1, 0, 0), 0.5, envmap.Glass())
    a = envmap.capture(scene, (0, 0.5, 0), 12, exclude_objects=False, threads=1, spp=2)
    b = envmap.capture(scene, (0, 0.5, 0), 12, exclude_objects=False, threads=2, spp=2)
    assert np.array_equal(a.data, b.data)


def test_progress_reaches_one() -> None:
    seen: list[float] = []
    envmap.capture(envmap.Scene(sky_latlong(64)), (0, 0, 0), 16, progress=seen.append)
    assert seen and seen[-1] == 1.0 and all(0.0 <= f <= 1.0 for f in seen)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"at": (np.nan, 0, 0)}, "at"),
        ({"at": (0, 0)}, "at"),
        ({"size": 0}, "size"),
        ({"size": 8193}, "size"),
        ({"size": 4.0}, "size"),
        ({"max_depth": 0}, "max_depth"),
        ({"max_depth": 65}, "max_depth"),
        ({"filter": "cubic"}, "filter"),
    ],
)
def test_bad_input_names_the_field(kwargs: dict, field: str) -> None:
    args = {"at": (0, 0, 0), "size": 4} | kwargs
    with pytest.raises(envmap.InvalidInputError, match=field):
        envmap.capture(envmap.Scene(sky_latlong(64)), **args)
