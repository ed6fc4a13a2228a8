"""NVIDIA's FLIP perceptual error (PyPI ``flip-evaluator``) of two renders, per pixel.

FLIP (Andersson et al., HPG 2020; HDR-FLIP, EGSR 2021) answers what the mean absolute difference
does not: would a viewer flipping between the two images see the difference? Per pixel it gives
a value in [0, 1] (0: indistinguishable) from colour differences in a perceptual colour space
and edge/point feature differences, both after a contrast-sensitivity filter for a viewer at 67
pixels per degree (a 0.7 m wide 4K display seen from 0.7 m: the package's default).

- :func:`hdr_flip` is for **linear** renders (what :func:`envmap.compare` returns): HDR-FLIP tone
  maps both images with ACES at a range of exposures chosen from the reference, takes LDR-FLIP at
  each and keeps the per-pixel maximum. ``Comparison.flip`` and ``mean_flip`` are this.
- :func:`ldr_flip` is for **display** images (sRGB-encoded values in [0, 1], e.g. tone-mapped
  PNGs): LDR-FLIP, which ``Comparison.ldr_flip(exposure, tonemap)`` applies to the renders as
  shown.

The reference is the ``raytrace`` render (the truth), the test the ``envmap`` render.
"""

from __future__ import annotations

import numpy as np

__all__ = ["hdr_flip", "ldr_flip"]


def _rgb(image: np.ndarray, name: str) -> np.ndarray:
    a = np.asarray(image, dtype=np.float32)
    if a.ndim != 3 or a.shape[2] < 3:
        raise ValueError(f"{name}: expected an H x W x 3 image, got shape {a.shape}")
    # FLIP needs finite, non-negative values: NaN and negative radiance count as black.
    return np.ascontiguousarray(np.maximum(np.nan_to_num(a[..., :3], nan=0.0, posinf=0.0), 0.0))


def _luminance_max(image: np.ndarray) -> float:
    return float((image @ np.array([0.2126, 0.7152, 0.0722], np.float32)).max(initial=0.0))


def hdr_flip(reference: np.ndarray, test: np.ndarray) -> np.ndarray:
    """The H x W float32 HDR-FLIP map of two linear H x W x 3 images (NaN, inf and negative
    values taken as 0). The exposure range comes from the reference, as the package does; a
    black reference (which has none) borrows the test's, and two black images give 0."""
    import flip_evaluator

    ref, tst = _rgb(reference, "reference"), _rgb(test, "test")
    if ref.shape != tst.shape:
        raise ValueError(f"reference {ref.shape} and test {tst.shape} differ in shape")
    if _luminance_max(ref) <= 0.0:
        if _luminance_max(tst) <= 0.0:
            return np.zeros(ref.shape[:2], np.float32)
        # The package would stop the process on the empty exposure range of a black reference.
        _, _, params = flip_evaluator.evaluate(tst, tst, "HDR", applyMagma=False,
                                               computeMeanError=False)  # fmt: skip
        chosen = {k: params[k] for k in ("startExposure", "stopExposure", "numExposures")}
        flip, _, _ = flip_evaluator.evaluate(ref, tst, "HDR", applyMagma=False,
                                             computeMeanError=False, parameters=chosen)  # fmt: skip
    else:
        flip, _, _ = flip_evaluator.evaluate(ref, tst, "HDR", applyMagma=False,
                                             computeMeanError=False)  # fmt: skip
    return np.ascontiguousarray(flip[..., 0], dtype=np.float32)


def ldr_flip(reference: np.ndarray, test: np.ndarray) -> np.ndarray:
    """The H x W float32 LDR-FLIP map of two display images: sRGB-encoded values in [0, 1]
    (clipped), H x W x 3."""
    import flip_evaluator

    ref = np.clip(_rgb(reference, "reference"), 0.0, 1.0)
    tst = np.clip(_rgb(test, "test"), 0.0, 1.0)
    if ref.shape != tst.shape:
        raise ValueError(f"reference {ref.shape} and test {tst.shape} differ in shape")
    flip, _, _ = flip_evaluator.evaluate(ref, tst, "LDR", inputsRGB=True, applyMagma=False,
                                         computeMeanError=False)  # fmt: skip
    return np.ascontiguousarray(flip[..., 0], dtype=np.float32)
