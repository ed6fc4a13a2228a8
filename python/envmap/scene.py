"""Scenes, cameras, materials and the light, over the C++ core (``cpp/envmap/render/``).

A :class:`Scene` holds objects (each a geometry with a material, a role and a transform), one
:class:`Light` (used by :class:`Phong` and :class:`Diffuse` surfaces) and an environment map at
infinity. Object ids are dense, in order of addition, from 0.

* ``role="object"``: a thing being studied; ``role="environment"``: local environment geometry
  such as a room (seen and shaded like any object; in the ``envmap`` and ``fixed-function``
  modes it never occludes environment lookups).
* ``transform``: ``None`` or a 4 x 4 matrix (row-major as numpy, acting on column vectors,
  composing like ``glTranslate``/``glRotate``/``glScale``: see :mod:`envmap.transform`).
  A sphere's transform must be a similarity (rotation, uniform scale, translation).

Materials (immutable; colours are linear RGB triples, or one number for grey):
:class:`Mirror` ``(tint=(1, 1, 1))``, :class:`Glass` ``(ior=1.5, tint=(1, 1, 1))`` (``ior`` may
be ``envmap.IOR["glass"]``), :class:`Phong` ``(color, specular, shininess, texture=None,
mapping="uv", texenv="modulate", texgen=None, blend_color=(0, 0, 0))`` with ``mapping`` one of
``"uv" | "cylindrical" | "spherical" | "cubic"``, ``texenv`` ``"modulate" | "decal" | "blend"``
and ``texgen`` ``None | "sphere" | "reflection"``, :class:`Diffuse` ``(color)``,
:class:`Emissive` ``(color)``, :class:`RoughMirror` ``(alpha, tint=(1, 1, 1), eta=None, k=None)``
(GGX rough conductor; ``alpha`` is GGX alpha itself, 0 is :class:`Mirror`; Fresnel 1, or the
conductor Fresnel of the complex index ``eta + i k`` when ``eta`` is given), :class:`RoughGlass`
``(ior, alpha, tint=(1, 1, 1))`` (rough dielectric, Walter et al. 2007; 0 is :class:`Glass`);
see docs/rough-materials.md. The exact semantics are in ``cpp/envmap/material/material.h``.

:class:`Camera` ``.look_at(eye, target, up, fov_y, width, height)``: ``fov_y`` is the full
vertical angle in degrees (as ``gluPerspective``); the ray of pixel ``(i, j)`` passes through
its centre: ``x = (2(i + 0.5)/W − 1)·tan(fov_y/2)·W/H``, ``y = (1 − 2(j + 0.5)/H)·tan(fov_y/2)``,
direction ∝ ``x·right + y·true_up − back``.

Scene files (docs/scene-format.md) are read by :func:`envmap.load_scene` and written by
:func:`envmap.save_scene` (:mod:`envmap.scene_io`).
"""

from __future__ import annotations

import os
from typing import Any, Union

import numpy as np
from numpy.typing import ArrayLike

from envmap import _core
from envmap.errors import InvalidInputError

__all__ = [
    "Camera",
    "Diffuse",
    "Emissive",
    "Glass",
    "Light",
    "Material",
    "Mirror",
    "Phong",
    "RoughGlass",
    "RoughMirror",
    "Scene",
]

Mirror = _core.Mirror
Glass = _core.Glass
Phong = _core.Phong
Diffuse = _core.Diffuse
Emissive = _core.Emissive
RoughMirror = _core.RoughMirror
RoughGlass = _core.RoughGlass
Light = _core.Light
Camera = _core.Camera

Material = Union[
    _core.Mirror,
    _core.Glass,
    _core.Phong,
    _core.Diffuse,
    _core.Emissive,
    _core.RoughMirror,
    _core.RoughGlass,
]
"""Any of the seven material classes."""

_MATERIALS = (
    _core.Mirror,
    _core.Glass,
    _core.Phong,
    _core.Diffuse,
    _core.Emissive,
    _core.RoughMirror,
    _core.RoughGlass,
)


