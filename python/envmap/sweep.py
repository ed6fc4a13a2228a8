"""Sweeps: one scene file compared (or rendered) at every point of a grid of its fields.

``envmap.sweep(scene, {json_pointer: [values...]})`` writes each point's values into the scene
document at their JSON pointers (:mod:`envmap.sweep_grid`), reads and compares each edited
document exactly as ``envmap compare`` would (:mod:`envmap.sweep_worker`), in this process or
on a Dask cluster (:mod:`envmap.sweep_runner`), and returns a :class:`Sweep`: one row per point
in grid order. Every row is a pure function of its point, so a sweep on any number of workers
gives the rows a serial one gives, bit for bit. docs/sweep.md describes it all.
"""

from __future__ import annotations

import csv
import html
import io
import json
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from envmap.errors import EnvmapFileNotFoundError, EnvmapIOError, InvalidInputError
from envmap.sweep_grid import Grid, set_pointer
from envmap.sweep_runner import run_points
from envmap.sweep_worker import SWEEP_MODES, PointResult, Task, load_point

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["RENDER_OPTIONS", "Sweep", "sweep"]

RENDER_OPTIONS: dict[str, str] = {
    "width": "/camera/width",
    "height": "/camera/height",
    "filter": "/render/filter",
    "spp": "/render/spp",
    "max_depth": "/render/max_depth",
    "fresnel": "/render/fresnel",
    "seed": "/render/seed",
    "aovs": "/render/aovs",
}
"""The render options a sweep takes over the scene file's, and the fields they set
(``threads`` is taken too: each point's render threads, which change no pixel)."""


