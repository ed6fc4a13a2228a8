"""Figure helpers for comparisons: display tone mapping, the error heat map, the label map.

Every mapping here is fixed, so pictures of different scenes read the same way:

- **Renders** are shown by :func:`tonemap`: :func:`envmap.tonemap` (the core's exposure in
  stops and tone curve, the same code that writes PNGs), then the exact sRGB curve, so a
  figure shows what a PNG written by envmap with that exposure and curve holds.
- **Error** (mean absolute RGB difference, linear) is shown by :func:`error_colors` on a
  logarithmic scale from :data:`ERROR_RANGE` ``[0]`` = 1e-4 (and below, including exactly 0:
  the darkest colour) to ``[1]`` = 1 (and above: the brightest), through matplotlib's
  ``inferno`` colour map; each decade spans a quarter of the map.
- **Labels** are shown in the fixed colours of :data:`LABEL_COLORS`.

matplotlib is used with its non-interactive Agg backend only (no display needed).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "ERROR_CMAP",
    "ERROR_RANGE",
    "LABEL_COLORS",
    "error_colors",
    "label_colors",
    "report_figure",
    "srgb_decode",
    "srgb_encode",
    "tonemap",
]

ERROR_RANGE: tuple[float, float] = (1e-4, 1.0)
"""The heat map's fixed logarithmic range of error values (linear radiance units)."""

ERROR_CMAP = "inferno"
"""The heat map's matplotlib colour map."""

LABEL_COLORS: tuple[tuple[int, int, int], ...] = (
    (24, 24, 24),  # BACKGROUND: near black
    (90, 180, 110),  # AGREE: green
    (235, 120, 60),  # SELF: orange
    (80, 130, 220),  # INTER: blue
    (220, 80, 170),  # PARALLAX: magenta
    (110, 215, 230),  # REFRACTION: cyan
    (250, 215, 50),  # TIR: yellow
    (240, 240, 240),  # DEPTH: white
    (150, 40, 45),  # PROXY: dark red
)
"""8-bit sRGB display colour of each label code 0..8 (BACKGROUND ... PROXY)."""


