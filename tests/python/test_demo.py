"""``envmap demo --quick``: every file is written and holds what it should, checked with the
independent OpenImageIO wheel: each EXR is the scene's render, each contact-sheet tile is
exactly its PNG, and the environment previews put the axes' hues on the right cube faces."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap import builtin_comparisons, builtin_scenes, cli
from envmap.demo import CAPTION_HEIGHT, SHEET_COLUMNS
from helpers import wheel_read

QUICK_SIZE, QUICK_ENV_WIDTH = 128, 256


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    folder = tmp_path_factory.mktemp("demo")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = cli.main(["demo", "--output", str(folder), "--quick"])
    assert status == 0
    return folder, out.getvalue()


def expected_files() -> list[str]:
    names = [f"{n}.{ext}" for n in builtin_scenes.NAMES for ext in ("exr", "png")]
    names.append("contact_sheet.png")
    names += [f"env_{e}_{kind}.png" for e in ("sky", "axes") for kind in ("cross", "sphere")]
    names += [f"compare_{n}" for n in builtin_comparisons.NAMES]  # issue 4's comparisons
    return names


def test_every_file_is_written_and_printed_with_its_time(demo: tuple[Path, str]) -> None:
    folder, printed = demo
    assert sorted(p.name for p in folder.iterdir()) == sorted(expected_files())
    for name in expected_files():
        line = next((ln for ln in printed.splitlines() if ln.startswith(str(folder / name))), None)
        assert line is not None and line.endswith(" s)"), (name, printed)


@pytest.mark.parametrize("name", builtin_scenes.NAMES)
def test_exr_is_the_scene_render(demo: tuple[Path, str], name: str) -> None:
    scene, camera, options = builtin_scenes.build(name, QUICK_SIZE, QUICK_SIZE, QUICK_ENV_WIDTH)
    expected = envmap.render(scene, camera, **options).image
    image = wheel_read(demo[0] / f"{name}.exr")
    assert np.array_equal(image, expected)
    assert image[..., :3].std() > 0.05, "a flat image"


@pytest.mark.parametrize("index", range(len(builtin_scenes.NAMES)))
def test_contact_sheet_tile_is_the_png(demo: tuple[Path, str], index: int) -> None:
    folder = demo[0]
    sheet = wheel_read(folder / "contact_sheet.png", "uint8")[..., :3]
    tile = wheel_read(folder / f"{builtin_scenes.NAMES[index]}.png", "uint8")[..., :3]
    h, w = tile.shape[:2]
    top = (index // SHEET_COLUMNS) * (CAPTION_HEIGHT + h) + CAPTION_HEIGHT
    left = (index % SHEET_COLUMNS) * w
    assert np.array_equal(sheet[top : top + h, left : left + w], tile)
    caption = sheet[top - CAPTION_HEIGHT : top, left : left + w]
    assert caption.max() > 200 and np.median(caption) < 60, "a caption: light text on dark grey"


# The axes environment's hue per face (environments.axis_hues), and where each face sits in a
# horizontal cross of 4 x 3 cells (docs/conventions.md: +Y above +Z; -X +Z +X -Z; -Y below +Z).
CROSS_CELLS = {"+x": (2, 1), "-x": (0, 1), "+y": (1, 0), "-y": (1, 2), "+z": (1, 1), "-z": (3, 1)}


def test_axes_cross_has_each_hue_on_its_face(demo: tuple[Path, str]) -> None:
    cross = wheel_read(demo[0] / "env_axes_cross.png")
    n = QUICK_ENV_WIDTH // 4
    assert cross.shape[:2] == (3 * n, 4 * n)
    for face, (cx, cy) in CROSS_CELLS.items():
        # A point off the face centre (which lies on a grid line); grid lines only darken the
        # hue to a quarter (sRGB ~0.54), so channels read as on (> 0.3) or off (< 0.05).
        pixel = cross[cy * n + n // 3, cx * n + n // 3, :3]
        hue = np.array(envmap.environments.axis_hues()[face])
        assert np.array_equal(pixel > 0.3, hue > 0) and (pixel[hue == 0] < 0.05).all(), (
            face,
            pixel,
        )


def test_axes_sphere_map_centre_looks_back_at_the_viewer(demo: tuple[Path, str]) -> None:
    # Identity view: the sphere map's centre reflects straight back, toward +z (blue).
    sphere = wheel_read(demo[0] / "env_axes_sphere.png")
    s = QUICK_ENV_WIDTH // 2
    assert sphere.shape[:2] == (s, s)
    centre = sphere[s // 2 - s // 8, s // 2 + s // 8, :3]
    assert np.array_equal(centre > 0.3, np.array([False, False, True])), centre


def test_rough_spheres_comparison_and_its_error_per_alpha(demo: tuple[Path, str]) -> None:
    """The demo's rough row in both modes: no sphere pixel AGREE (LOBE where the skeleton's
    reflection escapes, INTER where it meets a neighbour), the decomposition's stats in stats.json, and the per-alpha PNG holding the numbers
    error_per_alpha measures (its three curves: recomputed here from the comparison's arrays)."""
    import json

    from envmap.rough_error import error_per_alpha, markdown_table

    folder = demo[0] / "compare_rough_spheres"
    png = wheel_read(folder / "rough_spheres_error_per_alpha.png", "uint8")
    assert png.shape[0] == 400 and png.shape[1] == 600 and png[..., :3].std() > 10
    stats = json.loads((folder / "stats.json").read_text())["stats"]
    assert stats["LOBE"]["pixels"] > 0 and stats["LOBE"]["mean_prefilter_error"] > 0
    assert stats["AGREE"]["pixels"] == 0  # every rough pixel is LOBE (or INTER, PARALLAX...)

    scene, camera, options, _ = builtin_comparisons.build("rough_spheres", 96, 96, 128)
    c = envmap.compare(scene, camera, flip=False, **options)
    ids = envmap.render(scene, camera, aovs=["object_id"]).aovs["object_id"]
    rows = error_per_alpha(c, ids, builtin_scenes.ROUGH_SPHERE_ALPHAS)
    assert [r.alpha for r in rows] == list(builtin_scenes.ROUGH_SPHERE_ALPHAS)
    for k, r in enumerate(rows):
        mask = ids == k
        assert r.pixels == mask.sum() > 50
        assert r.mean_error == pytest.approx(
            float(np.abs(c.envmap - c.raytrace)[mask].mean()), rel=1e-5
        )
        assert r.mean_prefilter_error == pytest.approx(
            float(np.abs((c.envmap - c.reference)[mask].astype(np.float64).mean(-1)).mean()),
            rel=1e-5,
        )
        # The triangle inequality on the signed parts, per pixel.
        total = np.abs(c.signed_error[mask])
        parts = np.abs(c.prefilter_error[mask]) + np.abs(c.visibility_error[mask])
        assert np.all(total <= parts + 1e-9)
    table = markdown_table(rows)
    assert table.count("\n") == 1 + len(rows) and "| 0.8 |" in table
