"""LatLongMap, CubeMap, SphereMap from Python: sampling, conversions, files and bad input."""

from __future__ import annotations

from pathlib import Path

import envmap
import numpy as np
import OpenImageIO as oiio
import pytest
from helpers import latlong_dir, latlong_uv

from tests.python.test_mapping_conventions import gl_dir

# docs/conventions.md: horizontal cross: +Y above +Z; middle row -X, +Z, +X, -Z; -Y below +Z.
# face -> (column, row) in units of the face size.
CROSS_CELLS = {2: (1, 0), 1: (0, 1), 4: (1, 1), 0: (2, 1), 5: (3, 1), 3: (1, 2)}


def face_centres(n: int) -> np.ndarray:
    """(6, n, n, 3) texel-centre directions from the OpenGL table's inverse."""
    j, i = np.mgrid[0:n, 0:n]
    st = np.stack([(i + 0.5) / n, (j + 0.5) / n], -1)
    return np.stack([gl_dir(f, st) for f in range(6)])


def random_faces(rng: np.random.Generator, n: int, c: int = 3) -> np.ndarray:
    return rng.uniform(-1.0, 4.0, size=(6, n, n, c)).astype(np.float32)


# ---- the objects ----


def test_data_is_a_read_only_view_of_the_map(rng: np.random.Generator) -> None:
    image = rng.uniform(size=(8, 16, 3)).astype(np.float32)
    m = envmap.LatLongMap(image)
    a, b = m.data, m.data
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]  # no copies
    np.testing.assert_array_equal(a, image)
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0, 0] = 1.0
    faces = random_faces(rng, 5, 4)
    c = envmap.CubeMap(faces)
    assert c.data.shape == (6, 5, 5, 4) and c.shape == (6, 5, 5, 4)
    assert c.data.__array_interface__["data"][0] == c.data.__array_interface__["data"][0]
    np.testing.assert_array_equal(c.data, faces)
    s = envmap.SphereMap(image[:, :8])
    assert s.shape == (8, 8, 3) and s.layout == "sphere"
    assert (m.layout, c.layout) == ("latlong", "cube")
    assert repr(m).startswith("LatLongMap(8x16x3, layout=latlong, range=[")
    assert repr(c).startswith("CubeMap(6x5x5x4, layout=cube, range=[")
    del m
    assert a[0, 0, 0] == image[0, 0, 0]  # the view keeps the map alive


def test_sampling_returns_float32_with_the_maps_channels(rng: np.random.Generator) -> None:
    m = envmap.CubeMap(random_faces(rng, 4, 1)[..., 0])  # (6, N, N) -> 1 channel
    out = m.sample(rng.normal(size=(2, 7, 3)))
    assert out.shape == (2, 7, 1) and out.dtype == np.float32
    assert envmap.LatLongMap(np.ones((4, 8, 4))).sample(np.array([0.0, 0, 1])).shape == (4,)


def test_nearest_and_bilinear_read_texel_values_at_texel_centres(rng: np.random.Generator) -> None:
    n = 6
    faces = random_faces(rng, n)
    cube = envmap.CubeMap(faces)
    d = face_centres(n)
    np.testing.assert_array_equal(cube.sample(d, "nearest"), faces)
    np.testing.assert_allclose(cube.sample(d, "bilinear"), faces, atol=2e-5)
    w, h = 32, 16
    image = rng.uniform(size=(h, w, 3)).astype(np.float32)
    j, i = np.mgrid[0:h, 0:w]
    dll = latlong_dir(np.stack([(i + 0.5) / w, (j + 0.5) / h], -1))
    ll = envmap.LatLongMap(image)
    np.testing.assert_array_equal(ll.sample(dll, "nearest"), image)
    np.testing.assert_allclose(ll.sample(dll, "bilinear"), image, atol=2e-4)


def test_bilinear_is_linear_between_lat_long_texel_centres() -> None:
    # Halfway between texel centres (i, j) and (i + 1, j) reads their mean; u wraps at the seam.
    w, h = 8, 4
    image = np.arange(w * h, dtype=np.float32).reshape(h, w, 1)
    m = envmap.LatLongMap(image)
    for i in range(w):
        uv = np.array([(i + 1.0) / w, 2.5 / h])
        expected = 0.5 * (image[2, i, 0] + image[2, (i + 1) % w, 0])
        assert m.sample(latlong_dir(uv))[0] == pytest.approx(expected, abs=1e-4)


