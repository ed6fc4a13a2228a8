"""Scene files from Python: the schema against the parser, examples, round trips, errors, and the
C++ built-in environments against python/envmap/environments.py.

The schema (docs/scene.schema.json) is checked by the independent ``jsonschema`` validator; the
parser is the C++ core. Every example must pass both, and each mutation below must be refused by
both, so the schema and the parser cannot drift apart silently.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import envmap
import jsonschema
import numpy as np
import pytest
from envmap import _core, environments, scenes
from envmap.render import AOVS, MODES
from envmap.scene_io import load_scene, make_environment, parse_scene, save_scene

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.json"))
SCHEMA = json.loads((ROOT / "docs" / "scene.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def small(description: dict[str, Any], size: int = 24) -> dict[str, Any]:
    """The description at a small image and environment size, for fast renders."""
    d = copy.deepcopy(description)
    d["camera"]["width"] = d["camera"]["height"] = size
    d["environment"]["width"] = 64
    return d


def render_text(text: str, base_dir: Path | str = ".") -> np.ndarray:
    scene, camera, options = parse_scene(text, "test.json", base_dir)
    options["aovs"] = []
    return np.asarray(envmap.render(scene, camera, **options))


# ---- the C++ built-in environments equal the Python ones ----


@pytest.mark.parametrize("name", ["sky", "axes"])
@pytest.mark.parametrize("width", [2, 8, 100, 512])
def test_builtin_environments_match_python(name: str, width: int) -> None:
    # Both evaluate the same double-precision formulas and round to float32 once; 1e-5 allows
    # for a last-bit difference in a libm function; a changed formula differs by far more.
    cpp = _core.builtin_environment(name, width)
    py = getattr(environments, name)(width)
    assert cpp.shape == py.shape == (width // 2, width, 3)
    diff = np.abs(cpp.astype(np.float64) - py)
    worst = np.unravel_index(np.argmax(diff), diff.shape)
    assert diff.max() <= 1e-5, f"texel {worst}: C++ {cpp[worst]} vs Python {py[worst]}"


# ---- examples: schema, core, and the built-in scenes they are ----


def test_there_are_examples() -> None:
    assert {p.stem for p in EXAMPLES} >= set(scenes.NAMES)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_validates_against_the_schema_and_loads(path: Path) -> None:
    document = json.loads(path.read_text())
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in VALIDATOR.iter_errors(document)]
    assert not errors, errors
    scene, camera, options = load_scene(path)
    assert len(scene) == len(document["objects"])
    assert (camera.width, camera.height) == (
        document["camera"]["width"],
        document["camera"]["height"],
    )
    assert options["mode"] == document["render"]["mode"]


@pytest.mark.parametrize("name", scenes.NAMES)
def test_example_file_is_the_built_in_scene(name: str) -> None:
    document = json.loads((ROOT / "examples" / f"{name}.json").read_text())
    document.pop("$schema")
    assert document == scenes.scene_description(name)


# ---- the schema and the parser accept and refuse the same documents ----

BASE: dict[str, Any] = {
    "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "width": 16, "height": 12},
    "environment": {"builtin": "axes", "width": 16},
    "objects": [{"type": "sphere", "radius": 1, "material": {"type": "glass", "ior": 1.5}}],
}


def mutated(path: str, value: Any) -> dict[str, Any]:
    """BASE with the value at the slash-separated path replaced (or added); value DELETE removes."""
    document = copy.deepcopy(BASE)
    *parents, last = path.split("/")
    node: Any = document
    for key in parents:
        node = node[int(key)] if isinstance(node, list) else node[key]
    if value is DELETE:
        del node[last]
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return document


DELETE = object()

REFUSED = {
    "unknown top-level field": ("objets", []),
    "unknown object field": ("objects/0/raduis", 1),
    "negative radius": ("objects/0/radius", -1),
    "ior as a string": ("objects/0/material/ior", "glass"),
    "zero ior": ("objects/0/material/ior", 0),
    "unknown material": ("objects/0/material/type", "chrome"),
    "missing material": ("objects/0/material", DELETE),
    "missing camera": ("camera", DELETE),
    "fov of 180": ("camera/fov_y", 180),
    "fractional width": ("camera/width", 16.5),
    "two-component eye": ("camera/eye", [0, 4]),
    "odd builtin width": ("environment/width", 15),
    "unknown builtin": ("environment/builtin", "forest"),
    "builtin and file": ("environment/file", "x.exr"),
    "texture layout cube": (
        "objects/0/material",
        {"type": "phong", "texture": {"builtin": "sky", "layout": "cube"}},
    ),
    "glass with a colour": ("objects/0/material/color", [1, 1, 1]),
    "two-key transform step": (
        "objects/0/transform",
        [{"translate": [0, 0, 0], "scale": [1, 1, 1]}],
    ),
    "rotate with 3 numbers": ("objects/0/transform", [{"rotate": [90, 0, 1]}]),
    "projective matrix": ("objects/0/transform", [{"matrix": [1, 0, 0, 0] * 3 + [0, 0, 1, 1]}]),
    "unknown mode": ("render", {"mode": "pathtrace"}),
    "spp 0": ("render", {"spp": 0}),
    "unknown aov": ("render", {"aovs": ["albedo"]}),
    "teapot level 0": ("objects/0", {"type": "teapot", "level": 0, "material": {"type": "mirror"}}),
}

ACCEPTED = {
    "the base": ("camera/up", [0, 1, 0]),
    "integral float width": ("camera/width", 16.0),
    "max_depth reserved": ("render", {"max_depth": 4, "aovs": ["depth", "uv"]}),
    "a box in the room": (
        "objects/0",
        {
            "type": "box",
            "min": [-1, -1, -1],
            "max": [1, 1, 1],
            "material": {"type": "diffuse"},
            "role": "environment",
        },
    ),
    "an inline mesh": (
        "objects/0",
        {
            "type": "mesh",
            "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
            "indices": [[0, 1, 2]],
            "uvs": [[0, 0], [1, 0], [0, 1]],
            "material": {"type": "emissive"},
        },
    ),
    "all transform steps": (
        "objects/0/transform",
        [
            {"translate": [1, 0, 0]},
            {"rotate": [30, 0, 1, 0]},
            {"scale": [2, 2, 2]},
            {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]},
        ],
    ),
    "a cube-map builtin": ("environment", {"builtin": "sky", "width": 16, "layout": "cube"}),
}


@pytest.mark.parametrize("case", REFUSED, ids=list(REFUSED))
def test_schema_and_parser_both_refuse(case: str) -> None:
    document = mutated(*REFUSED[case])
    assert not VALIDATOR.is_valid(document), f"the schema accepts {case}"
    with pytest.raises(envmap.InvalidInputError, match=r"^test\.json: /"):
        parse_scene(json.dumps(document), "test.json")


@pytest.mark.parametrize("case", ACCEPTED, ids=list(ACCEPTED))
def test_schema_and_parser_both_accept(case: str) -> None:
    document = mutated(*ACCEPTED[case])
    errors = [e.message for e in VALIDATOR.iter_errors(document)]
    assert not errors, errors
    parse_scene(json.dumps(document), "test.json")


def test_schema_lists_every_mode_and_aov_of_the_core() -> None:
    render = SCHEMA["$defs"]["render"]["properties"]
    assert tuple(render["aovs"]["items"]["enum"]) == AOVS
    assert set(render["mode"]["enum"]) >= set(MODES)
    for mode in render["mode"]["enum"]:
        parse_scene(json.dumps(mutated("render", {"mode": mode})), "test.json")


# ---- messages ----


def test_error_names_file_pointer_and_nearest_field(tmp_path: Path) -> None:
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(mutated("objects/0/raduis", 1)))
    with pytest.raises(envmap.InvalidInputError) as info:
        load_scene(path)
    message = str(info.value)
    assert message.startswith(
        f"{path}: /objects/0/raduis: unknown field \"raduis\" (did you mean 'radius'?)"
    )


def test_missing_environment_file_is_file_not_found(tmp_path: Path) -> None:
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(mutated("environment", {"file": "maps/missing.exr"})))
    with pytest.raises(
        envmap.EnvmapFileNotFoundError, match=r"/environment/file: file not found: .*missing\.exr"
    ):
        load_scene(path)


def test_invalid_json_is_an_io_error(tmp_path: Path) -> None:
    path = tmp_path / "broken.json"
    path.write_text('{"camera": [1, 2,,]}')
    with pytest.raises(
        envmap.EnvmapIOError, match=r"broken\.json: not valid JSON: parse error at line 1"
    ):
        load_scene(path)


# ---- round trips ----


@pytest.mark.parametrize("name", scenes.NAMES)
def test_round_trip_is_canonical_and_renders_identically(name: str, tmp_path: Path) -> None:
    original = json.dumps(small(scenes.scene_description(name)))
    scene, camera, options = parse_scene(original, "original.json")
    first, second = tmp_path / "first.json", tmp_path / "second.json"
    save_scene(first, scene, camera, **options)
    save_scene(second, *load_scene(first)[:2], **load_scene(first)[2])
    assert first.read_text() == second.read_text()
    assert np.array_equal(render_text(original), render_text(first.read_text(), tmp_path))


def test_environment_file_paths_are_written_relative_to_the_scene(tmp_path: Path) -> None:
    maps = tmp_path / "maps"
    maps.mkdir()
    envmap.imwrite(maps / "sky.exr", environments.sky(32))
    source = tmp_path / "scene.json"
    source.write_text(json.dumps(mutated("environment", {"file": "maps/sky.exr"})))
    out = tmp_path / "out" / "saved.json"
    out.parent.mkdir()
    save_scene(out, *load_scene(source)[:2])
    saved = json.loads(out.read_text())
    assert saved["environment"] == {"file": "../maps/sky.exr", "layout": "auto", "mirror": False}
    assert np.array_equal(
        render_text(source.read_text(), tmp_path), render_text(out.read_text(), out.parent)
    )


def test_a_numpy_environment_is_saved_beside_the_scene(tmp_path: Path) -> None:
    image = environments.axes(32)
    scene = envmap.Scene(envmap.LatLongMap(image))
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    camera = envmap.Camera.look_at((0, 0, 3), (0, 0, 0), (0, 1, 0), 40.0, 20, 16)
    path = tmp_path / "scene.json"
    save_scene(path, scene, camera, filter="nearest")
    assert json.loads(path.read_text())["environment"]["file"] == "scene.environment.exr"
    assert np.array_equal(envmap.imread(tmp_path / "scene.environment.exr"), image)
    loaded, loaded_camera, options = load_scene(path)
    assert options["filter"] == "nearest"
    expected = envmap.render(scene, camera, filter="nearest")
    assert np.array_equal(envmap.render(loaded, loaded_camera, **options), expected)


def test_make_environment_is_written_by_reference(tmp_path: Path) -> None:
    scene = envmap.Scene(make_environment("sky", width=64, layout="cube"))
    scene.add_torus(1.0, 0.3, envmap.Mirror())
    path = tmp_path / "scene.json"
    save_scene(path, scene, envmap.Camera.look_at((0, 1, 4), (0, 0, 0)))
    assert json.loads(path.read_text())["environment"] == {
        "builtin": "sky",
        "width": 64,
        "layout": "cube",
    }
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.json"]


def test_scene_load_and_save_methods(tmp_path: Path) -> None:
    scene, camera, options = envmap.Scene.load(ROOT / "examples" / "glass_sphere.json")
    assert isinstance(scene, envmap.Scene) and options["mode"] == "envmap"
    path = tmp_path / "copy.json"
    scene.save(path, camera, **options)
    again = envmap.Scene.load(path)
    assert again[2] == options
    assert json.loads(path.read_text())["objects"][0]["material"] == {
        "type": "glass",
        "ior": 1.5,
        "tint": [1.0, 1.0, 1.0],
    }


def test_the_documented_example_validates_and_loads() -> None:
    text = (ROOT / "docs" / "scene-format.md").read_text()
    example = json.loads(text.split("```json\n", 1)[1].split("```", 1)[0])
    assert VALIDATOR.is_valid(example)
    scene, _, options = parse_scene(json.dumps(example), "scene-format.md")
    assert len(scene) == 2 and options["spp"] == 4
