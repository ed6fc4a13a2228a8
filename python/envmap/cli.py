"""The ``envmap`` command line.

Every subcommand is a thin layer over the Python API. Errors on bad input print one line,
``envmap: error: <file or field>: <problem>``, to stderr and exit with status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from envmap.errors import EnvmapError
from envmap.figure import LAYOUTS, PANELS
from envmap.names import names

if TYPE_CHECKING:
    from envmap.render import RenderOptions
    from envmap.scene import Camera

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    import envmap

    parser = argparse.ArgumentParser(
        prog="envmap",
        description="Environment maps, an Embree ray caster, and a per-pixel comparison of "
        "environment mapping with ray tracing.",
        epilog="Run 'envmap COMMAND --help' for a command's options.",
    )
    parser.add_argument("--version", action="version", version=f"envmap {envmap.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    _add_convert_command(sub)
    _add_prefilter_command(sub)
    _add_info_command(sub)
    _add_render_command(sub)
    _add_demo_command(sub)
    _add_compare_command(sub)
    _add_capture_command(sub)
    _add_export_command(sub)
    _add_sweep_command(sub)
    return parser


# ---- convert and info (environment maps) ----

# The file layouts that hold a cube map (all but the flat ones), and what a source file may be.
_FLAT_LAYOUTS = ("latlong", "sphere", "angular", "fisheye", "dual-fisheye")
_CUBE_LAYOUTS = tuple(n for n in names("file_layout") if n not in _FLAT_LAYOUTS)
_SOURCE_LAYOUTS = ("auto", *names("file_layout"))


def _at_least_one(unit: str) -> Callable[[str], int]:
    """argparse type: a whole number >= 1 of `unit` (the word in its error messages)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected a whole number of {unit}s, got {text!r}"
            ) from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"must be at least 1 {unit}, got {value}")
        return value

    parse.__name__ = f"{unit} count"  # what argparse calls the type in its own messages
    return parse


_pixels = _at_least_one("pixel")
_samples = _at_least_one("sample per pixel")
_bounces = _at_least_one("bounce")
_texels = _at_least_one("texel")


def _rotation(text: str) -> dict[str, list[float]]:
    """argparse type: DEG,AX,AY,AZ as one step of a scene file's transform list."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 4 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(
            f"expected DEG,AX,AY,AZ (four finite numbers, e.g. 90,0,1,0), got {text!r}"
        )
    if values[1:] == [0.0, 0.0, 0.0]:
        raise argparse.ArgumentTypeError(f"the axis must be non-zero, got {text!r}")
    return {"rotate": values}


def _scale(text: str) -> float:
    """argparse type: an intensity scale, finite and >= 0."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, got {text!r}")
    return value


def _exposure(text: str) -> float | str:
    """argparse type: an exposure in stops (a finite number) or ``auto``."""
    import math

    if text == "auto":
        return text
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(
            f'expected a finite number of stops (EV) or "auto", got {text!r}'
        )
    return value


def _add_tone_options(p: argparse.ArgumentParser, what: str = "PNG/JPEG/BMP output") -> None:
    """--exposure EV|auto and --tonemap CURVE (envmap.tonemap); EXR/HDR/TIFF stay linear."""
    p.add_argument(
        "--exposure",
        type=_exposure,
        metavar="EV|auto",
        help=f"exposure in stops for {what}, or auto (99th-percentile luminance -> 1); "
        "linear files (EXR, HDR, TIFF) are never changed (default 0)",
    )
    p.add_argument(
        "--tonemap",
        choices=names("tone_curve"),
        help=f"tone curve for {what} (default clip)",
    )


def _tone(args: argparse.Namespace) -> dict[str, Any]:
    """The exposure= and tonemap= keywords of the flags given (defaults otherwise)."""
    exposure = args.exposure if args.exposure is not None else 0.0
    return {"exposure": exposure, "tonemap": args.tonemap or "clip"}


def _note_if_linear(args: argparse.Namespace, path: str) -> None:
    """A note on stderr when --exposure/--tonemap were given for a linear (EXR/HDR/TIFF) file."""
    from envmap.imageio import is_linear_format

    if (args.exposure is not None or args.tonemap is not None) and is_linear_format(path):
        print(
            f"envmap: note: {path} is a linear format; --exposure and --tonemap apply only to "
            "PNG/JPEG/BMP and are ignored",
            file=sys.stderr,
        )


