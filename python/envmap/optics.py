"""Reflection, refraction, Fresnel reflectance and index-of-refraction presets, on numpy arrays.

The convention is GLSL's (and the report's), stated once in ``cpp/envmap/material/optics.h``:
the incident direction ``i`` points *toward* the surface, the normal ``n`` faces against it
(``n · i <= 0``) and ``eta = n1 / n2``, with ``n1`` the index on the side ``i`` comes from.

Directions have shape ``(..., 3)`` and need not be unit length: they are normalised here (a zero
or non-finite vector is an error). All arguments broadcast against each other with numpy's
rules (a direction's last axis excepted). Results are float32 when every numpy argument is
float32 and float64 otherwise (Python scalars do not count), computed in that precision by the
same C++ code the renderer runs. Bad input raises :class:`envmap.InvalidInputError` naming the
argument and the first offending index and value.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from envmap import _core
from envmap._arrays import real_array
from envmap.errors import InvalidInputError

__all__ = ["IOR", "IorTable", "fresnel", "reflect", "refract", "schlick"]


def reflect(i: ArrayLike, n: ArrayLike) -> np.ndarray:
    """Mirror reflection ``r = i - 2 n (n · i)`` of the incident directions ``i`` about ``n``.

    Args:
        i: incident directions, shape ``(..., 3)``, pointing toward the surface.
        n: surface normals, shape ``(..., 3)``; either orientation gives the same ``r``.

    Returns:
        Unit reflected directions, shape ``broadcast(i, n)``, pointing away from the surface.
    """
    dtype = _result_dtype(i, n)
    di, dn = _direction(i, "i", dtype), _direction(n, "n", dtype)
    shape = _broadcast_shape({"i": di.shape[:-1], "n": dn.shape[:-1]})
    out = _core.reflect(_rows(di, shape, 3), _rows(dn, shape, 3))
    return out.reshape((*shape, 3))


def refract(i: ArrayLike, n: ArrayLike, eta: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Transmitted directions by Snell's law, ``n1 sin θi = n2 sin θt``, as GLSL's ``refract``.

    ``t = eta i - (eta (n · i) + sqrt(k)) n`` with ``k = 1 - eta² (1 - (n · i)²)``; where
    ``k < 0`` (``sin² θt > 1``: total internal reflection) ``t`` is the zero vector.
    Unlike GLSL, ``n`` may face either way: it is first turned to face against ``i`` (GLSL's
    ``faceforward``), since ``eta`` already says which side is which.

    Args:
        i: incident directions, shape ``(..., 3)``, pointing toward the surface.
        n: surface normals, shape ``(..., 3)``.
        eta: ``n1 / n2``, finite and > 0, shape broadcastable with ``i[..., 0]``.

    Returns:
        ``(t, tir)``: unit transmitted directions (zero under TIR), shape ``broadcast + (3,)``,
        and a bool array, ``True`` where total internal reflection occurs.
    """
    dtype = _result_dtype(i, n, eta)
    di, dn = _direction(i, "i", dtype), _direction(n, "n", dtype)
    e = _positive(eta, "eta", dtype)
    shape = _broadcast_shape({"i": di.shape[:-1], "n": dn.shape[:-1], "eta": e.shape})
    fi, fn = _rows(di, shape, 3), _rows(dn, shape, 3)
    fn = np.where(np.einsum("ij,ij->i", fi, fn)[:, None] > 0, -fn, fn)
    t, tir = _core.refract(fi, np.ascontiguousarray(fn), _rows(e, shape, 0))
    return t.reshape((*shape, 3)), tir.reshape(shape)


def fresnel(cos_i: ArrayLike, n1: ArrayLike, n2: ArrayLike) -> np.ndarray:
    """Exact reflectance of a smooth dielectric interface for unpolarised light.

    ``R = (Rs + Rp) / 2`` with ``Rs = ((n1 cos θi − n2 cos θt) / (n1 cos θi + n2 cos θt))²`` and
    ``Rp = ((n1 cos θt − n2 cos θi) / (n1 cos θt + n2 cos θi))²``, ``cos θt`` from Snell's law;
    1 beyond the critical angle. Equal indices give 0.

    Args:
        cos_i: cosine of the angle of incidence, ``|n · i|``, in ``[0, 1]``.
        n1: index of the medium the light comes from, > 0.
        n2: index of the medium beyond the interface, > 0.

    Returns:
        Reflectance in ``[0, 1]``, shape ``broadcast(cos_i, n1, n2)``.
    """
    return _reflectance(_core.fresnel, cos_i, n1, n2)


def schlick(cos_i: ArrayLike, n1: ArrayLike, n2: ArrayLike) -> np.ndarray:
    """Schlick's approximation ``R0 + (1 − R0)(1 − c)⁵``, ``R0 = ((n1 − n2) / (n1 + n2))²``.

    ``c = cos θi`` when ``n1 <= n2``; when ``n1 > n2`` (leaving the denser medium) ``c = cos θt``
    from Snell's law, the customary form, and the result is 1 under total internal reflection.
    Arguments and result as :func:`fresnel`. Its largest departure from :func:`fresnel` over
    all angles, measured in the tests (the same either way through the interface): 0.036 for
    glass (1.5), 0.059 for water, 0.075 for diamond.
    """
    return _reflectance(_core.schlick, cos_i, n1, n2)


