"""report.html in a real browser: Debian's Chromium (/usr/bin/chromium, third_party/apt-packages.txt)
headless, driven by Playwright. The page is loaded from file://; what it shows is checked against
the comparison's arrays and against the PNGs envmap wrote (read back by OpenImageIO): the
envmap | raytrace slider and toggle, the tone controls, the overlays and their per-label
show/hide, the hover read-out, the sortable stats table and its label highlight, zoom with
nearest-neighbour display (a screenshot), and that no request leaves the page."""

from __future__ import annotations

import io
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import envmap
import numpy as np
import pytest
from envmap.plot import LABEL_COLORS
from envmap.plot import tonemap as display
from helpers import wheel_read


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> tuple[envmap.Comparison, Path]:
    from envmap.builtin_comparisons import build

    scene, camera, options, _ = build("glass_sphere_true", 64, 48, env_width=64)
    result = envmap.compare(scene, camera, **options)
    folder = tmp_path_factory.mktemp("report")
    result.save(folder, title="glass <sphere>")
    return result, folder


@pytest.fixture
def page(browser: Any, saved: tuple[envmap.Comparison, Path]) -> Iterator[Any]:
    _, folder = saved
    url = (folder / "report.html").as_uri()
    context = browser.new_context(viewport={"width": 1400, "height": 900}, device_scale_factor=1)
    page = context.new_page()
    requests: list[str] = []
    page.on("request", lambda r: requests.append(r.url))

    def refuse_others(route: Any) -> None:
        (route.continue_ if route.request.url == url else route.abort)()

    page.route("**/*", refuse_others)
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url)
    page.wait_for_function("window.envmapReport !== undefined")
    yield page
    assert errors == [], errors
    assert requests == [url], f"the page requested more than itself: {requests}"
    context.close()


def _canvas(page: Any) -> np.ndarray:
    """The canvas's H x W x 3 8-bit pixels, as drawn."""
    w, h, flat = page.evaluate(
        """() => { const c = document.getElementById('view');
                   const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
                   return [c.width, c.height, Array.from(d)]; }"""
    )
    return np.asarray(flat, np.int64).reshape(h, w, 4)[..., :3]


def _set(page: Any, selector: str, value: object) -> None:
    page.eval_on_selector(
        selector,
        "(el, v) => { el.value = v; el.dispatchEvent(new Event('input')); "
        "el.dispatchEvent(new Event('change')); }",
        str(value),
    )


def _codes(image: np.ndarray, exposure: float = 0.0, curve: str = "clip") -> np.ndarray:
    return np.round(display(image, exposure, curve) * 255).astype(np.int64)


def _same(shown: np.ndarray, want: np.ndarray) -> bool:
    """8-bit codes equal but for rounding: none off by more than 1, almost all exact (the page
    computes in double precision, the core in float)."""
    diff = np.abs(np.asarray(shown, np.float64) - want)
    return bool(diff.max() <= 1 and np.mean(diff == 0) >= 0.99)


def test_the_page_holds_everything_and_asks_for_nothing(
    page: Any, saved: tuple[envmap.Comparison, Path]
) -> None:
    _, folder = saved
    text = (folder / "report.html").read_text()
    assert "<script src" not in text and "<link" not in text and "@import" not in text
    assert "default-src 'none'" in text
    # The title is escaped into the page, not interpreted.
    assert page.title() == "glass <sphere>"
    assert page.inner_text("#title").startswith("glass <sphere>")


def test_slider_and_toggle_show_envmap_left_and_raytrace_right(
    page: Any, saved: tuple[envmap.Comparison, Path]
) -> None:
    _, folder = saved
    envmap_png = wheel_read(folder / "envmap.png", "uint8").astype(np.int64)
    raytrace_png = wheel_read(folder / "raytrace.png", "uint8").astype(np.int64)
    assert not np.array_equal(envmap_png, raytrace_png)
    for split in (20, 41):
        _set(page, "#split", split)
        shown = _canvas(page)
        assert _same(shown[:, :split], envmap_png[:, :split])
        assert _same(shown[:, split:], raytrace_png[:, split:])
    page.check("input[name=show][value=envmap]")
    assert _same(_canvas(page), envmap_png)
    page.keyboard.press("t")
    assert _same(_canvas(page), raytrace_png)


def test_exposure_and_tone_curve(page: Any, saved: tuple[envmap.Comparison, Path]) -> None:
    c, _ = saved
    page.check("input[name=show][value=raytrace]")
    for exposure, curve in ((1.5, "reinhard"), (-0.7, "aces"), (2.0, "hable")):
        _set(page, "#exposure", exposure)
        page.select_option("#curve", curve)
        assert _same(_canvas(page), _codes(c.raytrace, exposure, curve)), curve


