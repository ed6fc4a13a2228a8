"""The report of a sweep: ``report.html`` beside ``plot.png`` (docs/sweep.md).

One self-contained page, as the comparison's report (:mod:`envmap.report`: the same content
policy, so the browser refuses any request): the sweep's plot embedded as a data: URI (the
bytes of ``plot.png``), and the rows as a table sortable by any column: the grid's values and,
per label with pixels somewhere, its mean error and mean FLIP (render sweeps: the mean of each
channel). When the points' reports were written (``report_dir=``; ``envmap sweep`` with
``"keep_images": true``), each row's index links to its point's ``report.html`` (render sweeps:
``render.png``) by a relative path, so the folder can be moved or copied whole.
"""

from __future__ import annotations

import html
import io
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from envmap.errors import InvalidInputError

if TYPE_CHECKING:
    from envmap.sweep import Sweep

__all__ = ["sweep_report_html", "write_sweep_report"]

_POINT_PAGES = ("report.html", "render.png")
"""What a point's link opens, the first that its folder holds."""

_RENDER_CHANNELS = ("R", "G", "B")

_STYLE = """
  body { margin: 0; font: 13px/1.35 system-ui, sans-serif; background: #202124; color: #e8eaed; }
  header { padding: 6px 12px; font-size: 15px; background: #303134; }
  main { padding: 10px; }
  #plot { max-width: 100%; background: #fff; }
  table { border-collapse: collapse; margin-top: 10px; }
  th, td { padding: 2px 6px; text-align: right; border-bottom: 1px solid #3c4043; }
  th { cursor: pointer; user-select: none; vertical-align: bottom; }
  th.sorted-up::after { content: " \\25B2"; } th.sorted-down::after { content: " \\25BC"; }
  td.text { text-align: left; font-family: ui-monospace, monospace; }
  td.failed { color: #f28b82; text-align: left; }
  a { color: #8ab4f8; }
  .swatch { display: inline-block; width: 11px; height: 11px; border: 1px solid #888;
            vertical-align: middle; }
  p.note { color: #9aa0a6; }
"""

# Sorting: numbers by value (data-v), text by text; a click sorts ascending, the next descends;
# rows without a value (failed points) stay last either way.
_SCRIPT = """
(function () {
  const table = document.getElementById('rows');
  const body = table.tBodies[0];
  let sortedBy = null, direction = 1;
  function key(row, column) {
    const cell = row.cells[column];
    return cell.dataset.v === undefined || cell.dataset.v === '' ? null : cell.dataset.v;
  }
  function sortBy(th) {
    const column = th.cellIndex, numeric = th.dataset.type === 'number';
    direction = sortedBy === th ? -direction : 1;
    sortedBy = th;
    const rows = Array.from(body.rows);
    rows.sort((a, b) => {
      const x = key(a, column), y = key(b, column);
      if (x === null || y === null) return (x === null) - (y === null);
      const order = numeric ? Number(x) - Number(y) : x.localeCompare(y);
      return direction * order || Number(a.dataset.index) - Number(b.dataset.index);
    });
    rows.forEach(r => body.appendChild(r));
    for (const h of table.tHead.rows[0].cells) h.className = '';
    th.className = direction > 0 ? 'sorted-up' : 'sorted-down';
  }
  for (const th of table.tHead.rows[0].cells) th.addEventListener('click', () => sortBy(th));
  window.envmapSweepReport = { sortBy: (k) => sortBy(table.querySelector(`th[data-key="${k}"]`)) };
})();
"""


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _value_cell(value: Any, text: str) -> str:
    """A grid value's cell: numbers sort by value, anything else by its text."""
    if _number(value):
        return f'<td data-v="{value!r}">{html.escape(text)}</td>'
    return f'<td class="text" data-v="{html.escape(text)}">{html.escape(text)}</td>'


def _stat_cell(value: Any) -> str:
    if not _number(value) or not math.isfinite(value):
        return '<td data-v="">–</td>'
    return f'<td data-v="{float(value)!r}">{float(value):.4g}</td>'


def _columns(sweep: Sweep) -> list[tuple[str, str, Any]]:
    """The statistic columns: (key, header HTML, how to read a row's stats)."""
    from envmap.compare import Label
    from envmap.plot import LABEL_COLORS
    from envmap.sweep import _labels_with_pixels

    if sweep.mode == "render":
        return [
            (f"mean.{c}", f"mean {c}", lambda s, k=k: s["mean"][k])
            for k, c in enumerate(_RENDER_CHANNELS)
        ]
    # mean_flip only where the sweep computed FLIP (flip=False leaves the key out).
    has_flip = any(
        "mean_flip" in stats for row in sweep.rows for stats in (row.get("stats") or {}).values()
    )
    fields = ("mean_error", "mean_flip") if has_flip else ("mean_error",)
    columns = []
    for name in _labels_with_pixels(sweep.rows):
        r, g, b = LABEL_COLORS[int(Label[name])]
        swatch = f'<span class="swatch" style="background: rgb({r},{g},{b})"></span> '
        for field in fields:
            header = f"{swatch}{html.escape(name)}<br>{field.replace('_', ' ')}"
            columns.append((f"{name}.{field}", header, lambda s, n=name, f=field: s[n][f]))
    return columns