def _tone_mapped_map(source: Any, args: argparse.Namespace) -> Any:
    """The map with --exposure/--tonemap applied to its texels (envmap.tonemap), for an 8-bit
    OUT; the map itself otherwise. Auto exposure looks at all of its texels (all six faces)."""
    import numpy as np

    from envmap import environment_maps as maps
    from envmap.imageio import auto_exposure, tonemap

    tone = _tone(args)
    if tone == {"exposure": 0.0, "tonemap": "clip"}:
        return source
    data = np.asarray(source.data)
    flat = data.reshape(-1, data.shape[-2], data.shape[-1])
    stops = auto_exposure(flat) if tone["exposure"] == "auto" else tone["exposure"]
    mapped = tonemap(flat, stops, tone["tonemap"]).reshape(data.shape)
    if isinstance(source, maps.CubeMap):
        return maps.CubeMap(mapped)
    if isinstance(source, maps.SphereMap):
        return maps.SphereMap(mapped, view=source.view)
    if isinstance(source, maps.AngularMap):
        return maps.AngularMap(mapped)
    if isinstance(source, (maps.FisheyeMap, maps.DualFisheyeMap)):
        return type(source)(mapped, fov=source.fov)
    return maps.LatLongMap(mapped)


def _save_map(source: Any, args: argparse.Namespace, layout: str | None, **save: Any) -> None:
    """Saves a map to args.output, tone-mapped for 8-bit files (the faces of a {face} path
    share one extension); `save` goes to the map's save()."""
    from envmap.imageio import is_linear_format

    _note_if_linear(args, args.output)
    linear = is_linear_format(args.output.replace("{face}", "face"))
    mapped = source if linear else _tone_mapped_map(source, args)
    mapped.save(args.output, layout=layout, **save)


def _add_convert_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "convert",
        help="convert an environment map between lat-long, cube, sphere, angular and fisheye "
        "layouts",
        description="Convert an environment map. Downsizing filters over each output texel's "
        "footprint (no aliasing); a progress bar appears when it takes more than a moment.",
    )
    p.add_argument(
        "input",
        metavar="IN",
        help="input map (a path with {face} for six face files), or a built-in: "
        + ", ".join(f"builtin:{n}" for n in names("builtin_environment")),
    )
    p.add_argument("output", metavar="OUT", help="output file (with {face} for --layout faces)")
    p.add_argument("--to", required=True, choices=names("map_layout"), help="kind of map to make")
    p.add_argument(
        "--size",
        required=True,
        type=_pixels,
        help="lat-long width (even; height = width / 2), cube face side, sphere, angular or "
        "fisheye map side, or dual-fisheye height (width = 2 x size)",
    )
    p.add_argument(
        "--fov",
        type=float,
        default=None,
        help="field of view in degrees of OUT with --to fisheye (default 180) or dual-fisheye "
        "(default 190)",
    )
    p.add_argument(
        "--from-fov",
        type=float,
        default=None,
        help="field of view in degrees of IN with --from-layout fisheye (default 180) or "
        "dual-fisheye (default 190)",
    )
    p.add_argument(
        "--layout",
        choices=_CUBE_LAYOUTS,
        help="cube layout of OUT (default: faces if OUT has {face}, else cross)",
    )
    p.add_argument(
        "--from-layout",
        choices=_SOURCE_LAYOUTS,
        default="auto",
        help="layout of IN (default: by shape)",
    )
    p.add_argument(
        "--mirror",
        action="store_true",
        help="IN's cube faces are mirrored left-right (as cmgen writes them)",
    )
    p.add_argument(
        "--mirror-output",
        action="store_true",
        help="write OUT's cube faces mirrored left-right (as cmgen reads them)",
    )
    p.add_argument(
        "--convention",
        choices=("opengl", "py360convert"),
        default="opengl",
        help="cube-face arrangement of IN and OUT: opengl (as stored) or py360convert (its "
        "dice cross and horizon strip: faces mirrored, F R B L U D = +Z -X -Z +X +Y -Y)",
    )
    p.add_argument(
        "--rotate",
        metavar="DEG,AX,AY,AZ",
        type=_rotation,
        action="append",
        default=[],
        help="rotate the environment by DEG degrees about axis (AX, AY, AZ), counter-clockwise "
        "seen from the axis tip (glRotate); repeatable, composed as a scene file's to_world list "
        "(the first outermost); baked into OUT by resampling",
    )
    p.add_argument(
        "--scale",
        metavar="S",
        type=_scale,
        default=1.0,
        help="multiply the radiance by S (finite, >= 0); baked into OUT",
    )
    _add_tone_options(p)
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
        problem = "is not a folder" if folder.exists() else "does not exist"
        raise EnvmapIOError(f"{path}: cannot write: folder '{folder}' {problem}")


