"""The built-in comparison scenes (issue 4): where environment mapping departs from ray tracing.

Each is a scene-file description (docs/scene-format.md) plus, for the room, the reflection probe
the ``envmap`` mode reads:

- ``two_mirror_spheres``: two mirror spheres reflecting each other (INTER).
- ``mirror_teapot_self``: the mirror teapot, which sees its own spout, handle and lid (SELF).
- ``room_probe`` and ``room_probe_box``: a mirror sphere off-centre in an open box room (floor
  and three walls of emissive tiles, ``role="environment"``, so they look the same from
  everywhere), lit in ``envmap`` mode by a probe captured at the room's centre, without and with
  box parallax correction (PARALLAX, and how much of it the correction removes). At the demo's
  320 x 320 with a 128-texel probe, box correction takes the PARALLAX pixels (the reflections
  that meet a wall) from a mean error of 0.31 to 0.0041; the reflections that leave through the
  open top are PROXY with it (mean 0.136, max 41: the proxy box has a ceiling the room lacks;
  docs/compare.md).
- ``glass_sphere_true`` and ``glass_teapot``: glass (ior 1.5) with both interfaces (REFRACTION;
  TIR inside the teapot).
- ``rough_spheres``: the rough-mirror row of :mod:`envmap.builtin_scenes` (GGX alpha 0.02 ..
  0.8, 16 spp) in both modes (LOBE), its error decomposed; :func:`run` also writes
  ``rough_spheres_error_per_alpha.png`` (:mod:`envmap.rough_error`: each sphere's mean |error|
  against its alpha, split into the prefilter and visibility parts).

:func:`run_demo` renders each with :func:`envmap.compare` and writes its files and report figure.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from envmap.compare import Comparison, compare
from envmap.errors import InvalidInputError
from envmap.probe import Probe, capture
from envmap.scene import Camera, Scene
from envmap.scene_io import load_scene

__all__ = [
    "NAMES",
    "ROOM_MAX",
    "ROOM_MIN",
    "TITLES",
    "build",
    "run",
    "run_demo",
    "scene_description",
]

TITLES: dict[str, str] = {
    "two_mirror_spheres": "two mirror spheres reflecting each other (INTER)",
    "mirror_teapot_self": "mirror teapot: spout, handle and lid reflected in the body (SELF)",
    "room_probe": "mirror sphere in a room, probe at the centre, no parallax correction",
    "room_probe_box": "the same with box parallax correction (PROXY: out of the open top)",
    "glass_sphere_true": "glass sphere (ior 1.5): the second interface (REFRACTION)",
    "glass_teapot": "glass teapot (ior 1.5): REFRACTION and TIR",
    "rough_spheres": "rough mirrors, GGX alpha 0.02 .. 0.8: the lobe's cost (LOBE)",
}
"""A one-line caption per comparison scene."""

NAMES: tuple[str, ...] = tuple(TITLES)
"""The comparison scene names, in demo order."""

ROOM_MIN = (-3.0, -1.0, -3.0)
ROOM_MAX = (3.0, 3.0, 3.0)
"""The room's inner box (the box parallax proxy); the probe is captured at its centre."""

_TILES = 3  # per wall side
_WALL = 0.1  # thickness, outside the room box
_TILE_COLORS = ((0.85, 0.25, 0.2), (0.95, 0.8, 0.3), (0.25, 0.6, 0.3), (0.2, 0.4, 0.85),
                (0.9, 0.9, 0.85), (0.45, 0.25, 0.6), (0.1, 0.1, 0.12))  # fmt: skip
_TEAPOT_CENTRED = [{"translate": [0.0, -1.575, 0.0]}]


def _camera(width: int, height: int, eye: list[float], target: list[float], fov: float) -> dict:
    return {"eye": eye, "target": target, "up": [0.0, 1.0, 0.0], "fov_y": fov, "width": width,
            "height": height}  # fmt: skip


def _room() -> list[dict[str, Any]]:
    """Floor, back, left and right walls as 3 x 3 emissive tiles each; no ceiling, no front."""
    objects = []
    for wall, (axis, high) in enumerate(((1, False), (2, False), (0, False), (0, True))):
        a, b = (k for k in range(3) if k != axis)
        for u in range(_TILES):
            for v in range(_TILES):
                lo, hi = list(ROOM_MIN), list(ROOM_MAX)
                plane = ROOM_MAX[axis] if high else ROOM_MIN[axis]
                lo[axis], hi[axis] = (plane, plane + _WALL) if high else (plane - _WALL, plane)
                for k, step in ((a, u), (b, v)):
                    size = (ROOM_MAX[k] - ROOM_MIN[k]) / _TILES
                    lo[k], hi[k] = ROOM_MIN[k] + step * size, ROOM_MIN[k] + (step + 1) * size
                color = _TILE_COLORS[(wall * 2 + u * _TILES + v) % len(_TILE_COLORS)]
                objects.append({"type": "box", "min": lo, "max": hi, "role": "environment",
                                "material": {"type": "emissive", "color": list(color)}})  # fmt: skip
    return objects


