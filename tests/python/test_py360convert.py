"""Cube maps through py360convert's own e2c / c2e, in each of its cube formats."""

from __future__ import annotations

from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap.imageio import imread, imwrite
from helpers import latlong_dir

py360convert = pytest.importorskip("py360convert")

N = 64


def _direction_latlong(width: int = 2048) -> np.ndarray:
    """An H x W x 3 lat-long image whose RGB is the direction of each texel centre."""
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(width // 2) + 0.5) / (width // 2)
    return latlong_dir(np.stack(np.meshgrid(u, v), -1))


def _cube_dirs(offset: tuple[float, float], denominator: int, n: int = N) -> np.ndarray:
    """(6, n, n, 3) directions of OpenGL face texel (i, j) placed at (s, t) = ((i, j) + offset) / d."""
    ij = np.stack(np.meshgrid(np.arange(n), np.arange(n)), -1).astype(np.float64)
    st = (ij + np.asarray(offset)) / denominator
    return np.stack([envmap.cube_dir(f, st) for f in range(6)])


def _file_image(cube: object, cube_format: str) -> np.ndarray:
    """py360convert's dice (4:3) and horizon (6:1) are images; list and dict become horizon."""
    if cube_format in ("dice", "horizon"):
        return np.asarray(cube)
    faces = cube if cube_format == "list" else [cube[k] for k in "FRBLUD"]
    return np.concatenate(faces, axis=1)


def _py360_arg(image: np.ndarray, cube_format: str) -> object:
    """A saved dice / horizon image in py360convert's in-memory `cube_format`."""
    if cube_format in ("dice", "horizon"):
        return image
    faces = [image[:, k * N : (k + 1) * N] for k in range(6)]
    return faces if cube_format == "list" else dict(zip("FRBLUD", faces))


FORMATS = ["dice", "horizon", "list", "dict"]


@pytest.mark.parametrize("cube_format", FORMATS)
def test_e2c_faces_load_with_the_py360convert_convention(tmp_path: Path, cube_format: str) -> None:
    """e2c samples face column c at c / (N - 1) across the face (numpy linspace, edges included)."""
    cube = py360convert.e2c(_direction_latlong(), face_w=N, cube_format=cube_format)
    image = _file_image(cube, cube_format).astype(np.float32)
    path = tmp_path / "cube.exr"
    imwrite(path, image)
    loaded = envmap.load_envmap(path, convention="py360convert")
    assert np.abs(loaded.data - _cube_dirs((0.0, 0.0), N - 1)).max() < 1e-3  # measured 2.3e-6
    # Saving writes py360convert's arrangement back, bit for bit.
    out = tmp_path / "again.exr"
    loaded.save(
        out, layout="cross" if cube_format == "dice" else "strip", convention="py360convert"
    )
    np.testing.assert_array_equal(imread(out), image)
    if cube_format == "dice":  # the old advice, mirror=True, swaps +X and -X
        assert np.abs(envmap.load_envmap(path, mirror=True).data - loaded.data).max() > 1.0


@pytest.mark.parametrize("cube_format", FORMATS)
def test_saved_faces_read_right_in_c2e(tmp_path: Path, cube_format: str) -> None:
    """c2e reads face column c at c / N (unmirrored) and writes lat-long texel i at i / (W - 1)."""
    # Mirrored, py360convert's column c is OpenGL column N - 1 - c, at s = 1 - c / N = (i + 1) / N.
    cube = envmap.CubeMap(_cube_dirs((1.0, 0.0), N).astype(np.float32))
    path = tmp_path / "out.exr"
    cube.save(path, layout="cross" if cube_format == "dice" else "strip", convention="py360convert")
    arg = _py360_arg(imread(path).astype(np.float64), cube_format)
    latlong = py360convert.c2e(arg, h=256, w=512, mode="bilinear", cube_format=cube_format)
    uv = np.stack(np.meshgrid(np.linspace(0, 1, 512), np.linspace(0, 1, 256)), -1)
    err = np.abs(latlong - latlong_dir(uv))
    # Bilinear error inside the faces; c2e's padding at face edges costs more on a few texels.
    assert np.percentile(err, 99) < 1e-3  # measured 2.3e-4
    assert err.max() < 0.03


def test_py360convert_excludes_mirror_and_vcross(tmp_path: Path) -> None:
    cube = envmap.CubeMap(_cube_dirs((0.5, 0.5), 4, 4).astype(np.float32))
    with pytest.raises(envmap.InvalidInputError, match="mirrors its faces already"):
        cube.save(tmp_path / "a.exr", mirror=True, convention="py360convert")
    with pytest.raises(envmap.InvalidInputError, match="no 'vcross' layout"):
        cube.save(tmp_path / "a.exr", layout="vcross", convention="py360convert")
    with pytest.raises(envmap.InvalidInputError, match="unknown cube convention"):
        cube.save(tmp_path / "a.exr", convention="gl")
