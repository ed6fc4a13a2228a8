"""Exporting a scene to Mitsuba 3: :func:`to_mitsuba` (a dict for ``mitsuba.load_dict``) and
:func:`export_mitsuba` (Mitsuba's XML, with its meshes as PLY and the environment as EXR
beside it). docs/mitsuba.md explains every choice; in short:

* The export reproduces envmap's **raytrace** mode. Camera: ``perspective`` with
  ``fov_axis="y"`` (our ``fov_y`` is the full vertical angle) and ``to_world`` the camera frame
  (columns −right, true_up, −back, eye: Mitsuba's ``look_at``), a ``box`` pixel filter (our
  samples are spread uniformly over the pixel), ``spp`` samples of the ``independent`` sampler.
* Environment: an ``envmap`` emitter of the map's texels with its ``to_world`` and ``scale``
  (Mitsuba's lat-long convention and rotation are ours, docs/conventions.md; other layouts are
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
import os
import tempfile
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from envmap import _core
from envmap.errors import EnvmapIOError, InvalidInputError
from envmap.render import RenderOptions
from envmap.scene import Scene

__all__ = ["MATERIALS", "MitsubaExportWarning", "export_mitsuba", "mitsuba_max_depth", "to_mitsuba"]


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


def _glass(m: Any, notes: list[str]) -> ShapeLook:
    # Our tint is the transmittance of one passage (applied entering); Mitsuba multiplies
    # specular_transmittance at every refraction, entering and leaving: sqrt(tint) each.
    params: dict[str, Any] = {"int_ior": float(m.ior), "ext_ior": 1.0}
    if tuple(m.tint) != (1.0, 1.0, 1.0):
        params["specular_transmittance"] = _rgb(np.sqrt(np.asarray(m.tint, dtype=np.float64)))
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
}
"""Material class name -> its Mitsuba look (a function of the material and the list of notes
it may append to). Adding a material is one entry, e.g. ``"RoughMirror"`` -> ``conductor``
replaced by ``roughconductor`` (``distribution="ggx"``, ``alpha``) and ``"RoughGlass"`` ->
``roughdielectric``."""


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


def _tree(scene: Scene, camera: Any, options: Any) -> tuple[Plugin, list[str]]:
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
                f"(envmap.mitsuba_export.MATERIALS has {', '.join(MATERIALS)})"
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


def _warn(notes: list[str]) -> None:
    if notes:
        warnings.warn(
            "no Mitsuba equivalent for: " + "; ".join(notes), MitsubaExportWarning, stacklevel=3
        )


# ---- plugin tree -> load_dict dict ----


def _to_dict(mi: Any, node: Plugin, folder: Path) -> Any:
    """The load_dict dict of `node`. An envmap gets its texels as an mi.Bitmap; a mesh is
    loaded at once through Mitsuba's own PLY reader from a file in `folder` (so the dict and
    the XML file hold the same floats: the reader renormalises the normals) and is passed on
    as the loaded shape."""
    params = {key: _dict_value(mi, value, folder) for key, value in node.params.items()}
    if node.texels is not None:
        params["bitmap"] = mi.Bitmap(node.texels)
    if node.mesh is None:
        return {"type": node.type, **params}
    ply = folder / f"mesh{len(list(folder.iterdir()))}.ply"
    ply.write_bytes(_ply_bytes(*node.mesh))
    return mi.load_dict({"type": node.type, "filename": str(ply), **params})


def _dict_value(mi: Any, value: Any, folder: Path) -> Any:
    if isinstance(value, Plugin):
        return _to_dict(mi, value, folder)
    if isinstance(value, RGB):
        return {"type": "rgb", "value": list(value.value)}
    if isinstance(value, Point):
        return mi.ScalarPoint3f(*value.value)
    if isinstance(value, Transform):
        return mi.ScalarTransform4f(value.matrix.tolist())
    return value


def to_mitsuba(scene: Scene, camera: Any, options: Any = None) -> dict[str, Any]:
    """The Mitsuba 3 scene dict (for ``mitsuba.load_dict``) of ``scene`` seen by ``camera``
    with ``options`` (``envmap.RenderOptions``, a dict of its fields as ``load_scene`` returns,
    or None for the defaults). Needs the ``mitsuba`` package; uses its current variant (sets
    ``scalar_rgb`` when none is set). The environment and meshes are held in memory (an
    ``mi.Bitmap`` and loaded meshes). Warns :class:`MitsubaExportWarning` listing what has no
    Mitsuba equivalent (module docstring, docs/mitsuba.md)."""
    import mitsuba as mi

    if mi.variant() is None:
        mi.set_variant("scalar_rgb")
    tree, notes = _tree(scene, camera, options)
    _warn(notes)
    with tempfile.TemporaryDirectory(prefix="envmap-mitsuba-") as folder:
        return _to_dict(mi, tree, Path(folder))


# ---- plugin tree -> XML and files ----


def _number(x: float) -> str:
    return repr(float(x))


_TAGS = {bool: "boolean", int: "integer", float: "float", str: "string"}


def _xml(node: Plugin, attribute: str, indent: str, files: Mapping[int, str]) -> list[str]:
    """The XML lines of `node`; `attribute` its ``id="..."`` / ``name="..."`` (or ""), `files`
    the file name of each asset plugin by id()."""
    head = ' version="3.0.0"' if node.category == "scene" else f" type={quoteattr(node.type)}"
    lines = [f"{indent}<{node.category}{head}{attribute}>"]
    inner = indent + "    "
    if id(node) in files:
        lines.append(f'{inner}<string name="filename" value={quoteattr(files[id(node)])}/>')
    for key, value in node.params.items():
        label = quoteattr(key)
        if isinstance(value, Plugin):  # the scene's children by id, a plugin's by parameter name
            which = "id" if node.category == "scene" else "name"
            lines += _xml(value, f" {which}={label}", inner, files)
        elif isinstance(value, RGB):
            text = ", ".join(_number(c) for c in value.value)
            lines.append(f"{inner}<rgb name={label} value={quoteattr(text)}/>")
        elif isinstance(value, Point):
            x, y, z = (_number(c) for c in value.value)
            lines.append(f'{inner}<point name={label} x="{x}" y="{y}" z="{z}"/>')
        elif isinstance(value, Transform):
            text = " ".join(_number(c) for c in np.asarray(value.matrix).ravel())
            lines += [f"{inner}<transform name={label}>", f'{inner}    <matrix value="{text}"/>',
                      f"{inner}</transform>"]  # fmt: skip
        else:
            if isinstance(value, bool):
                text = "true" if value else "false"
            else:
                text = _number(value) if isinstance(value, float) else str(value)
            lines.append(f"{inner}<{_TAGS[type(value)]} name={label} value={quoteattr(text)}/>")
    if len(lines) == 1:  # no parameters: one empty element
        return [lines[0][:-1] + "/>"]
    lines.append(f"{indent}</{node.category}>")
    return lines


def _ply_bytes(vertices: np.ndarray, indices: np.ndarray, normals: np.ndarray) -> bytes:
    """A binary little-endian PLY: float x y z nx ny nz per vertex, uchar-int triangle lists."""
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\n"
        + "".join(f"property float {c}\n" for c in ("x", "y", "z", "nx", "ny", "nz"))
        + f"element face {len(indices)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    vertex = np.hstack([vertices, normals]).astype("<f4")
    face = np.zeros(len(indices), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    face["n"], face["v"] = 3, indices
    return header.encode("ascii") + vertex.tobytes() + face.tobytes()


def _assets(node: Plugin) -> list[Plugin]:
    """Every plugin under `node` (itself included) that is written as a file, in order."""
    found = [node] if node.mesh is not None or node.texels is not None else []
    for value in node.params.values():
        if isinstance(value, Plugin):
            found += _assets(value)
    return found


def _temporary(path: Path) -> Path:
    """A temporary name beside `path`, keeping its extension (the image writer picks the
    format by it)."""
    return path.with_name(f".{path.stem}.tmp{os.getpid()}{path.suffix}")


def export_mitsuba(
    path: str | os.PathLike[str], scene: Scene, camera: Any, options: Any = None
) -> list[Path]:
    """Writes the Mitsuba 3 XML scene of ``scene``, ``camera`` and ``options`` (as
    :func:`to_mitsuba`) to ``path``, its meshes beside it as ``<stem>.object<k>.ply`` and the
    environment as ``<stem>.environment.exr`` (referred to by file name, so the folder moves as
    a whole). Every file is written to a temporary name and renamed into place, the XML last,
    so nothing half-written is left. Does not need the ``mitsuba`` package. Returns the paths
    written, the XML first. Warns :class:`MitsubaExportWarning` as :func:`to_mitsuba`."""
    from envmap.imageio import imwrite

    out = Path(os.fspath(path))
    if out.suffix.lower() != ".xml":
        raise InvalidInputError(f"{out}: a Mitsuba scene is an .xml file")
    folder = out.parent
    if not folder.is_dir():
        problem = "is not a folder" if folder.exists() else "does not exist"
        raise EnvmapIOError(f"{out}: cannot write: folder '{folder}' {problem}")
    tree, notes = _tree(scene, camera, options)
    files: dict[int, str] = {}
    for asset in _assets(tree):
        name = "environment.exr" if asset.texels is not None else f"{_key_of(tree, asset)}.ply"
        files[id(asset)] = f"{out.stem}.{name}"
    text = "\n".join(_xml(tree, "", "", files)) + "\n"
    written: list[Path] = []
    temporaries: list[tuple[Path, Path]] = []
    try:
        for asset in _assets(tree):
            target = folder / files[id(asset)]
            tmp = _temporary(target)
            temporaries.append((tmp, target))
            if asset.texels is not None:
                imwrite(tmp, asset.texels)
            else:
                assert asset.mesh is not None
                tmp.write_bytes(_ply_bytes(*asset.mesh))
        tmp = _temporary(out)
        temporaries.append((tmp, out))
        tmp.write_text(text, encoding="utf-8")
        for tmp, target in temporaries:  # assets first: an XML present means a complete scene
            os.replace(tmp, target)
            written.append(target)
    except (OSError, EnvmapIOError) as exc:
        for target in written:  # the assets of a scene whose XML could not be written
            target.unlink(missing_ok=True)
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise EnvmapIOError(f"{out}: cannot write: {reason}") from exc
    finally:
        for tmp, _target in temporaries:
            tmp.unlink(missing_ok=True)
    _warn(notes)
    return [written[-1], *written[:-1]]


def _key_of(tree: Plugin, asset: Plugin) -> str:
    """The scene-level id of the child that holds `asset`."""
    for key, value in tree.params.items():
        if isinstance(value, Plugin) and any(a is asset for a in _assets(value)):
            return key
    raise AssertionError("asset outside the scene")
