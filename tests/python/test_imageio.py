"""envmap.imread / imwrite against an independent reader and writer: the OpenImageIO wheel.

The wheel (``import OpenImageIO``) is a separate build of OpenImageIO with its own codecs; the
sRGB codes we expect are computed here in numpy from the IEC 61966-2-1 formula.
"""

from __future__ import annotations

import re
from pathlib import Path

import envmap
import numpy as np
import OpenImageIO as oiio
import pytest
from envmap.imageio import imread_channels


def srgb_encode(linear: np.ndarray) -> np.ndarray:
    """Linear -> sRGB in float64, exact piecewise curve."""
    v = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)


def srgb_decode(code: np.ndarray) -> np.ndarray:
    c = np.asarray(code, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def expected_codes(image: np.ndarray, alpha: int | None) -> np.ndarray:
    """The 8-bit codes envmap must store: nearest sRGB code; alpha linear."""
    codes = np.rint(srgb_encode(image) * 255)
    if alpha is not None:
        codes[..., alpha] = np.rint(np.clip(image[..., alpha], 0, 1) * 255)
    return codes.astype(np.uint8)


def wheel_read(path: Path, fmt: str = "float") -> tuple[np.ndarray, oiio.ImageSpec]:
    """Reads with the wheel, alpha as stored (no premultiplication)."""
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    inp = oiio.ImageInput.open(str(path), config)
    assert inp is not None, oiio.geterror()
    spec = inp.spec()
    pixels = inp.read_image(fmt)
    inp.close()
    return np.asarray(pixels).reshape(spec.height, spec.width, spec.nchannels), spec


def wheel_write(path: Path, pixels: np.ndarray, fmt: str, **attributes: object) -> None:
    out = oiio.ImageOutput.create(str(path))
    assert out is not None, oiio.geterror()
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], fmt)
    spec.attribute("oiio:UnassociatedAlpha", 1)
    for key, value in attributes.items():
        spec.attribute(key.replace("_", ":", 1), value)
    assert out.open(str(path), spec), out.geterror()
    assert out.write_image(pixels), out.geterror()
    out.close()


def smooth(h: int = 48, w: int = 64) -> np.ndarray:
    y, x = np.mgrid[0:h, 0:w]
    u, v = (x + 0.5) / w, (y + 0.5) / h
    rgb = [0.2 + 0.6 * u, 0.3 + 0.5 * v, 0.5 + 0.3 * np.sin(3 * u + v)]
    return np.stack(rgb, axis=-1).astype(np.float32)


# ---- our files, read by the wheel ----


@pytest.mark.parametrize("ext", ["exr", "tif"])
@pytest.mark.parametrize("channels", [1, 3, 4, 6])
def test_float_files_hold_our_values_exactly(
    tmp_path: Path, rng: np.random.Generator, ext: str, channels: int
) -> None:
    image = rng.uniform(-3, 40, size=(9, 11, channels)).astype(np.float32)
    envmap.imwrite(tmp_path / f"a.{ext}", image)
    theirs, spec = wheel_read(tmp_path / f"a.{ext}")
    assert spec.format == oiio.FLOAT
    np.testing.assert_array_equal(theirs, image)
    np.testing.assert_array_equal(envmap.imread(tmp_path / f"a.{ext}"), image)


def test_exr_channel_names_reach_the_wheel(tmp_path: Path, rng: np.random.Generator) -> None:
    names = ["R", "G", "B", "A", "depth.Z", "normal.X", "normal.Y", "normal.Z"]
    image = rng.normal(size=(4, 5, 8)).astype(np.float32)
    envmap.imwrite(tmp_path / "aov.exr", image, channel_names=names)
    theirs, spec = wheel_read(tmp_path / "aov.exr")
    assert sorted(spec.channelnames) == sorted(names)
    ours, our_names = imread_channels(tmp_path / "aov.exr")
    assert our_names == list(spec.channelnames)
    for k, name in enumerate(names):
        j = our_names.index(name)
        np.testing.assert_array_equal(theirs[..., j], image[..., k], err_msg=name)
        np.testing.assert_array_equal(ours[..., j], image[..., k], err_msg=name)


