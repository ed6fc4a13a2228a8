"""A sweep's report.html in a real browser (Debian's Chromium driven by Playwright, as
test_report_html.py, with conftest.py's browser fixture): loaded from file://, it asks for
nothing but itself, shows plot.png's very bytes, holds every row's grid values and statistics,
sorts by a column, and links each row to its point's report, which opens."""

from __future__ import annotations

import base64
import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import unquote

import envmap
import pytest
from envmap.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
IOR = "/objects/0/material/ior"
IORS = [1.5, 1.2, 1.8]  # not in order: sorting has rows to move


def _scene(folder: Path) -> Path:
    """examples/glass_sphere.json with a small environment (a quick test)."""
    document = json.loads((EXAMPLES / "glass_sphere.json").read_text())
    document["environment"]["width"] = 64
    path = folder / "glass.json"
    path.write_text(json.dumps(document))
    return path


@pytest.fixture(scope="module")
def swept(tmp_path_factory: pytest.TempPathFactory) -> tuple[envmap.Sweep, Path]:
    """``envmap sweep`` of 3 points at 32 x 32 with the points' reports, and the API's rows."""
    folder = tmp_path_factory.mktemp("sweep report")  # a space: links must be URL-quoted
    scene = _scene(folder)
    spec = {"scene": scene.name, "grid": {IOR: IORS}, "width": 32, "height": 32}
    (folder / "sweep.json").write_text(json.dumps({**spec, "keep_images": True}))
    out = folder / "out"
    assert main(["sweep", str(folder / "sweep.json"), "-o", str(out), "--executor", "serial"]) == 0
    expected = envmap.sweep(scene, {IOR: IORS}, executor="serial", width=32, height=32)
    return expected, out


def _open(browser: Any, url: str, allowed: str) -> tuple[Any, list[str], list[str]]:
    """A page at ``url`` that refuses every request outside the folder URL ``allowed``; the
    requests it made and its script errors are recorded."""
    context = browser.new_context(viewport={"width": 1200, "height": 900})
    page = context.new_page()
    requests: list[str] = []
    errors: list[str] = []
    page.on("request", lambda r: requests.append(r.url))
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.route("**/*", lambda route: (
        route.continue_ if route.request.url.startswith(allowed) else route.abort
    )())  # fmt: skip
    page.goto(url)
    return page, requests, errors


@pytest.fixture
def page(browser: Any, swept: tuple[envmap.Sweep, Path]) -> Iterator[Any]:
    _, out = swept
    url = (out / "report.html").as_uri()
    page, requests, errors = _open(browser, url, out.as_uri() + "/")
    yield page
    assert errors == [], errors
    assert requests == [url], f"the page requested more than itself: {requests}"
    page.context.close()


def _column(page: Any, key: str) -> list[str]:
    index = page.eval_on_selector(f'#rows th[data-key="{key}"]', "th => th.cellIndex")
    return page.eval_on_selector_all(
        "#rows tbody tr", f"rows => rows.map(r => r.cells[{index}].dataset.v)"
    )


def test_the_page_is_self_contained_and_shows_plot_png(
    page: Any, swept: tuple[envmap.Sweep, Path]
) -> None:
    _, out = swept
    text = (out / "report.html").read_text()
    assert "<script src" not in text and "<link" not in text and "default-src 'none'" in text
    src = page.get_attribute("#plot", "src")
    assert src.startswith("data:image/png;base64,")
    assert base64.b64decode(src.split(",", 1)[1]) == (out / "plot.png").read_bytes()
    size = page.evaluate("(() => { const i = document.getElementById('plot'); "
                         "return [i.complete, i.naturalWidth, i.naturalHeight]; })()")  # fmt: skip
    assert size[0] and size[1] > 100 and size[2] > 100  # decoded under the page's policy


def test_the_table_holds_every_rows_values(page: Any, swept: tuple[envmap.Sweep, Path]) -> None:
    expected, _ = swept
    assert [int(v) for v in _column(page, "index")] == [0, 1, 2]
    assert [float(v) for v in _column(page, IOR)] == IORS
    labels = [
        label.name for label in envmap.Label
        if label != envmap.Label.BACKGROUND
        and any(row["stats"][label.name]["pixels"] for row in expected.rows)
    ]  # fmt: skip
    assert "REFRACTION" in labels
    headers = page.eval_on_selector_all("#rows th", "hs => hs.map(h => h.dataset.key)")
    assert headers == ["index", IOR] + [
        f"{n}.{f}" for n in labels for f in ("mean_error", "mean_flip")
    ]
    for name in labels:
        for field in ("mean_error", "mean_flip"):
            shown = _column(page, f"{name}.{field}")
            for row, value in zip(expected.rows, shown):
                want = row["stats"][name][field]
                assert (float(value) == want) if math.isfinite(want) else value == ""


