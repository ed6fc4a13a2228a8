"""EmbreeScene (through the envmap._core.intersect test hook) against independent oracles:
embreex (another Embree binding) for meshes, the closed-form ray–sphere intersection for spheres."""

from __future__ import annotations

import numpy as np
import pytest
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh
from envmap import _core, geometry
from helpers import unit_vectors

# float32 intersection at distances ~10: a few ulps are ~1e-6; 1e-4 leaves room for Embree's
# different kernels (ours: robust single/16-wide, embreex: its defaults) without hiding a bug
# (a wrong triangle is off by > 1e-3 at this tessellation).
T_TOL = 1e-4


def teapot_rays(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Rays from a sphere of radius 10 around the teapot toward random points inside its box."""
    origins = 10.0 * unit_vectors(rng, n) + np.array([0.0, 1.5, 0.0])
    targets = rng.uniform([-3.2, 0.0, -2.0], [3.4, 3.15, 2.0], size=(n, 3))
    directions = targets - origins
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    return origins.astype(np.float32), directions.astype(np.float32)


def embreex_hits(vertices: np.ndarray, indices: np.ndarray, o: np.ndarray, d: np.ndarray) -> dict:
    scene = rtcore_scene.EmbreeScene()
    TriangleMesh(scene, vertices, indices)
    return scene.run(o, d, output=1)


def point_in_triangle(p: np.ndarray, tri: np.ndarray, eps: float) -> np.ndarray:
    """Whether points p (n, 3) lie within eps of triangles tri (n, 3, 3) (barycentric test)."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    e1, e2, w = b - a, c - a, p - a
    d11, d12, d22 = (e1 * e1).sum(1), (e1 * e2).sum(1), (e2 * e2).sum(1)
    w1, w2 = (w * e1).sum(1), (w * e2).sum(1)
    den = d11 * d22 - d12 * d12
    v = (d22 * w1 - d12 * w2) / den
    u = (d11 * w2 - d12 * w1) / den
    scale = np.sqrt(np.maximum(d11, d22))
    return (v >= -eps / scale) & (u >= -eps / scale) & (u + v <= 1 + eps / scale)


def test_teapot_primary_hits_agree_with_embreex(rng: np.random.Generator) -> None:
    vertices, indices, _ = geometry.teapot_mesh(13)
    assert len(indices) >= 10_000
    o, d = teapot_rays(rng, 100_000)
    t, prim, geom = _core.intersect(vertices, indices, o, d)
    ref = embreex_hits(vertices, indices, o, d)
    ref_hit = ref["geomID"] >= 0
    hit = geom >= 0
    np.testing.assert_array_equal(hit, ref_hit, err_msg="hit/miss differs from embreex")
    assert 0.3 < hit.mean() < 0.95, hit.mean()  # the rays exercise both hits and misses
    np.testing.assert_allclose(t[hit], ref["tfar"][hit], rtol=0, atol=T_TOL)
    same = prim[hit] == ref["primID"][hit]
    # Rays through a shared edge hit two triangles at the same t; the kernels may break that tie
    # differently. Accept a different id only if the hit point lies on both triangles.
    differ = np.flatnonzero(hit)[~same]
    p = o[differ] + t[differ, None] * d[differ]
    on_ours = point_in_triangle(p, vertices[indices[prim[differ]]], 1e-4)
    on_theirs = point_in_triangle(p, vertices[indices[ref["primID"][differ]]], 1e-4)
    assert np.all(on_ours & on_theirs), (
        f"{np.count_nonzero(~(on_ours & on_theirs))} real mismatches"
    )
    assert same.mean() > 0.999, f"ties on {np.count_nonzero(~same)} of {same.size} hits"


def sphere_closed_form(o: np.ndarray, d: np.ndarray, c: np.ndarray, r: float) -> np.ndarray:
    """Nearest t > 0 of |o + t d - c| = r (d unit), inf on a miss; float64."""
    oc = o - c
    b = (d * oc).sum(-1)
    disc = b * b - ((oc * oc).sum(-1) - r * r)
    root = np.sqrt(np.maximum(disc, 0.0))
    t0, t1 = -b - root, -b + root
    t = np.where(t0 > 0, t0, np.where(t1 > 0, t1, np.inf))
    return np.where(disc >= 0, t, np.inf)


@pytest.mark.parametrize("inside", [False, True], ids=["outside", "inside"])
def test_sphere_hits_match_closed_form(rng: np.random.Generator, inside: bool) -> None:
    c, r = np.array([0.3, -0.2, 1.5]), 1.7
    n = 20_000
    if inside:
        o = c + r * rng.uniform(0, 0.99, (n, 1)) ** (1 / 3) * unit_vectors(rng, n)
        d = unit_vectors(rng, n)
    else:
        o = c + 3 * r * unit_vectors(rng, n)
        d = c + 1.2 * r * rng.uniform(-1, 1, (n, 3)) - o
        d /= np.linalg.norm(d, axis=1, keepdims=True)
    o32, d32 = o.astype(np.float32), d.astype(np.float32)
    t, prim, geom = _core.intersect(None, None, o32, d32, spheres=np.array([[*c, r]]))
    expected = sphere_closed_form(o32.astype(np.float64), d32.astype(np.float64), c, r)
    # Grazing rays (|disc| tiny) may legitimately go either way in float32: leave them out.
    oc = o32 - c
    b = (d32 * oc).sum(-1)
    clear = np.abs(b * b - ((oc * oc).sum(-1) - r * r)) > 1e-3
    finite = np.isfinite(expected) & clear
    np.testing.assert_array_equal(np.isfinite(t)[clear], finite[clear])
    np.testing.assert_allclose(t[finite], expected[finite], rtol=0, atol=T_TOL)
    assert np.all(geom[finite] == 0) and np.all(prim[finite] == 0)
    if inside:
        assert finite.sum() == clear.sum()  # from inside every ray leaves through the sphere
    else:
        assert 0.3 < finite.mean() < 0.9


def test_intersect_respects_t_range_and_is_thread_independent(rng: np.random.Generator) -> None:
    vertices, indices, _ = geometry.teapot_mesh(6)
    o, d = teapot_rays(rng, 5_000)
    t1, p1, _ = _core.intersect(vertices, indices, o, d, threads=1)
    t2, p2, _ = _core.intersect(vertices, indices, o, d, threads=2)
    np.testing.assert_array_equal(t1, t2)
    np.testing.assert_array_equal(p1, p2)
    hit = np.isfinite(t1)
    t_cut, _, _ = _core.intersect(vertices, indices, o, d, t_max=float(np.median(t1[hit])))
    assert np.all(~np.isfinite(t_cut[hit]) | (t_cut[hit] <= np.median(t1[hit])))
    assert np.all(
        np.isinf(t_cut[t1 > np.median(t1[hit])])
        | (t_cut[t1 > np.median(t1[hit])] < t1[t1 > np.median(t1[hit])])
    )


def test_intersect_rejects_bad_input() -> None:
    import envmap

    vertices, indices, _ = geometry.teapot_mesh(2)
    o = np.zeros((4, 3), np.float32)
    with pytest.raises(envmap.InvalidInputError, match="origins and directions differ"):
        _core.intersect(vertices, indices, o, np.zeros((3, 3), np.float32))
    with pytest.raises(envmap.InvalidInputError, match="indices: expected an integer array"):
        _core.intersect(vertices, indices + 0.5, o, o)
    with pytest.raises(envmap.InvalidInputError, match="out of range"):
        _core.intersect(vertices, indices + len(vertices), o, o)
    with pytest.raises(envmap.InvalidInputError, match="radius"):
        _core.intersect(None, None, o, o, spheres=np.array([[0.0, 0.0, 0.0, -1.0]]))
