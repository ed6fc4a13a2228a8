"""Environment maps: the direction conventions, the three map kinds, conversions and files.

Conventions (docs/conventions.md has them in full, with figures):

- **Lat-long** (Blinn–Newell; as OpenImageIO, Mitsuba 3, py360convert):
  ``u = 0.5 + atan2(-x, z) / 2π``, ``v = acos(y) / π``; the image centre is +z, the top row +y,
  ``u = 0.25`` is +x; texel (i, j) of a W x H image sits at ((i + 0.5)/W, (j + 0.5)/H).
- **Cube**: faces +X, -X, +Y, -Y, +Z, -Z (0..5) addressed by the OpenGL cube-map table
  (``s = (sc/|ma| + 1)/2``, ``t = (tc/|ma| + 1)/2``); face row 0 is t = 0; axis ties break
  z before y before x.
- **Sphere map** (OpenGL ``GL_SPHERE_MAP``), eye space: ``m = 2 sqrt(rx² + ry² + (rz + 1)²)``,
  ``s = rx/m + 0.5``, ``t = ry/m + 0.5``; stored like a photograph (t = 1 on the top row);
  ``view`` is the eye_from_world rotation (identity: looking down world -z, y up).
- **Angular map** (Debevec's light probe; as ``maketx --lightprobe``): centre +z, rim -z,
  right +x, up +y, the distance from the centre proportional to the angle; photo rows.
- **Fisheye** (equidistant, field of view ``fov`` degrees): a lens along +z seen as
  photographed (right is -x); directions beyond the field of view read their mirror image in
  the lens plane. **Dual fisheye**: 2N x N, the left circle the lens along +z, the right circle
  the lens along -z; each direction reads the lens whose axis is nearer.

**Rotation and intensity** (as Mitsuba 3's ``envmap`` ``to_world`` and ``scale``): every map
carries ``to_world``, the rotation world_from_map (the layout's convention above holds in map
space), and ``scale``, a finite intensity >= 0, applied at lookup without resampling:
``radiance(d) = scale * map(to_world.T @ d)`` (scale multiplies the colour channels, not alpha).
Pass them to the constructors (``LatLongMap(data, to_world=None, scale=1.0)``, likewise
``CubeMap`` and ``SphereMap``) or make a view with ``map.transformed(to_world=..., scale=...)``,
which shares the texels (None keeps the present value; given values replace, not compose).
``to_world`` is a 3 x 3 rotation matrix or a scene file's transform list of rotations, e.g.
``[{"rotate": [90, 0, 1, 0]}]`` (glRotate: counter-clockwise seen from the axis tip; the first
step outermost). The identity and 1 read bit-identically to an untransformed map. Conversions
(``to_latlong``, ``to_cube``, ``to_sphere``) resample in world space, so they bake both in;
``save`` refuses a transformed map (convert it first).

Every function takes numpy arrays of shape (..., 3) or (..., 2), keeps float32 as float32 and
computes anything else in float64; bad input raises :class:`envmap.InvalidInputError`.
"""

from __future__ import annotations

import logging
import os

import numpy as np
import numpy.typing as npt

from envmap import _core
from envmap import display as _display
from envmap.errors import InvalidInputError

__all__ = [
    "AngularMap",
    "CubeMap",
    "DualFisheyeMap",
    "EnvironmentMap",
    "FisheyeMap",
    "LatLongMap",
    "PrefilteredMap",
    "SphereMap",
    "alpha_for_level",
    "cube_dir",
    "cube_face_uv",
    "detect_layout",
    "display_referred_note",
    "latlong_dir",
    "latlong_uv",
    "level_for_alpha",
    "load_envmap",
    "spheremap_dir",
    "spheremap_uv",
]

