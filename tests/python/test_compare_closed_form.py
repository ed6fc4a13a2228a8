"""envmap.compare against closed forms written independently in numpy (float64).

Camera rays from the documented formula (x = (2(i+0.5)/W − 1)·tan(fov_y/2)·W/H,
y = (1 − 2(j+0.5)/H)·tan(fov_y/2), direction ∝ x·right + y·up − back), ray–sphere and
ray–box intersections, reflection, Snell's law, the exact unpolarised Fresnel equations and the
lat-long lookup of docs/conventions.md are re-derived here. The ray tracer's branch rules
(raytrace_renderer.h, path_label.h) are re-implemented as stated there: a path has at most
max_depth interactions, a ray after the last one reads the map in its direction, and a branch of
weight < 1e-3 is not traced but reads the map in its direction.
"""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from helpers import latlong_nearest, look_at_directions

MAP_W, MAP_H = 64, 32
FOV = 40.0


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=-1)


def _camera(eye: np.ndarray, target: np.ndarray, w: int, h: int) -> envmap.Camera:
    return envmap.Camera.look_at(eye, target, (0.0, 1.0, 0.0), FOV, w, h)


def _sphere_t(o: np.ndarray, d: np.ndarray, c: np.ndarray, r: float) -> np.ndarray:
    """Distance to the nearer intersection ahead (t > 1e-9 relative), +inf on a miss; o outside."""
    oc = o - c
    b = _dot(d, oc)
    disc = b * b - (_dot(oc, oc) - r * r)
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    return np.where((disc > 0) & (t > 1e-9), t, np.inf)


