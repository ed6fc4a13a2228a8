"""The PROXY label (docs/compare.md, cpp/envmap/compare/proxy_check.h) against numpy: a mirror
sphere in a box room, its reflected rays intersected in double precision with the room (walls
and openings) and with the probe's proxy (box or sphere); PROXY exactly where the two
disagree by more than the documented tolerance, PARALLAX where they agree, AGREE where
both say the ray escapes."""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from envmap import Label
from envmap.scene_io import load_scene

W = H = 64
ROOM_MIN = np.array([-3.0, -1.0, -3.0])
ROOM_MAX = np.array([3.0, 3.0, 3.0])
CENTRE = (ROOM_MIN + ROOM_MAX) / 2
SPHERE_C, SPHERE_R = np.array([1.2, -0.2, -1.0]), 0.8
TOLERANCE = 1e-3  # relative to the proxy's size: proxy_check.h's kProxyTolerance
# The six faces as (axis, high side); the open room lacks the ceiling and the front.
FACES = [(a, high) for a in range(3) for high in (False, True)]
OPEN_FACES = {(1, True), (2, True)}
COLORS = [(0.85, 0.25, 0.2), (0.95, 0.8, 0.3), (0.25, 0.6, 0.3), (0.2, 0.4, 0.85),
          (0.9, 0.9, 0.85), (0.45, 0.25, 0.6)]  # fmt: skip


ROOM_RADIUS = 3.5  # of the spherical room, centred at CENTRE


def room_scene(room: str) -> dict:
    """The sphere in a room, the camera inside looking at it: "open" / "closed", one emissive
    slab (0.1 thick, outside the room box) per face, the open room without the ceiling and the
    front; "sphere", an emissive sphere of ROOM_RADIUS (the camera and the mirror inside)."""
    objects = []
    if room == "sphere":
        objects.append({"type": "sphere", "center": CENTRE.tolist(), "radius": ROOM_RADIUS,
                        "role": "environment",
                        "material": {"type": "emissive", "color": list(COLORS[0])}})  # fmt: skip
    for k, (axis, high) in enumerate(FACES):
        if room == "sphere" or (room == "open" and (axis, high) in OPEN_FACES):
            continue
        lo, hi = ROOM_MIN.tolist(), ROOM_MAX.tolist()
        plane = ROOM_MAX[axis] if high else ROOM_MIN[axis]
        lo[axis], hi[axis] = (plane, plane + 0.1) if high else (plane - 0.1, plane)
        objects.append({"type": "box", "min": lo, "max": hi, "role": "environment",
                        "material": {"type": "emissive", "color": list(COLORS[k])}})  # fmt: skip
    objects.append({"type": "sphere", "center": SPHERE_C.tolist(), "radius": SPHERE_R,
                    "material": {"type": "mirror"}})  # fmt: skip
    camera = {"eye": [0.3, 0.8, 2.5], "target": SPHERE_C.tolist(), "up": [0.0, 1.0, 0.0],
              "fov_y": 45.0, "width": W, "height": H}  # fmt: skip
    return {"camera": camera, "environment": {"builtin": "sky", "width": 128, "layout": "latlong"},
            "objects": objects}  # fmt: skip


