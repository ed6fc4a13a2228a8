"""Scene files: JSON <-> (Scene, Camera, render options), read and written by the C++ core.

The format is documented in docs/scene-format.md and, exactly, by docs/scene.schema.json.
Reading is strict: an unknown field, a wrong type or value, a missing required field raises
:class:`envmap.InvalidInputError` naming the file, the JSON pointer and what was expected
(``scene.json: /objects/2/material/ior: expected a number > 0, got "glass"``, with
``did you mean "radius"?`` for a misspelt field); a missing file raises
:class:`envmap.EnvmapFileNotFoundError`; a file that is not JSON, :class:`envmap.EnvmapIOError`.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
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
    "make_environment",
    "probe_cache_dir",
    "save_scene",
]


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


class _SceneFileFields(NamedTuple):
    scene: Scene
    camera: Camera
    options: dict[str, Any]


class SceneFile(_SceneFileFields):
    """What :func:`load_scene` returns: the named tuple ``(scene, camera, options)`` — so
    ``scene, camera, options = load_scene(path)`` unpacks it and
    ``envmap.render(scene, camera, **options)`` renders the file as written — and, as an
    attribute outside the tuple, ``probe``: the file's declared probe, whatever the mode
    (``options`` holds it as ``"probe"`` only in ``envmap`` mode), or None.

    ``options`` holds ``mode``, ``filter``, ``spp``, ``threads``, ``aovs``, ``max_depth`` and, in
    ``envmap`` mode with a declared probe, ``probe``: the keyword arguments of
    :func:`envmap.render`.
    """

    probe: DeclaredProbe | None = None  # an instance attribute; None after _replace / _make

    def __new__(
        cls,
        scene: Scene,
        camera: Camera,
        options: dict[str, Any],
        probe: DeclaredProbe | None = None,
    ) -> SceneFile:
        self = super().__new__(cls, scene, camera, options)
        self.probe = probe
        return self

    def __repr__(self) -> str:
        return (
            f"SceneFile(scene={self.scene!r}, camera={self.camera!r}, options={self.options!r}, "
            f"probe={self.probe!r})"
        )


def _scene_file(core_scene: Any, camera: Camera, options: dict[str, Any], info: Any) -> SceneFile:
    declared = None
    if info is not None:
        probe = Probe._from_core(info["probe"])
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


def load_scene(
    source: str | os.PathLike[str] | Mapping[str, Any],
    *,
    base_dir: str | os.PathLike[str] | None = None,
    name: str = "<dict>",
) -> SceneFile:
    """Reads a scene (docs/scene-format.md), capturing its ``probe`` if it declares one (through
    the cache in :func:`probe_cache_dir`).

    Args:
        source: a scene file's path, or the scene itself as a dict (the JSON document as Python
            objects, e.g. from ``json.load``).
        base_dir: for a dict, the folder its relative paths resolve against (default: the
            working directory). A file's paths resolve against the file's folder.
        name: for a dict, what error messages call it (a file's are labelled with its path).

    Returns:
        A :class:`SceneFile`: ``scene, camera, options = load_scene(source)``, and
        ``load_scene(source).probe``.

    Raises:
        InvalidInputError: an unknown field, a wrong type or value, a missing required field
            (named by JSON pointer), or ``base_dir`` / ``name`` given with a path.
        EnvmapFileNotFoundError: a missing scene, environment, texture or mesh file.
        EnvmapIOError: a file that is not valid JSON (or a dict holding NaN or infinity).
    """
    if isinstance(source, (str, os.PathLike)):
        if base_dir is not None or name != "<dict>":
            raise InvalidInputError(
                "load_scene: base_dir= and name= go with a dict; a scene file's paths resolve "
                "against its folder and its errors name it"
            )
        return _scene_file(*_core.load_scene(os.fspath(source)))
    # Anything else goes to the core as JSON, which reports a non-object as it reports a file's.
    text = json.dumps(source)
    folder = "." if base_dir is None else os.fspath(base_dir)
    return _scene_file(*_core.parse_scene(text, name, folder))


def probe_cache_dir() -> str:
    """Where declared probes are cached: ``$ENVMAP_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/envmap/probes``, else ``~/.cache/envmap/probes`` (``""`` if none is set)."""
    return str(_core.probe_cache_dir())


def _declaration(probe: Probe | DeclaredProbe | None) -> str:
    if probe is None:
        return ""
    if isinstance(probe, DeclaredProbe):
        return json.dumps(probe.declaration)
    declaration = probe.declaration if isinstance(probe, Probe) else None
    if declaration is None:
        raise InvalidInputError(
            "probe: only a probe declared by a scene file can be saved (as its declaration), "
            f"got {probe!r}"
        )
    return json.dumps(declaration)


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
    fresnel: str = "split",
    seed: int = 0,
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
        fresnel=fresnel,
        seed=seed,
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