# A built-in read as convert's input is made at this lat-long width, sharper than any --size
# a conversion from it asks for in practice (cube faces of 512).
_BUILTIN_SOURCE_WIDTH = 2048


def _source_map(args: argparse.Namespace) -> object:
    """convert's IN: a file, or ``builtin:NAME`` made as a scene file's environment makes it."""
    import envmap
    from envmap.names import check
    from envmap.scene_io import make_environment

    if args.input.startswith("builtin:"):
        name = check("builtin_environment", args.input[len("builtin:") :], "IN: ")
        return make_environment(name, width=_BUILTIN_SOURCE_WIDTH)
    return envmap.load_envmap(
        args.input,
        layout=args.from_layout,
        mirror=args.mirror,
        fov=args.from_fov,
        convention=args.convention,
    )


def _run_convert(args: argparse.Namespace) -> int:
    from envmap.errors import InvalidInputError

    if args.layout is not None and args.to != "cube":
        raise InvalidInputError(f"--layout {args.layout}: cube layouts apply only with --to cube")
    faces = "{face}" in args.output
    layout = (args.layout or ("faces" if faces else "cross")) if args.to == "cube" else None
    if (layout == "faces") != faces:
        raise InvalidInputError(
            f"{args.output}: a path with {{face}} goes with --layout faces, and only with it"
        )
    if args.fov is not None and args.to not in ("fisheye", "dual-fisheye"):
        raise InvalidInputError(f"--fov {args.fov}: applies only with --to fisheye or dual-fisheye")
    _check_output(args.output)
    try:
        source = _source_map(args)
    except InvalidInputError as exc:
        if args.from_layout == "auto" and "cannot tell the environment-map layout" in str(exc):
            raise InvalidInputError(f"{exc}; give IN's layout with --from-layout") from None
        raise
    if not args.input.startswith("builtin:"):
        _note_display_referred(args.input)
    if args.rotate or args.scale != 1.0:
        try:
            source = source.transformed(to_world=args.rotate or None, scale=args.scale)
        except InvalidInputError as exc:
            raise InvalidInputError(f"--rotate/--scale: {exc}") from None
    with _progress_bar(f"{args.input} -> {args.to}") as progress:
        try:
            if args.to == "latlong":
                result = source.to_latlong(args.size, progress=progress)
            elif args.to == "cube":
                result = source.to_cube(args.size, progress=progress)
            elif args.to == "angular":
                result = source.to_angular(args.size, progress=progress)
            elif args.to == "fisheye":
                fov = 180.0 if args.fov is None else args.fov
                result = source.to_fisheye(args.size, fov, progress=progress)
            elif args.to == "dual-fisheye":
                fov = 190.0 if args.fov is None else args.fov
                result = source.to_dual_fisheye(args.size, fov, progress=progress)
            else:
                result = source.to_sphere(args.size, progress=progress)
        except InvalidInputError as exc:
            raise InvalidInputError(f"--size {args.size}: {exc}") from None
    if args.mirror_output and args.to != "cube":
        raise InvalidInputError("--mirror-output: applies only with --to cube")
    _save_map(result, args, layout, mirror=args.mirror_output, convention=args.convention)
    shape = "x".join(str(n) for n in result.data.shape)
    print(f"{args.output}: {args.to} map ({shape}{', ' + layout if layout else ''})")
    return 0


def _note_display_referred(path: str) -> None:
    """One line on stderr when `path` is an 8-bit (display-referred) file: envmap decoded it."""
    from envmap.environment_maps import display_referred_note

    note = display_referred_note(path)
    if note:
        print(f"note: {note}", file=sys.stderr)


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

    from envmap.environment_maps import detect_layout
    from envmap.imageio import imread_channels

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


