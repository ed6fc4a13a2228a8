"""Paper figures of a comparison: chosen panels, placed edge to edge at native resolution.

:func:`comparison_figure` lays the panels out by hand, in pixels, so nothing is left empty and
every picture is shown at an integer magnification ``k`` of its pixels (``k`` = 1 for renders at
least :data:`MIN_PANEL_PIXELS` wide): in a PNG saved at the figure's dpi, each render pixel is a
``k`` x ``k`` block of exactly its tone-mapped colour; PDF and SVG embed every picture as one
image of the render's own (cropped) resolution, drawn without interpolation (``imshow(...,
interpolation="none")``). Colour bars carry their quantity and scale.

Panels (:data:`PANELS`): ``envmap``, ``raytrace`` (tone-mapped alike by the exposure and curve of
:func:`envmap.plot.tonemap`), ``error`` (log heat map, :func:`envmap.plot.error_colors`),
``flip`` (HDR-FLIP, :func:`envmap.plot.flip_colors`; an InvalidInputError for a comparison made
with ``flip=False``), ``labels`` (with a legend of the labels present) and ``stats`` (the
per-label table, without its mean FLIP column when there is no FLIP). ``crop=(x0, y0, x1, y1)`` (pixels, x1 and y1
exclusive) shows part of every picture; each of ``insets`` (rectangles of the same form, inside
the crop) is outlined on every picture and shown magnified beneath it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from envmap.errors import InvalidInputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from envmap.compare import Comparison

__all__ = ["LAYOUTS", "MIN_PANEL_PIXELS", "PANELS", "comparison_figure", "parse_panels"]

PANELS: tuple[str, ...] = ("envmap", "raytrace", "error", "labels", "flip", "stats")
"""Every panel a comparison figure can show, in the default order."""

LAYOUTS: tuple[str, ...] = ("row", "grid")
"""``row``: all panels side by side; ``grid``: about as many rows as columns."""

MIN_PANEL_PIXELS = 240
"""Pictures narrower than this are magnified by the smallest integer that reaches it."""

INSET_COLORS = ("#00e5ff", "#ffea00", "#ff4081", "#76ff03", "#ffffff")
"""Outline colours of insets 1, 2, ... (repeating)."""

# Layout, in output pixels at the figure's dpi.
_GAP = 8
_TITLE = 22
_COLORBAR = 78  # the colour bar and its tick labels, right of a heat map
_LEGEND_ROW = 17
_INSET_GAP = 4
_STATS_WIDTH = 470
_PANEL_TITLES = {
    "envmap": "envmap mode",
    "raytrace": "raytrace mode",
    "error": "error |envmap - raytrace|",
    "flip": "HDR-FLIP (envmap vs raytrace)",
    "labels": "label: first assumption broken",
    "stats": "per label",
}


def _rectangle(value: Any, name: str, width: int, height: int) -> tuple[int, int, int, int]:
    """(x0, y0, x1, y1) integers with 0 <= x0 < x1 <= width and likewise for y."""
    try:
        x0, y0, x1, y1 = (int(v) for v in value)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{name}: expected (x0, y0, x1, y1) pixel integers, got {value!r}"
        ) from None
    if not (0 <= x0 < x1 <= width and 0 <= y0 < y1 <= height):
        raise InvalidInputError(
            f"{name}: ({x0}, {y0}, {x1}, {y1}) is not a non-empty rectangle inside the "
            f"{width} x {height} image (x1, y1 exclusive)"
        )
    return x0, y0, x1, y1


def parse_panels(panels: Sequence[str] | str, prefix: str = "panels: ") -> list[str]:
    """The panel names of a sequence or one comma-separated string; InvalidInputError for an
    empty list or a name not in :data:`PANELS`."""
    names = [p.strip() for p in panels.split(",")] if isinstance(panels, str) else list(panels)
    if not names:
        raise InvalidInputError(f"{prefix}expected one or more of {', '.join(PANELS)}")
    for p in names:
        if p not in PANELS:
            raise InvalidInputError(
                f'{prefix}unknown panel "{p}"; expected one of {", ".join(PANELS)}'
            )
    return names


def _pictures(
    c: Comparison, exposure: float | str, curve: str
) -> dict[str, Callable[[], np.ndarray]]:
    """Each picture panel's H x W x 3 display colours in [0, 1] (sRGB-encoded), made on demand."""
    from envmap.imageio import auto_exposure
    from envmap.plot import error_colors, flip_colors, label_colors, tonemap

    stops = auto_exposure(c.raytrace) if exposure == "auto" else exposure
    return {
        "envmap": lambda: tonemap(c.envmap, stops, curve),
        "raytrace": lambda: tonemap(c.raytrace, stops, curve),
        "error": lambda: error_colors(c.error),
        "flip": lambda: flip_colors(c.require_flip("panels: flip")),
        "labels": lambda: label_colors(c.labels),
    }


