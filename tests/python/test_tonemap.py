"""Exposure and tone curves: ``envmap.tonemap`` and ``envmap.imwrite(..., exposure=, tonemap=)``
against numpy statements of the formulas (cpp/envmap/image/tonemap.h), the PNG codes read back
by the independent OpenImageIO wheel, automatic exposure at the stated percentile, and linear
files (EXR) left bit for bit as given."""

from __future__ import annotations

from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap.errors import InvalidInputError
from envmap.plot import srgb_encode
from envmap.plot import tonemap as plot_tonemap
from helpers import wheel_read


def _hable_partial(x: np.ndarray) -> np.ndarray:
    a, b, c, d, e, f = 0.15, 0.50, 0.10, 0.20, 0.02, 0.30
    return (x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f) - e / f


# The curves as tonemap.h states them, in float64, for exposed values c >= 0.
CURVES = {
    "clip": lambda c: np.minimum(c, 1.0),
    "reinhard": lambda c: c / (1.0 + c),
    "aces": lambda c: np.clip(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0),
    "hable": lambda c: np.clip(_hable_partial(2.0 * c) / _hable_partial(11.2), 0.0, 1.0),
}


def expected(image: np.ndarray, exposure: float, curve: str) -> np.ndarray:
    """Display values (before sRGB) of a linear image: 2^exposure, then the curve."""
    c = np.maximum(np.nan_to_num(np.asarray(image, np.float64), nan=0.0), 0.0) * 2.0**exposure
    return CURVES[curve](c)


def radiance(rng: np.random.Generator, shape: tuple[int, ...] = (16, 24, 3)) -> np.ndarray:
    """HDR values spanning 2^-6 .. 2^6, log-uniform, with some exact zeros."""
    image = np.exp2(rng.uniform(-6.0, 6.0, size=shape)).astype(np.float32)
    image[0, :3] = 0.0
    return image


@pytest.mark.parametrize("curve", list(CURVES))
@pytest.mark.parametrize("exposure", [0.0, -1.5, 2.0])
def test_tonemap_matches_the_formulas(
    curve: str, exposure: float, rng: np.random.Generator
) -> None:
    image = radiance(rng)
    ours = envmap.tonemap(image, exposure, curve)
    assert ours.dtype == np.float32 and ours.shape == image.shape
    np.testing.assert_allclose(ours, expected(image, exposure, curve), rtol=2e-6, atol=2e-7)
    assert ours.min() >= 0.0 and ours.max() <= 1.0


def test_curves_differ_where_they_should() -> None:
    """Guards the numpy statements themselves: each curve gives its own values at 0.5 and 4."""
    c = np.array([0.5, 4.0])
    values = {name: tuple(np.round(f(c), 6)) for name, f in CURVES.items()}
    assert values["clip"] == (0.5, 1.0)
    assert values["reinhard"] == (round(1 / 3, 6), 0.8)
    assert len(set(values.values())) == 4


@pytest.mark.parametrize("curve", list(CURVES))
def test_png_codes_are_the_srgb_encoded_curve(
    curve: str, tmp_path: Path, rng: np.random.Generator
) -> None:
    image = radiance(rng)
    path = tmp_path / f"{curve}.png"
    envmap.imwrite(path, image, exposure=-1.0, tonemap=curve)
    codes = wheel_read(path, "uint8").astype(np.float64)
    want = 255.0 * srgb_encode(expected(image, -1.0, curve))
    assert np.abs(codes - want).max() <= 0.5 + 1e-3


def test_jpeg_and_bmp_are_tone_mapped_too(tmp_path: Path) -> None:
    image = np.full((8, 8, 3), 3.0, np.float32)  # reinhard: 0.75
    for ext in ("jpg", "bmp"):
        envmap.imwrite(tmp_path / f"x.{ext}", image, tonemap="reinhard")
        codes = wheel_read(tmp_path / f"x.{ext}", "uint8").astype(np.float64)
        assert np.abs(codes - 255.0 * srgb_encode(0.75)).max() <= 1.0, ext


def test_alpha_is_not_exposed() -> None:
    image = np.zeros((2, 2, 4), np.float32)
    image[..., :3] = 0.25
    image[..., 3] = 0.5
    out = envmap.tonemap(image, 1.0, "clip")
    np.testing.assert_array_equal(out[..., :3], 0.5)
    np.testing.assert_array_equal(out[..., 3], 0.5)