def test_overlays_and_per_label_show_hide(page: Any, saved: tuple[envmap.Comparison, Path]) -> None:
    c, folder = saved
    page.check("input[name=show][value=raytrace]")
    _set(page, "#opacity", 1)
    page.select_option("#overlay", "labels")
    assert np.array_equal(_canvas(page), np.asarray(LABEL_COLORS)[c.labels])
    refraction = c.labels == envmap.Label.REFRACTION
    assert refraction.any()
    page.uncheck("#show-REFRACTION")
    shown = _canvas(page)
    raytrace = _codes(c.raytrace)
    assert _same(shown[refraction], raytrace[refraction])
    assert np.array_equal(shown[~refraction], np.asarray(LABEL_COLORS)[c.labels][~refraction])
    for overlay, png in (("error", "error.png"), ("flip", "flip.png")):
        page.select_option("#overlay", overlay)
        want = wheel_read(folder / png, "uint8").astype(np.int64)
        assert _same(_canvas(page), want), overlay
        assert page.is_visible("#scale-bar")
    # Half opacity: the mean of render and overlay colours.
    _set(page, "#opacity", 0.5)
    want = wheel_read(folder / "flip.png", "uint8").astype(np.int64)
    assert np.abs(_canvas(page) - (raytrace + want) / 2).max() <= 1.5


def _hover(page: Any, x: int, y: int) -> dict[str, str]:
    box = page.locator("#view").bounding_box()
    zoom = page.evaluate("window.envmapReport.state.zoom")
    page.mouse.move(box["x"] + (x + 0.5) * zoom, box["y"] + (y + 0.5) * zoom)
    ids = ("xy", "envmap", "raytrace", "error", "flip", "label", "flags")
    return {k: page.inner_text(f"#ro-{k}") for k in ids}


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",")]


