"""Image files: EXR, HDR, PNG, JPEG, TIFF and BMP through OpenImageIO's C++ library.

In memory every image is an H x W x C float32 numpy array of linear values. 8- and 16-bit
files are decoded with the exact sRGB curve on read (unless the file declares a linear or
gamma colour space); PNG, JPEG and BMP are written as 8-bit sRGB (rounded, clamped to
[0, 1]). EXR (float32), HDR (RGBE) and TIFF (float32) hold linear values unclamped.
Writes go to a temporary file renamed over the destination when complete, so a failed
write never leaves a partial file. The written format follows the extension:
``.exr .hdr .png .jpg .jpeg .tif .tiff .bmp``; reading goes by content, so any file
OpenImageIO opens reads whatever its name (``maketx``'s ``.tx``, a renamed TIFF).

Errors: :class:`envmap.EnvmapFileNotFoundError` for a missing file,
:class:`envmap.EnvmapIOError` for an unreadable, corrupt or unwritable one (naming the file
and OpenImageIO's reason), :class:`envmap.InvalidInputError` for an unsupported extension to write,
array or channel count.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Union

import numpy as np

from envmap import _core
from envmap.errors import InvalidInputError

__all__ = ["imread", "imread_channels", "imwrite", "is_linear_format"]

PathLike = Union[str, "os.PathLike[str]"]


def imread(path: PathLike) -> np.ndarray:
    """Reads an image file as an H x W x C float32 array of linear values.

    C is the file's channel count (a grey PNG gives C = 1, RGBA gives 4), in the order
    OpenImageIO reports them (EXR: R, G, B, A first).
    """
    return imread_channels(path)[0]


def imread_channels(path: PathLike) -> tuple[np.ndarray, list[str]]:
    """Like :func:`imread`, also returning the channel names (e.g. ``"depth.Z"`` in an EXR)."""
    image, names = _core.read_image(os.fspath(path))
    return image, list(names)


def imwrite(path: PathLike, image: np.ndarray, channel_names: Sequence[str] | None = None) -> None:
    """Writes an H x W (grey) or H x W x C float array of linear values to ``path``.

    ``channel_names`` (EXR only, one distinct name per channel, e.g. ``["R", "G", "B",
    "depth.Z"]``) defaults to Y | Y, A | R, G, B | R, G, B, A. PNG takes 1-4 channels,
    BMP 1, 3 or 4, JPEG 1 or 3, HDR 3 (or 1, stored as grey RGB); EXR and TIFF any number.
    """
    array = np.asarray(image)
    if array.dtype.kind != "f":
        raise InvalidInputError(
            f"{os.fspath(path)}: image must be a float array of linear values, got dtype "
            f"{array.dtype} (convert 8-bit data with the sRGB curve first)"
        )
    names = [] if channel_names is None else [str(n) for n in channel_names]
    _core.write_image(os.fspath(path), array, names)


def is_linear_format(path: PathLike) -> bool:
    """True if envmap writes linear floats for the extension of ``path`` (EXR, HDR, TIFF)."""
    return bool(_core.is_linear_format(os.fspath(path)))
