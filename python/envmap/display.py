"""How envmap's objects show themselves: short ``repr`` s and Jupyter's rich displays.

- Every environment map kind: ``repr`` with its kind, shape, layout and value range (never the
  texels); ``_repr_png_`` a tone-mapped lat-long thumbnail :data:`THUMBNAIL_WIDTH` texels wide
  (``to_latlong``, automatic exposure: maps are HDR, often far from 1).
- :class:`envmap.RenderResult`: ``_repr_png_`` the image as ``save`` writes a PNG by default
  (0 EV, ``clip``), shrunk by an integer stride to at most :data:`THUMBNAIL_WIDTH` pixels wide.
- :class:`envmap.Comparison`: ``_repr_html_`` thumbnails of both renders, the error, FLIP and
  label maps (the colours of :mod:`envmap.plot`), the legend of the labels present and the
  stats table.

:func:`install` attaches the map methods to the classes of the C++ core (done on import of
:mod:`envmap.environment_maps`).
"""

from __future__ import annotations

import base64
import html
import io
import math
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from envmap.compare import Comparison
    from envmap.render import RenderResult

__all__ = ["THUMBNAIL_WIDTH", "comparison_html", "install", "map_png", "png_bytes", "render_png"]

THUMBNAIL_WIDTH = 256
"""The widest thumbnail, in pixels."""


def png_bytes(colors: np.ndarray) -> bytes:
    """An 8-bit RGB PNG of H x W x 3 display colours in [0, 1] (already sRGB-encoded)."""
    from PIL import Image

    codes = np.round(np.clip(np.asarray(colors, np.float64)[..., :3], 0.0, 1.0) * 255)
    buffer = io.BytesIO()
    Image.fromarray(codes.astype(np.uint8), "RGB").save(buffer, format="png")
    return buffer.getvalue()


def _stride(image: np.ndarray) -> np.ndarray:
    """``image`` shrunk by the smallest integer stride that makes it fit THUMBNAIL_WIDTH."""
    step = max(1, math.ceil(image.shape[1] / THUMBNAIL_WIDTH))
    return image[::step, ::step]


def _rgb(image: np.ndarray) -> np.ndarray:
    """H x W x 3 of an image with 1..4 channels (grey repeated; alpha dropped)."""
    image = np.asarray(image)
    if image.ndim == 2:
        image = image[..., None]
    channels = image.shape[2]
    if channels in (1, 2):
        return np.repeat(image[..., :1], 3, axis=2)
    return image[..., :3]


def map_png(environment: Any) -> bytes:
    """The lat-long thumbnail of an environment map, tone-mapped with automatic exposure."""
    from envmap.plot import tonemap

    latlong = _rgb(environment.to_latlong(THUMBNAIL_WIDTH).data)
    return png_bytes(tonemap(np.ascontiguousarray(latlong, np.float32), "auto"))


def render_png(result: RenderResult) -> bytes:
    """The thumbnail of a render: 0 EV, ``clip``, sRGB (as its default PNG)."""
    from envmap.plot import tonemap

    return png_bytes(tonemap(_stride(result.image)))


def _map_repr(environment: Any) -> str:
    data = np.asarray(environment.data)
    finite = data[np.isfinite(data)]
    low, high = (float(finite.min()), float(finite.max())) if finite.size else (math.nan, math.nan)
    shape = "x".join(str(n) for n in environment.shape)
    extra = ""
    if getattr(environment, "scale", 1.0) != 1.0:
        extra = f", scale={environment.scale:g}"
    return (
        f"{type(environment).__name__}({shape}, layout={environment.layout}, "
        f"range=[{low:.4g}, {high:.4g}]{extra})"
    )


def install() -> None:
    """Gives every map class of the core its ``__repr__`` and ``_repr_png_``."""
    from envmap import _core

    for name in ("LatLongMap", "CubeMap", "SphereMap", "AngularMap", "FisheyeMap",
                 "DualFisheyeMap"):  # fmt: skip
        cls = getattr(_core, name)
        cls.__repr__ = _map_repr
        cls._repr_png_ = map_png


def _img(colors: np.ndarray, caption: str) -> str:
    data = base64.b64encode(png_bytes(_stride(colors))).decode("ascii")
    return (
        '<figure style="display:inline-block;margin:2px 6px 2px 0;text-align:center">'
        f'<img src="data:image/png;base64,{data}" style="image-rendering:pixelated" '
        f'alt="{html.escape(caption)}"><figcaption style="font-size:11px">'
        f"{html.escape(caption)}</figcaption></figure>"
    )


def comparison_html(c: Comparison) -> str:
    """Jupyter's HTML of a comparison: thumbnails, legend, stats table."""
    from envmap.compare import LABEL_MEANINGS, Label
    from envmap.plot import LABEL_COLORS, error_colors, flip_colors, label_colors, tonemap

    height, width = c.labels.shape
    parts = [
        f"<div><b>Comparison</b> {width} × {height}, {c.object_pixels} object pixels<br>",
        _img(tonemap(c.envmap), "envmap"),
        _img(tonemap(c.raytrace), "raytrace"),
        _img(error_colors(c.error), "error (log, 1e-4 to 1)"),
        *([] if c.flip is None else [_img(flip_colors(c.flip), "HDR-FLIP (0 to 1)")]),
        _img(label_colors(c.labels), "labels"),
        '<table style="font-size:12px"><tr><th></th><th>label</th><th>pixels</th>'
        "<th>of object</th><th>mean error</th><th>max error</th>"
        + ("" if c.flip is None else "<th>mean FLIP</th>")
        + "</tr>",
    ]
    for label in Label:
        s = c.stats[label.name]
        if not s["pixels"]:
            continue
        color = ",".join(str(v) for v in LABEL_COLORS[int(label)])
        parts.append(
            f'<tr title="{html.escape(LABEL_MEANINGS.get(label, ""))}">'
            f'<td style="background:rgb({color});width:12px"></td><td>{label.name}</td>'
            f"<td>{s['pixels']}</td><td>{100 * s['fraction']:.2f}%</td>"
            f"<td>{s['mean_error']:.4g}</td><td>{s['max_error']:.4g}</td>"
            + ("" if c.flip is None else f"<td>{s['mean_flip']:.4f}</td>")
            + "</tr>"
        )
    parts.append("</table></div>")
    return "".join(parts)