def test_hover_reads_out_the_arrays(page: Any, saved: tuple[envmap.Comparison, Path]) -> None:
    c, _ = saved
    assert page.evaluate("window.envmapReport.state.zoom") > 1  # fitted to the viewer
    picks = [tuple(np.argwhere(c.labels == code)[0]) for code in np.unique(c.labels)]
    flagged = np.argwhere(c.flags != 0)
    picks.append(tuple(flagged[len(flagged) // 2]))
    for y, x in picks:
        shown = _hover(page, int(x), int(y))
        assert shown["xy"] == f"{x}, {y}"
        np.testing.assert_allclose(_floats(shown["envmap"]), c.envmap[y, x], rtol=1e-5, atol=1e-30)
        np.testing.assert_allclose(
            _floats(shown["raytrace"]), c.raytrace[y, x], rtol=1e-5, atol=1e-30
        )
        assert float(shown["error"]) == pytest.approx(float(c.error[y, x]), rel=1e-5, abs=1e-30)
        assert float(shown["flip"]) == pytest.approx(float(c.flip[y, x]), rel=1e-5, abs=1e-30)
        assert shown["label"].startswith(envmap.Label(int(c.labels[y, x])).name + " (")
        names = [label.name for label in envmap.Label if int(c.flags[y, x]) & label.bit]
        assert shown["flags"] == (", ".join(names) if names else "none")


def test_stats_table_sorts_and_highlights_a_label(
    page: Any, saved: tuple[envmap.Comparison, Path]
) -> None:
    c, _ = saved

    def column(index: int) -> list[str]:
        return page.eval_on_selector_all(
            "#stats tbody tr", f"rows => rows.map(r => r.cells[{index}].textContent)"
        )

    assert column(0) == [label.name for label in envmap.Label]
    page.click("#stats th[data-field=mean_error]")
    ascending = sorted(envmap.Label, key=lambda label: c.stats[label.name]["mean_error"])
    assert column(0) == [label.name for label in ascending]
    page.click("#stats th[data-field=mean_error]")
    descending = [c.stats[name]["mean_error"] for name in column(0)]
    assert descending == sorted(descending, reverse=True) and descending[0] > descending[-1]
    page.click("#stats th[data-field=pixels]")
    assert [int(v) for v in column(1)] == sorted(s["pixels"] for s in c.stats.values())
    # Clicking a label's row highlights its pixels: the others are dimmed to a quarter.
    page.check("input[name=show][value=raytrace]")
    page.click("#stats tbody tr[data-code='5']")  # REFRACTION
    shown, full = _canvas(page), _codes(c.raytrace)
    mask = c.labels == envmap.Label.REFRACTION
    assert _same(shown[mask], full[mask])
    assert _same(shown[~mask], np.floor(full[~mask] * 0.25 + 0.5))  # rounded half up
    page.click("#stats tbody tr[data-code='5']")
    assert _same(_canvas(page), full)


def test_screenshot_at_integer_zoom_is_the_png_render(
    page: Any, saved: tuple[envmap.Comparison, Path], tmp_path: Path
) -> None:
    from PIL import Image

    _, folder = saved
    raytrace_png = wheel_read(folder / "raytrace.png", "uint8").astype(np.int64)
    page.check("input[name=show][value=raytrace]")
    for zoom in (1, 3):
        page.evaluate(f"window.envmapReport.zoomAt({zoom}, 0, 0)")
        shot = tmp_path / f"shot{zoom}.png"
        shot.write_bytes(page.locator("#view").screenshot())
        pixels = wheel_read(shot, "uint8")[..., :3].astype(np.int64)
        want = np.repeat(np.repeat(raytrace_png, zoom, axis=0), zoom, axis=1)
        assert pixels.shape == want.shape
        assert _same(pixels, want), zoom
        assert Image.open(io.BytesIO(shot.read_bytes())).size == (64 * zoom, 48 * zoom)


def test_wheel_zooms_and_drag_pans(page: Any) -> None:
    state = "window.envmapReport.state"
    page.evaluate("window.envmapReport.zoomAt(2, 0, 0)")
    box = page.locator("#viewer").bounding_box()
    page.mouse.move(box["x"] + 40, box["y"] + 30)
    page.mouse.wheel(0, -120)
    page.wait_for_function(f"{state}.zoom === 3")
    pan = page.evaluate(f"[{state}.panX, {state}.panY]")
    page.mouse.down()
    page.mouse.move(box["x"] + 90, box["y"] + 50)
    page.mouse.up()
    assert page.evaluate(f"[{state}.panX, {state}.panY]") == [pan[0] + 50, pan[1] + 20]


def test_decomposition_columns_and_read_out(browser: Any, tmp_path: Path) -> None:
    """A decomposed comparison: the stats table gains the two parts' columns, the read-out the
    two signed parts (they sum to the signed error), and a plain one shows neither."""
    rng = np.random.default_rng(7)
    scene = envmap.Scene(envmap.LatLongMap(rng.uniform(0.2, 1.0, (16, 32, 3)).astype(np.float32)))
    scene.add_sphere((0.0, 0.0, 0.0), 1.0, envmap.RoughMirror(alpha=0.3))
    camera = envmap.Camera.look_at((0.3, 0.4, 5.0), (0, 0, 0), (0, 1, 0), 40.0, 48, 36)
    for decompose in (True, False):
        c = envmap.compare(scene, camera, flip=False, decompose=decompose)
        folder = tmp_path / str(decompose)
        c.save(folder)
        context = browser.new_context(viewport={"width": 1400, "height": 900})
        page = context.new_page()
        page.goto((folder / "report.html").as_uri())
        page.wait_for_function("window.envmapReport !== undefined")
        fields = page.eval_on_selector_all("#stats th", "hs => hs.map(h => h.dataset.field)")
        assert ("mean_prefilter_error" in fields) == decompose
        assert ("mean_visibility_error" in fields) == decompose
        assert (page.locator("#ro-prefilter").count() == 1) == decompose
        if decompose:
            index = fields.index("mean_prefilter_error")
            cells = page.eval_on_selector_all(
                "#stats tbody tr", f"rows => rows.map(r => r.cells[{index}].textContent)"
            )
            lobe = [label.name for label in envmap.Label].index("LOBE")
            assert float(cells[lobe]) == pytest.approx(
                c.stats["LOBE"]["mean_prefilter_error"], rel=1e-3
            )
            y, x = (int(v) for v in np.argwhere(c.labels == envmap.Label.LOBE)[10])
            box = page.locator("#view").bounding_box()
            zoom = page.evaluate("window.envmapReport.state.zoom")
            page.mouse.move(box["x"] + (x + 0.5) * zoom, box["y"] + (y + 0.5) * zoom)
            pre = float(page.inner_text("#ro-prefilter"))
            vis = float(page.inner_text("#ro-visibility"))
            assert pre == pytest.approx(float(c.prefilter_error[y, x]), rel=1e-5, abs=1e-30)
            assert pre + vis == pytest.approx(float(c.signed_error[y, x]), rel=1e-5, abs=1e-7)
        context.close()
