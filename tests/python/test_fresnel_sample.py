"""fresnel="sample" (one lobe per glass interaction, reflection with probability F) against
the deterministic split: unbiased, and a pure function of its seed."""

from __future__ import annotations

import json
from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap.cli import main


def _glass_scene() -> tuple[envmap.Scene, envmap.Camera]:
    # The axes map: bounded radiance, so per-pixel estimates are not heavy-tailed (a sun would
    # make the few paths that find it dominate, and a per-pixel test meaningless at 24 runs).
    scene = envmap.Scene(envmap.LatLongMap(envmap.environments.axes(64)))
    scene.add_sphere((0.0, 0.0, 0.0), 1.0, envmap.Glass(ior=1.5, tint=(0.9, 0.8, 0.7)))
    camera = envmap.Camera.look_at((0, 0.4, 3.2), (0, 0, 0), (0, 1, 0), 40.0, 24, 24)
    return scene, camera


def test_sampling_one_lobe_is_unbiased_against_the_split() -> None:
    scene, camera = _glass_scene()
    common = {"mode": "raytrace", "spp": 4, "max_depth": 8, "aovs": ["object_id"]}
    split = envmap.render(scene, camera, **common)
    inside = split.aovs["object_id"] >= 0
    assert inside.sum() > 100
    # Independent estimates, one per seed: their spread gives the standard error of the mean.
    runs = np.stack(
        [
            envmap.render(scene, camera, fresnel="sample", seed=seed, **common).image[inside]
            for seed in range(24)
        ]
    )
    per_run = (runs - split.image[inside]).mean(axis=(1, 2))  # each run's mean difference
    z = per_run.mean() / (per_run.std(ddof=1) / np.sqrt(len(per_run)))
    print(f"mean difference {per_run.mean():.2e}, z = {z:.2f}")
    assert abs(z) < 4.0
    # Per pixel too: the mean of the runs stays within 5 standard errors almost everywhere.
    diff = runs.mean(axis=0) - split.image[inside]
    stderr = runs.std(axis=0, ddof=1) / np.sqrt(len(runs)) + 1e-6
    assert np.mean(np.abs(diff) > 5 * stderr) < 0.01
    # And it is noisy where the split is not: sampling really happens.
    assert float(runs.std(axis=0).mean()) > 1e-3


def test_the_image_is_a_pure_function_of_the_seed() -> None:
    scene, camera = _glass_scene()
    one = envmap.render(scene, camera, mode="raytrace", fresnel="sample", seed=7, threads=1)
    two = envmap.render(scene, camera, mode="raytrace", fresnel="sample", seed=7, threads=2)
    assert np.array_equal(one.image, two.image)
    other = envmap.render(scene, camera, mode="raytrace", fresnel="sample", seed=8, threads=2)
    assert not np.array_equal(one.image, other.image)
    # The split ignores the seed.
    a = envmap.render(scene, camera, mode="raytrace", seed=1).image
    assert np.array_equal(a, envmap.render(scene, camera, mode="raytrace", seed=2).image)


def test_scene_files_and_the_cli_carry_fresnel_and_seed(tmp_path: Path) -> None:
    document = {
        "camera": {"eye": [0, 0.4, 3.2], "target": [0, 0, 0], "width": 12, "height": 12},
        "environment": {"builtin": "sky", "width": 64},
        "objects": [{"type": "sphere", "radius": 1.0, "material": {"type": "glass"}}],
        "render": {"mode": "raytrace", "fresnel": "sample", "seed": 5},
    }
    scene, camera, options = envmap.load_scene(document)
    assert (options["fresnel"], options["seed"]) == ("sample", 5)
    saved = tmp_path / "saved.json"
    envmap.save_scene(saved, scene, camera, **options)
    assert json.loads(saved.read_text())["render"]["fresnel"] == "sample"
    direct = envmap.render(scene, camera, **options).image
    out = tmp_path / "out.exr"
    assert main(["render", str(saved), "-o", str(out)]) == 0
    assert np.array_equal(envmap.imread(out), direct)
    assert main(["render", str(saved), "-o", str(out), "--seed", "6"]) == 0
    assert not np.array_equal(envmap.imread(out), direct)
    with pytest.raises(envmap.InvalidInputError, match=r'unknown fresnel mode "sampled"'):
        envmap.render(scene, camera, mode="raytrace", fresnel="sampled")
    with pytest.raises(envmap.InvalidInputError, match=r"seed: expected an integer >= 0"):
        envmap.render(scene, camera, mode="raytrace", seed=-1)