# ---- options shared by render, compare and capture ----

_TRACE_KEYS = ("filter", "spp", "threads", "max_depth", "fresnel", "seed")


def _add_trace_options(p: argparse.ArgumentParser, *, image_size: bool = True) -> None:
    """--filter, --spp, --max-depth, --threads (and --width, --height when image_size)."""
    p.add_argument("--filter", choices=names("filter"))
    if image_size:
        p.add_argument("--width", type=_pixels)
        p.add_argument("--height", type=_pixels)
    p.add_argument("--spp", type=_samples, help="samples per pixel")
    p.add_argument("--max-depth", type=_bounces, help="raytrace mode: most bounces (default 8)")
    p.add_argument("--threads", type=int, help="worker threads (0 = all)")
    p.add_argument(
        "--fresnel",
        choices=names("fresnel"),
        help="raytrace mode, glass: split (both lobes, deterministic; default) or sample (one, "
        "with probability F, as Mitsuba and pbrt)",
    )
    p.add_argument(
        "--seed",
        type=int,
        help="raytrace mode with --fresnel sample or rough materials: the random seed",
    )


def _overridden(
    settings: dict, camera: Camera, args: argparse.Namespace, declared: Any = None
) -> tuple[Camera, RenderOptions]:
    """The scene file's camera and settings with the flags given applied, as envmap-render
    applies its own (``cpp/envmap/render/overrides.h``): ``declared`` (the file's probe) is kept
    in envmap mode only."""
    from envmap import _core
    from envmap.render import RenderOptions

    flags = {
        k: getattr(args, k, None)
        for k in ("mode", "filter", "spp", "threads", "max_depth", "fresnel", "seed")
    }
    return _core.apply_overrides(
        camera,
        RenderOptions(**settings),
        None if declared is None else declared.probe,
        aovs=getattr(args, "aov", None),
        width=getattr(args, "width", None),
        height=getattr(args, "height", None),
        **flags,
    )


def _trace_options(options: RenderOptions) -> dict[str, Any]:
    """The filter/spp/threads/max_depth keyword arguments of compare and capture."""
    return {k: getattr(options, k) for k in _TRACE_KEYS}


# ---- render and demo (scenes) ----


def _add_render_command(sub: argparse._SubParsersAction) -> None:
    from envmap.render import AOVS, MODES

    p = sub.add_parser(
        "render",
        help="render a scene file (JSON) to an image",
        description="Render a scene file (docs/scene-format.md); flags override its settings. "
        "AOVs go beside the image in one multi-channel EXR, <OUT without extension>.aovs.exr.",
    )
    p.add_argument("scene", metavar="SCENE.json")
    p.add_argument(
        "-o", "--output", required=True, metavar="OUT", help=".exr (linear) or .png (sRGB)"
    )
    p.add_argument("--mode", choices=MODES)
    _add_trace_options(p)
    p.add_argument(
        "--aov",
        action="append",
        metavar="NAME",
        choices=AOVS,
        help="auxiliary output to write (repeatable; kept in this order in the AOV file, read "
        "back by envmap.read_aovs)",
    )
    _add_tone_options(p, "a PNG/JPEG/BMP OUT")
    p.set_defaults(run=_run_render)


def _run_render(args: argparse.Namespace) -> int:
    from envmap import _core
    from envmap.errors import InvalidInputError
    from envmap.render import render
    from envmap.scene_io import load_scene

    _check_output(args.output)
    loaded = load_scene(args.scene)
    scene, camera, settings = loaded
    camera, options = _overridden(settings, camera, args, loaded.probe)
    if options.mode == "compare":
        raise InvalidInputError(
            f'{args.scene}: /render/mode is "compare", which makes two renders and their '
            f"comparison: run 'envmap compare {args.scene} -o FOLDER', or render one mode with --mode"
        )
    _note_if_linear(args, args.output)
    with _progress_bar(f"render {args.scene}") as progress:
        result = render(scene, camera, options, progress=progress)
    # The AOVs in the order asked for (then any others the scene file asked for).
    asked = list(dict.fromkeys(args.aov or ()))
    order = [*asked, *(name for name in result.aovs if name not in asked)]
    aovs = {name: result.aovs[name] for name in order if name in result.aovs}
    for path in _core.write_render(args.output, result.image, aovs, **_tone(args)):
        print(path)
    return 0


