"""FLIP in envmap.compare: the wrapper (envmap.flip) against the published LDR-FLIP colour
pipeline stated here in numpy, identical images (FLIP 0), a black reference (which the package
alone cannot take), and Comparison.flip / stats["mean_flip"] recomputed from the arrays.

The closed form: for two uniform images, the contrast-sensitivity filters (each normalised to
unit sum) leave every pixel as it is and there are no edges or points, so FLIP is the colour
term alone (Andersson et al. 2020, section 4): sRGB -> linear -> XYZ -> CIELAB (white: sRGB
white), Hunt adjustment a*, b* times L*/100, the HyAB distance |dL| + ||(da, db)||, raised to
q_c = 0.7, then mapped to [0, 1] by the two linear pieces through (p_c * c_max, p_t) with
p_c = 0.4, p_t = 0.95 and c_max the same distance between pure green and pure blue."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from envmap.flip import hdr_flip, ldr_flip

RGB_TO_XYZ = np.array(
    [
        [0.4124564, 0.3575761, 0.1804375],
        [0.2126729, 0.7151522, 0.0721750],
        [0.0193339, 0.1191920, 0.9503041],
    ]
)
QC, PC, PT = 0.7, 0.4, 0.95


def _linear(srgb: np.ndarray) -> np.ndarray:
    return np.where(srgb <= 0.04045, srgb / 12.92, ((srgb + 0.055) / 1.055) ** 2.4)


def _hunt_lab(linear_rgb: np.ndarray) -> np.ndarray:
    white = RGB_TO_XYZ @ np.ones(3)
    t = (RGB_TO_XYZ @ linear_rgb) / white
    d = 6 / 29
    f = np.where(t > d**3, np.cbrt(t), t / (3 * d * d) + 4 / 29)
    lightness = 116 * f[1] - 16
    a, b = 500 * (f[0] - f[1]), 200 * (f[1] - f[2])
    return np.array([lightness, 0.01 * lightness * a, 0.01 * lightness * b])


def _hyab(p: np.ndarray, q: np.ndarray) -> float:
    return float(abs(p[0] - q[0]) + np.hypot(p[1] - q[1], p[2] - q[2]))


def uniform_ldr_flip(reference_srgb: np.ndarray, test_srgb: np.ndarray) -> float:
    """LDR-FLIP of two uniform sRGB colours, from the paper's colour pipeline."""
    error = _hyab(_hunt_lab(_linear(reference_srgb)), _hunt_lab(_linear(test_srgb))) ** QC
    cmax = _hyab(_hunt_lab(np.array([0.0, 1, 0])), _hunt_lab(np.array([0.0, 0, 1]))) ** QC
    knee = PC * cmax
    if error < knee:
        return error * PT / knee
    return PT + (error - knee) / (cmax - knee) * (1 - PT)


@pytest.mark.parametrize(
    ("reference", "test"),
    [
        ((0.5, 0.5, 0.5), (0.52, 0.5, 0.5)),  # a small step: the lower piece
        ((0.2, 0.4, 0.6), (0.6, 0.4, 0.2)),  # a large change of hue: the upper piece
        ((1.0, 1.0, 1.0), (0.0, 0.0, 0.0)),
        ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),  # c_max itself: FLIP 1
    ],
)
def test_ldr_flip_of_uniform_images_is_the_papers_colour_term(
    reference: tuple[float, ...], test: tuple[float, ...]
) -> None:
    ref = np.broadcast_to(np.array(reference, np.float32), (24, 32, 3))
    tst = np.broadcast_to(np.array(test, np.float32), (24, 32, 3))
    flip = ldr_flip(ref, tst)
    assert flip.shape == (24, 32) and flip.dtype == np.float32
    want = uniform_ldr_flip(np.array(reference), np.array(test))
    np.testing.assert_allclose(flip, want, rtol=2e-4, atol=2e-5)


def test_identical_images_have_flip_zero(rng: np.random.Generator) -> None:
    image = np.exp2(rng.uniform(-4, 3, size=(20, 30, 3))).astype(np.float32)
    assert np.array_equal(hdr_flip(image, image), np.zeros((20, 30), np.float32))
    display = rng.uniform(0, 1, size=(20, 30, 3)).astype(np.float32)
    assert np.array_equal(ldr_flip(display, display), np.zeros((20, 30), np.float32))
    black = np.zeros((8, 8, 3), np.float32)
    assert np.array_equal(hdr_flip(black, black), np.zeros((8, 8), np.float32))


def test_hdr_flip_grows_with_the_difference_and_takes_a_black_reference(
    rng: np.random.Generator,
) -> None:
    image = np.exp2(rng.uniform(-4, 1, size=(20, 30, 3))).astype(np.float32)
    small, large = hdr_flip(image, image * 1.05).mean(), hdr_flip(image, image * 2.0).mean()
    assert 0 < small < large <= 1
    # The package would stop the process on a black reference (no exposure range); the test's
    # range is used instead, and a visible difference stays visible.
    black = np.zeros_like(image)
    flip = hdr_flip(black, image)
    assert flip.shape == (20, 30) and flip.mean() > 0.5


def test_bad_shapes_raise() -> None:
    with pytest.raises(ValueError, match="differ in shape"):
        hdr_flip(np.zeros((4, 4, 3)), np.zeros((4, 5, 3)))
    with pytest.raises(ValueError, match="H x W x 3"):
        ldr_flip(np.zeros((4, 4)), np.zeros((4, 4)))


@pytest.fixture(scope="module")
def comparison() -> envmap.Comparison:
    from envmap.builtin_comparisons import build

    scene, camera, options, _ = build("glass_sphere_true", 48, 36, env_width=64)
    return envmap.compare(scene, camera, **options)


def test_comparison_flip_is_hdr_flip_of_the_renders(comparison: envmap.Comparison) -> None:
    c = comparison
    assert c.flip.shape == c.error.shape and c.flip.dtype == np.float32
    assert np.array_equal(c.flip, hdr_flip(c.raytrace, c.envmap))
    assert 0 <= c.flip.min() and c.flip.max() <= 1
    for label in envmap.Label:
        mask = c.labels == label
        want = float(c.flip[mask].astype(np.float64).mean()) if mask.any() else 0.0
        assert c.stats[label.name]["mean_flip"] == pytest.approx(want, rel=1e-12), label.name
    assert c.stats["REFRACTION"]["mean_flip"] > c.stats["BACKGROUND"]["mean_flip"]
    # LDR-FLIP of the renders as shown (0 EV, clip, sRGB).
    from envmap.plot import tonemap

    assert np.array_equal(c.ldr_flip(), ldr_flip(tonemap(c.raytrace), tonemap(c.envmap)))
