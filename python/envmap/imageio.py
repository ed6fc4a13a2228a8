"""Image files: EXR, HDR, PNG, JPEG, TIFF and BMP through OpenImageIO's C++ library.

In memory every image is an H x W x C float32 numpy array of linear values. 8- and 16-bit
files are decoded with the exact sRGB curve on read (unless the file declares a linear or
gamma colour space); PNG, JPEG and BMP are written as 8-bit sRGB (rounded, clamped to
[0, 1]). EXR (float32), HDR (RGBE) and TIFF (float32) hold linear values unclamped.
Writes go to a temporary file renamed over the destination when complete, so a failed
write never leaves a partial file. The written format follows the extension:
``.exr .hdr .png .jpg .jpeg .tif .tiff .bmp``; reading goes by content, so any file
OpenImageIO opens reads whatever its name (``maketx``'s ``.tx``, a renamed TIFF).

Exposure and tone mapping (:func:`tonemap`, ``imwrite(..., exposure=, tonemap=)``) apply only
when an 8-bit file (PNG, JPEG, BMP) is written: every colour channel is multiplied by
``2**exposure`` (stops; ``"auto"`` puts the 99th-percentile luminance at 1), then the tone curve
maps it into [0, 1] (``clip`` min(c, 1); ``reinhard`` c / (1 + c); ``aces`` Narkowicz's fit;
``hable`` the Uncharted 2 filmic curve: ``cpp/envmap/image/tonemap.h`` states each), then the
sRGB curve encodes it. EXR, HDR and TIFF always stay linear: the values are written as given.

AOV files (``envmap render --aov``) are read back by :func:`read_aovs`, one array per AOV in
the order they were asked for, ``label``, ``flags`` and ``object_id`` as int32.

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
from envmap.names import check

__all__ = [
    "auto_exposure",
    "imread",
    "imread_channels",
    "imwrite",
    "is_linear_format",
    "read_aovs",
    "tonemap",
]

PathLike = Union[str, "os.PathLike[str]"]

Exposure = Union[float, str]
"""An exposure in stops (EV, a finite number), or ``"auto"``."""

# The AOVs stored as integer channels (EXR UINT holding int32 bits), and the header attribute
# that lists the AOVs in the order they were asked for (cpp/envmap/render/render_output.h).
_INTEGER_AOVS = frozenset({"label", "flags", "object_id"})
_AOV_ORDER_ATTRIBUTE = "envmap:aovs"


def imread(path: PathLike) -> np.ndarray:
    """Reads an image file as an H x W x C float32 array of linear values.

    C is the file's channel count (a grey PNG gives C = 1, RGBA gives 4), in the order
    OpenImageIO reports them (EXR: R, G, B, A first).
    """
    return imread_channels(path)[0]


def imread_channels(path: PathLike) -> tuple[np.ndarray, list[str]]:
    """Like :func:`imread`, also returning the name of each channel, in the same order.

    EXR files store channels sorted by name and OpenImageIO returns R, G, B, A first, then
    the others in that order, so look channels up by name (e.g. ``"depth"``,
    ``"normal.X"``), or read a render's AOVs with :func:`read_aovs`. 32-bit integer EXR
    channels come back as the float of the int32 they hold. Other formats name their channels
    R, G, B, A (or Y for grey).
    """
    image, names, _ = _core.read_image(os.fspath(path))
    return image, list(names)


def imwrite(
    path: PathLike,
    image: np.ndarray,
    channel_names: Sequence[str] | None = None,
    *,
    exposure: Exposure = 0.0,
    tonemap: str = "clip",
) -> None:
    """Writes an H x W (grey) or H x W x C float array of linear values to ``path``.

    ``channel_names`` (EXR only, one distinct name per channel, e.g. ``["R", "G", "B",
    "depth.Z"]``) defaults to Y | Y, A | R, G, B | R, G, B, A. PNG takes 1-4 channels,
    BMP 1, 3 or 4, JPEG 1 or 3, HDR 3 (or 1, stored as grey RGB); EXR and TIFF any number.

    ``exposure`` (stops, or ``"auto"``) and ``tonemap`` (``"clip"``, ``"reinhard"``,
    ``"aces"``, ``"hable"``) apply to PNG, JPEG and BMP only, as :func:`tonemap` states; the
    file then holds ``round(255 * srgb(tonemap(image)))``. EXR, HDR and TIFF stay linear: they
    ignore both and hold ``image`` exactly as given (EXR bit for bit).
    """
    array = np.asarray(image)
    if array.dtype.kind != "f":
        raise InvalidInputError(
            f"{os.fspath(path)}: image must be a float array of linear values, got dtype "
            f"{array.dtype} (convert 8-bit data with the sRGB curve first)"
        )
    names = [] if channel_names is None else [str(n) for n in channel_names]
    check("tone_curve", tonemap, "tonemap: ")
    _core.write_image(os.fspath(path), array, names, exposure=exposure, tonemap=tonemap)


def tonemap(image: np.ndarray, exposure: Exposure = 0.0, curve: str = "clip") -> np.ndarray:
    """The display values in [0, 1] that a PNG written by :func:`imwrite` encodes.

    Every colour channel is multiplied by ``2**exposure`` (``exposure`` in stops; ``"auto"``
    uses :func:`auto_exposure`), then mapped by ``curve``, per channel c (negatives and NaN
    become 0): ``clip`` min(c, 1); ``reinhard`` c / (1 + c); ``aces`` c (2.51 c + 0.03) /
    (c (2.43 c + 0.59) + 0.14) clamped to [0, 1]; ``hable`` h(2 c) / h(11.2) clamped, with
    Hable's filmic h (``cpp/envmap/image/tonemap.h``). Alpha (channel 2 of 2, 4 of 4) is left
    as is. The result is linear display values (not yet sRGB-encoded), an H x W x C float32
    array (H x W input gives C = 1). This is for 8-bit output only: EXR files stay linear.
    """
    check("tone_curve", curve, "curve: ")
    return _core.tonemap(np.asarray(image), exposure, curve)


def auto_exposure(image: np.ndarray) -> float:
    """The exposure (stops) ``"auto"`` uses: it puts the image's 99th-percentile luminance
    (nearest rank, Y = 0.2126 R + 0.7152 G + 0.0722 B over finite pixels) at 1; 0 for a black
    image."""
    return float(_core.auto_exposure(np.asarray(image)))


def read_aovs(path: PathLike) -> dict[str, np.ndarray]:
    """The image and AOVs of a render written by ``envmap render -o OUT --aov ...`` (or
    ``envmap-render``, or ``_core.write_render``).

    ``path`` is the render's image (``OUT``: its AOVs are read from ``<OUT without
    extension>.aovs.exr`` beside it, if that exists) or the ``.aovs.exr`` file itself. Returns
    ``{"image": H x W x 3 float32}`` (when ``path`` is the image) followed by one entry per AOV
    in the order they were asked for: H x W for depth (float32, +inf on a miss), H x W x 3 for
    normal, position and direction, H x W x 2 for uv (float32), and H x W int32 for
    ``label``, ``flags`` and ``object_id`` (-1 on a miss). The file stores those three as
    32-bit integer channels (EXR UINT holding the int32 bits: -1 is 0xFFFFFFFF).
    """
    fspath = os.fspath(path)
    out: dict[str, np.ndarray] = {}
    if fspath.endswith(".aovs.exr"):
        aov_file = fspath
    else:
        out["image"] = imread(fspath)[..., :3]
        aov_file = str(_core.aov_path(fspath))
        if not os.path.exists(aov_file):
            return out
    data, names, attributes = _core.read_image(aov_file)
    channels: dict[str, dict[str, int]] = {}
    for index, name in enumerate(names):
        aov, _, suffix = str(name).partition(".")
        channels.setdefault(aov, {})[suffix] = index
    listed = attributes.get(_AOV_ORDER_ATTRIBUTE)
    order = str(listed).split(",") if listed else list(channels)
    for aov in order:
        if aov not in channels:
            raise InvalidInputError(
                f"{aov_file}: header lists AOV {aov!r} but the file has no channel of it"
            )
        suffixes = channels[aov]
        if list(suffixes) == [""]:
            array = data[..., suffixes[""]]
        else:
            ordered = [s for s in ("X", "Y", "Z", "U", "V") if s in suffixes]
            array = data[..., [suffixes[s] for s in ordered]]
        array = np.ascontiguousarray(array)
        out[aov] = array.astype(np.int32) if aov in _INTEGER_AOVS else array
    return out


def is_linear_format(path: PathLike) -> bool:
    """True if envmap writes linear floats for the extension of ``path`` (EXR, HDR, TIFF)."""
    return bool(_core.is_linear_format(os.fspath(path)))