def comparison_figure(
    c: Comparison,
    panels: Sequence[str] = PANELS,
    *,
    crop: Sequence[int] | None = None,
    insets: Sequence[Sequence[int]] = (),
    exposure: float | str = 0.0,
    tonemap: str = "clip",
    layout: str = "row",
    title: str | None = None,
    dpi: float = 100.0,
) -> Figure:
    """The figure of ``c`` (see the module docstring); a matplotlib Figure (Agg, no display)
    whose ``savefig`` writes PDF, SVG or PNG at its own dpi."""
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import LogNorm, Normalize
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch, Rectangle

    from envmap.compare import Label
    from envmap.names import check
    from envmap.plot import ERROR_CMAP, ERROR_RANGE, FLIP_CMAP, LABEL_COLORS

    panels = parse_panels(panels)
    if "flip" in panels:
        c.require_flip('panels: "flip"')
    if layout not in LAYOUTS:
        raise InvalidInputError(f'layout: expected "row" or "grid", got {layout!r}')
    check("tone_curve", tonemap, "tonemap: ")
    if not (isinstance(dpi, (int, float)) and math.isfinite(dpi) and dpi > 0):
        raise InvalidInputError(f"dpi: expected a positive number, got {dpi!r}")
    height, width = c.labels.shape
    x0, y0, x1, y1 = (
        (0, 0, width, height) if crop is None else _rectangle(crop, "crop", width, height)
    )
    boxes = [_rectangle(r, f"insets[{i}]", width, height) for i, r in enumerate(insets)]
    for i, (a, b, e, f) in enumerate(boxes):
        if not (x0 <= a and e <= x1 and y0 <= b and f <= y1):
            raise InvalidInputError(f"insets[{i}]: ({a}, {b}, {e}, {f}) lies outside the crop")
    w, h = x1 - x0, y1 - y0
    k = max(1, math.ceil(MIN_PANEL_PIXELS / w))  # integer magnification of every picture
    pw, ph = w * k, h * k
    present = [int(v) for v in np.unique(c.labels[y0:y1, x0:x1])]
    legend_rows = math.ceil(len(present) / 3)
    # Insets: side by side under each picture, each magnified by one integer factor that fits.
    inset_scale, inset_h = 0, 0
    if boxes:
        room = (pw - _INSET_GAP * (len(boxes) - 1)) / len(boxes)
        inset_scale = max(1, int(min(room / (e - a) for a, _, e, _ in boxes)))
        inset_scale = min(inset_scale, max(1, int(ph / max(f - b for _, b, _, f in boxes))))
        inset_h = _INSET_GAP + inset_scale * max(f - b for _, b, _, f in boxes)
    legend_h = legend_rows * _LEGEND_ROW + 6 if "labels" in panels else 0
    cell_h = _TITLE + ph + inset_h + legend_h

    def cell_width(panel: str) -> int:
        if panel == "stats":
            return _STATS_WIDTH
        return pw + (_COLORBAR if panel in ("error", "flip") else 0)

    columns = len(panels) if layout == "row" else math.ceil(math.sqrt(len(panels)))
    rows = [panels[i : i + columns] for i in range(0, len(panels), columns)]
    fig_w = max(sum(cell_width(p) for p in row) + _GAP * (len(row) + 1) for row in rows)
    top = 30 if title else 0
    fig_h = top + len(rows) * (cell_h + _GAP) + _GAP
    figure = Figure(figsize=(fig_w / dpi, fig_h / dpi), dpi=dpi)

    def axes(left: float, top_px: float, w_px: float, h_px: float) -> Any:
        """Axes at pixel (left, top) of size w x h (origin top-left)."""
        return figure.add_axes(
            (left / fig_w, 1.0 - (top_px + h_px) / fig_h, w_px / fig_w, h_px / fig_h)
        )

    pictures = _pictures(c, exposure, tonemap)
    for r, row in enumerate(rows):
        left = _GAP
        y = top + _GAP + r * (cell_h + _GAP)
        for panel in row:
            if panel == "stats":
                ax = axes(left, y, _STATS_WIDTH, cell_h)
                _stats_table(ax, c.stats)
                ax.set_title(_PANEL_TITLES[panel], fontsize=10)
                left += _STATS_WIDTH + _GAP
                continue
            # 8-bit codes rounded here, so the figure holds the very codes of the PNG files
            # (matplotlib would truncate floats).
            picture = np.round(np.clip(pictures[panel](), 0.0, 1.0) * 255).astype(np.uint8)
            ax = axes(left, y + _TITLE, pw, ph)
            extent = (x0 - 0.5, x1 - 0.5, y1 - 0.5, y0 - 0.5)
            if panel in ("error", "flip"):
                # Draw the exact display colours (as error.png holds them), with a colour bar of
                # the scale they come from.
                norm = LogNorm(*ERROR_RANGE) if panel == "error" else Normalize(0.0, 1.0)
                cmap = ERROR_CMAP if panel == "error" else FLIP_CMAP
                ax.imshow(picture[y0:y1, x0:x1], interpolation="none", extent=extent)
                bar = figure.colorbar(
                    ScalarMappable(norm=norm, cmap=cmap),
                    cax=axes(left + pw + 6, y + _TITLE, 12, ph),
                )
                bar.set_label(
                    "mean |Δ| over RGB, linear" if panel == "error" else "FLIP (0: invisible)",
                    fontsize=8,
                )
                bar.ax.tick_params(labelsize=7)
            else:
                ax.imshow(picture[y0:y1, x0:x1], interpolation="none", extent=extent)
            ax.set_title(_PANEL_TITLES[panel], fontsize=10)
            ax.set_axis_off()
            for i, (a, b, e, f) in enumerate(boxes):
                color = INSET_COLORS[i % len(INSET_COLORS)]
                ax.add_patch(Rectangle((a - 0.5, b - 0.5), e - a, f - b, fill=False,
                                       edgecolor=color, linewidth=1.0))  # fmt: skip
            inset_left = left
            for i, (a, b, e, f) in enumerate(boxes):
                iw, ih = (e - a) * inset_scale, (f - b) * inset_scale
                inset = axes(inset_left, y + _TITLE + ph + _INSET_GAP, iw, ih)
                inset.imshow(picture[b:f, a:e], interpolation="none")
                inset.set_xticks([])
                inset.set_yticks([])
                for spine in inset.spines.values():
                    spine.set_edgecolor(INSET_COLORS[i % len(INSET_COLORS)])
                inset_left += iw + _INSET_GAP
            if panel == "labels":
                legend_ax = axes(left, y + _TITLE + ph + inset_h, pw, legend_h)
                legend_ax.set_axis_off()
                legend_ax.legend(
                    handles=[
                        Patch(color=np.asarray(LABEL_COLORS[code]) / 255.0, label=Label(code).name)
                        for code in present
                    ],
                    loc="upper left",
                    ncol=3,
                    fontsize=7,
                    frameon=False,
                    handlelength=1.0,
                    borderaxespad=0.0,
                )
            left += cell_width(panel) + _GAP
    if title:
        figure.suptitle(title, y=1.0 - 6 / fig_h, va="top")
    return figure


def _stats_table(ax: Any, stats: dict[str, dict[str, float]]) -> None:
    ax.set_axis_off()
    with_flip = all("mean_flip" in s for s in stats.values())  # absent: compared without FLIP
    rows = [
        [
            name,
            f"{s['pixels']:d}",
            f"{100 * s['fraction']:.2f}%",
            f"{s['mean_error']:.3g}",
            f"{s['max_error']:.3g}",
            *([f"{s['mean_flip']:.3f}"] if with_flip else []),
        ]
        for name, s in stats.items()
        if s["pixels"] > 0
    ]
    columns = ["label", "pixels", "of object", "mean error", "max error"]
    widths = [0.24, 0.14, 0.15, 0.16, 0.15]
    if with_flip:
        columns.append("mean FLIP")
        widths.append(0.16)
    table = ax.table(
        cellText=rows or [["(no pixels)"] + [""] * (len(columns) - 1)],
        colLabels=columns,
        colWidths=widths,
        loc="upper center",
        cellLoc="right",
    )
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1.0, 1.25)
