"""envmap.compare(flip=False): the same comparison without HDR-FLIP, and every output without it.

Checked against the comparison with FLIP of the same scene: identical arrays and stats but for
``mean_flip``; the files save() writes (read back by the OpenImageIO wheel and json), the figure,
table, Jupyter HTML and the report page (in headless Chromium) without any FLIP part; the
``envmap compare --no-flip`` command line; and sweeps with ``flip=False`` (API and sweep file)
against sweeps with FLIP.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path
from typing import Any

import envmap
import numpy as np
import pytest
from envmap.cli import main
from envmap.compare import STAT_FIELDS
from helpers import wheel_read

W, H = 48, 36
SCENE = {
    "camera": {"eye": [0.3, 1.0, 6.0], "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0],
               "fov_y": 45.0, "width": W, "height": H},
    "environment": {"builtin": "sky", "width": 64, "layout": "latlong"},
    "objects": [
        {"type": "sphere", "center": [-0.9, 0.0, 0.0], "radius": 0.75, "material": {"type": "mirror"}},
        {"type": "sphere", "center": [0.9, 0.0, 0.0], "radius": 0.75,
         "material": {"type": "glass", "ior": 1.5}},
    ],
}  # fmt: skip
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("noflip") / "two_spheres.json"
    path.write_text(json.dumps(SCENE))
    return path


@pytest.fixture(scope="module")
def pair(scene_file: Path) -> tuple[envmap.Comparison, envmap.Comparison]:
    scene, camera, _ = envmap.load_scene(scene_file)
    with_flip = envmap.compare(scene, camera, spp=2)
    without = envmap.compare(scene, camera, spp=2, flip=False)
    return with_flip, without


@pytest.fixture(scope="module")
def saved(
    pair: tuple[envmap.Comparison, envmap.Comparison], tmp_path_factory: pytest.TempPathFactory
) -> Path:
    folder = tmp_path_factory.mktemp("noflip-save")
    pair[1].save(folder, title="no flip")
    return folder


def test_same_comparison_without_flip(pair) -> None:
    with_flip, without = pair
    assert with_flip.flip is not None and without.flip is None
    for name in ("envmap", "raytrace", "error", "labels", "flags"):
        assert np.array_equal(getattr(with_flip, name), getattr(without, name)), name
    assert without.stat_fields == ("pixels", "fraction", "mean_error", "max_error")
    assert with_flip.stat_fields == STAT_FIELDS[:5]  # no decomposition here (no rough objects)
    for label, stats in with_flip.stats.items():
        assert "mean_flip" in stats and "mean_flip" not in without.stats[label]
        assert {k: v for k, v in stats.items() if k != "mean_flip"} == without.stats[label]
    # The stats themselves, recomputed in numpy from the arrays.
    for label in envmap.Label:
        mask = without.labels == label
        s = without.stats[label.name]
        assert s["pixels"] == int(mask.sum())
        if mask.any():
            assert s["mean_error"] == pytest.approx(float(without.error[mask].mean()), rel=1e-5)


def test_bad_flip_argument_raises(scene_file: Path) -> None:
    scene, camera, _ = envmap.load_scene(scene_file)
    with pytest.raises(envmap.InvalidInputError, match="flip: expected True or False"):
        envmap.compare(scene, camera, flip="no")


def test_table_and_repr_leave_out_flip(pair) -> None:
    with_flip, without = pair
    table, full = without.table().splitlines(), with_flip.table().splitlines()
    assert "mean FLIP" in full[0] and "FLIP" not in table[0]
    # The same lines but for the last column (11 characters wide).
    assert table == [line[:-11] for line in full]
    assert "mean_flip=None" in repr(without)
    html = without._repr_html_()
    assert "FLIP" not in html and html.count("<img") == with_flip._repr_html_().count("<img") - 1


def test_save_writes_everything_but_flip(pair, saved: Path) -> None:
    _, without = pair
    names = sorted(p.name for p in saved.iterdir())
    assert names == sorted(["envmap.exr", "raytrace.exr", "envmap.png", "raytrace.png",
                            "error.png", "labels.png", "stats.json", "report.png",
                            "report.html"])  # fmt: skip
    assert np.array_equal(wheel_read(saved / "raytrace.exr"), without.raytrace)
    stats = json.loads((saved / "stats.json").read_text())
    assert "flip_png" not in stats and stats["stats"] == without.stats
    assert all("mean_flip" not in s for s in stats["stats"].values())
    report = wheel_read(saved / "report.png", "uint8")
    assert report.shape[0] > 200 and report.std() > 10


def test_figure_leaves_out_flip_and_refuses_a_flip_panel(pair) -> None:
    _, without = pair
    figure = without.figure(title="t")
    titles = [ax.get_title() for ax in figure.axes]
    assert not any("FLIP" in t for t in titles) and any("error" in t for t in titles)
    tables = [t for ax in figure.axes for t in ax.tables]
    cells = [cell.get_text().get_text() for t in tables for cell in t.get_celld().values()]
    assert "mean error" in cells and "mean FLIP" not in cells
    for panels in ("flip", ["envmap", "flip"]):
        with pytest.raises(envmap.InvalidInputError, match="flip=False"):
            without.figure(panels=panels)


def _report_data(path: Path) -> dict[str, Any]:
    text = path.read_text(encoding="utf-8")
    match = re.search(r"const DATA = (\{.*?\});\n", text, re.S)
    assert match, "the page embeds its data"
    return json.loads(match.group(1).replace("<\\/", "</"))


def test_report_page_data_has_no_flip(saved: Path) -> None:
    data = _report_data(saved / "report.html")
    assert data["hasFlip"] is False and "flip" not in data["arrays"]
    assert data["statFields"] == ["pixels", "fraction", "mean_error", "max_error"]


def test_report_page_works_without_flip(browser: Any, pair, saved: Path) -> None:
    _, without = pair
    page = browser.new_page(viewport={"width": 1400, "height": 900})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto((saved / "report.html").as_uri())
    page.wait_for_function("window.envmapReport !== undefined")
    options = page.eval_on_selector_all("#overlay option", "os => os.map(o => o.value)")
    assert options == ["none", "error", "labels"]
    assert page.query_selector("#ro-flip") is None
    headers = page.eval_on_selector_all("#stats th", "hs => hs.map(h => h.dataset.field)")
    assert "mean_flip" not in headers and "mean_error" in headers
    box = page.locator("#view").bounding_box()
    zoom = page.evaluate("window.envmapReport.state.zoom")
    x, y = W // 2, H // 2
    page.mouse.move(box["x"] + (x + 0.5) * zoom, box["y"] + (y + 0.5) * zoom)
    assert float(page.inner_text("#ro-error")) == pytest.approx(float(without.error[y, x]), 1e-5)
    page.select_option("#overlay", "error")
    assert page.is_visible("#scale-bar")
    page.close()
    assert errors == [], errors


# ---- the command line ----


def test_cli_no_flip(scene_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cli"
    figure = tmp_path / "fig.png"
    assert main(["compare", str(scene_file), "-o", str(out), "--no-flip", "--figure", str(figure),
                 "--spp", "2"]) == 0  # fmt: skip
    printed = capsys.readouterr().out
    assert not (out / "flip.png").exists() and (out / "labels.png").is_file()
    assert figure.is_file() and "mean FLIP" not in printed and "REFRACTION" in printed
    stats = json.loads((out / "stats.json").read_text())["stats"]
    scene, camera, _ = envmap.load_scene(scene_file)
    assert stats == envmap.compare(scene, camera, spp=2, flip=False).stats


def test_cli_no_flip_with_a_flip_panel_is_an_error(
    scene_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "never"
    assert main(["compare", str(scene_file), "-o", str(out), "--no-flip",
                 "--figure", str(tmp_path / "f.pdf"), "--panels", "envmap,flip"]) == 2  # fmt: skip
    assert "--panels flip needs FLIP" in capsys.readouterr().err
    assert not out.exists()


# ---- sweeps ----

ROOM = EXAMPLES / "compare_room_probe_box.json"
GRID = {"/objects/36/center": [[1.2, -0.2, -1.0], [0.0, 1.0, 0.0]]}
SIZE = {"width": 24, "height": 20}


def _without_flip(stats: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {k: {f: v for f, v in s.items() if f != "mean_flip"} for k, s in stats.items()}


def test_sweep_without_flip(tmp_path: Path) -> None:
    with_flip = envmap.sweep(ROOM, GRID, executor="serial", **SIZE)
    without = envmap.sweep(ROOM, GRID, executor="serial", flip=False, **SIZE)
    assert len(without.rows) == 2
    for a, b in zip(with_flip.rows, without.rows):
        assert any("mean_flip" in s for s in a["stats"].values())
        assert _without_flip(a["stats"]) == b["stats"]
    header = without.to_csv(tmp_path / "r.csv").read_text().splitlines()[0]
    assert "mean_flip" not in header and "PARALLAX.mean_error" in header
    assert "mean_flip" not in without.to_jsonl(tmp_path / "r.jsonl").read_text()
    assert "mean_flip" not in without._repr_html_()
    with pytest.raises(envmap.InvalidInputError, match=r"mean_flip.*flip=False"):
        without.plot(stat="mean_flip")
    with_flip.plot(stat="mean_flip")
    with pytest.raises(envmap.InvalidInputError, match="flip: expected True or False"):
        envmap.sweep(ROOM, GRID, executor="serial", flip=0, **SIZE)


def test_sweep_file_flip_false(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    shutil.copy(ROOM, tmp_path / "room.json")
    spec = {"scene": "room.json", "grid": GRID, **SIZE, "flip": False, "keep_images": True}
    (tmp_path / "sweep.json").write_text(json.dumps(spec))
    out = tmp_path / "out"
    assert main(["sweep", str(tmp_path / "sweep.json"), "-o", str(out), "--executor",
                 "serial"]) == 0  # fmt: skip
    rows = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    expected = envmap.sweep(tmp_path / "room.json", GRID, executor="serial", flip=False, **SIZE)
    assert sorted(rows, key=lambda r: r["index"]) == expected.rows
    for row in expected.rows:
        report = out / "points" / f"{row['index']:05d}"
        assert (report / "labels.png").is_file() and not (report / "flip.png").exists()
    (tmp_path / "bad.json").write_text(json.dumps({**spec, "flip": "no"}))
    capsys.readouterr()
    assert main(["sweep", str(tmp_path / "bad.json"), "-o", str(tmp_path / "o2")]) == 2
    assert "bad.json: /flip: expected true or false" in capsys.readouterr().err
