"""Fuzzing the image loaders and the scene-file parser with hypothesis.

Small valid files (one per image format, and scene JSON) are mutated — bytes flipped, inserted,
deleted, the file truncated — and fed to ``imread``, ``load_envmap`` and ``load_scene``; scene
JSON is also mutated as a tree (a node replaced by an arbitrary JSON value). The only
acceptable outcomes are success or an :class:`envmap.EnvmapError`; anything else (another
exception type, a crash of the process, which ends the test run) is a bug. Inputs that once
failed live in tests/data/fuzz_regressions/ and are replayed by the last test.

Budget: hypothesis is derandomized (a fixed seed, no example database) with ``max_examples`` =
``EXAMPLES`` per test (ENVMAP_FUZZ_EXAMPLES overrides it for a longer local run), no deadline;
each test takes a few seconds (under 20 s with the sanitizers). Run with ``-s`` to see the
summary line of each test: inputs executed, accepted, refused and by which error type.
"""

from __future__ import annotations

import collections
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import envmap
import numpy as np
import pytest
from envmap.errors import EnvmapError
from envmap.scene_io import load_scene
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]
REGRESSIONS = ROOT / "tests" / "data" / "fuzz_regressions"
FORMATS = ("exr", "hdr", "png", "jpg", "tif", "bmp")
EXAMPLES = int(os.environ.get("ENVMAP_FUZZ_EXAMPLES", "200"))