@dataclass(frozen=True, eq=False)
class Sweep:
    """What :func:`sweep` returns.

    Attributes:
        grid: the grid swept (:class:`envmap.sweep_grid.Grid`).
        mode: ``"compare"`` or ``"render"``.
        rows: one dict per point, in grid order: ``"index"`` (the point's place in grid
            order), each axis' value under its pointer, and ``"stats"`` (compare: the
            :attr:`envmap.Comparison.stats` of that point; render: the image's per-channel
            ``mean``, ``min`` and ``max``) or, for a point that failed, ``"error"`` (the message).
        images: with ``keep_images=True``, each point's :class:`envmap.Comparison` (or
            :class:`envmap.RenderResult`) in grid order (None for a failed or resumed point);
            otherwise None.
        computed: how many points this call computed (the others came from ``resume``).
        report_dir: the folder of the points' reports (``report_dir=`` of :func:`sweep`), which
            :meth:`save_report` links to; None if none were written.
    """

    grid: Grid
    mode: str
    rows: list[dict[str, Any]]
    images: list[Any] | None = None
    computed: int = 0
    scene_name: str = field(default="", repr=False)
    report_dir: Path | None = field(default=None, repr=False)

    def __len__(self) -> int:
        return len(self.rows)

    @property
    def errors(self) -> list[dict[str, Any]]:
        """The rows of the points that failed."""
        return [row for row in self.rows if "error" in row]

    def __repr__(self) -> str:
        shape = " x ".join(str(n) for n in self.grid.shape)
        axes = ", ".join(self.grid.pointers)
        return (
            f"Sweep({self.mode}, {len(self.rows)} points ({shape}{', zip' if self.grid.zip else ''}) "
            f"over {axes}; {len(self.errors)} failed)"
        )

    def _table(self) -> tuple[list[str], list[list[str]]]:
        """Header and cells of the notebook table: the values, then mean error per label."""
        labels = _labels_with_pixels(self.rows) if self.mode == "compare" else []
        header = ["index", *self.grid.pointers]
        header += [f"{name} mean error" for name in labels] if self.mode == "compare" else ["mean"]
        cells = []
        for row in self.rows:
            line = [str(row["index"]), *(_cell(row[p]) for p in self.grid.pointers)]
            if "error" in row:
                line.append("error: " + row["error"])
            elif self.mode == "compare":
                line += [f"{row['stats'][name]['mean_error']:.4g}" for name in labels]
            else:
                line.append(_cell(row["stats"]["mean"]))
            cells.append(line)
        return header, cells

    def _repr_html_(self) -> str:
        header, cells = self._table()
        shown = cells[:50]
        head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
        body = "".join(
            "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in line) + "</tr>" for line in shown
        )
        more = f"<p>… {len(cells) - len(shown)} more rows</p>" if len(cells) > len(shown) else ""
        return (
            f"<p>{html.escape(repr(self))}</p><table><thead><tr>{head}</tr></thead>"
            f"<tbody>{body}</tbody></table>{more}"
        )

    def to_jsonl(self, path: str | os.PathLike[str]) -> Path:
        """Writes the rows, one JSON object per line in grid order (atomically)."""
        text = "".join(json.dumps(row) + "\n" for row in self.rows)
        return _write_atomic(Path(path), text)

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Writes the rows as CSV in grid order (atomically): ``index``, one column per
        pointer (vectors and objects as JSON), one per statistic (``PARALLAX.mean_error``, ...),
        and ``error``. Numbers are written as the shortest text that reads back exactly."""
        columns = ["index", *self.grid.pointers]
        stat_columns: list[str] = []
        for row in self.rows:
            if "stats" in row:
                stat_columns = list(_flatten(row["stats"]))
                break
        columns += [*stat_columns, "error"]
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(columns)
        for row in self.rows:
            stats = _flatten(row["stats"]) if "stats" in row else {}
            writer.writerow(
                [row["index"], *(_cell(row[p]) for p in self.grid.pointers)]
                + [stats.get(c, "") for c in stat_columns]
                + [row.get("error", "")]
            )
        return _write_atomic(Path(path), out.getvalue())

    def plot(
        self,
        stat: str = "mean_error",
        labels: Sequence[str] | None = None,
        series: str | None = None,
        title: str | None = None,
    ) -> Figure:
        """A matplotlib figure of ``stat`` (``"mean_error"``, ``"max_error"``, ``"fraction"``,
        ``"pixels"``; render sweeps: ``"mean"``, ``"min"``, ``"max"``) for each of ``labels``
        (default: every label but BACKGROUND that has pixels somewhere): lines against a 1-D
        grid, heat maps over a 2-D one, or with ``series=`` (a pointer of a 2-D grid) a line
        per value of that axis. See :mod:`envmap.sweep_plot`."""
        from envmap.sweep_plot import sweep_figure

        return sweep_figure(self, stat, labels, series, title or self.scene_name or None)

    def save_report(
        self,
        folder: str | os.PathLike[str],
        stat: str = "mean_error",
        labels: Sequence[str] | None = None,
        series: str | None = None,
        title: str | None = None,
    ) -> list[Path]:
        """Writes ``folder/plot.png`` (:meth:`plot` with these keywords) and
        ``folder/report.html``: one self-contained page with that plot and the rows as a
        sortable table, each row linking to its point's report when ``report_dir=`` wrote them
        (:mod:`envmap.sweep_report`). A grid that cannot be plotted (three axes) gets the page
        without plot.png. Each file is written whole or not at all. Returns the paths written."""
        from envmap.sweep_report import write_sweep_report

        plot = {"stat": stat, "labels": labels, "series": series, "title": title}
        return write_sweep_report(self, folder, plot)[0]


def _cell(value: Any) -> str:
    if isinstance(value, str):
        return value
    return json.dumps(value)


def _flatten(stats: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in stats.items():
        if isinstance(value, Mapping):
            out.update(_flatten(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value if isinstance(value, (int, float)) else json.dumps(value)
    return out


def _labels_with_pixels(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    from envmap.compare import Label

    return [
        label.name for label in Label
        if label != Label.BACKGROUND
        and any("stats" in r and r["stats"][label.name]["pixels"] for r in rows)
    ]  # fmt: skip


def _write_atomic(path: Path, text: str) -> Path:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise EnvmapIOError(f"{path}: cannot write: {exc.strerror}") from None
    return path


def _read_document(
    scene: str | os.PathLike[str] | Mapping[str, Any], base_dir: str | os.PathLike[str] | None
) -> tuple[dict[str, Any], str, str]:
    """The scene's JSON document, the folder its paths resolve against, and its name."""
    if isinstance(scene, Mapping):
        folder = "." if base_dir is None else os.fspath(base_dir)
        return json.loads(json.dumps(scene)), folder, "<dict>"
    if not isinstance(scene, (str, os.PathLike)):
        raise InvalidInputError(
            f"scene: expected a scene file's path or its JSON as a dict, got {type(scene).__name__}"
        )
    if base_dir is not None:
        raise InvalidInputError(
            "sweep: base_dir= goes with a dict; a file's paths resolve against its folder"
        )
    path = Path(scene)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise EnvmapFileNotFoundError(f"{path}: file not found") from None
    except OSError as exc:
        raise EnvmapIOError(f"{path}: cannot read: {exc.strerror}") from None
    try:
        document = json.loads(text)
    except json.JSONDecodeError as exc:
        raise EnvmapIOError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(document, dict):
        raise InvalidInputError(
            f"{path}: expected a JSON object (a scene), got {type(document).__name__}"
        )
    return document, str(path.parent), str(path)


