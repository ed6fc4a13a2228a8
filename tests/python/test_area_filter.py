"""filter="area" (Greene 1986 summed-area tables; cpp/envmap/environment/area_filter.h) against
independent numpy: the documented footprint rebuilt in numpy and box-averaged by brute force
(partial texels weighted by overlap), constant maps, seams across cube edges, and a stripe map
near a pole where trilinear aliases and area does not (truth: the mean over the spherical cap)."""

from __future__ import annotations

import json
from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap import builtin_scenes
from envmap.scene_io import load_scene
from helpers import latlong_dir

from tests.python.test_cli_render import envmap_render_binary, python_cli, run, wheel_read
from tests.python.test_mapping_conventions import gl_dir, gl_face_st


def overlap(lo: float, hi: float, n: int, wrap: bool) -> np.ndarray:
    """Length of [i, i + 1) inside [lo, hi] for texels i < n (with wrap: over every period)."""
    edges = np.arange(n, dtype=np.float64)
    w = np.zeros(n)
    for k in (-1, 0, 1) if wrap else (0,):
        w += np.clip(np.minimum(edges + 1, hi - k * n) - np.maximum(edges, lo - k * n), 0, None)
    return w


def np_box(image: np.ndarray, x0: float, y0: float, x1: float, y1: float, wrap: bool) -> np.ndarray:
    """Brute-force box average of the H x W x C image over [x0, x1] x [y0, y1] (texel coords)."""
    h, w = image.shape[:2]
    wx = overlap(x0, x1, w, wrap) if x1 - x0 < w else np.ones(w)
    wy = overlap(max(y0, 0.0), min(y1, h), h, False)
    return np.einsum("j,i,jic->c", wy, wx, image.astype(np.float64)) / (wx.sum() * wy.sum())


def np_latlong_rect(u: float, v: float, cone: float, w: int, h: int) -> tuple[float, ...] | None:
    """docs/conventions.md's lat-long footprint, written again: None when sub-texel."""
    half, theta = cone / 2, np.pi * v
    hy = half / np.pi * h
    sin_min = min(np.sin(max(theta - half, 0.0)), np.sin(min(theta + half, np.pi)))
    dphi = half / sin_min if sin_min * np.pi > half else np.pi
    hx = dphi / (2 * np.pi) * w
    if hx <= 0.5 and hy <= 0.5:
        return None
    rx, ry = max(hx, 0.5), max(hy, 0.5)
    if dphi >= np.pi:
        return (0.0, v * h - ry, float(w), v * h + ry)
    return (u * w - rx, v * h - ry, u * w + rx, v * h + ry)


@pytest.mark.parametrize("cone_texels", [1.5, 3.0, 8.0, 40.0, 200.0])
def test_latlong_area_is_the_box_average_of_the_documented_footprint(
    rng: np.random.Generator, cone_texels: float
) -> None:
    image = rng.uniform(0.0, 2.0, size=(64, 128, 3)).astype(np.float32)
    m = envmap.LatLongMap(image)
    cone = cone_texels * m.texel_angle
    # Random points, points near the poles and at the longitude seam (u = 0 wraps).
    uv = np.concatenate(
        [
            rng.uniform([0, 0.02], [1, 0.98], size=(40, 2)),
            [[0.001, 0.5], [0.999, 0.3], [0.3, 0.004], [0.7, 0.995]],
        ]
    )
    got = m.sample(latlong_dir(uv).astype(np.float32), "area", cone_angle=cone)
    checked = 0
    for k, (u, v) in enumerate(uv):
        rect = np_latlong_rect(float(u), float(v), cone, 128, 64)
        if rect is None:
            continue
        np.testing.assert_allclose(
            got[k], np_box(image, *rect, wrap=True), rtol=2e-4, err_msg=f"uv {u, v}"
        )
        checked += 1
    assert checked == len(uv)


def test_cube_area_inside_a_face_is_the_box_of_the_documented_footprint(
    rng: np.random.Generator,
) -> None:
    n = 48
    faces = rng.uniform(0.0, 2.0, size=(6, n, n, 3)).astype(np.float32)
    m = envmap.CubeMap(faces)
    for face in range(6):
        st = rng.uniform(0.3, 0.7, size=(6, 2))
        for cone in (0.05, 0.12, 0.25):
            got = m.sample(gl_dir(face, st).astype(np.float32), "area", cone_angle=cone)
            for k, (s, t) in enumerate(st):
                sc, tc = 2 * s - 1, 2 * t - 1
                l2 = 1 + sc * sc + tc * tc
                hx = cone / 2 * l2 / np.sqrt(1 + tc * tc) * n / 2
                hy = cone / 2 * l2 / np.sqrt(1 + sc * sc) * n / 2
                rect = (s * n - hx, t * n - hy, s * n + hx, t * n + hy)
                assert min(rect) > 0 and max(rect) < n  # inside the face: no split
                np.testing.assert_allclose(
                    got[k], np_box(faces[face], *rect, wrap=False), rtol=2e-4
                )


