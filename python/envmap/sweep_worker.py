"""What a sweep's worker runs: a batch of points, each a scene document read and compared.

A worker process keeps, across the tasks it runs, the parts of a scene that are costly to make
and that most points share, keyed by a hash of everything that makes them:

- the environment map (a built-in made at 1024 texels or an EXR read from disk takes most of a
  small comparison's time): keyed by the ``environment`` subdocument, the folder its paths
  resolve against, and the size and modification time of the files it names;
- a declared probe (its capture, or its read from the disk cache and the hashing of the
  environment's texels): keyed by the environment's key, the ``probe`` declaration, the
  ``light`` and the objects the capture sees (all, or the ``role: "environment"`` ones).

A point whose environment (and probe) are cached is read with a placeholder environment and no
probe, which costs well under a millisecond, and then given the cached ones: the same map and
probe objects the full read made, so its pixels are those of a full read (the tests compare
every row with a direct :func:`envmap.compare` of the edited file).

Each thread also keeps the last scene it compared, keyed by its geometry (the objects without
their materials): when a sweep's pointers leave the geometry alone (an IOR, a tint, the camera,
the probe, the light), the next point takes that scene, with the point's materials and light
set on it, and its Embree scenes, already built, are not built again.
"""

from __future__ import annotations

import copy
import hashlib
import json
import os
import threading
import time
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from envmap.errors import EnvmapError
from envmap.sweep_grid import Grid, parse_pointer

__all__ = ["PointResult", "Task", "load_point", "run_batch"]

SWEEP_MODES = ("compare", "render")
"""What a sweep computes at each point."""

# A valid, nearly free environment to read a document with before the cached map replaces it.
_PLACEHOLDER_ENVIRONMENT = {"builtin": "sky", "width": 8}
_FACES = ("posx", "negx", "posy", "negy", "posz", "negz")


@dataclass(frozen=True)
class Task:
    """Everything a worker needs to compute any point of one sweep (sent with each batch).

    Attributes:
        document: the scene document with the sweep's constant edits (render options).
        base_dir: the folder the document's relative paths resolve against.
        grid: the grid; a point is named by its index in grid order.
        mode: ``"compare"`` or ``"render"``.
        flip: compare mode: compute HDR-FLIP (each row's ``mean_flip``).
        threads: render threads per point (0: all; the output is the same for any value).
        keep_images: return each point's Comparison or RenderResult.
        report_dir: if set, each point's report is written to ``report_dir/<index>/``.
        title: the reports' title prefix.
        name: what the reader's messages call the scene (its file).
    """

    document: Mapping[str, Any]
    base_dir: str
    grid: Grid
    mode: str = "compare"
    flip: bool = True
    threads: int = 0
    keep_images: bool = False
    report_dir: str | None = None
    title: str = ""
    name: str = "<dict>"


@dataclass(frozen=True)
class PointResult:
    """One point's row, its images if kept, and how long it took (kept out of the row, which
    is a pure function of the point)."""

    index: int
    row: dict[str, Any]
    image: Any
    seconds: float


class _Cache:
    """A small least-recently-used map, safe to share between threads (a thread pool runs
    several batches in one process; the values themselves are only read)."""

    def __init__(self, size: int) -> None:
        self._size = size
        self._items: OrderedDict[str, Any] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, key: str) -> Any:
        with self._lock:
            value = self._items.get(key)
            if value is not None:
                self._items.move_to_end(key)
            return value

    def put(self, key: str, value: Any) -> None:
        with self._lock:
            self._items[key] = value
            self._items.move_to_end(key)
            while len(self._items) > self._size:
                self._items.popitem(last=False)


_THREAD = threading.local()  # .scene: (geometry key, Scene): mutated, so one per thread
_ENVIRONMENTS = _Cache(4)
_PROBES = _Cache(16)
STATS = {"full_reads": 0, "cached_reads": 0, "scene_reuses": 0}
"""How this process read its points: in full, or from its cache (for the tests and bench)."""


