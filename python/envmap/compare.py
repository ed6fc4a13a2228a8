"""Where and why environment mapping departs from ray tracing, pixel by pixel (docs/compare.md).

:func:`compare` renders the same pixels twice, in ``envmap`` mode (classic environment mapping)
and in ``raytrace`` mode (true multi-bounce ray tracing), with the same samples per pixel and
the same environment filter in both, so the difference measures the approximation, not
aliasing. Per pixel it reports:

- ``error``: the mean over R, G, B of ``|envmap - raytrace|`` (linear radiance);
- ``flip``: NVIDIA's HDR-FLIP perceptual error in [0, 1] of the envmap render against the
  raytrace render (:mod:`envmap.flip`): whether a viewer would see the difference (None with
  ``flip=False``: FLIP costs more than both renders of a small image, see docs/compare.md);
- ``label``: the first assumption of environment mapping the true path breaks (:class:`Label`;
  ``PROXY`` where a parallax-corrected probe's proxy disagrees with the scene);
- ``flags``: a bit mask, bit ``1 << label``, of every assumption broken anywhere along the true
  path (branches of weight below 1e-3 ignored);

and, per label, the pixel count, the fraction of object pixels (labels other than
``BACKGROUND``; 0 for ``BACKGROUND`` itself), the mean and max error and the mean FLIP (0 for
no pixels; the ``mean_flip`` key is absent when FLIP was not computed).

With ``decompose`` (the default for scenes with rough or Diffuse / Phong objects) a third
render, the ray tracer with the environment at infinity (``environment_at_infinity``: the same
first-bounce sampling, every later ray and shadow ray reading the map), splits each pixel's
signed error ``mean_RGB(envmap - raytrace)`` exactly into

- ``prefilter_error`` = ``mean_RGB(envmap - reference)``: what the envmap mode's treatment of
  the first bounce costs (the lobe's filtered lookup or split sum, SH9 irradiance, filtering);
- ``visibility_error`` = ``mean_RGB(reference - raytrace)``: what the scene's geometry costs
  (self, inter, parallax, refraction, shadows: everything the map at infinity ignores);

and each label's stats gain ``mean_prefilter_error`` and ``mean_visibility_error``, the means of
their absolute values (docs/compare.md).

Labels and flags are of the pixel-centre path (whatever ``spp``): with ``spp`` > 1 a silhouette
pixel averages samples of both sides and may show error while labelled ``BACKGROUND``.
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from enum import IntEnum
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from envmap import _core
from envmap.errors import EnvmapIOError, InvalidInputError
from envmap.figure import PANELS
from envmap.names import check, names
from envmap.probe import Probe
from envmap.scene import Camera, Scene

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["LABEL_MEANINGS", "STAT_FIELDS", "Comparison", "Label", "compare", "needs_decomposition"]


class _LabelCode(IntEnum):
    @property
    def bit(self) -> int:
        """This label's bit in ``Comparison.flags``."""
        return 1 << int(self)


# The members come from the core's path-label table (cpp/envmap/render/path_label.h), in code
# order, upper-cased: BACKGROUND = 0, AGREE, SELF, INTER, PARALLAX, REFRACTION, TIR, DEPTH,
# PROXY = 8, IRRADIANCE = 9, LOBE = 10.
Label = _LabelCode("Label", [(name.upper(), code) for code, name in enumerate(names("label"))])
Label.__doc__ = (
    "Per-pixel label codes: the first assumption of environment mapping the true path breaks."
)


