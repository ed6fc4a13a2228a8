"""GGX prefiltering (CubeMap / LatLongMap.prefilter_ggx, docs/glossy.md "GGX prefiltering") against
what we did not write: a brute-force float64 numpy GGX convolution of the source texels
(ggx_reference.py) within 4 standard deviations of the sampling noise, a constant map staying
constant, level 0 equal to the source, the alpha-per-level formula, a 1e5 sun without fireflies
(and with them when the mip selection is switched off), rotation and scale in world space,
determinism across thread counts, and clear errors for bad input."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from ggx_reference import cube_texels, ggx_convolve, latlong_texels
from helpers import unit_vectors

SUN = np.array([0.3, 0.8, 0.52]) / np.linalg.norm([0.3, 0.8, 0.52])


def smooth_content(d: np.ndarray) -> np.ndarray:
    """A smooth RGB environment with a soft highlight, at unit directions (..., 3)."""
    glow = 2 * np.exp(4 * (d @ SUN - 1))
    return np.stack(
        [
            1 + 0.5 * d[..., 0] + glow,
            1 + 0.3 * d[..., 1] * d[..., 2],
            0.5 + 0.4 * d[..., 2] ** 2 + 0.5 * glow,
        ],
        -1,
    ).astype(np.float32)


def smooth_cube(n: int = 16) -> tuple[envmap.CubeMap, np.ndarray, np.ndarray]:
    d, omega = cube_texels(n)
    return envmap.CubeMap(smooth_content(d)), d, omega


def smooth_latlong(width: int = 32) -> tuple[envmap.LatLongMap, np.ndarray, np.ndarray]:
    d, omega = latlong_texels(width, width // 2)
    return envmap.LatLongMap(smooth_content(d)), d, omega


def level_directions(level: envmap.EnvironmentMap) -> np.ndarray:
    if level.layout == "cube":
        return cube_texels(level.size)[0]
    h, w, _ = level.data.shape
    return latlong_texels(w, h)[0]


def test_alpha_per_level_mapping() -> None:
    for levels in (2, 6, 9):
        k = np.arange(levels)
        alphas = np.array([envmap.alpha_for_level(float(x), levels) for x in k])
        np.testing.assert_allclose(alphas, (k / (levels - 1)) ** 2, rtol=0, atol=1e-15)
        back = [envmap.level_for_alpha(a, levels) for a in alphas]
        np.testing.assert_allclose(back, k, atol=1e-12)
        a = np.linspace(0, 1, 17)
        np.testing.assert_allclose(
            [envmap.level_for_alpha(x, levels) for x in a], np.sqrt(a) * (levels - 1), atol=1e-12
        )
    assert envmap.level_for_alpha(0.5, 1) == 0.0 and envmap.alpha_for_level(0.0, 1) == 0.0
    assert envmap.level_for_alpha(4.0, 6) == 5.0  # clamped
    cube, _, _ = smooth_cube(8)
    pm = cube.prefilter_ggx(levels=5, samples=16)
    assert pm.levels == 5 and [pm.alpha(k) for k in range(5)] == [(k / 4) ** 2 for k in range(5)]


@pytest.mark.parametrize("make", [smooth_cube, smooth_latlong])
def test_level0_is_the_source(make) -> None:
    source, _, _ = make()
    pm = source.prefilter_ggx(levels=4, samples=64)
    np.testing.assert_allclose(pm.level(0).data, source.data, rtol=0, atol=1e-5)
    assert pm.alpha(0) == 0.0
    # Level k halves the size of level k - 1.
    shapes = [pm.level(k).data.shape for k in range(4)]
    assert all(s[-2] == max(1, shapes[0][-2] >> k) for k, s in enumerate(shapes))


@pytest.mark.parametrize("layout", ["cube", "latlong"])
def test_constant_map_stays_constant(layout: str) -> None:
    value = np.array([0.7, 1.3, 2.5], np.float32)
    if layout == "cube":
        source = envmap.CubeMap(np.broadcast_to(value, (6, 16, 16, 3)).copy())
    else:
        source = envmap.LatLongMap(np.broadcast_to(value, (16, 32, 3)).copy())
    for size in (None, 8, 24):
        pm = source.prefilter_ggx(levels=6, samples=128, size=size)
        for k in range(pm.levels):
            np.testing.assert_allclose(
                pm.level(k).data, np.broadcast_to(value, pm.level(k).data.shape), rtol=1e-5
            )
    dirs = unit_vectors(np.random.default_rng(3), 500)
    np.testing.assert_allclose(
        pm.lookup(dirs, np.linspace(0, 1, 500)), np.broadcast_to(value, (500, 3)), rtol=1e-5
    )


@pytest.mark.parametrize("make", [smooth_cube, smooth_latlong])
def test_levels_match_brute_force_convolution(make) -> None:
    source, d, omega = make()
    samples = 1024
    pm = source.prefilter_ggx(levels=6, samples=samples)
    for k in range(1, pm.levels):
        level = pm.level(k).data
        mu, sigma = ggx_convolve(
            d, omega, source.data, level_directions(pm.level(k)), pm.alpha(k), samples
        )
        z = np.abs(level - mu) / sigma
        assert z.max() < 4, f"level {k}: {z.max():.2f} sigma"
        # The test can fail: the same levels are far from the lobe of the next level's alpha.
        if k < pm.levels - 1:
            wrong, _ = ggx_convolve(
                d, omega, source.data, level_directions(pm.level(k)), pm.alpha(k + 1), samples
            )
            assert (np.abs(level - wrong) / sigma).max() > 4


def test_sun_leaves_no_fireflies() -> None:
    """A 1e5 texel on a 64^2 sky filtered to 16^2 faces: with the mip level chosen from each
    sample's pdf every level stays within 25 % of the exact convolution's peak; reading level 0
    for every sample (filtered=False) leaves the sun to be hit or missed."""
    n = 64
    d, omega = cube_texels(n)
    texels = np.ones((6, n, n, 3), np.float32)
    texels[4, 21, 27] = 1e5
    cube = envmap.CubeMap(texels)
    errors = {}
    for filtered in (True, False):
        pm = cube.prefilter_ggx(levels=6, samples=256, size=16, filtered=filtered)
        worst = 0.0
        for k in range(1, pm.levels):
            level = pm.level(k).data
            mu, _ = ggx_convolve(d, omega, texels, level_directions(pm.level(k)), pm.alpha(k), 256)
            assert level.max() <= texels.max()
            worst = max(worst, np.abs(level - mu).max() / mu.max())
            if filtered:
                assert level.max() <= 1.25 * mu.max(), f"level {k}: a firefly"
        errors[filtered] = worst
    assert errors[True] < 0.25
    assert errors[False] > 0.5  # the negative control


@pytest.mark.parametrize("make", [smooth_cube, smooth_latlong])
def test_lookup_reads_levels_in_world_space(make) -> None:
    source, _, _ = make()
    turn = envmap.transform.rotate(40, [1, 2, 0])[:3, :3]
    turned = source.transformed(to_world=turn, scale=3.0)
    pm = source.prefilter_ggx(levels=5, samples=64)
    pm_turned = turned.prefilter_ggx(levels=5, samples=64)
    dirs = unit_vectors(np.random.default_rng(7), 300).astype(np.float32)
    for alpha in (0.0, 0.1, 0.3, 0.77, 1.0):
        np.testing.assert_allclose(
            pm_turned.lookup(dirs, alpha), 3.0 * pm.lookup(dirs @ turn, alpha), rtol=2e-4, atol=1e-5
        )
    # At alpha_k the lookup is level k; between, the two levels blend linearly in the level.
    k = 2
    at_level = pm.level(k).sample(dirs)
    np.testing.assert_allclose(pm.lookup(dirs, pm.alpha(k)), at_level, rtol=1e-6)
    half = envmap.alpha_for_level(k + 0.25, pm.levels)
    expected = 0.75 * at_level + 0.25 * pm.level(k + 1).sample(dirs)
    np.testing.assert_allclose(pm.lookup(dirs, half), expected, rtol=1e-5)
    per_direction = np.linspace(0, 1, len(dirs))
    np.testing.assert_allclose(
        pm.lookup(dirs, per_direction),
        [pm.lookup(dirs[i : i + 1], a)[0] for i, a in enumerate(per_direction)],
    )


@pytest.mark.parametrize("make", [smooth_cube, smooth_latlong])
def test_same_bits_for_any_thread_count(make) -> None:
    source, _, _ = make()
    runs = [source.prefilter_ggx(levels=6, samples=200, threads=t) for t in (1, 2, 5)]
    for k in range(6):
        for other in runs[1:]:
            assert np.array_equal(runs[0].level(k).data, other.level(k).data)


def test_progress_is_reported() -> None:
    source, _, _ = smooth_cube(16)
    seen: list[float] = []
    source.prefilter_ggx(levels=4, samples=64, progress=seen.append)
    assert seen and seen[-1] == 1.0 and all(0 <= f <= 1 for f in seen)


def test_bad_input_names_the_argument() -> None:
    source, _, _ = smooth_cube(8)
    with pytest.raises(envmap.InvalidInputError, match="levels"):
        source.prefilter_ggx(levels=0)
    with pytest.raises(envmap.InvalidInputError, match="samples"):
        source.prefilter_ggx(samples=0)
    with pytest.raises(envmap.InvalidInputError, match="size"):
        source.prefilter_ggx(size=100000)
    with pytest.raises(envmap.InvalidInputError, match="size"):
        source.prefilter_ggx(size=0)
    pm = source.prefilter_ggx(levels=3, samples=16)
    with pytest.raises(envmap.InvalidInputError, match="level"):
        pm.level(3)
    with pytest.raises(envmap.InvalidInputError, match="level"):
        pm.alpha(-1)
    with pytest.raises(envmap.InvalidInputError, match="dirs"):
        pm.lookup(np.array([[np.nan, 0, 1]]), 0.5)
    with pytest.raises(envmap.InvalidInputError, match="dirs"):
        pm.lookup(np.zeros((2, 3)), 0.5)
    with pytest.raises(envmap.InvalidInputError, match="dirs"):
        pm.lookup(np.ones((2, 2)), 0.5)
    with pytest.raises(envmap.InvalidInputError, match="alpha"):
        pm.lookup(np.ones((2, 3)), np.nan)
    with pytest.raises(envmap.InvalidInputError, match="alpha"):
        pm.lookup(np.ones((2, 3)), [0.1, 0.2, 0.3])
    with pytest.raises(envmap.InvalidInputError, match="alpha"):
        pm.lookup(np.ones((2, 3)), 1.5)


@pytest.mark.parametrize("make", [smooth_cube, smooth_latlong])
def test_save_and_load_round_trip(make, tmp_path) -> None:
    source, _, _ = make()
    turned = source.transformed(to_world=envmap.transform.rotate(30, [0, 1, 0])[:3, :3], scale=2.0)
    pm = turned.prefilter_ggx(levels=4, samples=64)
    written = pm.save(tmp_path / "out")
    assert sorted(p.name for p in written) == [f"level_{k}.exr" for k in range(4)] + [
        "prefiltered.json"
    ]
    assert not [
        p for p in (tmp_path / "out").iterdir() if p.name.startswith(".")
    ]  # no staging left
    back = envmap.load_prefiltered(tmp_path / "out")
    assert back.levels == 4
    for k in range(4):
        np.testing.assert_array_equal(back.level(k).data, pm.level(k).data)
    dirs = unit_vectors(np.random.default_rng(5), 100)
    np.testing.assert_allclose(back.lookup(dirs, 0.4), pm.lookup(dirs, 0.4), rtol=1e-6)
    # OpenImageIO reads the level files as we wrote them (independently of our reader).
    oiio = pytest.importorskip("OpenImageIO")
    image = oiio.ImageBuf(str(tmp_path / "out" / "level_1.exr"))
    assert image.spec().nchannels == 3


def test_load_refuses_bad_folders(tmp_path) -> None:
    with pytest.raises(envmap.EnvmapIOError, match=r"prefiltered\.json"):
        envmap.load_prefiltered(tmp_path)
    (tmp_path / "prefiltered.json").write_text('{"format": "other"}')
    with pytest.raises(envmap.InvalidInputError, match="format"):
        envmap.load_prefiltered(tmp_path)
    source, _, _ = smooth_cube(8)
    source.prefilter_ggx(levels=3, samples=16).save(tmp_path)
    manifest = (tmp_path / "prefiltered.json").read_text()
    (tmp_path / "prefiltered.json").write_text(manifest.replace('"levels": 3', '"levels": 4'))
    with pytest.raises(envmap.InvalidInputError, match="files"):
        envmap.load_prefiltered(tmp_path)


def test_cli_prefilter_writes_levels_sh_and_dfg(tmp_path) -> None:
    import json

    from envmap.cli import main

    source, _, _ = smooth_latlong(64)
    source.save(tmp_path / "sky.exr")
    out = tmp_path / "pre"
    assert (
        main(
            [
                "prefilter",
                str(tmp_path / "sky.exr"),
                "-o",
                str(out),
                "--levels",
                "3",
                "--samples",
                "64",
            ]
        )
        == 0
    )
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "dfg.exr",
        "level_0.exr",
        "level_1.exr",
        "level_2.exr",
        "prefiltered.json",
        "sh.json",
    ]
    back = envmap.load_prefiltered(out)
    expected = source.prefilter_ggx(levels=3, samples=64)
    for k in range(3):
        np.testing.assert_array_equal(back.level(k).data, expected.level(k).data)
    coeffs = np.array(json.loads((out / "sh.json").read_text())["coefficients"])
    np.testing.assert_allclose(coeffs, envmap.sh_irradiance(source))
    np.testing.assert_array_equal(
        envmap.imread(out / "dfg.exr")[..., :2], envmap.dfg_table().astype(np.float32)
    )


def test_cli_prefilter_bad_arguments(tmp_path, capsys) -> None:
    from envmap.cli import main

    with pytest.raises(SystemExit):
        main(["prefilter", "missing.exr", "-o", str(tmp_path), "--levels", "0"])
    assert "--levels" in capsys.readouterr().err
    assert main(["prefilter", str(tmp_path / "missing.exr"), "-o", str(tmp_path / "o")]) == 2
    assert "missing.exr" in capsys.readouterr().err
    assert not (tmp_path / "o").exists() or not list((tmp_path / "o").iterdir())
