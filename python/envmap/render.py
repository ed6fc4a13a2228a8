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

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import DTypeLike

from envmap import _core
from envmap.errors import InvalidInputError
from envmap.names import names
from envmap.scene import Scene

__all__ = ["AOVS", "MODES", "RenderOptions", "RenderResult", "render"]

MODES: tuple[str, ...] = tuple(m for m in names("mode") if m != "compare")
"""The render modes (``"compare"``, the table's last, is :func:`envmap.compare`)."""

AOVS: tuple[str, ...] = names("aov")
"""Auxiliary outputs, all of the pixel-centre primary ray, world space:
``depth`` (H x W) ray distance, +inf on a miss; ``normal`` (H x W x 3) unit shading normal facing
the ray, 0 on a miss; ``position`` (H x W x 3) hit point; ``object_id`` (H x W) the object's
id, -1 on a miss; ``direction`` (H x W x 3) the direction looked up in the environment (primary
direction on a miss, reflected for mirrors, refracted for glass, interpolated and unnormalised
in fixed-function mode), 0 where nothing is looked up; ``uv`` (H x W x 2) texture coordinates of
textured Phong surfaces, 0 elsewhere; ``label`` (H x W, raytrace mode only) the path label code
(:data:`envmap.probe.LABELS`; PROXY, 8, comes only from :func:`envmap.compare`); ``flags``
(H x W, raytrace mode only) the bit mask
``1 << code`` of every assumption broken along the true path."""


RenderOptions = _core.RenderOptions
"""How to render: ``RenderOptions(mode="envmap", filter="bilinear", spp=1, threads=0, aovs=(),
max_depth=8, probe=None)``, each an attribute too (see :func:`render` for their meaning). The
constructor validates the whole; setting an attribute checks its type and names, and
:func:`render` checks the rest."""


@dataclass(frozen=True, repr=False)
class RenderResult:
    """What :func:`render` returns: ``image`` (H x W x 3 float32, linear RGB) and ``aovs`` (name
    -> float32 array, see :data:`AOVS`; empty unless asked for). ``np.asarray(result)`` is the
    image."""

    image: np.ndarray
    aovs: dict[str, np.ndarray] = field(default_factory=dict)
    profile: dict[str, float] = field(default_factory=dict)
    """Where the time went (cpp/envmap/render/render_profile.h, RenderProfile), summed over
    threads: ``generate_ns``, ``intersect_ns``, ``shade_ns`` for the tile loop's stages and
    ``rays`` (primary rays); within shading, ``secondary_intersect_ns`` for ``secondary_rays``
    (the ray tracer's rays after the primary ones) and ``lookup_ns`` for ``lookups`` (the
    batched map reads). bench/ prints them as ns per ray. Timing only: the image does not
    depend on it."""

    def __getitem__(self, name: str) -> np.ndarray:
        """``result["depth"]`` is ``result.aovs["depth"]``."""
        return self.aovs[name]

    def __array__(self, dtype: DTypeLike | None = None, copy: bool | None = None) -> np.ndarray:
        """The image, so that numpy functions take a result as its image."""
        image = self.image
        if dtype is not None and np.dtype(dtype) != image.dtype:
            if copy is False:
                raise ValueError("RenderResult: converting the image to another dtype needs a copy")
            return image.astype(dtype)
        return image.copy() if copy else image

    def __repr__(self) -> str:
        height, width = self.image.shape[:2]
        finite = self.image[np.isfinite(self.image)]
        low, high = (float(finite.min()), float(finite.max())) if finite.size else (np.nan, np.nan)
        return (
            f"RenderResult(image={width}x{height}x{self.image.shape[2]}, "
            f"range=[{low:.4g}, {high:.4g}], aovs={list(self.aovs)})"
        )

    def _repr_png_(self) -> bytes:
        """Jupyter: the image as its default PNG (0 EV, clip), at most 256 pixels wide."""
        from envmap.display import render_png

        return render_png(self)

    def save(
        self, path: str | os.PathLike[str], *, exposure: float | str = 0.0, tonemap: str = "clip"
    ) -> list[str]:
        """Writes the render as ``envmap render -o path`` does: the image at ``path`` (8-bit
        formats tone-mapped by ``exposure`` and ``tonemap``, as :func:`envmap.imwrite`; EXR
        linear), and the AOVs, if any, beside it in ``<path without extension>.aovs.exr`` in
        their order (:func:`envmap.read_aovs` reads both back). Returns the paths written."""
        written = _core.write_render(
            os.fspath(path), self.image, self.aovs, exposure=exposure, tonemap=tonemap
        )
        return [str(p) for p in written]