def test_auto_exposure_puts_the_99th_percentile_at_one(tmp_path: Path) -> None:
    # 200 grey pixels of luminance 1..200: nearest rank 99% of 200 is the 198th value, 198.
    image = np.repeat(np.arange(1, 201, dtype=np.float32)[None, :, None], 3, axis=2)
    p99 = np.sort(image[0, :, 0])[int(np.ceil(0.99 * 200)) - 1]
    assert p99 == 198.0
    assert envmap.auto_exposure(image) == pytest.approx(-np.log2(198.0), abs=1e-6)
    out = envmap.tonemap(image, "auto", "clip")
    assert out[0, 197, 0] == pytest.approx(1.0, abs=1e-6)
    assert out[0, 196, 0] == pytest.approx(197.0 / 198.0, abs=1e-6)
    # Through a PNG: the pixels below the percentile keep their codes, at and above it 255.
    envmap.imwrite(tmp_path / "auto.png", image, exposure="auto")
    codes = wheel_read(tmp_path / "auto.png", "uint8")[0, :, 0].astype(np.float64)
    want = np.round(255.0 * srgb_encode(image[0, :, 0] / 198.0))
    assert np.abs(codes - want).max() <= 0.5
    assert (codes[197:] == 255).all() and (codes[:197] < 255).all()
    # Luminance weights: a pure blue image's Y is 0.0722 B.
    blue = np.zeros((4, 4, 3), np.float32)
    blue[..., 2] = 2.0
    assert envmap.auto_exposure(blue) == pytest.approx(-np.log2(0.0722 * 2.0), abs=1e-5)
    assert envmap.auto_exposure(np.zeros((4, 4, 3), np.float32)) == 0.0


@pytest.mark.parametrize("ext", ["exr", "tif", "hdr"])
def test_linear_files_ignore_exposure_and_curve(
    ext: str, tmp_path: Path, rng: np.random.Generator
) -> None:
    image = radiance(rng)
    envmap.imwrite(tmp_path / f"plain.{ext}", image)
    envmap.imwrite(tmp_path / f"toned.{ext}", image, exposure=3.0, tonemap="aces")
    plain, toned = wheel_read(tmp_path / f"plain.{ext}"), wheel_read(tmp_path / f"toned.{ext}")
    assert plain.tobytes() == toned.tobytes()
    if ext != "hdr":  # EXR and TIFF hold float32 bit for bit (HDR is RGBE)
        assert toned.tobytes() == image.tobytes()


def test_default_png_is_unchanged_by_the_defaults(tmp_path: Path, rng: np.random.Generator) -> None:
    image = radiance(rng)
    envmap.imwrite(tmp_path / "a.png", image)
    envmap.imwrite(tmp_path / "b.png", image, exposure=0.0, tonemap="clip")
    np.testing.assert_array_equal(
        wheel_read(tmp_path / "a.png", "uint8"), wheel_read(tmp_path / "b.png", "uint8")
    )
    envmap.imwrite(tmp_path / "c.png", image, exposure=1.0)
    assert not np.array_equal(
        wheel_read(tmp_path / "a.png", "uint8"), wheel_read(tmp_path / "c.png", "uint8")
    )


def test_plot_tonemap_is_the_core_curve_srgb_encoded(rng: np.random.Generator) -> None:
    image = radiance(rng)
    for curve in CURVES:
        shown = plot_tonemap(image, 0.5, curve)
        np.testing.assert_allclose(shown, srgb_encode(expected(image, 0.5, curve)), atol=1e-6)
    # The defaults are the old display mapping: sRGB of the values clipped to [0, 1].
    np.testing.assert_allclose(plot_tonemap(image), srgb_encode(np.clip(image, 0, 1)), atol=1e-7)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"exposure": "bright"},
            r'exposure: expected a finite number of stops or "auto", got "bright"',
        ),
        ({"exposure": float("nan")}, r"exposure: expected a finite number of stops"),
        ({"exposure": True}, r"exposure: expected a finite number of stops"),
        ({"tonemap": "filmic"}, r'tonemap: unknown tone curve "filmic"'),
    ],
)
def test_bad_exposure_or_curve(kwargs: dict, message: str, tmp_path: Path) -> None:
    with pytest.raises(InvalidInputError, match=message):
        envmap.imwrite(tmp_path / "x.png", np.zeros((2, 2, 3), np.float32), **kwargs)
    assert list(tmp_path.iterdir()) == []
