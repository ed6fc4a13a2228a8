"""The built-in demo scenes: the pictures of the report, and one after Haeberli & Segal.

Each scene is a scene-file description (a dict in the format of docs/scene-format.md), so the
same scene renders identically from Python, ``envmap render examples/<name>.json`` and the C++
``envmap-render`` (``examples/`` holds these descriptions at their default sizes, and a test
keeps them equal). All use the built-in ``sky`` environment:

- ``teapot_spheremap``, ``teapot_spheremap_side``, ``teapot_spheremap_above``: the report's
  fixed-function teapot, its texture a sphere map of the sky generated per vertex
  (``texgen="sphere"``) and modulated by per-vertex Phong lighting, at three rotations.
- ``mirror_teapot`` and ``glass_sphere``: classic environment mapping (reflection; single-
  interface refraction weighted by Fresnel) with a *cube* map made from the sky.
- ``mirror_torus``: a mirror torus after Haeberli & Segal (1993), in the lat-long sky (a sphere
  map would show its singular rim through the hole, where the background looks straight ahead).
- ``rough_spheres``: six rough mirrors (GGX alpha 0.02, 0.05, 0.1, 0.2, 0.4, 0.8, left to right
  and top to bottom) ray traced in the lat-long sky (docs/rough-materials.md);
  ``rough_spheres_split_sum`` the same in envmap mode, the split sum of docs/glossy.md.
"""

from __future__ import annotations

import copy
from typing import Any

from envmap.errors import InvalidInputError
from envmap.scene import Camera, Scene
from envmap.scene_io import load_scene

__all__ = [
    "NAMES",
    "ROUGH_SPHERE_ALPHAS",
    "TITLES",
    "build",
    "glass_sphere",
    "mirror_teapot",
    "mirror_torus",
    "scene_description",
    "teapot_spheremap",
]

_TEAPOT_ROTATIONS: dict[str, list[dict[str, list[float]]]] = {
    "teapot_spheremap": [{"rotate": [-20.0, 0.0, 1.0, 0.0]}],
    "teapot_spheremap_side": [{"rotate": [90.0, 0.0, 1.0, 0.0]}],
    "teapot_spheremap_above": [
        {"rotate": [35.0, 1.0, 0.0, 0.0]},
        {"rotate": [150.0, 0.0, 1.0, 0.0]},
    ],
}

TITLES: dict[str, str] = {
    "teapot_spheremap": "fixed-function teapot, sphere-mapped texture x Phong",
    "teapot_spheremap_side": "the same teapot, turned 90 degrees",
    "teapot_spheremap_above": "the same teapot, seen from above",
    "mirror_teapot": "mirror teapot, cube map",
    "glass_sphere": "glass sphere (ior 1.5), cube map",
    "mirror_torus": "mirror torus (after Haeberli & Segal)",
    "rough_spheres": "rough mirrors, GGX alpha 0.02 .. 0.8, ray traced",
    "rough_spheres_split_sum": "the same mirrors, envmap mode (split sum)",
}
"""A one-line caption per scene (the contact sheet's labels)."""

NAMES: tuple[str, ...] = tuple(TITLES)
"""The built-in scene names, in demo order."""

ROUGH_SPHERE_ALPHAS: tuple[float, ...] = (0.02, 0.05, 0.1, 0.2, 0.4, 0.8)
"""The GGX alphas of the ``rough_spheres`` row, in order."""

_LIGHT = {"position": [6.0, 8.0, 10.0], "ambient": [0.15, 0.15, 0.15], "diffuse": [0.9, 0.9, 0.9],
          "specular": [1.0, 1.0, 1.0]}  # fmt: skip
# The teapot's bounding box spans y in [0, 3.15]: centre it on the origin before rotating.
_TEAPOT_CENTRED = [{"translate": [0.0, -1.575, 0.0]}]


def _camera(width: int, height: int, eye: list[float], fov_y: float = 40.0) -> dict[str, Any]:
    return {"eye": eye, "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0], "fov_y": fov_y,
            "width": width, "height": height}  # fmt: skip


