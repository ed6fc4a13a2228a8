"""envmap.to_mitsuba / export_mitsuba / ``envmap export --to mitsuba`` against Mitsuba 3 itself.

Mitsuba (``scalar_rgb``) renders the exported scenes and must agree with envmap's raytrace mode
within its own Monte Carlo noise, estimated from two renders of independent seeds A and B:
noise = mean |A - B| / 2, and envmap must be within 1.5 x that of (A + B) / 2 (an unbiased
renderer lands near 1 x; every agreement has a control, a deliberately wrong scene, that must
fail the same criterion, so the test can fail). The background test holds the camera (fov axis,
handedness, a non-square film) and the environment's orientation, to_world and scale against
Mitsuba pixel by pixel; the XML file and the dict render the same image."""

from __future__ import annotations

import json
import os
from pathlib import Path

import envmap
import mitsuba as mi
import numpy as np
import pytest
from envmap.cli import main
from envmap.mitsuba_export import MitsubaExportWarning, mitsuba_max_depth
from envmap.mitsuba_plugins import Plugin, scene_plugins

ROOT = Path(__file__).resolve().parents[2]
SIZE = 64


@pytest.fixture(autouse=True, scope="module")
def _scalar_rgb() -> None:
    mi.set_variant("scalar_rgb")


def _sky() -> envmap.LatLongMap:
    # a dimmer sun than the default: its reflection is the noisiest part of Mitsuba's image
    return envmap.LatLongMap(envmap.environments.sky(256, sun_intensity=5.0))


def _camera(width: int = SIZE, height: int = SIZE) -> envmap.Camera:
    return envmap.Camera.look_at(
        eye=(0, 0.8, 4.5), target=(0, 0, 0), up=(0, 1, 0), fov_y=38, width=width, height=height
    )


def _renders(document: dict, spp: int, seeds: tuple[int, ...] = (1, 2)) -> list[np.ndarray]:
    scene = mi.load_dict(document)
    return [np.asarray(mi.render(scene, spp=spp, seed=s), dtype=np.float64)[..., :3] for s in seeds]


