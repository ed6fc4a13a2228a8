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
from envmap import _core, builtin_comparisons, builtin_scenes, environments
from envmap.render import AOVS, MODES
from envmap.scene_io import SceneFile, load_scene, make_environment, save_scene

ROOT = Path(__file__).resolve().parents[2]
# Every scene file of examples/ (sweep_*.json are sweep files, docs/sweep.md, not scenes).
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.json") if not p.name.startswith("sweep_"))
SCHEMA = json.loads((ROOT / "docs" / "scene.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def small(description: dict[str, Any], size: int = 24) -> dict[str, Any]:
    """The description at a small image and environment size, for fast renders."""
    d = copy.deepcopy(description)
    d["camera"]["width"] = d["camera"]["height"] = size
    d["environment"]["width"] = 64
    return d


def render_text(text: str, base_dir: Path | str = ".") -> np.ndarray:
    scene, camera, options = load_scene(json.loads(text), name="test.json", base_dir=base_dir)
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
    assert {p.stem for p in EXAMPLES} >= set(builtin_scenes.NAMES)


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


@pytest.mark.parametrize("name", builtin_scenes.NAMES)
def test_example_file_is_the_built_in_scene(name: str) -> None:
    document = json.loads((ROOT / "examples" / f"{name}.json").read_text())
    document.pop("$schema")
    assert document == builtin_scenes.scene_description(name)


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
    "negative absorption": ("objects/0/material/absorption", [0.1, -1, 0]),
    "absorption of 2 numbers": ("objects/0/material/absorption", [0.1, 0]),
    "probe without at": ("probe", {"size": 8}),
    "probe unknown field": ("probe", {"at": [0, 0, 0], "sise": 8}),
    "probe size 0": ("probe", {"at": [0, 0, 0], "size": 0}),
    "probe unknown parallax": ("probe", {"at": [0, 0, 0], "parallax": "cube"}),
    "probe box without proxy": ("probe", {"at": [0, 0, 0], "parallax": "box"}),
    "probe proxy without parallax": (
        "probe",
        {"at": [0, 0, 0], "proxy": {"box": [[0] * 3, [1] * 3]}},
    ),
    "probe proxy of the other kind": (
        "probe",
        {"at": [0, 0, 0], "parallax": "sphere", "proxy": {"box": [[0] * 3, [1] * 3]}},
    ),
    "probe sphere radius 0": (
        "probe",
        {
            "at": [0, 0, 0],
            "parallax": "sphere",
            "proxy": {"sphere": {"center": [0] * 3, "radius": 0}},
        },
    ),
    "probe max_depth 65": ("probe", {"at": [0, 0, 0], "max_depth": 65}),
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
    "glass absorption": ("objects/0/material/absorption", [0.5, 0, 2]),
    "a probe with defaults": ("probe", {"at": [0, 0, 0], "size": 2}),
    "a sphere-proxy probe": (
        "probe",
        {
            "at": [0, 1, 0],
            "size": 2,
            "parallax": "sphere",
            "proxy": {"sphere": {"center": [0, 0, 0], "radius": 5}},
            "exclude_objects": False,
            "max_depth": 2,
            "filter": "nearest",
            "spp": 2,
        },
    ),
}


@pytest.fixture(autouse=True)
def probe_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Declared probes are cached in the test's own folder, never in the user's cache."""
    folder = tmp_path / "probe-cache"
    monkeypatch.setenv("ENVMAP_CACHE_DIR", str(folder))
    return folder


@pytest.mark.parametrize("case", REFUSED, ids=list(REFUSED))
def test_schema_and_parser_both_refuse(case: str) -> None:
    document = mutated(*REFUSED[case])
    assert not VALIDATOR.is_valid(document), f"the schema accepts {case}"
    with pytest.raises(envmap.InvalidInputError, match=r"^test\.json: /"):
        load_scene(document, name="test.json")


@pytest.mark.parametrize("case", ACCEPTED, ids=list(ACCEPTED))
def test_schema_and_parser_both_accept(case: str) -> None:
    document = mutated(*ACCEPTED[case])
    errors = [e.message for e in VALIDATOR.iter_errors(document)]
    assert not errors, errors
    load_scene(document, name="test.json")


def test_schema_lists_every_mode_and_aov_of_the_core() -> None:
    render = SCHEMA["$defs"]["render"]["properties"]
    assert tuple(render["aovs"]["items"]["enum"]) == AOVS
    assert set(render["mode"]["enum"]) >= set(MODES)
    for mode in render["mode"]["enum"]:
        load_scene(mutated("render", {"mode": mode}), name="test.json")


# ---- messages ----


def test_error_names_file_pointer_and_nearest_field(tmp_path: Path) -> None:
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(mutated("objects/0/raduis", 1)))
    with pytest.raises(envmap.InvalidInputError) as info:
        load_scene(path)
    message = str(info.value)
    assert message.startswith(
        f'{path}: /objects/0/raduis: unknown field "raduis" (did you mean "radius"?)'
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


@pytest.mark.parametrize("name", builtin_scenes.NAMES)
def test_round_trip_is_canonical_and_renders_identically(name: str, tmp_path: Path) -> None:
    original = json.dumps(small(builtin_scenes.scene_description(name)))
    scene, camera, options = load_scene(json.loads(original), name="original.json")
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
    expected = envmap.render(scene, camera, filter="nearest").image
    assert np.array_equal(envmap.render(loaded, loaded_camera, **options).image, expected)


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


def test_load_scene_returns_a_three_tuple_with_the_probe_beside() -> None:
    loaded = load_scene(ROOT / "examples" / "glass_sphere.json")
    scene, camera, options = loaded
    assert isinstance(loaded, SceneFile) and len(loaded) == 3
    assert (loaded.scene, loaded.camera, loaded.options) == (scene, camera, options)
    assert isinstance(scene, envmap.Scene) and options["mode"] == "envmap"
    assert loaded.probe is None and loaded._replace(options={}).probe is None
    declared = load_scene(probe_document(), name="t.json")
    assert declared.probe is not None and len(declared) == 3
    assert declared.probe.probe.declaration == declared.probe.declaration


def test_load_scene_of_a_dict_resolves_paths_against_base_dir(tmp_path: Path) -> None:
    envmap.imwrite(tmp_path / "sky.exr", environments.sky(32))
    document = mutated("environment", {"file": "sky.exr"})
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(document))
    from_dict = load_scene(document, base_dir=tmp_path)
    from_file = load_scene(path)
    expected = envmap.render(from_file.scene, from_file.camera, **from_file.options)
    assert np.array_equal(envmap.render(*from_dict[:2], **from_dict.options), expected)
    with pytest.raises(envmap.EnvmapFileNotFoundError, match=r"^<dict>: /environment/file"):
        load_scene(document)  # relative to the working directory
    with pytest.raises(envmap.InvalidInputError, match="base_dir= and name= go with a dict"):
        load_scene(path, base_dir=tmp_path)


def test_the_documented_example_validates_and_loads() -> None:
    text = (ROOT / "docs" / "scene-format.md").read_text()
    example = json.loads(text.split("```json\n", 1)[1].split("```", 1)[0])
    assert VALIDATOR.is_valid(example)
    scene, _, options = load_scene(example, name="scene-format.md")
    assert len(scene) == 2 and options["spp"] == 4


# ---- glass absorption ----


def test_glass_absorption_is_read_and_written_back(tmp_path: Path) -> None:
    scene, camera, options = load_scene(
        mutated("objects/0/material/absorption", [0.25, 0.5, 2.0]), name="test.json"
    )
    assert tuple(scene.material(0).absorption) == (0.25, 0.5, 2.0)
    path = tmp_path / "saved.json"
    save_scene(path, scene, camera, **options)
    assert json.loads(path.read_text())["objects"][0]["material"]["absorption"] == [0.25, 0.5, 2.0]
    assert tuple(load_scene(path)[0].material(0).absorption) == (0.25, 0.5, 2.0)


# ---- declared probes ----

PROBE = {"at": [0.5, 0.0, 0.0], "size": 8, "parallax": "box", "proxy": {"box": [[-2] * 3, [2] * 3]}}


def probe_document(**changes: Any) -> dict[str, Any]:
    """A mirror sphere in an open room (emissive floor, back and right walls; sky elsewhere),
    with a probe; ``changes`` replace top-level entries, ``probe_<field>`` probe fields,
    ``room_color`` the floor's colour."""
    room_color = changes.pop("room_color", [0.9, 0.3, 0.1])
    wall = {"type": "box", "role": "environment"}
    document = {
        "camera": {"eye": [0, 0.5, 1.8], "target": [0, 0, 0], "width": 16, "height": 16},
        "environment": {"builtin": "sky", "width": 32},
        "objects": [
            {"type": "sphere", "radius": 0.5, "material": {"type": "mirror"}},
            {**wall, "min": [-2, -2.1, -2], "max": [2, -2, 2],
             "material": {"type": "emissive", "color": room_color}},
            {**wall, "min": [-2, -2, -2.1], "max": [2, 2, -2],
             "material": {"type": "emissive", "color": [0.1, 0.2, 0.8]}},
            {**wall, "min": [2, -2, -2], "max": [2.1, 2, 2],
             "material": {"type": "emissive", "color": [0.2, 0.8, 0.2]}},
        ],
        "probe": dict(PROBE),
    }  # fmt: skip
    for key, value in changes.items():
        if key.startswith("probe_"):
            document["probe"][key[len("probe_") :]] = value
        else:
            document[key] = value
    return document


def test_a_declared_probe_equals_a_direct_capture_and_is_cached(probe_cache: Path) -> None:
    document = probe_document()
    first = load_scene(document, name="test.json")
    assert first.probe is not None and not first.probe.from_cache
    assert first.probe.cache_file == str(probe_cache / f"{first.probe.hash}.exr")
    direct = envmap.capture(first.scene, PROBE["at"], PROBE["size"])
    loaded = first.probe.probe
    assert np.array_equal(loaded.map.data, direct.data)  # bit-exact
    assert (loaded.at, loaded.parallax) == (tuple(PROBE["at"]), "box")
    assert loaded.proxy == ((-2.0, -2.0, -2.0), (2.0, 2.0, 2.0))
    # The cache file holds the strip +X -X +Y -Y +Z -Z, as the independent OpenImageIO reads it.
    import OpenImageIO as oiio

    strip = oiio.ImageBuf(first.probe.cache_file).get_pixels(oiio.FLOAT)
    assert np.array_equal(strip, np.concatenate(list(direct.data), axis=1))

    second = load_scene(document, name="test.json")
    assert second.probe is not None and second.probe.from_cache
    assert second.probe.hash == first.probe.hash
    assert np.array_equal(second.probe.probe.map.data, direct.data)


def test_the_cache_file_is_what_a_second_load_reads(probe_cache: Path) -> None:
    document = probe_document()
    cache_file = Path(load_scene(document, name="test.json").probe.cache_file)
    envmap.imwrite(cache_file, np.full((8, 48, 3), 0.5, np.float32))
    planted = load_scene(document, name="test.json").probe
    assert planted.from_cache and np.all(planted.probe.map.data == 0.5)


@pytest.mark.parametrize(
    "corrupt",
    [b"not an exr", b""],
    ids=["garbage", "empty"],
)
def test_a_corrupt_cache_file_is_recaptured(corrupt: bytes) -> None:
    document = probe_document()
    first = load_scene(document, name="test.json").probe
    Path(first.cache_file).write_bytes(corrupt)
    again = load_scene(document, name="test.json").probe
    assert not again.from_cache
    assert np.array_equal(again.probe.map.data, first.probe.map.data)
    assert load_scene(document, name="test.json").probe.from_cache  # rewritten whole


def test_a_cache_file_of_the_wrong_size_is_recaptured() -> None:
    document = probe_document()
    first = load_scene(document, name="test.json").probe
    envmap.imwrite(first.cache_file, np.zeros((4, 24, 3), np.float32))
    again = load_scene(document, name="test.json").probe
    assert not again.from_cache and np.array_equal(again.probe.map.data, first.probe.map.data)


def _hash(**changes: Any) -> str:
    return load_scene(probe_document(**changes), name="test.json").probe.hash


def test_the_hash_follows_what_the_capture_sees() -> None:
    base = _hash()
    moved_sphere = probe_document()
    moved_sphere["objects"][0]["radius"] = 0.25
    seen = probe_document(probe_exclude_objects=False)
    seen_moved = copy.deepcopy(seen)
    seen_moved["objects"][0]["radius"] = 0.25
    changed = {
        "room colour": _hash(room_color=[0.9, 0.3, 0.2]),
        "room geometry deleted": _hash(objects=probe_document()["objects"][:3]),
        "environment": _hash(environment={"builtin": "axes", "width": 32}),
        "environment width": _hash(environment={"builtin": "sky", "width": 34}),
        "light": _hash(light={"position": [1, 2, 3]}),
        "capture point": _hash(probe_at=[0.5, 0.0, 0.25]),
        "size": _hash(probe_size=4),
        "max_depth": _hash(probe_max_depth=3),
        "filter": _hash(probe_filter="nearest"),
        "spp": _hash(probe_spp=2),
        "exclude_objects": _hash(probe_exclude_objects=False),
    }
    assert all(h != base for h in changed.values()), changed
    assert len(set(changed.values())) == len(changed)
    h = lambda d: load_scene(d, name="test.json").probe.hash  # noqa: E731
    # Not seen by the capture: the studied objects (exclude_objects), the camera, the parallax.
    assert h(moved_sphere) == base
    assert _hash(camera={"eye": [0, 1, 1.8], "target": [0, 0, 0], "width": 8}) == base
    none = probe_document()
    none["probe"] = {"at": PROBE["at"], "size": PROBE["size"]}
    assert h(none) == base
    assert h(seen_moved) != h(seen)


def test_the_probe_is_in_the_options_in_envmap_mode_only() -> None:
    for mode in ("envmap", "raytrace", "fixed-function"):
        loaded = load_scene(probe_document(render={"mode": mode}), name="t.json")
        assert loaded.probe is not None
        assert ("probe" in loaded.options) == (mode == "envmap")
        result = envmap.render(loaded.scene, loaded.camera, **loaded.options)
        assert result.image.shape == (16, 16, 3)
    scene, camera, options = load_scene(probe_document(), name="t.json")
    with_probe = envmap.render(scene, camera, **options).image
    assert np.array_equal(with_probe, envmap.render(scene, camera, probe=options["probe"]).image)
    assert not np.array_equal(with_probe, envmap.render(scene, camera).image)


def test_saving_writes_the_declaration_back(tmp_path: Path) -> None:
    loaded = load_scene(probe_document(), name="t.json")
    first, second = tmp_path / "first.json", tmp_path / "second.json"
    save_scene(first, loaded.scene, loaded.camera, **loaded.options)
    written = json.loads(first.read_text())["probe"]
    assert (
        written
        == loaded.probe.declaration
        == {
            **PROBE,
            "at": [0.5, 0.0, 0.0],
            "proxy": {"box": [[-2.0] * 3, [2.0] * 3]},
            "exclude_objects": True,
            "max_depth": 8,
            "filter": "bilinear",
            "spp": 1,
        }
    )
    again = load_scene(first)
    assert again.probe.from_cache and again.probe.declaration == written
    save_scene(second, again.scene, again.camera, **again.options)
    assert first.read_text() == second.read_text()
    # In another mode the probe is not in the options; the DeclaredProbe saves it.
    raytrace = {**loaded.options, "mode": "raytrace"}
    del raytrace["probe"]
    save_scene(first, loaded.scene, loaded.camera, probe=loaded.probe, **raytrace)
    assert json.loads(first.read_text())["probe"] == written
    # A probe made in Python has no declaration to write.
    with pytest.raises(envmap.InvalidInputError, match="declared by a scene file"):
        save_scene(
            first,
            loaded.scene,
            loaded.camera,
            probe=envmap.Probe(loaded.probe.probe.map, (0, 0, 0)),
        )


@pytest.mark.parametrize(
    ("probe", "message"),
    [
        (
            {**PROBE, "proxy": {"box": [[1] * 3, [-1] * 3]}},
            r"/probe/proxy/box/1: expected a corner",
        ),
        ({"at": [0, 0, 0], "parallax": "bx"}, r'/probe/parallax: .*did you mean "box"'),
        ({"at": [0, 0, 0], "parallax": "box"}, r"/probe: missing required field \"proxy\""),
        ({"at": [0, 0, 0], "size": 9000}, r"/probe/size: expected an integer in \[1, 8192\]"),
        ({"at": [0, "x", 0]}, r"/probe/at/1: expected a finite number"),
        (
            {**PROBE, "proxy": {"sphere": {"center": [0] * 3, "radius": 1}}},
            r"/probe/proxy/sphere: unknown",
        ),
    ],
)
def test_bad_probe_fields_name_their_path(probe: dict[str, Any], message: str) -> None:
    with pytest.raises(envmap.InvalidInputError, match=r"^test\.json: " + message):
        load_scene({**BASE, "probe": probe}, name="test.json")


# ---- the comparison scenes as examples ----

COMPARE_EXAMPLES = {
    name: ROOT / "examples" / f"compare_{name}.json" for name in builtin_comparisons.NAMES
}
ROOM_CENTRE = [
    (lo + hi) / 2 for lo, hi in zip(builtin_comparisons.ROOM_MIN, builtin_comparisons.ROOM_MAX)
]


@pytest.mark.parametrize("name", builtin_comparisons.NAMES)
def test_compare_example_is_the_comparison_scene(name: str) -> None:
    document = json.loads(COMPARE_EXAMPLES[name].read_text())
    document.pop("$schema")
    probe = document.pop("probe", None)
    assert document == builtin_comparisons.scene_description(name)
    if name.startswith("room_probe"):  # the probe builtin_comparisons.build captures
        box = name.endswith("_box")
        assert probe == {
            "at": ROOM_CENTRE,
            "size": 128,
            "parallax": "box" if box else "none",
            **(
                {
                    "proxy": {
                        "box": [
                            list(builtin_comparisons.ROOM_MIN),
                            list(builtin_comparisons.ROOM_MAX),
                        ]
                    }
                }
                if box
                else {}
            ),
        }
    else:
        assert probe is None


def test_the_room_example_probe_is_the_demo_capture() -> None:
    loaded = load_scene(COMPARE_EXAMPLES["room_probe_box"])
    *_, demo_probe = builtin_comparisons.build("room_probe_box")
    assert np.array_equal(loaded.probe.probe.map.data, demo_probe.map.data)
    assert (loaded.probe.probe.parallax, loaded.probe.probe.proxy) == ("box", demo_probe.proxy)


def _room_comparison(probe: envmap.Probe | None, size: int = 96) -> Any:
    loaded = load_scene(COMPARE_EXAMPLES["room_probe_box"])
    c = loaded.camera
    camera = envmap.Camera.look_at(c.eye, c.target, c.up, c.fov_y, size, size)
    options = {k: loaded.options[k] for k in ("filter", "spp", "max_depth")}
    return envmap.compare(loaded.scene, camera, probe=probe or loaded.probe.probe, **options)


def test_box_parallax_of_the_room_example_cuts_parallax_error_tenfold() -> None:
    declared = load_scene(COMPARE_EXAMPLES["room_probe_box"]).probe.probe
    box = _room_comparison(declared).stats["PARALLAX"]
    plain = _room_comparison(envmap.Probe(declared.map, declared.at)).stats["PARALLAX"]
    assert box["fraction"] >= 0.5 and plain["fraction"] >= 0.5, (box, plain)
    assert box["mean_error"] * 10 <= plain["mean_error"], (box, plain)


def test_envmap_compare_runs_the_room_example_with_its_probe(tmp_path: Path) -> None:
    from envmap.cli import main

    example = str(COMPARE_EXAMPLES["room_probe_box"])
    assert (
        main(["compare", example, "-o", str(tmp_path / "out"), "--width", "48", "--height", "48"])
        == 0
    )
    written = json.loads((tmp_path / "out" / "stats.json").read_text())["stats"]
    assert written == _room_comparison(None, 48).stats
    assert {p.name for p in (tmp_path / "out").iterdir()} >= {
        "envmap.exr",
        "stats.json",
        "report.png",
    }


def test_front_ends_overriding_the_mode_to_envmap_read_the_declared_probe(tmp_path: Path) -> None:
    import os
    import shutil
    import subprocess
    import sys

    from envmap.cli import main

    dev = os.environ.get("ENVMAP_DEV_BUILD")
    binaries = [Path(dev) / "envmap-render"] if dev else []
    binaries.append(Path(sys.executable).parent / "envmap-render")
    binary = next((str(b) for b in binaries if b.is_file()), shutil.which("envmap-render"))
    assert binary, f"envmap-render not found at {binaries} or on PATH"

    example = str(COMPARE_EXAMPLES["room_probe_box"])  # mode raytrace in the file
    loaded = load_scene(example)
    c = loaded.camera
    camera = envmap.Camera.look_at(c.eye, c.target, c.up, c.fov_y, 40, 32)
    expected = envmap.render(loaded.scene, camera, probe=loaded.probe.probe).image
    assert not np.array_equal(expected, envmap.render(loaded.scene, camera).image)
    size = ["--mode", "envmap", "--width", "40", "--height", "32"]
    assert main(["render", example, "-o", str(tmp_path / "py.exr"), *size]) == 0
    subprocess.run([binary, "-q", example, "-o", str(tmp_path / "cpp.exr"), *size], check=True)
    for name in ("py.exr", "cpp.exr"):
        assert np.array_equal(envmap.imread(tmp_path / name), expected), name