FUZZ = settings(
    max_examples=EXAMPLES,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

SCENE = {
    "camera": {"eye": [0, 1, 5], "target": [0, 0, 0], "fov_y": 40, "width": 8, "height": 8},
    "environment": {"file": "env.exr", "layout": "auto"},
    "light": {"position": [5, 5, 5]},
    "objects": [
        {
            "type": "sphere",
            "center": [0, 0, 0],
            "radius": 1,
            "material": {"type": "glass", "ior": 1.5},
        },
        {
            "type": "mesh",
            "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
            "indices": [[0, 1, 2]],
            "material": {"type": "phong", "color": [0.5, 0.5, 0.5], "texture": {"file": "env.exr"}},
            "transform": [{"rotate": [30, 0, 1, 0]}, {"scale": [2, 2, 2]}],
        },
    ],
    "render": {"mode": "raytrace", "spp": 2, "aovs": ["depth"]},
}


def _seed_image() -> np.ndarray:
    y, x = np.mgrid[0:8, 0:16]
    return np.stack([x / 16.0, y / 8.0, (x + y) / 24.0], axis=-1).astype(np.float32)


@pytest.fixture(autouse=True)
def _small_budget(monkeypatch: pytest.MonkeyPatch) -> None:
    """A mutated header can claim a huge image: the budget refuses it instead of allocating."""
    monkeypatch.setenv("ENVMAP_MEMORY_BUDGET", "64M")


@pytest.fixture(scope="module")
def seeds(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    """The valid files mutated: a 16 x 8 RGB image in each format, and the scene above."""
    folder = tmp_path_factory.mktemp("seeds")
    out = {}
    for ext in FORMATS:
        envmap.imwrite(folder / f"seed.{ext}", _seed_image())
        out[ext] = (folder / f"seed.{ext}").read_bytes()
    out["json"] = json.dumps(SCENE, indent=1).encode()
    return out


# A mutation: (kind, where in the file as a fraction of its length, a byte, a length).
MUTATION = st.tuples(
    st.sampled_from(("flip", "set", "insert", "delete", "truncate")),
    st.floats(0.0, 1.0),
    st.integers(0, 255),
    st.integers(1, 16),
)


def mutate(data: bytes, mutations: list[tuple[str, float, int, int]]) -> bytes:
    """Applies each mutation in turn; positions are fractions so they suit any file size."""
    b = bytearray(data)
    for kind, where, byte, length in mutations:
        at = min(int(where * len(b)), max(len(b) - 1, 0))
        if kind == "truncate":
            del b[at:]
        elif not b:
            b.append(byte)
        elif kind == "flip":
            b[at] ^= 1 << (byte % 8)
        elif kind == "set":
            b[at] = byte
        elif kind == "insert":
            b[at:at] = bytes([byte]) * length
        else:
            del b[at : at + length]
    return bytes(b)


class Outcomes:
    """Counts what the inputs did; prints one summary line."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.counts: collections.Counter[str] = collections.Counter()

    def run(self, call: Callable[[], Any]) -> None:
        try:
            call()
        except EnvmapError as exc:
            self.counts[type(exc).__name__] += 1
        else:
            self.counts["accepted"] += 1

    def report(self) -> str:
        total = sum(self.counts.values())
        detail = ", ".join(f"{k} {v}" for k, v in sorted(self.counts.items()))
        line = f"fuzz {self.name}: {total} inputs executed, 0 crashes ({detail})"
        print(line)
        return line


@pytest.mark.parametrize("ext", FORMATS)
def test_fuzz_image_loaders(ext: str, seeds: dict[str, bytes], tmp_path: Path) -> None:
    outcomes = Outcomes(f"imread+load_envmap .{ext}")
    path = tmp_path / f"fuzz.{ext}"

    @FUZZ
    @given(st.lists(MUTATION, min_size=1, max_size=4))
    def check(mutations: list[tuple[str, float, int, int]]) -> None:
        path.write_bytes(mutate(seeds[ext], mutations))
        outcomes.run(lambda: envmap.imread(path))
        outcomes.run(lambda: envmap.load_envmap(path))

    check()
    outcomes.report()
    # Most mutations of a 16 x 8 file must be refused; if none were, the loader is not being
    # reached (or checks nothing) and this test would be vacuous.
    assert outcomes.counts["accepted"] < sum(outcomes.counts.values())


def test_fuzz_scene_bytes(seeds: dict[str, bytes], tmp_path: Path) -> None:
    envmap.imwrite(tmp_path / "env.exr", _seed_image())
    outcomes = Outcomes("load_scene bytes")
    path = tmp_path / "fuzz.json"
    seed = seeds["json"]
    assert load_scene(_write(path, seed))  # the seed itself is valid

    @FUZZ
    @given(st.lists(MUTATION, min_size=1, max_size=4))
    def check(mutations: list[tuple[str, float, int, int]]) -> None:
        _write(path, mutate(seed, mutations))
        outcomes.run(lambda: load_scene(path))

    check()
    outcomes.report()
    assert outcomes.counts["accepted"] < sum(outcomes.counts.values())


JSON_VALUES = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**70), 2**70)
    | st.floats(allow_nan=False)
    | st.text(max_size=8),
    lambda children: (
        st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4)
    ),
    max_leaves=8,
)
FIELD_NAMES = st.sampled_from(
    ["type", "radius", "ior", "width", "height", "fov_y", "file", "layout", "builtin", "matrix",
     "vertices", "indices", "normals", "uvs", "spp", "aovs", "mode", "texture", "level", "rotate"]
)  # fmt: skip


def _nodes(doc: Any, path: tuple = ()) -> list[tuple]:
    """Paths to every node of a JSON document."""
    out = [path]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _nodes(v, (*path, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _nodes(v, (*path, i))
    return out


def test_fuzz_scene_tree(tmp_path: Path) -> None:
    envmap.imwrite(tmp_path / "env.exr", _seed_image())
    outcomes = Outcomes("load_scene tree")
    path = tmp_path / "fuzz.json"
    paths = _nodes(SCENE)

    @FUZZ
    @given(st.data())
    def check(data: st.DataObject) -> None:
        doc = json.loads(json.dumps(SCENE))
        for _ in range(data.draw(st.integers(1, 3))):
            where = data.draw(st.sampled_from(paths))
            value = data.draw(JSON_VALUES)
            doc = _replace(doc, where, value, data.draw(FIELD_NAMES))
        _write(path, json.dumps(doc).encode())
        outcomes.run(lambda: load_scene(path))

    check()
    outcomes.report()
    assert outcomes.counts["accepted"] < sum(outcomes.counts.values())


def _replace(doc: Any, where: tuple, value: Any, new_key: str) -> Any:
    """`doc` with the node at `where` replaced by `value`, or (for an object) a key `new_key`
    added holding it; paths that no longer exist after an earlier replacement are skipped."""
    if not where:
        return value if not isinstance(doc, dict) else {**doc, new_key: value}
    parent = doc
    for key in where[:-1]:
        try:
            parent = parent[key]
        except (KeyError, IndexError, TypeError):
            return doc
    try:
        parent[where[-1]] = value
    except (IndexError, TypeError):
        pass
    return doc


def _write(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path


@pytest.mark.parametrize("path", sorted(REGRESSIONS.iterdir()), ids=lambda p: p.name)
def test_fuzz_regressions(path: Path) -> None:
    """Every input that once broke a loader now loads or raises an envmap error (naming it)."""
    load = load_scene if path.suffix == ".json" else envmap.load_envmap
    try:
        load(path)
    except EnvmapError as exc:
        assert path.name in str(exc), str(exc)
