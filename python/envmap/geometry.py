"""Triangle meshes as numpy arrays: the Utah teapot, procedural shapes, and mesh files.

Every function returns a :class:`MeshArrays` ``(vertices, indices, normals)``: vertices (N, 3)
float32, indices (M, 3) int32 counter-clockwise seen from outside, unit per-vertex normals
(N, 3) float32. Shapes are in object space, y up (place them with :mod:`envmap.transform`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import NamedTuple, Union

import numpy as np

from envmap import _core

__all__ = [
    "MeshArrays",
    "box_mesh",
    "load_mesh",
    "plane_mesh",
    "teapot_data",
    "teapot_mesh",
    "torus_mesh",
    "uv_sphere_mesh",
    "vertex_normals",
]

Vector = Union[Sequence[float], np.ndarray]


class MeshArrays(NamedTuple):
    """A triangle mesh: vertices (N, 3) float32, indices (M, 3) int32, normals (N, 3) float32."""

    vertices: np.ndarray
    indices: np.ndarray
    normals: np.ndarray


def _mesh(arrays: tuple) -> MeshArrays:
    vertices, indices, normals, _uvs = arrays
    return MeshArrays(vertices, indices, normals)


def teapot_mesh(level: int = 10) -> MeshArrays:
    """The Utah teapot (Newell's 32 Bézier patches), ``level`` x ``level`` quads per patch.

    y up, spout toward +x, base at y = 0, native units (height 3.15). Vertices are welded by
    position (no cracks); normals come from the Bézier derivatives. Level 13 gives 10,712
    triangles, level 40 gives 102,080.
    """
    return _mesh(_core.teapot(int(level)))


def teapot_data() -> tuple[np.ndarray, np.ndarray]:
    """Newell's data in its native z-up frame: control points (306, 3) and patches (32, 16),
    zero-based, row-major (index 4 i + j is row i, column j)."""
    return _core.teapot_data()


def uv_sphere_mesh(radius: float = 1.0, segments: int = 64, rings: int = 32) -> MeshArrays:
    """A latitude-longitude sphere at the origin, poles on ±y."""
    return _mesh(_core.uv_sphere(radius, segments, rings))


def torus_mesh(
    major_radius: float = 1.0,
    minor_radius: float = 0.25,
    major_segments: int = 64,
    minor_segments: int = 32,
) -> MeshArrays:
    """A torus around the y axis, centred at the origin."""
    return _mesh(_core.torus(major_radius, minor_radius, major_segments, minor_segments))


def box_mesh(
    min_corner: Vector = (-1.0, -1.0, -1.0), max_corner: Vector = (1.0, 1.0, 1.0)
) -> MeshArrays:
    """The axis-aligned box [min_corner, max_corner]: 12 triangles, hard per-face normals."""
    return _mesh(_core.box(min_corner, max_corner))


def plane_mesh(
    center: Vector = (0.0, 0.0, 0.0),
    normal: Vector = (0.0, 1.0, 0.0),
    size: tuple[float, float] = (2.0, 2.0),
    divisions: int = 1,
) -> MeshArrays:
    """A finite rectangle facing ``normal``, ``divisions`` x ``divisions`` quads (see shapes.h
    for its tangent frame)."""
    return _mesh(_core.plane(center, normal, float(size[0]), float(size[1]), int(divisions)))


def load_mesh(path: str | os.PathLike) -> MeshArrays:
    """Reads an OBJ, PLY, STL or glTF file into one mesh (node transforms applied).

    Raises EnvmapFileNotFoundError if the file is missing, EnvmapIOError if it cannot be parsed,
    InvalidInputError if it holds no triangles. Normals missing from the file are computed
    (area-weighted, as :func:`vertex_normals`).
    """
    return _mesh(_core.load_mesh(os.fspath(path)))


def vertex_normals(vertices: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals (N, 3) float32 of a triangle mesh."""
    return _core.vertex_normals(vertices, indices)