def _with_render_options(
    document: dict[str, Any], grid: Grid, options: Mapping[str, Any]
) -> dict[str, Any]:
    """The document with the render options written into its fields (as the CLI's flags)."""
    for key, value in options.items():
        if key not in RENDER_OPTIONS:
            import difflib

            near = difflib.get_close_matches(key, [*RENDER_OPTIONS, "threads", "flip"], n=1)
            hint = f' (did you mean "{near[0]}"?)' if near else ""
            raise InvalidInputError(
                f'sweep: unknown render option "{key}"{hint}; expected one of '
                + ", ".join(f'"{k}"' for k in [*RENDER_OPTIONS, "threads", "flip"])
            )
        pointer = RENDER_OPTIONS[key]
        if pointer in grid.pointers:
            raise InvalidInputError(f"sweep: {key}= and the grid's {pointer} set the same field")
        set_pointer(document, pointer, json.loads(json.dumps(value)))
    return document


def _canonical(loaded: Any, base_dir: str) -> dict[str, Any]:
    """The loaded scene as the writer writes it: every field, defaults included."""
    from envmap import _core

    scene, camera, options = loaded
    declared = "" if loaded.probe is None else json.dumps(loaded.probe.declaration)
    settings = {k: v for k, v in options.items() if k != "probe"}
    text = _core.scene_to_json(scene._scene, camera, base_dir=base_dir, probe=declared, **settings)
    return json.loads(text)


def _reader_knows(document: Mapping[str, Any], base_dir: str) -> Callable[[str, Any], bool]:
    """Whether the reader takes a field (one the writer leaves out at its default)."""
    from envmap.scene_io import load_scene

    def knows(pointer: str, value: Any) -> bool:
        trial = json.loads(json.dumps(document))
        if not pointer.startswith("/probe"):
            trial.pop("probe", None)  # no capture for a question about another field
        try:
            set_pointer(trial, pointer, value)
            load_scene(trial, base_dir=base_dir)
        except KeyError:
            return False
        except InvalidInputError as exc:
            return "unknown field" not in str(exc)
        return True

    return knows


