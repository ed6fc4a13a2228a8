"""The Mitsuba 3 plugin tree of a scene: the one translation of envmap's scenes into Mitsuba's
terms, which :mod:`envmap.mitsuba_export` writes out as a ``load_dict`` dict and as XML.
docs/mitsuba.md explains every choice; in short:

* The export reproduces envmap's **raytrace** mode. Camera: ``perspective`` with
  ``fov_axis="y"`` (our ``fov_y`` is the full vertical angle) and ``to_world`` the camera frame
  (columns −right, true_up, −back, eye: Mitsuba's ``look_at``), a ``box`` pixel filter (our
  samples are spread uniformly over the pixel), ``spp`` samples of the ``independent`` sampler.
* Environment: an ``envmap`` emitter of the map's texels with its ``to_world`` and ``scale``
  (Mitsuba's lat-long orientation and rotation are ours, docs/conventions.md; its row grid is
  not, so the rows are re-gridded, exactly: :func:`_mitsuba_rows`; other layouts are
  resampled to lat-long in map space first).
* Depth: our ``max_depth`` counts surface interactions, Mitsuba's ``path`` integrator path
  segments (the camera ray is one), so Mitsuba gets ``max_depth + 1``, with Russian roulette off.
* Spheres stay exact ``sphere`` shapes; every other object is its world-space triangles and unit
  vertex normals (as the renderers intersect them) in a ``ply`` shape with ``face_normals``
  false; materials follow :data:`MATERIALS`, one entry per material class.

What has no Mitsuba equivalent is listed in one :class:`MitsubaExportWarning` per export.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from envmap import _core
from envmap.errors import InvalidInputError
from envmap.render import RenderOptions
from envmap.scene import Scene

__all__ = [
    "MATERIALS",
    "RGB",
    "MitsubaExportWarning",
    "Plugin",
    "Point",
    "ShapeLook",
    "Transform",
    "mitsuba_max_depth",
    "scene_plugins",
    "warn_unsupported",
]


class MitsubaExportWarning(UserWarning):
    """What an export could not carry over to Mitsuba (approximated or left out)."""


# ---- the neutral plugin tree both outputs are written from ----


@dataclass(frozen=True)
class RGB:
    """An ``rgb`` spectrum value."""

    value: tuple[float, float, float]


@dataclass(frozen=True)
class Point:
    """A ``point`` value."""

    value: tuple[float, float, float]


@dataclass(frozen=True)
class Transform:
    """A ``to_world`` value: a 4 x 4 matrix acting on column vectors."""

    matrix: np.ndarray


@dataclass(eq=False)
class Plugin:
    """One Mitsuba object: its XML tag (``category``), plugin ``type`` and parameters. Values are
    numbers, bools, strings, :class:`RGB`, :class:`Point`, :class:`Transform` or Plugins; the
    asset fields hold what a file or an in-memory object is made from."""

    category: str
    type: str
    params: dict[str, Any] = field(default_factory=dict)
    mesh: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # world-space v, i, n
    texels: np.ndarray | None = None  # an envmap's H x W x 3 float32 lat-long image


def _rgb(color: Any) -> RGB:
    return RGB(tuple(float(c) for c in color))  # type: ignore[arg-type]


def _twosided(bsdf: Plugin) -> Plugin:
    """Our mirrors and diffuse surfaces shade both faces; Mitsuba's are black from behind."""
    return Plugin("bsdf", "twosided", {"bsdf": bsdf})


# ---- materials: one entry per material class ----


@dataclass
class ShapeLook:
    """What a material puts on a shape: its BSDF, an optional area emitter and interior medium."""

    bsdf: Plugin
    emitter: Plugin | None = None
    interior: Plugin | None = None


def _mirror(m: Any, notes: list[str]) -> ShapeLook:
    # material "none" is a perfect reflector (eta 0, k 1); specular_reflectance scales it.
    params = {"material": "none", "specular_reflectance": _rgb(m.tint)}
    return ShapeLook(_twosided(Plugin("bsdf", "conductor", params)))


_MIN_ABSORPTION = 1e-6