def test_trilinear_lod_and_cone_angle(rng: np.random.Generator) -> None:
    image = rng.uniform(size=(64, 128, 3)).astype(np.float32)
    m = envmap.LatLongMap(image)
    assert m.mip_levels == 8
    d = rng.normal(size=(100, 3))
    top = m.sample(d, "trilinear", lod=7)
    np.testing.assert_allclose(top, np.broadcast_to(image.mean(axis=(0, 1)), top.shape), atol=1e-5)
    lods = rng.uniform(0, 7, size=100)
    per = m.sample(d, "trilinear", lod=lods)
    for k in (0, 50, 99):
        np.testing.assert_array_equal(per[k], m.sample(d[k], "trilinear", lod=float(lods[k])))
    # A cone of 4 texel angles is lod 2 at the equator (y = 0).
    eq = np.array([[1.0, 0.0, 0.3]])
    np.testing.assert_allclose(
        m.sample(eq, "trilinear", cone_angle=4 * m.texel_angle),
        m.sample(eq, "trilinear", lod=2.0),
        atol=1e-3,
    )


def test_lods_beyond_the_last_level_read_the_last_level(rng: np.random.Generator) -> None:
    # A lod past INT_MAX once became a negative level index (a crash) in batched bilinear reads.
    image = rng.uniform(size=(64, 128, 3)).astype(np.float32)
    m = envmap.LatLongMap(image)
    d = rng.normal(size=(20, 3))
    mean = np.broadcast_to(image.mean(axis=(0, 1)), (20, 3))
    for filter in ("nearest", "bilinear", "trilinear"):
        for lod in (1e30, 3e9, 7.0):
            np.testing.assert_allclose(m.sample(d, filter, lod=lod), mean, atol=1e-5)


def test_conversions_report_progress(rng: np.random.Generator) -> None:
    m = envmap.LatLongMap(rng.uniform(size=(64, 128, 3)).astype(np.float32))
    seen: list[float] = []
    cube = m.to_cube(32, progress=seen.append)
    assert seen and seen[-1] == 1.0 and all(0 <= f <= 1 for f in seen)
    assert isinstance(cube, envmap.CubeMap)
    assert isinstance(cube.to_sphere(16), envmap.SphereMap)
    assert isinstance(cube.to_latlong(64), envmap.LatLongMap)


# ---- anti-aliasing ----


def area_average_reference(image: np.ndarray, n: int, k: int = 16) -> np.ndarray:
    """Each 64^2 face texel as the mean of k x k nearest lat-long reads over its solid angle."""
    h, w = image.shape[:2]
    a = (np.arange(k) + 0.5) / k
    out = np.zeros((6, n, n))
    jj, ii, bb, aa = np.meshgrid(np.arange(n), np.arange(n), a, a, indexing="ij")
    st = np.stack([(ii + aa) / n, (jj + bb) / n], -1)
    for f in range(6):
        uv = latlong_uv(gl_dir(f, st))
        x = np.minimum((uv[..., 0] * w).astype(int), w - 1)
        y = np.minimum((uv[..., 1] * h).astype(int), h - 1)
        out[f] = image[y, x, 0].mean(axis=(2, 3))
    return out