def reflected_rays(camera: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(hit points, reflected unit directions, usable mask) of the pixel-centre rays on the
    sphere (camera.h's pinhole formula), in double precision; near-silhouette pixels unusable."""
    eye, target, up = (np.array(camera[k], float) for k in ("eye", "target", "up"))
    back = (eye - target) / np.linalg.norm(eye - target)
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    true_up = np.cross(back, right)
    tan = np.tan(np.radians(camera["fov_y"]) / 2)
    j, i = np.mgrid[0:H, 0:W] + 0.5
    x = (2 * i / W - 1) * tan * W / H
    y = (1 - 2 * j / H) * tan
    d = x[..., None] * right + y[..., None] * true_up - back
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    oc = eye - SPHERE_C
    b = d @ oc
    disc = b * b - (oc @ oc - SPHERE_R**2)
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    p = eye + t[..., None] * d
    n = (p - SPHERE_C) / SPHERE_R
    cos = -(d * n).sum(-1)
    r = d + 2 * cos[..., None] * n
    return p, r, (disc > 0) & (cos > 0.1)


def box_exit(p: np.ndarray, r: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """(exit point, exit axis, high side, gap to the next face) of rays from inside a box;
    the gap (in t) tells a corner or an edge, where float and double may pick other faces."""
    with np.errstate(divide="ignore"):
        t_axes = np.where(r > 0, (hi - p) / r, (lo - p) / r)
    t_axes = np.where(r == 0, np.inf, t_axes)
    order = np.sort(t_axes, axis=-1)
    axis = np.argmin(t_axes, axis=-1)
    high = np.take_along_axis(r, axis[..., None], -1)[..., 0] > 0
    return p + order[..., :1] * r, axis, high, order[..., 1] - order[..., 0]


def sphere_exit(p: np.ndarray, r: np.ndarray, c: np.ndarray, radius: float) -> np.ndarray:
    pc = p - c
    b = (r * pc).sum(-1)
    t = -b + np.sqrt(b * b - ((pc * pc).sum(-1) - radius**2))
    return p + t[..., None] * r


def expected_labels(room: str, proxy: tuple, p: np.ndarray, r: np.ndarray, usable: np.ndarray):
    """Label per pixel (PROXY / PARALLAX / AGREE, as proxy_check.h's rules say) and the mask
    of pixels far enough from every decision boundary to assert on."""
    opening = np.zeros(p.shape[:-1], bool)
    ok = usable.copy()
    if room == "sphere":
        scene_hit = sphere_exit(p, r, CENTRE, ROOM_RADIUS)
    else:
        scene_hit, axis, high, gap = box_exit(p, r, ROOM_MIN, ROOM_MAX)
        ok &= gap > 1e-3
        if room == "open":
            for a, side in OPEN_FACES:
                opening |= (axis == a) & (high == side)
    if proxy[0] == "box":
        lo, hi = (np.asarray(v, float) for v in proxy[1])
        inside = np.all((p >= lo) & (p <= hi), axis=-1)
        proxy_hit, _, _, proxy_gap = box_exit(p, r, lo, hi)
        size = np.linalg.norm(hi - lo)
        ok &= proxy_gap > 1e-3
        # Points within 1e-3 of the proxy's faces: the inside test is float-sensitive.
        ok &= np.all((np.abs(p - lo) > 1e-3) & (np.abs(p - hi) > 1e-3), axis=-1)
    else:
        c, radius = np.asarray(proxy[1][0], float), float(proxy[1][1])
        dist = np.linalg.norm(p - c, axis=-1)
        inside = dist <= radius
        ok &= np.abs(dist - radius) > 1e-3
        proxy_hit = sphere_exit(p, r, c, radius)
        size = 2 * radius
    apart = np.linalg.norm(proxy_hit - scene_hit, axis=-1)
    tol = TOLERANCE * size
    both = inside & ~opening
    ok &= ~both | (np.abs(apart - tol) > 0.05 * tol)
    proxy_wrong = (inside & opening) | (~inside & ~opening) | (both & (apart > tol))
    want = np.where(proxy_wrong, int(Label.PROXY),
                    np.where(opening, int(Label.AGREE), int(Label.PARALLAX)))  # fmt: skip
    return want, ok


def run(room: str, proxy: tuple):
    description = room_scene(room)
    scene, camera, _ = load_scene(description, name="<proxy test room>")
    cube = envmap.capture(scene, tuple(CENTRE), 32)
    probe = envmap.Probe(cube, tuple(CENTRE), proxy[0], proxy[1])
    result = envmap.compare(scene, camera, probe=probe, max_depth=4)
    p, r, usable = reflected_rays(description["camera"])
    want, ok = expected_labels(room, proxy, p, r, usable)
    ok &= result.labels != Label.BACKGROUND
    return result, want, ok


def scaled_box(scale: float) -> tuple:
    half = (ROOM_MAX - ROOM_MIN) / 2 * scale
    return ("box", (tuple(CENTRE - half), tuple(CENTRE + half)))


def grown_box(by: float) -> tuple:
    return ("box", (tuple(ROOM_MIN - by), tuple(ROOM_MAX + by)))


DIAGONAL = float(np.linalg.norm(ROOM_MAX - ROOM_MIN))
CASES = {
    # The room itself, open at the top and the front: escaping rays are PROXY.
    "open room, exact box": ("open", scaled_box(1.0)),
    # Closed, exact: nothing is PROXY.
    "closed room, exact box": ("closed", scaled_box(1.0)),
    # Shrunk by 20%: every intersection is far off (and the sphere's bottom is outside it).
    "closed room, box shrunk 20%": ("closed", scaled_box(0.8)),
    # Grown by about half the tolerance on every side: the points differ by that over
    # |r_axis|, so PROXY exactly where the ray meets its wall obliquely (the tolerance's edge).
    "closed room, box grown half the tolerance": ("closed", grown_box(0.5 * TOLERANCE * DIAGONAL)),
    # Sphere proxies: exact, shrunk 20%, and a sphere in the open box room (mixed).
    "spherical room, exact sphere": ("sphere", ("sphere", (tuple(CENTRE), ROOM_RADIUS))),
    "spherical room, sphere shrunk 20%": ("sphere", ("sphere", (tuple(CENTRE), 0.8 * ROOM_RADIUS))),
    "open room, sphere proxy": ("open", ("sphere", (tuple(CENTRE), 3.0))),
}


@pytest.fixture(scope="module", params=list(CASES))
def case(request):
    room, proxy = CASES[request.param]
    return request.param, run(room, proxy)


def test_labels_match_numpy_intersections(case) -> None:
    name, (result, want, ok) = case
    assert ok.sum() > 0.8 * np.count_nonzero(result.labels != Label.BACKGROUND), name
    got = result.labels[ok]
    mismatch = got != want[ok]
    assert not mismatch.any(), (name, np.unique(got[mismatch]), np.unique(want[ok][mismatch]))
    # Flags carry it: the PROXY bit exactly on PROXY pixels (mirror: one branch only).
    has_bit = (result.flags & Label.PROXY.bit) != 0
    assert np.array_equal(has_bit, result.labels == Label.PROXY), name


def test_each_case_has_what_it_is_about(case) -> None:
    name, (result, want, ok) = case
    counts = {label: int(np.count_nonzero(want[ok] == label)) for label in Label}
    if "exact" in name and not name.startswith("open"):
        assert counts[Label.PROXY] == 0 and np.count_nonzero(result.labels == Label.PROXY) == 0
        assert counts[Label.PARALLAX] > 100
    elif "shrunk" in name or "sphere proxy" in name:  # a sphere fits a box room nowhere
        assert counts[Label.PROXY] > 100 and counts[Label.PARALLAX] < 0.05 * counts[Label.PROXY]
    else:  # both labels present
        assert counts[Label.PROXY] > 20 and counts[Label.PARALLAX] > 20, counts


def test_open_room_agree_is_filtering_level_again() -> None:
    """In the demo room (probe at the centre, the room as box proxy) the rays out of the
    opening were AGREE with an error far above filtering; they are PROXY now, and what stays
    AGREE or PARALLAX is filtering-level error."""
    from envmap import builtin_comparisons

    scene, camera, options, probe = builtin_comparisons.build("room_probe_box", 96, 96, 128, 64)
    result = envmap.compare(scene, camera, probe=probe, **options)
    stats = result.stats
    assert stats["PROXY"]["fraction"] > 0.1, result.table()
    assert stats["AGREE"]["pixels"] == 0 or stats["AGREE"]["mean_error"] < 1e-2, result.table()
    assert stats["PARALLAX"]["mean_error"] < 1e-2, result.table()
    assert stats["PROXY"]["mean_error"] > 10 * stats["PARALLAX"]["mean_error"], result.table()
    # Without parallax correction there is no proxy to blame.
    plain = builtin_comparisons.build("room_probe", 96, 96, 128, 64)
    unproxied = envmap.compare(plain[0], plain[1], probe=plain[3], **plain[2])
    assert unproxied.stats["PROXY"]["pixels"] == 0


# ---- envmap.fit_box_proxy: the box the visible room bounds, and its openings ----


def rectangle_solid_angle(x0: float, x1: float, y0: float, y1: float, d: float) -> float:
    """Solid angle of the rectangle [x0, x1] x [y0, y1] on a plane at distance d, seen from the
    foot point's normal line (the textbook atan form, signed corners)."""

    def f(x: float, y: float) -> float:
        return float(np.arctan(x * y / (d * np.sqrt(x * x + y * y + d * d))))

    return f(x1, y1) - f(x0, y1) - f(x1, y0) + f(x0, y0)


def open_room_fit(size: int) -> envmap.ProxyFit:
    scene, _, _ = load_scene(room_scene("open"), name="<proxy fit room>")
    with pytest.warns(envmap.ProxyOpeningWarning, match="open"):
        return envmap.fit_box_proxy(scene, tuple(CENTRE), size)


@pytest.mark.parametrize("size", [32, 128])
def test_fit_of_the_open_room_bounds_it_and_measures_its_openings(size: int) -> None:
    fit = open_room_fit(size)
    # The ceiling (plane y = 3, 2 above the centre) and the front (z = 3, 3 in front of it).
    lo, hi = ROOM_MIN - CENTRE, ROOM_MAX - CENTRE
    top = rectangle_solid_angle(lo[0], hi[0], lo[2], hi[2], hi[1])
    front = rectangle_solid_angle(lo[0], hi[0], lo[1], hi[1], hi[2])
    exact = (top + front) / (4 * np.pi)
    # Only texels straddling an opening's edge can be wrong: O(size) texels of O(1 / size^2)
    # of the sphere each (measured: 0.1 / size).
    assert abs(fit.open_fraction - exact) < 0.25 / size, (fit.open_fraction, exact)
    # Inside the room's bound, short of it by at most a texel's footprint at the corners.
    reach = np.linalg.norm(ROOM_MAX - CENTRE) * 2 / size
    short = np.concatenate([np.array(fit.min) - ROOM_MIN, ROOM_MAX - np.array(fit.max)])
    assert np.all(short >= -1e-5) and np.all(short <= reach), short
    # The closed walls are met head-on: exact there.
    assert np.allclose(fit.min, ROOM_MIN, atol=1e-5) and np.isclose(
        fit.max[0], ROOM_MAX[0], atol=1e-5
    )


def test_fit_converges_to_the_closed_form() -> None:
    coarse, fine = open_room_fit(16), open_room_fit(128)
    lo, hi = ROOM_MIN - CENTRE, ROOM_MAX - CENTRE
    exact = (rectangle_solid_angle(lo[0], hi[0], lo[2], hi[2], hi[1])
             + rectangle_solid_angle(lo[0], hi[0], lo[1], hi[1], hi[2])) / (4 * np.pi)  # fmt: skip
    assert abs(fine.open_fraction - exact) < abs(coarse.open_fraction - exact)
    assert fine.max[1] > coarse.max[1] and fine.max[2] > coarse.max[2]


@pytest.mark.parametrize("room", ["closed", "sphere"])
def test_fit_of_a_closed_room_has_no_opening_and_no_warning(room: str) -> None:
    import warnings

    description = room_scene(room)
    # A role=object sphere around the probe point: every ray meets it first and must pass on.
    description["objects"].append({"type": "sphere", "center": CENTRE.tolist(), "radius": 0.5,
                                   "material": {"type": "mirror"}})  # fmt: skip
    scene, _, _ = load_scene(description, name="<proxy fit room>")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fit = envmap.fit_box_proxy(scene, tuple(CENTRE), 64)
    assert fit.open_fraction == 0.0
    want_lo, want_hi = (ROOM_MIN, ROOM_MAX) if room == "closed" else (
        CENTRE - ROOM_RADIUS, CENTRE + ROOM_RADIUS)  # fmt: skip
    reach = np.linalg.norm(want_hi - CENTRE) * 2 / 64
    short = np.concatenate([np.array(fit.min) - want_lo, want_hi - np.array(fit.max)])
    assert np.all(short >= -1e-4) and np.all(short <= reach), short
    assert fit.proxy == (fit.min, fit.max)


def test_fit_rejects_bad_input() -> None:
    scene, _, _ = load_scene(room_scene("closed"), name="<proxy fit room>")
    with pytest.raises(envmap.InvalidInputError, match="at"):
        envmap.fit_box_proxy(scene, (0.0, float("nan"), 0.0))
    with pytest.raises(envmap.InvalidInputError, match="size"):
        envmap.fit_box_proxy(scene, tuple(CENTRE), 0)
    with pytest.raises(envmap.InvalidInputError, match="max_open"):
        envmap.fit_box_proxy(scene, tuple(CENTRE), max_open=2.0)
    bare = load_scene({**room_scene("closed"), "objects": room_scene("closed")["objects"][-1:]})
    with pytest.raises(envmap.InvalidInputError, match="bound no box"):
        envmap.fit_box_proxy(bare.scene, tuple(CENTRE))


def test_proxy_labels_do_not_depend_on_threads() -> None:
    scene, camera, _ = load_scene(room_scene("open"), name="<proxy test room>")
    probe = envmap.Probe(envmap.capture(scene, tuple(CENTRE), 16), tuple(CENTRE), *scaled_box(1.0))
    one, two = (envmap.compare(scene, camera, probe=probe, threads=t) for t in (1, 2))
    assert np.count_nonzero(one.labels == Label.PROXY) > 100
    assert np.array_equal(one.labels, two.labels) and np.array_equal(one.flags, two.flags)
