"""The interactive report of a comparison: one self-contained HTML file (``report.html``).

:func:`report_html` writes the page of ``report_page.html`` (beside this module) with the
comparison's arrays embedded as base64 little-endian raw arrays (float32 renders, error and
FLIP, if computed; uint8 labels; uint32 flags), so the page computes every colour itself and its hover
read-out shows the exact stored values. The page loads nothing: no script, style, font or image
from anywhere else (a ``Content-Security-Policy`` of ``default-src 'none'`` makes the browser
refuse any request). What it offers is described in docs/report.md.

The tone curves in the page's script state the formulas of ``cpp/envmap/image/tonemap.h``; the
heat maps use lookup tables of 256 entries sampled from matplotlib's colour maps (the same
:data:`envmap.plot.ERROR_CMAP` / :data:`envmap.plot.FLIP_CMAP` and scales as ``error.png`` and
``flip.png``).
"""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from envmap.compare import Comparison

__all__ = ["CONTENT_POLICY", "data_uri", "report_html"]

_PLACEHOLDER = "/*@REPORT_DATA@*/null"

CONTENT_POLICY = (
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:"
)
"""The Content-Security-Policy of envmap's pages: inline script and style, images only from
data: URIs, nothing else from anywhere (the browser refuses any request)."""


def _b64(array: np.ndarray, dtype: str) -> str:
    little = np.ascontiguousarray(array, dtype=np.dtype(dtype).newbyteorder("<"))
    return base64.b64encode(little.tobytes()).decode("ascii")


def data_uri(content: bytes, mime: str = "image/png") -> str:
    """``content`` as a data: URI, for an image embedded in a page."""
    return f"data:{mime};base64," + base64.b64encode(content).decode("ascii")


def _lut(cmap: str) -> list[list[int]]:
    """The 256 entries of a matplotlib colour map as 8-bit sRGB colours; position p in [0, 1]
    reads entry min(255, floor(256 p)), as matplotlib does."""
    from matplotlib import colormaps

    colors = colormaps[cmap](np.arange(256))[:, :3]
    return np.round(colors * 255).astype(int).tolist()


def report_data(c: Comparison, title: str | None, exposure: float, tonemap: str) -> dict[str, Any]:
    """What the page's script reads: sizes, names, colours, stats and the base64 arrays."""
    from envmap.compare import LABEL_MEANINGS, Label
    from envmap.names import names
    from envmap.plot import ERROR_CMAP, ERROR_RANGE, FLIP_CMAP, LABEL_COLORS

    height, width = c.labels.shape
    return {
        "title": title or "envmap compare",
        "width": width,
        "height": height,
        "exposure": float(exposure),
        "tonemap": tonemap,
        "toneCurves": list(names("tone_curve")),
        "labels": [
            {
                "code": int(label),
                "name": label.name,
                "meaning": LABEL_MEANINGS.get(label, ""),
                "color": list(LABEL_COLORS[int(label)]),
            }
            for label in Label
        ],
        "statFields": list(c.stat_fields),
        "hasFlip": c.flip is not None,
        "hasParts": c.prefilter_error is not None,
        "stats": c.stats,
        "errorRange": list(ERROR_RANGE),
        "errorLut": _lut(ERROR_CMAP),
        "flipLut": _lut(FLIP_CMAP),
        "arrays": {
            "envmap": _b64(c.envmap[..., :3], "float32"),
            "raytrace": _b64(c.raytrace[..., :3], "float32"),
            "error": _b64(c.error, "float32"),
            **({} if c.flip is None else {"flip": _b64(c.flip, "float32")}),
            "labels": _b64(c.labels, "uint8"),
            "flags": _b64(c.flags, "uint32"),
            **(
                {}
                if c.prefilter_error is None or c.visibility_error is None
                else {
                    "prefilter": _b64(c.prefilter_error, "float32"),
                    "visibility": _b64(c.visibility_error, "float32"),
                }
            ),
        },
    }


def report_html(
    c: Comparison, title: str | None = None, exposure: float = 0.0, tonemap: str = "clip"
) -> str:
    """The report page of ``c``, starting at ``exposure`` (stops) and ``tonemap``."""
    page = (Path(__file__).parent / "report_page.html").read_text(encoding="utf-8")
    data = json.dumps(report_data(c, title, exposure, tonemap), separators=(",", ":"))
    # Inside <script>, "</" must not appear: JSON allows "<\/" for it.
    data = data.replace("</", "<\\/")
    page = page.replace("@CONTENT_POLICY@", CONTENT_POLICY)
    page = page.replace("@REPORT_TITLE@", html.escape(title or "envmap compare"))
    return page.replace(_PLACEHOLDER, data)