def _add_demo_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo",
        help="render the built-in scenes, a contact sheet and environment previews",
        description="Render the report's pictures (envmap.builtin_scenes) as PNG + EXR, a contact sheet "
        "and cube-cross / sphere-map previews of the built-in environments.",
    )
    p.add_argument("--output", default="demo-output", metavar="DIR", help="(default: demo-output)")
    p.add_argument(
        "--quick", action="store_true", help="small images (128 x 128), for a fast check"
    )
    p.set_defaults(run=_run_demo)


def _run_demo(args: argparse.Namespace) -> int:
    import time

    from envmap.demo import run_demo

    start = time.perf_counter()
    files = run_demo(args.output, quick=args.quick)
    print(f"{len(files)} files in {args.output} ({time.perf_counter() - start:.1f} s)")
    return 0


# ---- compare (envmap mode against raytrace mode) ----


def _add_compare_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "compare",
        help="compare envmap mode with raytrace mode pixel by pixel, with labels and stats",
        description="Render a scene file in envmap and raytrace mode with the same samples and "
        "filter and write DIR/envmap.exr, raytrace.exr, envmap.png, raytrace.png, error.png "
        "(log heat map, 1e-4 to 1), flip.png (HDR-FLIP; not with --no-flip), labels.png, stats.json, report.png and "
        "report.html (interactive, self-contained); print the per-label stats. With --figure, "
        "also write a figure of the chosen --panels (PDF, SVG or PNG). With --probe-at, the "
        "envmap mode reads a probe captured there (optionally parallax-corrected) instead of "
        "the scene's environment.",
    )
    p.add_argument("scene", metavar="SCENE.json")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output folder")
    _add_trace_options(p)
    p.add_argument("--probe-at", metavar="X,Y,Z", help="capture a probe at this point")
    p.add_argument("--probe-size", type=_texels, default=128, help="probe cube face size")
    p.add_argument("--parallax", choices=names("parallax"), default="none")
    p.add_argument(
        "--proxy",
        metavar="NUMBERS",
        help="box: X0,Y0,Z0,X1,Y1,Z1; sphere: CX,CY,CZ,R",
    )
    _add_tone_options(
        p, "envmap.png, raytrace.png and the report (auto: from the raytrace render, used for both)"
    )
    p.add_argument(
        "--no-flip",
        dest="flip",
        action="store_false",
        help="skip HDR-FLIP (most of a small comparison's time): no flip.png, no mean FLIP",
    )
    p.add_argument(
        "--decompose",
        dest="decompose",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="split the error into its prefilter and visibility parts (a third render; default: "
        "on for scenes with rough or Diffuse/Phong objects; --no-decompose: off)",
    )
    p.add_argument("--figure", metavar="FILE", help="also write a figure: .pdf, .svg or .png")
    p.add_argument(
        "--panels",
        metavar="LIST",
        help=f"the figure's panels, comma-separated, of {','.join(PANELS)} (default: all; "
        "flip not with --no-flip)",
    )
    p.add_argument("--layout", choices=LAYOUTS, default="row", help="the figure's layout")
    p.add_argument("--crop", metavar="X0,Y0,X1,Y1", help="the figure shows these pixels only")
    p.set_defaults(run=_run_compare)


def _numbers(text: str, count: int, flag: str) -> list[float]:
    """`count` comma-separated finite numbers, or InvalidInputError naming the flag."""
    import math

    from envmap.errors import InvalidInputError

    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise InvalidInputError(f"{flag} {text}: expected {count} comma-separated finite numbers")
    return values


