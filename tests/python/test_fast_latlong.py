"""The lat-long lookups' polynomial atan2 (cpp/envmap/environment/fast_latlong.h) against numpy.

A bilinear read of a ramp map (texel (i, j) holds i, or j) returns the continuous texel
coordinate the lookup computed, x - 0.5 with x = u W (or v H), exactly up to float rounding
away from the wrap and the clamped pole rows. Comparing it with the same coordinate computed
from the same float32 directions in numpy float64 measures the whole (u, v) pipeline's error in
texels, here for a 16384-wide map, where the issue asks for sub-texel accuracy.
"""

from __future__ import annotations

import envmap
import numpy as np

WIDE, TALL = 16384, 8192


def random_dirs(count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(count, 3)) * np.exp(rng.normal(size=(count, 1)))  # not unit length
    return d.astype(np.float32)


def test_u_error_is_far_below_a_texel_of_a_16k_map() -> None:
    ramp = np.broadcast_to(np.arange(WIDE, dtype=np.float32)[None, :, None], (2, WIDE, 1)).copy()
    dirs = random_dirs(400_000, 1)
    read = envmap.LatLongMap(ramp).sample(dirs, filter="bilinear")[:, 0].astype(np.float64)
    d = dirs.astype(np.float64)
    u = np.mod(0.5 + np.arctan2(-d[:, 0], d[:, 2]) / (2 * np.pi), 1.0)
    exact = u * WIDE - 0.5
    inside = (exact > 0.01) & (exact < WIDE - 1.01)  # not blending across the wrap
    error = np.abs(read[inside] - exact[inside])
    # Measured 1.4e-3 texel (float32's ulp at 16384 is 2e-3); the test allows 5e-3.
    assert error.max() < 5e-3, f"max u error {error.max():.2e} texels of a {WIDE}-wide map"
    assert inside.mean() > 0.999


def test_v_error_is_far_below_a_texel_of_a_16k_map() -> None:
    ramp = np.broadcast_to(np.arange(TALL, dtype=np.float32)[:, None, None], (TALL, 2, 1)).copy()
    dirs = random_dirs(400_000, 2)
    read = envmap.LatLongMap(ramp).sample(dirs, filter="bilinear")[:, 0].astype(np.float64)
    d = dirs.astype(np.float64)
    v = np.arctan2(np.hypot(d[:, 0], d[:, 2]), d[:, 1]) / np.pi
    exact = v * TALL - 0.5
    inside = (exact > 0.0) & (exact < TALL - 1.0)  # not the clamped half texel at each pole
    error = np.abs(read[inside] - exact[inside])
    assert error.max() < 5e-3, f"max v error {error.max():.2e} texels of a {TALL}-tall map"