def render(
    scene: Scene,
    camera: _core.Camera,
    options: RenderOptions | Mapping[str, Any] | None = None,
    *,
    progress: Callable[[float], object] | None = None,
    **kwargs: Any,
) -> RenderResult:
    """Renders ``scene`` through ``camera``.

    The options are ``options`` (a :class:`RenderOptions`, or a mapping of its fields such as
    the options :func:`envmap.load_scene` returns; None: the defaults) with the keyword
    arguments, its fields, set over them: ``render(scene, camera, mode="raytrace")``,
    ``render(scene, camera, RenderOptions(spp=4), threads=1)``, ``render(scene, camera,
    options, aovs=["depth"])`` with a scene file's options.

    Args:
        mode: ``"envmap"`` (default), ``"fixed-function"`` or ``"raytrace"``.
        filter: environment-map filter, ``"nearest"``, ``"bilinear"`` (default),
            ``"trilinear"`` (mip level from a ray-cone footprint, so curved mirrors do not sparkle)
            or ``"area"`` (the box average over that footprint from summed-area tables; lat-long
            and cube maps; docs/glossy.md).
        spp: samples per pixel, 1..4096 (1, the default = the pixel centre; more: a fixed
            stratified pattern).
        threads: worker threads, 0 (default) = all hardware threads.
        aovs: a name or names from :data:`AOVS` (default none).
        max_depth: raytrace mode: most surface interactions of a path (the primary hit is the
            first), 1..64 (default 8); rays past it read the environment map.
        probe: envmap mode: a :class:`envmap.Probe` read instead of the scene's environment.
        fresnel: raytrace mode, glass: ``"split"`` (default) follows reflection and transmission
            weighted by the Fresnel reflectance F and 1 - F (deterministic, noise-free at 1 spp);
            ``"sample"`` follows one, reflection with probability F (as Mitsuba 3 and pbrt-v4:
            unbiased and noisy, one path per sample).
        seed: with ``fresnel="sample"``, the seed of the random numbers (default 0): the image
            is a pure function of it, the same for every thread count.
        environment_at_infinity: raytrace mode: every ray after the primary hit, and every
            shadow ray, reads the map and never the scene (default False): the reference of
            :func:`envmap.compare`'s error decomposition (docs/compare.md); max_depth is then
            ignored and the label / flags AOVs refused.
        progress: called from the calling thread with the fraction done (increasing, ending
            with 1.0); an exception it raises cancels the render.

    Returns:
        A :class:`RenderResult`: the H x W x 3 float32 linear image and the AOV arrays.

    Raises:
        InvalidInputError: an unknown mode, filter or AOV, spp, threads or max_depth out of range
            or not integers, label/flags outside the raytrace mode, a probe that is not a Probe,
            options that are not RenderOptions, an empty scene.
        TypeError: a keyword argument that is not an option.
        KeyboardInterrupt: Ctrl-C (the render stops within a fraction of a second).
    """
    if not isinstance(scene, Scene):
        raise InvalidInputError(f"scene: expected an envmap.Scene, got {type(scene).__name__}")
    if not isinstance(camera, _core.Camera):
        raise InvalidInputError(f"camera: expected an envmap.Camera, got {type(camera).__name__}")
    if progress is not None and not callable(progress):
        raise InvalidInputError(f"progress: expected a callable or None, got {progress!r}")
    if isinstance(options, Mapping):  # a scene file's options: the same fields as keywords
        kwargs = {**options, **kwargs}
        options = None
    image, arrays, profile = _core.render(scene._scene, camera, options, progress, **kwargs)
    return RenderResult(image=image, aovs=dict(arrays), profile=dict(profile))