LABEL_MEANINGS: dict[Label, str] = {
    Label.BACKGROUND: "no object hit",
    Label.AGREE: "the true path escapes to the map after the same first bounce: "
    "differences are filtering only",
    Label.SELF: "the secondary ray hits the same object (self-reflection, self-occlusion)",
    Label.INTER: "the secondary ray hits another object",
    Label.PARALLAX: "the secondary ray hits local environment geometry: the map is not "
    "infinitely far",
    Label.REFRACTION: "the transmitted ray meets a second interface the map ignores",
    Label.TIR: "total internal reflection inside the object",
    Label.DEPTH: "the true path was cut by max_depth",
    Label.PROXY: "the probe's parallax proxy disagrees with the scene along the reflected ray: "
    "the lookup reads the wrong texels",
    Label.IRRADIANCE: "a Diffuse / Phong object lit by the map: SH9 irradiance (truncated, "
    "unoccluded) against the map's true, shadowed and inter-reflected light",
    Label.LOBE: "a rough (GGX) surface whose mirror-like skeleton path escapes: only the envmap "
    "mode's treatment of the lobe (its filtered lookup, N = V = R) differs",
}
"""What each label means (docs/compare.md)."""

DECOMPOSITION_FIELDS = ("mean_prefilter_error", "mean_visibility_error")
"""The per-label statistics of the error decomposition (means of ``|prefilter_error|`` and
``|visibility_error|`` over the label's pixels)."""

STAT_FIELDS = ("pixels", "fraction", "mean_error", "max_error", "mean_flip", *DECOMPOSITION_FIELDS)
"""The per-label statistics, in table order (``mean_flip`` only with FLIP, the last two only
with the error decomposition)."""

ERROR_PNG_NOTE = (
    "error.png: mean |envmap - raytrace| over RGB (linear), log scale 1e-4 (and below, "
    "including 0: darkest) to 1 (and above: brightest), matplotlib 'inferno'"
)

FLIP_PNG_NOTE = (
    "flip.png: HDR-FLIP of envmap against raytrace (linear renders), 0 (darkest) to 1 "
    "(brightest), matplotlib 'magma'"
)


