"""compare()'s error decomposition (docs/compare.md): prefilter part = envmap - reference,
visibility part = reference - raytrace, the reference being the ray tracer with the environment
at infinity (RenderOptions.environment_at_infinity).

Independent references: the label split is test_lobe_label.py's (numpy / embreex); here the
irradiance of a map linear in the direction, L(w) = a + b.w, whose cosine integral is the closed
form E(n) = pi a + (2 pi / 3) b.n (and whose SH9 projection is exact), and the statistical
noise of the reference estimated from its own pixels."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from helpers import latlong_dir

FOV, W, H = 40.0, 96, 72
EYE, TARGET = np.array([0.3, 0.4, 5.0]), np.zeros(3)
WALL = np.array([[1.6, -3.0, -3.0], [1.6, 3.0, -3.0], [1.6, 3.0, 3.0], [1.6, -3.0, 3.0]])
WALL_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]])
DARK = envmap.Light(position=(5, 5, 5), ambient=(0, 0, 0), diffuse=(0, 0, 0), specular=(0, 0, 0))


def _camera() -> envmap.Camera:
    return envmap.Camera.look_at(EYE, TARGET, (0.0, 1.0, 0.0), FOV, W, H)


def _scene(env: envmap.LatLongMap, material: object, wall: bool) -> envmap.Scene:
    scene = envmap.Scene(env)
    scene.light = DARK
    scene.add_sphere((0.0, 0.0, 0.0), 1.0, material)
    if wall:
        scene.add_mesh(
            WALL, WALL_TRIANGLES, envmap.Diffuse(color=(0.9, 0.9, 0.9)), role="environment"
        )
    return scene


@pytest.fixture
def noise_map(rng: np.random.Generator) -> envmap.LatLongMap:
    return envmap.LatLongMap(rng.uniform(0.2, 1.0, (16, 32, 3)).astype(np.float32))


def _check_sum(c: envmap.Comparison) -> None:
    total = c.signed_error
    assert np.allclose(c.prefilter_error + c.visibility_error, total, rtol=0, atol=1e-12)
    # The per-label stats are the means of the parts' magnitudes over the label's pixels.
    for label in envmap.Label:
        mask = c.labels == label
        if mask.any():
            s = c.stats[label.name]
            assert s["mean_prefilter_error"] == pytest.approx(
                np.abs(c.prefilter_error[mask]).mean()
            )
            assert s["mean_visibility_error"] == pytest.approx(
                np.abs(c.visibility_error[mask]).mean()
            )


def test_rough_sphere_alone_is_all_prefilter(noise_map: envmap.LatLongMap) -> None:
    """A convex rough sphere alone: every ray leaving it escapes, so the ray tracer and the
    reference draw the same samples and read the same texels: the visibility part is 0 (not
    just within noise), and the prefilter part is the whole error."""
    c = envmap.compare(
        _scene(noise_map, envmap.RoughMirror(alpha=0.4), False), _camera(), spp=4, flip=False
    )
    assert c.prefilter_error is not None and c.reference is not None
    _check_sum(c)
    lobe = c.labels == envmap.Label.LOBE
    assert lobe.sum() > 1000
    assert np.abs(c.visibility_error).max() <= 1e-6
    assert np.abs(c.prefilter_error[lobe]).mean() > 1e-2  # the interim rule is not the lobe
    assert np.allclose(c.prefilter_error, c.signed_error, atol=1e-6)


def test_mirror_beside_a_wall_is_all_visibility(noise_map: envmap.LatLongMap) -> None:
    """Mirror lookups are exact: the prefilter part is 0 on the sphere (same rays, same filter)
    and the visibility part carries the PARALLAX error."""
    c = envmap.compare(
        _scene(noise_map, envmap.Mirror(), True),
        _camera(),
        filter="trilinear",
        flip=False,
        decompose=True,
    )
    _check_sum(c)
    sphere = (c.labels == envmap.Label.AGREE) | (c.labels == envmap.Label.PARALLAX)
    assert np.abs(c.prefilter_error[sphere]).max() <= 1e-6
    parallax = c.labels == envmap.Label.PARALLAX
    assert parallax.sum() > 200
    assert np.allclose(c.visibility_error[parallax], c.signed_error[parallax], atol=1e-6)
    assert c.stats["PARALLAX"]["mean_visibility_error"] > 1e-2
    assert c.stats["AGREE"]["mean_visibility_error"] <= 1e-6


def test_reference_is_the_unoccluded_irradiance_closed_form() -> None:
    """Diffuse sphere beside a wall under L(w) = a + b.w: the reference is albedo E(n) / pi with
    E(n) = pi a + (2 pi / 3) b.n, unoccluded (the wall is ignored), within its Monte Carlo noise;
    the envmap mode (SH9, exact for this map) matches it, so the wall's shadow and light are all
    in the visibility part."""
    h, w = 64, 128
    v, u = np.meshgrid((np.arange(h) + 0.5) / h, (np.arange(w) + 0.5) / w, indexing="ij")
    d = latlong_dir(np.stack([u, v], -1))
    a, b = 1.0, np.array([0.3, 0.6, -0.2])
    env = envmap.LatLongMap(np.repeat((a + d @ b)[..., None], 3, -1).astype(np.float32))
    albedo = 0.8
    scene = _scene(env, envmap.Diffuse(color=(albedo, albedo, albedo)), True)
    assert envmap.needs_decomposition(scene)
    c = envmap.compare(scene, _camera(), spp=16, flip=False)
    r = envmap.render(scene, _camera(), mode="envmap", aovs=["normal", "object_id"])
    on = r.aovs["object_id"] == 0
    n = r.aovs["normal"][on].astype(np.float64)
    closed = albedo * (a + (2.0 / 3.0) * n @ b)
    diff = c.reference[on][:, 0] - closed
    # Pixels are independent estimates: the mean's standard error from their spread.
    sigma_mean = diff.std() / np.sqrt(diff.size)
    assert diff.std() > 0, "the reference must be a Monte Carlo estimate"
    assert abs(diff.mean()) < 4 * sigma_mean + 1e-3, (diff.mean(), sigma_mean)
    # Silhouette-free pixels of the sphere: the prefilter part is noise only, the wall's
    # (bright, occluding) presence is visibility.
    assert abs(c.prefilter_error[on].mean()) < 4 * sigma_mean + 2e-3
    assert abs(c.visibility_error[on].mean()) > 10 * sigma_mean
    _check_sum(c)


def test_decompose_switch_and_default(noise_map: envmap.LatLongMap) -> None:
    mirror = _scene(noise_map, envmap.Mirror(), False)
    assert not envmap.needs_decomposition(mirror)
    plain = envmap.compare(mirror, _camera(), flip=False)
    assert (
        plain.prefilter_error is None and plain.visibility_error is None and plain.reference is None
    )
    assert "mean_prefilter_error" not in plain.stats["AGREE"]
    assert "mean_prefilter_error" not in plain.stat_fields
    rough = _scene(noise_map, envmap.RoughGlass(ior=1.5, alpha=0.2), False)
    off = envmap.compare(rough, _camera(), flip=False, decompose=False)
    assert off.prefilter_error is None
    on = envmap.compare(rough, _camera(), flip=False)
    assert on.prefilter_error is not None and "mean_visibility_error" in on.stat_fields
    # Nothing else changes.
    assert np.array_equal(on.error, off.error) and np.array_equal(on.labels, off.labels)
    with pytest.raises(envmap.InvalidInputError, match="decompose"):
        envmap.compare(rough, _camera(), decompose="yes")  # type: ignore[arg-type]


def test_environment_at_infinity_option_checks() -> None:
    with pytest.raises(
        envmap.InvalidInputError, match="environment_at_infinity applies to mode 'raytrace'"
    ):
        envmap.RenderOptions(environment_at_infinity=True)
    with pytest.raises(envmap.InvalidInputError, match="not with environment_at_infinity"):
        envmap.RenderOptions(mode="raytrace", aovs=["label"], environment_at_infinity=True)
    with pytest.raises(envmap.InvalidInputError, match="expected True or False"):
        envmap.RenderOptions(mode="raytrace", environment_at_infinity=1)


def test_cli_decompose_switch(tmp_path) -> None:
    """``envmap compare``: the default decomposes a rough scene, ``--no-decompose`` does not,
    and a scene file's render settings may ask for the reference itself (round trip)."""
    import contextlib
    import io
    import json

    from envmap import builtin_scenes, cli

    description = builtin_scenes.scene_description("rough_spheres", 32, 32, env_width=64)
    description["render"]["spp"] = 1
    path = tmp_path / "rough.json"
    path.write_text(json.dumps(description))
    for flags, decomposed in (([], True), (["--no-decompose"], False), (["--decompose"], True)):
        out = tmp_path / f"out{len(flags)}{decomposed}"
        with contextlib.redirect_stdout(io.StringIO()):
            assert cli.main(["compare", str(path), "-o", str(out), "--no-flip", *flags]) == 0
        stats = json.loads((out / "stats.json").read_text())["stats"]
        assert ("mean_prefilter_error" in stats["LOBE"]) == decomposed, flags
        assert stats["LOBE"]["pixels"] > 0

    description["render"] = {"mode": "raytrace", "environment_at_infinity": True}
    path.write_text(json.dumps(description))
    scene, camera, options = envmap.load_scene(path)
    assert options["environment_at_infinity"] is True
    reference = envmap.render(scene, camera, **options).image
    again = envmap.render(scene, camera, mode="raytrace", environment_at_infinity=True).image
    assert np.array_equal(reference, again)
    description["render"]["environment_at_infinity"] = "yes"
    path.write_text(json.dumps(description))
    with pytest.raises(envmap.InvalidInputError, match="environment_at_infinity"):
        envmap.load_scene(path)


def test_compare_refuses_environment_at_infinity(noise_map: envmap.LatLongMap) -> None:
    with pytest.raises(envmap.InvalidInputError, match="environment_at_infinity: a comparison"):
        envmap.compare(
            _scene(noise_map, envmap.Mirror(), False), _camera(), environment_at_infinity=True
        )
