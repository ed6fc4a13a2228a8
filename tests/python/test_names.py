"""The name tables: every front end offers exactly the core's names, with one error style."""

from __future__ import annotations

import json
from pathlib import Path

import envmap
import pytest
from envmap import names
from envmap.errors import InvalidInputError
from envmap.render import AOVS, MODES

ROOT = Path(__file__).resolve().parents[2]


def test_every_kind_is_nonempty_and_distinct() -> None:
    assert {"filter", "mode", "aov", "label", "parallax", "file_layout", "tone_curve"} <= set(
        names.NAMES
    )
    for kind, values in names.NAMES.items():
        assert values and len(set(values)) == len(values), kind
        for value in values:
            assert names.check(kind, value) == value


def test_python_lists_are_the_core_tables() -> None:
    assert MODES == ("envmap", "fixed-function", "raytrace")
    assert AOVS == names.NAMES["aov"]
    assert envmap.probe.PARALLAX == ("none", "box", "sphere")
    assert [label.name.lower() for label in envmap.Label] == list(names.NAMES["label"])
    assert [int(label) for label in envmap.Label] == list(range(len(names.NAMES["label"])))
    assert envmap.Label.TIR.bit == 1 << 6


def test_the_schema_lists_the_same_names() -> None:
    # docs/scene.schema.json is written by hand: it must not drift from the tables.
    schema = json.loads((ROOT / "docs" / "scene.schema.json").read_text())
    text = json.dumps(schema)
    for kind in ("filter", "texenv", "texgen", "surface_mapping", "parallax", "aov", "fresnel"):
        for name in names.NAMES[kind]:
            assert f'"{name}"' in text, (kind, name)


def test_unknown_names_get_one_message_style() -> None:
    with pytest.raises(InvalidInputError) as info:
        names.check("filter", "bilnear", "filter: ")
    assert str(info.value) == (
        'filter: unknown filter "bilnear" (did you mean "bilinear"?); '
        'expected one of "nearest", "bilinear", "trilinear", "area"'
    )
    with pytest.raises(InvalidInputError, match=r'^parallax: expected one of "none", .*got 3$'):
        names.check("parallax", 3, "parallax: ")
    # The same style from a core parser reached without Python's check.
    with pytest.raises(
        InvalidInputError, match=r'unknown render mode "raytrase" \(did you mean "raytrace"\?\)'
    ):
        envmap.RenderOptions(mode="raytrase")
