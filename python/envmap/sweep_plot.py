"""The figure of a sweep (:meth:`envmap.sweep.Sweep.plot`): a statistic against the grid.

- One axis (or ``zip=True``: the first axis): a line per label (compare) or colour channel
  (render) against the axis. Numbers are the x coordinate as they are; vectors (a position, an
  eye) are placed by their distance from the axis' first value, so "moving the sphere away from
  the probe" reads as error against distance; anything else is placed in order, named.
- Two axes: one heat map per label (the first axis down, the second across), or, with
  ``series=`` one of the two pointers, a line per value of that axis against the other.

Labels keep the colours of :data:`envmap.plot.LABEL_COLORS`; a point that failed is a gap.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from envmap.errors import InvalidInputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from envmap.sweep import Sweep

__all__ = ["axis_names", "sweep_figure"]

_CHANNELS = ("R", "G", "B")


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def axis_names(values: Sequence[Any]) -> list[str]:
    """Short names of an axis' values: numbers and strings as they are, vectors in brackets,
    objects by the scalar fields in which they differ ("parallax: box")."""
    if values and all(isinstance(v, dict) for v in values):
        keys = sorted({k for v in values for k in v})
        differing = [
            k for k in keys
            if len({json.dumps(v.get(k), sort_keys=True) for v in values}) > 1
            and all(v.get(k) is None or not isinstance(v.get(k), (dict, list)) for v in values)
        ]  # fmt: skip
        if differing:
            return [", ".join(f"{k}: {v.get(k, '-')}" for k in differing) for v in values]
    names = []
    for v in values:
        if _number(v):
            names.append(f"{v:g}")
        elif isinstance(v, str):
            names.append(v)
        elif isinstance(v, list) and all(_number(x) for x in v):
            names.append("[" + ", ".join(f"{x:g}" for x in v) + "]")
        else:
            names.append(json.dumps(v, separators=(",", ":")))
    return names


def _coordinates(pointer: str, values: Sequence[Any]) -> tuple[np.ndarray, str, list[str] | None]:
    """x positions of an axis' values, the x label, and tick names (None: numeric ticks)."""
    if all(_number(v) for v in values):
        return np.asarray(values, dtype=np.float64), pointer, None
    if all(isinstance(v, list) and v and all(_number(x) for x in v) for v in values) and (
        len({len(v) for v in values}) == 1
    ):
        vectors = np.asarray(values, dtype=np.float64)
        distance = np.linalg.norm(vectors - vectors[0], axis=1)
        return distance, f"{pointer}: distance from {axis_names(values[:1])[0]}", None
    return np.arange(len(values), dtype=np.float64), pointer, axis_names(values)


def _quantities(sweep: Sweep, stat: str, labels: Sequence[str] | None) -> dict[str, np.ndarray]:
    """name -> the statistic at every point in grid order (NaN where a point failed)."""
    from envmap.compare import STAT_FIELDS, Label

    rows = sweep.rows
    if sweep.mode == "render":
        stat = "mean" if stat == "mean_error" else stat
        if stat not in ("mean", "min", "max"):
            raise InvalidInputError(f'plot: stat "{stat}": a render sweep has "mean", "min", "max"')
        return {
            c: np.array([r["stats"][stat][k] if "stats" in r else np.nan for r in rows])
            for k, c in enumerate(_CHANNELS)
        }
    if stat not in STAT_FIELDS:
        raise InvalidInputError(f'plot: stat "{stat}": expected one of {", ".join(STAT_FIELDS)}')
    if any("stats" in r and stat not in r["stats"]["AGREE"] for r in rows):
        raise InvalidInputError(f'plot: stat "{stat}": this sweep ran with flip=False')
    every = [label.name for label in Label]
    if labels is None:
        labels = [
            name for name in every[1:]
            if any("stats" in r and r["stats"][name]["pixels"] for r in rows)
        ]  # fmt: skip
    for name in labels:
        if name not in every:
            raise InvalidInputError(f'plot: label "{name}": expected one of {", ".join(every)}')
    return {
        name: np.array([float(r["stats"][name][stat]) if "stats" in r else np.nan for r in rows])
        for name in labels
    }


def _color(name: str) -> Any:
    from envmap.compare import Label
    from envmap.plot import LABEL_COLORS

    if name in Label.__members__:
        return tuple(c / 255 for c in LABEL_COLORS[int(Label[name])])
    return {"R": "tab:red", "G": "tab:green", "B": "tab:blue"}[name]


def sweep_figure(
    sweep: Sweep,
    stat: str = "mean_error",
    labels: Sequence[str] | None = None,
    series: str | None = None,
    title: str | None = None,
) -> Figure:
    """The figure described in the module docstring (Agg, no display needed)."""
    from matplotlib.figure import Figure

    grid = sweep.grid
    quantities = _quantities(sweep, stat, labels)
    stat_name = "mean" if sweep.mode == "render" and stat == "mean_error" else stat
    axes_count = 1 if grid.zip else len(grid.pointers)
    if series is not None and (axes_count != 2 or series not in grid.pointers):
        raise InvalidInputError(
            f"plot: series={series!r} names one of the two axes of a 2-axis grid; this grid has "
            + ", ".join(grid.pointers)
        )
    if axes_count > 2:
        raise InvalidInputError(
            f"plot: a grid of {axes_count} axes; plot one or two (select rows and plot them "
            "yourself, or sweep fewer axes)"
        )
    if axes_count == 1 or series is not None:
        figure = Figure(figsize=(7.5, 4.5), layout="constrained")
        ax = figure.add_subplot()
        if axes_count == 1:
            x, xlabel, ticks = _coordinates(grid.pointers[0], grid.values[0])
            for name, values in quantities.items():
                ax.plot(x, values, marker="o", color=_color(name), label=name)
        else:
            s = grid.pointers.index(series)
            other = 1 - s
            x, xlabel, ticks = _coordinates(grid.pointers[other], grid.values[other])
            names = axis_names(grid.values[s])
            styles = ("-", "--", ":", "-.")
            for name, values in quantities.items():
                table = values.reshape(grid.shape)
                table = table if s == 0 else table.T
                for k, line in enumerate(table):
                    ax.plot(x, line, styles[k % len(styles)], marker="o", color=_color(name),
                            label=f"{name}, {names[k]}")  # fmt: skip
        if ticks is not None:
            ax.set_xticks(x, ticks, rotation=20)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(stat_name)
        ax.grid(alpha=0.3)
        if quantities:
            ax.legend()
    else:
        count = max(1, len(quantities))
        figure = Figure(figsize=(4.2 * count, 3.8), layout="constrained")
        for k, (name, values) in enumerate(quantities.items()):
            ax = figure.add_subplot(1, count, k + 1)
            image = ax.imshow(values.reshape(grid.shape), cmap="inferno", aspect="auto")
            ax.set_yticks(range(grid.shape[0]), axis_names(grid.values[0]))
            ax.set_xticks(range(grid.shape[1]), axis_names(grid.values[1]), rotation=30)
            ax.set_ylabel(grid.pointers[0])
            ax.set_xlabel(grid.pointers[1])
            ax.set_title(name)
            figure.colorbar(image, ax=ax, label=stat_name)
    if title:
        figure.suptitle(title)
    return figure
