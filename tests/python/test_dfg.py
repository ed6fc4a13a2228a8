"""The split-sum DFG table (docs/glossy.md, "Split-sum DFG table") against a float64 integral
computed here independently: scipy's adaptive quadrature over the half-vector's polar angle,
Gauss-Legendre over its azimuth restricted to where the reflected direction is above the
horizon; the F0 = 1 furnace against test_rough_materials.py's albedo; dfg.exr read back with
OpenImageIO."""

from __future__ import annotations

from pathlib import Path

import envmap
import numpy as np
import OpenImageIO as oiio
import pytest
from scipy.integrate import quad_vec
from test_rough_materials import _ggx_albedo_normal_incidence

_PHI_X, _PHI_W = np.polynomial.legendre.leggauss(96)


def _lambda(cos_t: np.ndarray | float, alpha: float) -> np.ndarray:
    c2 = np.asarray(cos_t, dtype=np.float64) ** 2
    tan2 = np.maximum(0.0, 1.0 - c2) / np.maximum(c2, 1e-300)
    return 0.5 * (np.sqrt(1.0 + alpha * alpha * tan2) - 1.0)


def reference_dfg(n_dot_v: float, alpha: float) -> np.ndarray:
    """(scale, bias): the integrals of (1 - Fc) and Fc times D(h) G2(v, l) / (4 n.v) over l,
    written as integrals over the half vector h (dw_l = 4 (v.h) dw_h), float64. alpha = 0 is
    the mirror: h = n, v.h = n.v, G2 = 1."""
    if alpha == 0.0:
        fc = (1.0 - n_dot_v) ** 5
        return np.array([1.0 - fc, fc])
    nv, sv = n_dot_v, np.sqrt(1.0 - n_dot_v * n_dot_v)
    theta_v = np.arccos(nv)
    # In the plane of v, l = reflect(v, h) reaches the horizon at theta_h = (pi/2 -+ theta_v) / 2:
    # below the first the whole azimuth circle counts, beyond the second none.
    theta_full, theta_max = (np.pi / 2 - theta_v) / 2, (np.pi / 2 + theta_v) / 2
    lambda_v = _lambda(nv, alpha)

    def over_azimuth(theta_h: float) -> np.ndarray:
        ch, sh = np.cos(theta_h), np.sin(theta_h)
        if theta_h <= theta_full or sh == 0.0:
            phi_max = np.pi
        else:  # l.z = 2 (v.h) cos theta_h - n.v > 0  <=>  cos phi > c0
            c0 = (nv / (2 * ch) - nv * ch) / (sv * sh)
            phi_max = float(np.arccos(np.clip(c0, -1.0, 1.0)))
        phi = phi_max * (_PHI_X + 1) / 2
        w = _PHI_W * phi_max  # both signs of phi
        vh = sv * sh * np.cos(phi) + nv * ch
        lz = 2 * vh * ch - nv
        a2 = alpha * alpha
        d = a2 / (np.pi * (ch * ch * (a2 - 1) + 1) ** 2)
        g2 = 1.0 / (1.0 + lambda_v + _lambda(np.maximum(lz, 1e-300), alpha))
        f = np.where(lz > 0, d * g2 * vh / nv, 0.0) * sh
        fc = np.clip(1 - vh, 0, 1) ** 5
        return np.array([np.sum(w * f * (1 - fc)), np.sum(w * f * fc)])

    breaks = sorted(
        {p for p in (theta_full, np.arctan(alpha), np.arctan(3 * alpha)) if 0 < p < theta_max}
    )
    value, _ = quad_vec(
        over_azimuth, 0.0, theta_max, epsabs=1e-7, epsrel=1e-8, points=breaks, limit=2000
    )
    return value


def _worst(points: np.ndarray, values: np.ndarray) -> tuple[float, np.ndarray]:
    errors = np.array([np.abs(v - reference_dfg(*p)).max() for p, v in zip(points, values)])
    k = int(np.argmax(errors))
    return float(errors[k]), points[k]


def test_table_nodes_match_the_float64_integral() -> None:
    table = envmap.dfg_table()
    n = envmap.split_sum.DFG_TABLE_SIZE
    nv, alpha = envmap.dfg_table_axes()
    idx = sorted({0, 2, 8, 24, 44, n - 1})
    points = np.array([(max(nv[i], 1e-6), alpha[j]) for i in idx for j in idx])
    values = np.array([table[i, j] for i in idx for j in idx])
    worst, where = _worst(points, values)
    print(f"worst node error {worst:.2e} at (n.v, alpha) = {where}")
    assert table.shape == (n, n, 2) and table.dtype == np.float64
    assert worst < 1e-3


