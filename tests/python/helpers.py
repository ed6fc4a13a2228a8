"""Helpers shared by the Python tests (importable because pytest's `pythonpath` names this folder)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import envmap
import numpy as np
import OpenImageIO as oiio


def unit_vectors(rng: np.random.Generator, n: int) -> np.ndarray:
    """n directions uniform on the sphere (float64)."""
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def sky_latlong(width: int = 128) -> envmap.LatLongMap:
    """The built-in sky as a lat-long map, ``width`` texels wide."""
    return envmap.LatLongMap(envmap.environments.sky(width))


# ---- the lat-long convention (docs/conventions.md), restated independently of the library ----


def latlong_uv(d: np.ndarray) -> np.ndarray:
    """(..., 2) lat-long (u, v) of directions d (any length): u = 0.5 + atan2(-x, z) / 2 pi in
    [0, 1), v = acos(y) / pi (0 at +y)."""
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    u = 0.5 + np.arctan2(-d[..., 0], d[..., 2]) / (2 * np.pi)
    return np.stack([np.where(u >= 1, u - 1, u), np.arccos(np.clip(d[..., 1], -1, 1)) / np.pi], -1)


def latlong_dir(uv: np.ndarray) -> np.ndarray:
    """(..., 3) unit directions of lat-long (u, v): the inverse of :func:`latlong_uv`."""
    u, v = uv[..., 0], uv[..., 1]
    s = np.sin(np.pi * v)
    return np.stack([np.sin(2 * np.pi * u) * s, np.cos(np.pi * v), -np.cos(2 * np.pi * u) * s], -1)


def look_at_directions(
    eye: np.ndarray, target: np.ndarray, fov_y: float, w: int, h: int, up: np.ndarray | None = None
) -> np.ndarray:
    """Unit directions through the pixel centres, H x W x 3, of envmap's look-at camera at `eye`
    looking at `target` (vertical field of view `fov_y` degrees, `up` default +y; pixel row 0 at
    the top), in float64 and independent of envmap's code."""

    def normalize(v: np.ndarray) -> np.ndarray:
        return v / np.linalg.norm(v, axis=-1, keepdims=True)

    back = normalize(np.asarray(eye, np.float64) - np.asarray(target, np.float64))
    right = normalize(np.cross(np.array([0.0, 1.0, 0.0]) if up is None else up, back))
    true_up = np.cross(back, right)
    i, j = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    th = np.tan(np.radians(fov_y) / 2)
    x = (2 * i / w - 1) * th * w / h
    y = (1 - 2 * j / h) * th
    return normalize(x[..., None] * right + y[..., None] * true_up - back)


def latlong_nearest(texels: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nearest texel of the H x W (x C) lat-long ``texels`` in direction d, and the
    lookup's distance (in texels) to a texel edge (small: the filter's choice is ambiguous)."""
    uv = latlong_uv(d)
    x, y = uv[..., 0] * texels.shape[1], uv[..., 1] * texels.shape[0]
    i = np.floor(x).astype(int) % texels.shape[1]
    j = np.clip(np.floor(y).astype(int), 0, texels.shape[0] - 1)
    fx, fy = x - np.floor(x), y - np.floor(y)
    return texels[j, i], np.minimum(np.minimum(fx, 1 - fx), np.minimum(fy, 1 - fy))


def wheel_read(path: Path, fmt: str = "float") -> np.ndarray:
    """An image file read by the OpenImageIO wheel (an independent reader), H x W x C."""
    inp = oiio.ImageInput.open(str(path))
    assert inp is not None, oiio.geterror()
    spec = inp.spec()
    pixels = np.asarray(inp.read_image(fmt)).reshape(spec.height, spec.width, spec.nchannels)
    inp.close()
    return pixels


CHROMIUM = "/usr/bin/chromium"


def launch_chromium(playwright: Any) -> Any:
    """Debian's Chromium through Playwright, headless. As root (this sandbox, CI containers) it
    needs --no-sandbox; it runs without LD_PRELOAD, which `make sanitize` sets to the ASan
    runtime for Python (an uninstrumented Chromium under it hangs at start)."""
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    return playwright.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"], env=env)
