"""The raytrace mode from Python: energy conservation (white furnace), agreement with the envmap
mode where environment mapping is exact, path labels on a closed-form geometry, determinism and
bad input."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from helpers import sky_latlong

Label = {name: code for code, name in enumerate(envmap.probe.LABELS)}


def _uniform_latlong(value: float = 1.0) -> envmap.LatLongMap:
    return envmap.LatLongMap(np.full((8, 16, 3), value, dtype=np.float32))


@pytest.mark.parametrize("shape", ["sphere", "torus", "teapot"])
@pytest.mark.parametrize("material", [envmap.Mirror(), envmap.Glass(1.5)])
def test_white_furnace_renders_one(shape: str, material: object) -> None:
    scene = envmap.Scene(_uniform_latlong(1.0))
    if shape == "sphere":
        scene.add_sphere((0, 0, 0), 1.0, material)
    elif shape == "torus":
        scene.add_torus(1.0, 0.4, material)
    else:
        scene.add_teapot(material, level=6)
    camera = envmap.Camera.look_at((0.4, 2.0, 5.0), (0, 0.5, 0), fov_y=40, width=48, height=48)
    result = envmap.render(scene, camera, mode="raytrace", max_depth=8, aovs=("object_id",))
    on = result["object_id"] >= 0
    assert on.sum() > 200  # the object is in view
    # Every branch ends reading radiance 1 weighted by F and 1 - F (tints 1), and the glass's
    # radiance scales (n1/n2)^2 cancel on a path that leaves what it entered: only float
    # rounding separates the sum from 1.
    err = np.abs(result.image - 1.0).max(axis=-1)
    if shape == "teapot" and isinstance(material, envmap.Glass):
        # The teapot's spout, handle and lid end inside its body (docs/architecture.md): a path
        # may enter glass twice and leave once, keeping a factor 1 / ior^2 (as in Mitsuba).
        # Elsewhere the furnace holds exactly, and those paths are few.
        assert np.mean(err[on] < 1e-4) > 2 / 3
        assert abs(float(result.image[on].mean()) - 1.0) < 5e-3
        return
    assert err.max() < 1e-4, f"max |pixel - 1| = {err.max()}"


@pytest.mark.parametrize("filter", ["nearest", "bilinear", "trilinear", "area"])
def test_convex_mirror_sphere_agrees_with_envmap_mode(filter: str) -> None:
    scene = envmap.Scene(sky_latlong())
    scene.add_sphere((0.1, -0.1, 0), 1.0, envmap.Mirror((0.9, 1.0, 0.8)))
    camera = envmap.Camera.look_at((0, 0.4, 4), (0, 0, 0), fov_y=45, width=40, height=32)
    envmap_image = envmap.render(scene, camera, mode="envmap", filter=filter).image
    rt = envmap.render(
        scene, camera, mode="raytrace", filter=filter, aovs=("label", "flags", "object_id")
    )
    obj = rt["object_id"] >= 0
    assert obj.sum() > 150
    # Same primary rays, reflected directions, cones and lookups: equal to float rounding.
    np.testing.assert_allclose(rt.image, envmap_image, rtol=1e-6, atol=1e-6)
    assert np.all(rt["label"][obj] == Label["agree"])
    assert np.all(rt["label"][~obj] == Label["background"])
    assert np.all(rt["flags"] == 0)


def test_glass_sphere_labels_refraction_and_flags_it() -> None:
    # Every ray entering a glass sphere meets its far side (a second interface): the dominant
    # branch is the transmitted one wherever 1 - F > F, i.e. away from grazing incidence.
    # A sphere never totally reflects inside (the exit angle equals the entry refraction angle).
    eye = np.array([0.0, 0.0, 5.0])
    scene = envmap.Scene(sky_latlong())
    scene.add_sphere((0, 0, 0), 1.0, envmap.Glass(1.5))
    camera = envmap.Camera.look_at(tuple(eye), (0, 0, 0), fov_y=30, width=40, height=40)
    rt = envmap.render(
        scene, camera, mode="raytrace", aovs=("label", "flags", "normal", "position", "object_id")
    )
    obj = rt["object_id"] >= 0
    view = rt["position"] - eye
    view /= np.linalg.norm(view, axis=-1, keepdims=True)
    cos_i = np.abs(np.sum(rt["normal"] * view, axis=-1))
    # cos_i > 0.3: F < 0.2, transmission dominates.
    inner = obj & (cos_i > 0.3)
    assert inner.sum() > 300
    assert np.all(rt["label"][inner] == Label["refraction"])
    refraction_bit = 1 << Label["refraction"]
    assert np.all((rt["flags"][obj].astype(np.int64) & refraction_bit) != 0)
    assert np.all((rt["flags"][obj].astype(np.int64) & (1 << Label["tir"])) == 0)


def test_glass_absorption_on_axis_matches_closed_form() -> None:
    # Normal incidence on a unit glass sphere in a uniform map of radiance 1: each interface
    # reflects F = ((n - 1)/(n + 1))^2, each internal pass (length 2) transmits e^-2a, and
    # light leaves at both interfaces after each pass: F + (1 - F)^2 e^-2a / (1 - F e^-2a).
    # Branches cut at weight < 1e-3 read the map unattenuated; here they start below 4e-5.
    ior, absorption = 1.5, np.array([0.1, 0.05, 0.0])
    scene = envmap.Scene(_uniform_latlong(1.0))
    scene.add_sphere((0, 0, 0), 1.0, envmap.Glass(ior, absorption=tuple(absorption)))
    camera = envmap.Camera.look_at((0, 0, 6), (0, 0, 0), fov_y=30, width=33, height=33)
    image = envmap.render(scene, camera, mode="raytrace").image
    f = ((ior - 1) / (ior + 1)) ** 2
    e = np.exp(-2 * absorption)
    expected = f + (1 - f) ** 2 * e / (1 - f * e)
    np.testing.assert_allclose(image[16, 16], expected, atol=1e-4)
    assert envmap.Glass(1.5, absorption=0.2).absorption == pytest.approx((0.2, 0.2, 0.2))
    with pytest.raises(envmap.InvalidInputError, match="absorption"):
        envmap.Glass(1.5, absorption=-1.0)


def test_deterministic_across_threads() -> None:
    scene = envmap.Scene(sky_latlong())
    scene.add_teapot(envmap.Glass(1.5, (1.0, 0.9, 0.8)), level=4)
    scene.add_sphere((1.8, 0.5, 0), 0.6, envmap.Mirror())
    scene.add_box((-5, -1, -5), (5, 5, 5), envmap.Diffuse(), role="environment")
    camera = envmap.Camera.look_at((0, 2, 4), (0, 0.5, 0), fov_y=50, width=32, height=24)
    a = envmap.render(scene, camera, mode="raytrace", threads=1, spp=2, aovs=("label", "flags"))
    b = envmap.render(scene, camera, mode="raytrace", threads=2, spp=2, aovs=("label", "flags"))
    assert np.array_equal(a.image, b.image)
    assert np.array_equal(a["label"], b["label"])
    assert np.array_equal(a["flags"], b["flags"])


def test_bad_input_names_the_field() -> None:
    scene = envmap.Scene(sky_latlong())
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    camera = envmap.Camera.look_at((0, 0, 4), (0, 0, 0), width=8, height=8)
    for depth in (0, 65):
        with pytest.raises(envmap.InvalidInputError, match="max_depth"):
            envmap.render(scene, camera, mode="raytrace", max_depth=depth)
    with pytest.raises(envmap.InvalidInputError, match="max_depth"):
        envmap.render(scene, camera, mode="raytrace", max_depth=2.5)  # type: ignore[arg-type]
    with pytest.raises(envmap.InvalidInputError, match="label"):
        envmap.render(scene, camera, mode="envmap", aovs=("label",))
    with pytest.raises(envmap.InvalidInputError, match="render mode"):
        envmap.render(scene, camera, mode="raytraced")
