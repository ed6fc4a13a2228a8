"""Fitting a box parallax proxy to a scene, and a warning when it leaves large openings
(``cpp/envmap/probe/proxy_fit.h``; docs/compare.md, "Fitting a proxy").

A box proxy closes the room on every side. Where the room is open (no ceiling, a doorway),
reflections that leave through the opening read the wall the proxy invents there, and the
comparison labels them ``PROXY``. :func:`fit_box_proxy` gives the box the visible environment
surfaces bound from the probe's point, and the fraction of the view that sees no surface.
"""

from __future__ import annotations

import warnings
from typing import NamedTuple

from numpy.typing import ArrayLike

from envmap import _core
from envmap.errors import InvalidInputError
from envmap.probe import _int, _point
from envmap.scene import Scene

__all__ = ["ProxyFit", "ProxyOpeningWarning", "fit_box_proxy"]

Point = tuple[float, float, float]


class ProxyOpeningWarning(UserWarning):
    """A fitted box proxy leaves more of the view open than allowed."""


class ProxyFit(NamedTuple):
    """What :func:`fit_box_proxy` found."""

    min: Point
    """The box's minimum corner."""
    max: Point
    """The box's maximum corner."""
    open_fraction: float
    """The fraction of the sphere of directions (by solid angle) that sees no surface."""

    @property
    def proxy(self) -> tuple[Point, Point]:
        """``(min, max)``: the ``proxy`` argument of ``Probe(map, at, "box", proxy)``."""
        return (self.min, self.max)


def fit_box_proxy(
    scene: Scene, at: ArrayLike, size: int = 64, max_open: float = 0.01, threads: int = 0
) -> ProxyFit:
    """The box the scene's environment surfaces visible from ``at`` bound.

    Rays leave ``at`` through the texel centres of a ``size`` x ``size`` cube and meet
    ``role="environment"`` geometry only (objects are passed through). The box is the per-axis
    range of their hit points: within the surfaces' true bound, short of it by up to about a
    texel's footprint (distance x 2 / ``size``). ``open_fraction`` is the exact solid angle of
    the texels whose ray hits nothing, over 4 pi.

    Args:
        scene: the scene.
        at: the probe's point (x, y, z), finite.
        size: cube face size in texels, 1..4096.
        max_open: above this ``open_fraction`` a :class:`ProxyOpeningWarning` is issued.
        threads: worker threads, 0 = all; the result is the same for every value.

    Raises:
        InvalidInputError: a bad ``at``, ``size`` or ``max_open``, or no box is bounded (no
            environment surface visible from ``at``, or all of them in one plane of an axis).
    """
    if not isinstance(scene, Scene):
        raise InvalidInputError(f"scene: expected an envmap.Scene, got {type(scene).__name__}")
    if (
        isinstance(max_open, bool)
        or not isinstance(max_open, (int, float))
        or not (0.0 <= max_open <= 1.0)
    ):
        raise InvalidInputError(f"max_open: expected a number in [0, 1], got {max_open!r}")
    lo, hi, open_fraction = _core.fit_box_proxy(
        scene._scene, _point(at, "at"), _int(size, "size"), _int(threads, "threads")
    )
    fit = ProxyFit(tuple(lo), tuple(hi), float(open_fraction))
    if fit.open_fraction > max_open:
        warnings.warn(
            ProxyOpeningWarning(
                f"the box proxy fitted at {tuple(_point(at, 'at'))} leaves "
                f"{100 * fit.open_fraction:.1f}% of the view open (more than "
                f"{100 * max_open:.1f}%): reflections through the openings will read walls "
                "the proxy invents (PROXY pixels in envmap.compare)"
            ),
            stacklevel=2,
        )
    return fit