def scene_description(
    name: str, width: int = 320, height: int = 320, env_width: int = 512
) -> dict[str, Any]:
    """The scene-file description of comparison scene ``name`` (one of :data:`NAMES`)."""
    sky = {"builtin": "sky", "width": env_width, "layout": "latlong"}
    settings = {"mode": "raytrace", "filter": "bilinear", "spp": 1, "max_depth": 8}
    mirror, glass = {"type": "mirror"}, {"type": "glass", "ior": 1.5}
    if name == "two_mirror_spheres":
        objects = [{"type": "sphere", "center": [-1.05, 0.0, 0.0], "radius": 1.0, "material": mirror},
                   {"type": "sphere", "center": [1.05, -0.2, -0.3], "radius": 1.0, "material": mirror}]  # fmt: skip
        camera = _camera(width, height, [0.4, 1.2, 5.5], [0.0, 0.0, 0.0], 45.0)
    elif name in ("mirror_teapot_self", "glass_teapot"):
        objects = [{"type": "teapot", "level": 10, "material": mirror if "mirror" in name else glass,
                    "transform": [{"rotate": [-30.0, 0.0, 1.0, 0.0]}, *_TEAPOT_CENTRED]}]  # fmt: skip
        camera = _camera(width, height, [0.0, 1.5, 8.0], [0.0, 0.0, 0.0], 45.0)
    elif name in ("room_probe", "room_probe_box"):
        objects = [*_room(), {"type": "sphere", "center": [1.2, -0.2, -1.0], "radius": 0.8,
                              "material": mirror}]  # fmt: skip
        camera = _camera(width, height, [0.3, 0.8, 6.0], [1.0, -0.1, -1.0], 30.0)
    elif name == "rough_spheres":
        from envmap import builtin_scenes

        row = builtin_scenes.scene_description(name, width, height, env_width)
        objects, camera = row["objects"], row["camera"]
        settings = {**settings, "spp": 16}
    elif name == "glass_sphere_true":
        objects = [{"type": "sphere", "center": [0.0, 0.0, 0.0], "radius": 1.0, "material": glass}]
        camera = _camera(width, height, [0.0, 0.6, 4.0], [0.0, 0.0, 0.0], 40.0)
    else:
        raise InvalidInputError(
            f"unknown comparison scene {name!r}; expected one of {', '.join(NAMES)}"
        )
    return {"camera": camera, "environment": sky, "objects": objects, "render": settings}


def build(
    name: str, width: int = 320, height: int = 320, env_width: int = 512, probe_size: int = 128
) -> tuple[Scene, Camera, dict[str, Any], Probe | None]:
    """``(scene, camera, options, probe)`` of comparison scene ``name``:
    ``envmap.compare(scene, camera, probe=probe, **options)`` compares it. The room scenes'
    probe is captured (``probe_size`` texels a face) at the centre of :data:`ROOM_MIN` /
    :data:`ROOM_MAX`; the others have none."""
    description = copy.deepcopy(scene_description(name, width, height, env_width))
    scene, camera, settings = load_scene(description, name=f"<comparison {name}>")
    options = {k: settings[k] for k in ("filter", "spp", "max_depth")}
    probe = None
    if name.startswith("room_probe"):
        at = tuple((lo + hi) / 2 for lo, hi in zip(ROOM_MIN, ROOM_MAX))
        cube = capture(scene, at, probe_size, filter=options["filter"])
        probe = (
            Probe(cube, at, "box", (ROOM_MIN, ROOM_MAX))
            if name.endswith("_box")
            else Probe(cube, at)
        )
    return scene, camera, options, probe


def run(name: str, folder: str | Path, width: int = 320, height: int = 320,
        env_width: int = 512) -> tuple[Comparison, list[Path]]:  # fmt: skip
    """Compares scene ``name`` and saves its files into ``folder`` (see Comparison.save)."""
    scene, camera, options, probe = build(name, width, height, env_width)
    result = compare(scene, camera, probe=probe, **options)
    paths = result.save(folder, title=TITLES[name])
    if name == "rough_spheres":
        paths.append(rough_spheres_plot(result, scene, camera, Path(folder)))
    return result, paths


def rough_spheres_plot(result: Comparison, scene: Scene, camera: Camera, folder: Path) -> Path:
    """Writes ``folder/rough_spheres_error_per_alpha.png`` of the ``rough_spheres``
    comparison ``result`` (:func:`envmap.rough_error.plot_error_per_alpha`)."""
    from envmap.builtin_scenes import ROUGH_SPHERE_ALPHAS
    from envmap.render import render
    from envmap.rough_error import error_per_alpha, plot_error_per_alpha

    ids = render(scene, camera, aovs=["object_id"]).aovs["object_id"]
    path = folder / "rough_spheres_error_per_alpha.png"
    plot_error_per_alpha(error_per_alpha(result, ids, ROUGH_SPHERE_ALPHAS), path)
    return path


def run_demo(
    output: str | Path, quick: bool = False, echo: Callable[[str], object] = print
) -> list[Path]:
    """Runs every comparison scene into ``output/compare_<name>/``; prints each folder with the
    time it took, then its stats table.
    Sizes: 320 x 320 from a 512-wide sky (``quick``: 96 x 96 from 128). Returns the files."""
    size, env_width = (96, 128) if quick else (320, 512)
    written: list[Path] = []
    for name in NAMES:
        start, folder = time.perf_counter(), Path(output) / f"compare_{name}"
        result, paths = run(name, folder, size, size, env_width)
        written += paths
        echo(f"{folder}  ({time.perf_counter() - start:.2f} s)")
        echo(result.table())
    return written