def _as_environment(environment: Any) -> Any:
    """``environment`` as a map: a path is loaded (layout auto), an H x W x 3 array is lat-long."""
    if isinstance(environment, (str, os.PathLike)):
        from envmap.environment_maps import load_envmap

        return load_envmap(environment)
    if isinstance(environment, np.ndarray):
        if environment.ndim != 3 or environment.shape[2] != 3:
            raise InvalidInputError(
                "environment: an array is read as a lat-long map and must be H x W x 3, "
                f"got shape {environment.shape}"
            )
        return _core.LatLongMap(environment)
    return environment


def _core_environment(environment: Any) -> Any:
    """The C++ environment map inside ``environment`` (an envmap map object)."""
    if isinstance(environment, _core.EnvironmentMap):
        return environment
    inner = getattr(environment, "_map", None)
    if isinstance(inner, _core.EnvironmentMap):
        return inner
    raise InvalidInputError(
        "environment: expected an envmap environment map (LatLongMap, CubeMap or SphereMap), "
        f"got {type(environment).__name__}"
    )


def _material(material: Any) -> Material:
    if not isinstance(material, _MATERIALS):
        raise InvalidInputError(
            "material: expected Mirror, Glass, Phong, Diffuse, Emissive, RoughMirror or RoughGlass, "
            f"got {type(material).__name__}"
        )
    return material