@dataclass(frozen=True, eq=False)
class Comparison:
    """The result of :func:`compare`.

    Attributes:
        envmap: H x W x 3 float32, the ``envmap``-mode render (linear RGB).
        raytrace: H x W x 3 float32, the ``raytrace``-mode render.
        error: H x W float32, mean absolute RGB difference.
        flip: H x W float32, HDR-FLIP of ``envmap`` against ``raytrace`` (:mod:`envmap.flip`);
            None when compared with ``flip=False``.
        labels: H x W uint8, :class:`Label` codes.
        flags: H x W uint32, bit masks ``sum(1 << label)`` of every broken assumption.
        stats: label name -> {"pixels": int, "fraction": float, "mean_error": float,
            "max_error": float, "mean_flip": float, "mean_prefilter_error": float,
            "mean_visibility_error": float}, for every label in code order; without FLIP there
            is no ``"mean_flip"`` key, without the decomposition no ``"mean_prefilter_error"``
            or ``"mean_visibility_error"`` (:attr:`stat_fields` lists the keys).
        reference: H x W x 3 float32, the raytrace render with the environment at infinity
            (the decomposition's reference); None without the decomposition.
        prefilter_error: H x W float64, ``mean_RGB(envmap - reference)`` (signed); None
            without the decomposition.
        visibility_error: H x W float64, ``mean_RGB(reference - raytrace)`` (signed); None
            without it. ``prefilter_error + visibility_error`` equals :attr:`signed_error` to
            float64 rounding (~1e-16 relative).
    """

    envmap: np.ndarray
    raytrace: np.ndarray
    error: np.ndarray
    flip: np.ndarray | None
    labels: np.ndarray
    flags: np.ndarray
    stats: dict[str, dict[str, Any]]
    reference: np.ndarray | None = None
    prefilter_error: np.ndarray | None = None
    visibility_error: np.ndarray | None = None

    @property
    def stat_fields(self) -> tuple[str, ...]:
        """The keys of each label's stats: :data:`STAT_FIELDS`, without ``mean_flip`` when
        FLIP was not computed and without :data:`DECOMPOSITION_FIELDS` when the error was not
        decomposed."""
        return tuple(
            f
            for f in STAT_FIELDS
            if (f != "mean_flip" or self.flip is not None)
            and (f not in DECOMPOSITION_FIELDS or self.prefilter_error is not None)
        )

    @property
    def signed_error(self) -> np.ndarray:
        """H x W float64, ``mean_RGB(envmap - raytrace)``: the error with its sign (``error``
        is the mean of the absolute differences)."""
        return _channel_mean(self.envmap, self.raytrace)

    def require_flip(self, what: str) -> np.ndarray:
        """The FLIP map, or InvalidInputError naming ``what`` asked for it."""
        if self.flip is None:
            raise InvalidInputError(
                f"{what}: this comparison has no FLIP (compared with flip=False / --no-flip); "
                "compare with flip=True to get it"
            )
        return self.flip

    @property
    def object_pixels(self) -> int:
        """Pixels whose label is not BACKGROUND."""
        return int(np.count_nonzero(self.labels != Label.BACKGROUND))

    def table(self) -> str:
        """The stats as a text table (labels with no pixels left out)."""
        with_flip = self.flip is not None
        parts = self.prefilter_error is not None
        lines = [
            f"{'label':<12}{'pixels':>10}{'of object':>11}{'mean error':>13}{'max error':>12}"
            + (f"{'mean FLIP':>11}" if with_flip else "")
            + (f"{'prefilter':>12}{'visibility':>12}" if parts else "")
        ]
        for name, s in self.stats.items():
            if s["pixels"]:
                lines.append(
                    f"{name:<12}{s['pixels']:>10d}{100 * s['fraction']:>10.2f}%"
                    f"{s['mean_error']:>13.4g}{s['max_error']:>12.4g}"
                    + (f"{s['mean_flip']:>11.4f}" if with_flip else "")
                    + (
                        f"{s['mean_prefilter_error']:>12.4g}{s['mean_visibility_error']:>12.4g}"
                        if parts
                        else ""
                    )
                )
        return "\n".join(lines)

    def figure(
        self,
        title: str | None = None,
        exposure: float | str = 0.0,
        tonemap: str = "clip",
        *,
        panels: Sequence[str] | str | None = None,
        crop: Sequence[int] | None = None,
        insets: Sequence[Sequence[int]] = (),
        layout: str = "row",
        dpi: float = 100.0,
    ) -> Figure:
        """A matplotlib figure (Agg, no display) of the chosen ``panels`` (names of
        :data:`envmap.figure.PANELS`, or one comma-separated string; None: all of them, but
        ``flip`` only if FLIP was computed, and asking for it without raises), edge to edge in one
        ``"row"`` or a ``"grid"``, each picture at an integer magnification of its pixels
        (PDF/SVG embed them at native resolution), colour bars labelled; see
        :mod:`envmap.figure` for ``crop`` and ``insets`` (``(x0, y0, x1, y1)`` pixel
        rectangles, x1 and y1 exclusive). ``figure.savefig("fig.pdf")`` writes it.

        ``exposure`` (stops, or ``"auto"``: resolved once from the raytrace render and used
        for both) and ``tonemap`` (a tone curve) are those of :func:`envmap.tonemap`; they
        change only how the renders are shown, never the error, FLIP or the stats."""
        from envmap.figure import comparison_figure

        return comparison_figure(
            self,
            self.panels() if panels is None else panels,
            crop=crop,
            insets=insets,
            exposure=self._exposure(exposure),
            tonemap=tonemap,
            layout=layout,
            title=title,
            dpi=dpi,
        )

    def panels(self) -> list[str]:
        """Every panel of :data:`envmap.figure.PANELS` this comparison can show (``flip`` only
        if FLIP was computed)."""
        return [p for p in PANELS if p != "flip" or self.flip is not None]

    def ldr_flip(self, exposure: float | str = 0.0, tonemap: str = "clip") -> np.ndarray:
        """LDR-FLIP (H x W float32) of the two renders as shown, tone-mapped by ``exposure`` and
        ``tonemap`` and sRGB-encoded: whether a viewer of the PNGs would see the difference.
        ``flip`` is HDR-FLIP of the linear renders."""
        from envmap.flip import ldr_flip
        from envmap.plot import tonemap as display

        stops = self._exposure(exposure)
        return ldr_flip(
            display(self.raytrace, stops, tonemap), display(self.envmap, stops, tonemap)
        )

    def __repr__(self) -> str:
        height, width = self.labels.shape
        present = [label.name for label in Label if self.stats[label.name]["pixels"]]
        flip = "None" if self.flip is None else f"{float(self.flip.mean()):.3g}"
        return (
            f"Comparison({width}x{height}, object_pixels={self.object_pixels}, "
            f"error=[{float(self.error.min()):.3g}, {float(self.error.max()):.3g}], "
            f"mean_flip={flip}, labels={present})"
        )

    def _repr_html_(self) -> str:
        """Jupyter: thumbnails of both renders, error, FLIP (if computed) and labels, legend,
        stats table."""
        from envmap.display import comparison_html

        return comparison_html(self)

    def _exposure(self, exposure: float | str) -> float | str:
        """``"auto"`` as the stops that auto exposure gives the raytrace render."""
        from envmap.imageio import auto_exposure

        return auto_exposure(self.raytrace) if exposure == "auto" else exposure

    def save(
        self,
        folder: str | os.PathLike[str],
        title: str | None = None,
        *,
        exposure: float | str = 0.0,
        tonemap: str = "clip",
    ) -> list[Path]:
        """Writes into ``folder`` (created if needed) ``envmap.exr``, ``raytrace.exr`` (linear,
        as rendered), ``envmap.png``, ``raytrace.png`` (sRGB, with ``exposure`` and
        ``tonemap``: :func:`envmap.imwrite`; ``"auto"`` is resolved once from the raytrace
        render and used for both PNGs and the reports), ``error.png`` (the heat map of
        :mod:`envmap.plot`), ``flip.png`` (:func:`envmap.plot.flip_colors`; not written without
        FLIP), ``labels.png``
        (:data:`envmap.plot.LABEL_COLORS`), ``stats.json``, ``report.png`` (:meth:`figure`,
        every panel in a grid, with the same exposure and curve) and ``report.html`` (the
        interactive, self-contained report of :mod:`envmap.report`, starting at that exposure
        and curve). Each file is written whole or not at all. Returns the paths written."""
        from envmap.imageio import imwrite
        from envmap.names import check
        from envmap.plot import error_colors, flip_colors, label_colors, srgb_decode
        from envmap.report import report_html

        check("tone_curve", tonemap, "tonemap: ")
        stops = self._exposure(exposure)
        out = Path(folder)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise EnvmapIOError(f"{out}: cannot create the output folder: {exc.strerror}") from None
        paths = [out / n for n in ("envmap.exr", "raytrace.exr", "envmap.png", "raytrace.png")]
        for path, image in zip(paths[:2], (self.envmap, self.raytrace)):
            imwrite(path, image)
        for path, image in zip(paths[2:], (self.envmap, self.raytrace)):
            imwrite(path, image, exposure=stops, tonemap=tonemap)
        # The PNG writer sRGB-encodes linear values: hand it the decoded display colours, so
        # the file holds exactly the documented 8-bit colours.
        heat_maps = {"error.png": lambda: error_colors(self.error),
                     "labels.png": lambda: label_colors(self.labels)}  # fmt: skip
        if self.flip is not None:
            flip = self.flip
            heat_maps["flip.png"] = lambda: flip_colors(flip)
        for name in ("error.png", "flip.png", "labels.png"):
            if name in heat_maps:
                imwrite(out / name, srgb_decode(heat_maps[name]()).astype(np.float32))
                paths.append(out / name)
        stats: dict[str, Any] = {
            "labels": {label.name: int(label) for label in Label},
            "object_pixels": self.object_pixels,
            "stats": self.stats,
            "error_png": ERROR_PNG_NOTE,
        }
        if self.flip is not None:
            stats["flip_png"] = FLIP_PNG_NOTE
        paths.append(_write_atomic(out / "stats.json", json.dumps(stats, indent=2) + "\n"))
        figure = self.figure(title=title, exposure=stops, tonemap=tonemap, layout="grid")
        paths.append(_write_atomic(out / "report.png", figure, dpi=100))
        html = report_html(self, title=title, exposure=stops, tonemap=tonemap)
        paths.append(_write_atomic(out / "report.html", html))
        return paths