#: The base class of every map kind (lat-long, cube and the flat projections). Methods shared by all:
#: ``sample(dirs, filter="bilinear", lod=None, cone_angle=None)`` ((..., 3) -> (..., C) float32),
#: ``to_latlong(width, progress=None)``, ``to_cube(size, progress=None)``,
#: ``to_sphere(size, view=None, progress=None)``, ``to_angular(size, progress=None)``,
#: ``to_fisheye(size, fov=180, progress=None)``, ``to_dual_fisheye(size, fov=190, progress=None)``,
#: ``save(path, layout=None, mirror=False, convention="opengl")``,
#: ``transformed(to_world=None, scale=None)`` (a view sharing the texels), and the properties
#: ``layout`` ("latlong" | "cube" | "sphere" | "angular" | "fisheye" | "dual-fisheye"),
#: ``channels``, ``mip_levels``, ``to_world`` (3 x 3 float64) and ``scale``.
EnvironmentMap = _core.EnvironmentMap
#: ``LatLongMap(image, to_world=None, scale=1.0)``: an H x W (x C) float image, W = 2H usually. ``.data`` is a read-only
#: numpy view of the map's memory, ``.shape`` its shape.
LatLongMap = _core.LatLongMap
#: ``CubeMap(faces, to_world=None, scale=1.0)``: a (6, N, N) or (6, N, N, C) float array in face order +X -X +Y -Y +Z -Z.
#: ``.data`` is a read-only (6, N, N, C) view of the map's contiguous face buffer.
CubeMap = _core.CubeMap
#: ``SphereMap(image, view=None, to_world=None, scale=1.0)``: an S x S (x C) image and its 3 x 3
#: eye_from_world rotation (in map space; ``to_world`` rotates the whole map on top of it).
SphereMap = _core.SphereMap
#: ``AngularMap(image)``: an S x S (x C) light-probe angular map.
AngularMap = _core.AngularMap
#: ``FisheyeMap(image, fov=180)``: an S x S (x C) equidistant fisheye of ``fov`` degrees.
FisheyeMap = _core.FisheyeMap
#: ``DualFisheyeMap(image, fov=190)``: an N x 2N (x C) image of two fisheye lenses.
DualFisheyeMap = _core.DualFisheyeMap
#: What ``CubeMap.prefilter_ggx(levels=6, samples=1024, size=None, threads=0, filtered=True, progress=None)``
#: and ``LatLongMap.prefilter_ggx(...)`` return (docs/glossy.md, "GGX prefiltering"): level k holds the map
#: convolved with the GGX lobe of alpha = (k / (levels - 1))^2 under N = V = R. ``.levels`` (int),
#: ``.channels``, ``.alpha(k)`` (float), ``.level(k)`` (the level as a map of the source's layout, with its
#: ``to_world`` and ``scale``) and ``.lookup(dirs, alpha)`` ((..., 3) world directions and a number or one
#: alpha in [0, 1] per direction -> (..., C) float32, the two levels around :func:`level_for_alpha` read
#: bilinearly and blended).
PrefilteredMap = _core.PrefilteredMap

# Short reprs (kind, shape, layout, value range) and Jupyter thumbnails for every map kind.
_display.install()

ArrayLike = npt.ArrayLike


def alpha_for_level(level: float, levels: int) -> float:
    """GGX alpha of (fractional) level ``level`` of a :data:`PrefilteredMap` of ``levels`` levels:
    ``(level / (levels - 1))**2``, perceptual roughness linear in the level (Filament's mapping)."""
    return float(_core.alpha_for_level(float(level), int(levels)))


def level_for_alpha(alpha: float, levels: int) -> float:
    """The inverse of :func:`alpha_for_level`: ``sqrt(alpha) * (levels - 1)``, alpha clamped to [0, 1]."""
    return float(_core.level_for_alpha(float(alpha), int(levels)))


#: The logger :func:`load_envmap` reports display-referred (8-bit) files to, at INFO level.
logger = logging.getLogger("envmap")

# Extensions of 8-bit, display-referred files (image_io decodes them from sRGB to linear on read).
_DISPLAY_REFERRED = (".png", ".jpg", ".jpeg")


def _floats(a: ArrayLike) -> np.ndarray:
    """`a` as an array; Python lists of numbers become float64 (numpy arrays are kept as given)."""
    if isinstance(a, np.ndarray):
        return a
    arr = np.asarray(a)
    return arr.astype(np.float64) if arr.dtype.kind in "iub" else arr


def latlong_uv(d: ArrayLike) -> np.ndarray:
    """Lat-long (u, v) of directions ``d`` (..., 3) -> (..., 2); u in [0, 1), v in [0, 1]."""
    return _core.latlong_uv(_floats(d))


def latlong_dir(uv: ArrayLike) -> np.ndarray:
    """Unit directions (..., 3) of lat-long coordinates ``uv`` (..., 2)."""
    return _core.latlong_dir(_floats(uv))


