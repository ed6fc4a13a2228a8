"""SH irradiance (envmap.sh_irradiance, Ramamoorthi & Hanrahan 2001) against what we did not
write: E = pi L for a constant sky; a single texel against the clamped cosine max(0, n.w) L Omega
and against the closed form of SH9's truncated cosine lobe; the projection against an
independent float64 numpy integration of the same texels (Gauss-Legendre per lat-long texel;
cube texel solid angles from Van Oosterom-Strackee triangles); every layout of the same content
agrees; to_world against rotated normals and against np.roll of the lat-long texels."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from envmap.irradiance import SH_COSINE_LOBE, sh_window_weights
from helpers import unit_vectors

K0 = 0.5 / np.sqrt(np.pi)
K1 = np.sqrt(3 / (4 * np.pi))
K2 = np.sqrt(15 / (4 * np.pi))
K20 = np.sqrt(5 / (16 * np.pi))
K22 = np.sqrt(15 / (16 * np.pi))


def basis(d: np.ndarray) -> np.ndarray:
    """The nine real SH (docs/glossy.md's table) at unit directions (..., 3) -> (..., 9)."""
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    return np.stack(
        [
            np.full_like(x, K0),
            K1 * y,
            K1 * z,
            K1 * x,
            K2 * x * y,
            K2 * y * z,
            K20 * (3 * z * z - 1),
            K2 * x * z,
            K22 * (x * x - y * y),
        ],
        axis=-1,
    )


def latlong_dirs(theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """docs/conventions.md's lat-long direction of colatitude theta and longitude phi = 2 pi u."""
    st = np.sin(theta)
    return np.stack([np.sin(phi) * st, np.cos(theta) + 0 * phi, -np.cos(phi) * st], axis=-1)


def numpy_latlong_sh(texels: np.ndarray) -> np.ndarray:
    """(9, 3) projection of a lat-long image, each texel constant, by 4 x 4 Gauss-Legendre per
    texel in (theta, phi) with weight sin(theta) (exact to ~1e-12 for these smooth integrands)."""
    h, w = texels.shape[:2]
    g, gw = np.polynomial.legendre.leggauss(4)
    dt, dp = np.pi / h, 2 * np.pi / w
    theta = (np.arange(h)[:, None] + (g[None, :] + 1) / 2) * dt  # (h, 4)
    phi = (np.arange(w)[:, None] + (g[None, :] + 1) / 2) * dp  # (w, 4)
    d = latlong_dirs(theta[:, None, :, None], phi[None, :, None, :])  # (h, w, 4, 4, 3)
    weight = (gw[:, None] * gw[None, :] / 4 * dt * dp)[None, None] * np.sin(theta)[:, None, :, None]
    y = np.einsum("hwabk,hwab->hwk", basis(d), weight)  # per-texel basis integrals
    return np.einsum("hwk,hwc->kc", y, texels.astype(np.float64))


def triangle_solid_angle(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Van Oosterom & Strackee 1983: the solid angle of the spherical triangle of unit a, b, c."""
    num = np.einsum("...i,...i", a, np.cross(b, c))
    den = (
        1
        + np.einsum("...i,...i", a, b)
        + np.einsum("...i,...i", b, c)
        + np.einsum("...i,...i", c, a)
    )
    return 2 * np.abs(np.arctan2(num, den))


def numpy_cube_sh(faces: np.ndarray) -> np.ndarray:
    """(9, 3): each texel's radiance x the basis at its centre x its solid angle (the spherical
    quadrilateral of its corner directions: cube texel edges are great-circle arcs)."""
    n = faces.shape[1]
    total = np.zeros((9, 3))
    e = np.arange(n + 1) / n
    c = (np.arange(n) + 0.5) / n
    for face in range(6):
        s, t = np.meshgrid(e, e)
        corners = envmap.cube_dir(np.full(s.shape, face), np.stack([s, t], -1))  # (n+1, n+1, 3)
        p00, p10, p01, p11 = corners[:-1, :-1], corners[:-1, 1:], corners[1:, :-1], corners[1:, 1:]
        omega = triangle_solid_angle(p00, p10, p11) + triangle_solid_angle(p00, p11, p01)
        sc, tc = np.meshgrid(c, c)
        centre = envmap.cube_dir(np.full(sc.shape, face), np.stack([sc, tc], -1))
        total += np.einsum("jik,ji,jic->kc", basis(centre), omega, faces[face].astype(np.float64))
    return total


def smooth_sky(d: np.ndarray) -> np.ndarray:
    """A positive RGB radiance with content in bands 0..2 and beyond (so truncation matters)."""
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    r = 1.0 + 0.5 * x + 0.3 * y * z + 0.4 * np.maximum(y, 0) ** 3
    g = 0.8 + 0.2 * (x * x - y * y) + 0.3 * z
    b = 0.6 + 0.5 * np.maximum(y, 0) + 0.1 * x * z
    return np.stack([r, g, b], axis=-1).astype(np.float32)


def smooth_latlong(w: int = 256) -> np.ndarray:
    h = w // 2
    theta = (np.arange(h) + 0.5) / h * np.pi
    phi = (np.arange(w) + 0.5) / w * 2 * np.pi
    return smooth_sky(latlong_dirs(theta[:, None], phi[None, :]))


def test_constant_environment_gives_pi_l(rng: np.random.Generator) -> None:
    radiance = np.array([0.5, 2.0, 3.0], np.float32)
    n = unit_vectors(rng, 200)
    maps = {
        "latlong": envmap.LatLongMap(np.broadcast_to(radiance, (20, 40, 3)).copy()),
        "cube": envmap.CubeMap(np.broadcast_to(radiance, (6, 8, 8, 3)).copy()),
        "grey latlong": envmap.LatLongMap(np.full((16, 32), 2.0, np.float32), scale=0.25),
        "angular": envmap.AngularMap(np.broadcast_to(radiance, (32, 32, 3)).copy()),
        "sphere": envmap.SphereMap(np.broadcast_to(radiance, (32, 32, 3)).copy()),
        "dual fisheye": envmap.DualFisheyeMap(
            np.broadcast_to(radiance, (16, 32, 3)).copy(), fov=200
        ),
    }
    for name, m in maps.items():
        expected = np.full(3, 0.5) if name == "grey latlong" else radiance
        coeffs = envmap.sh_irradiance(m)
        assert coeffs.shape == (9, 3), name
        e = envmap.sh_eval_irradiance(coeffs, n)
        np.testing.assert_allclose(
            e, np.broadcast_to(np.pi * expected, e.shape), rtol=2e-6, err_msg=name
        )
        for window in ("hanning", "lanczos"):  # w_0 = 1: a constant sky is untouched
            ew = envmap.sh_eval_irradiance(coeffs, n, window=window)
            np.testing.assert_allclose(ew, e, rtol=2e-6, err_msg=f"{name} {window}")


def sh9_cosine(t: np.ndarray) -> np.ndarray:
    """SH9's clamped cosine: sum_l A_l (2l + 1)/(4 pi) P_l(t) for l <= 2 (Ramamoorthi & Hanrahan)."""
    a0, a1, a2 = SH_COSINE_LOBE
    return a0 / (4 * np.pi) + a1 * 3 / (4 * np.pi) * t + a2 * 5 / (4 * np.pi) * (3 * t * t - 1) / 2


def test_single_texel_matches_clamped_cosine_within_sh9_truncation(
    rng: np.random.Generator,
) -> None:
    h, w, j, i, radiance = 128, 256, 40, 70, 1000.0
    texels = np.zeros((h, w, 3), np.float32)
    texels[j, i] = radiance
    m = envmap.LatLongMap(texels)
    coeffs = envmap.sh_irradiance(m)
    # The independent float64 projection of the same texels.
    np.testing.assert_allclose(
        coeffs, numpy_latlong_sh(texels), rtol=1e-4, atol=1e-4 * np.abs(coeffs).max()
    )

    omega_dir = latlong_dirs(np.pi * (j + 0.5) / h, 2 * np.pi * (i + 0.5) / w)
    solid_angle = 2 * np.pi / w * (np.cos(np.pi * j / h) - np.cos(np.pi * (j + 1) / h))
    n = unit_vectors(rng, 500)
    cos = n @ omega_dir
    e = envmap.sh_eval_irradiance(coeffs, n)[:, 0]
    exact = np.maximum(cos, 0) * radiance * solid_angle
    # SH9's lobe for a point source, to the texel's extent (~0.025 rad) ...
    np.testing.assert_allclose(
        e, sh9_cosine(cos) * radiance * solid_angle, atol=2e-3 * radiance * solid_angle
    )
    # ... whose distance from the true clamped cosine is SH9's known truncation error.
    t = np.linspace(-1, 1, 20001)
    bound = np.abs(sh9_cosine(t) - np.maximum(t, 0)).max()
    # R&H: a few per cent of E on average; 0.094 L Omega at most (at n.w = 0).
    assert 0.08 < bound < 0.1
    err = np.abs(e - exact) / (radiance * solid_angle)
    assert err.max() <= bound + 2e-3
    assert err.max() > 0.5 * bound  # the truncation is there: SH9 is not the exact cosine


def test_projection_equals_independent_numpy(rng: np.random.Generator) -> None:
    texels = rng.uniform(0, 5, (24, 48, 3)).astype(np.float32)
    got = envmap.sh_irradiance(envmap.LatLongMap(texels))
    np.testing.assert_allclose(got, numpy_latlong_sh(texels), rtol=1e-4, atol=1e-5)
    faces = rng.uniform(0, 5, (6, 12, 12, 3)).astype(np.float32)
    got = envmap.sh_irradiance(envmap.CubeMap(faces))
    np.testing.assert_allclose(got, numpy_cube_sh(faces), rtol=1e-4, atol=1e-6)
    # Lower orders are prefixes; one- and four-channel maps read as grey / ignore alpha.
    np.testing.assert_array_equal(envmap.sh_irradiance(envmap.CubeMap(faces), order=1), got[:4])
    np.testing.assert_array_equal(envmap.sh_irradiance(envmap.CubeMap(faces), order=0), got[:1])
    grey = envmap.sh_irradiance(envmap.CubeMap(faces[..., 0]))
    np.testing.assert_allclose(grey, np.repeat(got[:, :1], 3, axis=1), rtol=1e-12)
    rgba = np.concatenate([faces, np.full((*faces.shape[:3], 1), 7.0, np.float32)], axis=-1)
    np.testing.assert_array_equal(envmap.sh_irradiance(envmap.CubeMap(rgba)), got)


def test_every_layout_of_the_same_content_agrees(rng: np.random.Generator) -> None:
    texels = smooth_latlong(512)
    latlong = envmap.LatLongMap(texels)
    reference = envmap.sh_irradiance(latlong)
    n = unit_vectors(rng, 300)
    e_ref = envmap.sh_eval_irradiance(reference, n)
    # The cube made by evaluating the same radiance at its texel centres (not by our conversion).
    size = 64
    c = (np.arange(size) + 0.5) / size
    s, t = np.meshgrid(c, c)
    faces = np.stack(
        [smooth_sky(envmap.cube_dir(np.full(s.shape, f), np.stack([s, t], -1))) for f in range(6)]
    )
    e_cube = envmap.sh_eval_irradiance(envmap.sh_irradiance(envmap.CubeMap(faces)), n)
    np.testing.assert_allclose(e_cube, e_ref, rtol=2e-4)
    # Flat layouts by conversion of the lat-long map (supersampled resampling; nearest-texel
    # quadrature of their texels).
    for name, m in {
        "angular": latlong.to_angular(384),
        "sphere": latlong.to_sphere(384),
        "dual fisheye": latlong.to_dual_fisheye(256, 200.0),
        "fisheye 360": latlong.to_fisheye(384, 360.0),
    }.items():
        e = envmap.sh_eval_irradiance(envmap.sh_irradiance(m), n)
        np.testing.assert_allclose(e, e_ref, rtol=5e-4, err_msg=name)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def test_to_world_equals_rotating_the_normals(rng: np.random.Generator) -> None:
    texels = rng.uniform(0, 3, (32, 64, 3)).astype(np.float32)
    rot = random_rotation(rng)
    n = unit_vectors(rng, 200)
    source = envmap.LatLongMap(texels)
    for m in (source, source.to_cube(16), source.to_angular(48)):
        base = envmap.sh_irradiance(m)
        turned = envmap.sh_irradiance(m.transformed(to_world=rot, scale=2.5))
        # E_world(n) = scale * E_map(to_world^T n)
        np.testing.assert_allclose(
            envmap.sh_eval_irradiance(turned, n),
            2.5 * envmap.sh_eval_irradiance(base, n @ rot),
            rtol=1e-5,
            atol=1e-6 * np.abs(base).max(),
        )
    # A quarter turn about +y reads the texels at u + 1/4 (docs/conventions.md): np.roll.
    quarter = envmap.transform.rotate(90, [0, 1, 0])[:3, :3]
    turned = envmap.sh_irradiance(envmap.LatLongMap(texels, to_world=quarter))
    rolled = envmap.sh_irradiance(envmap.LatLongMap(np.roll(texels, -64 // 4, axis=1).copy()))
    np.testing.assert_allclose(turned, rolled, rtol=1e-5, atol=1e-5 * np.abs(rolled).max())


def test_irradiance_cube_and_windows(rng: np.random.Generator) -> None:
    coeffs = envmap.sh_irradiance(envmap.LatLongMap(smooth_latlong(128)))
    cube = envmap.sh_irradiance_cube(coeffs, 8)
    assert isinstance(cube, envmap.CubeMap) and cube.shape == (6, 8, 8, 3)
    c = (np.arange(8) + 0.5) / 8
    s, t = np.meshgrid(c, c)
    dirs = np.stack([envmap.cube_dir(np.full(s.shape, f), np.stack([s, t], -1)) for f in range(6)])
    # E at each texel direction, by numpy from the formula (not by sh_eval_irradiance).
    a = np.repeat(np.array(SH_COSINE_LOBE), [1, 3, 5])
    for window in ("none", "hanning", "lanczos"):
        w = np.repeat(sh_window_weights(2, window), [1, 3, 5])
        expected = np.einsum("...k,k,kc->...c", basis(dirs), a * w, coeffs)
        got = np.asarray(envmap.sh_irradiance_cube(coeffs, 8, window=window).data)
        np.testing.assert_allclose(got, expected, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(
            envmap.sh_eval_irradiance(coeffs, dirs, window=window), expected, rtol=1e-12
        )
    np.testing.assert_allclose(sh_window_weights(2, "hanning"), [1, 0.75, 0.25])
    np.testing.assert_allclose(sh_window_weights(2, "lanczos"), [1, np.sinc(1 / 3), np.sinc(2 / 3)])


def test_same_result_for_any_thread_count() -> None:
    texels = smooth_latlong(256) * np.float32(3.7)
    m = envmap.LatLongMap(texels)
    one = envmap.sh_irradiance(m, threads=1)
    np.testing.assert_array_equal(one, envmap.sh_irradiance(m, threads=2))
    np.testing.assert_array_equal(one, envmap.sh_irradiance(m, threads=5))
    cube = m.to_cube(24)
    np.testing.assert_array_equal(
        envmap.sh_irradiance(cube, threads=1), envmap.sh_irradiance(cube, threads=3)
    )


def test_bad_input_names_the_argument() -> None:
    m = envmap.LatLongMap(np.ones((4, 8, 3), np.float32))
    with pytest.raises(envmap.InvalidInputError, match="order"):
        envmap.sh_irradiance(m, order=3)
    coeffs = envmap.sh_irradiance(m)
    with pytest.raises(envmap.InvalidInputError, match="coeffs"):
        envmap.sh_eval_irradiance(coeffs[:5], [0, 0, 1])
    with pytest.raises(envmap.InvalidInputError, match="normals"):
        envmap.sh_eval_irradiance(coeffs, [[0, 0, 0]])
    with pytest.raises(envmap.InvalidInputError, match="normals"):
        envmap.sh_eval_irradiance(coeffs, [0, 1])
    with pytest.raises(envmap.InvalidInputError, match="window"):
        envmap.sh_eval_irradiance(coeffs, [0, 0, 1], window="gauss")
    with pytest.raises(envmap.InvalidInputError, match="coeffs"):
        envmap.sh_irradiance_cube(np.full((9, 3), np.nan), 4)
    with pytest.raises(envmap.InvalidInputError, match="size"):
        envmap.sh_irradiance_cube(coeffs, 0)


def test_windows_cost_what_docs_glossy_md_says(rng: np.random.Generator) -> None:
    """docs/glossy.md's point-source row: the true clamped cosine of a single texel against
    each window's E (the table's figures, to their printed precision)."""
    h, w = 64, 128
    texels = np.zeros((h, w, 3), np.float32)
    texels[20, 30] = 1000.0
    coeffs = envmap.sh_irradiance(envmap.LatLongMap(texels))
    omega_dir = latlong_dirs(np.pi * 20.5 / h, 2 * np.pi * 30.5 / w)
    solid_angle = 2 * np.pi / w * (np.cos(np.pi * 20 / h) - np.cos(np.pi * 21 / h))
    n = unit_vectors(rng, 4000)
    exact = np.maximum(n @ omega_dir, 0) * 1000.0 * solid_angle
    stats = {}
    for window in ("none", "hanning", "lanczos"):
        e = envmap.sh_eval_irradiance(coeffs, n, window=window)[:, 0]
        stats[window] = (np.abs(e - exact).mean() / exact.max(), e.min() / exact.max())
    np.testing.assert_allclose([stats[k][1] for k in stats], [-0.040, -0.047, -0.034], atol=2e-3)
    np.testing.assert_allclose(
        [stats[k][0] for k in stats], [0.030, 0.102, 0.079], rtol=0.1
    )  # sampling noise of the mean