def _rough_mirror(m: Any, notes: list[str]) -> ShapeLook:
    if float(m.alpha) == 0.0:  # our renderers take Mirror's code path; Mitsuba's GGX degenerates
        return _mirror(m, notes)
    # alpha is GGX's alpha in both; Mitsuba's Smith G2 is separable, ours height-correlated
    # (docs/mitsuba.md: a small difference at grazing angles)
    params: dict[str, Any] = {"distribution": "ggx", "alpha": float(m.alpha),
                              "specular_reflectance": _rgb(m.tint)}  # fmt: skip
    if m.eta is None:
        params["material"] = "none"  # Fresnel 1
    else:
        params["eta"], params["k"] = _rgb(m.eta), _rgb(m.k)
    return ShapeLook(_twosided(Plugin("bsdf", "roughconductor", params)))


def _dielectric_params(m: Any) -> dict[str, Any]:
    # Our tint is the transmittance of one passage (applied entering); Mitsuba multiplies
    # specular_transmittance at every refraction, entering and leaving: sqrt(tint) each.
    params: dict[str, Any] = {"int_ior": float(m.ior), "ext_ior": 1.0}
    if tuple(m.tint) != (1.0, 1.0, 1.0):
        params["specular_transmittance"] = _rgb(np.sqrt(np.asarray(m.tint, dtype=np.float64)))
    return params


def _rough_glass(m: Any, notes: list[str]) -> ShapeLook:
    if float(m.alpha) == 0.0:  # our renderers take Glass's code path
        return ShapeLook(Plugin("bsdf", "dielectric", _dielectric_params(m)))
    params = {"distribution": "ggx", "alpha": float(m.alpha), **_dielectric_params(m)}
    return ShapeLook(Plugin("bsdf", "roughdielectric", params))


def _glass(m: Any, notes: list[str]) -> ShapeLook:
    params = _dielectric_params(m)
    interior = None
    if any(a > 0 for a in m.absorption):  # Beer-Lambert: a purely absorbing medium inside
        # volpath samples distances per channel and turns NaN for a channel of 0; 1e-6 per
        # unit length stands in for it (a 1e-6 relative loss per unit travelled)
        sigma_t = np.maximum(np.asarray(m.absorption, dtype=np.float64), _MIN_ABSORPTION)
        interior = Plugin("medium", "homogeneous", {"sigma_t": _rgb(sigma_t), "albedo": 0.0})
    return ShapeLook(Plugin("bsdf", "dielectric", params), interior=interior)


def _diffuse(m: Any, notes: list[str]) -> ShapeLook:
    return ShapeLook(_twosided(Plugin("bsdf", "diffuse", {"reflectance": _rgb(m.color)})))


def _phong(m: Any, notes: list[str]) -> ShapeLook:
    lost = [f"texture (texenv {m.texenv}, mapping {m.mapping})"] if m.texture is not None else []
    if m.texgen is not None:
        lost.append(f"texgen {m.texgen}")
    if max(m.specular) == 0:
        notes.append("Phong without specular -> diffuse" + "".join(f"; {x} dropped" for x in lost))
        return _diffuse(m, notes)
    # The OpenGL highlight as a Beckmann lobe of the same width (Walter et al. 2007's
    # alpha = sqrt(2 / (shininess + 2))) over the colour, in Mitsuba's roughplastic.
    alpha = math.sqrt(2.0 / (float(m.shininess) + 2.0))
    notes.append(
        f"Phong (shininess {m.shininess:g}) -> roughplastic beckmann alpha {alpha:.3g}"
        + "".join(f"; {x} dropped" for x in lost)
    )
    params = {"distribution": "beckmann", "alpha": alpha, "diffuse_reflectance": _rgb(m.color),
              "specular_reflectance": _rgb(m.specular), "nonlinear": False}  # fmt: skip
    return ShapeLook(_twosided(Plugin("bsdf", "roughplastic", params)))


def _emissive(m: Any, notes: list[str]) -> ShapeLook:
    # The path ends at an emissive surface: a black BSDF under an area emitter (which, unlike
    # ours, emits from the front face only).
    return ShapeLook(
        Plugin("bsdf", "diffuse", {"reflectance": RGB((0.0, 0.0, 0.0))}),
        emitter=Plugin("emitter", "area", {"radiance": _rgb(m.color)}),
    )


