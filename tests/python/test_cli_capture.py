"""``envmap capture``: a room's probe written as a cube cross, read back with OpenImageIO (an
independent reader), its face centres against the closed-form Diffuse shading of the walls."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import pytest
from envmap.cli import main

LO, HI, AT = np.array([-2.0, -1, -3]), np.array([2.0, 3, 1]), np.array([0.0, 1, -1])
COLOR = np.array([0.7, 0.5, 0.3])
LIGHT = {"position": [1.0, 2.5, 0.5], "ambient": [0.1, 0.2, 0.15], "diffuse": [0.9, 0.8, 1.0]}
# Horizontal cross (docs/conventions.md): +Y above +Z; row -X, +Z, +X, -Z; -Y below +Z.
CROSS_CELL = {0: (2, 1), 1: (0, 1), 2: (1, 0), 3: (1, 2), 4: (1, 1), 5: (3, 1)}
AXES = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)


def _scene_file(folder: Path) -> Path:
    scene = {
        "camera": {"eye": [0.0, 1.0, 0.5], "target": [0.0, 1.0, -1.0], "width": 8, "height": 8},
        # Black (scale 0), captured with --max-depth 1: the walls show the point light's
        # lighting equation alone (Diffuse is lit by the map too, and inter-reflects).
        "environment": {"builtin": "sky", "width": 64, "scale": 0.0},
        "light": LIGHT,
        "objects": [
            {
                "type": "box",
                "min": LO.tolist(),
                "max": HI.tolist(),
                "role": "environment",
                "material": {"type": "diffuse", "color": COLOR.tolist()},
            },
            {
                "type": "sphere",
                "center": AT.tolist(),
                "radius": 0.5,
                "material": {"type": "mirror"},
            },
        ],
    }
    path = folder / "room.json"
    path.write_text(json.dumps(scene))
    return path


def test_capture_writes_a_cross_of_the_lit_room(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    n = 9  # odd: each face's centre texel looks along its axis
    out = tmp_path / "probe.exr"
    at = ",".join(str(v) for v in AT)
    assert (
        main(
            [
                *("capture", str(_scene_file(tmp_path)), "--at", at, "--size", str(n)),
                *("--max-depth", "1", "-o", str(out)),
            ]
        )
        == 0
    )
    assert str(out) in capsys.readouterr().out
    image = oiio.ImageBuf(str(out)).get_pixels(oiio.FLOAT)
    assert image.shape == (3 * n, 4 * n, 3)
    light, ambient, diffuse = (np.array(LIGHT[k]) for k in ("position", "ambient", "diffuse"))
    for face, axis in enumerate(AXES):
        t = min((np.where(axis > 0, HI, LO)[a] - AT[a]) / axis[a] for a in range(3) if axis[a])
        p = AT + t * axis
        to_light = (light - p) / np.linalg.norm(light - p)
        expected = COLOR * (ambient + diffuse * max(np.dot(-axis, to_light), 0.0))
        col, row = CROSS_CELL[face]
        # The EXR holds float32: the float shading of one point, 1e-5.
        got = image[row * n + n // 2, col * n + n // 2]
        np.testing.assert_allclose(got, expected, atol=1e-5, err_msg=f"face {face}")


def test_capture_bad_input_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    scene = str(_scene_file(tmp_path))
    out = str(tmp_path / "probe.exr")
    for argv, field in [
        (["--at", "0,nan,0", "--size", "4"], "--at"),
        (["--at", "0,0", "--size", "4"], "--at"),
        (["--at", "0,0,0", "--size", "4", "--max-depth", "65"], "max_depth"),
    ]:
        assert main(["capture", scene, "-o", out, *argv]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("envmap: error:") and field in err and "\n" not in err, err
    assert not Path(out).exists()