@pytest.mark.parametrize(
    ("ext", "channels"),
    [("png", 1), ("png", 2), ("png", 3), ("png", 4), ("bmp", 1), ("bmp", 3), ("bmp", 4)],
)
def test_8bit_files_store_the_nearest_srgb_code(
    tmp_path: Path, rng: np.random.Generator, ext: str, channels: int
) -> None:
    image = rng.uniform(-0.1, 1.1, size=(10, 13, channels)).astype(np.float32)
    envmap.imwrite(tmp_path / f"a.{ext}", image)
    raw, spec = wheel_read(tmp_path / f"a.{ext}", "uint8")
    assert spec.format == oiio.UINT8
    alpha = {2: 1, 4: 3}.get(channels)
    np.testing.assert_array_equal(raw, expected_codes(image, alpha))
    # Our reader decodes those codes with the sRGB curve (alpha linearly); 1e-6 is float32.
    want = srgb_decode(raw / 255.0)
    if alpha is not None:
        want[..., alpha] = raw[..., alpha] / 255.0
    np.testing.assert_allclose(envmap.imread(tmp_path / f"a.{ext}"), want, atol=1e-6, rtol=0)


def test_jpeg_is_close_to_its_input_and_to_the_wheel(tmp_path: Path) -> None:
    image = smooth()
    envmap.imwrite(tmp_path / "a.jpg", image)
    raw, _ = wheel_read(tmp_path / "a.jpg", "uint8")
    # Lossy: on this smooth image at the default quality, within 8 codes anywhere and 1.5 on
    # average (measured 3.3 and 0.6), in sRGB codes.
    error = np.abs(raw - srgb_encode(image) * 255)
    assert error.max() <= 8 and error.mean() <= 1.5, (error.max(), error.mean())
    # Two builds of libjpeg may differ by one code in the inverse DCT.
    ours = srgb_encode(envmap.imread(tmp_path / "a.jpg")) * 255
    assert np.abs(ours - raw).max() <= 1.0 + 1e-3


def test_hdr_within_rgbe_precision(tmp_path: Path, rng: np.random.Generator) -> None:
    image = rng.uniform(0.001, 500, size=(7, 9, 3)).astype(np.float32)
    envmap.imwrite(tmp_path / "a.hdr", image)
    theirs, _ = wheel_read(tmp_path / "a.hdr")
    # A shared 8-bit-mantissa exponent: every channel within max(RGB) / 128 (one mantissa step).
    bound = image.max(axis=-1, keepdims=True) / 128
    assert np.all(np.abs(theirs - image) <= bound), np.abs(theirs - image).max()
    np.testing.assert_array_equal(envmap.imread(tmp_path / "a.hdr"), theirs)


# ---- the wheel's files, read by us ----


def test_reads_8_and_16_bit_files_with_the_srgb_curve(tmp_path: Path) -> None:
    ramp8 = np.arange(256, dtype=np.uint8).reshape(1, 256, 1)
    ramp16 = np.arange(0, 65536, 97, dtype=np.uint16).reshape(1, -1, 1)
    for name, raw, fmt, scale in [
        ("r8.png", ramp8, "uint8", 255.0),
        ("r8.tif", ramp8, "uint8", 255.0),
        ("r16.png", ramp16, "uint16", 65535.0),
        ("r16.tif", ramp16, "uint16", 65535.0),
    ]:
        wheel_write(tmp_path / name, raw, fmt)
        np.testing.assert_allclose(
            envmap.imread(tmp_path / name),
            srgb_decode(raw / scale),
            atol=1e-7,
            rtol=0,
            err_msg=name,
        )


def test_reads_the_colour_space_a_png_declares(tmp_path: Path) -> None:
    raw = np.array([0, 1, 64, 128, 254, 255], dtype=np.uint8).reshape(1, 6, 1)
    wheel_write(tmp_path / "g.png", raw, "uint8", oiio_ColorSpace="g22_rec709", oiio_Gamma=2.2)
    # A gAMA chunk of 1/2.2 (stored with 5 decimals, hence 1e-4): a pure power law.
    np.testing.assert_allclose(envmap.imread(tmp_path / "g.png"), (raw / 255.0) ** 2.2, atol=1e-4)
    wheel_write(tmp_path / "l.png", raw, "uint8", oiio_ColorSpace="lin_rec709")
    np.testing.assert_allclose(envmap.imread(tmp_path / "l.png"), raw / 255.0, atol=1e-7)


def test_reads_wheel_rgba_png_without_premultiplying(tmp_path: Path) -> None:
    raw = np.array([[[200, 100, 50, 0], [200, 100, 50, 128]]], dtype=np.uint8)
    wheel_write(tmp_path / "a.png", raw, "uint8")
    ours = envmap.imread(tmp_path / "a.png")
    np.testing.assert_allclose(ours[..., :3], srgb_decode(raw[..., :3] / 255.0), atol=1e-7)
    np.testing.assert_allclose(ours[..., 3], raw[..., 3] / 255.0, atol=1e-7)