def test_downsizing_does_not_alias() -> None:
    # A 4096 x 2048 map of 4-texel checks (plus a gradient) becomes 64^2 faces: each output
    # texel covers ~20 x 20 source texels, so an unfiltered read aliases the checks into moire.
    w, h, n = 4096, 2048, 64
    j, i = np.mgrid[0:h, 0:w]
    image = (np.where((i // 4 + j // 4) % 2 == 0, 0.1, 0.9) + 0.3 * j / h).astype(np.float32)[
        ..., None
    ]
    ours = envmap.LatLongMap(image).to_cube(n).data[..., 0]
    reference = area_average_reference(image, n)
    naive = envmap.LatLongMap(image).sample(face_centres(n), "bilinear")[..., 0]
    err, naive_err = np.abs(ours - reference), np.abs(naive - reference)
    # The 16 x 16 reference is itself a discrete estimate: against a 32 x 32 one it differs by
    # 0.007 on average, 0.034 at the 99th percentile and 0.07 at worst (measured once). Ours must
    # agree with it about as well on average and at the 99th percentile (measured: 0.007, 0.033);
    # its worst texels (0.15) are at the poles, where lat-long texels are narrow along u and the
    # isotropic mip level (chosen from their height) filters less along parallels. The naive
    # read is 0.32 off on average.
    print(
        f"mean {err.mean():.4f} p99 {np.quantile(err, 0.99):.4f} max {err.max():.4f}; naive {naive_err.mean():.4f}"
    )
    assert err.mean() < 0.015
    assert np.quantile(err, 0.99) < 0.06
    assert err.max() < 0.2
    assert naive_err.mean() > 20 * err.mean()
    # No shimmer: turning the environment by one source texel (0.09 degrees) barely moves the
    # output (measured: 0.005 on average, 0.12 at worst, at the poles as above), while the naive
    # read flips checks (0.14 on average, 0.8 at worst).
    rolled = envmap.LatLongMap(np.roll(image, 1, axis=1))
    change = np.abs(rolled.to_cube(n).data[..., 0] - ours)
    naive_change = np.abs(rolled.sample(face_centres(n), "bilinear")[..., 0] - naive)
    print(
        f"shimmer mean {change.mean():.4f} max {change.max():.4f}; naive {naive_change.mean():.4f}"
    )
    assert change.mean() < 0.01 and change.max() < 0.2
    assert naive_change.mean() > 10 * change.mean()


# ---- files ----


@pytest.mark.parametrize("layout", ["cross", "vcross", "strip", "faces"])
def test_cube_layouts_round_trip_bit_exactly(
    tmp_path: Path, rng: np.random.Generator, layout: str
) -> None:
    cube = envmap.CubeMap(random_faces(rng, 6))
    path = tmp_path / (f"{layout}_{{face}}.exr" if layout == "faces" else f"{layout}.exr")
    cube.save(str(path), layout=layout)
    back = envmap.load_envmap(path)
    assert isinstance(back, envmap.CubeMap)
    np.testing.assert_array_equal(back.data, cube.data)


def test_latlong_and_sphere_round_trip_bit_exactly(
    tmp_path: Path, rng: np.random.Generator
) -> None:
    ll = envmap.LatLongMap(rng.uniform(size=(16, 32, 3)).astype(np.float32))
    ll.save(tmp_path / "ll.exr")
    back = envmap.load_envmap(tmp_path / "ll.exr")
    assert isinstance(back, envmap.LatLongMap)
    np.testing.assert_array_equal(back.data, ll.data)
    sphere = ll.to_sphere(20)
    sphere.save(str(tmp_path / "s.exr"))
    s2 = envmap.load_envmap(tmp_path / "s.exr", layout="sphere")
    assert isinstance(s2, envmap.SphereMap)
    np.testing.assert_array_equal(s2.data, sphere.data)


def test_the_cross_file_is_laid_out_as_designed(tmp_path: Path, rng: np.random.Generator) -> None:
    # Read back by OpenImageIO's own Python reader, not ours.
    n = 5
    faces = random_faces(rng, n)
    envmap.CubeMap(faces).save(str(tmp_path / "c.exr"), layout="cross")
    pixels = oiio.ImageInput.open(str(tmp_path / "c.exr")).read_image("float")
    assert pixels.shape == (3 * n, 4 * n, 3)
    for f, (col, row) in CROSS_CELLS.items():
        np.testing.assert_array_equal(
            pixels[row * n : (row + 1) * n, col * n : (col + 1) * n], faces[f]
        )
    for col, row in [(0, 0), (2, 0), (3, 0), (0, 2), (2, 2), (3, 2)]:
        assert not pixels[row * n : (row + 1) * n, col * n : (col + 1) * n].any()


def test_mirror_flips_every_face_left_right(tmp_path: Path, rng: np.random.Generator) -> None:
    faces = random_faces(rng, 4)
    envmap.CubeMap(faces).save(str(tmp_path / "f_{face}.exr"))
    mirrored = envmap.load_envmap(str(tmp_path / "f_{face}.exr"), mirror=True)
    np.testing.assert_array_equal(mirrored.data, faces[:, :, ::-1])


def test_detect_layout() -> None:
    assert envmap.environment_maps.detect_layout(2048, 1024) == "latlong"
    assert envmap.environment_maps.detect_layout(1024, 768) == "cross"
    assert envmap.environment_maps.detect_layout(768, 1024) == "vcross"
    assert envmap.environment_maps.detect_layout(3072, 512) == "strip"
    with pytest.raises(envmap.InvalidInputError, match="1000x600"):
        envmap.environment_maps.detect_layout(1000, 600)


def test_unknown_shape_names_the_file_and_the_accepted_shapes(tmp_path: Path) -> None:
    path = tmp_path / "odd.exr"
    envmap.imwrite(str(path), np.zeros((20, 30, 3), np.float32))
    with pytest.raises(envmap.InvalidInputError) as info:
        envmap.load_envmap(path)
    message = str(info.value)
    for needle in (str(path), "30x20", "2:1", "4:3", "3:4", "6:1", "{face}", "sphere"):
        assert needle in message
    with pytest.raises(envmap.EnvmapFileNotFoundError):
        envmap.load_envmap(tmp_path / "missing.exr")
    with pytest.raises(envmap.InvalidInputError, match="layout"):
        envmap.load_envmap(path, layout="hcross")


# ---- bad input ----


@pytest.mark.parametrize(
    "call, needle",
    [
        (lambda: envmap.LatLongMap(np.zeros((4, 8, 3), np.int32)), "image"),
        (lambda: envmap.LatLongMap(np.zeros((4, 8, 7), np.float32)), "channels"),
        (lambda: envmap.CubeMap(np.zeros((6, 4, 5, 3), np.float32)), "faces"),
        (lambda: envmap.CubeMap(np.zeros((5, 4, 4, 3), np.float32)), "faces"),
        (lambda: envmap.CubeMap(np.zeros((6, 4, 4, 3), np.uint8)), "faces"),
        (lambda: envmap.SphereMap(np.zeros((4, 8, 3), np.float32)), "square"),
        (lambda: envmap.SphereMap(np.zeros((4, 4, 3), np.float32), view=np.eye(3) * 2), "view"),
        (lambda: envmap.SphereMap(np.zeros((4, 4, 3), np.float32), view=np.eye(4)), "view"),
        (lambda: envmap.LatLongMap(np.ones((4, 8, 3))).sample(np.zeros((2, 3))), "dirs"),
        (lambda: envmap.LatLongMap(np.ones((4, 8, 3))).sample(np.array([np.nan, 0, 1])), "dirs"),
        (lambda: envmap.LatLongMap(np.ones((4, 8, 3))).sample(np.ones((2, 2))), "dirs"),
        (lambda: envmap.LatLongMap(np.ones((4, 8, 3))).sample(np.ones((2, 3), np.int64)), "dirs"),
        (
            lambda: envmap.LatLongMap(np.ones((4, 8, 3))).sample(np.ones(3), filter="cubic"),
            "trilinear",
        ),
        (
            lambda: envmap.LatLongMap(np.ones((4, 8, 3))).sample(np.ones((2, 3)), lod=np.ones(3)),
            "lod",
        ),
        (lambda: envmap.LatLongMap(np.ones((4, 8, 3))).to_latlong(7), "even"),
        (lambda: envmap.LatLongMap(np.ones((4, 8, 3))).to_cube(0), "cube face size"),
        (lambda: envmap.LatLongMap(np.ones((4, 8, 3))).to_sphere(10**6), "sphere map size"),
        (lambda: envmap.LatLongMap(np.ones((4, 8, 3))).save("x.exr", layout="cross"), "convert"),
    ],
)
def test_bad_input_is_named(call: object, needle: str) -> None:
    with pytest.raises(envmap.InvalidInputError) as info:
        call()  # type: ignore[operator]
    assert needle in str(info.value)