def np_cube_rect(s: float, t: float, cone: float, n: int) -> tuple[float, float, float, float]:
    """docs/glossy.md's cube footprint, written again (cones wide enough to be super-texel)."""
    sc, tc = 2 * s - 1, 2 * t - 1
    l2 = 1 + sc * sc + tc * tc
    hx = max(cone / 2 * l2 / np.sqrt(1 + tc * tc) * n / 2, 0.5)
    hy = max(cone / 2 * l2 / np.sqrt(1 + sc * sc) * n / 2, 0.5)
    return (s * n - hx, t * n - hy, s * n + hx, t * n + hy)


def test_cube_area_over_an_edge_adds_the_neighbours_strip(rng: np.random.Generator) -> None:
    # The part of the rectangle beyond s = 1 becomes, on the face across (found here from the
    # OpenGL table in numpy), a strip as deep as the overhang along the shared edge.
    n = 40
    faces = rng.uniform(0.0, 2.0, size=(6, n, n, 3)).astype(np.float32)
    m = envmap.CubeMap(faces)
    for face in range(6):
        for _ in range(4):
            while True:  # a rectangle over the s = 1 edge only
                s, t, cone = rng.uniform(0.9, 0.98), rng.uniform(0.3, 0.7), rng.uniform(0.1, 0.4)
                x0, y0, x1, y1 = np_cube_rect(s, t, cone, n)
                if x1 > n and x0 < n and y0 > 0 and y1 < n:
                    break
            # The shared edge's end points as seen from the neighbour.
            across, ends = gl_face_st(
                gl_dir(face, np.array([[1 + 1e-6, y0 / n], [1 + 1e-6, y1 / n]]))
            )
            g = int(across[0])
            assert across[1] == g and g != face
            on_s_edge = abs(ends[0, 0] - round(ends[0, 0])) < 1e-4  # the edge is s' = 0 or 1
            along = np.sort(ends[:, 1] if on_s_edge else ends[:, 0]) * n
            depth = x1 - n
            edge_at = round(ends[0, 0] if on_s_edge else ends[0, 1])
            inward = (0.0, depth) if edge_at == 0 else (n - depth, float(n))
            if on_s_edge:
                sx0, sy0, sx1, sy1 = inward[0], along[0], inward[1], along[1]
            else:
                sx0, sy0, sx1, sy1 = along[0], inward[0], along[1], inward[1]
            main_area, strip_area = (n - x0) * (y1 - y0), depth * (along[1] - along[0])
            want = (
                np_box(faces[face], x0, y0, n, y1, wrap=False) * main_area
                + np_box(faces[g], sx0, sy0, sx1, sy1, wrap=False) * strip_area
            ) / (main_area + strip_area)
            got = m.sample(
                gl_dir(face, np.array([[s, t]])).astype(np.float32), "area", cone_angle=cone
            )[0]
            np.testing.assert_allclose(got, want, rtol=2e-4, err_msg=f"face {face} -> {g}")


def test_a_constant_map_stays_constant_for_any_cone(rng: np.random.Generator) -> None:
    value = np.array([0.25, 3.0, 1e4], np.float32)
    maps = [
        envmap.LatLongMap(np.broadcast_to(value, (32, 64, 3)).copy()),
        envmap.CubeMap(np.broadcast_to(value, (6, 16, 16, 3)).copy()),
    ]
    d = rng.normal(size=(500, 3)).astype(np.float32)
    d = np.concatenate([d, [[0, 1, 0], [0, -1, 0], [1, 1, 1], [1, 0, 1e-7], [-1, 1, 0]]]).astype(
        np.float32
    )
    for m in maps:
        for cone in (0.0, 0.01, 0.1, 0.5, 1.5, np.pi, 2 * np.pi):
            np.testing.assert_allclose(
                m.sample(d, "area", cone_angle=cone), np.broadcast_to(value, (len(d), 3)), rtol=1e-6
            )