def srgb_encode(linear: np.ndarray) -> np.ndarray:
    """The exact sRGB transfer curve (IEC 61966-2-1) of values clipped to [0, 1]."""
    x = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def srgb_decode(encoded: np.ndarray) -> np.ndarray:
    """The inverse of :func:`srgb_encode` (encoded values in [0, 1] to linear)."""
    x = np.clip(np.asarray(encoded, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.04045, x / 12.92, np.power((x + 0.055) / 1.055, 2.4))


def tonemap(image: np.ndarray, exposure: float | str = 0.0, curve: str = "clip") -> np.ndarray:
    """Display values in [0, 1], sRGB-encoded (ready for ``imshow``), of a linear H x W x 3
    image: :func:`envmap.tonemap` with ``exposure`` (stops, or ``"auto"``) and ``curve``, then
    :func:`srgb_encode`. With the defaults (0 stops, ``clip``) this is the sRGB encoding of the
    values clipped to [0, 1]."""
    from envmap.imageio import tonemap as core_tonemap

    rgb = np.asarray(image)[..., :3]
    return srgb_encode(core_tonemap(rgb, exposure, curve))


def _error_position(error: np.ndarray) -> np.ndarray:
    """Position in [0, 1] on the heat map's colour scale (log10 between ERROR_RANGE)."""
    lo, hi = np.log10(ERROR_RANGE[0]), np.log10(ERROR_RANGE[1])
    with np.errstate(divide="ignore"):
        log = np.log10(np.maximum(np.asarray(error, dtype=np.float64), 0.0))
    return np.clip((log - lo) / (hi - lo), 0.0, 1.0)


def error_colors(error: np.ndarray) -> np.ndarray:
    """H x W x 3 display colours in [0, 1] (sRGB-encoded) of an H x W error array."""
    from matplotlib import colormaps

    return np.asarray(colormaps[ERROR_CMAP](_error_position(error))[..., :3], dtype=np.float64)


def label_colors(labels: np.ndarray) -> np.ndarray:
    """H x W x 3 display colours in [0, 1] (sRGB-encoded) of an H x W label array."""
    table = np.asarray(LABEL_COLORS, dtype=np.float64) / 255.0
    return table[np.asarray(labels, dtype=np.intp)]


def report_figure(
    envmap_image: np.ndarray,
    raytrace_image: np.ndarray,
    error: np.ndarray,
    labels: np.ndarray,
    stats: Mapping[str, Mapping[str, float]],
    label_names: tuple[str, ...],
    title: str | None = None,
    exposure: float | str = 0.0,
    curve: str = "clip",
) -> Figure:
    """The comparison figure: both renders (tone-mapped alike), the error heat map with its
    colour bar, the label map with a legend of the labels present, and the stats table.

    Args:
        exposure: stops applied to both renders (:func:`tonemap`); ``"auto"`` is resolved
            once, from the raytrace render, and applied to both, so they stay comparable.
        curve: the tone curve of both renders.
        stats: label name -> {"pixels", "fraction", "mean_error", "max_error"}.
        label_names: the name of each label code, in code order.
    """
    from matplotlib.colors import LogNorm
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    figure = Figure(figsize=(13.5, 8.6), layout="constrained")
    grid = figure.add_gridspec(2, 3, height_ratios=(1.0, 1.0))
    axes = [figure.add_subplot(grid[0, c]) for c in range(3)] + [figure.add_subplot(grid[1, 0])]
    table_axes = figure.add_subplot(grid[1, 1:])
    if exposure == "auto":
        from envmap.imageio import auto_exposure

        exposure = auto_exposure(raytrace_image)
    pictures = [
        ("envmap mode", tonemap(envmap_image, exposure, curve)),
        ("raytrace mode", tonemap(raytrace_image, exposure, curve)),
        ("error |envmap - raytrace| (mean over RGB)", None),
        ("label: first assumption broken", label_colors(labels)),
    ]
    for ax, (name, picture) in zip(axes, pictures):
        if picture is None:
            # LogNorm masks 0: show exact zeros at the bottom of the scale, as error_colors does.
            shown = np.maximum(np.asarray(error, dtype=np.float64), ERROR_RANGE[0])
            heat = ax.imshow(shown, cmap=ERROR_CMAP, norm=LogNorm(*ERROR_RANGE, clip=True),
                             interpolation="nearest")  # fmt: skip
            figure.colorbar(heat, ax=ax, fraction=0.046, pad=0.02, label="error (linear)")
        else:
            ax.imshow(picture, interpolation="nearest")
        ax.set_title(name, fontsize=10)
        ax.set_axis_off()
    present = np.unique(np.asarray(labels))
    axes[3].legend(
        handles=[
            Patch(color=np.asarray(LABEL_COLORS[int(code)]) / 255.0, label=label_names[int(code)])
            for code in present
        ],
        loc="upper center",
        bbox_to_anchor=(0.5, 0.0),
        ncol=4,
        fontsize=8,
        frameon=False,
    )
    _stats_table(table_axes, stats)
    if title:
        figure.suptitle(title)
    return figure


def _stats_table(ax: Any, stats: Mapping[str, Mapping[str, float]]) -> None:
    ax.set_axis_off()
    rows = [
        [
            name,
            f"{s['pixels']:d}",
            f"{100 * s['fraction']:.2f}%",
            f"{s['mean_error']:.3g}",
            f"{s['max_error']:.3g}",
        ]
        for name, s in stats.items()
        if s["pixels"] > 0
    ]
    table = ax.table(
        cellText=rows or [["(no pixels)", "", "", "", ""]],
        colLabels=["label", "pixels", "of object", "mean error", "max error"],
        loc="center",
        cellLoc="right",
    )
    table.auto_set_font_size(False)
    table.set_fontsize(9)
    table.scale(1.0, 1.3)