def _mismatch(ours: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """(mean |ours - (A + B)/2|, Mitsuba's noise mean |A - B| / 2), both relative to the mean."""
    reference = (a + b) / 2
    scale = reference.mean()
    return (
        float(np.abs(ours - reference).mean() / scale),
        float(np.abs(a - b).mean() / 2 / scale),
    )


def _ours(
    scene: envmap.Scene, camera: envmap.Camera, options: envmap.RenderOptions, seed: int = 0
) -> np.ndarray:
    return envmap.render(scene, camera, options, spp=64, seed=seed).image.astype(np.float64)


def _scene(material: object, kind: str) -> envmap.Scene:
    scene = envmap.Scene(_sky())
    if kind == "sphere":
        scene.add_sphere((0, 0, 0), 1.2, material)
    else:  # a mesh: a closed torus of smooth vertex normals, tilted to show its hole; rays
        # enter and leave it several times and reflect inside
        scene.add_torus(1.1, 0.45, material, transform=envmap.transform.rotate(60, (1, 0, 0)))
    return scene


COPPER = ((0.2, 0.92, 1.1), (3.9, 2.45, 2.14))  # eta, k (RGB)

# (name, material, wrong material of the control, shape, max_depth, Mitsuba spp)
CASES = [
    # max_depth 1: one interaction, then the map; Mitsuba needs 2 segments (mitsuba_max_depth)
    ("mirror sphere", envmap.Mirror(), envmap.Mirror(tint=0.9), "sphere", 1, 64),
    ("glass sphere", envmap.Glass(1.5), envmap.Glass(1.33), "sphere", 16, 256),
    ("tinted glass sphere", envmap.Glass(1.5, tint=(0.5, 0.8, 1.0)), envmap.Glass(1.5, tint=0.5),
     "sphere", 16, 256),
    ("absorbing glass sphere", envmap.Glass(1.5, absorption=(0.8, 0.3, 0.0)), envmap.Glass(1.5),
     "sphere", 16, 256),
    ("glass mesh", envmap.Glass(1.5), envmap.Glass(1.45), "torus", 16, 256),
    ("emissive sphere", envmap.Emissive((2.0, 1.0, 0.5)), envmap.Emissive((2.0, 1.0, 0.4)),
     "sphere", 8, 16),
    # GGX: alpha is Mitsuba's alpha (the controls: alpha read as a roughness, alpha = r^2; the
    # complex index's channels reversed; the tint applied at both interfaces, unsquared)
    ("rough mirror sphere", envmap.RoughMirror(0.2), envmap.RoughMirror(0.2**0.5), "sphere", 8, 64),
    ("rough conductor sphere", envmap.RoughMirror(0.2, eta=COPPER[0], k=COPPER[1]),
     envmap.RoughMirror(0.2, eta=COPPER[0][::-1], k=COPPER[1][::-1]), "sphere", 8, 64),
    ("rough glass sphere", envmap.RoughGlass(1.5, 0.15), envmap.RoughGlass(1.5, 0.15**0.5),
     "sphere", 16, 128),
    ("tinted rough glass sphere", envmap.RoughGlass(1.5, 0.15, tint=(0.5, 0.8, 1.0)),
     envmap.RoughGlass(1.5, 0.15, tint=(0.25, 0.64, 1.0)), "sphere", 16, 128),
]  # fmt: skip


@pytest.mark.parametrize(("material", "wrong", "kind", "depth", "spp"),
                         [c[1:] for c in CASES], ids=[c[0] for c in CASES])  # fmt: skip
def test_mitsuba_agrees_with_raytrace_mode(
    material: object, wrong: object, kind: str, depth: int, spp: int
) -> None:
    options = envmap.RenderOptions(mode="raytrace", max_depth=depth)
    camera = _camera()
    a, b = _renders(envmap.to_mitsuba(_scene(material, kind), camera, options), spp)
    # Ours is Monte Carlo too (pixel positions; every rough bounce): the mean of two seeds,
    # whose own noise adds to Mitsuba's in quadrature (independent errors)
    ours_a, ours_b = (_ours(_scene(material, kind), camera, options, seed) for seed in (1, 2))
    diff, noise = _mismatch((ours_a + ours_b) / 2, a, b)
    noise = float(np.hypot(noise, _mismatch(ours_a, ours_a, ours_b)[1]))
    assert diff <= 1.5 * noise, f"envmap differs by {diff:.4f}, the noise is {noise:.4f}"
    wrong_a, wrong_b = (_ours(_scene(wrong, kind), camera, options, seed) for seed in (1, 2))
    control, _ = _mismatch((wrong_a + wrong_b) / 2, a, b)
    assert control > 1.5 * noise, f"the control differs by only {control:.4f} ({noise:.4f})"


def _bsdf_tree(material: object) -> tuple:
    """The exported BSDF of a sphere of `material`, as nested (type, parameters) tuples."""

    def tree(node: Plugin) -> tuple:
        return node.type, {
            k: tree(v) if isinstance(v, Plugin) else v for k, v in node.params.items()
        }

    root, _ = scene_plugins(_scene(material, "sphere"), _camera(8, 8), {"mode": "raytrace"})
    return tree(root.params["object0"].params["bsdf"])


def test_rough_materials_of_alpha_zero_export_as_smooth() -> None:
    """At alpha 0 our renderers take Mirror's / Glass's code path (bit for bit,
    test_rough_materials.py); Mitsuba's GGX of alpha 0 is degenerate, so they export as those."""
    assert _bsdf_tree(envmap.RoughMirror(0.0, tint=0.8)) == _bsdf_tree(envmap.Mirror(tint=0.8))
    assert _bsdf_tree(envmap.RoughGlass(1.4, 0.0, tint=0.7)) == _bsdf_tree(
        envmap.Glass(1.4, tint=0.7)
    )
    # the comparison can tell them apart
    assert _bsdf_tree(envmap.RoughGlass(1.4, 0.1))[0] == "roughdielectric"


def test_depth_counts_segments() -> None:
    assert mitsuba_max_depth(1) == 2
    document = envmap.to_mitsuba(
        _scene(envmap.Mirror(), "sphere"), _camera(8, 8), {"mode": "raytrace", "max_depth": 5}
    )
    assert document["integrator"]["max_depth"] == 6
    assert document["integrator"]["rr_depth"] >= 6  # no Russian roulette: the depth is exact
    # The control: Mitsuba given our count unchanged (1) shows the mirror sphere black.
    scene, camera = _scene(envmap.Mirror(), "sphere"), _camera(16, 16)
    options = envmap.RenderOptions(mode="raytrace", max_depth=1)
    document = envmap.to_mitsuba(scene, camera, options)
    document["integrator"] = {"type": "path", "max_depth": 1}
    (unshifted,) = _renders(document, 4, seeds=(1,))
    ours = _ours(scene, camera, options)
    assert np.abs(unshifted - ours).mean() > 0.3 * ours.mean()


def _axes_scene(to_world: object) -> envmap.Scene:
    axes = envmap.LatLongMap(envmap.environments.axes(256), to_world=to_world, scale=2.0)
    scene = envmap.Scene(axes)
    scene.add_sphere((0, 0, 10), 0.1, envmap.Mirror())  # behind the camera: only background
    return scene


def test_background_camera_and_environment_orientation() -> None:
    """Camera handedness, fov axis (a 3:2 film), and the map's orientation, to_world and scale."""
    rotation = [{"rotate": [70, 1, 2, 0.5]}]
    scene, camera = _axes_scene(rotation), _camera(48, 32)
    options = envmap.RenderOptions(mode="raytrace", spp=16)
    (theirs,) = _renders(envmap.to_mitsuba(scene, camera, options), 64, seeds=(1,))
    ours = _ours(scene, camera, options)
    scale = theirs.mean()
    diff = np.abs(ours - theirs).mean() / scale
    assert diff < 0.02, diff
    unrotated = _ours(_axes_scene(None), camera, options)
    for wrong in (np.fliplr(ours), np.flipud(ours), unrotated, ours / 2):
        assert np.abs(wrong - theirs).mean() / scale > 5 * diff


def test_other_layouts_are_resampled_to_latlong() -> None:
    cube = _sky().to_cube(64).transformed(to_world=[{"rotate": [40, 0, 1, 0]}])
    scene = envmap.Scene(cube)
    scene.add_sphere((0, 0, 0), 1.2, envmap.Mirror())
    camera, options = _camera(32, 32), envmap.RenderOptions(mode="raytrace")
    with pytest.warns(MitsubaExportWarning, match="cube environment map resampled"):
        document = envmap.to_mitsuba(scene, camera, options)
    a, b = _renders(document, 64)
    diff, noise = _mismatch(_ours(scene, camera, options), a, b)
    assert diff <= 1.5 * noise + 0.005, (diff, noise)


def _mixed_scene() -> envmap.Scene:
    sky = _sky().transformed(to_world=[{"rotate": [30, 0, 1, 0]}], scale=1.5)
    scene = envmap.Scene(sky)
    scene.add_sphere((-1.2, 0, 0), 0.8, envmap.Mirror(tint=(0.9, 0.8, 0.7)))
    scene.add_sphere((0, 1.2, -1), 0.4, envmap.Emissive((3.0, 2.0, 1.0)))  # an area emitter
    scene.add_sphere((0.3, -0.2, 1.2), 0.3, envmap.Glass(1.4, absorption=(1, 0.5, 0)))  # a medium
    scene.add_teapot(envmap.Glass(1.5), level=4,
                     transform=envmap.transform.translate((0.8, -0.8, 0)) @ envmap.transform.scale((0.5, 0.5, 0.5)))  # fmt: skip
    scene.add_sphere((1.3, 0.6, 0), 0.4, envmap.RoughMirror(0.3, eta=COPPER[0], k=COPPER[1]))
    scene.add_sphere((-0.4, -0.9, 0.8), 0.3, envmap.RoughGlass(1.5, 0.2, tint=(0.9, 1, 0.8)))
    return scene


def test_xml_file_and_dict_render_the_same_image(tmp_path: Path) -> None:
    """Every kind of plugin the export writes (twosided conductor and roughconductor with eta
    and k, dielectric and roughdielectric, area emitter, interior medium with volpath, ply,
    sphere, transformed envmap) reads back identically."""
    scene, camera = _mixed_scene(), _camera(32, 24)
    options = envmap.RenderOptions(mode="raytrace", spp=4, seed=3)
    paths = envmap.export_mitsuba(tmp_path / "mixed.xml", scene, camera, options)
    assert [p.name for p in paths] == ["mixed.xml", "mixed.environment.exr", "mixed.object3.ply"]
    from_file = np.asarray(mi.render(mi.load_file(str(paths[0]))))
    from_dict = np.asarray(mi.render(mi.load_dict(envmap.to_mitsuba(scene, camera, options))))
    assert from_file.shape == (24, 32, 3) and from_file.mean() > 0.1
    np.testing.assert_array_equal(from_file, from_dict)
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]