def _write_atomic(path: Path, content: Any, dpi: int = 100) -> Path:
    """Writes text or a matplotlib figure to a temporary file renamed over ``path``."""
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        if isinstance(content, str):
            tmp.write_text(content, encoding="utf-8")
        else:
            content.savefig(tmp, dpi=dpi, format=path.suffix.lstrip("."))
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise EnvmapIOError(f"{path}: cannot write: {exc.strerror}") from None
    return path


def compare(
    scene: Scene,
    camera: Camera,
    max_depth: int = 8,
    probe: Probe | None = None,
    *,
    filter: str = "bilinear",
    spp: int = 1,
    threads: int = 0,
    progress: Callable[[float], object] | None = None,
    mode: str | None = None,
    aovs: Iterable[str] = (),
    fresnel: str = "split",
    seed: int = 0,
    flip: bool = True,
    decompose: bool | None = None,
    environment_at_infinity: bool = False,
) -> Comparison:
    """Renders ``scene`` in ``envmap`` and ``raytrace`` mode with the same ``filter`` and ``spp``
    and compares them pixel by pixel (see the module docstring).

    ``envmap.compare(scene, camera, **options)`` with the options of :func:`envmap.load_scene`
    compares a scene file with its own settings.

    Args:
        max_depth: bounces of the ray tracer, 1..64; a path cut there reads the map.
        probe: an :class:`envmap.Probe` the ``envmap`` mode looks up instead of the scene's
            environment (with its parallax correction); None: the scene's environment.
        filter, spp, threads: as :func:`envmap.render`, shared by both renders.
        progress: called with the fraction done of both renders together.
        fresnel, seed: the ray tracer's handling of glass, as :func:`envmap.render`
            (``"split"``: both lobes, deterministic; ``"sample"``: one, with probability F).
        flip: compute HDR-FLIP (:attr:`Comparison.flip` and each label's ``mean_flip``);
            False leaves them out (``flip`` None, no ``mean_flip`` key, no ``flip.png``) and
            saves its cost, most of a small comparison's time (docs/compare.md). Nothing else
            changes.
        decompose: split the error into its prefilter and visibility parts (the module
            docstring) at the cost of a third render; None (default): when
            :func:`needs_decomposition` says the scene has something to split (rough or
            Diffuse / Phong objects), True / False: always / never. Nothing else changes.
        environment_at_infinity: accepted so that a scene file's options pass through; must
            be False (a comparison renders its own reference, see ``decompose``).
        mode, aovs: accepted so that a scene file's options pass through, and not used: a
            comparison renders both modes, and its per-pixel arrays are its AOVs. ``mode``
            must still be a render mode's name.

    Raises:
        InvalidInputError: bad options or an empty scene.
        KeyboardInterrupt: Ctrl-C (both renders stop within a fraction of a second).
    """
    if not isinstance(scene, Scene):
        raise InvalidInputError(f"scene: expected an envmap.Scene, got {type(scene).__name__}")
    if not isinstance(camera, _core.Camera):
        raise InvalidInputError(f"camera: expected an envmap.Camera, got {type(camera).__name__}")
    if progress is not None and not callable(progress):
        raise InvalidInputError(f"progress: expected a callable or None, got {progress!r}")
    if mode is not None:
        check("mode", mode, "mode: ")
    if not isinstance(flip, bool):
        raise InvalidInputError(f"flip: expected True or False, got {flip!r}")
    if environment_at_infinity is not False:
        raise InvalidInputError(
            "environment_at_infinity: a comparison ray traces the true scene (and renders the "
            "environment-at-infinity reference itself with decompose); leave it out"
        )
    if decompose is not None and not isinstance(decompose, bool):
        raise InvalidInputError(f"decompose: expected True, False or None, got {decompose!r}")
    if decompose is None:
        decompose = needs_decomposition(scene)
    # Progress over all renders: the core's two, then the reference's.
    share = 2.0 / 3.0 if decompose else 1.0
    core_progress = None if progress is None else (lambda f: progress(share * f))
    if probe is not None and not isinstance(probe, Probe):
        raise InvalidInputError(
            f"probe: expected an envmap.Probe or None, got {type(probe).__name__}"
        )
    result = _core.compare(
        scene._scene,
        camera,
        filter=filter,
        spp=spp,
        threads=threads,
        max_depth=max_depth,
        probe=None if probe is None else probe._probe,
        progress=core_progress,
        fresnel=fresnel,
        seed=seed,
    )
    comparison = _with_flip(result) if flip else Comparison(**{**result, "flip": None})
    if not decompose:
        return comparison
    from envmap.render import render

    reference = render(
        scene,
        camera,
        mode="raytrace",
        environment_at_infinity=True,
        filter=filter,
        spp=spp,
        threads=threads,
        fresnel=fresnel,
        seed=seed,
        progress=None if progress is None else (lambda f: progress(share + (1 - share) * f)),
    )
    return _with_decomposition(comparison, reference.image)


