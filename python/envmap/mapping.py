"""Surface texture mappings from the report, in object space: position (and normal) -> (u, v).

These are the C++ functions the renderer uses for Phong textures (``envmap/material/
texture_mapping.h``), computed in float32 as the renderer does. Object space is right-handed
with the mapping axis along +z through the origin; move points into that frame first. (u, v)
follow a texture lookup: u to the right, v up, [0, 1] over the mapped range; points outside it
give values outside [0, 1].

Angles (radians): ``θ = atan2(y, x)`` wrapped to ``[0, 2π)`` (0 on +x, π/2 on +y) and
``φ = atan2(sqrt(x² + y²), z)``, the polar angle from +z in ``[0, π]``; on the z axis
``θ = 0``, at the origin ``θ = φ = 0``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from envmap import _core
from envmap._arrays import real_array
from envmap.errors import InvalidInputError

__all__ = ["SphereRange", "cubic", "cylindrical", "spherical"]


class SphereRange(NamedTuple):
    """The part of a sphere a spherical mapping covers, in radians (defaults: the whole sphere).

    Requires ``theta_min < theta_max <= theta_min + 2π`` and ``0 <= phi_min < phi_max <= π``.
    """

    theta_min: float = 0.0
    theta_max: float = 2.0 * math.pi
    phi_min: float = 0.0
    phi_max: float = math.pi


def cylindrical(
    points: ArrayLike, z_min: float | None = None, height: float | None = None
) -> np.ndarray:
    """Cylindrical mapping about the z axis: ``(u, v) = (θ / 2π, (z − z_min) / height)``.

    ``u`` is in ``[0, 1)``, with its seam on the half-plane ``y = 0, x > 0`` and growing
    counter-clockwise seen from +z.

    Args:
        points: object-space positions, shape ``(..., 3)``, finite.
        z_min: z where ``v = 0``; default the smallest z of ``points``.
        height: length along z mapped to ``v`` in ``[0, 1]``, > 0; default the z extent of
            ``points`` above ``z_min``. Pass the object's own values when mapping a subset.

    Returns:
        ``(..., 2)`` float32 ``(u, v)``.
    """
    p = _positions(points, "points")
    flat = p.reshape(-1, 3)
    if z_min is None:
        z_min = float(flat[:, 2].min()) if len(flat) else 0.0
    if height is None:
        height = float(flat[:, 2].max()) - z_min if len(flat) else 1.0
        if not height > 0:
            raise InvalidInputError(
                f"height: the points have no z extent above z_min = {z_min}; pass height > 0"
            )
    return _core.cylindrical_uv(flat, z_min, height).reshape((*p.shape[:-1], 2))


def spherical(
    points: ArrayLike, partial: SphereRange | tuple[float, float, float, float] | None = None
) -> np.ndarray:
    """Spherical mapping about the origin, of the whole sphere or (the report's) part of it.

    Whole sphere (``partial=None``): ``(u, v) = (θ / 2π, φ / π)``, so ``v = 0`` at the +z pole,
    0.5 on the equator and 1 at the −z pole. Partial sphere
    ``SphereRange(theta_min, theta_max, phi_min, phi_max)``::

        u = (θ' − theta_min) / (theta_max − theta_min),  v = (φ − phi_min) / (phi_max − phi_min)

    where ``θ'`` is ``θ`` moved by whole turns into ``[theta_min, theta_min + 2π)``, so a range
    may straddle the seam (``theta_min < 0``).

    Args:
        points: object-space positions, shape ``(..., 3)``, finite.
        partial: the covered range in radians, or None for the whole sphere.

    Returns:
        ``(..., 2)`` float32 ``(u, v)``.
    """
    p = _positions(points, "points")
    if partial is None:
        r = SphereRange()
    else:
        try:
            r = SphereRange(*(float(x) for x in partial))
            if len(partial) != 4:
                raise TypeError(f"{len(partial)} values")
        except (TypeError, ValueError) as e:
            raise InvalidInputError(
                f"partial: expected (theta_min, theta_max, phi_min, phi_max) in radians, "
                f"got {partial!r} ({e})"
            ) from None
    return _core.spherical_uv(p.reshape(-1, 3), *r).reshape((*p.shape[:-1], 2))


def cubic(
    points: ArrayLike,
    normals: ArrayLike,
    bounds: tuple[ArrayLike, ArrayLike] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Cubic (box) mapping: planar projection onto the face of the normal's dominant axis.

    The position is mapped by the bounding box to ``q = (p − lower) / (upper − lower)`` in
    ``[0, 1]³`` (an axis of zero extent maps to 0.5). Faces are numbered as cube-map faces;
    each is seen from outside, z up on the side faces and y up on the caps, so none is mirrored:

    ====  =====  ==================
    face  axis   (u, v)
    ====  =====  ==================
    0     +X     (q.y, q.z)
    1     −X     (1 − q.y, q.z)
    2     +Y     (1 − q.x, q.z)
    3     −Y     (q.x, q.z)
    4     +Z     (q.x, q.y)
    5     −Z     (1 − q.x, q.y)
    ====  =====  ==================

    Ties between ``|n.x|, |n.y|, |n.z|`` go to z, then y, then x (as cube-map face selection).

    Args:
        points: object-space positions, shape ``(..., 3)``, finite.
        normals: surface normals (any nonzero length), broadcastable with ``points``.
        bounds: ``(lower, upper)`` corners of the object's bounding box; default the bounding
            box of ``points``. Pass the object's own box when mapping a subset.

    Returns:
        ``(face, uv)``: int8 face indices of shape ``broadcast(...)`` and float32 ``(u, v)``
        of shape ``broadcast(...) + (2,)``.
    """
    p = _positions(points, "points")
    n = _positions(normals, "normals")
    nonzero = np.abs(n).max(axis=-1, initial=0.0) > 0
    if not nonzero.all():
        index = tuple(int(k) for k in np.argwhere(~nonzero)[0])
        raise InvalidInputError(f"normals at index {index} is a zero vector; expected a normal")
    try:
        shape = np.broadcast_shapes(p.shape[:-1], n.shape[:-1])
    except ValueError:
        raise InvalidInputError(
            f"points {p.shape} and normals {n.shape} do not broadcast together"
        ) from None
    fp = np.ascontiguousarray(np.broadcast_to(p, (*shape, 3)).reshape(-1, 3))
    fn = np.ascontiguousarray(np.broadcast_to(n, (*shape, 3)).reshape(-1, 3))
    if bounds is None:
        lower, upper = (fp.min(axis=0), fp.max(axis=0)) if len(fp) else (np.zeros(3), np.ones(3))
    else:
        try:
            lower, upper = (np.asarray(b, dtype=np.float64).reshape(3) for b in bounds)
        except (TypeError, ValueError) as e:
            raise InvalidInputError(
                f"bounds: expected (lower, upper), two 3-vectors, got {bounds!r} ({e})"
            ) from None
    faces, uv = _core.cubic_uv(fp, fn, tuple(map(float, lower)), tuple(map(float, upper)))
    return faces.reshape(shape), uv.reshape((*shape, 2))


def _positions(value: ArrayLike, name: str) -> np.ndarray:
    """``value`` as a C-contiguous float32 ``(..., 3)`` array of finite numbers."""
    a = real_array(value, name)
    if a.ndim < 1 or a.shape[-1] != 3:
        raise InvalidInputError(f"{name}: expected an array of shape (..., 3), got shape {a.shape}")
    with np.errstate(over="ignore"):
        f = np.ascontiguousarray(a, dtype=np.float32)
    finite = np.isfinite(f).all(axis=-1)
    if not finite.all():
        index = tuple(int(k) for k in np.argwhere(~finite)[0])
        raise InvalidInputError(
            f"{name} at index {index} is {a[index].tolist()}; expected finite float32 numbers"
        )
    return f