def _run_compare(args: argparse.Namespace) -> int:
    from envmap.compare import compare
    from envmap.errors import InvalidInputError
    from envmap.probe import Probe, capture
    from envmap.scene_io import load_scene

    if args.probe_at is None and (args.parallax != "none" or args.proxy is not None):
        raise InvalidInputError("--parallax and --proxy need --probe-at (the capture point)")
    if args.parallax != "none" and args.proxy is None:
        shape = "X0,Y0,Z0,X1,Y1,Z1 (its corners)" if args.parallax == "box" else "CX,CY,CZ,R"
        raise InvalidInputError(
            f"--parallax {args.parallax} needs --proxy {shape}: the {args.parallax} that the "
            "probe's lookups are corrected against"
        )
    if args.parallax == "none" and args.proxy is not None:
        raise InvalidInputError("--proxy needs --parallax box or sphere (the proxy's shape)")
    crop = None
    if args.figure is not None:  # the figure's flags are checked before anything is rendered
        from envmap.figure import parse_panels

        if os.path.splitext(args.figure)[1].lower() not in (".pdf", ".svg", ".png"):
            raise InvalidInputError(f"--figure {args.figure}: expected a .pdf, .svg or .png file")
        if args.panels is not None and "flip" in parse_panels(args.panels, "--panels: "):
            if not args.flip:
                raise InvalidInputError("--panels flip needs FLIP: leave out --no-flip")
        if args.crop is not None:
            crop = [int(v) for v in _numbers(args.crop, 4, "--crop")]
    loaded = load_scene(args.scene)
    scene, camera, settings = loaded
    declared = loaded.probe
    camera, overridden = _overridden(settings, camera, args)
    options = _trace_options(overridden)
    probe = None if declared is None else declared.probe  # --probe-at replaces the declared one
    if args.probe_at is not None:
        at = _numbers(args.probe_at, 3, "--probe-at")
        proxy = None
        if args.parallax == "box":
            v = _numbers(args.proxy, 6, "--proxy")
            proxy = (tuple(v[:3]), tuple(v[3:]))
        elif args.parallax == "sphere":
            v = _numbers(args.proxy, 4, "--proxy")
            proxy = (tuple(v[:3]), v[3])
        with _progress_bar(f"capture probe at {args.probe_at}") as progress:
            cube = capture(
                scene,
                at,
                args.probe_size,
                max_depth=options.get("max_depth", 8),
                filter=options.get("filter", "bilinear"),
                progress=progress,
            )
        probe = Probe(cube, at, args.parallax, proxy)
    with _progress_bar(f"compare {args.scene}") as progress:
        result = compare(
            scene,
            camera,
            probe=probe,
            progress=progress,
            flip=args.flip,
            decompose=args.decompose,
            **options,
        )
    title = f"{args.scene}" + ("" if probe is None else f" (probe, parallax {probe.parallax})")
    if args.figure is not None:
        tone = _tone(args)
        figure = result.figure(title, tone["exposure"], tone["tonemap"], panels=args.panels,
                               crop=crop, layout=args.layout)  # fmt: skip
    for path in result.save(args.output, title=title, **_tone(args)):
        print(path)
    if args.figure is not None:
        from envmap.compare import _write_atomic

        print(_write_atomic(Path(args.figure), figure))
    print(result.table())
    return 0


# ---- capture (a reflection probe's cube map) ----


def _add_capture_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "capture",
        help="capture the cube map a reflection probe at a point holds (raytraced)",
        description="Raytrace the six 90-degree views of a scene file from a point into a cube "
        "map (envmap.capture), by default without the scene's role=object geometry, and write "
        "it as a cube layout: a horizontal cross, or six files when OUT contains {face}.",
    )
    p.add_argument("scene", metavar="SCENE.json")
    p.add_argument("--at", required=True, metavar="X,Y,Z", help="the capture point")
    p.add_argument("--size", required=True, type=_texels, help="cube face size in texels")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help=".exr, .hdr or .png")
    p.add_argument("--layout", choices=_CUBE_LAYOUTS, help="(default: cross, or faces)")
    p.add_argument(
        "--include-objects", action="store_true", help="let the probe see role=object geometry"
    )
    _add_trace_options(p, image_size=False)
    _add_tone_options(p, "a PNG OUT")
    p.set_defaults(run=_run_capture)


