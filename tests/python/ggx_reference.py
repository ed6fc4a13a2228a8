"""Brute-force float64 references for GGX prefiltering, written from the formulas of
docs/glossy.md ("GGX prefiltering") and independent of envmap's code: texel directions and exact
solid angles of cube and lat-long maps, and the N = V = R GGX convolution of their texels with the
standard deviation of an N-sample estimate of it."""

from __future__ import annotations

import numpy as np


def cube_texels(n: int) -> tuple[np.ndarray, np.ndarray]:
    """(6, n, n, 3) unit directions of the texel centres (the OpenGL cube table of
    docs/conventions.md) and (6, n, n) exact solid angles (atan2 of the face-plane corners)."""
    c = (np.arange(n) + 0.5) / n * 2 - 1
    sc, tc = np.meshgrid(c, c)  # [j, i]
    one = np.ones_like(sc)
    faces = [
        (one, -tc, -sc),
        (-one, -tc, sc),
        (sc, one, tc),
        (sc, -one, -tc),
        (sc, -tc, one),
        (-sc, -tc, -one),
    ]
    p = np.stack([np.stack(f, -1) for f in faces])
    d = p / np.linalg.norm(p, axis=-1, keepdims=True)
    e = np.linspace(-1, 1, n + 1)
    x, y = np.meshgrid(e, e)
    a = np.arctan2(x * y, np.sqrt(x * x + y * y + 1))
    omega = a[1:, 1:] - a[1:, :-1] - a[:-1, 1:] + a[:-1, :-1]
    return d, np.broadcast_to(omega, (6, n, n)).copy()


def latlong_texels(width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """(H, W, 3) unit directions of the texel centres (centre +z, top +y) and (H, W) solid angles."""
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(height) + 0.5) / height
    phi, theta = np.meshgrid(2 * np.pi * u, np.pi * v)
    d = np.stack([np.sin(phi) * np.sin(theta), np.cos(theta), -np.cos(phi) * np.sin(theta)], -1)
    t = np.pi * np.arange(height + 1) / height
    omega = (2 * np.pi / width) * (np.cos(t[:-1]) - np.cos(t[1:]))
    return d, np.broadcast_to(omega[:, None], (height, width)).copy()


def ggx_convolve(
    dirs: np.ndarray,
    omega: np.ndarray,
    radiance: np.ndarray,
    queries: np.ndarray,
    alpha: float,
    samples: int,
    chunk: int = 256,
) -> tuple[np.ndarray, np.ndarray]:
    """At each query direction R: mu = sum L D(h) max(0, R.l) Omega / sum D(h) max(0, R.l) Omega over
    the texels l (h = (R + l) / |R + l|), and sigma, the standard deviation of the ratio estimate of
    mu from `samples` directions drawn with density D(h) / 4 (the N = V = R reflection of GGX half
    vectors), each weighted by R.l. Returns (mu, sigma), shape queries.shape[:-1] + (channels,)."""
    d = dirs.reshape(-1, 3).astype(np.float64)
    om = omega.reshape(-1).astype(np.float64)
    lum = radiance.reshape(len(d), -1).astype(np.float64)
    q = queries.reshape(-1, 3).astype(np.float64)
    a2 = alpha * alpha
    mus, sigmas = [], []
    for i in range(0, len(q), chunk):
        rl = q[i : i + chunk] @ d.T
        cos_h2 = (1 + rl) / 2  # (R.h)^2
        p = a2 / (np.pi * (cos_h2 * (a2 - 1) + 1) ** 2) / 4 * om  # probability of each texel
        pw = p * np.maximum(rl, 0)
        ew = pw.sum(1)
        mu = pw @ lum / ew[:, None]
        var = np.stack(
            [
                (pw * np.maximum(rl, 0) * (lum[:, c] - mu[:, c : c + 1]) ** 2).sum(1)
                for c in range(lum.shape[1])
            ],
            -1,
        )
        mus.append(mu)
        sigmas.append(np.sqrt(var / samples) / ew[:, None])
    shape = (*queries.shape[:-1], -1)
    return np.concatenate(mus).reshape(shape), np.concatenate(sigmas).reshape(shape)
