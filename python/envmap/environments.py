"""Built-in procedural environments, made in numpy: nothing to download.

Each returns an ``H x W x 3`` float32 array of linear RGB radiance, a latitude-longitude map
of width ``W`` and height ``H = W // 2`` in the convention of docs/conventions.md: texel
``(i, j)`` sits at ``u = (i + 0.5) / W``, ``v = (j + 0.5) / H`` and looks along
``d = (sin 2πu sin πv, cos πv, −cos 2πu sin πv)`` (image centre +z, ``u = 0.25`` +x, top +y).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from envmap.errors import InvalidInputError

__all__ = ["MAX_WIDTH", "axes", "axis_hues", "sky"]

MAX_WIDTH = 65536
"""The widest map these functions make (a 65536 x 32768 float32 map is 24 GiB)."""

# Linear RGB, chosen so that every pair differs in at least one channel by 1.
_AXIS_HUES: dict[str, tuple[float, float, float]] = {
    "+x": (1.0, 0.0, 0.0),  # red
    "-x": (0.0, 1.0, 1.0),  # cyan
    "+y": (0.0, 1.0, 0.0),  # green
    "-y": (1.0, 0.0, 1.0),  # magenta
    "+z": (0.0, 0.0, 1.0),  # blue
    "-z": (1.0, 1.0, 0.0),  # yellow
}
_GRID_STEP = math.radians(30.0)
_GRID_SHADE = 0.25


def axis_hues() -> dict[str, tuple[float, float, float]]:
    """The :func:`axes` colour table: ``{"+x": red, "-x": cyan, "+y": green, "-y": magenta,
    "+z": blue, "-z": yellow}``, linear RGB with channels 0 or 1 (a copy; in face order)."""
    return dict(_AXIS_HUES)


def axes(width: int = 512) -> np.ndarray:
    """A map that makes any orientation error obvious: ±X, ±Y, ±Z in six distinct hues.

    Each texel takes the hue of the dominant axis of its direction (the table of
    :func:`axis_hues`; ties go to z, then y, then x, as cube-map face selection), so the six
    regions are the faces of a cube seen from its centre. A latitude/longitude grid, lines
    every 30° (longitude measured from +z, ``atan2(-x, z)``, so the horizontal axes and the
    equator lie on lines), darkens the hue to a quarter (the hue itself is unchanged).
    Meridians stop at ±60° latitude except the four through ±X and ±Z, which meet at the
    poles. Lines are 1.5 texels wide.

    Args:
        width: map width W, even, 2..MAX_WIDTH; the height is W // 2.
    """
    d = _texel_directions(width)
    a = np.abs(d)
    axis = np.where(
        (a[..., 2] >= a[..., 1]) & (a[..., 2] >= a[..., 0]), 2, (a[..., 1] >= a[..., 0]).astype(int)
    )
    negative = np.take_along_axis(d, axis[..., None], axis=-1)[..., 0] < 0
    table = np.array(list(_AXIS_HUES.values()))
    rgb = table[2 * axis + negative]

    half_width = 0.75 * 2.0 * math.pi / width  # radians: half of 1.5 texels
    latitude = np.arcsin(np.clip(d[..., 1], -1.0, 1.0))
    longitude = np.arctan2(-d[..., 0], d[..., 2])

    def off_grid(angle: np.ndarray, step: float = _GRID_STEP) -> np.ndarray:
        return np.abs(angle - step * np.round(angle / step))

    # Distances along the sphere: a longitude offset shrinks by cos(latitude). Meridians stop
    # at ±60° (they would crowd the poles), except the four through the horizontal axes.
    shrink = np.cos(latitude)
    polar = np.abs(latitude) > 2 * _GRID_STEP + half_width
    on_line = (
        (off_grid(latitude) < half_width)
        | ((off_grid(longitude) * shrink < half_width) & ~polar)
        | (off_grid(longitude, 0.5 * math.pi) * shrink < half_width)
    )
    rgb = np.where(on_line[..., None], _GRID_SHADE * rgb, rgb)
    return rgb.astype(np.float32)


def sky(
    width: int = 1024,
    sun_direction: ArrayLike = (0.45, 0.55, 0.7),
    sun_intensity: float = 50.0,
) -> np.ndarray:
    """An outdoor sky that reads well in reflections: gradient, sun, horizon and a checker ground.

    - Sky (``d.y >= 0``): zenith blue blending to a pale horizon, ``(1 − d.y)³`` toward it.
    - Sun: a disc of angular radius ``max(1°, 1.5 texels)`` (so it survives small maps) in
      ``sun_direction``, radiance ``sun_intensity`` times a warm white at its centre, gently
      darkened toward the limb, plus a glow falling off over a few degrees. The brightest texel
      of the map is the one nearest ``sun_direction``.
    - Ground (``d.y < 0``): a plane one unit below the viewer with a checker of unit squares
      (so reflections show motion), fading to a haze toward the horizon, where it would alias;
      the horizon is a clear step from bright sky to the darker ground.

    Args:
        width: map width W, even, 2..MAX_WIDTH; the height is W // 2.
        sun_direction: direction toward the sun (any length), at or above the horizon (y >= 0).
        sun_intensity: radiance at the centre of the disc, finite and > 0 (HDR; sky is ~1).
    """
    d = _texel_directions(width)
    sun = _sun(sun_direction)
    try:
        intensity = float(sun_intensity)
    except (TypeError, ValueError):
        intensity = math.nan
    if not (math.isfinite(intensity) and intensity > 0):
        raise InvalidInputError(f"sun_intensity is {sun_intensity!r}; expected a finite number > 0")
    y = d[..., 1:2]

    zenith, horizon = np.array([0.13, 0.32, 0.85]), np.array([0.85, 0.92, 1.05])
    sky_rgb = zenith + (horizon - zenith) * (1.0 - np.clip(y, 0.0, 1.0)) ** 3

    # Ground: where the ray meets the plane y = -1; the checker's contrast fades out near the
    # horizon, where squares would shrink below a texel.
    with np.errstate(divide="ignore", invalid="ignore"):
        distance = np.where(y < 0, -1.0 / y, 0.0)
    x, z = d[..., 0:1] * distance, d[..., 2:3] * distance
    checker = (np.floor(x) + np.floor(z)) % 2.0
    light, dark, haze = np.array([0.26, 0.24, 0.21]), np.array([0.07, 0.065, 0.06]), 0.4 * horizon
    depth = np.clip(-y, 0.0, 1.0)
    contrast = np.clip((depth - 0.03) / 0.27, 0.0, 1.0)
    tiles = 0.5 * (light + dark) + (checker - 0.5) * (light - dark) * contrast
    ground_rgb = haze + (tiles - haze) * np.clip(depth / 0.15, 0.0, 1.0)

    rgb = np.where(y >= 0, sky_rgb, ground_rgb)

    sun_rgb = np.array([1.0, 0.92, 0.8])
    gamma = np.arccos(np.clip(d @ sun, -1.0, 1.0))[..., None]  # angle from the sun
    radius = max(math.radians(1.0), 1.5 * 2.0 * math.pi / width)
    glow = 0.6 * np.exp(-gamma / math.radians(3.0)) + 0.2 * np.exp(-gamma / math.radians(20.0))
    x_disc = np.clip(gamma / radius, 0.0, 1.0)
    disc = np.where(gamma < radius, intensity * (1.0 - 0.4 * (1.0 - np.sqrt(1.0 - x_disc**2))), 0.0)
    rgb = rgb + np.where(y >= 0, sun_rgb * (glow + disc), 0.0)
    return rgb.astype(np.float32)


def _check_width(width: Any) -> int:
    if isinstance(width, bool) or not isinstance(width, (int, np.integer)):
        raise InvalidInputError(f"width is {width!r}; expected an even integer in 2..{MAX_WIDTH}")
    if not (2 <= width <= MAX_WIDTH) or width % 2:
        raise InvalidInputError(f"width is {width}; expected an even integer in 2..{MAX_WIDTH}")
    return int(width)


def _texel_directions(width: Any) -> np.ndarray:
    """Unit directions at the texel centres of a W x W/2 lat-long map, shape (H, W, 3), float64."""
    w = _check_width(width)
    h = w // 2
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    sin_v = np.sin(np.pi * v)[:, None]
    return np.stack(
        np.broadcast_arrays(
            np.sin(2 * np.pi * u)[None, :] * sin_v,
            np.cos(np.pi * v)[:, None],
            -np.cos(2 * np.pi * u)[None, :] * sin_v,
        ),
        axis=-1,
    )


def _sun(direction: ArrayLike) -> np.ndarray:
    try:
        s = np.asarray(direction, dtype=np.float64).reshape(3)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(
            f"sun_direction: expected a 3-vector, got {direction!r} ({e})"
        ) from None
    length = float(np.linalg.norm(s))
    if not (np.isfinite(s).all() and length > 0):
        raise InvalidInputError(f"sun_direction is {s.tolist()}; expected a finite nonzero vector")
    if s[1] < 0:
        raise InvalidInputError(
            f"sun_direction is {s.tolist()}; expected the sun at or above the horizon (y >= 0)"
        )
    return s / length
