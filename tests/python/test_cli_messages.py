"""Command-line messages that say what to do: counts with their unit, negative coordinates,
a proxy's shape, the layout flag, a scene file meant for compare, and compare with a file's
options."""

from __future__ import annotations

import json
from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap.cli import main

ROOT = Path(__file__).resolve().parents[2]


def _tiny_scene(folder: Path, **render: object) -> Path:
    scene = {
        "camera": {"eye": [0.0, 0.0, 3.0], "target": [0.0, 0.0, 0.0], "width": 8, "height": 8},
        "environment": {"builtin": "sky", "width": 32},
        "objects": [{"type": "sphere", "radius": 1.0, "material": {"type": "mirror"}}],
        "render": render,
    }
    path = folder / "tiny.json"
    path.write_text(json.dumps(scene))
    return path


def _error(argv: list[str], capsys: pytest.CaptureFixture) -> str:
    """Runs the CLI, which must fail with status 2 (argparse's own errors exit with it too)."""
    try:
        status = main(argv)
    except SystemExit as exit_:
        status = exit_.code
    assert status == 2, argv
    return capsys.readouterr().err.strip()


@pytest.mark.parametrize(
    ("flag", "unit"), [("--spp", "sample per pixel"), ("--max-depth", "bounce")]
)
def test_counts_name_their_unit(
    flag: str, unit: str, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    scene = str(_tiny_scene(tmp_path))
    err = _error(["render", scene, "-o", str(tmp_path / "o.exr"), flag, "0"], capsys)
    assert f"must be at least 1 {unit}, got 0" in err, err
    assert "pixel," not in err.replace("per pixel", "")


def test_negative_coordinates_after_a_flag_are_values(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    scene = str(_tiny_scene(tmp_path))
    out = tmp_path / "probe.exr"
    assert main(["capture", scene, "--at", "-1.5,0,0", "--size", "4", "-o", str(out)]) == 0
    assert out.exists()
    capsys.readouterr()


@pytest.mark.parametrize(
    ("parallax", "shape"), [("box", "X0,Y0,Z0,X1,Y1,Z1"), ("sphere", "CX,CY,CZ,R")]
)
def test_a_parallax_without_its_proxy_says_which_proxy(
    parallax: str, shape: str, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    scene = str(_tiny_scene(tmp_path))
    argv = [
        "compare",
        scene,
        "-o",
        str(tmp_path / "r"),
        "--probe-at",
        "0,0,0",
        "--parallax",
        parallax,
    ]
    err = _error(argv, capsys)
    assert f"--parallax {parallax} needs --proxy {shape}" in err, err
    err = _error(
        ["compare", scene, "-o", str(tmp_path / "r"), "--probe-at", "0,0,0", "--proxy", "0,0,0,1"],
        capsys,
    )
    assert "--proxy needs --parallax box or sphere" in err, err


def test_an_unrecognised_shape_points_at_the_layout_flag(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    odd = tmp_path / "odd.exr"
    envmap.imwrite(odd, np.ones((5, 7, 3), np.float32))
    err = _error(
        ["convert", str(odd), str(tmp_path / "o.exr"), "--to", "cube", "--size", "4"], capsys
    )
    assert "cannot tell the environment-map layout" in err and "--from-layout" in err, err


def test_a_compare_scene_file_sent_to_render_says_to_compare(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    scene = str(_tiny_scene(tmp_path, mode="compare"))
    err = _error(["render", scene, "-o", str(tmp_path / "o.exr")], capsys)
    assert f"run 'envmap compare {scene} -o FOLDER'" in err, err
    assert "compare()" not in err
    assert main(["render", scene, "-o", str(tmp_path / "o.exr"), "--mode", "raytrace"]) == 0


def test_compare_takes_a_scene_files_options() -> None:
    scene, camera, options = envmap.load_scene(
        ROOT / "examples" / "compare_two_mirror_spheres.json"
    )
    camera = envmap.Camera.look_at(camera.eye, camera.target, camera.up, camera.fov_y, 24, 24)
    by_file = envmap.compare(scene, camera, **options)
    by_hand = envmap.compare(
        scene, camera, max_depth=options["max_depth"], filter=options["filter"], spp=options["spp"]
    )
    assert np.array_equal(by_file.error, by_hand.error)
    with pytest.raises(envmap.InvalidInputError, match=r'mode: unknown render mode "raytrase"'):
        envmap.compare(scene, camera, mode="raytrase")
