"""The LOBE label (path_label.h): a rough primary hit is labelled by its specular skeleton (the
path of the same surface with alpha 0), AGREE becoming LOBE, and carries LOBE's flag bit.

Independent references: primary hits by the ray-sphere closed form in numpy, the skeleton's
reflected rays cast against the wall with embreex (not our Embree wrapper)."""

from __future__ import annotations

import envmap
import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh
from helpers import look_at_directions

FOV, W, H = 40.0, 96, 72
EYE, TARGET = np.array([0.3, 0.4, 5.0]), np.zeros(3)
CENTER, RADIUS = np.zeros(3), 1.0
# A wall (role=environment) to the sphere's right, facing it.
WALL = np.array([[1.6, -3.0, -3.0], [1.6, 3.0, -3.0], [1.6, 3.0, 3.0], [1.6, -3.0, 3.0]])
WALL_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]])


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _sphere_hits() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(hit mask, hit points, reflected directions) of the primary rays on the sphere."""
    d = look_at_directions(EYE, TARGET, FOV, W, H)
    oc = EYE - CENTER
    b = np.sum(d * oc, -1)
    disc = b * b - (oc @ oc - RADIUS**2)
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    hit = (disc > 0) & (t > 0)
    p = EYE + np.where(hit, t, 0.0)[..., None] * d
    n = _normalize(p - CENTER)
    r = d - 2 * np.sum(n * d, -1)[..., None] * n
    return hit, p, r


def _render(scene: envmap.Scene) -> envmap.RenderResult:
    camera = envmap.Camera.look_at(EYE, TARGET, (0.0, 1.0, 0.0), FOV, W, H)
    return envmap.render(scene, camera, mode="raytrace", aovs=["label", "flags"])


def _map(rng: np.random.Generator) -> envmap.LatLongMap:
    return envmap.LatLongMap(rng.uniform(0.2, 1.0, (16, 32, 3)).astype(np.float32))


def test_rough_sphere_alone_is_lobe_everywhere(rng: np.random.Generator) -> None:
    hit, _, _ = _sphere_hits()
    for alpha in (0.05, 0.3, 0.8):
        scene = envmap.Scene(_map(rng))
        scene.add_sphere(CENTER, RADIUS, envmap.RoughMirror(alpha=alpha))
        r = _render(scene)
        label, flags = r.aovs["label"].astype(int), r.aovs["flags"].astype(int)
        # Off the silhouette ring (one pixel either way of the closed form's edge).
        inner = (
            hit
            & np.roll(hit, 1, 0)
            & np.roll(hit, -1, 0)
            & np.roll(hit, 1, 1)
            & np.roll(hit, -1, 1)
        )
        assert inner.sum() > 500
        assert np.all(label[inner] == envmap.Label.LOBE), alpha
        assert np.all(flags[inner] == envmap.Label.LOBE.bit), alpha
        outer = ~(
            hit
            | np.roll(hit, 1, 0)
            | np.roll(hit, -1, 0)
            | np.roll(hit, 1, 1)
            | np.roll(hit, -1, 1)
        )
        assert np.all(label[outer] == envmap.Label.BACKGROUND) and np.all(flags[outer] == 0)


def test_alpha_zero_is_labelled_as_a_mirror(rng: np.random.Generator) -> None:
    """A RoughMirror of alpha 0 is a Mirror exactly: AGREE, no LOBE bit (the LOBE rule needs
    alpha > 0)."""
    env = _map(rng)
    labels = []
    for material in (envmap.RoughMirror(alpha=0.0), envmap.Mirror()):
        scene = envmap.Scene(env)
        scene.add_sphere(CENTER, RADIUS, material)
        r = _render(scene)
        labels.append((r.aovs["label"].astype(int), r.aovs["flags"].astype(int)))
    assert np.array_equal(labels[0][0], labels[1][0]) and np.array_equal(labels[0][1], labels[1][1])
    assert not np.any(labels[0][1] & envmap.Label.LOBE.bit)


def test_rough_sphere_beside_a_wall_splits_parallax_and_lobe(rng: np.random.Generator) -> None:
    hit, p, refl = _sphere_hits()
    # The skeleton's reflected rays against the wall, by embreex.
    oracle = rtcore_scene.EmbreeScene()
    TriangleMesh(oracle, WALL.astype(np.float32), WALL_TRIANGLES.astype(np.int32))
    origins = (p + 1e-4 * _normalize(p - CENTER)).reshape(-1, 3).astype(np.float32)
    directions = refl.reshape(-1, 3).astype(np.float32)
    wall = (oracle.run(origins, directions) != -1).reshape(H, W) & hit
    want = np.where(
        hit, np.where(wall, envmap.Label.PARALLAX, envmap.Label.LOBE), envmap.Label.BACKGROUND
    )
    assert wall.sum() > 0.1 * hit.sum() and (hit & ~wall).sum() > 0.1 * hit.sum()

    for material in (envmap.RoughMirror(alpha=0.2), envmap.RoughMirror(alpha=0.6)):
        scene = envmap.Scene(_map(rng))
        scene.add_sphere(CENTER, RADIUS, material)
        scene.add_mesh(
            WALL, WALL_TRIANGLES, envmap.Diffuse(color=(0.5, 0.5, 0.5)), role="environment"
        )
        r = _render(scene)
        label, flags = r.aovs["label"].astype(int), r.aovs["flags"].astype(int)
        # The primary rays that see the wall directly are BACKGROUND in both.
        objects = hit | (label != envmap.Label.BACKGROUND)
        wrong = objects & (label != want)
        # Rays grazing the wall's edge or the silhouette may fall either way in float32.
        assert wrong.sum() <= 0.005 * objects.sum(), np.argwhere(wrong)[:5].tolist()
        assert np.all(flags[hit] & envmap.Label.LOBE.bit)
        parallax = label == envmap.Label.PARALLAX
        assert np.all(flags[parallax] & envmap.Label.PARALLAX.bit)
        assert np.all(flags[label == envmap.Label.LOBE] == envmap.Label.LOBE.bit)


def test_rough_glass_keeps_its_skeleton_label(rng: np.random.Generator) -> None:
    """A rough glass sphere's skeleton refracts into the sphere and meets its back: the label
    is the smooth glass's (REFRACTION where transmission dominates), with LOBE's bit added."""
    env = _map(rng)
    results = []
    for material in (envmap.RoughGlass(ior=1.5, alpha=0.3), envmap.Glass(ior=1.5)):
        scene = envmap.Scene(env)
        scene.add_sphere(CENTER, RADIUS, material)
        r = _render(scene)
        results.append((r.aovs["label"].astype(int), r.aovs["flags"].astype(int)))
    (rough_label, rough_flags), (smooth_label, smooth_flags) = results
    smooth_agree = smooth_label == envmap.Label.AGREE
    assert np.array_equal(rough_label, np.where(smooth_agree, envmap.Label.LOBE, smooth_label))
    hit = smooth_label != envmap.Label.BACKGROUND
    assert np.array_equal(rough_flags[hit], smooth_flags[hit] | envmap.Label.LOBE.bit)
    assert np.count_nonzero(rough_label == envmap.Label.REFRACTION) > 0.5 * hit.sum()