class IorTable(Mapping[str, float]):
    """The report's index-of-refraction presets, read-only: ``IOR["glass"]`` or ``IOR.glass``.

    vacuum 1.0, air 1.0003, water 1.3333, glass 1.5, plastic 1.5, diamond 2.417 (the table
    is the C++ core's, so both front ends agree).
    """

    __slots__ = ("_values",)

    def __init__(self, presets: Mapping[str, float]) -> None:
        object.__setattr__(self, "_values", dict(presets))

    def __getitem__(self, name: str) -> float:
        try:
            return self._values[name]
        except KeyError:
            raise KeyError(f"unknown IOR preset {name!r}; expected one of {list(self)}") from None

    def __getattr__(self, name: str) -> float:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(f"no IOR preset {name!r}; expected one of {list(self)}") from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("IOR presets are read-only")

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __dir__(self) -> list[str]:
        return [*super().__dir__(), *self._values]

    def __repr__(self) -> str:
        return f"IOR({', '.join(f'{k}={v}' for k, v in self._values.items())})"


IOR: IorTable = IorTable(dict(_core.ior_presets()))


# ---- validation and broadcasting -------------------------------------------------------------


def _result_dtype(*values: Any) -> np.dtype:
    arrays = [v for v in values if isinstance(v, (np.ndarray, np.generic))]
    if arrays and all(a.dtype == np.float32 for a in arrays):
        return np.dtype(np.float32)
    return np.dtype(np.float64)


def _real(value: Any, name: str, dtype: np.dtype) -> np.ndarray:
    return real_array(value, name).astype(dtype, copy=False)


def _reject(name: str, bad: np.ndarray, values: np.ndarray, expected: str) -> None:
    index = tuple(int(k) for k in np.argwhere(bad)[0])
    where = f" at index {index[0] if len(index) == 1 else index}" if index else ""
    value = values[index]
    shown = value.tolist() if isinstance(value, np.ndarray) else float(value)
    raise InvalidInputError(f"{name}{where} is {shown}; expected {expected}")


def _direction(value: Any, name: str, dtype: np.dtype) -> np.ndarray:
    """``value`` as unit vectors of ``dtype``; rejects wrong shapes, non-finite and zero vectors."""
    a = _real(value, name, dtype)
    if a.ndim < 1 or a.shape[-1] != 3:
        raise InvalidInputError(f"{name}: expected an array of shape (..., 3), got shape {a.shape}")
    finite = np.isfinite(a).all(axis=-1)
    if not finite.all():
        _reject(name, ~finite, a, "a vector of finite numbers")
    # Scale by the largest component first so tiny or huge vectors normalise without
    # underflow or overflow; only an exact zero vector has no direction.
    largest = np.abs(a).max(axis=-1, initial=0.0)
    if not (largest > 0).all():
        _reject(name, ~(largest > 0), a, "a nonzero direction")
    scaled = a / largest[..., None]
    return scaled / np.linalg.norm(scaled, axis=-1, keepdims=True)


def _positive(value: Any, name: str, dtype: np.dtype) -> np.ndarray:
    a = _real(value, name, dtype)
    ok = np.isfinite(a) & (a > 0)
    if not ok.all():
        _reject(name, ~ok, a, "a finite number > 0")
    return a


def _broadcast_shape(shapes: dict[str, tuple[int, ...]]) -> tuple[int, ...]:
    try:
        return np.broadcast_shapes(*shapes.values())
    except ValueError:
        listed = ", ".join(f"{k} {v}" for k, v in shapes.items())
        raise InvalidInputError(f"shapes do not broadcast together: {listed}") from None


def _rows(a: np.ndarray, shape: tuple[int, ...], width: int) -> np.ndarray:
    """``a`` broadcast to ``shape`` (plus its last axis if width > 0) as C-contiguous rows."""
    full = (*shape, width) if width else shape
    flat = np.broadcast_to(a, full).reshape((-1, width) if width else -1)
    return np.ascontiguousarray(flat)


def _reflectance(kernel: Any, cos_i: ArrayLike, n1: ArrayLike, n2: ArrayLike) -> np.ndarray:
    dtype = _result_dtype(cos_i, n1, n2)
    c = _real(cos_i, "cos_i", dtype)
    ok = (c >= 0) & (c <= 1)
    if not ok.all():
        _reject("cos_i", ~ok, c, "a cosine in [0, 1] (the absolute value |n · i|)")
    a, b = _positive(n1, "n1", dtype), _positive(n2, "n2", dtype)
    shape = _broadcast_shape({"cos_i": c.shape, "n1": a.shape, "n2": b.shape})
    return kernel(_rows(c, shape, 0), _rows(a, shape, 0), _rows(b, shape, 0)).reshape(shape)