def scene_description(
    name: str, width: int = 512, height: int = 512, env_width: int = 1024
) -> dict[str, Any]:
    """The scene-file description of the built-in scene ``name`` (one of :data:`NAMES`).

    Args:
        width, height: image size in pixels.
        env_width: lat-long width of the sky the environment and textures are made from.
    """
    sky = {"builtin": "sky", "width": env_width}
    if name in _TEAPOT_ROTATIONS:
        material = {"type": "phong", "color": [1.0, 1.0, 1.0], "specular": [0.5, 0.5, 0.5],
                    "shininess": 40.0, "texture": {**sky, "layout": "sphere"}, "texenv": "modulate",
                    "texgen": "sphere"}  # fmt: skip
        teapot = {"type": "teapot", "level": 10, "material": material,
                  "transform": _TEAPOT_ROTATIONS[name] + _TEAPOT_CENTRED}  # fmt: skip
        return {"camera": _camera(width, height, [0.0, 1.0, 8.0], 38.0),
                "environment": {**sky, "layout": "latlong"}, "light": _LIGHT, "objects": [teapot],
                "render": {"mode": "fixed-function", "filter": "bilinear", "spp": 1}}  # fmt: skip
    envmap_render = {"mode": "envmap", "filter": "trilinear", "spp": 1}
    if name == "mirror_teapot":
        teapot = {"type": "teapot", "level": 10, "material": {"type": "mirror"},
                  "transform": [{"rotate": [-30.0, 0.0, 1.0, 0.0]}, *_TEAPOT_CENTRED]}  # fmt: skip
        return {"camera": _camera(width, height, [0.0, 1.5, 8.0], 38.0),
                "environment": {**sky, "layout": "cube"}, "light": _LIGHT, "objects": [teapot],
                "render": envmap_render}  # fmt: skip
    if name == "glass_sphere":
        sphere = {"type": "sphere", "center": [0.0, 0.0, 0.0], "radius": 1.0,
                  "material": {"type": "glass", "ior": 1.5}}  # fmt: skip
        return {"camera": _camera(width, height, [0.0, 0.6, 4.0], 40.0),
                "environment": {**sky, "layout": "cube"}, "light": _LIGHT, "objects": [sphere],
                "render": envmap_render}  # fmt: skip
    if name == "mirror_torus":
        torus = {"type": "torus", "major_radius": 1.0, "minor_radius": 0.4,
                 "material": {"type": "mirror"}, "transform": [{"rotate": [60.0, 1.0, 0.0, 0.0]}]}  # fmt: skip
        return {"camera": _camera(width, height, [0.0, 0.0, 4.5], 40.0),
                "environment": {**sky, "layout": "latlong"}, "light": _LIGHT, "objects": [torus],
                "render": envmap_render}  # fmt: skip
    if name in ("rough_spheres", "rough_spheres_split_sum"):
        render = ({"mode": "raytrace", "filter": "bilinear", "spp": 16} if name == "rough_spheres"
                  else {"mode": "envmap", "filter": "trilinear", "spp": 1})  # fmt: skip
        spheres = [{"type": "sphere", "center": [[-1.1, 0.0, 1.1][k % 3], [0.55, -0.55][k // 3], 0.0], "radius": 0.5,
                    "material": {"type": "roughmirror", "alpha": alpha}}
                   for k, alpha in enumerate(ROUGH_SPHERE_ALPHAS)]  # fmt: skip
        return {"camera": _camera(width, height, [0.0, 0.3, 6.0], 32.0),
                "environment": {**sky, "layout": "latlong"}, "light": _LIGHT, "objects": spheres,
                "render": render}  # fmt: skip
    raise InvalidInputError(f"unknown built-in scene {name!r}; expected one of {', '.join(NAMES)}")


def build(
    name: str, width: int = 512, height: int = 512, env_width: int = 1024
) -> tuple[Scene, Camera, dict[str, Any]]:
    """The built-in scene ``name`` as ``(scene, camera, options)``, made by the scene-file reader
    from :func:`scene_description`; ``envmap.render(scene, camera, **options)`` renders it."""
    description = copy.deepcopy(scene_description(name, width, height, env_width))
    return load_scene(description, name=f"<built-in scene {name}>")


def teapot_spheremap(
    rotation: int = 0, width: int = 512, height: int = 512
) -> tuple[Scene, Camera]:
    """The report's fixed-function teapot at rotation 0, 1 or 2 (render with
    ``mode="fixed-function"``)."""
    names = [n for n in NAMES if n in _TEAPOT_ROTATIONS]
    if rotation not in range(len(names)):
        raise InvalidInputError(f"rotation: expected 0, 1 or 2, got {rotation!r}")
    return build(names[rotation], width, height)[:2]


def mirror_teapot(width: int = 512, height: int = 512) -> tuple[Scene, Camera]:
    """A mirror teapot in a cube map of the sky."""
    return build("mirror_teapot", width, height)[:2]


def glass_sphere(width: int = 512, height: int = 512) -> tuple[Scene, Camera]:
    """A glass sphere (ior 1.5) in a cube map of the sky."""
    return build("glass_sphere", width, height)[:2]


def mirror_torus(width: int = 512, height: int = 512) -> tuple[Scene, Camera]:
    """A mirror torus in the lat-long sky, after Haeberli & Segal."""
    return build("mirror_torus", width, height)[:2]
