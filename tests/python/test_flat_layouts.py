"""Angular, fisheye and dual-fisheye maps against numpy statements of their conventions."""

from __future__ import annotations

from pathlib import Path

import envmap
import numpy as np
import pytest
from helpers import latlong_dir, unit_vectors


def _direction_latlong(width: int = 512) -> envmap.LatLongMap:
    """A lat-long map whose RGB is the direction of each texel centre."""
    h = width // 2
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(h) + 0.5) / h
    uu, vv = np.meshgrid(u, v)
    return envmap.LatLongMap(latlong_dir(np.stack([uu, vv], -1)).astype(np.float32))


def _disk_points(size: int) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) in [-1, 1] of every texel centre of a size x size photo (y up) and the disk mask."""
    c = (np.arange(size) + 0.5) / size * 2 - 1
    x, y = np.meshgrid(c, -c)
    return np.stack([x, y], -1), x * x + y * y < 0.9


def _angular_ref(p: np.ndarray) -> np.ndarray:
    """Debevec's angular map: centre +z, right +x, up +y, angle = pi * radius."""
    rho = np.linalg.norm(p, axis=-1, keepdims=True)
    phi = np.pi * rho
    return np.concatenate([p * np.sin(phi) / rho, np.cos(phi)], -1)


def _fisheye_ref(p: np.ndarray, fov_deg: float, front: bool = True) -> np.ndarray:
    """Equidistant lens along +z (right = -x) or along -z (right = +x)."""
    rho = np.linalg.norm(p, axis=-1, keepdims=True)
    theta = rho * np.radians(fov_deg) / 2
    a, b = p[..., :1] * np.sin(theta) / rho, p[..., 1:] * np.sin(theta) / rho
    c = np.cos(theta)
    return np.concatenate([-a, b, c] if front else [a, b, -c], -1)


def _err(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.linalg.norm(a - b, axis=-1)))


def test_angular_texels_hold_the_debevec_directions() -> None:
    m = _direction_latlong().to_angular(64)
    assert m.layout == "angular" and m.shape == (64, 64, 3)
    p, inside = _disk_points(64)
    assert _err(m.data[inside], _angular_ref(p)[inside]) < 0.03


@pytest.mark.parametrize("fov", [180.0, 200.0])
def test_fisheye_texels_hold_the_lens_directions(fov: float) -> None:
    m = _direction_latlong().to_fisheye(64, fov)
    assert m.layout == "fisheye" and m.fov == pytest.approx(fov)
    p, inside = _disk_points(64)
    assert _err(m.data[inside], _fisheye_ref(p, fov)[inside]) < 0.03


def test_dual_fisheye_left_is_the_front_lens_and_right_the_back() -> None:
    m = _direction_latlong().to_dual_fisheye(64, 190.0)
    assert m.layout == "dual-fisheye" and m.shape == (64, 128, 3)
    p, inside = _disk_points(64)
    # Each lens writes its whole circle, the overlap beyond 90 degrees included.
    assert _err(m.data[:, :64][inside], _fisheye_ref(p, 190.0, True)[inside]) < 0.03
    assert _err(m.data[:, 64:][inside], _fisheye_ref(p, 190.0, False)[inside]) < 0.03


@pytest.mark.parametrize(
    "make",
    [
        lambda e: e.to_angular(128),
        lambda e: e.to_fisheye(128, 180.0),
        lambda e: e.to_dual_fisheye(128, 190.0),
    ],
    ids=["angular", "fisheye", "dual-fisheye"],
)
def test_sampling_reads_each_direction(make) -> None:
    m = make(_direction_latlong())
    d = unit_vectors(np.random.default_rng(3), 2000)
    if m.layout == "fisheye":
        d = d[d[:, 2] > 0.05]  # the back hemisphere reads the mirror image
    if m.layout == "angular":
        d = d[d[:, 2] > -0.9]  # the rim squeezes the back pole
    got = m.sample(d, filter="bilinear")
    assert _err(got, d) < 0.06


def test_single_fisheye_completes_the_back_by_mirroring() -> None:
    m = _direction_latlong().to_fisheye(64, 180.0)
    d = unit_vectors(np.random.default_rng(4), 500)
    d = d[np.abs(d[:, 2]) > 0.1]
    mirrored = d * np.array([1.0, 1.0, -1.0])
    np.testing.assert_array_equal(m.sample(d, "bilinear"), m.sample(mirrored, "bilinear"))


@pytest.mark.parametrize(
    ("layout", "fov"), [("angular", None), ("fisheye", 150.0), ("dual-fisheye", None)]
)
def test_files_round_trip(tmp_path: Path, layout: str, fov: float | None) -> None:
    env = _direction_latlong(128)
    m = {
        "angular": lambda: env.to_angular(32),
        "fisheye": lambda: env.to_fisheye(32, fov),
        "dual-fisheye": lambda: env.to_dual_fisheye(32),
    }[layout]()
    path = tmp_path / "m.exr"
    m.save(path)  # the map's own layout
    back = envmap.load_envmap(path, layout=layout, fov=fov)
    assert back.layout == layout
    np.testing.assert_array_equal(back.data, m.data)
    d = unit_vectors(np.random.default_rng(5), 100)
    np.testing.assert_array_equal(back.sample(d), m.sample(d))
    if layout == "dual-fisheye":
        assert back.fov == pytest.approx(190.0)


def test_conversions_back_to_latlong_and_cube() -> None:
    env = _direction_latlong(256)
    m = env.to_dual_fisheye(128)
    ll = m.to_latlong(64)
    h = 32
    u = (np.arange(64) + 0.5) / 64
    v = (np.arange(h) + 0.5) / h
    uu, vv = np.meshgrid(u, v)
    assert _err(ll.data, latlong_dir(np.stack([uu, vv], -1))) < 0.06
    cube = m.to_cube(16)
    st = (np.stack(np.meshgrid(np.arange(16), np.arange(16)), -1) + 0.5) / 16
    for face in range(6):
        assert _err(cube.data[face], envmap.cube_dir(face, st)) < 0.03


def test_wrong_shapes_and_fov_are_refused(tmp_path: Path) -> None:
    with pytest.raises(envmap.InvalidInputError, match=r"dual-fisheye map: expected a 2N x N"):
        envmap.DualFisheyeMap(np.zeros((8, 8, 3), np.float32))
    with pytest.raises(envmap.InvalidInputError, match=r"fov must be in \(0, 360\]"):
        envmap.FisheyeMap(np.zeros((8, 8, 3), np.float32), fov=400.0)
    m = _direction_latlong(64).to_angular(16)
    path = tmp_path / "a.exr"
    m.save(path)
    with pytest.raises(envmap.InvalidInputError, match="fov applies to the fisheye"):
        envmap.load_envmap(path, layout="angular", fov=90.0)
    with pytest.raises(envmap.InvalidInputError, match="convert it to fisheye first"):
        m.save(tmp_path / "b.exr", layout="fisheye")
