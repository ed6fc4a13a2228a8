"""Reflection probes: capture a cube map of a scene from a point, and read it back with parallax
correction (``cpp/envmap/probe/capture.h`` and ``probe.h`` hold the exact contracts).

* :func:`capture` renders what a probe at ``at`` holds: six 90° views raytraced from there
  (``mode="raytrace"``), by default without the scene's ``role="object"`` geometry — the probe
  sees the room, not the objects it will light.
* :class:`Probe` pairs such a map with its capture point and a parallax proxy.
  ``render(scene, camera, mode="envmap", probe=probe)`` then reads the probe instead of the
  scene's environment for every reflected and refracted lookup (background pixels still show
  the scene's environment). Parallax: ``"none"`` (the map is at infinity), ``"box"`` (Lagarde &
  Zanuttini 2012: the ray from the hit point is intersected with the proxy box from inside and
  the map is read towards that point from the capture point) or ``"sphere"`` (Bjorke 2004,
  likewise with a sphere). Points outside the proxy read the map uncorrected.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from envmap import _core
from envmap.errors import InvalidInputError
from envmap.names import check, names
from envmap.scene import Scene

__all__ = ["LABELS", "PARALLAX", "Probe", "capture"]

PARALLAX: tuple[str, ...] = names("parallax")
"""The parallax corrections of :class:`Probe`."""

LABELS: tuple[str, ...] = names("label")
"""Path label names in code order (``cpp/envmap/render/path_label.h``): background, agree, self,
inter, parallax, refraction, tir, depth, proxy; the raytrace mode's ``label`` AOV holds the codes
(all but proxy, which only :func:`envmap.compare` sets)."""

Point = tuple[float, float, float]


def _point(value: Any, name: str) -> Point:
    """Three finite numbers, or :class:`InvalidInputError` naming ``name``."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        a = np.empty(0)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{name}: expected 3 finite numbers, got {value!r}")
    return (float(a[0]), float(a[1]), float(a[2]))


