"""Meshes without normals get crease-angle normals (default 60 degrees)."""

from __future__ import annotations

import json
from pathlib import Path

import envmap
import numpy as np
import pytest
from helpers import sky_latlong

CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], np.float64)
# Two counter-clockwise (seen from outside) triangles per face of the cube [-1, 1]^3.
QUADS = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
TRIANGLES = np.array([t for a, b, c, d in QUADS for t in ((a, b, c), (a, c, d))], np.int32)


def _obj(tmp_path: Path) -> Path:
    """An OBJ cube of 8 shared vertices and no normals."""
    path = tmp_path / "cube.obj"
    lines = [f"v {x:g} {y:g} {z:g}" for x, y, z in CORNERS]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in TRIANGLES]
    path.write_text("\n".join(lines) + "\n")
    return path


def _normals(scene: envmap.Scene) -> np.ndarray:
    camera = envmap.Camera.look_at((3.0, 2.5, 4.0), (0, 0, 0), fov_y=40, width=48, height=48)
    result = envmap.render(scene, camera, mode="raytrace", aovs=("normal", "object_id"))
    return result["normal"][result["object_id"] >= 0]


def _scene() -> envmap.Scene:
    return envmap.Scene(sky_latlong(32))


def test_an_obj_cube_without_normals_renders_six_flat_normals(tmp_path: Path) -> None:
    scene = _scene()
    scene.add_mesh_file(_obj(tmp_path), envmap.Mirror())
    normals = _normals(scene)
    assert len(normals) > 500
    # Every hit normal is exactly one of the three visible axes, each seen.
    axes = {tuple(n) for n in np.round(normals, 6)}
    assert axes == {(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)}
    np.testing.assert_array_equal(np.abs(normals).max(axis=-1), 1.0)


def test_180_degrees_reproduces_the_smooth_normals(tmp_path: Path) -> None:
    smooth_file = _scene()
    smooth_file.add_mesh_file(_obj(tmp_path), envmap.Mirror(), crease_angle=180)
    # The old smooth normals, restated: per vertex the sum of its triangles' cross products.
    p = CORNERS[TRIANGLES]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    smooth = np.zeros_like(CORNERS)
    for k in range(3):
        np.add.at(smooth, TRIANGLES[:, k], cross)
    smooth /= np.linalg.norm(smooth, axis=-1, keepdims=True)
    explicit = _scene()
    explicit.add_mesh(CORNERS, TRIANGLES, envmap.Mirror(), normals=smooth)
    np.testing.assert_allclose(_normals(smooth_file), _normals(explicit), atol=1e-6)
    inline = _scene()
    inline.add_mesh(CORNERS, TRIANGLES, envmap.Mirror(), crease_angle=180)
    np.testing.assert_allclose(_normals(inline), _normals(explicit), atol=1e-6)
    flat = _scene()
    flat.add_mesh(CORNERS, TRIANGLES, envmap.Mirror())  # default 60: flat on a cube
    assert np.abs(_normals(flat)).max(axis=-1).min() == 1.0


def test_scene_files_read_and_write_crease_angle(tmp_path: Path) -> None:
    obj = _obj(tmp_path)
    doc = {
        "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "width": 8, "height": 8},
        "environment": {"builtin": "sky", "width": 32},
        "objects": [
            {
                "type": "mesh_file",
                "path": str(obj),
                "material": {"type": "mirror"},
                "crease_angle": 180,
            },
            {
                "type": "mesh",
                "vertices": CORNERS.tolist(),
                "indices": TRIANGLES.tolist(),
                "material": {"type": "mirror"},
                "crease_angle": 0,
            },
        ],
    }
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(doc))
    loaded = envmap.load_scene(path)
    out = tmp_path / "again.json"
    envmap.save_scene(out, loaded.scene, loaded.camera)
    written = json.loads(out.read_text())["objects"]
    assert [o["crease_angle"] for o in written] == [180, 0]
    doc["objects"][0]["crease_angle"] = -1
    path.write_text(json.dumps(doc))
    with pytest.raises(envmap.InvalidInputError, match=r"crease_angle.*\[0, 180\]"):
        envmap.load_scene(path)
