"""Comparison.figure (envmap.figure) and `envmap compare --figure`: in a PNG, each picture panel
holds exactly the tone-mapped render (or heat map) at an integer magnification, read back by
OpenImageIO; a PDF (parsed here: its page and image objects) embeds each picture once at the
render's own resolution; an SVG's embedded images decode (Pillow) to the native pixels; crops,
insets, layouts and bad arguments."""

from __future__ import annotations

import base64
import io
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap.figure import MIN_PANEL_PIXELS
from envmap.plot import error_colors, label_colors, tonemap
from helpers import wheel_read

W, H = 64, 48


@pytest.fixture(scope="module")
def comparison() -> envmap.Comparison:
    from envmap.builtin_comparisons import build

    scene, camera, options, _ = build("glass_sphere_true", W, H, env_width=64)
    return envmap.compare(scene, camera, **options)


def _codes(display: np.ndarray) -> np.ndarray:
    return np.round(np.clip(display, 0, 1) * 255).astype(np.int64)


def _same(shown: np.ndarray, want: np.ndarray) -> bool:
    """8-bit codes equal but for rounding: none off by more than 1, almost all exact."""
    diff = np.abs(np.asarray(shown, np.float64) - want)
    return bool(diff.max() <= 1 and np.mean(diff == 0) >= 0.99)


def _panel_pixels(figure: object, png: np.ndarray, ax: object) -> np.ndarray:
    """The pixels of the PNG under axes ``ax`` (matplotlib's window extent, origin bottom)."""
    box = ax.get_window_extent()  # type: ignore[attr-defined]
    height = png.shape[0]
    x0, x1 = round(box.x0), round(box.x1)
    top, bottom = height - round(box.y1), height - round(box.y0)
    return png[top:bottom, x0:x1]


def _image_axes(figure: object) -> list[object]:
    return [ax for ax in figure.axes if ax.images]  # type: ignore[attr-defined]