def test_reads_wheel_half_and_float_exr_and_hdr(tmp_path: Path, rng: np.random.Generator) -> None:
    image = rng.uniform(0, 20, size=(6, 8, 3)).astype(np.float32)
    wheel_write(tmp_path / "h.exr", image.astype(np.float16), "half")
    np.testing.assert_array_equal(envmap.imread(tmp_path / "h.exr"), image.astype(np.float16))
    wheel_write(tmp_path / "f.exr", image, "float")
    np.testing.assert_array_equal(envmap.imread(tmp_path / "f.exr"), image)
    wheel_write(tmp_path / "w.hdr", image, "float")
    theirs, _ = wheel_read(tmp_path / "w.hdr")
    np.testing.assert_array_equal(envmap.imread(tmp_path / "w.hdr"), theirs)


# ---- the Python surface ----


def test_accepts_paths_2d_arrays_and_float64(tmp_path: Path, rng: np.random.Generator) -> None:
    grey = rng.uniform(0, 1, size=(5, 4))  # float64, H x W
    envmap.imwrite(str(tmp_path / "g.exr"), grey)
    back = envmap.imread(tmp_path / "g.exr")
    assert back.shape == (5, 4, 1) and back.dtype == np.float32
    np.testing.assert_array_equal(back[..., 0], grey.astype(np.float32))
    assert envmap.imageio.is_linear_format("x.EXR") and not envmap.imageio.is_linear_format("x.png")


@pytest.mark.parametrize(
    "bad",
    [np.zeros((4, 4, 3), np.uint8), np.zeros(5, np.float32), np.zeros((2, 2, 2, 2), np.float32)],
)
def test_rejects_arrays_that_are_not_float_images(tmp_path: Path, bad: np.ndarray) -> None:
    with pytest.raises(envmap.InvalidInputError):
        envmap.imwrite(tmp_path / "a.exr", bad)
    assert list(tmp_path.iterdir()) == []


# ---- errors and atomic writes ----


def test_errors_map_to_envmap_types(tmp_path: Path) -> None:
    missing = tmp_path / "missing.png"
    with pytest.raises(envmap.EnvmapFileNotFoundError, match=re.escape(str(missing))):
        envmap.imread(missing)
    (tmp_path / "corrupt.exr").write_bytes(b"not an exr at all" * 10)
    with pytest.raises(envmap.EnvmapIOError, match=re.escape("corrupt.exr: cannot read image")):
        envmap.imread(tmp_path / "corrupt.exr")
    (tmp_path / "empty.png").write_bytes(b"")
    with pytest.raises(envmap.EnvmapIOError, match=re.escape("empty.png")):
        envmap.imread(tmp_path / "empty.png")
    envmap.imwrite(tmp_path / "whole.png", smooth())
    data = (tmp_path / "whole.png").read_bytes()
    (tmp_path / "cut.png").write_bytes(data[: len(data) // 2])
    with pytest.raises(envmap.EnvmapIOError, match=re.escape("cut.png")):
        envmap.imread(tmp_path / "cut.png")
    with pytest.raises(envmap.InvalidInputError, match=r"supported: \.exr"):
        envmap.imwrite(tmp_path / "a.gif", smooth())  # reading goes by content
    with pytest.raises(envmap.EnvmapIOError, match="does not exist"):
        envmap.imwrite(tmp_path / "no" / "a.exr", smooth())
    assert isinstance(envmap.EnvmapFileNotFoundError("x"), FileNotFoundError)


def test_failed_writes_leave_no_partial_or_temporary_file(tmp_path: Path) -> None:
    image = smooth()
    envmap.imwrite(tmp_path / "keep.png", image)
    before = (tmp_path / "keep.png").read_bytes()
    with pytest.raises(envmap.InvalidInputError, match="5 channels"):
        envmap.imwrite(tmp_path / "keep.png", np.zeros((4, 4, 5), np.float32))
    with pytest.raises(envmap.InvalidInputError, match="channel names"):
        envmap.imwrite(tmp_path / "keep.png", image, channel_names=["R", "G", "B"])
    (tmp_path / "dir.exr").mkdir()  # the final rename fails: a folder is in the way
    with pytest.raises(envmap.EnvmapIOError, match=re.escape("dir.exr")):
        envmap.imwrite(tmp_path / "dir.exr", image)
    with pytest.raises(envmap.EnvmapIOError):  # the temporary name is too long to create
        envmap.imwrite(tmp_path / ("x" * 240 + ".exr"), image)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dir.exr", "keep.png"]
    assert (tmp_path / "keep.png").read_bytes() == before
    assert list((tmp_path / "dir.exr").iterdir()) == []
