"""The per-stage profile of a render (render.h's RenderProfile): it counts the primary rays the
tile loop really casts, times every stage, and does not touch the image."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from helpers import sky_latlong


@pytest.mark.parametrize("mode", ["envmap", "fixed-function", "raytrace"])
def test_the_profile_counts_every_pass_and_times_every_stage(mode: str) -> None:
    scene = envmap.Scene(sky_latlong())
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    camera = envmap.Camera.look_at((0, 0.4, 4), (0, 0, 0), fov_y=45, width=40, height=24)
    plain = envmap.render(scene, camera, mode=mode, spp=3, threads=2)
    # spp passes; with AOVs one more pass through the pixel centres.
    assert plain.profile["rays"] == 40 * 24 * 3
    with_aovs = envmap.render(scene, camera, mode=mode, spp=3, threads=1, aovs=["depth"])
    assert with_aovs.profile["rays"] == 40 * 24 * 4
    for stage in ("generate_ns", "intersect_ns", "shade_ns"):
        assert plain.profile[stage] > 0.0
    assert np.array_equal(plain.image, with_aovs.image)  # timing changes nothing