def test_what_has_no_equivalent_is_listed_in_one_warning() -> None:
    scene = envmap.Scene(_sky())
    texture = np.ones((4, 4, 3), np.float32)
    scene.add_sphere((0, 0, 0), 1, envmap.Phong(specular=0.5, texture=texture, texenv="decal"))
    scene.add_plane((4, 4), envmap.Diffuse(), role="environment")
    options = envmap.RenderOptions(mode="fixed-function", filter="trilinear", aovs=["depth"])
    with pytest.warns(MitsubaExportWarning) as caught:
        document = envmap.to_mitsuba(scene, _camera(8, 8), options)
    assert len(caught) == 1
    message = str(caught[0].message)
    for part in ('mode "fixed-function"', "texenv decal", "roughplastic", 'role="environment"',
                 "trilinear", "AOVs", "fixed-function Light"):  # fmt: skip
        assert part in message, (part, message)
    assert document["object0"] is not None


# ---- the command line ----


def _scene_file(folder: Path) -> Path:
    document = json.loads((ROOT / "examples" / "glass_sphere.json").read_text())
    path = folder / "glass.json"
    path.write_text(json.dumps(document))
    return path


def test_cli_export_writes_a_scene_mitsuba_loads(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    out = tmp_path / "out" / "scene.xml"
    out.parent.mkdir()
    argv = ["export", str(ROOT / "examples" / "glass_sphere.json"), "--to", "mitsuba",
            "-o", str(out), "--width", "16", "--height", "12", "--max-depth", "3"]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out.split()
    assert printed[0] == str(out) and all(Path(p).exists() for p in printed)
    loaded = mi.load_file(str(out))
    assert np.asarray(mi.render(loaded, spp=1)).shape == (12, 16, 3)
    assert '<integer name="max_depth" value="4"/>' in out.read_text()


def _error(argv: list[str], capsys: pytest.CaptureFixture) -> str:
    try:
        status = main(argv)
    except SystemExit as exit_:
        status = exit_.code
    assert status == 2, argv
    return capsys.readouterr().err.strip()


def test_cli_unknown_target(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "scene.xml"
    err = _error(["export", str(_scene_file(tmp_path)), "--to", "blender", "-o", str(out)], capsys)
    assert err == 'envmap: error: --to: unknown renderer "blender"; expected one of "mitsuba"'
    assert not out.exists()


def test_cli_unwritable_output(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    scene = str(_scene_file(tmp_path))
    missing = tmp_path / "no" / "scene.xml"
    err = _error(["export", scene, "--to", "mitsuba", "-o", str(missing)], capsys)
    assert f"{missing}: cannot write: folder '{missing.parent}' does not exist" in err, err
    err = _error(["export", scene, "--to", "mitsuba", "-o", str(tmp_path / "scene.obj")], capsys)
    assert "a Mitsuba scene is an .xml file" in err, err
    # The XML's name is taken by a folder: nothing is left behind, not even the assets.
    taken = tmp_path / "taken.xml"
    taken.mkdir()
    before = sorted(os.listdir(tmp_path))
    err = _error(["export", scene, "--to", "mitsuba", "-o", str(taken)], capsys)
    assert f"{taken}: cannot write" in err, err
    assert sorted(os.listdir(tmp_path)) == before