def test_png_panels_are_the_renders_at_an_integer_magnification(
    comparison: envmap.Comparison, tmp_path: Path
) -> None:
    c = comparison
    figure = c.figure(panels=("envmap", "raytrace", "error", "labels"), layout="row",
                      exposure=0.5, tonemap="aces", dpi=100)  # fmt: skip
    path = tmp_path / "fig.png"
    figure.savefig(path)
    png = wheel_read(path, "uint8")[..., :3].astype(np.int64)
    k = -(-MIN_PANEL_PIXELS // W)
    wants = [tonemap(c.envmap, 0.5, "aces"), tonemap(c.raytrace, 0.5, "aces"),
             error_colors(c.error), label_colors(c.labels)]  # fmt: skip
    axes = _image_axes(figure)
    assert len(axes) == 4
    for ax, want in zip(axes, wants):
        shown = _panel_pixels(figure, png, ax)
        expected = np.repeat(np.repeat(_codes(want), k, axis=0), k, axis=1)
        assert shown.shape == expected.shape
        assert _same(shown, expected), ax.get_title()  # type: ignore[attr-defined]
    # One row: the panels side by side, the figure no taller than one panel and its labels.
    assert png.shape[0] < H * k + 120


def test_crop_and_insets(comparison: envmap.Comparison, tmp_path: Path) -> None:
    c = comparison
    crop, inset = (8, 4, 56, 44), (20, 10, 36, 22)
    figure = c.figure(panels=["raytrace"], crop=crop, insets=[inset], layout="row")
    path = tmp_path / "crop.png"
    figure.savefig(path)
    png = wheel_read(path, "uint8")[..., :3].astype(np.int64)
    main, zoomed = _image_axes(figure)
    k = -(-MIN_PANEL_PIXELS // (crop[2] - crop[0]))
    want = _codes(tonemap(c.raytrace))[crop[1] : crop[3], crop[0] : crop[2]]
    shown = _panel_pixels(figure, png, main)
    # The inset's outline is drawn over the picture: compare away from it.
    outline = np.zeros(want.shape[:2], bool)
    a, b, e, f = (v - o for v, o in zip(inset, (crop[0], crop[1], crop[0], crop[1])))
    outline[max(b - 1, 0) : f + 1, max(a - 1, 0) : e + 1] = True
    outline[b + 1 : f - 1, a + 1 : e - 1] = False
    expected = np.repeat(np.repeat(want, k, axis=0), k, axis=1)
    mask = ~np.repeat(np.repeat(outline, k, axis=0), k, axis=1)
    assert np.abs(shown - expected)[mask].max() <= 1
    # The inset: the rectangle's pixels, magnified by a whole number, inside its frame.
    region = _codes(tonemap(c.raytrace))[inset[1] : inset[3], inset[0] : inset[2]]
    inner = _panel_pixels(figure, png, zoomed)[2:-2, 2:-2]
    scale = _panel_pixels(figure, png, zoomed).shape[1] // region.shape[1]
    assert scale >= 2
    magnified = np.repeat(np.repeat(region, scale, axis=0), scale, axis=1)[2:-2, 2:-2]
    assert _same(inner, magnified)


def _pdf_objects(data: bytes) -> list[bytes]:
    """The dictionaries of a PDF's indirect objects (n 0 obj << ... >>), uncompressed text."""
    return re.findall(rb"\d+ 0 obj\s*(<<.*?>>)\s*(?:stream|endobj)", data, flags=re.S)


def test_pdf_embeds_every_picture_at_native_resolution(
    comparison: envmap.Comparison, tmp_path: Path
) -> None:
    path = tmp_path / "fig.pdf"
    comparison.figure(layout="grid").savefig(path)
    data = path.read_bytes()
    assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")
    objects = _pdf_objects(data)
    pages = [o for o in objects if re.search(rb"/Type\s*/Page\b", o)]
    images = [o for o in objects if re.search(rb"/Subtype\s*/Image\b", o)]
    assert len(pages) == 1
    sizes = sorted(
        (int(re.search(rb"/Width\s+(\d+)", o)[1]), int(re.search(rb"/Height\s+(\d+)", o)[1]))
        for o in images
    )
    # envmap, raytrace, error, labels, flip: five pictures, each the render's own size (the
    # colour bars are images too: a strip each, of other sizes).
    assert sizes.count((W, H)) == 5, sizes
    assert any(t in data for t in (b"/Type /Font", b"/Type/Font"))  # the text is text


def test_svg_images_decode_to_the_native_pixels(
    comparison: envmap.Comparison, tmp_path: Path
) -> None:
    from PIL import Image

    path = tmp_path / "fig.svg"
    comparison.figure(panels="envmap,raytrace", layout="row").savefig(path)
    images = [e for e in ET.parse(path).iter() if e.tag.endswith("image")]
    decoded = []
    for element in images:
        href = next(v for k, v in element.attrib.items() if k.endswith("href"))
        png = base64.b64decode(href.split(",", 1)[1])
        decoded.append(np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(np.int64))
    assert [d.shape for d in decoded] == [(H, W, 3)] * 2
    assert _same(decoded[0], _codes(tonemap(comparison.envmap)))
    assert _same(decoded[1], _codes(tonemap(comparison.raytrace)))


def test_layouts_and_panels(comparison: envmap.Comparison) -> None:
    row = comparison.figure(panels=("envmap", "raytrace", "error", "flip"), layout="row")
    grid = comparison.figure(panels=("envmap", "raytrace", "error", "flip"), layout="grid")
    (rw, rh), (gw, gh) = row.get_size_inches(), grid.get_size_inches()
    assert rw > 1.5 * gw and gh > 1.5 * rh
    bars = [ax for ax in grid.axes if ax.get_ylabel()]
    assert {ax.get_ylabel() for ax in bars} == {"mean |Δ| over RGB, linear", "FLIP (0: invisible)"}
    stats = comparison.figure(panels=["stats"])
    assert any(ax.tables for ax in stats.axes)
    cells = stats.axes[0].tables[0].get_celld()
    assert cells[(0, 5)].get_text().get_text() == "mean FLIP"


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"panels": ["envmap", "photo"]}, 'unknown panel "photo"'),
        ({"panels": []}, "panels"),
        ({"layout": "column"}, "layout"),
        ({"crop": (0, 0, W + 1, H)}, "crop"),
        ({"crop": (10, 10, 10, 20)}, "crop"),
        ({"crop": (0, 0, 32, 24), "insets": [(30, 20, 40, 30)]}, "outside the crop"),
        ({"insets": [(1, 2, 3)]}, r"insets\[0\]"),
        ({"tonemap": "filmic"}, "filmic"),
    ],
)
def test_bad_arguments_raise(comparison: envmap.Comparison, kwargs: dict, needle: str) -> None:
    with pytest.raises(envmap.InvalidInputError, match=needle):
        comparison.figure(**kwargs)


def _cli(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "envmap", "compare", *map(str, args)],
        capture_output=True, text=True, check=False, env=os.environ.copy(), timeout=300,
    )  # fmt: skip


def test_cli_writes_the_figure_of_the_chosen_panels(tmp_path: Path) -> None:
    scene = Path(__file__).resolve().parents[2] / "examples" / "glass_sphere.json"
    figure = tmp_path / "report.pdf"
    proc = _cli(scene, "-o", tmp_path / "out", "--width", "40", "--height", "30",
                "--figure", figure, "--panels", "envmap,raytrace,labels")  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert str(figure) in proc.stdout and (tmp_path / "out" / "report.html").is_file()
    objects = _pdf_objects(figure.read_bytes())
    images = [o for o in objects if re.search(rb"/Subtype\s*/Image\b", o)]
    assert len(images) == 3 and all(b"/Width 40" in o and b"/Height 30" in o for o in images)
    bad = _cli(scene, "-o", tmp_path / "bad", "--width", "8", "--height", "8",
               "--figure", tmp_path / "f.pdf", "--panels", "envmap,photo")  # fmt: skip
    assert bad.returncode == 2 and 'unknown panel "photo"' in bad.stderr
    assert not (tmp_path / "f.pdf").exists()
    wrong = _cli(scene, "-o", tmp_path / "bad", "--figure", tmp_path / "f.jpg")
    assert wrong.returncode == 2 and "expected a .pdf, .svg or .png" in wrong.stderr
    crop = _cli(scene, "-o", tmp_path / "bad", "--figure", figure, "--crop", "1,2,3")
    assert crop.returncode == 2 and "--crop 1,2,3: expected 4" in crop.stderr
    # The figure's flags are checked before anything is rendered or written.
    assert not (tmp_path / "bad").exists()