MATERIALS: dict[str, Callable[[Any, list[str]], ShapeLook]] = {
    "Mirror": _mirror,
    "Glass": _glass,
    "Diffuse": _diffuse,
    "Phong": _phong,
    "Emissive": _emissive,
    "RoughMirror": _rough_mirror,
    "RoughGlass": _rough_glass,
}
"""Material class name -> its Mitsuba look (a function of the material and the list of notes
it may append to). Adding a material is one entry."""


# ---- scene -> plugin tree ----


def mitsuba_max_depth(max_depth: int) -> int:
    """Mitsuba's ``max_depth`` (path segments, the camera ray included) for ours (surface
    interactions: a path of d interactions then reads the map along its (d + 1)-th segment)."""
    return int(max_depth) + 1


def _camera_to_world(camera: Any) -> np.ndarray:
    """Mitsuba's camera looks down its +z with +x to the image's left (its look_at puts
    cross(up, dir) there): columns -right, true_up, -back, eye of our frame (scene/camera.h)."""
    m = np.eye(4)
    m[:3, 0] = -np.asarray(camera.right, dtype=np.float64)
    m[:3, 1] = camera.true_up
    m[:3, 2] = -np.asarray(camera.back, dtype=np.float64)
    m[:3, 3] = camera.eye
    return m


def _mitsuba_rows(texels: np.ndarray) -> np.ndarray:
    """The lat-long image that Mitsuba's envmap reads as envmap reads `texels`.

    Both interpolate bilinearly and agree on columns ((i + 0.5) / W), but Mitsuba puts row j of
    an H'-row image at v = j / (H' - 1), envmap at (j + 0.5) / H, clamping above the first
    and below the last. With H' = 2H + 1, Mitsuba's rows sit at v = m / 2H: the odd ones on
    envmap's rows, the even ones halfway between (the mean of two rows; the first and last
    row repeated at the poles). Every knot of envmap's piecewise-linear v profile is then a
    Mitsuba row, so the two interpolations are the same function: exact, not a resampling."""
    height = texels.shape[0]
    out = np.empty((2 * height + 1, *texels.shape[1:]), dtype=np.float32)
    out[1::2] = texels
    out[2:-1:2] = 0.5 * (texels[:-1] + texels[1:])
    out[0], out[-1] = texels[0], texels[-1]
    return out


def _environment(environment: Any, notes: list[str]) -> Plugin:
    core = getattr(environment, "_map", environment)
    to_world, scale = np.asarray(core.to_world, dtype=np.float64), float(core.scale)
    if core.layout == "latlong":
        texels = np.array(core.data, dtype=np.float32)
    else:  # resampled in map space, so to_world and scale stay Mitsuba's to apply
        plain = core.transformed(to_world=np.eye(3), scale=1.0)
        width = 4 * int(core.size) if core.layout == "cube" else 2 * int(core.size)
        texels = np.asarray(plain.to_latlong(width).data, dtype=np.float32)
        notes.append(
            f"{core.layout} environment map resampled to a {width} x {width // 2} lat-long map"
        )
    if texels.ndim == 2:
        texels = texels[..., None]
    texels = np.ascontiguousarray(
        np.repeat(texels, 3, axis=2) if texels.shape[2] == 1 else texels[..., :3]
    )
    rotation = np.eye(4)
    rotation[:3, :3] = to_world
    texels = _mitsuba_rows(texels)
    params: dict[str, Any] = {"to_world": Transform(rotation)}
    if scale != 1.0:
        params["scale"] = scale
    return Plugin("emitter", "envmap", params, texels=texels)


def _shape(scene: Scene, k: int, look: ShapeLook) -> Plugin:
    children: dict[str, Any] = {"bsdf": look.bsdf}
    if look.emitter is not None:
        children["emitter"] = look.emitter
    if look.interior is not None:
        children["interior"] = look.interior
    sphere = scene.sphere(k)
    if sphere is not None:
        center, radius = sphere
        return Plugin("shape", "sphere", {"center": Point(center), "radius": float(radius),
                                          **children})  # fmt: skip
    vertices, indices, normals = scene.world_mesh(k)
    return Plugin("shape", "ply", {"face_normals": False, **children},
                  mesh=(vertices, indices, normals))  # fmt: skip