def _point_link(report_dir: Path | None, index: int, folder: Path) -> str | None:
    """The relative URL of point ``index``'s page from ``folder``, if it was written."""
    from urllib.parse import quote

    from envmap.sweep_worker import point_folder

    if report_dir is None:
        return None
    for name in _POINT_PAGES:
        target = point_folder(report_dir, index) / name
        if target.is_file():
            relative = os.path.relpath(target.resolve(), folder.resolve())
            return quote(Path(relative).as_posix())
    return None


def sweep_report_html(
    sweep: Sweep,
    plot_png: bytes | None,
    folder: str | os.PathLike[str],
    title: str | None = None,
    note: str | None = None,
) -> str:
    """The report page of ``sweep`` for ``folder`` (where it will be written: the points'
    links are relative to it), with ``plot_png`` (or ``note`` saying why there is none)."""
    from envmap.report import CONTENT_POLICY, data_uri
    from envmap.sweep import _cell
    from envmap.sweep_plot import axis_names

    out = Path(folder)
    heading = title or sweep.scene_name or "envmap sweep"
    grid = sweep.grid
    columns = _columns(sweep)
    failed = bool(sweep.errors)
    names = [axis_names([row[p] for row in sweep.rows]) for p in grid.pointers]
    head = ['<th data-key="index" data-type="number">index</th>']
    for pointer, values in zip(grid.pointers, grid.values):
        kind = "number" if all(_number(v) for v in values) else "text"
        head.append(f'<th data-key="{html.escape(pointer)}" data-type="{kind}">'
                    f"{html.escape(pointer)}</th>")  # fmt: skip
    head += [f'<th data-key="{key}" data-type="number">{header}</th>' for key, header, _ in columns]
    if failed:
        head.append('<th data-key="error" data-type="text">error</th>')
    body = []
    for k, row in enumerate(sweep.rows):
        index = row["index"]
        link = _point_link(sweep.report_dir, index, out)
        shown = f'<a href="{html.escape(link)}">{index}</a>' if link else str(index)
        cells = [f'<td data-v="{index}">{shown}</td>']
        for p, pointer in enumerate(grid.pointers):
            value = row[pointer]
            cells.append(_value_cell(value, names[p][k] if _number(value) else _cell(value)))
        stats = row.get("stats")
        cells += [_stat_cell(read(stats) if stats else None) for _, _, read in columns]
        if failed:
            error = row.get("error", "")
            cells.append(
                f'<td class="failed" data-v="{html.escape(error)}">{html.escape(error)}</td>'
            )
        body.append(f'<tr data-index="{index}">' + "".join(cells) + "</tr>")
    if plot_png is not None:
        figure = f'<img id="plot" alt="the sweep\'s plot" src="{data_uri(plot_png)}">'
    else:
        figure = f'<p class="note">no plot: {html.escape(note or "none given")}</p>'
    summary = html.escape(repr(sweep))
    return (
        "<!DOCTYPE html>\n<!-- envmap's sweep report (python/envmap/sweep_report.py; "
        "docs/sweep.md). Self-contained: the policy below lets the page load nothing. -->\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<meta http-equiv="Content-Security-Policy" content="{CONTENT_POLICY}">\n'
        f"<title>{html.escape(heading)}</title>\n<style>{_STYLE}</style>\n</head>\n<body>\n"
        f'<header id="title">{html.escape(heading)}</header>\n<main>\n'
        f'<p id="summary">{summary}</p>\n{figure}\n'
        f'<table id="rows"><thead><tr>{"".join(head)}</tr></thead>\n<tbody>\n'
        + "\n".join(body)
        + f"\n</tbody></table>\n</main>\n<script>{_SCRIPT}</script>\n</body>\n</html>\n"
    )


def write_sweep_report(
    sweep: Sweep,
    folder: str | os.PathLike[str],
    plot: Mapping[str, Any] | None = None,
) -> tuple[list[Path], str | None]:
    """Writes ``folder/plot.png`` (:meth:`Sweep.plot` with the keywords ``plot``) and
    ``folder/report.html``; returns the paths written and, when the grid cannot be plotted
    (three axes, a stat the mode lacks), why there is no plot.png (the page says it too)."""
    from envmap.compare import _write_atomic
    from envmap.errors import EnvmapIOError

    out = Path(folder)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise EnvmapIOError(f"{out}: cannot create the output folder: {exc.strerror}") from None
    keywords = dict(plot or {})
    paths: list[Path] = []
    png: bytes | None = None
    note = None
    try:
        figure = sweep.plot(**keywords)
    except InvalidInputError as exc:
        note = str(exc)
    else:
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=100)
        png = buffer.getvalue()
        paths.append(_write_bytes(out / "plot.png", png))
    page = sweep_report_html(sweep, png, out, title=keywords.get("title"), note=note)
    paths.append(_write_atomic(out / "report.html", page))
    return paths, note


def _write_bytes(path: Path, content: bytes) -> Path:
    from envmap.errors import EnvmapIOError

    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        tmp.write_bytes(content)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise EnvmapIOError(f"{path}: cannot write: {exc.strerror}") from None
    return path