def _run_capture(args: argparse.Namespace) -> int:
    from envmap.errors import InvalidInputError
    from envmap.probe import capture
    from envmap.scene_io import load_scene

    faces = "{face}" in args.output
    layout = args.layout or ("faces" if faces else "cross")
    if (layout == "faces") != faces:
        raise InvalidInputError(
            f"{args.output}: a path with {{face}} goes with --layout faces, and only with it"
        )
    at = _numbers(args.at, 3, "--at")
    _check_output(args.output)
    scene, camera, settings = load_scene(args.scene)
    options = _trace_options(_overridden(settings, camera, args)[1])
    with _progress_bar(f"capture {args.scene} at {args.at}") as progress:
        cube = capture(
            scene,
            at,
            args.size,
            exclude_objects=not args.include_objects,
            progress=progress,
            **options,
        )
    _save_map(cube, args, layout)
    print(f"{args.output}: cube map (6x{args.size}x{args.size}x3, {layout})")
    return 0


# ---- export (to another renderer) ----

_EXPORT_TARGETS = ("mitsuba",)


def _add_export_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export",
        help="export a scene file to another renderer (Mitsuba 3 XML)",
        description="Write a scene file as Mitsuba 3's XML (envmap.export_mitsuba, "
        "docs/mitsuba.md): raytrace-mode semantics, meshes as PLY and the environment as EXR "
        "beside OUT. What has no Mitsuba equivalent is listed in a warning on stderr.",
    )
    p.add_argument("scene", metavar="SCENE.json")
    p.add_argument("--to", required=True, metavar="RENDERER", help="mitsuba")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="the .xml to write")
    _add_trace_options(p)
    p.set_defaults(run=_run_export)


def _run_export(args: argparse.Namespace) -> int:
    import warnings

    from envmap.errors import InvalidInputError
    from envmap.mitsuba_export import MitsubaExportWarning, export_mitsuba
    from envmap.scene_io import load_scene

    if args.to not in _EXPORT_TARGETS:
        listed = ", ".join(f'"{t}"' for t in _EXPORT_TARGETS)
        raise InvalidInputError(f'--to: unknown renderer "{args.to}"; expected one of {listed}')
    scene, camera, settings = load_scene(args.scene)
    camera, options = _overridden(settings, camera, args)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", MitsubaExportWarning)
        paths = export_mitsuba(args.output, scene, camera, options)
    for warning in caught:
        print(f"envmap: warning: {args.scene}: {warning.message}", file=sys.stderr)
    for path in paths:
        print(path)
    return 0


# ---- sweep (a scene compared at every point of a grid of its fields) ----


def _add_sweep_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "sweep",
        help="compare a scene file at every point of a grid of its fields, on Dask",
        description="Compare (or render) the scene of SWEEP.json at every point of its grid of "
        "JSON pointers (docs/sweep.md) and write DIR/results.jsonl (a row as each point "
        "finishes), results.csv (grid order), plot.png, report.html (the plot and a sortable "
        'table of the rows) and, with "keep_images": true, each point\'s report in '
        "DIR/points/<index>/ (linked from report.html).",
    )
    p.add_argument("sweep", metavar="SWEEP.json")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output folder")
    p.add_argument(
        "--executor",
        choices=("dask", "serial"),
        default="dask",
        help="dask: a local cluster of --workers processes (default); serial: this process",
    )
    p.add_argument(
        "--workers",
        type=_at_least_one("worker"),
        help="local cluster processes (default: one per core)",
    )
    p.add_argument(
        "--scheduler", metavar="ADDRESS", help="an existing Dask scheduler (tcp://host:8786)"
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="keep the rows DIR/results.jsonl holds and compute only the missing points",
    )
    p.set_defaults(run=_run_sweep)


def _run_sweep(args: argparse.Namespace) -> int:
    from pathlib import Path

    from envmap.errors import EnvmapIOError, InvalidInputError
    from envmap.sweep import sweep
    from envmap.sweep_file import read_sweep_file
    from envmap.sweep_report import write_sweep_report

    if args.scheduler is not None and args.executor != "dask":
        raise InvalidInputError("--scheduler goes with --executor dask")
    spec = read_sweep_file(args.sweep)
    out = Path(args.output)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise EnvmapIOError(f"{out}: cannot create the output folder: {exc.strerror}") from None
    results = out / "results.jsonl"
    plot = spec.pop("plot", {})
    keep = spec.pop("keep_images", False)
    result = sweep(
        spec.pop("scene"),
        spec.pop("grid"),
        executor=args.executor,
        workers=args.workers,
        scheduler=args.scheduler,
        results=None if args.resume else results,
        resume=results if args.resume else None,
        report_dir=out / "points" if keep else None,
        progress=True,
        **spec,
    )
    written = [results, result.to_csv(out / "results.csv")]
    report, note = write_sweep_report(result, out, plot)
    if note is not None:
        print(f"envmap: note: no plot.png: {note}", file=sys.stderr)
    written += report
    for path in written:
        print(path)
    reused = len(result) - result.computed
    print(
        f"{len(result)} points: {result.computed} computed"
        + (f", {reused} from {results}" if reused else "")
        + f", {len(result.errors)} failed"
    )
    for row in result.errors:
        print(f"point {row['index']}: {row['error']}", file=sys.stderr)
    return 0