def _options(options: Any) -> RenderOptions:
    if options is None:
        return RenderOptions()
    if isinstance(options, RenderOptions):
        return options
    if isinstance(options, Mapping):
        return RenderOptions(**options)
    raise InvalidInputError(
        f"options: expected envmap.RenderOptions, a dict of its fields or None, got "
        f"{type(options).__name__}"
    )


def _unsupported(scene: Scene, options: RenderOptions, notes: list[str]) -> None:
    """Appends what the scene and options ask for that Mitsuba has no equivalent of."""
    if options.mode != "raytrace":
        roles = [k for k in range(len(scene)) if scene.role(k) == "environment"]
        notes.append(
            f'mode "{options.mode}": exported as raytrace mode (Mitsuba traces every ray)'
            + (f'; role="environment" objects {roles} occlude lookups there' if roles else "")
        )
    if options.probe is not None:
        notes.append("the probe (and its parallax correction) is not exported")
    if options.filter != "bilinear":
        notes.append(f'filter "{options.filter}": Mitsuba\'s envmap is read bilinearly')
    if options.aovs:
        notes.append(f"AOVs {list(options.aovs)} are not exported")
    lit = sorted(
        {type(scene.material(k)).__name__ for k in range(len(scene))} & {"Diffuse", "Phong"}
    )
    if lit:
        notes.append(
            f"{' and '.join(lit)} surfaces: envmap lights them with the fixed-function Light "
            "(ambient + unattenuated point light), Mitsuba with the environment and emitters"
        )


def scene_plugins(scene: Scene, camera: Any, options: Any) -> tuple[Plugin, list[str]]:
    """The plugin tree (a ``scene`` Plugin) of `scene` seen by `camera` with `options`, and
    the notes on what has no Mitsuba equivalent."""
    if not isinstance(scene, Scene):
        raise InvalidInputError(f"scene: expected an envmap.Scene, got {type(scene).__name__}")
    if not isinstance(camera, _core.Camera):
        raise InvalidInputError(f"camera: expected an envmap.Camera, got {type(camera).__name__}")
    opts = _options(options)
    notes: list[str] = []
    _unsupported(scene, opts, notes)
    shapes = {}
    volumes = False
    for k in range(len(scene)):
        material = scene.material(k)
        entry = MATERIALS.get(type(material).__name__)
        if entry is None:
            raise InvalidInputError(
                f"object {k}: material {type(material).__name__} has no Mitsuba mapping "
                f"(envmap.mitsuba_plugins.MATERIALS has {', '.join(MATERIALS)})"
            )
        look = entry(material, notes)
        volumes = volumes or look.interior is not None
        shapes[f"object{k}"] = _shape(scene, k, look)
    depth = mitsuba_max_depth(opts.max_depth)
    film = Plugin("film", "hdrfilm", {"width": int(camera.width), "height": int(camera.height),
                                      "pixel_format": "rgb", "rfilter": Plugin("rfilter", "box")})  # fmt: skip
    sensor = Plugin("sensor", "perspective", {
        "fov": float(camera.fov_y), "fov_axis": "y",
        "to_world": Transform(_camera_to_world(camera)),
        "near_clip": 1e-4, "far_clip": 1e8,
        "sampler": Plugin("sampler", "independent", {"sample_count": int(opts.spp),
                                                     "seed": int(opts.seed)}),
        "film": film})  # fmt: skip
    integrator = Plugin("integrator", "volpath" if volumes else "path",
                        {"max_depth": depth, "rr_depth": depth})  # fmt: skip
    root = Plugin("scene", "scene", {"integrator": integrator, "sensor": sensor,
                                     "environment": _environment(scene.environment, notes),
                                     **shapes})  # fmt: skip
    return root, notes


def warn_unsupported(notes: list[str]) -> None:
    """One MitsubaExportWarning listing `notes` (none without notes)."""
    if notes:
        warnings.warn(
            "no Mitsuba equivalent for: " + "; ".join(notes), MitsubaExportWarning, stacklevel=3
        )
