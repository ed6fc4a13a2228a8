"""Argument checks shared by the numpy-facing modules (optics, mapping)."""

from __future__ import annotations

from typing import Any

import numpy as np

from envmap.errors import InvalidInputError


def real_array(value: Any, name: str) -> np.ndarray:
    """``value`` as a numpy array of integers or floats (not cast), or InvalidInputError naming
    ``name``."""
    try:
        a = np.asarray(value)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"{name}: expected an array of real numbers ({e})") from None
    if a.dtype.kind not in "iuf":
        raise InvalidInputError(f"{name}: expected real numbers, got dtype {a.dtype}")
    return a