def test_cube_area_is_seamless_across_face_edges(rng: np.random.Generator) -> None:
    n = 32
    faces = rng.uniform(0.0, 1.0, size=(6, n, n, 1)).astype(np.float32)
    m = envmap.CubeMap(faces)
    cone = 8 * 2 / n  # 8 texels at a face centre
    a = np.linspace(0.25, 0.75, 21)
    cross, step = [], []
    for face in range(6):
        for edge in range(4):
            st = np.stack([np.zeros_like(a) if edge == 0 else np.ones_like(a), a], -1)
            if edge >= 2:
                st = st[:, ::-1].copy()
                st[:, 1] = 0.0 if edge == 2 else 1.0
            inward = np.where(st < 0.5, 1.0, -1.0) * (np.abs(st - 0.5) > 0.49)
            here = gl_dir(face, st + 1e-5 * inward)  # on this face, a hair inside the edge
            there = gl_dir(face, st - 1e-5 * inward)  # beyond the edge: the neighbouring face
            one_texel = gl_dir(face, st + inward / n)
            v_here = m.sample(here.astype(np.float32), "area", cone_angle=cone)[:, 0]
            cross.append(
                np.abs(v_here - m.sample(there.astype(np.float32), "area", cone_angle=cone)[:, 0])
            )
            step.append(
                np.abs(
                    v_here - m.sample(one_texel.astype(np.float32), "area", cone_angle=cone)[:, 0]
                )
            )
    cross_max, step_median = float(np.max(cross)), float(np.median(step))
    print(
        f"largest jump across an edge {cross_max:.2e}, median change over one texel {step_median:.2e}"
    )
    # Clamping at the edge instead of splitting would jump by about the median one-texel change
    # times sqrt(the footprint's texel count) (~0.06 here).
    assert cross_max < 0.1 * step_median, (cross_max, step_median)


def test_area_by_lod_is_area_by_the_cone_of_that_lod(rng: np.random.Generator) -> None:
    m = envmap.LatLongMap(rng.uniform(size=(32, 64, 3)).astype(np.float32))
    d = rng.normal(size=(50, 3)).astype(np.float32)
    for lod in (0.0, 1.5, 3.0):
        np.testing.assert_array_equal(
            m.sample(d, "area", lod=lod), m.sample(d, "area", cone_angle=m.texel_angle * 2.0**lod)
        )


def test_sub_texel_area_is_bilinear(rng: np.random.Generator) -> None:
    m = envmap.LatLongMap(rng.uniform(size=(32, 64, 3)).astype(np.float32))
    d = latlong_dir(rng.uniform([0, 0.3], [1, 0.7], size=(200, 2))).astype(np.float32)
    bilinear = m.sample(d, "bilinear")
    np.testing.assert_array_equal(m.sample(d, "area", cone_angle=0.0), bilinear)
    # Just above the changeover (the larger half-extent, here the longitude one, reaching 0.5
    # texel; the cone found by bisection on the numpy footprint) the box average continues the
    # bilinear read: a 1 x 1 box is bilinear.
    lo, hi = 0.5 * m.texel_angle, 2.0 * m.texel_angle
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if np_latlong_rect(0.3, 0.5, mid, 64, 32) is not None else (mid, hi)
    eq = latlong_dir(np.stack([rng.uniform(0, 1, 200), np.full(200, 0.5)], -1)).astype(np.float32)
    just_above = m.sample(eq, "area", cone_angle=hi * (1 + 1e-6))
    np.testing.assert_allclose(just_above, m.sample(eq, "bilinear"), atol=2e-5)