def _int(value: object, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InvalidInputError(f"{name}: expected an integer, got {value!r}")
    return int(value)


class Probe:
    """A captured environment map, the point it was captured at and its parallax correction.

    Args:
        cubemap: the map (usually a :class:`~envmap.CubeMap` from :func:`capture`; any
            environment map works).
        at: the capture point (x, y, z).
        parallax: ``"none"``, ``"box"`` or ``"sphere"``.
        proxy: for ``"box"`` ``((x0, y0, z0), (x1, y1, z1))`` with min < max on every axis; for
            ``"sphere"`` ``((cx, cy, cz), r)`` with r > 0; ``None`` for ``"none"``.

    Raises:
        InvalidInputError: an unknown parallax, a missing, malformed, degenerate or non-finite
            proxy, a non-finite ``at``, or a ``cubemap`` that is not an environment map.
    """

    def __init__(
        self,
        cubemap: Any,
        at: ArrayLike,
        parallax: str = "none",
        proxy: Any = None,
    ) -> None:
        if not isinstance(cubemap, _core.EnvironmentMap):
            raise InvalidInputError(
                f"cubemap: expected an envmap environment map, got {type(cubemap).__name__}"
            )
        point = _point(at, "at")
        check("parallax", parallax, "parallax: ")
        if parallax == "none":
            if proxy is not None:
                raise InvalidInputError("proxy: must be None when parallax is 'none'")
            self._probe = _core.Probe.none(cubemap, point)
            return
        if not isinstance(proxy, (tuple, list)) or len(proxy) != 2:
            expected = "((x0, y0, z0), (x1, y1, z1))" if parallax == "box" else "((cx, cy, cz), r)"
            raise InvalidInputError(
                f"proxy: expected {expected} for parallax {parallax!r}, got {proxy!r}"
            )
        if parallax == "box":
            lo, hi = _point(proxy[0], "proxy min"), _point(proxy[1], "proxy max")
            self._probe = _core.Probe.box(cubemap, point, lo, hi)
        else:
            radius = proxy[1]
            if isinstance(radius, bool) or not isinstance(radius, (int, float, np.number)):
                raise InvalidInputError(f"proxy radius: expected a number, got {radius!r}")
            self._probe = _core.Probe.sphere(
                cubemap, point, _point(proxy[0], "proxy center"), float(radius)
            )

    @classmethod
    def _from_core(cls, core_probe: Any) -> Probe:
        """Wraps a ``_core.Probe`` (e.g. one a scene file declared)."""
        probe = cls.__new__(cls)
        probe._probe = core_probe
        return probe

    @property
    def map(self) -> Any:
        """The environment map the probe reads."""
        return self._probe.map

    @property
    def at(self) -> Point:
        """The capture point."""
        return self._probe.at

    @property
    def parallax(self) -> str:
        """``"none"``, ``"box"`` or ``"sphere"``."""
        return self._probe.parallax

    @property
    def proxy(self) -> Any:
        """The proxy as given (box: (min, max); sphere: (center, radius)), or None."""
        return self._probe.proxy

    @property
    def declaration(self) -> dict[str, Any] | None:
        """The scene-file ``probe`` declaration this probe was captured from (every field, as
        :func:`envmap.save_scene` writes it back), or None for a probe made otherwise."""
        text = self._probe.declaration
        return None if text is None else dict(json.loads(text))

    def lookup_direction(self, points: ArrayLike, dirs: ArrayLike) -> np.ndarray:
        """The (unnormalised, float32) directions the map is read in for rays leaving ``points``
        along ``dirs`` (both (..., 3), broadcast together)."""
        p, d = np.broadcast_arrays(
            np.asarray(points, dtype=np.float32), np.asarray(dirs, dtype=np.float32)
        )
        return self._probe.lookup_direction(np.ascontiguousarray(p), np.ascontiguousarray(d))

    def __repr__(self) -> str:
        return f"Probe(at={self.at}, parallax={self.parallax!r}, proxy={self.proxy})"


def capture(
    scene: Scene,
    at: ArrayLike,
    size: int,
    exclude_objects: bool = True,
    max_depth: int = 8,
    threads: int = 0,
    progress: Callable[[float], object] | None = None,
    filter: str = "bilinear",
    spp: int = 1,
    fresnel: str = "split",
    seed: int = 0,
) -> Any:
    """The cube map a probe at ``at`` holds: each texel raytraced from ``at`` along the cube-map
    direction of its centre (``spp`` > 1: the render's stratified pattern within the texel).

    Args:
        scene: the scene.
        at: the capture point (x, y, z), finite.
        size: face size in texels, 1..8192.
        exclude_objects: ignore ``role="object"`` geometry (the usual probe: it sees the room).
        max_depth: most surface interactions per path, 1..64 (as ``render(mode="raytrace")``).
        threads: worker threads, 0 = all; the result is the same for every value.
        progress: called with the fraction done; an exception it raises cancels the capture.
        filter: environment-map filter for rays that leave the scene.
        spp: samples per texel, 1..4096.
        fresnel, seed: the ray tracer's handling of glass, as :func:`envmap.render`.

    Returns:
        A :class:`~envmap.CubeMap` (6 x size x size x 3, linear RGB).

    Raises:
        InvalidInputError: a bad ``at``, ``size``, ``max_depth``, ``spp``, ``threads`` or filter.
        KeyboardInterrupt: Ctrl-C.
    """
    if not isinstance(scene, Scene):
        raise InvalidInputError(f"scene: expected an envmap.Scene, got {type(scene).__name__}")
    if progress is not None and not callable(progress):
        raise InvalidInputError(f"progress: expected a callable or None, got {progress!r}")
    return _core.capture(
        scene._scene,
        _point(at, "at"),
        _int(size, "size"),
        exclude_objects=bool(exclude_objects),
        filter=filter,
        max_depth=max_depth,
        spp=spp,
        threads=threads,
        progress=progress,
        fresnel=fresnel,
        seed=seed,
    )
