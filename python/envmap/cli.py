"""The ``envmap`` command line.

Every subcommand is a thin layer over the Python API. Errors on bad input print one line,
``envmap: error: <file or field>: <problem>``, to stderr and exit with status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Callable, Iterator, Sequence

from envmap.errors import EnvmapError

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    import envmap

    parser = argparse.ArgumentParser(
        prog="envmap", description=__doc__.splitlines()[0] if __doc__ else None
    )
    parser.add_argument("--version", action="version", version=f"envmap {envmap.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    _add_convert_command(sub)
    _add_info_command(sub)
    return parser


# ---- convert and info (environment maps) ----

_CUBE_LAYOUTS = ("cross", "vcross", "strip", "faces")
_SOURCE_LAYOUTS = ("auto", "latlong", "cross", "vcross", "strip", "faces", "sphere")


def _pixels(text: str) -> int:
    """argparse type: a size in pixels, at least 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a whole number of pixels, got {text!r}"
        ) from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1 pixel, got {value}")
    return value


def _add_convert_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "convert",
        help="convert an environment map between lat-long, cube and sphere layouts",
        description="Convert an environment map. Downsizing filters over each output texel's "
        "footprint (no aliasing); a progress bar appears when it takes more than a moment.",
    )
    p.add_argument("input", metavar="IN", help="input map (a path with {face} for six face files)")
    p.add_argument("output", metavar="OUT", help="output file (with {face} for --layout faces)")
    p.add_argument("--to", required=True, choices=("latlong", "cube", "sphere"))
    p.add_argument(
        "--size",
        required=True,
        type=_pixels,
        help="lat-long width (even; height = width / 2), cube face side or sphere-map side",
    )
    p.add_argument("--layout", choices=_CUBE_LAYOUTS, help="cube layout of OUT (default: cross)")
    p.add_argument(
        "--from-layout",
        choices=_SOURCE_LAYOUTS,
        default="auto",
        help="layout of IN (default: by shape)",
    )
    p.add_argument(
        "--mirror",
        action="store_true",
        help="IN's cube faces are mirrored left-right (as cmgen and py360convert write them)",
    )
    p.set_defaults(run=_run_convert)


@contextlib.contextmanager
def _progress_bar(description: str) -> Iterator[Callable[[float], None]]:
    """A tqdm bar on stderr fed by a fraction callback; shown only after half a second, on a tty."""
    from tqdm import tqdm

    with tqdm(
        total=100,
        desc=description,
        delay=0.5,
        disable=None,
        leave=False,
        file=sys.stderr,
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}",
    ) as bar:

        def update(fraction: float) -> None:
            step = round(100 * fraction) - bar.n
            if step > 0:
                bar.update(step)

        yield update


def _check_output(path: str) -> None:
    """Fails before a long conversion if OUT could not be written anyway."""
    from pathlib import Path

    from envmap.errors import EnvmapIOError
    from envmap.imageio import is_linear_format

    is_linear_format(path)  # raises InvalidInputError for an unsupported extension
    folder = Path(path).parent
    if not folder.is_dir():
        raise EnvmapIOError(f"{path}: cannot write: folder '{folder}' does not exist")


def _run_convert(args: argparse.Namespace) -> int:
    import envmap
    from envmap.errors import InvalidInputError

    if args.layout is not None and args.to != "cube":
        raise InvalidInputError(f"--layout {args.layout}: cube layouts apply only with --to cube")
    layout = (args.layout or "cross") if args.to == "cube" else None
    if (layout == "faces") != ("{face}" in args.output):
        raise InvalidInputError(
            f"{args.output}: a path with {{face}} goes with --layout faces, and only with it"
        )
    _check_output(args.output)
    source = envmap.load_envmap(args.input, layout=args.from_layout, mirror=args.mirror)
    with _progress_bar(f"{args.input} -> {args.to}") as progress:
        try:
            if args.to == "latlong":
                result = source.to_latlong(args.size, progress=progress)
            elif args.to == "cube":
                result = source.to_cube(args.size, progress=progress)
            else:
                result = source.to_sphere(args.size, progress=progress)
        except InvalidInputError as exc:
            raise InvalidInputError(f"--size {args.size}: {exc}") from None
    result.save(args.output, layout=layout)
    shape = "x".join(str(n) for n in result.data.shape)
    print(f"{args.output}: {args.to} map ({shape}{', ' + layout if layout else ''})")
    return 0


def _add_info_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "info",
        help="size, channels, detected layout and value range of an image file",
        description="Print an image's size, channels, the environment-map layout its shape "
        "suggests, and per channel the min, max and mean of its finite values and its count "
        "of NaN and infinite values (linear values, as envmap reads them).",
    )
    p.add_argument("file", metavar="FILE")
    p.set_defaults(run=_run_info)


def _run_info(args: argparse.Namespace) -> int:
    import numpy as np

    from envmap.imageio import imread_channels
    from envmap.maps import detect_layout

    image, names = imread_channels(args.file)
    height, width, channels = image.shape
    try:
        layout = detect_layout(width, height)
    except ValueError:
        layout = "none (not 2:1 lat-long, 4:3 cross, 3:4 vertical cross or 6:1 strip)"
    print(f"file      {args.file}")
    print(f"size      {width} x {height}")
    print(f"channels  {channels} ({', '.join(names)})")
    print(f"layout    {layout}")
    print(f"{'channel':<10}{'min':>14}{'max':>14}{'mean':>14}{'NaN':>10}{'Inf':>10}")
    for c, name in enumerate(names):
        values = image[..., c]
        finite = values[np.isfinite(values)]
        stats = (
            (finite.min(), finite.max(), finite.mean(dtype=np.float64))
            if finite.size
            else (np.nan,) * 3
        )
        row = "".join(f"{v:>14.6g}" for v in stats)
        print(f"{name:<10}{row}{np.isnan(values).sum():>10}{np.isinf(values).sum():>10}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the process exit status."""
    parser = _parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    try:
        return int(args.run(args) or 0)
    except (EnvmapError, OSError, ValueError) as exc:
        print(f"envmap: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("envmap: interrupted", file=sys.stderr)
        return 130