def test_area_filters_a_stripe_map_near_a_pole_where_trilinear_aliases() -> None:
    # Stripes across longitude, 16 texels wide; at sin(theta) = 0.1 a cone of 8 texel heights
    # spans ~5 stripes along the parallel. Trilinear picks its level from the texel height
    # (lat_long_map.h) and still sees whole stripes; area boxes the full parallel extent.
    w, h = 512, 256
    stripes = ((np.arange(w) // 16) % 2).astype(np.float32)
    image = np.broadcast_to(stripes[None, :, None], (h, w, 1)).copy()
    m = envmap.LatLongMap(image)
    theta, cone = np.arcsin(0.1), 8 * m.texel_angle
    u = np.linspace(0, 1, 64, endpoint=False) + 0.5 / w
    centres = latlong_dir(np.stack([u, np.full_like(u, theta / np.pi)], -1))
    # Truth: the mean of the map over each spherical cap, from the nearest texel of many
    # uniformly spread directions in the cap (numpy only).
    rng = np.random.default_rng(7)
    cos_h = np.cos(cone / 2)
    z = rng.uniform(cos_h, 1.0, 4000)
    phi = rng.uniform(0, 2 * np.pi, 4000)
    local = np.stack([np.sqrt(1 - z * z) * np.cos(phi), np.sqrt(1 - z * z) * np.sin(phi), z], -1)
    truth = []
    for c in centres:
        t1 = np.cross(c, [0.0, 1.0, 0.0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(c, t1)
        d = local @ np.stack([t1, t2, c])
        uu = (0.5 + np.arctan2(-d[:, 0], d[:, 2]) / (2 * np.pi)) % 1.0
        truth.append(stripes[np.minimum((uu * w).astype(int), w - 1)].mean())
    truth = np.array(truth)
    dirs = centres.astype(np.float32)
    err = {
        f: float(np.sqrt(np.mean((m.sample(dirs, f, cone_angle=cone)[:, 0] - truth) ** 2)))
        for f in ("trilinear", "area")
    }
    print(err)
    assert err["area"] < 0.25 * err["trilinear"], err


def test_flat_maps_reject_area_naming_the_layout() -> None:
    sphere = envmap.SphereMap(np.ones((16, 16, 3), np.float32))
    with pytest.raises(
        envmap.InvalidInputError, match=r'filter "area" needs a latlong or cube map.*sphere'
    ):
        sphere.sample(np.array([0, 0, 1], np.float32), "area")
    scene = envmap.Scene(sphere)
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    camera = envmap.Camera.look_at((0, 0, 4), (0, 0, 0), (0, 1, 0), 35.0, 8, 8)
    with pytest.raises(
        envmap.InvalidInputError, match=r'filter "area" needs a latlong or cube map'
    ):
        envmap.render(scene, camera, filter="area")


def test_area_ray_cones_stop_a_curved_mirror_sparkling_like_trilinear(
    rng: np.random.Generator,
) -> None:
    # test_render_shading's footprint test, with area beside trilinear (the renderer passes the
    # same ray-cone footprint to both).
    noise = rng.uniform(0, 1, size=(256, 512, 3)).astype(np.float32)
    scene = envmap.Scene(envmap.LatLongMap(noise))
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    camera = envmap.Camera.look_at((0, 0, 4), (0, 0, 0), (0, 1, 0), 35.0, 48, 48)
    truth = envmap.render(scene, camera, filter="bilinear", spp=256).image
    inner = envmap.render(scene, camera, aovs=["object_id"])["object_id"] == 0
    for _ in range(2):
        inner[1:-1, 1:-1] &= inner[:-2, 1:-1] & inner[2:, 1:-1] & inner[1:-1, :-2] & inner[1:-1, 2:]
    errors = {
        f: float(np.abs(envmap.render(scene, camera, filter=f).image - truth)[inner].mean())
        for f in ("bilinear", "trilinear", "area")
    }
    print(errors)
    assert errors["area"] < 0.5 * errors["bilinear"], errors


def test_scene_files_cli_and_envmap_render_take_area(tmp_path: Path) -> None:
    # "filter": "area" in a scene file, --filter area on both command lines: the same EXR as an
    # in-process filter="area" render, which differs from trilinear (so the filter reached the
    # lookups), and the flat-map rejection reaches the command line as a message.
    description = builtin_scenes.scene_description("mirror_teapot", 40, 30, env_width=128)
    description["render"]["filter"] = "area"
    scene_file = tmp_path / "teapot.json"
    scene_file.write_text(json.dumps(description))
    scene, camera, options = load_scene(scene_file)
    assert options["filter"] == "area"
    expected = envmap.render(scene, camera, **options).image
    assert not np.array_equal(
        expected, envmap.render(scene, camera, **{**options, "filter": "trilinear"}).image
    )
    cpp = run([envmap_render_binary(), str(scene_file), "-o", "cpp.exr"], tmp_path)
    assert cpp.returncode == 0, cpp.stderr
    description["render"]["filter"] = "bilinear"
    scene_file.write_text(json.dumps(description))
    py = run(
        [*python_cli(), "render", str(scene_file), "-o", "py.exr", "--filter", "area"], tmp_path
    )
    assert py.returncode == 0, py.stderr
    for name in ("cpp.exr", "py.exr"):
        np.testing.assert_array_equal(wheel_read(tmp_path / name)[0], expected)


def test_a_table_over_the_memory_budget_is_refused_with_its_size(
    rng: np.random.Generator, monkeypatch: pytest.MonkeyPatch
) -> None:
    m = envmap.LatLongMap(rng.uniform(size=(256, 512, 3)).astype(np.float32))
    d = rng.normal(size=(100, 3)).astype(np.float32)
    monkeypatch.setenv(
        "ENVMAP_MEMORY_BUDGET", "1M"
    )  # the table needs 513 x 257 x 3 doubles, 3.0 MiB
    with pytest.raises(
        envmap.InvalidInputError, match=r"summed-area table of a 512x256x3 map.*3\.0 MiB"
    ):
        m.sample(d, "area", cone_angle=0.1)
    monkeypatch.setenv("ENVMAP_MEMORY_BUDGET", "none")  # a failed build is tried again
    np.testing.assert_allclose(m.sample(d, "area", cone_angle=4.0)[:, 0].std(), 0.0, atol=0.05)
