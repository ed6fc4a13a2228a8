"""``envmap demo``: renders the built-in scenes and previews the built-in environments.

Writes into one folder, printing each file and how long it took:

- ``<scene>.png`` (sRGB) and ``<scene>.exr`` (linear) for every scene of :mod:`envmap.builtin_scenes`;
- ``contact_sheet.png``: the scene PNGs tiled unscaled (each tile holds exactly the pixels of
  its PNG), three to a row, each under a caption strip;
- ``env_<name>_cross.png`` and ``env_<name>_sphere.png`` for the built-in environments ``sky``
  and ``axes``: a horizontal cube cross (docs/conventions.md) and a sphere map seen from +z.
- ``compare_<name>/`` for every scene of :mod:`envmap.builtin_comparisons`: both renders, the
  error heat map, the label map, ``stats.json`` and the ``report.png`` figure; for the rough
  row (``compare_rough_spheres/``) also ``rough_spheres_error_per_alpha.png``, each sphere's mean
  error against its GGX alpha split into its prefilter and visibility parts.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from envmap import builtin_scenes, environments
from envmap.environment_maps import LatLongMap
from envmap.imageio import imwrite
from envmap.render import render

__all__ = ["CAPTION_HEIGHT", "SHEET_COLUMNS", "contact_sheet", "run_demo"]

CAPTION_HEIGHT = 28
"""Height in pixels of the caption strip above each contact-sheet tile."""
SHEET_COLUMNS = 3
"""Tiles per contact-sheet row."""


def _caption(text: str, width: int) -> np.ndarray:
    """A CAPTION_HEIGHT x width x 3 uint8 strip with `text` in white on dark grey."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    dpi = 100
    figure = Figure(
        figsize=(width / dpi, CAPTION_HEIGHT / dpi), dpi=dpi, facecolor=(0.15, 0.15, 0.15)
    )
    figure.text(0.5, 0.5, text, color="white", ha="center", va="center", fontsize=9)
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    strip = np.asarray(canvas.buffer_rgba())[..., :3]
    return np.ascontiguousarray(strip[:CAPTION_HEIGHT, :width])


def contact_sheet(tiles: list[tuple[str, np.ndarray]], columns: int = SHEET_COLUMNS) -> np.ndarray:
    """Tiles uint8 H x W x 3 images (all the same size) under captions, row-major.

    Tile k's pixels land unscaled at row ``(k // columns) * (CAPTION_HEIGHT + H) + CAPTION_HEIGHT``,
    column ``(k % columns) * W``; empty cells are black.
    """
    height, width = tiles[0][1].shape[:2]
    rows = -(-len(tiles) // columns)
    sheet = np.zeros((rows * (CAPTION_HEIGHT + height), columns * width, 3), np.uint8)
    for k, (caption, tile) in enumerate(tiles):
        top, left = (k // columns) * (CAPTION_HEIGHT + height), (k % columns) * width
        sheet[top : top + CAPTION_HEIGHT, left : left + width] = _caption(caption, width)
        sheet[top + CAPTION_HEIGHT : top + CAPTION_HEIGHT + height, left : left + width] = tile
    return sheet


def _timed(echo: Callable[[str], object], path: Path, write: Callable[[], object]) -> Path:
    start = time.perf_counter()
    write()
    echo(f"{path}  ({time.perf_counter() - start:.2f} s)")
    return path


def run_demo(
    output: str | Path = "demo-output", quick: bool = False, echo: Callable[[str], object] = print
) -> list[Path]:
    """Renders every built-in scene and environment preview into ``output`` (created if needed).

    Default sizes: 512 x 512 renders from a 1024-wide sky; ``quick``: 128 x 128 from 256.
    Returns the files written, in order.
    """
    import matplotlib.image

    folder = Path(output)
    folder.mkdir(parents=True, exist_ok=True)
    size, env_width = (128, 256) if quick else (512, 1024)
    written: list[Path] = []
    tiles: list[tuple[str, np.ndarray]] = []
    for name in builtin_scenes.NAMES:
        start = time.perf_counter()
        scene, camera, options = builtin_scenes.build(name, size, size, env_width)
        image = render(scene, camera, **options).image
        echo(
            f"rendered {name} ({options['mode']}, {size}x{size}) in {time.perf_counter() - start:.2f} s"
        )
        png, exr = folder / f"{name}.png", folder / f"{name}.exr"
        written.append(_timed(echo, exr, lambda exr=exr, image=image: imwrite(exr, image)))
        written.append(_timed(echo, png, lambda png=png, image=image: imwrite(png, image)))
        # The tile is the PNG as written (8-bit sRGB), so the sheet shows exactly its pixels.
        tile = np.round(matplotlib.image.imread(png)[..., :3] * 255.0).astype(np.uint8)
        tiles.append((builtin_scenes.TITLES[name], tile))
    sheet_path = folder / "contact_sheet.png"
    written.append(
        _timed(echo, sheet_path, lambda: matplotlib.image.imsave(sheet_path, contact_sheet(tiles)))
    )

    face, sphere_size = env_width // 4, env_width // 2
    for name, make in (("sky", environments.sky), ("axes", environments.axes)):
        latlong = LatLongMap(make(env_width))
        cross, sphere = folder / f"env_{name}_cross.png", folder / f"env_{name}_sphere.png"
        written.append(
            _timed(
                echo, cross, lambda c=cross, m=latlong: m.to_cube(face).save(str(c), layout="cross")
            )
        )
        written.append(
            _timed(echo, sphere, lambda s=sphere, m=latlong: m.to_sphere(sphere_size).save(str(s)))
        )
    from envmap import builtin_comparisons  # issue 4: envmap mode against raytrace mode

    written += builtin_comparisons.run_demo(folder, quick=quick, echo=echo)
    return written