def test_sorting_by_a_column_orders_the_rows(page: Any, swept: tuple[envmap.Sweep, Path]) -> None:
    expected, _ = swept
    key = "REFRACTION.mean_error"
    values = [row["stats"]["REFRACTION"]["mean_error"] for row in expected.rows]
    assert len(set(values)) == 3
    ascending = sorted(range(3), key=lambda k: values[k])
    assert ascending != [0, 1, 2]
    page.click(f'#rows th[data-key="{key}"]')
    assert [int(v) for v in _column(page, "index")] == ascending
    assert [float(v) for v in _column(page, key)] == sorted(values)
    page.click(f'#rows th[data-key="{key}"]')
    assert [int(v) for v in _column(page, "index")] == ascending[::-1]
    page.click(f'#rows th[data-key="{IOR}"]')
    page.click(f'#rows th[data-key="{IOR}"]')
    assert [float(v) for v in _column(page, IOR)] == sorted(IORS, reverse=True)


def test_each_row_links_to_its_points_report(
    browser: Any,
    swept: tuple[envmap.Sweep, Path],
) -> None:
    _, out = swept
    url = (out / "report.html").as_uri()
    page, requests, errors = _open(browser, url, out.as_uri() + "/")
    links = page.eval_on_selector_all(
        "#rows tbody tr",
        "rows => rows.map(r => r.cells[0].querySelector('a').getAttribute('href'))",
    )
    assert [unquote(link) for link in links] == [f"points/{k:05d}/report.html" for k in range(3)]
    for link in links:
        assert (out / unquote(link)).is_file()
    page.click("#rows tbody tr:nth-child(2) a")
    page.wait_for_function("window.envmapReport !== undefined")
    point = out / "points" / "00001" / "report.html"
    assert page.url == point.as_uri()
    assert f"{IOR} = {IORS[1]}" in page.title()
    assert errors == []
    assert requests == [url, point.as_uri()], requests
    page.context.close()


def test_the_api_writes_the_same_page_and_links_only_reports_it_wrote(
    swept: tuple[envmap.Sweep, Path], tmp_path: Path
) -> None:
    expected, _ = swept
    written = expected.save_report(tmp_path / "api")
    assert [p.name for p in written] == ["plot.png", "report.html"]
    assert "<a href" not in (tmp_path / "api" / "report.html").read_text()  # no report_dir
    scene = _scene(tmp_path)
    points = tmp_path / "elsewhere" / "points"
    result = envmap.sweep(scene, {IOR: IORS[:2]}, executor="serial", width=32, height=32,
                          report_dir=points)  # fmt: skip
    assert result.report_dir == points
    result.save_report(tmp_path / "api2")
    text = (tmp_path / "api2" / "report.html").read_text()
    assert text.count("<a href") == 2 and 'href="../elsewhere/points/00000/report.html"' in text


def test_a_render_sweep_links_its_pngs_and_lists_a_failed_point(tmp_path: Path) -> None:
    import html
    import re

    scene = _scene(tmp_path)
    points = tmp_path / "out" / "points"
    result = envmap.sweep(scene, {IOR: [1.5, 0.0]}, mode="render", executor="serial",
                          width=32, height=32, report_dir=points)  # fmt: skip
    assert "error" in result.rows[1]
    result.save_report(tmp_path / "out")
    text = (tmp_path / "out" / "report.html").read_text()
    keys = re.findall(r'<th data-key="([^"]+)"', text)
    assert keys == ["index", IOR, "mean.R", "mean.G", "mean.B", "error"]
    assert re.findall(r'<a href="([^"]+)"', text) == ["points/00000/render.png"]
    mean = result.rows[0]["stats"]["mean"]
    assert all(f'data-v="{v!r}"' in text for v in mean)
    assert f'class="failed" data-v="{html.escape(result.rows[1]["error"])}"' in text