def _resumed(path: Path, grid: Grid) -> dict[int, dict[str, Any]]:
    """The rows of ``path`` that belong to this grid (same index and values) and succeeded;
    a torn last line (a run killed while writing it) is dropped."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        return {}
    except OSError as exc:
        raise EnvmapIOError(f"{path}: cannot read: {exc.strerror}") from None
    rows: dict[int, dict[str, Any]] = {}
    for number, line in enumerate(lines, 1):
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            if number == len(lines):
                break
            raise EnvmapIOError(f"{path}:{number}: not a JSON row") from None
        index = row.get("index") if isinstance(row, dict) else None
        if not isinstance(index, int) or not 0 <= index < len(grid) or "stats" not in row:
            continue
        point = grid.point(index)
        if all(row.get(p) == v for p, v in zip(grid.pointers, point)):
            rows.setdefault(index, row)
    return rows


def _progress_bar(show: bool, total: int, done: int, name: str) -> Any:
    import sys

    from tqdm import tqdm

    return tqdm(
        total=total,
        initial=done,
        desc=f"sweep {name}",
        unit="point",
        disable=None if show else True,
        file=sys.stderr,
        leave=False,
    )


class _RowLog:
    """results.jsonl: one line per finished point, flushed as it is written."""

    def __init__(self, path: Path, keep: Sequence[Mapping[str, Any]]) -> None:
        _write_atomic(path, "".join(json.dumps(row) + "\n" for row in keep))
        self._file = path.open("a", encoding="utf-8")

    def write(self, row: Mapping[str, Any]) -> None:
        self._file.write(json.dumps(row) + "\n")
        self._file.flush()

    def close(self) -> None:
        self._file.close()


def sweep(
    scene: str | os.PathLike[str] | Mapping[str, Any],
    grid: Mapping[str, Sequence[Any]],
    *,
    zip: bool = False,
    mode: str = "compare",
    executor: Any = "dask",
    workers: int | None = None,
    scheduler: str | None = None,
    keep_images: bool = False,
    results: str | os.PathLike[str] | None = None,
    resume: str | os.PathLike[str] | None = None,
    report_dir: str | os.PathLike[str] | None = None,
    base_dir: str | os.PathLike[str] | None = None,
    on_row: Callable[[dict[str, Any]], object] | None = None,
    progress: bool = False,
    **render_options: Any,
) -> Sweep:
    """Compares (or renders) ``scene`` at every point of ``grid``; see docs/sweep.md.

    Args:
        scene: a scene file's path, or its JSON document as a dict (paths resolve against
            ``base_dir``, default the working directory).
        grid: ``{json_pointer: [values...]}`` over the scene document's fields, such as
            ``"/objects/0/material/ior"``, ``"/objects/0/center"``, ``"/camera/eye"``,
            ``"/probe/at"``, ``"/render/max_depth"``; a field left at its default counts.
        zip: pair the axes' values (equal lengths) instead of taking their product.
        mode: ``"compare"`` (envmap against raytrace, as ``envmap compare``: the file's declared
            probe is used whatever its mode) or ``"render"`` (the file's ``/render/mode``).
        executor: ``"dask"`` (a ``distributed.LocalCluster`` of ``workers`` processes, one per
            core by default, closed at the end; or, with ``scheduler="tcp://host:8786"``, an
            existing cluster), ``"serial"`` (this process), or any
            ``concurrent.futures.Executor`` (e.g. ``distributed.Client(...).get_executor()``).
        keep_images: keep each point's Comparison / RenderResult in :attr:`Sweep.images`.
        results: a JSON-lines file written a row at a time as points finish (then rows are
            in the order they finished); ``resume``: the same, after reading the rows it holds
            already, which are not computed again.
        report_dir: write each point's report (``Comparison.save``) to ``report_dir/<index>/``.
        on_row: called in this process with each row as its point finishes.
        progress: show a tqdm bar on stderr (points done / total, the ETA; on a terminal).
        render_options: ``width``, ``height``, ``filter``, ``spp``, ``max_depth``,
            ``fresnel``, ``seed``, ``aovs`` over the file's (as the command line's flags), and
            ``threads`` (each point's render threads; default all for ``"serial"``, the cores
            per worker on a LocalCluster), and ``flip`` (compare: False skips HDR-FLIP, most
            of a small point's time: its rows have no ``mean_flip``; docs/sweep.md).

    Raises:
        InvalidInputError: before any point is computed: an empty grid or axis, a pointer that
            names no field, a value of the wrong type (each naming the pointer), a bad option,
            or a scene that does not read. A point whose values are of the right type but out
            of range (an IOR of 0) is not an error of the sweep: its row holds the message.
        KeyboardInterrupt: Ctrl-C; the cluster is closed and the finished rows stay in
            ``results`` / ``resume``.
    """
    if mode not in SWEEP_MODES:
        raise InvalidInputError(f'mode: expected "compare" or "render", got {mode!r}')
    if results is not None and resume is not None:
        raise InvalidInputError(
            "sweep: give results= (a new file) or resume= (continue one), not both"
        )
    document, folder, name = _read_document(scene, base_dir)
    the_grid = Grid.make(grid, zip=zip)
    threads = render_options.pop("threads", None)
    flip = render_options.pop("flip", True)
    if not isinstance(flip, bool):
        raise InvalidInputError(f"flip: expected True or False, got {flip!r}")
    if threads is not None and (
        isinstance(threads, bool) or not isinstance(threads, int) or threads < 0
    ):
        raise InvalidInputError(f"threads: expected a whole number >= 0, got {threads!r}")
    document = _with_render_options(document, the_grid, render_options)
    loaded = load_point(document, folder, name)  # the scene as given must read
    the_grid.check(document, _canonical(loaded, folder), _reader_knows(document, folder))
    if (
        mode == "render"
        and loaded.options["mode"] == "compare"
        and "/render/mode" not in the_grid.pointers
    ):
        raise InvalidInputError(
            f'{name}: /render/mode is "compare": a render sweep renders the file\'s mode; give '
            'the grid a "/render/mode" axis, or sweep with mode="compare"'
        )
    task = Task(
        document=document,
        base_dir=folder,
        grid=the_grid,
        mode=mode,
        flip=flip,
        keep_images=keep_images,
        report_dir=None if report_dir is None else os.fspath(report_dir),
        title=name,
        name=name,
    )
    done = _resumed(Path(resume), the_grid) if resume is not None else {}
    rows: dict[int, dict[str, Any]] = dict(done)
    images: dict[int, Any] = {}
    log = None
    if resume is not None or results is not None:
        log = _RowLog(Path(resume if resume is not None else results), list(done.values()))  # type: ignore[arg-type]
    computed = 0
    bar = _progress_bar(progress, len(the_grid), len(done), name)

    def finished(result: PointResult) -> None:
        nonlocal computed
        if result.index in rows:  # a task run twice (a worker died after finishing it)
            return
        rows[result.index] = result.row
        computed += 1
        if result.image is not None:
            images[result.index] = result.image
        if log is not None:
            log.write(result.row)
        bar.update(1)
        if on_row is not None:
            on_row(result.row)

    todo = [index for index in range(len(the_grid)) if index not in done]
    try:
        run_points(
            task,
            todo,
            finished,
            executor=executor,
            workers=workers,
            scheduler=scheduler,
            threads=threads,
        )
    finally:
        bar.close()
        if log is not None:
            log.close()
    ordered = [rows[index] for index in range(len(the_grid))]
    kept = [images.get(index) for index in range(len(the_grid))] if keep_images else None
    return Sweep(
        the_grid,
        mode,
        ordered,
        kept,
        computed,
        name if name != "<dict>" else "",
        None if report_dir is None else Path(report_dir),
    )
