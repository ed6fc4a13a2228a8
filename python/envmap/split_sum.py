"""The split-sum DFG table (Karis 2013; Filament's DFG) of envmap's GGX conductor.

With Schlick's Fresnel ``F = F0 + (1 - F0) Fc``, ``Fc = (1 - v.h)^5``, the directional albedo
of the GGX BRDF (height-correlated Smith G2) is ``F0 * scale + bias``::

    scale(n.v, alpha) = integral over l of (1 - Fc) D(h) G2(v, l) / (4 n.v) dw_l
    bias(n.v, alpha)  = integral over l of       Fc D(h) G2(v, l) / (4 n.v) dw_l

over the upper hemisphere, h = normalize(v + l). The table is computed by a deterministic
quadrature over GGX's distribution of visible normals (cpp/envmap/material/dfg_table.h),
built at first use and cached. docs/glossy.md ("Split-sum DFG table") states the node
positions and the measured errors.
"""

from __future__ import annotations

import os

import numpy as np
import numpy.typing as npt

from envmap import _core
from envmap.errors import InvalidInputError

__all__ = ["DFG_TABLE_SIZE", "dfg", "dfg_table", "dfg_table_axes", "save_dfg"]

#: Nodes per axis of the cached table.
DFG_TABLE_SIZE: int = int(_core.DFG_TABLE_SIZE)


def dfg_table(size: int | None = None, *, threads: int = 0) -> np.ndarray:
    """The (size, size, 2) float64 table: ``[i, j] = (scale, bias)`` at the nodes
    :func:`dfg_table_axes` gives (n.v along axis 0, alpha along axis 1).

    ``size`` None is the cached table of :data:`DFG_TABLE_SIZE`; another size (2..1024) is
    computed anew (on ``threads``, 0 = all; the result does not depend on it).
    """
    n = DFG_TABLE_SIZE if size is None else size
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 2 <= n <= 1024:
        raise InvalidInputError(f"size: expected an integer in 2..1024 or None, got {size!r}")
    return _core.dfg_table(int(n), threads=threads)


def dfg_table_axes(size: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The nodes (n_dot_v, alpha) of a table of ``size``: ``(k / (size - 1))^3`` on both axes,
    cubic spacing that crowds them at grazing view and small alpha. n.v = 0 itself is singular:
    the first row holds the integral at n.v = 1e-6 (the value returned here is 0)."""
    n = DFG_TABLE_SIZE if size is None else int(size)
    x = (np.arange(n) / (n - 1)) ** 3
    return x.copy(), x


def dfg(n_dot_v: npt.ArrayLike, alpha: npt.ArrayLike) -> np.ndarray:
    """(..., 2) float64 ``(scale, bias)`` by bilinear lookup in the cached table, broadcasting
    ``n_dot_v`` and ``alpha`` (both clamped to [0, 1]; NaN reads as 0). The interpolation runs
    in the table's coordinates ``(cbrt(n_dot_v), cbrt(alpha))``."""
    v, a = np.broadcast_arrays(
        np.asarray(n_dot_v, dtype=np.float64), np.asarray(alpha, dtype=np.float64)
    )
    out = _core.dfg_lookup(np.ascontiguousarray(v.ravel()), np.ascontiguousarray(a.ravel()))
    return out.reshape((*v.shape, 2))


def save_dfg(path: str | os.PathLike[str], size: int | None = None) -> None:
    """Writes the table as an RGB EXR (R = scale, G = bias, B = 0), float32, ``size`` x ``size``
    texels: row i is n.v_i (top row n.v = 0), column j alpha_j, at the nodes of :func:`dfg_table_axes`."""
    from envmap.imageio import imwrite

    t = dfg_table(size)
    rgb = np.zeros((*t.shape[:2], 3), np.float32)
    rgb[..., :2] = t
    imwrite(path, rgb)
