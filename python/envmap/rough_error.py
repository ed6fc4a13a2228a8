"""What glossy environment mapping costs per GGX alpha: the error of each sphere of the
``rough_spheres`` comparison (:mod:`envmap.builtin_comparisons`), split into the prefilter and
visibility parts of :func:`envmap.compare`'s decomposition (docs/compare.md, docs/glossy.md).

:func:`error_per_alpha` measures it, :func:`plot_error_per_alpha` draws it (the demo's
``rough_spheres_error_per_alpha.png``) and :func:`markdown_table` prints the docs' table.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from envmap.compare import Comparison
from envmap.errors import InvalidInputError

__all__ = ["SphereError", "error_per_alpha", "markdown_table", "plot_error_per_alpha"]


@dataclass(frozen=True)
class SphereError:
    """One sphere's mean errors over its pixels (those whose primary hit is it)."""

    alpha: float
    pixels: int
    mean_error: (
        float  # mean over the pixels of Comparison.error (mean |envmap - raytrace| over RGB)
    )
    mean_prefilter_error: float  # mean |prefilter part|
    mean_visibility_error: float  # mean |visibility part|


def error_per_alpha(
    c: Comparison, object_ids: np.ndarray, alphas: Sequence[float]
) -> list[SphereError]:
    """The errors of object ``k`` (pixels where ``object_ids == k``, an H x W object-id AOV of
    the same camera) for each ``alphas[k]``. ``c`` must be decomposed (``decompose=True``)."""
    if c.prefilter_error is None or c.visibility_error is None:
        raise InvalidInputError(
            "error_per_alpha: the comparison has no decomposition (decompose=True)"
        )
    if object_ids.shape != c.error.shape:
        raise InvalidInputError(
            f"error_per_alpha: object_ids of shape {object_ids.shape}, expected {c.error.shape}"
        )
    rows = []
    for k, alpha in enumerate(alphas):
        mask = object_ids == k
        if not mask.any():
            raise InvalidInputError(f"error_per_alpha: object {k} (alpha {alpha}) covers no pixel")
        rows.append(
            SphereError(
                alpha=float(alpha),
                pixels=int(mask.sum()),
                mean_error=float(c.error[mask].astype(np.float64).mean()),
                mean_prefilter_error=float(np.abs(c.prefilter_error[mask]).mean()),
                mean_visibility_error=float(np.abs(c.visibility_error[mask]).mean()),
            )
        )
    return rows


def plot_error_per_alpha(
    rows: Sequence[SphereError], path: str | os.PathLike[str], title: str | None = None
) -> None:
    """A PNG (matplotlib Agg) of each sphere's mean |error| against its alpha (log axis), with
    the two parts; written to a temporary file, then renamed over ``path``."""
    from matplotlib.figure import Figure

    from envmap.compare import _write_atomic

    alpha = [r.alpha for r in rows]
    figure = Figure(figsize=(6.0, 4.0))
    axes = figure.add_subplot()
    axes.plot(alpha, [r.mean_error for r in rows], "o-", color="black", label="mean |error|")
    axes.plot(alpha, [r.mean_prefilter_error for r in rows], "s--", label="mean |prefilter part|")
    axes.plot(alpha, [r.mean_visibility_error for r in rows], "^:", label="mean |visibility part|")
    axes.set_xscale("log")
    axes.set_xticks(alpha, [f"{a:g}" for a in alpha])
    axes.minorticks_off()
    axes.set_xlabel("GGX alpha")
    axes.set_ylabel("mean over the sphere (linear radiance)")
    axes.set_title(title or "rough mirror spheres: envmap vs raytrace")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    figure.tight_layout()
    _write_atomic(Path(path), figure, dpi=100)


def markdown_table(rows: Sequence[SphereError]) -> str:
    """The rows as a Markdown table (docs/glossy.md)."""
    lines = [
        "| alpha | pixels | mean \\|error\\| | mean \\|prefilter part\\| | mean \\|visibility part\\| |",
        "|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r.alpha:g} | {r.pixels} | {r.mean_error:.4f} | {r.mean_prefilter_error:.4f} "
            f"| {r.mean_visibility_error:.4f} |"
        )
    return "\n".join(lines)
