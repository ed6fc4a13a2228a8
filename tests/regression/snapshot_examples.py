"""Snapshots of what every example scene renders, to show that a refactor changed no behaviour.

    python tests/regression/snapshot_examples.py record DIR   # before the change
    python tests/regression/snapshot_examples.py check DIR    # after it: exit 1 on any difference

For every ``examples/*.json``: the render the file asks for, the file rendered in each of the three
modes with every AOV the mode has, and ``envmap.compare`` of it (with the file's probe, if it
declares one): images, AOVs and the comparison's per-pixel arrays and per-label statistics. The
check is exact by default (``--tolerance`` for a change that is allowed to move values).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import envmap
import numpy as np

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
AOVS = {
    "envmap": ["depth", "normal", "position", "object_id", "direction", "uv"],
    "fixed-function": ["depth", "normal", "position", "object_id", "direction", "uv"],
    "raytrace": ["depth", "normal", "position", "object_id", "direction", "label", "flags"],
}


def _arrays(result: Any, prefix: str, aovs: list[str]) -> dict[str, np.ndarray]:
    image = getattr(result, "image", result)
    out = {f"{prefix}/image": np.asarray(image)}
    for name in aovs:
        out[f"{prefix}/{name}"] = np.asarray(result.aovs[name])
    return out


def snapshot(path: Path) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """The arrays and statistics of one scene file."""
    scene_file = envmap.load_scene(path)
    scene, camera, options = scene_file
    arrays: dict[str, np.ndarray] = {}
    asked = dict(options)
    asked["aovs"] = list(asked.get("aovs", ()))
    arrays.update(_arrays(envmap.render(scene, camera, **asked), "file", asked["aovs"]))
    common = {k: options[k] for k in ("filter", "spp", "max_depth")}
    for mode, aovs in AOVS.items():
        result = envmap.render(scene, camera, mode=mode, aovs=aovs, **common)
        arrays.update(_arrays(result, mode, aovs))
    # The declared probe whatever the file's mode (options holds it only in envmap mode).
    probe = scene_file.probe.probe if scene_file.probe is not None else None
    comparison = envmap.compare(scene, camera, probe=probe, **common)
    for name in ("envmap", "raytrace", "error", "labels", "flags"):
        arrays[f"compare/{name}"] = np.asarray(getattr(comparison, name))
    return arrays, comparison.stats


def _scene_files() -> list[Path]:
    """The scene files of examples/ (sweep_*.json are sweep files: docs/sweep.md)."""
    return sorted(p for p in EXAMPLES.glob("*.json") if not p.name.startswith("sweep_"))


def record(folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    for path in _scene_files():
        arrays, stats = snapshot(path)
        np.savez_compressed(folder / f"{path.stem}.npz", **arrays)
        (folder / f"{path.stem}.stats.json").write_text(json.dumps(stats, indent=1, sort_keys=True))
        print(f"recorded {path.name}: {len(arrays)} arrays")


def check(folder: Path, tolerance: float) -> int:
    failures = 0
    for path in _scene_files():
        if not (folder / f"{path.stem}.npz").exists():
            print(f"{path.name}: no snapshot in {folder} (a new example: record again)")
            failures += 1
            continue
        arrays, stats = snapshot(path)
        with np.load(folder / f"{path.stem}.npz") as before:
            if sorted(before.files) != sorted(arrays):
                print(f"{path.name}: arrays {sorted(before.files)} became {sorted(arrays)}")
                failures += 1
                continue
            worst = 0.0
            for name in before.files:
                a, b = before[name], arrays[name]
                if a.shape != b.shape or a.dtype != b.dtype:
                    print(f"{path.name}: {name}: {a.shape} {a.dtype} became {b.shape} {b.dtype}")
                    failures += 1
                    continue
                same = (a == b) | (np.isnan(a) & np.isnan(b)) if a.dtype.kind == "f" else a == b
                if not same.all():
                    diff = float(np.nanmax(np.abs(a.astype(np.float64) - b.astype(np.float64))))
                    worst = max(worst, diff)
                    if diff > tolerance:
                        print(f"{path.name}: {name}: max difference {diff:.3g}")
                        failures += 1
        old_stats = json.loads((folder / f"{path.stem}.stats.json").read_text())
        new_stats = json.loads(json.dumps(stats, sort_keys=True))
        if old_stats != new_stats and tolerance == 0.0:
            print(f"{path.name}: statistics differ")
            failures += 1
        print(f"checked {path.name}: {len(arrays)} arrays, max difference {worst:.3g}")
    print("no differences" if failures == 0 else f"{failures} difference(s)")
    return 1 if failures else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("action", choices=["record", "check"])
    parser.add_argument("folder", type=Path)
    parser.add_argument("--tolerance", type=float, default=0.0)
    args = parser.parse_args()
    if args.action == "record":
        record(args.folder)
        return 0
    return check(args.folder, args.tolerance)


if __name__ == "__main__":
    sys.exit(main())
