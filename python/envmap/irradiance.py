"""Spherical-harmonic irradiance (Ramamoorthi & Hanrahan 2001) of any environment map.

:func:`sh_irradiance` projects a map's radiance onto the real spherical harmonics of bands
0..order (order 2: the nine coefficients of "SH9"); :func:`sh_eval_irradiance` evaluates the
irradiance ``E(n) = sum_l A_l w_l sum_m L_lm Y_lm(n)`` of the clamped-cosine lobe
(``A_0 = pi``, ``A_1 = 2 pi / 3``, ``A_2 = pi / 4``) at any normals; :func:`sh_irradiance_cube`
bakes E into a :class:`envmap.CubeMap`. The basis, its index order and normalisation, the
integration and the windows ``w_l`` are in docs/glossy.md (and cpp/envmap/environment/
sh_irradiance.h).

Basis, index k = l (l + 1) + m, world axes (y up; the lat-long centre is +z)::

    k 0 Y00  = 1/(2 sqrt(pi))          k 4 Y2-2 = sqrt(15/(4 pi)) x y
    k 1 Y1-1 = sqrt(3/(4 pi)) y        k 5 Y2-1 = sqrt(15/(4 pi)) y z
    k 2 Y10  = sqrt(3/(4 pi)) z        k 6 Y20  = sqrt(5/(16 pi)) (3 z^2 - 1)
    k 3 Y11  = sqrt(3/(4 pi)) x        k 7 Y21  = sqrt(15/(4 pi)) x z
                                       k 8 Y22  = sqrt(15/(16 pi)) (x^2 - y^2)
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from envmap import _core
from envmap.names import check

__all__ = [
    "SH_COSINE_LOBE",
    "sh_eval_irradiance",
    "sh_irradiance",
    "sh_irradiance_cube",
    "sh_window_weights",
]

#: A_l of the clamped cosine for bands l = 0, 1, 2.
SH_COSINE_LOBE: tuple[float, float, float] = (np.pi, 2.0 * np.pi / 3.0, np.pi / 4.0)


def sh_irradiance(map: _core.EnvironmentMap, order: int = 2, *, threads: int = 0) -> np.ndarray:
    """The ((order + 1)^2, 3) float64 SH coefficients L_lm of the radiance of ``map``.

    In world space: the map's ``to_world`` and ``scale`` are applied. Lat-long maps integrate
    the basis exactly over each texel; cube maps weight each texel's centre by its exact solid
    angle; flat maps (sphere, angular, fisheye, dual fisheye) are integrated by a cube
    quadrature of their height per face edge reading their nearest texel. ``order`` is
    0, 1 or 2. The result is the same for any ``threads`` (0 = all cores).
    """
    return _core.sh_irradiance(map, order=order, threads=threads)


def sh_eval_irradiance(
    coeffs: npt.ArrayLike, normals: npt.ArrayLike, *, window: str = "none"
) -> np.ndarray:
    """Irradiance E(n) (..., 3) float64 at ``normals`` (..., 3; normalised here) from ``coeffs``.

    ``coeffs`` is the (1 | 4 | 9, 3) output of :func:`sh_irradiance`. ``window`` ("none",
    "hanning", "lanczos"; see :func:`sh_window_weights`) damps the higher bands against ringing.
    A white Lambertian surface of normal n reflects radiance E(n) / pi.
    """
    check("sh_window", window, "window: ")
    return _core.sh_eval_irradiance(
        np.asarray(coeffs, dtype=np.float64), np.asarray(normals, dtype=np.float64), window=window
    )


def sh_irradiance_cube(
    coeffs: npt.ArrayLike, size: int = 32, *, window: str = "none", threads: int = 0
) -> _core.CubeMap:
    """An RGB :class:`envmap.CubeMap` of ``size`` x ``size`` faces holding E(n) at each texel's
    direction (E, not E / pi), from ``coeffs`` as :func:`sh_eval_irradiance`."""
    check("sh_window", window, "window: ")
    return _core.sh_irradiance_cube(
        np.asarray(coeffs, dtype=np.float64), size, window=window, threads=threads
    )


def sh_window_weights(order: int = 2, window: str = "none") -> np.ndarray:
    """The window's weights w_l for bands l = 0..order: 1 ("none"), ``(1 + cos(pi l / (order + 1))) / 2``
    ("hanning"), ``sinc(l / (order + 1))`` ("lanczos", the Lanczos sigma factor)."""
    check("sh_window", window, "window: ")
    x = np.arange(order + 1) / (order + 1)
    if window == "hanning":
        return 0.5 * (1.0 + np.cos(np.pi * x))
    if window == "lanczos":
        return np.sinc(x)
    return np.ones(order + 1)
