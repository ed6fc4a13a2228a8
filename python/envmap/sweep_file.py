"""Sweep files (``envmap sweep SWEEP.json``): a scene, a grid and the sweep's options as JSON.

The fields are those of :func:`envmap.sweep` (docs/sweep.md): ``scene`` (a path relative to the
sweep file), ``grid``, ``zip``, ``mode``, ``keep_images``, the render options, ``flip``, and
``plot`` (the keywords of :meth:`envmap.sweep.Sweep.plot`).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from envmap.errors import EnvmapFileNotFoundError, EnvmapIOError, InvalidInputError
from envmap.sweep import RENDER_OPTIONS

__all__ = ["SWEEP_FILE_KEYS", "read_sweep_file"]


SWEEP_FILE_KEYS = (
    "scene",
    "grid",
    "zip",
    "mode",
    "keep_images",
    "plot",
    *RENDER_OPTIONS,
    "threads",
    "flip",
)
"""The fields of a sweep file (docs/sweep.md); ``$schema`` and ``description`` are ignored."""


def read_sweep_file(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A sweep file's fields, its ``scene`` resolved against the file's folder; errors name the
    file and the field."""
    import difflib

    where = Path(path)
    try:
        spec = json.loads(where.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise EnvmapFileNotFoundError(f"{where}: file not found") from None
    except OSError as exc:
        raise EnvmapIOError(f"{where}: cannot read: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise EnvmapIOError(f"{where}: not valid JSON: {exc}") from None
    if not isinstance(spec, dict):
        raise InvalidInputError(f"{where}: expected a JSON object, got {type(spec).__name__}")
    spec = {k: v for k, v in spec.items() if k not in ("$schema", "description")}
    for key in spec:
        if key not in SWEEP_FILE_KEYS:
            near = difflib.get_close_matches(key, SWEEP_FILE_KEYS, n=1)
            hint = f' (did you mean "{near[0]}"?)' if near else ""
            raise InvalidInputError(
                f'{where}: /{key}: unknown field "{key}"{hint}; expected one of '
                + ", ".join(f'"{k}"' for k in SWEEP_FILE_KEYS)
            )
    for key in ("scene", "grid"):
        if key not in spec:
            raise InvalidInputError(f'{where}: missing required field "{key}"')
    if not isinstance(spec["scene"], str):
        raise InvalidInputError(f"{where}: /scene: expected a scene file's path (a string)")
    for key in ("zip", "keep_images", "flip"):
        if not isinstance(spec.get(key, False), bool):
            raise InvalidInputError(f"{where}: /{key}: expected true or false")
    plot = spec.get("plot", {})
    if not isinstance(plot, dict) or not set(plot) <= {"stat", "labels", "series", "title"}:
        raise InvalidInputError(
            f'{where}: /plot: expected an object of "stat", "labels", "series", "title"'
        )
    spec["scene"] = str(where.parent / spec["scene"])
    return spec
