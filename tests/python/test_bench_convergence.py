"""bench/convergence.py, the error-against-time helpers of the benchmarks: its interpolation
against closed forms (a Monte Carlo curve, error = c / sqrt(t), is a line in log-log axes)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
from convergence import (
    Point,
    error_at_time,
    error_curve,
    first_below,
    mean_relative_error,
    time_to_error,
)


def _mc_curve(c: float, spp: list[int], seconds_per_spp: float) -> list[Point]:
    return [Point(n, n * seconds_per_spp, c / np.sqrt(n)) for n in spp]


def test_time_to_error_is_exact_on_a_monte_carlo_curve() -> None:
    # error = 0.1 / sqrt(n), 0.01 s per spp: 1% at n = 100, t = 1 s, between the 64 and 128 points.
    points = _mc_curve(0.1, [1, 2, 4, 8, 16, 32, 64, 128], 0.01)
    assert time_to_error(points, 0.01) == pytest.approx(1.0, rel=1e-12)
    assert first_below(points, 0.01) == points[-1]


def test_time_to_error_first_point_and_unreached() -> None:
    points = _mc_curve(0.005, [1, 2], 0.5)
    assert time_to_error(points, 0.01) == 0.5  # below at 1 spp: that render's time
    assert time_to_error(_mc_curve(1.0, [1, 2, 4], 0.1), 0.01) is None
    assert first_below(_mc_curve(1.0, [1, 2, 4], 0.1), 0.01) is None


def test_error_at_time_interpolates_and_extrapolates_on_the_line() -> None:
    points = _mc_curve(0.2, [1, 2, 4, 8], 0.25)  # t = n / 4, error = 0.2 / sqrt(4 t)
    for t in (0.3, 1.5, 4.0):  # inside and beyond the measured times
        assert error_at_time(points, t) == pytest.approx(0.1 / np.sqrt(t), rel=1e-12)


def test_mean_relative_error_closed_form() -> None:
    reference = np.full((2, 2, 3), 2.0)
    image = reference.copy()
    image[0, 0] = 5.0  # |3| on 3 of 12 values: mean 0.75, relative to 2
    assert mean_relative_error(image, reference) == pytest.approx(0.375)


def test_error_curve_doubles_until_the_target() -> None:
    reference = np.ones((4, 4, 3))
    calls: list[int] = []

    def runner(spp: int):
        def run() -> np.ndarray:
            calls.append(spp)
            return reference * (1 + 0.08 / np.sqrt(spp))

        return run

    points = error_curve(runner, reference, 0.01, 4096, repeats=2)
    assert [p.spp for p in points] == [1, 2, 4, 8, 16, 32, 64, 128]  # 0.08 / sqrt(128) < 1%
    assert calls == [n for n in (1, 2, 4, 8, 16, 32, 64, 128) for _ in range(3)]  # warm + 2
    assert points[-1].error == pytest.approx(0.08 / np.sqrt(128))