def _positive_int(low: int, high: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"expected {low}..{high}, got {value}")
        return value

    return parse


def _add_prefilter_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "prefilter",
        help="GGX-prefilter an environment map for the split sum (levels, SH9, DFG table)",
        description="Write OUT_DIR/level_K.exr (the map convolved with the GGX lobe of alpha = "
        "(K / (levels - 1))^2; a cube as a cross, a lat-long map as itself; other layouts become "
        "cubes of --size), prefiltered.json (envmap.load_prefiltered reads the folder), sh.json "
        "(the SH9 radiance coefficients) and dfg.exr (the split-sum DFG table). docs/glossy.md.",
    )
    p.add_argument("input", metavar="IN", help="input map, or builtin:NAME")
    p.add_argument("-o", "--output", metavar="OUT_DIR", required=True, help="output folder")
    p.add_argument("--levels", type=_positive_int(1, 16), default=6, help="levels (default 6)")
    p.add_argument(
        "--samples",
        type=_positive_int(1, 65536),
        default=1024,
        help="samples per texel (default 1024)",
    )
    p.add_argument(
        "--size",
        type=_positive_int(1, 8192),
        default=None,
        help="level-0 cube face side or lat-long height (default: the map's; 256 for other layouts)",
    )
    p.add_argument("--from-layout", choices=_SOURCE_LAYOUTS, default="auto", help="layout of IN")
    p.set_defaults(run=_run_prefilter, mirror=False, from_fov=None, convention="opengl")


def _run_prefilter(args: argparse.Namespace) -> int:
    import json
    import shutil

    import numpy as np

    import envmap
    from envmap import prefiltered_io

    source = _source_map(args)
    if source.layout not in ("cube", "latlong"):
        with _progress_bar(f"{args.input} -> cube") as progress:
            source = source.to_cube(args.size or 256, progress=progress)
    folder, staging = prefiltered_io.stage_in(args.output)
    try:
        with _progress_bar(f"prefilter {args.input}") as progress:
            pm = source.prefilter_ggx(
                levels=args.levels, samples=args.samples, size=args.size, progress=progress
            )
        prefiltered_io.write_levels(pm, staging)
        coeffs = envmap.sh_irradiance(source)
        sh = {
            "basis": "real SH, orthonormal, no Condon-Shortley sign, k = l (l + 1) + m (docs/glossy.md)",
            "coefficients": np.asarray(coeffs).tolist(),
        }
        (staging / "sh.json").write_text(json.dumps(sh, indent=2) + "\n")
        envmap.save_dfg(staging / "dfg.exr")
        written = prefiltered_io.commit_files(staging, folder)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    for path in written:
        print(path)
    return 0


# Flags whose value is a comma-separated list of numbers that may start with a minus sign.
_COORDINATE_FLAGS = ("--at", "--probe-at", "--proxy")


def _join_negative_values(argv: Sequence[str]) -> list[str]:
    """``--at -1,0,0`` as ``--at=-1,0,0``: argparse would read ``-1,0,0`` as an unknown flag."""
    import re

    out: list[str] = []
    args = list(argv)
    k = 0
    while k < len(args):
        joined = (
            args[k] in _COORDINATE_FLAGS
            and k + 1 < len(args)
            and re.match(r"-\.?\d", args[k + 1]) is not None
        )
        out.append(f"{args[k]}={args[k + 1]}" if joined else args[k])
        k += 2 if joined else 1
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the process exit status."""
    parser = _parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else argv))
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
