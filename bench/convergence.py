"""Error against wall time, shared by the benchmarks that compare estimators (raytrace.py,
glossy.py).

A renderer is a function ``runner(spp) -> run``, ``run() -> image``. :func:`error_curve`
renders at 1, 2, 4, ... samples per pixel, timing each (best of a few runs after an untimed warm
one), and measures each image's mean relative error against a reference
(:func:`mean_relative_error`). From the curve, :func:`time_to_error` reads when an error is first
reached and :func:`error_at_time` what error a given wall time buys; both interpolate between
neighbouring points on log-log axes, where a Monte Carlo estimator's error falls on a line of
slope -1/2.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Point:
    """One render of a convergence curve."""

    spp: int
    seconds: float
    error: float


def mean_relative_error(image: np.ndarray, reference: np.ndarray) -> float:
    """Mean absolute difference from `reference` over pixels and channels, relative to its mean."""
    image, reference = np.asarray(image, np.float64), np.asarray(reference, np.float64)
    return float(np.abs(image - reference).mean() / reference.mean())


def error_curve(
    runner: Callable[[int], Callable[[], np.ndarray]],
    reference: np.ndarray,
    target: float,
    max_spp: int,
    repeats: int = 3,
    max_seconds: float = np.inf,
) -> list[Point]:
    """Renders at spp = 1, 2, 4, ... until the error is below `target`, spp reaches `max_spp` or
    a render takes `max_seconds` or longer.
    runner(spp) prepares a render (scene loading is not timed) and returns the function that
    renders it; that runs once untimed first (a BVH build, a JIT compilation for this spp), then
    `repeats` times, timed: the best time counts (others' work on a shared machine only adds).
    The error is the last run's."""
    points: list[Point] = []
    spp = 1
    while True:
        run = runner(spp)
        run()
        seconds = np.inf
        for _ in range(repeats):
            start = time.perf_counter()
            image = run()
            seconds = min(seconds, time.perf_counter() - start)
        points.append(Point(spp, seconds, mean_relative_error(image, reference)))
        if points[-1].error < target or spp >= max_spp or seconds >= max_seconds:
            return points
        spp *= 2


def _log_interpolate(x0: float, y0: float, x1: float, y1: float, x: float) -> float:
    """y at x on the line through (x0, y0) and (x1, y1) in log-log axes."""
    if x1 == x0 or y0 <= 0 or y1 <= 0:
        return y1
    s = (np.log(x) - np.log(x0)) / (np.log(x1) - np.log(x0))
    return float(np.exp(np.log(y0) + s * (np.log(y1) - np.log(y0))))


def time_to_error(points: list[Point], target: float) -> float | None:
    """Wall time at which the curve first reaches `target`: interpolated between the last point
    above it and the first below; the first point's time if that is below already (the render
    cannot take less than one sample per pixel); None if no point reaches it."""
    for k, p in enumerate(points):
        if p.error < target:
            if k == 0:
                return p.seconds
            q = points[k - 1]
            return _log_interpolate(q.error, q.seconds, p.error, p.seconds, target)
    return None


def error_at_time(points: list[Point], seconds: float) -> float:
    """The curve's error after `seconds` of rendering, interpolated between the two points whose
    times enclose it (extrapolated along the nearest two outside them)."""
    ordered = sorted(points, key=lambda p: p.seconds)
    if len(ordered) == 1:
        return ordered[0].error
    k = int(np.clip(np.searchsorted([p.seconds for p in ordered], seconds), 1, len(ordered) - 1))
    a, b = ordered[k - 1], ordered[k]
    return _log_interpolate(a.seconds, a.error, b.seconds, b.error, seconds)


def first_below(points: list[Point], target: float) -> Point | None:
    """The first point whose error is below `target`, if any."""
    return next((p for p in points if p.error < target), None)
