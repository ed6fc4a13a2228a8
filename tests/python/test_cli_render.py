"""``envmap render`` and the C++ ``envmap-render``: the same scene file gives bit-identical EXRs
(read back by the independent OpenImageIO wheel), flags override the file, AOVs land beside
the image, and bad input is one stderr line with exit status 2 and no output file."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import envmap
import numpy as np
import OpenImageIO as oiio
import pytest
from envmap import builtin_scenes
from envmap.scene_io import load_scene

ROOT = Path(__file__).resolve().parents[2]


def envmap_render_binary() -> str:
    """envmap-render from the dev build (ENVMAP_DEV_BUILD), else beside this Python, else PATH."""
    candidates = []
    if os.environ.get("ENVMAP_DEV_BUILD"):
        candidates.append(Path(os.environ["ENVMAP_DEV_BUILD"]) / "envmap-render")
    candidates.append(Path(sys.executable).parent / "envmap-render")
    for candidate in candidates:
        if candidate.is_file():
            return str(candidate)
    found = shutil.which("envmap-render")
    assert found, f"envmap-render not found (looked at {[str(c) for c in candidates]} and PATH)"
    return found


def wheel_read(path: Path) -> tuple[np.ndarray, list[str]]:
    inp = oiio.ImageInput.open(str(path))
    assert inp is not None, oiio.geterror()
    spec = inp.spec()
    pixels = np.asarray(inp.read_image("float")).reshape(spec.height, spec.width, spec.nchannels)
    inp.close()
    return pixels, list(spec.channelnames)


def run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=120, check=False)


def python_cli() -> list[str]:
    return [sys.executable, "-m", "envmap"]


@pytest.fixture
def scene_file(tmp_path: Path) -> Path:
    """The mirror-teapot example at a small environment, in a temporary folder."""
    description = builtin_scenes.scene_description("mirror_teapot", 48, 40, env_width=128)
    path = tmp_path / "teapot.json"
    path.write_text(json.dumps(description))
    return path


def test_envmap_render_and_python_cli_write_identical_exrs(scene_file: Path) -> None:
    folder = scene_file.parent
    flags = ["--width", "40", "--height", "30", "--spp", "2", "--aov", "depth", "--aov", "normal"]
    cpp = run([envmap_render_binary(), str(scene_file), "-o", "cpp.exr", *flags], folder)
    assert cpp.returncode == 0, cpp.stderr
    py = run([*python_cli(), "render", str(scene_file), "-o", "py.exr", *flags], folder)
    assert py.returncode == 0, py.stderr
    cpp_image, cpp_channels = wheel_read(folder / "cpp.exr")
    py_image, _ = wheel_read(folder / "py.exr")
    assert cpp_image.shape == (30, 40, 3) and cpp_channels == ["R", "G", "B"]
    assert np.array_equal(cpp_image, py_image), (
        f"max difference {np.abs(cpp_image - py_image).max()}"
    )
    cpp_aovs, names = wheel_read(folder / "cpp.aovs.exr")
    py_aovs, _ = wheel_read(folder / "py.aovs.exr")
    assert names == ["depth", "normal.X", "normal.Y", "normal.Z"]
    assert np.array_equal(cpp_aovs, py_aovs)

    # ... and both equal an in-process render with the same overrides.
    scene, camera, options = load_scene(scene_file)
    camera = envmap.Camera.look_at(camera.eye, camera.target, camera.up, camera.fov_y, 40, 30)
    options.update(spp=2, aovs=["depth", "normal"])
    result = envmap.render(scene, camera, **options)
    assert np.array_equal(cpp_image, result.image)
    assert np.array_equal(cpp_aovs[..., 0], result["depth"])
    assert np.array_equal(cpp_aovs[..., 1:], result["normal"])


def test_png_output_and_mode_override(scene_file: Path) -> None:
    folder = scene_file.parent
    out = run(
        [envmap_render_binary(), str(scene_file), "-o", "ff.png", "--mode", "fixed-function", "-q"],
        folder,
    )
    assert out.returncode == 0 and out.stderr == "", out.stderr
    png, _ = wheel_read(folder / "ff.png")
    scene, camera, options = load_scene(scene_file)
    options["mode"] = "fixed-function"
    expected = envmap.render(scene, camera, **options).image
    # 8-bit sRGB: the wheel decodes to value / 255; our encoder rounds, so within half a step.
    encoded = np.where(
        expected <= 0.0031308,
        12.92 * expected,
        1.055 * np.clip(expected, 0, 1) ** (1 / 2.4) - 0.055,
    )
    assert np.abs(png - np.clip(encoded, 0, 1)).max() <= 0.5 / 255 + 1e-6


BAD_INPUTS = {
    "missing file": (None, "scene file not found"),
    "bad JSON": ('{"camera": ', "not valid JSON"),
    "unknown field": (
        json.dumps(
            {
                "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
                "environment": {"builtin": "axes"},
                "objects": [],
                "rendr": {},
            }
        ),
        '/rendr: unknown field "rendr" (did you mean "render"?)',
    ),
}


@pytest.mark.parametrize("front_end", ["envmap-render", "envmap render"])
@pytest.mark.parametrize("case", BAD_INPUTS, ids=list(BAD_INPUTS))
def test_bad_input_is_one_line_and_exit_2(front_end: str, case: str, tmp_path: Path) -> None:
    text, expected = BAD_INPUTS[case]
    scene = tmp_path / "scene.json"
    if text is not None:
        scene.write_text(text)
    command = (
        [envmap_render_binary()] if front_end == "envmap-render" else [*python_cli(), "render"]
    )
    prog = front_end.split()[0]
    result = run([*command, str(scene), "-o", "out.exr"], tmp_path)
    assert result.returncode == 2, (result.returncode, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"{prog}: error: {scene}"), lines[0]
    assert expected in lines[0], lines[0]
    assert not (tmp_path / "out.exr").exists()