def _digest(*parts: Any) -> str:
    text = json.dumps(parts, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _file_stamp(path: Path) -> list[Any]:
    try:
        stat = path.stat()
    except OSError:
        return [str(path), None]
    return [str(path), stat.st_size, stat.st_mtime_ns]


def _environment_key(document: Mapping[str, Any], base_dir: str) -> str:
    environment = document.get("environment")
    stamps = []
    if isinstance(environment, dict) and isinstance(environment.get("file"), str):
        path = Path(base_dir, environment["file"])
        names = (
            [str(path).replace("{face}", f) for f in _FACES] if "{face}" in str(path) else [path]
        )
        stamps = [_file_stamp(Path(p)) for p in names]
    return _digest("environment", environment, os.path.abspath(base_dir), stamps)


def _probe_key(document: Mapping[str, Any], base_dir: str, environment_key: str) -> str:
    probe = document.get("probe")
    objects = document.get("objects")
    if isinstance(probe, dict) and probe.get("exclude_objects", True) and isinstance(objects, list):
        objects = [o for o in objects if isinstance(o, dict) and o.get("role") == "environment"]
    return _digest("probe", probe, document.get("light"), objects, environment_key,
                   os.path.abspath(base_dir))  # fmt: skip


def _keys(document: Mapping[str, Any], base_dir: str) -> tuple[str, str]:
    """The cache keys of a document's environment and probe ("" without a probe)."""
    environment_key = _environment_key(document, base_dir)
    has_probe = "probe" in document
    return environment_key, _probe_key(document, base_dir, environment_key) if has_probe else ""


def _changes_key(pointer: str, document: Mapping[str, Any]) -> tuple[bool, bool, bool]:
    """Whether a value at ``pointer`` can change the environment's key, the probe's key, the
    geometry (the objects without their materials)."""
    tokens = parse_pointer(pointer)
    if tokens[0] == "environment":
        return True, True, False
    if tokens[0] in ("probe", "light"):
        return False, True, False
    if tokens[0] != "objects":
        return False, False, False
    geometry = len(tokens) < 3 or tokens[2] != "material"
    if len(tokens) < 3 or tokens[2] == "role":
        return False, True, geometry
    probe, objects = document.get("probe"), document.get("objects")
    if not isinstance(probe, dict) or probe.get("exclude_objects", True) is not True:
        return False, True, geometry
    target = objects[int(tokens[1])] if isinstance(objects, list) and tokens[1].isdigit() else None
    seen = not isinstance(target, dict) or target.get("role", "object") != "object"
    return False, seen, geometry  # the capture sees only role "environment" objects


def _geometry_key(document: Mapping[str, Any], base_dir: str) -> str:
    objects = document.get("objects")
    if isinstance(objects, list):
        objects = [
            {k: v for k, v in o.items() if k != "material"} if isinstance(o, dict) else o
            for o in objects
        ]
    return _digest("geometry", objects, os.path.abspath(base_dir))


def _reuse_geometry(scene: Any, geometry_key: str | None) -> Any:
    """This thread's last scene if it has ``geometry_key``'s geometry, with ``scene``'s
    materials, light and environment set on it (its Embree scenes kept); else ``scene``,
    remembered for the next point."""
    if geometry_key is None:
        return scene
    last = getattr(_THREAD, "scene", None)
    if last is not None and last[0] == geometry_key and len(last[1]) == len(scene):
        reused = last[1]
        for id in range(len(scene)):
            reused.set_material(id, scene.material(id))
        reused.light = scene.light
        reused.environment = scene.environment
        STATS["scene_reuses"] += 1
        return reused
    _THREAD.scene = (geometry_key, scene)
    return scene


def load_point(
    document: Mapping[str, Any],
    base_dir: str,
    name: str = "<dict>",
    keys: tuple[str, str] | None = None,
    geometry_key: str | None = None,
) -> Any:
    """The :class:`envmap.scene_io.SceneFile` of ``document``, through this process's cache
    (``keys``: its :func:`_keys`, if known; ``geometry_key``: its geometry's key, to reuse this
    thread's last scene if it has that geometry)."""
    from envmap.scene_io import SceneFile, load_scene

    environment_key, probe_key = _keys(document, base_dir) if keys is None else keys
    has_probe = "probe" in document
    environment = _ENVIRONMENTS.get(environment_key)
    probe = _PROBES.get(probe_key) if has_probe else None
    if environment is None or (has_probe and probe is None):
        STATS["full_reads"] += 1
        loaded = load_scene(document, base_dir=base_dir, name=name)
        _ENVIRONMENTS.put(environment_key, loaded.scene.environment)
        if has_probe:
            _PROBES.put(probe_key, loaded.probe)
        scene = _reuse_geometry(loaded.scene, geometry_key)
        return SceneFile(scene, loaded.camera, loaded.options, loaded.probe)
    STATS["cached_reads"] += 1
    stripped = {k: v for k, v in document.items() if k != "probe"}
    stripped["environment"] = _PLACEHOLDER_ENVIRONMENT
    scene, camera, options = load_scene(stripped, base_dir=base_dir, name=name)
    scene.environment = environment
    scene = _reuse_geometry(scene, geometry_key)
    if probe is not None and options["mode"] == "envmap":
        options["probe"] = probe.probe
    return SceneFile(scene, camera, options, probe)


def _point_keys(
    task: Task, document: Mapping[str, Any], base: tuple[str, str, str]
) -> tuple[tuple[str, str], str | None]:
    """A point's cache keys and geometry key: the base document's where its values cannot
    change them (hashing every object's JSON at every point costs as much as the read); no
    geometry key where they change the geometry (each point has its own)."""
    environment = probe = geometry = False
    for pointer in task.grid.pointers:
        e, p, g = _changes_key(pointer, document)
        environment, probe, geometry = environment or e, probe or p, geometry or g
    geometry_key = None if geometry else base[2]
    if environment:
        return _keys(document, task.base_dir), geometry_key
    if probe and "probe" in document:
        return (base[0], _probe_key(document, task.base_dir, base[0])), geometry_key
    return (base[0], base[1] if "probe" in document else ""), geometry_key


def _compute(
    task: Task, index: int, point: tuple[Any, ...], base_keys: tuple[str, str, str]
) -> tuple[dict[str, Any], Any]:
    """One point's stats and its Comparison or RenderResult (errors propagate)."""
    from envmap.compare import compare
    from envmap.render import render

    document = task.grid.document(task.document, point)
    keys, geometry_key = _point_keys(task, document, base_keys)
    loaded = load_point(document, task.base_dir, task.name, keys, geometry_key)
    scene, camera, options = loaded
    options = {k: v for k, v in options.items() if k != "probe"}
    options["threads"] = task.threads
    if task.mode == "compare":
        # As `envmap compare`: the file's declared probe whatever its /render/mode.
        probe = None if loaded.probe is None else loaded.probe.probe
        result = compare(scene, camera, probe=probe, flip=task.flip, **options)
        stats = copy.deepcopy(result.stats)
    else:
        if options["mode"] == "compare":
            raise EnvmapError(
                '/render/mode: "compare" is not a render mode; sweep(..., mode="compare") '
                'compares, or give "/render/mode" a render mode'
            )
        probe = (
            loaded.probe.probe if loaded.probe is not None and options["mode"] == "envmap" else None
        )
        result = render(scene, camera, options, probe=probe)
        stats = _image_stats(result.image)
    if task.report_dir is not None:
        _save_report(task, index, point, result)
    return stats, result if task.keep_images else None


def _image_stats(image: Any) -> dict[str, Any]:
    """A render's per-channel mean, min and max (float64 means: the same for any order)."""
    import numpy as np

    pixels = np.asarray(image, dtype=np.float64).reshape(-1, 3)
    return {
        "mean": [float(v) for v in pixels.mean(axis=0)],
        "min": [float(v) for v in pixels.min(axis=0)],
        "max": [float(v) for v in pixels.max(axis=0)],
    }


def point_title(task: Task, point: tuple[Any, ...]) -> str:
    """A point's values as one line ("/objects/0/center = [0, 1, 0], ...")."""
    values = ", ".join(
        f"{p} = {json.dumps(v, separators=(', ', ': '))}" for p, v in zip(task.grid.pointers, point)
    )
    return f"{task.title}: {values}" if task.title else values


def point_folder(report_dir: str | os.PathLike[str], index: int) -> Path:
    """The folder of point ``index``'s report under ``report_dir``."""
    return Path(report_dir, f"{index:05d}")


def _save_report(task: Task, index: int, point: tuple[Any, ...], result: Any) -> None:
    from envmap.compare import Comparison

    assert task.report_dir is not None
    folder = point_folder(task.report_dir, index)
    if isinstance(result, Comparison):
        result.save(folder, title=point_title(task, point))
    else:
        folder.mkdir(parents=True, exist_ok=True)
        result.save(folder / "render.exr")
        result.save(folder / "render.png")


def run_batch(task: Task, indices: list[int]) -> list[PointResult]:
    """Computes the points ``indices`` (grid order indices) of ``task``; a point whose scene,
    values or render fail becomes a row holding the error message."""
    results = []
    base_keys = (*_keys(task.document, task.base_dir), _geometry_key(task.document, task.base_dir))
    for index in indices:
        point = task.grid.point(index)
        row: dict[str, Any] = {"index": index}
        row.update(zip(task.grid.pointers, point))
        start = time.perf_counter()
        image = None
        try:
            row["stats"], image = _compute(task, index, point, base_keys)
        except (EnvmapError, ValueError) as exc:
            row["error"] = str(exc)
        results.append(PointResult(index, row, image, time.perf_counter() - start))
    return results