def cube_face_uv(d: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Cube face (..., int32, 0..5 = +X -X +Y -Y +Z -Z) and (s, t) (..., 2) of directions ``d``."""
    return _core.cube_face_uv(_floats(d))


def cube_dir(face: ArrayLike, st: ArrayLike) -> np.ndarray:
    """Unit directions (..., 3) of (s, t) (..., 2) on cube faces ``face`` (int, broadcast)."""
    st_arr = _floats(st)
    face_arr = np.asarray(face)
    if face_arr.dtype.kind not in "iu":
        raise InvalidInputError(
            f"face: expected integer face indices 0..5, got dtype {face_arr.dtype}"
        )
    if st_arr.ndim < 1:
        raise InvalidInputError("st: expected an array of shape (..., 2)")
    try:
        face_arr = np.broadcast_to(face_arr, st_arr.shape[:-1])
    except ValueError:
        raise InvalidInputError(
            f"face: shape {face_arr.shape} does not broadcast to st's {st_arr.shape[:-1]}"
        ) from None
    return _core.cube_dir(np.ascontiguousarray(face_arr, dtype=np.int32), st_arr)


def spheremap_uv(r: ArrayLike) -> np.ndarray:
    """Sphere-map (s, t) (..., 2) of eye-space reflected directions ``r`` (..., 3)."""
    return _core.spheremap_uv(_floats(r))


def spheremap_dir(st: ArrayLike) -> np.ndarray:
    """Unit eye-space directions (..., 3) of sphere-map (s, t) (..., 2).

    Points outside the unit disk (``(2s - 1)² + (2t - 1)² >= 1``) read the rim, which is the
    single direction (0, 0, -1).
    """
    return _core.spheremap_dir(_floats(st))


def detect_layout(width: int, height: int) -> str:
    """The file layout an image of ``width`` x ``height`` holds.

    Returns "latlong" (2:1), "cross" (4:3), "vcross" (3:4) or "strip" (6:1); raises
    :class:`envmap.InvalidInputError` listing the accepted shapes otherwise.
    """
    return _core.detect_layout(int(width), int(height))


def load_envmap(
    path: str | os.PathLike[str],
    layout: str = "auto",
    mirror: bool = False,
    view: ArrayLike | None = None,
    fov: float | None = None,
    convention: str = "opengl",
) -> EnvironmentMap:
    """Reads an environment map file.

    ``layout``: "auto" (a path containing ``{face}`` reads six files posx..negz; otherwise
    the aspect ratio decides: 2:1 lat-long, 4:3 horizontal cross, 3:4 vertical cross, 6:1
    strip), or one of "latlong", "cross", "vcross", "strip", "faces", "sphere" (a sphere map
    is read only when asked for; ``view`` is its eye_from_world rotation). ``mirror`` flips
    each cube face left-right, for faces authored as seen from inside the cube (cmgen,
    py360convert). "angular", "fisheye" and "dual-fisheye" are read only when asked for;
    ``fov`` is the fisheye's field of view in degrees (None: 180 for "fisheye", 190 for
    "dual-fisheye"; any other layout refuses it). Returns a LatLongMap, CubeMap, SphereMap,
    AngularMap, FisheyeMap or DualFisheyeMap.

    ``convention`` arranges cube faces: "opengl" (as stored) or "py360convert" (as
    ``py360convert.e2c`` writes them: every face mirrored, the 4:3 "dice" cross with the
    middle row +X +Z -X -Z, the 6:1 "horizon" strip F R B L U D = +Z -X -Z +X +Y -Y; six
    ``{face}`` files mirrored). It implies the mirroring, so it excludes ``mirror``.
    """
    if not isinstance(layout, str):  # the core checks the name itself (and lists "auto")
        raise InvalidInputError(f"layout: expected a string, got {layout!r}")
    v = None if view is None else np.asarray(view, dtype=np.float64)
    if fov is not None and not float(fov) > 0.0:
        raise InvalidInputError(f"fov: expected a positive angle in degrees, got {fov!r}")
    f = 0.0 if fov is None else float(fov)
    if not isinstance(convention, str):
        raise InvalidInputError(f"convention: expected a string, got {convention!r}")
    result = _core.load_environment(str(path), layout, bool(mirror), v, f, convention)
    note = display_referred_note(path)
    if note:
        logger.info("%s", note)
    return result


def display_referred_note(path: str | os.PathLike[str]) -> str | None:
    """A one-line note if ``path`` is an 8-bit display-referred file (PNG, JPEG), else None.

    Such files hold sRGB-encoded display values, which envmap decodes to linear on read; as an
    environment their radiance is at most 1 (no highlights brighter than white). The ``envmap``
    command prints the note on stderr; :func:`load_envmap` logs it at INFO level on the
    ``"envmap"`` logger (silent unless logging is configured; never a warning, so tests that turn
    warnings into errors are unaffected).
    """
    name = os.fspath(path)
    if not name.lower().endswith(_DISPLAY_REFERRED):
        return None
    return (
        f"{name}: an 8-bit display-referred file, decoded from sRGB to linear "
        "(radiance at most 1; use EXR or HDR for high dynamic range)"
    )