def _box_t(o: np.ndarray, d: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Slab test: distance to entry into the box [lo, hi] ahead, +inf on a miss; o outside."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t0, t1 = (lo - o) / d, (hi - o) / d
    near = np.nanmax(np.minimum(t0, t1), axis=-1)
    far = np.nanmin(np.maximum(t0, t1), axis=-1)
    return np.where((near <= far) & (near > 0), near, np.inf)


@pytest.fixture
def latlong(rng: np.random.Generator) -> tuple[np.ndarray, envmap.LatLongMap]:
    image = rng.uniform(0.0, 1.0, size=(MAP_H, MAP_W, 3)).astype(np.float32)
    return image.astype(np.float64), envmap.LatLongMap(image)


def _assert_labels(got: np.ndarray, want: np.ndarray, what: str, allowed: float = 1e-3) -> None:
    """Labels equal on all but `allowed` of the object pixels (either side's objects)."""
    objects = (want != envmap.Label.BACKGROUND) | (got != envmap.Label.BACKGROUND)
    wrong = objects & (got != want)
    at = np.argwhere(wrong)[:5]
    assert wrong.sum() <= allowed * objects.sum(), (
        f"{what}: {wrong.sum()} of {objects.sum()} object pixels labelled differently "
        f"(allowed {allowed:.1%}); first (row, col) {at.tolist()}: got "
        f"{got[tuple(at.T)].tolist()} want {want[tuple(at.T)].tolist()}"
    )


# ---- two mirror spheres: INTER exactly where the reflected ray hits the other sphere ----

SPHERES = (np.array([-1.05, 0.0, 0.0]), np.array([1.05, -0.2, -0.3]))


def test_two_mirror_spheres_labels_match_closed_form(latlong) -> None:
    _, env = latlong
    eye, target, w, h = np.array([0.4, 1.2, 5.5]), np.zeros(3), 192, 144
    scene = envmap.Scene(env)
    for c in SPHERES:
        scene.add_sphere(c, 1.0, envmap.Mirror())
    result = envmap.compare(scene, _camera(eye, target, w, h), filter="nearest")

    d = look_at_directions(eye, target, FOV, w, h)
    t = np.stack([_sphere_t(eye, d, c, 1.0) for c in SPHERES])
    first, t_hit = np.argmin(t, axis=0), np.min(t, axis=0)
    hit = np.isfinite(t_hit)
    p = eye + np.where(hit, t_hit, 0)[..., None] * d
    n = _normalize(p - np.asarray(SPHERES)[first])
    r = d - 2 * _dot(n, d)[..., None] * n
    # The reflected ray against the other sphere (a convex sphere cannot see itself: no SELF).
    other = np.asarray(SPHERES)[1 - first]
    inter = hit & np.isfinite(_sphere_t(p, r, other, 1.0))
    want = np.where(hit, np.where(inter, envmap.Label.INTER, envmap.Label.AGREE), 0)
    assert inter.sum() > 0.05 * hit.sum(), "the scene must show inter-reflection"
    _assert_labels(result.labels, want, "two mirror spheres")
    # Flags: AGREE and BACKGROUND pixels carry none; INTER pixels the INTER bit.
    agree = result.labels == envmap.Label.AGREE
    assert np.all(result.flags[agree | (result.labels == 0)] == 0)
    assert np.all(result.flags[result.labels == envmap.Label.INTER] & envmap.Label.INTER.bit)
    assert not np.any(result.flags & envmap.Label.SELF.bit), "SELF on convex spheres"


# ---- a glass sphere: the exact two-interface path, Fresnel-split to depth 8 ----

GLASS_CENTER, GLASS_RADIUS, MAX_DEPTH, MIN_WEIGHT = np.array([0.1, -0.05, 0.0]), 1.0, 8, 1e-3
RAY_OFFSET = 1e-4  # raytrace_renderer.h's kRayOffset: secondary origins leave the surface by it
# Judged pixels: off the silhouette (primary cos >= 0.15: float32 hit points there are well
# conditioned) and with no lookup of weight >= 1e-4 within 1e-3 texel of a texel edge (float32
# directions after eight interactions are good to ~1e-5 rad, ~1e-4 texel at this map size, so a
# nearest lookup that close may fall either way). The reference follows the renderer's documented
# origin offset of secondary rays (without it, exit directions move by ~1e-4 rad and the chain's
# lookups flip texels). It then agrees up to float32 rounding of weights and values (measured
# ~1e-5) plus the unjudged lookups' weight (< 1e-4 each): 1e-4, tighter than issue 4's 1e-3.
COS_MARGIN, EDGE_MARGIN, EDGE_WEIGHT, GLASS_TOLERANCE = 0.15, 1e-3, 1e-4, 1e-4


def _fresnel(cos_i: np.ndarray, n1: float, n2: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(F, cos_t, tir) of the exact unpolarised Fresnel equations."""
    sin2_t = (n1 / n2) ** 2 * (1 - cos_i**2)
    tir = sin2_t > 1
    cos_t = np.sqrt(np.maximum(1 - sin2_t, 0))
    with np.errstate(divide="ignore", invalid="ignore"):  # pixels outside the sphere: unused
        rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t)
        rp = (n1 * cos_t - n2 * cos_i) / (n1 * cos_t + n2 * cos_i)
    return np.where(tir, 1.0, 0.5 * (rs**2 + rp**2)), cos_t, tir


def _glass_reference(
    texels: np.ndarray, eye: np.ndarray, d: np.ndarray, ior: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(radiance, judged mask, primary hit mask) of the raytrace mode's glass sphere."""
    shape = d.shape[:-1]
    color = np.zeros((*shape, 3))
    edge_ok = np.ones(shape, dtype=bool)

    def read(active: np.ndarray, w: np.ndarray, direction: np.ndarray) -> None:
        nonlocal edge_ok
        value, edge = latlong_nearest(texels, direction)
        color[active] += (w[..., None] * value)[active]
        edge_ok &= ~(active & (w >= EDGE_WEIGHT) & (edge < EDGE_MARGIN))

    t0 = _sphere_t(eye, d, GLASS_CENTER, GLASS_RADIUS)
    hit = np.isfinite(t0)
    cos0 = np.zeros(shape)
    # Frames: (active mask, origin, direction, weight, interactions so far, inside the glass).
    stack = [(hit, np.broadcast_to(eye, d.shape), d, np.ones(shape), 0, False)]
    while stack:
        active, o, dirs, w, depth, inside = stack.pop()
        if not active.any():
            continue
        if depth == MAX_DEPTH:
            read(active, w, dirs)
            continue
        if depth == 0:
            t = t0
        elif inside:  # from just inside the sphere: the exit root of |o + t d - c| = r
            oc = o - GLASS_CENTER
            b = _dot(dirs, oc)
            t = -b + np.sqrt(np.maximum(b * b - (_dot(oc, oc) - GLASS_RADIUS**2), 0))
        else:  # leaving a convex sphere: no further hit
            read(active, w, dirs)
            continue
        q = o + np.where(active, t, 0)[..., None] * dirs
        n = (q - GLASS_CENTER) / GLASS_RADIUS
        if inside:
            n = -n  # the normal facing the ray
        cos_i = np.clip(-_dot(n, dirs), 0, 1)
        if depth == 0:
            cos0 = cos_i
        n1, n2 = (ior, 1.0) if inside else (1.0, ior)
        f, cos_t, tir = _fresnel(cos_i, n1, n2)
        reflected = dirs + 2 * cos_i[..., None] * n
        eta = n1 / n2
        transmitted = eta * dirs + (eta * cos_i - cos_t)[..., None] * n
        # The renderer's documented origin offset along the normal facing the ray, to the side
        # the child leaves into: kRayOffset * max(1, |q|_inf, |o|_inf, t).
        scale = np.maximum.reduce([np.ones(shape), np.abs(q).max(-1), np.abs(o).max(-1), t])
        offset = (RAY_OFFSET * np.where(active, scale, 0))[..., None] * n
        for child_dir, child_w, child_o, child_inside, exists in (
            (transmitted, w * (1 - f), q - offset, not inside, active & ~tir),
            (reflected, w * f, q + offset, inside, active),
        ):
            small = exists & (child_w < MIN_WEIGHT)
            read(small, child_w, child_dir)
            stack.append((exists & ~small, child_o, child_dir, child_w, depth + 1, child_inside))
    return color, hit & (cos0 >= COS_MARGIN) & edge_ok, hit


@pytest.mark.parametrize("ior", [1.5, 2.417])
def test_glass_sphere_raytrace_matches_two_interface_closed_form(latlong, ior: float) -> None:
    texels, env = latlong
    eye, target, w, h = np.array([0.0, 0.3, 4.0]), np.zeros(3), 160, 160
    scene = envmap.Scene(env)
    scene.add_sphere(GLASS_CENTER, GLASS_RADIUS, envmap.Glass(ior=ior))
    result = envmap.compare(
        scene, _camera(eye, target, w, h), max_depth=MAX_DEPTH, filter="nearest"
    )

    reference, judged, hit = _glass_reference(
        texels, eye, look_at_directions(eye, target, FOV, w, h), ior
    )
    assert judged.sum() > 0.8 * hit.sum(), f"too many pixels excluded: {judged.sum()}/{hit.sum()}"
    diff = np.abs(result.raytrace - reference).max(axis=-1)
    worst = np.unravel_index(np.argmax(np.where(judged, diff, 0)), diff.shape)
    assert diff[judged].max() <= GLASS_TOLERANCE, (
        f"ior {ior}: max |raytrace - numpy| = {diff[judged].max():.3g} at (row, col) {worst}: "
        f"raytrace {result.raytrace[worst]} vs numpy {reference[worst]}"
    )
    # Every object pixel's dominant branch is transmitted (F < 1/2 off the silhouette) and meets
    # the second interface; a sphere never totally reflects inside (the internal angle equals
    # the entry refraction angle, below the critical angle).
    assert np.all(result.labels[judged] == envmap.Label.REFRACTION)
    assert not np.any(result.flags & envmap.Label.TIR.bit)


# ---- one convex mirror sphere, environment at infinity: AGREE everywhere, error = filtering ----


def test_single_mirror_sphere_agrees_within_filter_tolerance(latlong) -> None:
    texels, env = latlong
    eye, target, w, h = np.array([0.0, 0.5, 4.0]), np.zeros(3), 128, 128
    center = np.array([0.1, -0.05, 0.0])
    scene = envmap.Scene(env)
    scene.add_sphere(center, 1.0, envmap.Mirror())
    camera = _camera(eye, target, w, h)
    nearest = envmap.compare(scene, camera, filter="nearest")
    bilinear = envmap.compare(scene, camera, filter="bilinear", spp=4)

    d = look_at_directions(eye, target, FOV, w, h)
    t = _sphere_t(eye, d, center, 1.0)
    hit = np.isfinite(t)
    n = _normalize(eye + np.where(hit, t, 0)[..., None] * d - center)
    r = d - 2 * _dot(n, d)[..., None] * n
    _, edge = latlong_nearest(texels, np.where(hit[..., None], r, d))
    for result in (nearest, bilinear):
        _assert_labels(result.labels, np.where(hit, envmap.Label.AGREE, 0), "mirror sphere")
        assert np.all(result.labels[result.labels != 0] == envmap.Label.AGREE)
        assert np.all(result.flags == 0)
    # Both modes read the map in the reflected direction of the same hit: with the nearest
    # filter the error is exactly 0 wherever the lookup is not within float32 direction error
    # (~1e-5 texel) of a texel edge; 1e-3 texel leaves a wide margin.
    judged = edge >= 1e-3
    assert judged.mean() > 0.99
    worst = nearest.error[judged].max()
    assert worst <= 1e-6, f"nearest: max error {worst:.3g} off texel edges (bound 1e-6)"
    # Bilinear is continuous in the direction: float32 rounding of the two modes' directions
    # (~1e-6 rad) moves a lookup by ~1e-5 texel, so |error| <= 1e-5 x the largest texel step (1).
    assert bilinear.error.max() <= 1e-4, f"bilinear: max error {bilinear.error.max():.3g}"


# ---- a mirror sphere in an open box room: PARALLAX where the reflected ray hits a wall ----

ROOM_MIN, ROOM_MAX = np.array([-3.0, -1.0, -3.0]), np.array([3.0, 3.0, 3.0])
ROOM_CENTER = (ROOM_MIN + ROOM_MAX) / 2
BALL_CENTER, BALL_RADIUS = np.array([1.2, -0.2, -1.0]), 0.8
WALL = 0.1  # wall thickness, outside the room


def _room_panels() -> list[tuple[np.ndarray, np.ndarray, tuple[float, float, float]]]:
    """Floor, back, left and right walls (no ceiling, no front: rays escape there), each 3 x 3
    tiles of distinct emissive colours; (lo, hi, colour) per tile, inner faces on the room box."""
    rng = np.random.default_rng(7)
    panels = []
    for axis, side in ((1, 0), (2, 0), (0, 0), (0, 1)):
        a, b = [k for k in range(3) if k != axis]
        for u in range(3):
            for v in range(3):
                lo, hi = ROOM_MIN.copy(), ROOM_MAX.copy()
                if side == 0:
                    lo[axis], hi[axis] = ROOM_MIN[axis] - WALL, ROOM_MIN[axis]
                else:
                    lo[axis], hi[axis] = ROOM_MAX[axis], ROOM_MAX[axis] + WALL
                for k, step in ((a, u), (b, v)):
                    size = (ROOM_MAX[k] - ROOM_MIN[k]) / 3
                    lo[k], hi[k] = ROOM_MIN[k] + step * size, ROOM_MIN[k] + (step + 1) * size
                panels.append((lo, hi, tuple(float(c) for c in rng.uniform(0.1, 1.0, 3))))
    return panels


def test_room_parallax_labels_and_box_correction(latlong) -> None:
    _, env = latlong
    eye, target, w, h = np.array([0.0, 1.0, 7.5]), np.array([0.6, 0.0, -1.0]), 128, 128
    scene = envmap.Scene(env)
    panels = _room_panels()
    for lo, hi, color in panels:
        scene.add_box(lo, hi, envmap.Emissive(color), role="environment")
    scene.add_sphere(BALL_CENTER, BALL_RADIUS, envmap.Mirror())
    camera = _camera(eye, target, w, h)
    cube = envmap.capture(scene, ROOM_CENTER, 128, filter="bilinear")
    plain = envmap.compare(scene, camera, probe=envmap.Probe(cube, ROOM_CENTER), filter="bilinear")
    corrected = envmap.compare(
        scene,
        camera,
        probe=envmap.Probe(cube, ROOM_CENTER, "box", (tuple(ROOM_MIN), tuple(ROOM_MAX))),
        filter="bilinear",
    )

    d = look_at_directions(eye, target, FOV, w, h)
    t_ball = _sphere_t(eye, d, BALL_CENTER, BALL_RADIUS)
    t_wall = np.min([_box_t(eye, d, lo, hi) for lo, hi, _ in panels], axis=0)
    hit = t_ball < t_wall
    p = eye + np.where(hit, t_ball, 0)[..., None] * d
    n = _normalize(p - BALL_CENTER)
    r = d - 2 * _dot(n, d)[..., None] * n
    # The reflected ray leaves a convex sphere, so only the walls can stop it.
    wall = hit & np.isfinite(np.min([_box_t(p, r, lo, hi) for lo, hi, _ in panels], axis=0))
    want = np.where(hit, np.where(wall, envmap.Label.PARALLAX, envmap.Label.AGREE), 0)
    assert 0.2 * hit.sum() < wall.sum() < 0.95 * hit.sum(), "both labels must occur"
    _assert_labels(plain.labels, want, "room")
    # With the room's box as proxy, what escapes through the open top reads a wall the box
    # invents there: PROXY (docs/compare.md); the panels lie on the box, so PARALLAX stays.
    escapes = want == envmap.Label.AGREE
    _assert_labels(corrected.labels, np.where(escapes, envmap.Label.PROXY, want), "room, box proxy")
    parallax = (want == envmap.Label.PARALLAX) & (plain.labels == envmap.Label.PARALLAX)
    before, after = plain.error[parallax].mean(), corrected.error[parallax].mean()
    assert after * 10 <= before, (
        f"box parallax correction: PARALLAX mean error {before:.4g} -> {after:.4g}, "
        "expected at least 10x smaller"
    )
