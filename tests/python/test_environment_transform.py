"""Environment to_world and scale: a 90 degree turn about +y equals the lat-long map rolled by a
quarter of its width (docs/conventions.md: u = 0.5 + atan2(-x, z) / 2 pi, so a turn by +theta
reads the file at u + theta / 2 pi, i.e. np.roll(data, -W * theta / 360, axis=1)), in every mode,
capture and compare; scale multiplies exactly; scene files round-trip; bad input names the field."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import envmap
import numpy as np
import pytest
from helpers import wheel_read

W, H = 64, 32
TURN = [{"rotate": [90, 0, 1, 0]}]
BACK = [{"rotate": [-90, 0, 1, 0]}]
MODES = ("envmap", "fixed-function", "raytrace")


@pytest.fixture
def data(rng: np.random.Generator) -> np.ndarray:
    # Smooth enough that bilinear lookups a few 1e-7 apart in u agree to 1e-4.
    u = (np.arange(W) + 0.5) / W
    v = (np.arange(H) + 0.5) / H
    base = np.stack(
        [
            0.5 + 0.4 * np.sin(2 * np.pi * u)[None, :] * np.sin(np.pi * v)[:, None],
            0.5 + 0.4 * np.cos(4 * np.pi * u)[None, :] * np.ones((H, 1)),
            0.5 + 0.4 * np.cos(np.pi * v)[:, None] * np.ones((1, W)),
        ],
        axis=-1,
    )
    return (base + rng.uniform(0, 0.01, size=base.shape)).astype(np.float32)


def _rolled(data: np.ndarray, quarters: int) -> envmap.LatLongMap:
    return envmap.LatLongMap(np.ascontiguousarray(np.roll(data, -quarters * (W // 4), axis=1)))


def _scene(env: envmap.EnvironmentMap) -> envmap.Scene:
    scene = envmap.Scene(env)
    scene.add_sphere((-0.8, 0.0, 0.0), 0.7, envmap.Mirror())
    scene.add_sphere((0.8, 0.0, 0.0), 0.7, envmap.Glass(ior=1.5))
    return scene


def _camera() -> envmap.Camera:
    return envmap.Camera.look_at((0.4, 0.6, 4.0), (0.0, 0.0, 0.0), (0, 1, 0), 60.0, 48, 32)


def _texel_directions() -> np.ndarray:
    i, j = np.meshgrid(np.arange(W), np.arange(H))
    uv = np.stack([(i + 0.5) / W, (j + 0.5) / H], axis=-1)
    return envmap.latlong_dir(uv).reshape(-1, 3)


def test_quarter_turn_is_a_roll_at_texel_centres(data: np.ndarray) -> None:
    dirs = _texel_directions()
    for steps, quarters in ((TURN, 1), (BACK, -1)):
        turned = envmap.LatLongMap(data, to_world=steps)
        got = turned.sample(dirs, filter="nearest")
        np.testing.assert_array_equal(got, _rolled(data, quarters).sample(dirs, filter="nearest"))
        # The other direction differs: the sign is pinned.
        assert not np.allclose(got, _rolled(data, -quarters).sample(dirs, filter="nearest"))


def test_matrix_and_list_agree_and_properties(data: np.ndarray) -> None:
    r = envmap.transform.rotate(90, (0, 1, 0))[:3, :3]
    a = envmap.LatLongMap(data, to_world=TURN, scale=2.0)
    b = envmap.LatLongMap(data, to_world=r, scale=2.0)
    np.testing.assert_array_equal(a.to_world, b.to_world)
    np.testing.assert_allclose(a.to_world, r, atol=1e-7)
    assert a.scale == 2.0
    plain = envmap.LatLongMap(data)
    np.testing.assert_array_equal(plain.to_world, np.eye(3))
    assert plain.scale == 1.0


def test_transformed_shares_the_texels(data: np.ndarray) -> None:
    plain = envmap.LatLongMap(data)
    turned = plain.transformed(to_world=TURN)
    assert isinstance(turned, envmap.LatLongMap)
    assert np.shares_memory(plain.data, turned.data)
    assert turned.scale == 1.0
    scaled = turned.transformed(scale=3.0)  # None keeps to_world
    np.testing.assert_array_equal(scaled.to_world, turned.to_world)
    assert scaled.scale == 3.0
    cube = envmap.CubeMap(np.ones((6, 4, 4, 3), np.float32)).transformed(to_world=TURN)
    assert isinstance(cube, envmap.CubeMap)
    sphere = envmap.SphereMap(np.ones((8, 8, 3), np.float32), to_world=TURN, scale=0.5)
    assert isinstance(sphere, envmap.SphereMap) and sphere.scale == 0.5


@pytest.mark.parametrize("mode", MODES)
def test_quarter_turn_equals_roll_in_every_mode(data: np.ndarray, mode: str) -> None:
    camera = _camera()
    for steps, quarters in ((TURN, 1), (BACK, -1)):
        turned = envmap.render(_scene(envmap.LatLongMap(data, to_world=steps)), camera, mode=mode)
        rolled = envmap.render(_scene(_rolled(data, quarters)), camera, mode=mode)
        other = envmap.render(_scene(_rolled(data, -quarters)), camera, mode=mode)
        np.testing.assert_allclose(turned.image, rolled.image, atol=2e-4)
        assert np.abs(turned.image - other.image).max() > 0.05


@pytest.mark.parametrize("layout", ["cube", "sphere"])
def test_cube_and_sphere_maps_turn_too(data: np.ndarray, layout: str) -> None:
    plain = envmap.LatLongMap(data)
    source = plain.to_cube(32) if layout == "cube" else plain.to_sphere(64)
    dirs = envmap.latlong_dir(np.array([[0.25, 0.5], [0.5, 0.3], [0.8, 0.6]]))
    turned = source.transformed(to_world=TURN)
    r = envmap.transform.rotate(90, (0, 1, 0))[:3, :3]
    # radiance(d) = map(to_world^T d)
    np.testing.assert_allclose(turned.sample(dirs), source.sample(dirs @ r), atol=1e-5)


def test_capture_sees_the_turn(data: np.ndarray) -> None:
    turned = envmap.capture(_scene(envmap.LatLongMap(data, to_world=TURN)), (0, 0, 0), 16)
    rolled = envmap.capture(_scene(_rolled(data, 1)), (0, 0, 0), 16)
    np.testing.assert_allclose(turned.data, rolled.data, atol=2e-4)
    assert not np.allclose(
        turned.data, envmap.capture(_scene(_rolled(data, -1)), (0, 0, 0), 16).data
    )


def test_compare_sees_the_turn(data: np.ndarray) -> None:
    turned = envmap.compare(_scene(envmap.LatLongMap(data, to_world=TURN)), _camera())
    rolled = envmap.compare(_scene(_rolled(data, 1)), _camera())
    np.testing.assert_allclose(turned.envmap, rolled.envmap, atol=2e-4)
    np.testing.assert_allclose(turned.raytrace, rolled.raytrace, atol=2e-4)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("filter", ["nearest", "bilinear", "trilinear", "area"])
def test_scale_multiplies_exactly(data: np.ndarray, mode: str, filter: str) -> None:
    camera = _camera()
    one = envmap.render(
        _scene(envmap.LatLongMap(data, to_world=TURN)), camera, mode=mode, filter=filter
    )
    two = envmap.render(
        _scene(envmap.LatLongMap(data, to_world=TURN, scale=2.0)), camera, mode=mode, filter=filter
    )
    np.testing.assert_array_equal(two.image, 2.0 * one.image)
    assert one.image.max() > 0


def test_identity_is_bit_identical(data: np.ndarray) -> None:
    camera = _camera()
    for mode in MODES:
        plain = envmap.render(_scene(envmap.LatLongMap(data)), camera, mode=mode)
        ident = envmap.render(
            _scene(envmap.LatLongMap(data, to_world=np.eye(3), scale=1.0)), camera, mode=mode
        )
        np.testing.assert_array_equal(plain.image, ident.image)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"to_world": np.diag([1.0, 2.0, 1.0])}, "to_world"),
        ({"to_world": np.diag([1.0, 1.0, -1.0])}, "to_world"),
        ({"to_world": [{"translate": [1, 0, 0]}]}, "to_world"),
        ({"to_world": [{"rotate": [90, 0, 1]}]}, "to_world"),
        ({"scale": float("nan")}, "scale"),
        ({"scale": -1.0}, "scale"),
        ({"scale": float("inf")}, "scale"),
    ],
)
def test_bad_transform_names_the_field(data: np.ndarray, kwargs: dict, field: str) -> None:
    with pytest.raises(envmap.InvalidInputError, match=field):
        envmap.LatLongMap(data, **kwargs)
    with pytest.raises(envmap.InvalidInputError, match=field):
        envmap.LatLongMap(data).transformed(**kwargs)


def test_save_refuses_a_transformed_map(data: np.ndarray, tmp_path: Path) -> None:
    with pytest.raises(envmap.InvalidInputError, match="to_world or scale"):
        envmap.LatLongMap(data, scale=2.0).save(tmp_path / "x.exr")


def test_scene_accepts_a_path_or_an_array(data: np.ndarray, tmp_path: Path) -> None:
    path = tmp_path / "env.exr"
    envmap.LatLongMap(data).save(path)
    camera = _camera()
    ref = envmap.render(_scene(envmap.LatLongMap(data)), camera).image
    np.testing.assert_array_equal(envmap.render(_scene(path), camera).image, ref)  # type: ignore[arg-type]
    np.testing.assert_array_equal(envmap.render(_scene(data), camera).image, ref)  # type: ignore[arg-type]
    with pytest.raises(envmap.InvalidInputError, match="lat-long"):
        envmap.Scene(np.ones((4, 8), np.float32))


def _scene_json(environment: dict) -> dict:
    return {
        "camera": {"eye": [0.4, 0.6, 4.0], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 60.0,
                   "width": 48, "height": 32},
        "environment": environment,
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.7,
                     "material": {"type": "mirror"}}],
    }  # fmt: skip


def test_scene_file_to_world_scale_and_round_trip(data: np.ndarray, tmp_path: Path) -> None:
    envmap.LatLongMap(data).save(tmp_path / "env.exr")
    env = {"file": "env.exr", "to_world": TURN, "scale": 2.0}
    (tmp_path / "a.json").write_text(json.dumps(_scene_json(env)))
    scene, camera, _ = envmap.scene_io.load_scene(tmp_path / "a.json")
    assert scene.environment.scale == 2.0
    ref = envmap.render(_scene_of_one(envmap.LatLongMap(data, to_world=TURN, scale=2.0)), camera)
    np.testing.assert_array_equal(envmap.render(scene, camera).image, ref.image)
    envmap.scene_io.save_scene(tmp_path / "b.json", scene, camera)
    written = json.loads((tmp_path / "b.json").read_text())["environment"]
    assert written["scale"] == 2.0 and "matrix" in written["to_world"][0]
    again, camera2, _ = envmap.scene_io.load_scene(tmp_path / "b.json")
    np.testing.assert_array_equal(again.environment.to_world, scene.environment.to_world)
    envmap.scene_io.save_scene(tmp_path / "c.json", again, camera2)
    assert (tmp_path / "b.json").read_text() == (tmp_path / "c.json").read_text()
    # Identity writes nothing extra.
    (tmp_path / "d.json").write_text(json.dumps(_scene_json({"file": "env.exr"})))
    plain, camera3, _ = envmap.scene_io.load_scene(tmp_path / "d.json")
    envmap.scene_io.save_scene(tmp_path / "e.json", plain, camera3)
    written = json.loads((tmp_path / "e.json").read_text())["environment"]
    assert "to_world" not in written and "scale" not in written


def _scene_of_one(env: envmap.EnvironmentMap) -> envmap.Scene:
    scene = envmap.Scene(env)
    scene.add_sphere((0, 0, 0), 0.7, envmap.Mirror())
    return scene


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ({"to_world": [{"translate": [0, 1, 0]}]}, "/environment/to_world: .*translated"),
        ({"to_world": [{"scale": [2, 2, 2]}]}, "/environment/to_world: .*rotations only"),
        ({"to_world": [{"rotate": [90, 0, 1]}]}, "/environment/to_world/0/rotate"),
        ({"scale": -1}, "/environment/scale: expected a finite number >= 0"),
        ({"scale": "2"}, "/environment/scale"),
    ],
)
def test_scene_file_bad_to_world_or_scale(tmp_path: Path, extra: dict, message: str) -> None:
    env = {"builtin": "sky", "width": 16, **extra}
    (tmp_path / "a.json").write_text(json.dumps(_scene_json(env)))
    with pytest.raises(envmap.InvalidInputError, match=message):
        envmap.scene_io.load_scene(tmp_path / "a.json")


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "envmap", *args], capture_output=True, text=True, check=False
    )


def test_cli_convert_rotate_and_scale_bake(data: np.ndarray, tmp_path: Path) -> None:
    envmap.LatLongMap(data).save(tmp_path / "in.exr")
    out = tmp_path / "out.exr"
    done = _cli(
        "convert", str(tmp_path / "in.exr"), str(out), "--to", "latlong", "--size", str(W),
        "--rotate", "45,0,1,0", "--rotate", "45,0,1,0", "--scale", "2",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    got = wheel_read(out)
    # Two 45 degree turns compose to the quarter turn: a roll, doubled.
    expected = 2.0 * np.roll(data, -(W // 4), axis=1)
    np.testing.assert_allclose(got, expected, atol=2e-3)
    assert not np.allclose(got, 2.0 * np.roll(data, W // 4, axis=1), atol=2e-3)


@pytest.mark.parametrize(
    ("flag", "value"), [("--rotate", "90,0,1"), ("--rotate", "90,0,0,0"), ("--scale", "-1"),
                        ("--scale", "nan")]
)  # fmt: skip
def test_cli_convert_bad_flags(data: np.ndarray, tmp_path: Path, flag: str, value: str) -> None:
    envmap.LatLongMap(data).save(tmp_path / "in.exr")
    done = _cli(
        "convert", str(tmp_path / "in.exr"), str(tmp_path / "o.exr"), "--to", "latlong",
        "--size", "16", flag, value,
    )  # fmt: skip
    assert done.returncode != 0
    assert flag in done.stderr


def test_cli_notes_display_referred_input(data: np.ndarray, tmp_path: Path) -> None:
    envmap.imwrite(tmp_path / "in.png", np.clip(data, 0, 1))
    done = _cli(
        "convert", str(tmp_path / "in.png"), str(tmp_path / "o.exr"), "--to", "latlong",
        "--size", "16",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    notes = [line for line in done.stderr.splitlines() if line.startswith("note:")]
    assert len(notes) == 1 and "display-referred" in notes[0] and "linear" in notes[0]
    exr = _cli("convert", str(tmp_path / "o.exr"), str(tmp_path / "p.exr"), "--to", "latlong",
               "--size", "16")  # fmt: skip
    assert "note:" not in exr.stderr


def test_load_envmap_logs_display_referred(
    data: np.ndarray, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    envmap.imwrite(tmp_path / "in.png", np.clip(data, 0, 1))
    with caplog.at_level("INFO", logger="envmap"):
        envmap.load_envmap(tmp_path / "in.png")
    assert any("display-referred" in r.getMessage() for r in caplog.records)
