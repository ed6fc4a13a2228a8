"""Files of a GGX-prefiltered map (docs/glossy.md, "GGX prefiltering"): one EXR per level and a
manifest, written to a temporary folder inside the target and renamed into place, so a failed
or interrupted save leaves no half-written level.

``DIR/prefiltered.json``: ``{"format": "envmap-prefiltered", "version": 1, "layout": "cube" |
"latlong", "levels": K, "alpha": [alpha_0, ...], "files": ["level_0.exr", ...], "to_world":
3 x 3, "scale": s}``; ``DIR/level_k.exr``: level k's texels in map space (a cube as a horizontal
cross, a lat-long map as itself), ``to_world`` and ``scale`` applied on loading.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from envmap import _core
from envmap.environment_maps import PrefilteredMap, alpha_for_level, load_envmap
from envmap.errors import EnvmapFileNotFoundError, EnvmapIOError, InvalidInputError

__all__ = ["MANIFEST", "load_prefiltered", "save_prefiltered"]

#: The manifest's file name inside a prefiltered map's folder.
MANIFEST = "prefiltered.json"
_FORMAT, _VERSION = "envmap-prefiltered", 1
_MANIFEST_FIELDS = ("format", "version", "layout", "levels", "alpha", "files", "to_world", "scale")


def _level_file(k: int) -> str:
    return f"level_{k}.exr"


def commit_files(staging: Path, directory: Path) -> list[Path]:
    """Moves every file of `staging` into `directory` (os.replace, atomic per file) and removes it."""
    out = []
    for item in sorted(staging.iterdir()):
        target = directory / item.name
        os.replace(item, target)
        out.append(target)
    shutil.rmtree(staging, ignore_errors=True)
    return out


def stage_in(directory: str | os.PathLike[str]) -> tuple[Path, Path]:
    """Creates `directory` (and parents) and a temporary folder inside it; returns both."""
    folder = Path(directory)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=".prefilter-", dir=folder))
    except OSError as exc:
        raise EnvmapIOError(f"{folder}: cannot create the output folder: {exc.strerror}") from None
    return folder, staging


def write_levels(pm: PrefilteredMap, staging: Path) -> None:
    """Writes the level files and the manifest of `pm` into `staging`."""
    first = pm.level(0)
    for k in range(pm.levels):
        level = pm.level(k).transformed(to_world=np.eye(3), scale=1.0)
        level.save(
            staging / _level_file(k), layout="cross" if first.layout == "cube" else "latlong"
        )
    manifest = {
        "format": _FORMAT,
        "version": _VERSION,
        "layout": first.layout,
        "levels": pm.levels,
        "alpha": [pm.alpha(k) for k in range(pm.levels)],
        "files": [_level_file(k) for k in range(pm.levels)],
        "to_world": np.asarray(first.to_world).tolist(),
        "scale": float(first.scale),
    }
    (staging / MANIFEST).write_text(json.dumps(manifest, indent=2) + "\n")


def save_prefiltered(pm: PrefilteredMap, directory: str | os.PathLike[str]) -> list[Path]:
    """Writes `pm` to `directory` (created if needed; files of the same names are replaced)
    as the module docstring describes. Returns the paths written."""
    folder, staging = stage_in(directory)
    try:
        write_levels(pm, staging)
        return commit_files(staging, folder)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def load_prefiltered(directory: str | os.PathLike[str]) -> PrefilteredMap:
    """Reads a folder written by :func:`save_prefiltered` (or ``envmap prefilter``)."""
    folder = Path(directory)
    path = folder / MANIFEST
    try:
        manifest = json.loads(path.read_text())
    except FileNotFoundError:
        raise EnvmapFileNotFoundError(
            f"{path}: no such file (not a prefiltered map's folder)"
        ) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise EnvmapIOError(f"{path}: cannot read: {exc}") from None
    except json.JSONDecodeError as exc:
        raise EnvmapIOError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(manifest, dict) or manifest.get("format") != _FORMAT:
        raise InvalidInputError(f"{path}: format: expected {_FORMAT!r}")
    unknown = sorted(set(manifest) - set(_MANIFEST_FIELDS))
    if unknown:
        raise InvalidInputError(
            f"{path}: unknown field {unknown[0]!r}; expected one of {', '.join(_MANIFEST_FIELDS)}"
        )
    if manifest.get("version") != _VERSION:
        raise InvalidInputError(
            f"{path}: version: expected {_VERSION}, got {manifest.get('version')!r}"
        )
    layout, levels, files = manifest.get("layout"), manifest.get("levels"), manifest.get("files")
    if layout not in ("cube", "latlong"):
        raise InvalidInputError(f"{path}: layout: expected 'cube' or 'latlong', got {layout!r}")
    if not isinstance(levels, int) or not 1 <= levels <= 16:
        raise InvalidInputError(f"{path}: levels: expected an integer 1..16, got {levels!r}")
    if (
        not isinstance(files, list)
        or len(files) != levels
        or not all(isinstance(f, str) for f in files)
    ):
        raise InvalidInputError(f"{path}: files: expected {levels} file names")
    alpha = manifest.get("alpha")
    expected = [alpha_for_level(k, levels) for k in range(levels)]
    if (
        not isinstance(alpha, list)
        or len(alpha) != levels
        or not np.allclose(alpha, expected, atol=1e-9)
    ):
        raise InvalidInputError(
            f"{path}: alpha: expected (k / (levels - 1))^2 = {expected}, got {alpha!r}"
        )
    try:
        to_world = np.asarray(manifest.get("to_world"), dtype=np.float64)
        scale = float(manifest.get("scale"))
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{path}: to_world / scale: expected a 3 x 3 matrix and a number"
        ) from None
    maps = []
    for name in files:
        level = load_envmap(folder / name, layout="cross" if layout == "cube" else "latlong")
        try:
            maps.append(level.transformed(to_world=to_world, scale=scale))
        except InvalidInputError as exc:
            raise InvalidInputError(f"{path}: {exc}") from None
    return _core.PrefilteredMap(maps)
