"""AOV files: ``envmap render --aov ...`` (and ``envmap-render``) write the AOVs in the order
asked, named, with label / flags / object_id as 32-bit integer channels (checked with the
independent OpenImageIO wheel), and ``envmap.read_aovs`` returns exactly what was asked, in
order, equal to the in-process render's arrays. Also the tone flags of every command end to end."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import envmap
import numpy as np
import OpenImageIO as oiio
import pytest
from envmap import builtin_scenes
from envmap.plot import srgb_encode
from envmap.scene_io import load_scene
from helpers import wheel_read
from test_cli_render import envmap_render_binary

ASKED = ["label", "depth", "object_id", "normal", "uv", "flags"]


@pytest.fixture
def scene_file(tmp_path: Path) -> Path:
    """The mirror-teapot example, small: the teapot and the floor, with background around."""
    description = builtin_scenes.scene_description("mirror_teapot", 40, 30, env_width=64)
    path = tmp_path / "teapot.json"
    path.write_text(json.dumps(description))
    return path


def run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=120, check=False)


def python_cli() -> list[str]:
    return [sys.executable, "-m", "envmap"]


def in_process(scene_file: Path, **overrides: object) -> envmap.RenderResult:
    scene, camera, options = load_scene(scene_file)
    options.update(overrides)
    return envmap.render(scene, camera, **options)


@pytest.mark.parametrize("front_end", ["envmap render", "envmap-render"])
def test_read_aovs_returns_what_was_asked_in_order(front_end: str, scene_file: Path) -> None:
    folder = scene_file.parent
    flags = ["--mode", "raytrace", *(a for name in ASKED for a in ("--aov", name))]
    command = (
        [envmap_render_binary(), "-q"]
        if front_end == "envmap-render"
        else [*python_cli(), "render"]
    )
    out = run([*command, str(scene_file), "-o", "out.exr", *flags], folder)
    assert out.returncode == 0, out.stderr

    aovs = envmap.read_aovs(folder / "out.exr")
    assert list(aovs) == ["image", *ASKED]
    reference = in_process(scene_file, mode="raytrace", aovs=ASKED)
    np.testing.assert_array_equal(aovs["image"], reference.image)
    for name in ASKED:
        want = np.asarray(reference[name])
        got = aovs[name]
        assert got.shape == want.shape, name
        if name in ("label", "object_id", "flags"):
            assert got.dtype == np.int32, name
            np.testing.assert_array_equal(got, want.astype(np.int32), err_msg=name)
        else:
            assert got.dtype == np.float32, name
            np.testing.assert_array_equal(got, want, err_msg=name)
    assert (aovs["object_id"] == -1).any() and (aovs["object_id"] >= 0).any()
    assert np.isinf(aovs["depth"][aovs["object_id"] == -1]).all()
    # The .aovs.exr alone gives the same AOVs, without the image.
    alone = envmap.read_aovs(folder / "out.aovs.exr")
    assert list(alone) == ASKED
    np.testing.assert_array_equal(alone["object_id"], aovs["object_id"])

    # The independent reader: names, integer channel types, -1 stored as 0xFFFFFFFF.
    inp = oiio.ImageInput.open(str(folder / "out.aovs.exr"))
    assert inp is not None, oiio.geterror()
    spec = inp.spec()
    names = list(spec.channelnames)
    assert sorted(names) == sorted(
        ["label", "depth", "object_id", "normal.X", "normal.Y", "normal.Z", "uv.U", "uv.V", "flags"]
    )
    formats = {n: str(spec.channelformat(i)) for i, n in enumerate(names)}
    assert formats["object_id"] == formats["label"] == formats["flags"] == "uint"
    assert formats["depth"] == formats["normal.X"] == "float"
    assert spec.getattribute("envmap:aovs") == ",".join(ASKED)
    k = names.index("object_id")
    # The wheel returns mixed-format files as float, UINT normalised by 2^32 - 1.
    raw = np.asarray(inp.read_image("float"), np.float64).reshape(spec.height, spec.width, -1)
    ids = np.round(raw[..., k] * (2**32 - 1))
    inp.close()
    want_ids = np.asarray(reference["object_id"]).astype(np.int64)
    np.testing.assert_array_equal(ids.astype(np.int64), np.where(want_ids < 0, 2**32 - 1, want_ids))


def test_other_orders_and_imread_channels(scene_file: Path) -> None:
    folder = scene_file.parent
    asked = ["uv", "depth", "object_id"]
    flags = [a for name in asked for a in ("--aov", name)]
    out = run([*python_cli(), "render", str(scene_file), "-o", "o.png", *flags], folder)
    assert out.returncode == 0, out.stderr
    aovs = envmap.read_aovs(folder / "o.png")
    assert list(aovs) == ["image", *asked]
    # imread_channels gives the file's names; integer channels come back as their values.
    data, names = envmap.imread_channels(folder / "o.aovs.exr")
    ids = data[..., names.index("object_id")]
    np.testing.assert_array_equal(ids, aovs["object_id"].astype(np.float32))
    assert ids.min() == -1.0


def test_write_render_keeps_the_dict_order(tmp_path: Path) -> None:
    from envmap import _core

    image = np.zeros((3, 4, 3), np.float32)
    depth = np.arange(12, dtype=np.float32).reshape(3, 4)
    ids = np.array([[-1, 0, 1, 2]] * 3, np.float32)
    _core.write_render(str(tmp_path / "w.exr"), image, {"object_id": ids, "depth": depth})
    aovs = envmap.read_aovs(tmp_path / "w.exr")
    assert list(aovs) == ["image", "object_id", "depth"]
    np.testing.assert_array_equal(aovs["object_id"], ids.astype(np.int32))
    with pytest.raises(envmap.InvalidInputError, match=r"integer channel 'object_id' holds -0\.5"):
        _core.write_render(str(tmp_path / "v.exr"), image, {"object_id": ids + 0.5})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.aovs.exr", "w.exr"]  # nothing of v


# ---- the tone flags end to end ----


def png_matches(path: Path, linear: np.ndarray, exposure: float, curve: str) -> None:
    from test_tonemap import expected

    codes = wheel_read(path, "uint8").astype(np.float64)
    want = 255.0 * srgb_encode(expected(linear, exposure, curve))
    assert np.abs(codes - want).max() <= 0.5 + 1e-3, path


@pytest.mark.parametrize("front_end", ["envmap render", "envmap-render"])
def test_render_exposure_and_tonemap_flags(front_end: str, scene_file: Path) -> None:
    folder = scene_file.parent
    command = (
        [envmap_render_binary()] if front_end == "envmap-render" else [*python_cli(), "render"]
    )
    reference = in_process(scene_file).image
    out = run(
        [*command, str(scene_file), "-o", "t.png", "--exposure", "1.5", "--tonemap", "hable"],
        folder,
    )
    assert out.returncode == 0, out.stderr
    assert "note" not in out.stderr
    png_matches(folder / "t.png", reference, 1.5, "hable")

    out = run([*command, str(scene_file), "-o", "a.png", "--exposure", "auto"], folder)
    assert out.returncode == 0, out.stderr
    png_matches(folder / "a.png", reference, envmap.auto_exposure(reference), "clip")

    # EXR: the flags have no effect, and a note says so.
    plain = run([*command, str(scene_file), "-o", "plain.exr"], folder)
    toned = run([*command, str(scene_file), "-o", "toned.exr", "--exposure", "2"], folder)
    assert plain.returncode == 0 and toned.returncode == 0, toned.stderr
    assert "note" not in plain.stderr
    assert "toned.exr is a linear format; --exposure and --tonemap" in toned.stderr
    assert wheel_read(folder / "plain.exr").tobytes() == wheel_read(folder / "toned.exr").tobytes()


def test_envmap_render_rejects_bad_tone_flags(scene_file: Path) -> None:
    folder = scene_file.parent
    binary = envmap_render_binary()
    out = run([binary, "-q", str(scene_file), "-o", "x.png", "--exposure", "bright"], folder)
    assert out.returncode == 2
    assert 'envmap-render: error: --exposure "bright": expected a finite number' in out.stderr
    out = run([binary, "-q", str(scene_file), "-o", "x.png", "--tonemap", "filmic"], folder)
    assert out.returncode == 2 and 'unknown tone curve "filmic"' in out.stderr
    assert not (folder / "x.png").exists()


def test_python_cli_rejects_bad_tone_flags(scene_file: Path) -> None:
    folder = scene_file.parent
    out = run(
        [*python_cli(), "render", str(scene_file), "-o", "x.png", "--exposure", "nan"], folder
    )
    assert out.returncode == 2 and "--exposure: expected a finite number" in out.stderr
    out = run(
        [*python_cli(), "render", str(scene_file), "-o", "x.png", "--tonemap", "filmic"], folder
    )
    assert out.returncode == 2 and "invalid choice: 'filmic'" in out.stderr
    assert not (folder / "x.png").exists()


def test_compare_exposure_applies_to_pngs_and_report(scene_file: Path) -> None:
    folder = scene_file.parent
    out = run(
        [*python_cli(), "compare", str(scene_file), "-o", "cmp", "--exposure", "auto",
         "--tonemap", "reinhard", "--spp", "1"],
        folder,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    raytrace = envmap.imread(folder / "cmp" / "raytrace.exr")
    linear_env = envmap.imread(folder / "cmp" / "envmap.exr")
    stops = envmap.auto_exposure(raytrace)  # one exposure for both, from the raytrace render
    png_matches(folder / "cmp" / "raytrace.png", raytrace, stops, "reinhard")
    png_matches(folder / "cmp" / "envmap.png", linear_env, stops, "reinhard")
    plain = run([*python_cli(), "compare", str(scene_file), "-o", "plain", "--spp", "1"], folder)
    assert plain.returncode == 0, plain.stderr
    for name in ("envmap.exr", "raytrace.exr", "error.png", "labels.png"):
        a, b = wheel_read(folder / "plain" / name), wheel_read(folder / "cmp" / name)
        assert a.tobytes() == b.tobytes(), name
    assert (folder / "plain" / "report.png").read_bytes() != (
        folder / "cmp" / "report.png"
    ).read_bytes()


def test_capture_and_convert_tone_flags(scene_file: Path, tmp_path: Path) -> None:
    folder = scene_file.parent
    common = [str(scene_file), "--at", "0,1,0", "--size", "8"]
    out = run([*python_cli(), "capture", *common, "-o", "c.exr"], folder)
    assert out.returncode == 0, out.stderr
    out = run([*python_cli(), "capture", *common, "-o", "c.png", "--exposure", "-1",
               "--tonemap", "aces"], folder)  # fmt: skip
    assert out.returncode == 0, out.stderr
    cross = envmap.imread(folder / "c.exr")
    png_matches(folder / "c.png", cross, -1.0, "aces")

    out = run([*python_cli(), "convert", "c.exr", "l.png", "--to", "latlong", "--size", "32",
               "--exposure", "auto", "--tonemap", "reinhard"], folder)  # fmt: skip
    assert out.returncode == 0, out.stderr
    out = run([*python_cli(), "convert", "c.exr", "l.exr", "--to", "latlong", "--size", "32",
               "--exposure", "auto"], folder)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "l.exr is a linear format" in out.stderr
    latlong = envmap.imread(folder / "l.exr")
    png_matches(folder / "l.png", latlong, envmap.auto_exposure(latlong), "reinhard")


def test_a_render_result_saves_as_the_cli_writes(tmp_path: Path) -> None:
    scene, camera, options = envmap.load_scene(
        Path(__file__).resolve().parents[2] / "examples" / "glass_sphere.json"
    )
    camera = envmap.Camera.look_at(camera.eye, camera.target, camera.up, camera.fov_y, 16, 12)
    result = envmap.render(scene, camera, options, aovs=["object_id", "depth"])
    written = result.save(tmp_path / "out.exr")
    assert written == [str(tmp_path / "out.exr"), str(tmp_path / "out.aovs.exr")]
    back = envmap.read_aovs(tmp_path / "out.exr")
    assert list(back) == ["image", *result.aovs]  # the result's AOVs, in its order
    assert np.array_equal(back["image"], result.image)
    assert np.array_equal(back["object_id"], result.aovs["object_id"].astype(np.int32))
    assert np.array_equal(back["depth"], result.aovs["depth"])
