"""Scene files: JSON <-> (Scene, Camera, render options), read and written by the C++ core.

The format is documented in docs/scene-format.md and, exactly, by docs/scene.schema.json.
Reading is strict: an unknown field, a wrong type or value, a missing required field raises
:class:`envmap.InvalidInputError` naming the file, the JSON pointer and what was expected
(``scene.json: /objects/2/material/ior: expected a number > 0, got "glass"``, with
``did you mean 'radius'?`` for a misspelt field); a missing file raises
:class:`envmap.EnvmapFileNotFoundError`; a file that is not JSON, :class:`envmap.EnvmapIOError`.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

from envmap import _core
from envmap.scene import Camera, Scene

__all__ = ["load_scene", "make_environment", "parse_scene", "save_scene"]


def load_scene(path: str | os.PathLike[str]) -> tuple[Scene, Camera, dict[str, Any]]:
    """Reads a scene file.

    Returns:
        ``(scene, camera, options)``; ``options`` holds ``mode``, ``filter``, ``spp``,
        ``threads``, ``aovs`` and ``max_depth``, the keyword arguments of :func:`envmap.render`, so
        ``envmap.render(scene, camera, **options)`` renders the file as written.
    """
    core_scene, camera, options = _core.load_scene(os.fspath(path))
    return Scene._wrap(core_scene, core_scene.environment), camera, options


def parse_scene(
    text: str, name: str = "<string>", base_dir: str | os.PathLike[str] = "."
) -> tuple[Scene, Camera, dict[str, Any]]:
    """As :func:`load_scene`, from JSON text; ``name`` labels error messages and ``base_dir``
    resolves relative paths."""
    core_scene, camera, options = _core.parse_scene(text, name, os.fspath(base_dir))
    return Scene._wrap(core_scene, core_scene.environment), camera, options


def save_scene(
    path: str | os.PathLike[str],
    scene: Scene,
    camera: Camera,
    *,
    mode: str = "envmap",
    filter: str = "bilinear",
    spp: int = 1,
    threads: int = 0,
    aovs: Sequence[str] = (),
    max_depth: int = 8,
) -> None:
    """Writes ``scene``, ``camera`` and the render options as a canonical scene file (a render
    ``probe`` is not part of a scene file).

    Every field is written (defaults included), transforms as one row-major matrix, paths
    relative to the file's folder; loading it back gives the same scene, and saving that
    gives identical text. An environment map or Phong texture that was not made from a file
    or a built-in (e.g. from a numpy array) is written beside the file, as
    ``<name>.environment.exr`` / ``<name>.texture<id>.exr``. The write is atomic.
    """
    _core.save_scene(
        os.fspath(path),
        scene._scene,
        camera,
        mode=mode,
        filter=filter,
        spp=spp,
        threads=threads,
        aovs=list(aovs),
        max_depth=max_depth,
    )


def make_environment(
    builtin: str = "",
    *,
    width: int = 1024,
    file: str | os.PathLike[str] = "",
    layout: str = "",
    mirror: bool = False,
) -> Any:
    """An environment map from a built-in (``"sky"``, ``"axes"``; ``layout`` ``"latlong"``,
    ``"cube"`` (faces width / 4) or ``"sphere"``) or from an image file (``layout`` ``"auto"``
    or a file layout), exactly as a scene file's ``environment`` makes it; :func:`save_scene`
    then writes it by reference instead of as a side file."""
    return _core.make_environment(
        builtin=builtin, width=width, file=os.fspath(file), layout=layout, mirror=mirror
    )