class Scene:
    """Objects, one light and an environment map; see the module docstring."""

    def __init__(self, environment: Any) -> None:
        """Args:
        environment: the environment map at infinity: a ``LatLongMap``, ``CubeMap`` or
            ``SphereMap``; a path (str or os.PathLike), loaded with
            :func:`envmap.load_envmap` (layout auto); or an H x W x 3 float array, which is
            taken to be a **lat-long** map (use the map classes for other layouts, or for
            ``to_world`` and ``scale``).
        """
        environment = _as_environment(environment)
        self._scene = _core.Scene(_core_environment(environment))
        self._environment = environment

    @classmethod
    def _wrap(cls, core_scene: Any, environment: Any) -> Scene:
        """A Scene around an existing ``_core.Scene`` (as built by the scene-file reader)."""
        scene = cls.__new__(cls)
        scene._scene = core_scene
        scene._environment = environment
        return scene

    @property
    def environment(self) -> Any:
        """The environment map at infinity."""
        return self._environment

    @environment.setter
    def environment(self, environment: Any) -> None:
        environment = _as_environment(environment)
        self._scene.environment = _core_environment(environment)
        self._environment = environment

    @property
    def light(self) -> _core.Light:
        """The one positional light of the fixed-function lighting."""
        return self._scene.light

    @light.setter
    def light(self, light: _core.Light) -> None:
        if not isinstance(light, _core.Light):
            raise InvalidInputError(f"light: expected an envmap.Light, got {type(light).__name__}")
        self._scene.light = light

    def __len__(self) -> int:
        """Number of objects."""
        return len(self._scene)

    def add_sphere(
        self,
        center: ArrayLike,
        radius: float,
        material: Material,
        *,
        role: str = "object",
        transform: ArrayLike | None = None,
    ) -> int:
        """Adds an exact sphere (tessellated only in the fixed-function mode); returns its id."""
        return self._scene.add_sphere(center, radius, _material(material), role, transform)

    def add_mesh(
        self,
        vertices: ArrayLike,
        indices: ArrayLike,
        material: Material,
        normals: ArrayLike | None = None,
        transform: ArrayLike | None = None,
        *,
        uvs: ArrayLike | None = None,
        role: str = "object",
        crease_angle: float = 60.0,
    ) -> int:
        """Adds a triangle mesh; returns its id.

        Args:
            vertices: ``(N, 3)`` object-space positions.
            indices: ``(M, 3)`` integer vertex indices, counter-clockwise seen from outside.
            normals: ``(N, 3)`` per-vertex normals for smooth shading; when ``None``, computed
                with a crease angle: area-weighted across bends gentler than ``crease_angle``
                degrees, split at sharper ones (0: flat facets, 180: smooth everywhere).
            uvs: ``(N, 2)`` per-vertex texture coordinates (for ``Phong(mapping="uv")``).
        """
        return self._scene.add_mesh(
            np.asarray(vertices, dtype=np.float32),
            np.asarray(indices),
            _material(material),
            None if normals is None else np.asarray(normals, dtype=np.float32),
            None if uvs is None else np.asarray(uvs, dtype=np.float32),
            role,
            transform,
            float(crease_angle),
        )

    def add_mesh_file(
        self,
        path: str | os.PathLike[str],
        material: Material,
        *,
        role: str = "object",
        transform: ArrayLike | None = None,
        crease_angle: float = 60.0,
    ) -> int:
        """Adds the triangles of a mesh file (OBJ, PLY, STL, glTF, ...); returns its id.

        The file's normals are kept; a file without them gets crease-angle normals
        (``crease_angle`` degrees, as :meth:`add_mesh`).
        """
        return self._scene.add_mesh_file(
            os.fspath(path), _material(material), role, transform, float(crease_angle)
        )

    def add_torus(
        self,
        major_radius: float,
        minor_radius: float,
        material: Material,
        *,
        role: str = "object",
        transform: ArrayLike | None = None,
    ) -> int:
        """Adds a torus around the y axis (0 < minor_radius < major_radius); returns its id."""
        return self._scene.add_torus(
            major_radius, minor_radius, _material(material), role, transform
        )

    def add_box(
        self,
        min: ArrayLike,
        max: ArrayLike,
        material: Material,
        *,
        role: str = "object",
        transform: ArrayLike | None = None,
    ) -> int:
        """Adds the axis-aligned box ``[min, max]`` (hard per-face normals); returns its id."""
        return self._scene.add_box(min, max, _material(material), role, transform)

    def add_plane(
        self,
        size: ArrayLike,
        material: Material,
        *,
        divisions: int = 1,
        role: str = "object",
        transform: ArrayLike | None = None,
    ) -> int:
        """Adds a rectangle through the origin with normal +y, ``size[0]`` along x and
        ``size[1]`` along z, split into ``divisions``² quads; returns its id."""
        return self._scene.add_plane(size, divisions, _material(material), role, transform)

    def add_teapot(
        self,
        material: Material,
        *,
        level: int = 10,
        role: str = "object",
        transform: ArrayLike | None = None,
    ) -> int:
        """Adds Newell's Utah teapot (y up, base at y = 0, height 3.15), ``level`` x ``level``
        quads per Bézier patch (1..64); returns its id."""
        return self._scene.add_teapot(level, _material(material), role, transform)

    def material(self, id: int) -> Material:
        """The material of object ``id``."""
        return self._scene.material(id)

    def set_material(self, id: int, material: Material) -> None:
        """Replaces the material of object ``id``."""
        self._scene.set_material(id, _material(material))

    def role(self, id: int) -> str:
        """``"object"`` or ``"environment"``."""
        return self._scene.role(id)

    def kind(self, id: int) -> str:
        """What object ``id`` was made from: sphere, mesh, mesh_file, torus, box, plane, teapot."""
        return self._scene.kind(id)

    def transform(self, id: int) -> np.ndarray:
        """The 4 x 4 world-from-object matrix of object ``id``."""
        return self._scene.transform(id)

    def world_mesh(self, id: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(vertices (N, 3) float32, indices (M, 3) int32, normals (N, 3) float32)`` of object
        ``id`` in world space: the triangles and unit vertex normals the renderers intersect
        and shade (for a sphere, its fixed-function tessellation)."""
        vertices, indices, normals, _uvs = self._scene.world_mesh(id)
        return vertices, indices, normals

    def sphere(self, id: int) -> tuple[tuple[float, float, float], float] | None:
        """``(world-space centre, radius)`` of sphere ``id``; ``None`` for other objects."""
        return self._scene.sphere(id)

    def __repr__(self) -> str:
        return f"Scene({len(self)} objects, environment={self._environment!r})"
