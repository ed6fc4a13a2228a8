"""Rendering a :class:`~envmap.Scene` through a :class:`~envmap.Camera`.

Modes (docs/compare.md): ``"envmap"`` — classic per-pixel environment mapping: the reflected (and,
for glass, single-interface refracted) direction looks the environment map up, with no
occlusion and no inter-reflection; ``"fixed-function"`` — what an OpenGL 1.x program did:
per-vertex texgen and lighting interpolated across each triangle, combined by the texture
environment mode; ``"raytrace"`` — true multi-bounce (Whitted) ray tracing: mirrors, glass with
the exact Fresnel split through both interfaces and total internal reflection, local
environment geometry shaded as what it is, up to ``max_depth`` interactions per path; its
``label`` and ``flags`` AOVs classify each pixel's true path (``cpp/envmap/render/path_label.h``).
``probe`` (an :class:`envmap.Probe`) makes the ``envmap`` mode read a captured, optionally
parallax-corrected map instead of the scene's environment.

The render releases the GIL, reports progress and stops on Ctrl-C (``KeyboardInterrupt``).
The output is bit-identical for every ``threads``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

from envmap import _core
from envmap.errors import InvalidInputError
from envmap.probe import Probe
from envmap.scene import Scene

__all__ = ["AOVS", "MODES", "RenderResult", "render"]

MODES = ("envmap", "fixed-function", "raytrace")
"""The render modes."""

AOVS = ("depth", "normal", "position", "object_id", "direction", "uv", "label", "flags")
"""Auxiliary outputs, all of the pixel-centre primary ray, world space:
``depth`` (H x W) ray distance, +inf on a miss; ``normal`` (H x W x 3) unit shading normal facing
the ray, 0 on a miss; ``position`` (H x W x 3) hit point; ``object_id`` (H x W) the object's
id, -1 on a miss; ``direction`` (H x W x 3) the direction looked up in the environment (primary
direction on a miss, reflected for mirrors, refracted for glass, interpolated and unnormalised
in fixed-function mode), 0 where nothing is looked up; ``uv`` (H x W x 2) texture coordinates of
textured Phong surfaces, 0 elsewhere; ``label`` (H x W, raytrace mode only) the path label code
0..7 (:data:`envmap.probe.LABELS`); ``flags`` (H x W, raytrace mode only) the bit mask
``1 << code`` of every assumption broken along the true path."""


@dataclass(frozen=True)
class RenderResult:
    """A render with auxiliary outputs: ``image`` (H x W x 3 float32, linear RGB) and ``aovs``
    (name -> float32 array, see :data:`AOVS`)."""

    image: np.ndarray
    aovs: dict[str, np.ndarray] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        """``result["depth"]`` is ``result.aovs["depth"]``."""
        return self.aovs[name]


def _int(value: object, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InvalidInputError(f"{name}: expected an integer, got {value!r}")
    return int(value)


def render(
    scene: Scene,
    camera: _core.Camera,
    mode: str = "envmap",
    filter: str = "bilinear",
    spp: int = 1,
    threads: int = 0,
    progress: Callable[[float], object] | None = None,
    aovs: Iterable[str] = (),
    max_depth: int = 8,
    probe: Probe | None = None,
) -> np.ndarray | RenderResult:
    """Renders ``scene`` through ``camera``.

    Args:
        mode: ``"envmap"`` or ``"fixed-function"``.
        filter: environment-map filter, ``"nearest"``, ``"bilinear"`` or ``"trilinear"`` (mip
            level from a ray-cone footprint, so curved mirrors do not sparkle).
        spp: samples per pixel, 1..4096 (1 = the pixel centre; more: a fixed stratified pattern).
        threads: worker threads, 0 = all hardware threads.
        progress: called from the calling thread with the fraction done (increasing, ending
            with 1.0); an exception it raises cancels the render.
        aovs: names from :data:`AOVS`.
        max_depth: raytrace mode: most surface interactions of a path (the primary hit is the
            first), 1..64; rays past it read the environment map.
        probe: envmap mode: a :class:`envmap.Probe` read instead of the scene's environment.

    Returns:
        The H x W x 3 float32 linear image, or, when ``aovs`` is not empty, a
        :class:`RenderResult` holding it and the AOV arrays.

    Raises:
        InvalidInputError: an unknown mode, filter or AOV, spp, threads or max_depth out of range,
            label/flags outside the raytrace mode, a probe that is not a Probe, an empty scene.
        KeyboardInterrupt: Ctrl-C (the render stops within a fraction of a second).
    """
    if not isinstance(scene, Scene):
        raise InvalidInputError(f"scene: expected an envmap.Scene, got {type(scene).__name__}")
    if not isinstance(camera, _core.Camera):
        raise InvalidInputError(f"camera: expected an envmap.Camera, got {type(camera).__name__}")
    if isinstance(aovs, str):
        aovs = (aovs,)
    names = [str(a) for a in aovs]
    if progress is not None and not callable(progress):
        raise InvalidInputError(f"progress: expected a callable or None, got {progress!r}")
    if probe is not None and not isinstance(probe, Probe):
        raise InvalidInputError(
            f"probe: expected an envmap.Probe or None, got {type(probe).__name__}"
        )
    image, arrays = _core.render(
        scene._scene,
        camera,
        mode=mode,
        filter=filter,
        spp=_int(spp, "spp"),
        threads=_int(threads, "threads"),
        aovs=names,
        progress=progress,
        max_depth=_int(max_depth, "max_depth"),
        probe=None if probe is None else probe._probe,
    )
    if not names:
        return image
    return RenderResult(image=image, aovs=dict(arrays))