def needs_decomposition(scene: Scene) -> bool:
    """Whether :func:`compare`'s default splits the error (``decompose=None``): the scene has a
    role=object RoughMirror / RoughGlass of alpha > 0 or a Diffuse / Phong object, whose
    envmap-mode shading (the lobe's lookup, SH9 irradiance) is itself an approximation. For
    Mirror / Glass alone the prefilter part is only filtering (exactly 0 with the same filter
    and rays), so the third render is skipped."""
    for k in range(len(scene)):
        if scene.role(k) != "object":
            continue
        material = scene.material(k)
        if isinstance(material, (_core.Diffuse, _core.Phong)):
            return True
        if isinstance(material, (_core.RoughMirror, _core.RoughGlass)) and material.alpha > 0:
            return True
    return False


def _channel_mean(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """H x W float64 mean over R, G, B of a - b (float32 inputs: each difference is exact)."""
    return (a[..., :3].astype(np.float64) - b[..., :3].astype(np.float64)).mean(axis=-1)


def _with_decomposition(c: Comparison, reference: np.ndarray) -> Comparison:
    """``c`` with the prefilter / visibility split against ``reference`` and its stats."""
    prefilter = _channel_mean(c.envmap, reference)
    visibility = _channel_mean(reference, c.raytrace)
    stats = {name: dict(s) for name, s in c.stats.items()}
    for label in Label:
        mask = c.labels == label
        for key, part in zip(DECOMPOSITION_FIELDS, (prefilter, visibility)):
            stats[label.name][key] = float(np.abs(part[mask]).mean()) if mask.any() else 0.0
    return dataclasses.replace(
        c,
        stats=stats,
        reference=reference,
        prefilter_error=prefilter,
        visibility_error=visibility,
    )


def _with_flip(arrays: dict[str, Any]) -> Comparison:
    """The comparison of the core's arrays and stats, with the FLIP map and each label's mean."""
    from envmap.flip import hdr_flip

    flip = hdr_flip(arrays["raytrace"], arrays["envmap"])
    labels = arrays["labels"]
    stats = {name: dict(s) for name, s in arrays["stats"].items()}
    for label in Label:
        mask = labels == label
        stats[label.name]["mean_flip"] = (
            float(flip[mask].astype(np.float64).mean()) if mask.any() else 0.0
        )
    return Comparison(**{**arrays, "flip": flip, "stats": stats})
