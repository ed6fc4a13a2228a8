"""RoughMirror and RoughGlass (GGX microfacets) through the public API: the white furnace
against the single-scattering albedo integrated in numpy, the rough-glass furnace against
Mitsuba 3's roughdielectric, scene files and save_scene round trips, and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import envmap
import numpy as np
import pytest


def _ggx_albedo_normal_incidence(alpha: float) -> float:
    """int f cos d omega of a GGX conductor with F = 1 seen along its normal (height-correlated
    Smith; Lambda(o) = 0 at normal view), by the midpoint rule in theta_i."""
    n = 400_000
    theta = (np.arange(n) + 0.5) * (np.pi / 2) / n
    cos_i = np.cos(theta)
    a2 = alpha * alpha
    cos_h2 = (1.0 + cos_i) / 2.0  # h bisects the normal and i
    d = a2 / (np.pi * (cos_h2 * (a2 - 1.0) + 1.0) ** 2)
    tan2_i = (1.0 - cos_i**2) / cos_i**2
    g2 = 1.0 / (1.0 + 0.5 * (np.sqrt(1.0 + a2 * tan2_i) - 1.0))
    integrand = d * g2 / 4.0 * np.sin(theta)  # D G2 / (4 cos_o cos_i) * cos_i, cos_o = 1
    return float(integrand.sum() * (np.pi / 2) / n * 2 * np.pi)


def _normal_view() -> envmap.Camera:
    # A 0.02-degree view of the top of the unit sphere: every ray within 2e-4 rad of the normal.
    return envmap.Camera.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0), 0.02, 4, 4)


@pytest.mark.parametrize("alpha", [0.25, 0.5, 1.0])
def test_rough_mirror_white_furnace_is_the_numpy_albedo(alpha: float) -> None:
    scene = envmap.Scene(np.ones((2, 4, 3), np.float32))
    scene.add_sphere((0, 0, 0), 1.0, envmap.RoughMirror(alpha))
    r = envmap.render(scene, _normal_view(), mode="raytrace", spp=4096)
    expected = _ggx_albedo_normal_incidence(alpha)
    print(f"alpha {alpha}: rendered {r.image.mean():.5f}, numpy {expected:.5f}")
    assert abs(r.image.mean() - expected) < 1e-3


def _mitsuba_furnace(bsdf: dict, spp: int) -> float:
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    scene = mi.load_dict(
        {
            "type": "scene",
            "integrator": {"type": "path", "max_depth": 17},
            "emitter": {"type": "constant", "radiance": {"type": "rgb", "value": 1.0}},
            "sphere": {"type": "sphere", "bsdf": bsdf},
            "sensor": {
                "type": "perspective",
                "fov": 0.02,
                "to_world": mi.ScalarTransform4f().look_at(
                    origin=[0, 0, 5], target=[0, 0, 0], up=[0, 1, 0]
                ),
                "film": {"type": "hdrfilm", "width": 1, "height": 1, "rfilter": {"type": "box"}},
                "sampler": {"type": "independent", "sample_count": spp},
            },
        }
    )
    return float(np.asarray(mi.render(scene)).mean())


@pytest.mark.parametrize("alpha", [0.2, 0.6])
def test_rough_glass_white_furnace_matches_mitsuba(alpha: float) -> None:
    # Mitsuba scales radiance by 1/eta^2 entering and eta^2 leaving; for a closed sphere that is 1.
    theirs = _mitsuba_furnace(
        {
            "type": "roughdielectric",
            "distribution": "ggx",
            "alpha": alpha,
            "int_ior": 1.5,
            "ext_ior": 1.0,
        },
        40000,
    )
    scene = envmap.Scene(np.ones((2, 4, 3), np.float32))
    scene.add_sphere((0, 0, 0), 1.0, envmap.RoughGlass(1.5, alpha))
    r = envmap.render(scene, _normal_view(), mode="raytrace", spp=2500, max_depth=16)
    ours = float(r.image.mean())
    print(f"alpha {alpha}: ours {ours:.4f}, Mitsuba {theirs:.4f}")
    assert ours <= 1.0 + 2e-3  # energy is never created
    # Per-sample std is below 0.5: the two means' standard errors are below 3e-3 together.
    assert abs(ours - theirs) < 0.012


def test_rough_mirror_furnace_matches_mitsuba_roughconductor() -> None:
    theirs = _mitsuba_furnace(
        {"type": "roughconductor", "distribution": "ggx", "alpha": 0.6, "material": "none"}, 40000
    )
    print(f"Mitsuba {theirs:.4f}, numpy {_ggx_albedo_normal_incidence(0.6):.4f}")
    assert abs(theirs - _ggx_albedo_normal_incidence(0.6)) < 0.01


def test_alpha_zero_is_mirror_and_glass_exactly() -> None:
    env = envmap.LatLongMap(envmap.environments.axes(64))
    camera = envmap.Camera.look_at((0, 0.4, 3.2), (0, 0, 0), (0, 1, 0), 40.0, 16, 16)
    for smooth, rough in [
        (envmap.Mirror(tint=0.8), envmap.RoughMirror(0.0, tint=0.8)),
        (envmap.Glass(ior=1.4), envmap.RoughGlass(1.4, 0.0)),
    ]:
        images = []
        for material in (smooth, rough):
            scene = envmap.Scene(env)
            scene.add_sphere((0, 0, 0), 1.0, material)
            images.append(envmap.render(scene, camera, mode="raytrace").image)
        np.testing.assert_array_equal(images[0], images[1])


def test_scene_file_and_save_scene_round_trip(tmp_path: Path) -> None:
    doc = {
        "environment": {"builtin": "axes", "width": 32},
        "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fov_y": 40, "width": 8, "height": 8},
        "objects": [
            {
                "type": "sphere",
                "radius": 1,
                "material": {
                    "type": "roughmirror",
                    "alpha": 0.3,
                    "eta": [0.2, 0.9, 1.1],
                    "k": [3.9, 2.4, 2.2],
                },
            },
            {
                "type": "sphere",
                "center": [2.5, 0, 0],
                "radius": 1,
                "material": {"type": "roughglass", "ior": 1.33, "alpha": 0.1, "tint": [0.9, 1, 1]},
            },
            {
                "type": "sphere",
                "center": [-2.5, 0, 0],
                "radius": 1,
                "material": {"type": "roughmirror"},
            },
        ],
    }
    scene, camera, _ = envmap.load_scene(doc)
    gold = scene.material(0)
    assert isinstance(gold, envmap.RoughMirror)
    assert gold.alpha == pytest.approx(0.3)
    assert gold.eta == pytest.approx((0.2, 0.9, 1.1))
    assert gold.k == pytest.approx((3.9, 2.4, 2.2))
    glass = scene.material(1)
    assert isinstance(glass, envmap.RoughGlass)
    assert (glass.ior, glass.alpha) == pytest.approx((1.33, 0.1))
    assert scene.material(2).eta is None and scene.material(2).alpha == pytest.approx(0.1)
    out = tmp_path / "rough.json"
    envmap.save_scene(out, scene, camera, mode="raytrace")
    written = json.loads(out.read_text())
    kinds = [o["material"]["type"] for o in written["objects"]]
    assert kinds == ["roughmirror", "roughglass", "roughmirror"]
    assert "eta" not in written["objects"][2]["material"]
    again, _, _ = envmap.load_scene(out)
    assert again.material(0).k == pytest.approx((3.9, 2.4, 2.2))


@pytest.mark.parametrize(
    ("material", "message"),
    [
        ({"type": "roughmirror", "alpha": -0.1}, "alpha"),
        ({"type": "roughmirror", "k": [1, 1, 1]}, 'needs "eta"'),
        ({"type": "roughmirror", "eta": [0, 1, 1]}, "eta"),
        ({"type": "roughglass", "ior": 0}, "ior"),
        ({"type": "roughglass", "roughness": 0.2}, "roughness"),
    ],
)
def test_bad_rough_materials_name_the_field(material: dict, message: str) -> None:
    doc = {
        "environment": {"builtin": "axes", "width": 16},
        "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fov_y": 40, "width": 8, "height": 8},
        "objects": [{"type": "sphere", "radius": 1, "material": material}],
    }
    with pytest.raises(envmap.InvalidInputError, match=message):
        envmap.load_scene(doc)


def test_python_constructors_check_their_arguments() -> None:
    with pytest.raises(envmap.InvalidInputError, match="alpha"):
        envmap.RoughMirror(float("nan"))
    with pytest.raises(envmap.InvalidInputError, match="needs eta"):
        envmap.RoughMirror(0.2, k=1.0)
    with pytest.raises(envmap.InvalidInputError, match="ior"):
        envmap.RoughGlass(-1.0, 0.2)
    assert "alpha=0.2" in repr(envmap.RoughGlass(1.5, 0.2))


def test_cli_renders_rough_scene_files_as_a_pure_function_of_the_seed(tmp_path: Path) -> None:
    from envmap.cli import main

    doc = {
        "environment": {"builtin": "sky", "width": 64},
        "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fov_y": 40, "width": 16, "height": 16},
        "objects": [
            {"type": "sphere", "radius": 1, "material": {"type": "roughglass", "alpha": 0.3}}
        ],
        "render": {"mode": "raytrace", "spp": 4},
    }
    path = tmp_path / "rough.json"
    path.write_text(json.dumps(doc))
    images = []
    for seed, name in ((1, "a.exr"), (1, "b.exr"), (2, "c.exr")):
        assert main(["render", str(path), "-o", str(tmp_path / name), "--seed", str(seed)]) == 0
        images.append(envmap.imread(tmp_path / name))
    np.testing.assert_array_equal(images[0], images[1])
    assert not np.array_equal(images[0], images[2])
    scene, camera, options = envmap.load_scene(path)
    np.testing.assert_array_equal(
        images[0][..., :3], envmap.render(scene, camera, **{**options, "seed": 1}).image
    )
