"""Scene files: JSON <-> (Scene, Camera, render options), read and written by the C++ core.

The format is documented in docs/scene-format.md and, exactly, by docs/scene.schema.json.
Reading is strict: an unknown field, a wrong type or value, a missing required field raises
:class:`envmap.InvalidInputError` naming the file, the JSON pointer and what was expected
(``scene.json: /objects/2/material/ior: expected a number > 0, got "glass"``, with
``did you mean 'radius'?`` for a misspelt field); a missing file raises
:class:`envmap.EnvmapFileNotFoundError`; a file that is not JSON, :class:`envmap.EnvmapIOError`.
"""

from __future__ import annotations

import json
import os
import weakref
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

from envmap import _core
from envmap.errors import InvalidInputError
from envmap.probe import Probe
from envmap.scene import Camera, Scene

__all__ = [
    "DeclaredProbe",
    "SceneFile",
    "load_scene",
    "load_scene_file",
    "make_environment",
    "parse_scene",
    "parse_scene_file",
    "probe_cache_dir",
    "save_scene",
]

# Probes made from a declaration -> the declaration (JSON text), so save_scene can write it back.
_DECLARATIONS: weakref.WeakKeyDictionary[Probe, str] = weakref.WeakKeyDictionary()


@dataclass(frozen=True)
class DeclaredProbe:
    """A scene file's ``probe``, captured while the file loaded (or read from the cache).

    Attributes:
        probe: the :class:`envmap.Probe` (``render(..., mode="envmap", probe=...)`` reads it).
        declaration: the declaration in canonical scene-file form (every field).
        hash: the content hash naming the cache file (16 hex digits; docs/scene-format.md).
        cache_file: the cache file (``""`` if there is no cache folder).
        from_cache: the map was read from ``cache_file`` rather than captured.
    """

    probe: Probe
    declaration: dict[str, Any]
    hash: str
    cache_file: str
    from_cache: bool


class SceneFile(NamedTuple):
    """What a scene file holds: ``options`` as :func:`load_scene` returns them, and the declared
    probe (whatever the mode; ``options`` holds it as ``probe`` only in ``envmap`` mode)."""

    scene: Scene
    camera: Camera
    options: dict[str, Any]
    probe: DeclaredProbe | None


def _scene_file(core_scene: Any, camera: Camera, options: dict[str, Any], info: Any) -> SceneFile:
    declared = None
    if info is not None:
        probe = Probe._from_core(info["probe"])
        _DECLARATIONS[probe] = info["declaration"]
        declared = DeclaredProbe(
            probe,
            json.loads(info["declaration"]),
            info["hash"],
            info["cache_file"],
            info["from_cache"],
        )
        if options["mode"] == "envmap":
            options["probe"] = probe
    return SceneFile(Scene._wrap(core_scene, core_scene.environment), camera, options, declared)


def load_scene_file(path: str | os.PathLike[str]) -> SceneFile:
    """Reads a scene file, capturing its ``probe`` if it declares one (through the cache in
    :func:`probe_cache_dir`)."""
    return _scene_file(*_core.load_scene(os.fspath(path)))


def parse_scene_file(
    text: str, name: str = "<string>", base_dir: str | os.PathLike[str] = "."
) -> SceneFile:
    """As :func:`load_scene_file`, from JSON text; ``name`` labels error messages and
    ``base_dir`` resolves relative paths."""
    return _scene_file(*_core.parse_scene(text, name, os.fspath(base_dir)))


def load_scene(path: str | os.PathLike[str]) -> tuple[Scene, Camera, dict[str, Any]]:
    """Reads a scene file.

    Returns:
        ``(scene, camera, options)``; ``options`` holds ``mode``, ``filter``, ``spp``,
        ``threads``, ``aovs``, ``max_depth`` and, in ``envmap`` mode with a declared probe,
        ``probe``: the keyword arguments of :func:`envmap.render`, so
        ``envmap.render(scene, camera, **options)`` renders the file as written.
    """
    return load_scene_file(path)[:3]


def parse_scene(
    text: str, name: str = "<string>", base_dir: str | os.PathLike[str] = "."
) -> tuple[Scene, Camera, dict[str, Any]]:
    """As :func:`load_scene`, from JSON text; ``name`` labels error messages and ``base_dir``
    resolves relative paths."""
    return parse_scene_file(text, name, base_dir)[:3]


def probe_cache_dir() -> str:
    """Where declared probes are cached: ``$ENVMAP_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/envmap/probes``, else ``~/.cache/envmap/probes`` (``""`` if none is set)."""
    return str(_core.probe_cache_dir())


def _declaration(probe: Probe | DeclaredProbe | None) -> str:
    if probe is None:
        return ""
    if isinstance(probe, DeclaredProbe):
        return json.dumps(probe.declaration)
    text = _DECLARATIONS.get(probe) if isinstance(probe, Probe) else None
    if text is None:
        raise InvalidInputError(
            "probe: only a probe declared by a scene file can be saved (as its declaration), "
            f"got {probe!r}"
        )
    return text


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
    probe: Probe | DeclaredProbe | None = None,
) -> None:
    """Writes ``scene``, ``camera`` and the render options as a canonical scene file.

    ``probe`` (a probe a scene file declared, or its :class:`DeclaredProbe`) is written as the
    file's ``probe`` declaration, not as pixels; other probes raise
    :class:`envmap.InvalidInputError`.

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
        probe=_declaration(probe),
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
