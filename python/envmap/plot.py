"""Figure helpers for comparisons: display tone mapping, the error heat map, the label map.

Every mapping here is fixed, so pictures of different scenes read the same way:

- **Renders** are shown by :func:`tonemap`: :func:`envmap.tonemap` (the core's exposure in
  stops and tone curve, the same code that writes PNGs), then the exact sRGB curve, so a
  figure shows what a PNG written by envmap with that exposure and curve holds.
- **Error** (mean absolute RGB difference, linear) is shown by :func:`error_colors` on a
  logarithmic scale from :data:`ERROR_RANGE` ``[0]`` = 1e-4 (and below, including exactly 0:
  the darkest colour) to ``[1]`` = 1 (and above: the brightest), through matplotlib's
  ``inferno`` colour map; each decade spans a quarter of the map.
- **FLIP** (HDR-FLIP, in [0, 1]) is shown by :func:`flip_colors` on a linear scale from 0 to 1
  through matplotlib's ``magma``, the colour map FLIP's authors use.
- **Labels** are shown in the fixed colours of :data:`LABEL_COLORS`.

The figures themselves are drawn by :mod:`envmap.figure`, with matplotlib's non-interactive
Agg backend only (no display needed).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "ERROR_CMAP",
    "ERROR_RANGE",
    "FLIP_CMAP",
    "LABEL_COLORS",
    "error_colors",
    "flip_colors",
    "label_colors",
    "srgb_decode",
    "srgb_encode",
    "tonemap",
]

ERROR_RANGE: tuple[float, float] = (1e-4, 1.0)
"""The heat map's fixed logarithmic range of error values (linear radiance units)."""

ERROR_CMAP = "inferno"
"""The heat map's matplotlib colour map."""

FLIP_CMAP = "magma"
"""The FLIP map's matplotlib colour map (linear, 0 to 1)."""

LABEL_COLORS: tuple[tuple[int, int, int], ...] = (
    (24, 24, 24),  # BACKGROUND: near black
    (90, 180, 110),  # AGREE: green
    (235, 120, 60),  # SELF: orange
    (80, 130, 220),  # INTER: blue
    (220, 80, 170),  # PARALLAX: magenta
    (110, 215, 230),  # REFRACTION: cyan
    (250, 215, 50),  # TIR: yellow
    (240, 240, 240),  # DEPTH: white
    (150, 40, 45),  # PROXY: dark red
    (150, 110, 70),  # IRRADIANCE: brown
    (180, 160, 240),  # LOBE: lavender
)
"""8-bit sRGB display colour of each label code 0..10 (BACKGROUND ... LOBE)."""


def srgb_encode(linear: np.ndarray) -> np.ndarray:
    """The exact sRGB transfer curve (IEC 61966-2-1) of values clipped to [0, 1]."""
    x = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def srgb_decode(encoded: np.ndarray) -> np.ndarray:
    """The inverse of :func:`srgb_encode` (encoded values in [0, 1] to linear)."""
    x = np.clip(np.asarray(encoded, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.04045, x / 12.92, np.power((x + 0.055) / 1.055, 2.4))


def tonemap(image: np.ndarray, exposure: float | str = 0.0, curve: str = "clip") -> np.ndarray:
    """Display values in [0, 1], sRGB-encoded (ready for ``imshow``), of a linear H x W x 3
    image: :func:`envmap.tonemap` with ``exposure`` (stops, or ``"auto"``) and ``curve``, then
    :func:`srgb_encode`. With the defaults (0 stops, ``clip``) this is the sRGB encoding of the
    values clipped to [0, 1]."""
    from envmap.imageio import tonemap as core_tonemap

    rgb = np.asarray(image)[..., :3]
    return srgb_encode(core_tonemap(rgb, exposure, curve))


def _error_position(error: np.ndarray) -> np.ndarray:
    """Position in [0, 1] on the heat map's colour scale (log10 between ERROR_RANGE)."""
    lo, hi = np.log10(ERROR_RANGE[0]), np.log10(ERROR_RANGE[1])
    with np.errstate(divide="ignore"):
        log = np.log10(np.maximum(np.asarray(error, dtype=np.float64), 0.0))
    return np.clip((log - lo) / (hi - lo), 0.0, 1.0)


def error_colors(error: np.ndarray) -> np.ndarray:
    """H x W x 3 display colours in [0, 1] (sRGB-encoded) of an H x W error array."""
    from matplotlib import colormaps

    return np.asarray(colormaps[ERROR_CMAP](_error_position(error))[..., :3], dtype=np.float64)


def flip_colors(flip: np.ndarray) -> np.ndarray:
    """H x W x 3 display colours in [0, 1] (sRGB-encoded) of an H x W FLIP array (0 to 1)."""
    from matplotlib import colormaps

    position = np.clip(np.asarray(flip, dtype=np.float64), 0.0, 1.0)
    return np.asarray(colormaps[FLIP_CMAP](position)[..., :3], dtype=np.float64)


def label_colors(labels: np.ndarray) -> np.ndarray:
    """H x W x 3 display colours in [0, 1] (sRGB-encoded) of an H x W label array."""
    table = np.asarray(LABEL_COLORS, dtype=np.float64) / 255.0
    return table[np.asarray(labels, dtype=np.intp)]
