"""The per-stage profile of a render (render_profile.h's RenderProfile): it counts the primary rays the
tile loop really casts, times every stage, and does not touch the image."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from helpers import look_at_directions, sky_latlong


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


def test_the_profile_counts_secondary_rays_and_map_reads_in_closed_form() -> None:
    """A convex mirror sphere: every primary hit casts exactly one secondary ray, which escapes,
    so the ray tracer's secondary rays are the pixels whose centre ray hits the sphere (counted
    in numpy), and every path, hit or miss, reads the map once; environment mapping casts no
    secondary ray and also reads the map once per pixel."""
    eye, w, h = np.array([0.0, 0.4, 4.0]), 40, 24
    scene = envmap.Scene(sky_latlong())
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    camera = envmap.Camera.look_at(tuple(eye), (0, 0, 0), fov_y=45, width=w, height=h)
    d = look_at_directions(eye, np.zeros(3), 45.0, w, h)
    b = d @ eye  # |eye + t d|^2 = 1 has real roots where b^2 - (|eye|^2 - 1) > 0 (b < 0: ahead)
    hits = int(np.count_nonzero((b * b - (eye @ eye - 1.0) > 0) & (b < 0)))
    assert 0 < hits < w * h
    traced = envmap.render(scene, camera, mode="raytrace", threads=2).profile
    assert traced["secondary_rays"] == hits
    assert traced["lookups"] == w * h
    assert 0.0 < traced["secondary_intersect_ns"] < traced["shade_ns"]
    assert 0.0 < traced["lookup_ns"] < traced["shade_ns"]
    mapped = envmap.render(scene, camera, mode="envmap", threads=2).profile
    assert mapped["secondary_rays"] == 0 and mapped["secondary_intersect_ns"] == 0.0
    assert mapped["lookups"] == w * h
