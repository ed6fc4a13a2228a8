"""Affine transforms that compose like OpenGL's matrix stack (glTranslate, glRotate, glScale).

Each function returns a 4x4 float64 matrix acting on column vectors (``M @ [x, y, z, 1]``).
As on the OpenGL stack, ``translate(t) @ rotate(a, axis) @ scale(s)`` scales first, then
rotates, then translates. The matrices come from the C++ core (cpp/envmap/core/transform.h),
so Python and C++ scenes place objects identically.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Union

import numpy as np

from envmap import _core

__all__ = ["apply", "rotate", "scale", "translate"]

Vector = Union[Sequence[float], np.ndarray]


def translate(v: Vector) -> np.ndarray:
    """glTranslate(v.x, v.y, v.z) as a 4x4 float64 matrix."""
    return _core.translate(v)


def rotate(angle_degrees: float, axis: Vector) -> np.ndarray:
    """glRotate(angle_degrees, axis): counter-clockwise about ``axis`` (any non-zero length)
    seen from its tip, as a 4x4 float64 matrix."""
    return _core.rotate(float(angle_degrees), axis)


def scale(v: Vector) -> np.ndarray:
    """glScale(v.x, v.y, v.z) as a 4x4 float64 matrix."""
    return _core.scale(v)


def apply(matrix: np.ndarray, points: np.ndarray) -> np.ndarray:
    """``matrix`` (4x4) applied to points of shape (..., 3) (w = 1), returning (..., 3) float64."""
    m = np.asarray(matrix, dtype=np.float64)
    p = np.asarray(points, dtype=np.float64)
    if m.shape != (4, 4) or p.shape[-1:] != (3,):
        raise ValueError(
            f"apply: expected a 4x4 matrix and points (..., 3), got {m.shape} and {p.shape}"
        )
    return p @ m[:3, :3].T + m[:3, 3]
