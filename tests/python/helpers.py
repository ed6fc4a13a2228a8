"""Helpers shared by the Python tests (importable because pytest's `pythonpath` names this folder)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import OpenImageIO as oiio


def unit_vectors(rng: np.random.Generator, n: int) -> np.ndarray:
    """n directions uniform on the sphere (float64)."""
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def wheel_read(path: Path, fmt: str = "float") -> np.ndarray:
    """An image file read by the OpenImageIO wheel (an independent reader), H x W x C."""
    inp = oiio.ImageInput.open(str(path))
    assert inp is not None, oiio.geterror()
    spec = inp.spec()
    pixels = np.asarray(inp.read_image(fmt)).reshape(spec.height, spec.width, spec.nchannels)
    inp.close()
    return pixels
