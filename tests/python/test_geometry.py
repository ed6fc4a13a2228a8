"""envmap.transform and envmap.geometry against formulas written out here in numpy."""

from __future__ import annotations

from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap import geometry, transform

DATA = Path(__file__).resolve().parents[1] / "data"


def gl_rotate(angle_degrees: float, axis: np.ndarray) -> np.ndarray:
    """The matrix printed on the glRotate reference page."""
    x, y, z = np.asarray(axis, float) / np.linalg.norm(axis)
    c, s = np.cos(np.radians(angle_degrees)), np.sin(np.radians(angle_degrees))
    k = 1 - c
    return np.array(
        [
            [x * x * k + c, x * y * k - z * s, x * z * k + y * s, 0],
            [y * x * k + z * s, y * y * k + c, y * z * k - x * s, 0],
            [x * z * k - y * s, y * z * k + x * s, z * z * k + c, 0],
            [0, 0, 0, 1],
        ]
    )


@pytest.mark.parametrize(
    ("angle", "axis"), [(90, (0, 0, 1)), (-45, (1, 0, 0)), (123.4, (1, -2, 3)), (0, (0, 1, 0))]
)
def test_rotate_is_gl_rotate(angle: float, axis: tuple[float, float, float]) -> None:
    m = transform.rotate(angle, axis)
    assert m.dtype == np.float64 and m.shape == (4, 4)
    np.testing.assert_allclose(m, gl_rotate(angle, np.array(axis)), rtol=0, atol=1e-15)


def test_transforms_compose_like_the_matrix_stack() -> None:
    t, s, p = np.array([1.0, -2.0, 0.5]), np.array([2.0, 3.0, -1.0]), np.array([0.3, 0.7, -1.1])
    m = transform.translate(t) @ transform.rotate(30, (0, 1, 0)) @ transform.scale(s)
    expected = t + gl_rotate(30, np.array([0, 1, 0]))[:3, :3] @ (s * p)
    np.testing.assert_allclose(transform.apply(m, p), expected, rtol=0, atol=1e-14)
    np.testing.assert_allclose(
        transform.apply(transform.rotate(90, (0, 0, 1)), [1, 0, 0]), [0, 1, 0], atol=1e-15
    )


def test_transform_rejects_bad_input() -> None:
    with pytest.raises(envmap.InvalidInputError, match="axis"):
        transform.rotate(10, (0, 0, 0))
    with pytest.raises(envmap.InvalidInputError, match="3 numbers"):
        transform.translate((1, 2))
    with pytest.raises(envmap.InvalidInputError, match="finite"):
        transform.scale((1, np.nan, 1))


def test_teapot_data_and_mesh() -> None:
    points, patches = geometry.teapot_data()
    assert points.shape == (306, 3) and patches.shape == (32, 16)
    assert patches.min() == 0 and patches.max() == 305
    vertices, indices, normals = geometry.teapot_mesh(13)
    assert len(indices) == 64 * 13 * 13 - 8 * 13
    native = vertices[:, [0, 2, 1]] * [1, -1, 1]  # y up -> the data's z up: (x, y, z) -> (x, -z, y)
    np.testing.assert_allclose(native.min(0), [-3.0, -2.0, 0.0], atol=1e-5)
    np.testing.assert_allclose(native.max(0), [3.434, 2.0, 3.15], atol=1e-3)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)


def test_vertex_normals_are_area_weighted() -> None:
    v, i, _ = geometry.teapot_mesh(4)
    face = np.cross(v[i[:, 1]] - v[i[:, 0]], v[i[:, 2]] - v[i[:, 0]]).astype(np.float64)
    expected = np.zeros((len(v), 3))
    for k in range(3):
        np.add.at(expected, i[:, k], face)
    expected /= np.linalg.norm(expected, axis=1, keepdims=True)
    np.testing.assert_allclose(geometry.vertex_normals(v, i), expected, atol=1e-5)


def test_shapes() -> None:
    v, i, n = geometry.uv_sphere_mesh(2.0, 16, 8)
    np.testing.assert_allclose(np.linalg.norm(v, axis=1), 2.0, atol=1e-6)
    np.testing.assert_allclose(n, v / 2.0, atol=1e-6)
    v, i, n = geometry.box_mesh((0, 0, 0), (1, 2, 3))
    assert i.shape == (12, 3) and i.dtype == np.int32
    face = np.cross(v[i[:, 1]] - v[i[:, 0]], v[i[:, 2]] - v[i[:, 0]])
    assert np.all((face * n[i[:, 0]]).sum(1) > 0)
    v, i, n = geometry.torus_mesh(1.0, 0.25, 12, 6)
    radial = v * [1, 0, 1]
    centre = radial / np.linalg.norm(radial, axis=1, keepdims=True)
    np.testing.assert_allclose(np.linalg.norm(v - centre, axis=1), 0.25, atol=1e-6)
    v, i, n = geometry.plane_mesh((0, 0, 0), (0, 0, 2), (2, 4), 2)
    assert v.shape == (9, 3) and np.all(n == [0, 0, 1])
    np.testing.assert_allclose(v.min(0), [-1, -2, 0])


def test_load_mesh_and_its_errors(tmp_path: Path) -> None:
    v, i, n = geometry.load_mesh(DATA / "quad.obj")
    assert i.shape == (2, 3) and v.shape == (4, 3)
    np.testing.assert_array_equal(n, np.tile([0, 0, 1], (4, 1)))
    with pytest.raises(envmap.EnvmapFileNotFoundError, match=r"nope\.obj"):
        geometry.load_mesh(tmp_path / "nope.obj")
    with pytest.raises(envmap.EnvmapIOError, match=r"corrupt\.gltf"):
        geometry.load_mesh(DATA / "corrupt.gltf")
    with pytest.raises(envmap.InvalidInputError, match="no triangles"):
        geometry.load_mesh(DATA / "lines.obj")