def test_lookups_between_nodes_match_the_float64_integral() -> None:
    rng = np.random.default_rng(13)
    points = np.stack([rng.uniform(0.01, 1.0, 40), rng.uniform(0.0, 1.0, 40) ** 2], -1)
    worst, where = _worst(points, envmap.dfg(points[:, 0], points[:, 1]))
    print(f"worst lookup error (n.v >= 0.01) {worst:.2e} at (n.v, alpha) = {where}")
    assert worst < 1e-3


def test_other_sizes_are_the_same_quadrature_and_independent_of_threads() -> None:
    small = envmap.dfg_table(9, threads=1)
    assert np.array_equal(small, envmap.dfg_table(9, threads=2))
    nv, alpha = envmap.dfg_table_axes(9)
    assert np.array_equal(nv, (np.arange(9) / 8) ** 3)
    for i, j in [(1, 1), (3, 5), (8, 2), (6, 8)]:
        assert np.abs(small[i, j] - reference_dfg(nv[i], alpha[j])).max() < 1e-3
    # The cached table's corners are nodes of every size.
    assert np.array_equal(small[[0, -1]][:, [0, -1]], envmap.dfg_table()[[0, -1]][:, [0, -1]])


@pytest.mark.parametrize("alpha", [0.25, 0.5, 1.0])
def test_f0_one_is_the_white_furnace_albedo(alpha: float) -> None:
    scale, bias = envmap.dfg(1.0, alpha)
    expected = _ggx_albedo_normal_incidence(alpha)
    print(f"alpha {alpha}: scale + bias {scale + bias:.6f}, rough-materials albedo {expected:.6f}")
    assert abs(scale + bias - expected) < 1e-3


def fc_nodes() -> np.ndarray:
    return (1.0 - np.maximum(envmap.dfg_table_axes()[0], 1e-6)) ** 5


def test_alpha_zero_is_the_mirror() -> None:
    nv = np.linspace(0.0, 1.0, 11)
    fc = (1.0 - nv) ** 5
    got = envmap.dfg(nv, 0.0)
    assert np.allclose(got[..., 0], 1.0 - fc, atol=1e-3) and np.allclose(got[..., 1], fc, atol=1e-3)
    assert np.allclose(
        envmap.dfg_table()[:, 0], np.stack([1.0 - fc_nodes(), fc_nodes()], -1), atol=1e-6
    )


def test_dfg_broadcasts_and_clamps() -> None:
    nv = np.array([[0.2], [0.5], [0.9]])
    alpha = np.array([0.0, 0.1, 0.4, 1.0])
    got = envmap.dfg(nv, alpha)
    assert got.shape == (3, 4, 2)
    assert np.array_equal(got[1, 2], envmap.dfg(0.5, 0.4))
    assert np.array_equal(envmap.dfg(-1.0, 2.0), envmap.dfg(0.0, 1.0))
    table = envmap.dfg_table()
    assert np.array_equal(envmap.dfg(1.0, 1.0), table[-1, -1])
    nodes_nv, nodes_alpha = envmap.dfg_table_axes()
    assert np.allclose(envmap.dfg(nodes_nv[20], nodes_alpha[30]), table[20, 30], atol=1e-12)


def test_save_dfg_writes_an_exr_that_openimageio_reads(tmp_path: Path) -> None:
    path = tmp_path / "dfg.exr"
    envmap.save_dfg(path)
    image = oiio.ImageInput.open(str(path))
    assert image is not None, oiio.geterror()
    spec = image.spec()
    pixels = image.read_image(0, 0, 0, spec.nchannels, oiio.FLOAT)
    image.close()
    n = envmap.split_sum.DFG_TABLE_SIZE
    assert (spec.width, spec.height, spec.nchannels) == (n, n, 3)
    assert list(spec.channelnames) == ["R", "G", "B"]
    table = envmap.dfg_table().astype(np.float32)
    assert np.array_equal(pixels[..., :2], table) and not pixels[..., 2].any()


@pytest.mark.parametrize("size", [1, 1025, True, 2.5, "64"])
def test_bad_sizes_name_the_argument(size: object) -> None:
    with pytest.raises(envmap.InvalidInputError, match="size"):
        envmap.dfg_table(size)  # type: ignore[arg-type]
