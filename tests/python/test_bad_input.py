"""The bad-input catalogue (docs/errors.md), checked row by row.

Every row is a :class:`Case`: what is fed to which front end, the exception type it must raise
and a regular expression its message must match (so it names the file, field or argument and
what was expected). The command lines are checked too: one ``<prog>: error: ...`` line on
stderr, exit status 2, no output file and no temporary file left behind. A final test checks
that docs/errors.md lists every case id, so the table and the tests cannot drift apart.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap import cli
from envmap.errors import (
    EnvmapError,
    EnvmapFileNotFoundError,
    EnvmapIOError,
    InvalidInputError,
)
from envmap.render import AOVS
from envmap.scene_io import load_scene, save_scene

ROOT = Path(__file__).resolve().parents[2]
FORMATS = ("exr", "hdr", "png", "jpg", "tif", "bmp")
MIRROR = envmap.Mirror()
EYE, TARGET, UP = (0.0, 0.0, 5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)

# A minimal valid scene file: every JSON case below mutates a copy of it.
BASE_SCENE = {
    "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "width": 8, "height": 8},
    "environment": {"builtin": "sky", "width": 16},
    "objects": [{"type": "sphere", "radius": 1, "material": {"type": "mirror"}}],
}


def envmap_render_binary() -> str:
    """envmap-render from the dev build (ENVMAP_DEV_BUILD), else beside this Python, else PATH."""
    candidates = [Path(sys.executable).parent / "envmap-render"]
    if os.environ.get("ENVMAP_DEV_BUILD"):
        candidates.insert(0, Path(os.environ["ENVMAP_DEV_BUILD"]) / "envmap-render")
    found = next((str(c) for c in candidates if c.is_file()), shutil.which("envmap-render"))
    assert found, f"envmap-render not found (looked at {[str(c) for c in candidates]} and PATH)"
    return found


@dataclass(frozen=True)
class Case:
    """One catalogue row: ``run(folder)`` must raise ``error`` with a message matching ``match``."""

    id: str
    run: Callable[[Path], object]
    error: type[BaseException]
    match: str


def _image(h: int = 16, w: int = 32, c: int = 3) -> np.ndarray:
    """A smooth positive image (values in [0.1, 0.9]), the same on every call."""
    y, x = np.mgrid[0:h, 0:w]
    base = 0.5 + 0.4 * np.sin(x / 3.0 + y / 5.0)
    return np.repeat(base[..., None], c, axis=2).astype(np.float32)


def _make_files(folder: Path) -> None:
    """Valid, empty, truncated and corrupt files of every format, faces, NaN maps, scenes."""
    for ext in FORMATS:
        ok = folder / f"ok.{ext}"
        envmap.imwrite(ok, _image())
        data = ok.read_bytes()
        (folder / f"empty.{ext}").write_bytes(b"")
        (folder / f"truncated.{ext}").write_bytes(data[: len(data) // 2])
        (folder / f"corrupt.{ext}").write_bytes(bytes(16) + data[16:])  # magic number zeroed
    envmap.imwrite(folder / "odd.exr", _image(3, 5))
    envmap.imwrite(folder / "five.exr", _image(8, 16, 5))
    for face in ("posx", "negx", "posy", "negy", "posz"):
        envmap.imwrite(folder / f"eq_{face}.exr", _image(4, 4))
        envmap.imwrite(folder / f"uneq_{face}.exr", _image(4, 4))
        envmap.imwrite(folder / f"gap_{face}.exr", _image(4, 4))
    envmap.imwrite(folder / "eq_negz.exr", _image(4, 4))
    envmap.imwrite(folder / "uneq_negz.exr", _image(8, 8))
    inf = _image(8, 16)
    inf[2, 5, 1] = np.inf
    envmap.imwrite(folder / "inf.exr", inf)
    cross = _image(12, 16)
    cross[6, 13, 0] = np.nan  # the -Z cell of a horizontal cross, face pixel (1, 2)
    envmap.imwrite(folder / "nan_cross.exr", cross)
    (folder / "big.exr").parent.mkdir(exist_ok=True)
    envmap.imwrite(folder / "big.exr", _image(512, 1024))  # 6 MiB of floats
    (folder / "a_file").write_text("not a folder")
    (folder / "folder.png").mkdir()
    for name, mutate in SCENE_FILES.items():
        d = json.loads(json.dumps(BASE_SCENE))
        mutate(d)
        (folder / f"{name}.json").write_text(json.dumps(d))
    (folder / "ok.json").write_text(json.dumps(BASE_SCENE))
    (folder / "not_json.json").write_text('{"camera": {')
    (folder / "not_utf8.json").write_bytes(b'{"camera": "\xff\xfe\xc3"}')
    (folder / "empty.json").write_text("")
    (folder / "prefiltered_not_json").mkdir()
    (folder / "prefiltered_not_json" / "prefiltered.json").write_text('{"format": ')
    (folder / "prefiltered_unknown").mkdir()
    (folder / "prefiltered_unknown" / "prefiltered.json").write_text(
        json.dumps({"format": "envmap-prefiltered", "version": 1, "layers": 6})
    )


def _scene_json(mutate: Callable[[dict], None]) -> str:
    d = json.loads(json.dumps(BASE_SCENE))
    mutate(d)
    return json.dumps(d)


def _sphere_at(d: dict, **fields: object) -> None:
    d["objects"][0].update(fields)


# Scene-file mutations written to disk (used by both the Python loader and the command lines).
SCENE_FILES: dict[str, Callable[[dict], None]] = {
    "misspelt_field": lambda d: _sphere_at(d, raduis=1),
    "unknown_top": lambda d: d.update(camra=d.pop("camera")),
    "wrong_type": lambda d: _sphere_at(d, radius="1"),
    "bool_for_number": lambda d: _sphere_at(d, radius=True),
    "misspelt_enum": lambda d: d["objects"][0]["material"].update(type="mirorr"),
    "missing_required": lambda d: d["objects"][0].pop("radius"),
    "ior_zero": lambda d: _sphere_at(d, material={"type": "glass", "ior": 0}),
    "ior_negative": lambda d: _sphere_at(d, material={"type": "glass", "ior": -1.5}),
    "fov_180": lambda d: d["camera"].update(fov_y=180),
    "width_zero": lambda d: d["camera"].update(width=0),
    "height_fraction": lambda d: d["camera"].update(height=1.5),
    "spp_too_many": lambda d: d.update(render={"spp": 5000}),
    "missing_env_file": lambda d: d.update(environment={"file": "nowhere.exr"}),
    "corrupt_env_file": lambda d: d.update(environment={"file": "corrupt.exr"}),
    "missing_mesh_file": lambda d: d["objects"].append(
        {"type": "mesh_file", "path": "nowhere.obj", "material": {"type": "mirror"}}
    ),
    "missing_texture": lambda d: _sphere_at(
        d, material={"type": "phong", "texture": {"file": "nowhere.png"}}
    ),
    "degenerate_mesh": lambda d: d["objects"].append(
        {
            "type": "mesh",
            "vertices": [[0, 0, 0], [1, 0, 0], [2, 0, 0]],
            "indices": [[0, 1, 2]],
            "material": {"type": "mirror"},
        }
    ),
    "index_out_of_range": lambda d: d["objects"].append(
        {
            "type": "mesh",
            "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
            "indices": [[0, 1, 3]],
            "material": {"type": "mirror"},
        }
    ),
    "misspelt_transform": lambda d: _sphere_at(d, transform=[{"rotat": [10, 0, 1, 0]}]),
}


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("bad_input")
    _make_files(folder)
    return folder


def _camera(fov: float = 45.0, width: int = 8, height: int = 8) -> envmap.Camera:
    return envmap.Camera.look_at(EYE, TARGET, UP, fov, width, height)


def _scene() -> envmap.Scene:
    scene = envmap.Scene(envmap.LatLongMap(_image()))
    scene.add_sphere((0, 0, 0), 1.0, MIRROR)
    return scene


def _mesh(vertices: object, indices: object, **kw: object) -> int:
    return envmap.Scene(envmap.LatLongMap(_image())).add_mesh(vertices, indices, MIRROR, **kw)


def _cube() -> envmap.CubeMap:
    return envmap.CubeMap(np.full((6, 8, 8, 3), 0.5, np.float32))


def _dirs_with_invalid() -> np.ndarray:
    """200 000 unit-ish directions with a NaN at 70 001 and zero vectors at 130 000 and 199 999."""
    d = np.ones((200_000, 3), np.float32)
    d[70_001, 2] = np.nan
    d[130_000] = 0.0
    d[199_999] = 0.0
    return d


def _with_nan(shape: tuple[int, ...], index: tuple[int, ...], value: float = np.nan) -> np.ndarray:
    a = np.full(shape, 0.5, np.float32)
    a[index] = value
    return a


TRI = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]

# ---- the catalogue ----

CASES: list[Case] = []

for _ext in FORMATS:
    CASES += [
        Case(f"imread-missing-{_ext}", lambda f, e=_ext: envmap.imread(f / f"none.{e}"),
             EnvmapFileNotFoundError, rf"none\.{_ext}: no such file"),
        Case(f"imread-empty-{_ext}", lambda f, e=_ext: envmap.imread(f / f"empty.{e}"),
             EnvmapIOError, rf"empty\.{_ext}: cannot read image"),
        Case(f"imread-truncated-{_ext}", lambda f, e=_ext: envmap.imread(f / f"truncated.{e}"),
             EnvmapIOError, rf"truncated\.{_ext}: cannot (read|decode) image"),
        Case(f"imread-corrupt-{_ext}", lambda f, e=_ext: envmap.imread(f / f"corrupt.{e}"),
             EnvmapIOError, rf"corrupt\.{_ext}: cannot (read|decode) image"),
        Case(f"load_envmap-truncated-{_ext}",
             lambda f, e=_ext: envmap.load_envmap(f / f"truncated.{e}"),
             EnvmapIOError, rf"truncated\.{_ext}: cannot (read|decode) image"),
    ]  # fmt: skip

CASES += [
    # -- other image-file problems --
    Case("imwrite-unsupported-extension", lambda f: envmap.imwrite(f / "new.gif", _image()),
         InvalidInputError, r"new\.gif: unsupported image file extension '\.gif'"),
    Case("imread-nul-in-path", lambda f: envmap.imread(f"{f}/ok.exr\0.exr"),
         InvalidInputError, r"ok\.exr\\0\.\.\.': a file path cannot contain a NUL character"),
    Case("imwrite-nul-in-path", lambda f: envmap.imwrite(f"{f}/new\0.exr", _image()),
         InvalidInputError, r"new\\0\.\.\.': a file path cannot contain a NUL character"),
    Case("imread-folder", lambda f: envmap.imread(f / "folder.png"),
         EnvmapIOError, r"folder\.png: is a folder"),
    Case("imwrite-integer-array", lambda f: envmap.imwrite(f / "x.png", np.zeros((2, 2, 3), np.uint8)),
         InvalidInputError, r"x\.png: image must be a float array"),
    Case("imwrite-too-many-channels-jpeg", lambda f: envmap.imwrite(f / "x.jpg", _image(2, 2, 4)),
         InvalidInputError, r"x\.jpg: cannot store 4 channels"),
    Case("imwrite-4d-array", lambda f: envmap.imwrite(f / "x.exr", np.zeros((2, 2, 2, 2), np.float32)),
         InvalidInputError, r"expected shape \(H, W\) or \(H, W, C\)"),
    Case("imwrite-bad-exposure", lambda f: envmap.imwrite(f / "x.png", _image(), exposure="bright"),
         InvalidInputError, r'exposure: expected a finite number of stops or "auto", got "bright"'),
    Case("imwrite-unknown-tonemap", lambda f: envmap.imwrite(f / "x.png", _image(), tonemap="filmic"),
         InvalidInputError, r'tonemap: unknown tone curve "filmic".*expected one of "clip"'),
    Case("tonemap-nonfinite-exposure", lambda f: envmap.tonemap(_image(), float("inf")),
         InvalidInputError, r"exposure: expected a finite number of stops or \"auto\", got inf"),
    # -- shapes and layouts --
    Case("load_envmap-unknown-shape", lambda f: envmap.load_envmap(f / "odd.exr"),
         InvalidInputError, r"odd\.exr: cannot tell the environment-map layout of a 5x3 image"),
    Case("load_envmap-cross-wrong-shape", lambda f: envmap.load_envmap(f / "ok.exr", layout="cross"),
         InvalidInputError, r"ok\.exr: a cross must be 4N x 3N pixels, got 32x16"),
    Case("load_envmap-sphere-not-square", lambda f: envmap.load_envmap(f / "ok.exr", layout="sphere"),
         InvalidInputError, r"ok\.exr: sphere map: expected a square"),
    Case("load_envmap-five-channels", lambda f: envmap.load_envmap(f / "five.exr"),
         InvalidInputError, r"five\.exr: .*1 to 4 channels"),
    Case("load_envmap-unknown-layout", lambda f: envmap.load_envmap(f / "ok.exr", layout="crosss"),
         InvalidInputError, r'unknown environment-map layout "crosss" \(did you mean "cross"\?\); expected one of "auto", '
         r'"latlong"'),
    Case("load_envmap-faces-unequal", lambda f: envmap.load_envmap(f / "uneq_{face}.exr"),
         InvalidInputError, r"uneq_negz\.exr is 8x8x3 but .*uneq_posx\.exr is 4x4x3"),
    Case("load_envmap-faces-missing-one", lambda f: envmap.load_envmap(f / "gap_{face}.exr"),
         EnvmapFileNotFoundError, r"gap_negz\.exr: no such file"),
    Case("load_envmap-faces-without-pattern", lambda f: envmap.load_envmap(f / "ok.exr", layout="faces"),
         InvalidInputError, r"ok\.exr: layout 'faces' needs a path with a '\{face\}' pattern"),
    Case("CubeMap-unequal-faces", lambda f: envmap.CubeMap(np.zeros((6, 4, 5, 3), np.float32)),
         InvalidInputError, r"faces: expected shape \(6, N, N\) or \(6, N, N, C\), got \[6, 4, 5, 3\]"),
    Case("CubeMap-five-faces", lambda f: envmap.CubeMap(np.zeros((5, 4, 4), np.float32)),
         InvalidInputError, r"faces: expected shape .*got \[5, 4, 4\]"),
    Case("LatLongMap-empty", lambda f: envmap.LatLongMap(np.zeros((0, 8, 3), np.float32)),
         InvalidInputError, r"image: image must be at least 1x1x1, got 0x8x3"),
    Case("SphereMap-not-square", lambda f: envmap.SphereMap(_image(4, 5)),
         InvalidInputError, r"sphere map: expected a square S x S image .* got 5x4x3"),
    Case("save-cube-layout-of-latlong", lambda f: envmap.LatLongMap(_image()).save(f / "x.exr", layout="cross"),
         InvalidInputError, r"cannot save a latlong map as layout 'cross': convert it to cube first"),
    # -- NaN and infinite texels: refused by every map, naming the count and the first --
    Case("LatLongMap-nan", lambda f: envmap.LatLongMap(_with_nan((8, 16, 3), (2, 5, 1)) ),
         InvalidInputError, r"lat-long map: 1 of 384 values are not finite \(1 NaN, 0 infinite\); "
         r"the first is pixel \(x 5, y 2\) channel 1 = nan"),
    Case("CubeMap-inf", lambda f: envmap.CubeMap(_with_nan((6, 4, 4, 3), (5, 2, 1, 0), -np.inf)),
         InvalidInputError, r"cube map: 1 of 288 values are not finite \(0 NaN, 1 infinite\); "
         r"the first is face -Z pixel \(x 1, y 2\) channel 0 = -inf"),
    Case("SphereMap-nan", lambda f: envmap.SphereMap(_with_nan((4, 4), (3, 0))),
         InvalidInputError, r"sphere map: 1 of 16 values .* pixel \(x 0, y 3\) channel 0 = nan"),
    # -- glossy environment mapping: prefiltering, SH irradiance, the area filter --
    Case("prefilter_ggx-zero-levels", lambda f: _cube().prefilter_ggx(levels=0),
         InvalidInputError, r"^levels: expected 1\.\.16, got 0$"),
    Case("prefilter_ggx-zero-samples", lambda f: _cube().prefilter_ggx(samples=0),
         InvalidInputError, r"^samples: expected 1\.\.65536, got 0$"),
    Case("prefilter_ggx-absurd-size", lambda f: _cube().prefilter_ggx(size=1 << 20),
         InvalidInputError, r"^size: expected 1\.\.8192 texels, got 1048576$"),
    Case("PrefilteredMap.lookup-nan-alpha",
         lambda f: _cube().prefilter_ggx(levels=2, samples=4).lookup([[0.0, 0.0, 1.0]], float("nan")),
         InvalidInputError, r"^alpha: expected values in \[0, 1\]; value 0 is nan$"),
    Case("PrefilteredMap.lookup-zero-direction",
         lambda f: _cube().prefilter_ggx(levels=2, samples=4).lookup([[0.0, 0.0, 0.0]], 0.5),
         InvalidInputError, r"^dirs: directions must be finite and non-zero; vector 0"),
    Case("load_prefiltered-missing", lambda f: envmap.load_prefiltered(f / "nowhere"),
         EnvmapFileNotFoundError, r"nowhere/prefiltered\.json: no such file \(not a prefiltered map's folder\)"),
    Case("load_prefiltered-not-json", lambda f: envmap.load_prefiltered(f / "prefiltered_not_json"),
         EnvmapIOError, r"prefiltered_not_json/prefiltered\.json: not valid JSON"),
    Case("load_prefiltered-unknown-field", lambda f: envmap.load_prefiltered(f / "prefiltered_unknown"),
         InvalidInputError, r"prefiltered\.json: unknown field 'layers'; expected one of format, version, layout"),
    Case("sh_irradiance-order-3", lambda f: envmap.sh_irradiance(envmap.LatLongMap(_image()), order=3),
         InvalidInputError, r"^order: expected 0, 1 or 2 \(bands 0\.\.order\), got 3$"),
    Case("sh_eval_irradiance-five-coefficients",
         lambda f: envmap.sh_eval_irradiance(np.zeros((5, 3)), [[0.0, 1.0, 0.0]]),
         InvalidInputError, r"^coeffs: expected 1, 4 or 9 SH coefficients \(orders 0, 1, 2\), got 5$"),
    Case("sh_eval_irradiance-zero-normal",
         lambda f: envmap.sh_eval_irradiance(np.zeros((9, 3)), [[0.0, 0.0, 0.0]]),
         InvalidInputError, r"^normals: directions must be finite and non-zero; vector 0"),
    Case("sh_eval_irradiance-unknown-window",
         lambda f: envmap.sh_eval_irradiance(np.zeros((9, 3)), [[0.0, 1.0, 0.0]], window="hamming"),
         InvalidInputError, r'^window: unknown SH window "hamming" \(did you mean "hanning"\?\)'),
    Case("sample-area-on-a-sphere-map",
         lambda f: envmap.SphereMap(_image(8, 8)).sample(np.float32([[0, 0, 1]]), "area", cone_angle=0.1),
         InvalidInputError, r'^filter "area" needs a latlong or cube map .*got a sphere map'),
    Case("load_envmap-inf-texel", lambda f: envmap.load_envmap(f / "inf.exr"),
         InvalidInputError, r"inf\.exr: lat-long map: 1 of 384 values .*pixel \(x 5, y 2\) channel 1 = inf"),
    Case("load_envmap-nan-in-cross", lambda f: envmap.load_envmap(f / "nan_cross.exr"),
         InvalidInputError, r"nan_cross\.exr: cube map: .*face -Z pixel \(x 1, y 2\) channel 0"),
    # -- directions and normals --
    Case("latlong_uv-zero", lambda f: envmap.latlong_uv([[1, 0, 0], [0, 0, 0]]),
         InvalidInputError, r"d: directions must be finite and non-zero; vector 1 .* is zero"),
    Case("cube_face_uv-nan", lambda f: envmap.cube_face_uv([np.nan, 0, 1]),
         InvalidInputError, r"d: directions must be finite and non-zero; vector 0 .* not finite"),
    Case("spheremap_uv-inf", lambda f: envmap.spheremap_uv([0, np.inf, 1]),
         InvalidInputError, r"r: directions must be finite and non-zero"),
    Case("sample-zero-direction", lambda f: envmap.LatLongMap(_image()).sample(np.zeros((2, 3))),
         InvalidInputError, r"dirs: directions must be finite and non-zero; vector 0"),
    # Checked in the parallel lookup loop: the first invalid direction of all is named, not the
    # first one a thread happened to find.
    Case("sample-first-invalid-of-many", lambda f: envmap.LatLongMap(_image()).sample(_dirs_with_invalid()),
         InvalidInputError, r"^dirs: directions must be finite and non-zero; vector 70001 \(flat index\) is not finite$"),
    Case("reflect-zero-normal", lambda f: envmap.reflect([1, 0, 0], [0, 0, 0]),
         InvalidInputError, r"n is \[0\.0, 0\.0, 0\.0\]; expected a nonzero direction"),
    Case("reflect-nan-normal", lambda f: envmap.reflect([1, 0, 0], [[0, 1, 0], [0, np.nan, 0]]),
         InvalidInputError, r"n at index 1"),
    Case("refract-zero-incident", lambda f: envmap.refract([0, 0, 0], [0, 1, 0], 1.5),
         InvalidInputError, r"i is \[0\.0, 0\.0, 0\.0\]; expected a nonzero direction"),
    Case("mesh-zero-normal", lambda f: _mesh(TRI, [[0, 1, 2]], normals=np.zeros((3, 3))),
         InvalidInputError, r"normals: normal 0 must be finite and non-zero"),
    Case("mesh-nan-normal", lambda f: _mesh(TRI, [[0, 1, 2]], normals=np.full((3, 3), np.nan)),
         InvalidInputError, r"normals: normal 0 must be finite and non-zero"),
    Case("camera-up-parallel", lambda f: envmap.Camera.look_at(EYE, TARGET, (0, 0, 1), 45, 8, 8),
         InvalidInputError, r"camera up must not be parallel to target - eye"),
    Case("camera-eye-is-target", lambda f: envmap.Camera.look_at(TARGET, TARGET, UP, 45, 8, 8),
         InvalidInputError, r"camera eye and target must differ"),
    Case("camera-nan-eye", lambda f: envmap.Camera.look_at((0, np.nan, 5), TARGET, UP, 45, 8, 8),
         InvalidInputError, r"eye: expected finite numbers, got \(0, nan, 5\)"),
    # -- meshes --
    Case("mesh-empty", lambda f: _mesh(np.zeros((0, 3)), np.zeros((0, 3), int)),
         InvalidInputError, r"mesh has no triangles"),
    Case("mesh-no-triangles", lambda f: _mesh(TRI, np.zeros((0, 3), int)),
         InvalidInputError, r"mesh has no triangles"),
    Case("mesh-all-degenerate", lambda f: _mesh([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]]),
         InvalidInputError, r"all 1 triangles have zero area"),
    Case("mesh-index-out-of-range", lambda f: _mesh(TRI, [[0, 1, 3]]),
         InvalidInputError, r"indices: index 3 at position 2 is out of range \[0, 3\)"),
    Case("mesh-negative-index", lambda f: _mesh(TRI, [[0, -1, 2]]),
         InvalidInputError, r"indices: index -1 at position 1 is out of range"),
    Case("mesh-nan-vertex", lambda f: _mesh([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]),
         InvalidInputError, r"vertex 0 position is not finite"),
    Case("mesh-file-missing", lambda f: envmap.Scene(envmap.LatLongMap(_image())).add_mesh_file(f / "none.obj", MIRROR),
         EnvmapFileNotFoundError, r"none\.obj"),
    Case("mesh-file-corrupt", lambda f: envmap.Scene(envmap.LatLongMap(_image())).add_mesh_file(
            ROOT / "tests" / "data" / "corrupt.gltf", MIRROR),
         EnvmapIOError, r"corrupt\.gltf"),
    Case("sphere-zero-radius", lambda f: _scene().add_sphere((0, 0, 0), 0.0, MIRROR),
         InvalidInputError, r"sphere radius must be finite and > 0, got 0"),
    Case("render-empty-scene", lambda f: envmap.render(envmap.Scene(envmap.LatLongMap(_image())), _camera()),
         InvalidInputError, r"the scene has no objects to render"),
    # -- index of refraction --
    Case("Glass-ior-zero", lambda f: envmap.Glass(ior=0.0),
         InvalidInputError, r"Glass\.ior must be finite and > 0, got 0"),
    Case("Glass-ior-negative", lambda f: envmap.Glass(ior=-1.5),
         InvalidInputError, r"Glass\.ior must be finite and > 0, got -1\.5"),
    Case("Glass-ior-nan", lambda f: envmap.Glass(ior=float("nan")),
         InvalidInputError, r"Glass\.ior must be finite and > 0, got nan"),
    Case("Glass-ior-inf", lambda f: envmap.Glass(ior=float("inf")),
         InvalidInputError, r"Glass\.ior must be finite and > 0, got inf"),
    Case("refract-eta-zero", lambda f: envmap.refract([1, -1, 0], [0, 1, 0], 0.0),
         InvalidInputError, r"eta is 0\.0; expected a finite number > 0"),
    Case("refract-eta-nan", lambda f: envmap.refract([1, -1, 0], [0, 1, 0], np.nan),
         InvalidInputError, r"eta is nan; expected a finite number > 0"),
    Case("fresnel-n1-negative", lambda f: envmap.fresnel(0.5, -1.0, 1.5),
         InvalidInputError, r"n1 is -1\.0; expected a finite number > 0"),
    Case("schlick-n2-nan", lambda f: envmap.schlick(0.5, 1.0, np.nan),
         InvalidInputError, r"n2 is nan; expected a finite number > 0"),
]  # fmt: skip

for _fov in (0.0, 180.0, -10.0, 200.0, float("nan"), float("inf")):
    CASES.append(Case(f"camera-fov_y-{_fov:g}", lambda f, v=_fov: _camera(fov=v),
                      InvalidInputError, r"camera fov_y must be in \(0, 180\) degrees"))  # fmt: skip
for _w, _h in ((0, 8), (-1, 8), (8, 0), (8, -5), (70000, 8)):
    _side = "width" if _w != 8 else "height"
    CASES.append(Case(f"camera-size-{_w}x{_h}", lambda f, w=_w, h=_h: _camera(width=w, height=h),
                      InvalidInputError, rf"camera {_side} must be in \[1, 65536\]"))  # fmt: skip

CASES += [
    # -- sizes whose memory exceeds the budget (ENVMAP_MEMORY_BUDGET set to 1 MiB by the test) --
    Case("budget-imread", lambda f: envmap.imread(f / "big.exr"),
         InvalidInputError, r"big\.exr: reading its 1024x512x3 values would need 6\.0 MiB, over the "
         r"budget of 1\.0 MiB \(set ENVMAP_MEMORY_BUDGET\)"),
    Case("budget-LatLongMap", lambda f: envmap.LatLongMap(np.zeros((512, 1024, 3), np.float32)),
         InvalidInputError, r"a 1024x512x3 float image would need 6\.0 MiB, over the budget of 1\.0 MiB"),
    Case("budget-to_latlong", lambda f: envmap.LatLongMap(_image()).to_latlong(1024),
         InvalidInputError, r"1024x512x3 float image would need 6\.0 MiB"),
    Case("budget-to_cube", lambda f: envmap.LatLongMap(_image()).to_cube(512),
         InvalidInputError, r"a cube map of 6 x 512x512x3 floats would need 18\.0 MiB"),
    Case("budget-render", lambda f: envmap.render(_scene(), _camera(width=1024, height=512)),
         InvalidInputError, r"a 1024x512 render \(3 floats per pixel with its AOVs\) would need 6\.0 MiB"),
    Case("budget-render-aovs", lambda f: envmap.render(_scene(), _camera(width=512, height=256), aovs=["depth", "normal"]),
         InvalidInputError, r"a 512x256 render \(7 floats per pixel with its AOVs\) would need 3\.5 MiB"),
    Case("budget-capture", lambda f: envmap.capture(_scene(), (0, 0, 3), 256),
         InvalidInputError, r"a capture of 6 x 256x256x3 floats would need 4\.5 MiB"),
    Case("budget-unparsable", lambda f: envmap.LatLongMap(_image()),
         InvalidInputError, r"ENVMAP_MEMORY_BUDGET='lots': expected a size in bytes"),
    Case("render-spp-too-many", lambda f: envmap.render(_scene(), _camera(), spp=5000),
         InvalidInputError, r"spp must be in \[1, 4096\], got 5000"),
]  # fmt: skip

_SCENE_EXPECTED: dict[str, tuple[type[BaseException], str]] = {
    "misspelt_field": (InvalidInputError, r'/objects/0/raduis: unknown field "raduis" \(did you mean "radius"\?\)'),
    "unknown_top": (InvalidInputError, r'/camra: unknown field "camra" \(did you mean "camera"\?\)'),
    "wrong_type": (InvalidInputError, r'/objects/0/radius: expected a number > 0, got "1"'),
    "bool_for_number": (InvalidInputError, r"/objects/0/radius: expected a number > 0, got true"),
    "misspelt_enum": (InvalidInputError, r'/objects/0/material/type: unknown material type "mirorr" \(did you mean "mirror"\?\); expected one of "mirror", "glass"'),
    "missing_required": (InvalidInputError, r'/objects/0: missing required field "radius"'),
    "ior_zero": (InvalidInputError, r"/objects/0/material/ior: expected a number > 0, got 0"),
    "ior_negative": (InvalidInputError, r"/objects/0/material/ior: expected a number > 0, got -1\.5"),
    "fov_180": (InvalidInputError, r"/camera/fov_y: expected a number in \(0, 180\), got 180"),
    "width_zero": (InvalidInputError, r"/camera/width: expected an integer in \[1, 65536\], got 0"),
    "height_fraction": (InvalidInputError, r"/camera/height: expected an integer in \[1, 65536\], got 1\.5"),
    "spp_too_many": (InvalidInputError, r"/render/spp: expected an integer in \[1, 4096\], got 5000"),
    "missing_env_file": (EnvmapFileNotFoundError, r"/environment/file: file not found: .*nowhere\.exr"),
    "corrupt_env_file": (EnvmapIOError, r"/environment: .*corrupt\.exr: cannot read image"),
    "missing_mesh_file": (EnvmapFileNotFoundError, r"/objects/1/path: file not found: .*nowhere\.obj"),
    "missing_texture": (EnvmapFileNotFoundError, r"/objects/0/material/texture/file: file not found: .*nowhere\.png"),
    "degenerate_mesh": (InvalidInputError, r"/objects/1.*all 1 triangles have zero area"),
    "index_out_of_range": (InvalidInputError, r"/objects/1/indices.*3"),
    "misspelt_transform": (InvalidInputError, r'/objects/0/transform/0/rotat: unknown field "rotat" \(did you mean "rotate"\?\)'),
}  # fmt: skip
assert set(_SCENE_EXPECTED) == set(SCENE_FILES)

for _name, (_error, _match) in _SCENE_EXPECTED.items():
    CASES.append(Case(f"scene-{_name}", lambda f, n=_name: load_scene(f / f"{n}.json"),
                      _error, rf"{_name}\.json: {_match}"))  # fmt: skip

CASES += [
    Case("scene-missing-file", lambda f: load_scene(f / "nowhere.json"),
         EnvmapFileNotFoundError, r"nowhere\.json"),
    Case("scene-not-json", lambda f: load_scene(f / "not_json.json"),
         EnvmapIOError, r"not_json\.json: not valid JSON: parse error at line 1"),
    Case("scene-not-utf8", lambda f: load_scene(f / "not_utf8.json"),
         EnvmapIOError, r"not_utf8\.json: not valid JSON: .*ill-formed UTF-8"),
    Case("scene-dict-not-object", lambda f: load_scene([], name="list.json"),  # not a dict: the core says so
         InvalidInputError, r"list\.json: /: expected an object, got \[\]"),
    Case("scene-empty-file", lambda f: load_scene(f / "empty.json"),
         EnvmapIOError, r"empty\.json: not valid JSON"),
    # -- output paths --
    Case("imwrite-missing-folder", lambda f: envmap.imwrite(f / "nowhere" / "x.exr", _image()),
         EnvmapIOError, r"nowhere/x\.exr: cannot write: folder '.*nowhere' does not exist"),
    Case("imwrite-folder-is-a-file", lambda f: envmap.imwrite(f / "a_file" / "x.png", _image()),
         EnvmapIOError, r"a_file/x\.png: cannot write: folder .*a_file. is not a folder"),
    Case("imwrite-onto-a-folder", lambda f: envmap.imwrite(f / "folder.png", _image()),
         EnvmapIOError, r"folder\.png"),
    Case("save-missing-folder", lambda f: envmap.LatLongMap(_image()).save(f / "nowhere" / "m.exr"),
         EnvmapIOError, r"nowhere/m\.exr: cannot write"),
    Case("save-faces-missing-folder",
         lambda f: envmap.LatLongMap(_image()).to_cube(4).save(f / "nowhere" / "c_{face}.exr"),
         EnvmapIOError, r"nowhere/c_posx\.exr: cannot write"),
    Case("save_scene-missing-folder", lambda f: save_scene(f / "nowhere" / "s.json", _scene(), _camera()),
         EnvmapIOError, r"nowhere/s\.json"),
]  # fmt: skip

BUDGETS = {"budget-unparsable": "lots"}


def _folder_listing(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_raises_documented_error(
    case: Case, files: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    if case.id.startswith("budget-"):
        monkeypatch.setenv("ENVMAP_MEMORY_BUDGET", BUDGETS.get(case.id, "1M"))
    before = _folder_listing(files)
    with pytest.raises(case.error) as info:
        case.run(files)
    message = str(info.value)
    assert isinstance(info.value, EnvmapError), f"{type(info.value).__name__}: {message}"
    assert re.search(case.match, message), f"message {message!r} does not match {case.match!r}"
    assert "\n" not in message, f"message is not one line: {message!r}"
    # No half-written output and no temporary file is left behind by a failure.
    assert _folder_listing(files) == before


def test_budget_default_is_half_the_memory_and_refuses_up_front(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # 65536 x 65536 with every AOV is 2^32 pixels x 16 floats = 256 GiB: over half the memory
    # of any machine this runs on (asserted, so a larger machine fails loudly rather than
    # trying to allocate it).
    monkeypatch.delenv("ENVMAP_MEMORY_BUDGET", raising=False)
    half = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") / 2
    assert half < 256 * 2**30
    figure = f"{half / 2**30:.1f} GiB"
    camera = _camera(width=65536, height=65536)
    with pytest.raises(
        InvalidInputError, match=rf"would need 256\.0 GiB, over the budget of {figure}"
    ):
        envmap.render(_scene(), camera, aovs=AOVS[:6])


@pytest.mark.parametrize("value", ["unlimited", "0", "none", "64G", "1.5 GiB", "100000000"])
def test_budget_values_that_allow_a_small_map(value: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ENVMAP_MEMORY_BUDGET", value)
    assert envmap.LatLongMap(_image()).to_latlong(64).shape == (32, 64, 3)


# ---- documented acceptances: inputs that are odd but not errors ----


def test_accepted_odd_inputs(files: Path) -> None:
    """NaN/Inf pixels are read as stored (only maps refuse them); a mesh with a duplicate, a
    non-manifold and a zero-area triangle beside good ones is accepted and hit by rays."""
    image = envmap.imread(files / "inf.exr")
    assert (
        np.isinf(image[2, 5, 1])
        and np.isfinite(np.delete(image.ravel(), 2 * 16 * 3 + 5 * 3 + 1)).all()
    )
    scene = envmap.Scene(envmap.LatLongMap(np.ones((8, 16, 3), np.float32)))
    vertices = [[-1, -1, 0], [1, -1, 0], [0, 1, 0], [0, 0, 1], [0.5, 0, 0]]
    # triangle 1 duplicates 0; 2 shares edge (0, 1) with both (non-manifold); 3 has zero area.
    scene.add_mesh(vertices, [[0, 1, 2], [0, 1, 2], [0, 1, 3], [0, 4, 1]], MIRROR)
    result = envmap.render(scene, _camera(width=16, height=16), aovs=["object_id"])
    hit = result.aovs["object_id"] == 0
    # The triangle spans a third of the 45-degree view; a mesh silently dropped hits nothing.
    assert 0.1 < hit.mean() < 0.9, f"mesh covers {hit.mean():.2f} of the image"
    # A mirror in a uniform environment of radiance 1 reflects 1 wherever it is hit.
    assert np.allclose(result.image, 1.0, atol=1e-6), f"{result.image.min()}..{result.image.max()}"


# ---- the command lines ----

CLI_CASES: list[tuple[str, list[str], str]] = [
    ("cli-info-missing", ["info", "{f}/none.exr"], r"none\.exr: no such file"),
    ("cli-info-empty", ["info", "{f}/empty.exr"], r"empty\.exr: cannot read image"),
    ("cli-info-truncated", ["info", "{f}/truncated.exr"], r"truncated\.exr: cannot decode image"),
    ("cli-info-corrupt", ["info", "{f}/corrupt.tif"], r"corrupt\.tif: cannot read image"),
    ("cli-convert-missing-input", ["convert", "{f}/none.exr", "{o}/o.exr", "--to", "cube", "--size", "4"],
     r"none\.exr: no such file"),
    ("cli-convert-unknown-shape", ["convert", "{f}/odd.exr", "{o}/o.exr", "--to", "cube", "--size", "4"],
     r"cannot tell the environment-map layout"),
    ("cli-convert-missing-folder", ["convert", "{f}/ok.exr", "{o}/nowhere/o.exr", "--to", "cube", "--size", "4"],
     r"nowhere/o\.exr: cannot write: folder"),
    ("cli-convert-nan", ["convert", "{f}/inf.exr", "{o}/o.exr", "--to", "cube", "--size", "4"],
     r"inf\.exr: lat-long map: 1 of 384 values are not finite"),
    ("cli-convert-over-budget", ["convert", "{f}/ok.exr", "{o}/o.exr", "--to", "latlong", "--size", "2048"],
     r"would need 24\.0 MiB, over the budget of 1\.0 MiB"),
    ("cli-render-misspelt-field", ["render", "{f}/misspelt_field.json", "-o", "{o}/o.exr"],
     r'did you mean "radius"'),
    ("cli-render-missing-env", ["render", "{f}/missing_env_file.json", "-o", "{o}/o.exr"],
     r"/environment/file: file not found"),
    ("cli-render-missing-folder", ["render", "{f}/ok.json", "-o", "{o}/nowhere/o.exr"],
     r"nowhere/o\.exr: cannot write"),
    ("cli-render-over-budget", ["render", "{f}/ok.json", "-o", "{o}/o.exr", "--width", "2048", "--height", "2048"],
     r"a 2048x2048 render .* would need 48\.0 MiB"),
    ("cli-export-unknown-target", ["export", "{f}/ok.json", "--to", "blender", "-o", "{o}/s.xml"],
     r'--to: unknown renderer "blender"; expected one of "mitsuba"'),
    ("cli-export-not-xml", ["export", "{f}/ok.json", "--to", "mitsuba", "-o", "{o}/s.obj"],
     r"s\.obj: a Mitsuba scene is an \.xml file"),
    ("cli-export-missing-folder", ["export", "{f}/ok.json", "--to", "mitsuba", "-o", "{o}/nowhere/s.xml"],
     r"nowhere/s\.xml: cannot write: folder"),
]  # fmt: skip


def _cli_args(args: list[str], files: Path, out: Path) -> list[str]:
    return [a.replace("{f}", str(files)).replace("{o}", str(out)) for a in args]


@pytest.mark.parametrize(("case_id", "args", "match"), CLI_CASES, ids=[c[0] for c in CLI_CASES])
def test_envmap_cli_one_line_exit_2(
    case_id: str,
    args: list[str],
    match: str,
    files: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    if "budget" in case_id:
        monkeypatch.setenv("ENVMAP_MEMORY_BUDGET", "1M")
    status = cli.main(_cli_args(args, files, tmp_path))
    err = capsys.readouterr().err
    assert status == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("envmap: error: "), err
    assert re.search(match, lines[0]), f"{lines[0]!r} does not match {match!r}"
    assert list(tmp_path.iterdir()) == [], "a failed command left files behind"


RENDER_CLI_CASES = [
    (case_id.replace("cli-render-", "envmap-render-"), args, match)
    for case_id, args, match in CLI_CASES
    if args[0] == "render"
] + [
    ("envmap-render-not-json", ["render", "{f}/not_json.json", "-o", "{o}/o.exr"], r"not valid JSON"),
    ("envmap-render-bad-flag-value", ["render", "{f}/ok.json", "-o", "{o}/o.exr", "--spp", "0"],
     r"spp must be in \[1, 4096\], got 0"),
    ("envmap-render-bad-exposure", ["render", "{f}/ok.json", "-o", "{o}/o.png", "--exposure", "bright"],
     r'--exposure "bright": expected a finite number of stops \(EV\) or "auto"'),
    ("envmap-render-unknown-tonemap", ["render", "{f}/ok.json", "-o", "{o}/o.png", "--tonemap", "filmic"],
     r'--tonemap: unknown tone curve "filmic"; expected one of "clip"'),
]  # fmt: skip


@pytest.mark.parametrize(
    ("case_id", "args", "match"), RENDER_CLI_CASES, ids=[c[0] for c in RENDER_CLI_CASES]
)
def test_envmap_render_one_line_exit_2(
    case_id: str, args: list[str], match: str, files: Path, tmp_path: Path
) -> None:
    env = dict(os.environ)
    if "budget" in case_id:
        env["ENVMAP_MEMORY_BUDGET"] = "1M"
    argv = [envmap_render_binary(), "-q", *_cli_args(args, files, tmp_path)[1:]]
    proc = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 2, f"status {proc.returncode}; stderr {proc.stderr!r}"
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("envmap-render: error: "), proc.stderr
    assert re.search(match, lines[0]), f"{lines[0]!r} does not match {match!r}"
    assert list(tmp_path.iterdir()) == [], "a failed command left files behind"


def test_catalogue_lists_every_case() -> None:
    """docs/errors.md has a row for every case id checked here, and no row without a test."""
    # The case tables follow the policies, from the "## Python API" section on.
    table = (ROOT / "docs" / "errors.md").read_text().partition("\n## Python API\n")[2]
    documented = set(re.findall(r"^\| `([^`]+)` \|", table, flags=re.M))
    checked = {c.id for c in CASES} | {c[0] for c in CLI_CASES} | {c[0] for c in RENDER_CLI_CASES}
    assert checked - documented == set(), (
        f"cases missing from docs/errors.md: {sorted(checked - documented)}"
    )
    assert documented - checked == set(), f"rows without a test: {sorted(documented - checked)}"
