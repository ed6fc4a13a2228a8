"""envmap.mapping (the C++ texture mappings) against the docstring formulas restated in numpy
float64, plus seams, poles, the cubic face table written out as data, ties and bad input."""

from __future__ import annotations

from collections.abc import Callable

import envmap
import numpy as np
import pytest
from envmap import mapping

# The mappings run in float32 (as the renderer): atan2 and a division leave a few ulps of [0, 1].
TOL = 2e-6


def periodic_error(a: np.ndarray, b: np.ndarray, period: float) -> np.ndarray:
    """|a − b| modulo `period`: float32 and float64 may put a point a hair apart across a seam."""
    d = np.mod(a - b, period)
    return np.minimum(d, period - d)


def azimuth(p: np.ndarray) -> np.ndarray:
    return np.mod(np.arctan2(p[..., 1], p[..., 0]), 2 * np.pi)


def polar(p: np.ndarray) -> np.ndarray:
    r = np.linalg.norm(p, axis=-1)
    return np.arccos(np.clip(p[..., 2] / np.where(r > 0, r, 1), -1, 1))


def points(rng: np.random.Generator, n: int = 5000) -> np.ndarray:
    return rng.uniform(-3, 3, size=(n, 3)).astype(np.float32)


# ---- cylindrical --------------------------------------------------------------------------


def test_cylindrical_is_theta_over_two_pi_and_scaled_z(rng: np.random.Generator) -> None:
    p = points(rng)
    uv = mapping.cylindrical(p, z_min=-1.5, height=4.0)
    assert uv.shape == (5000, 2) and uv.dtype == np.float32
    p64 = p.astype(np.float64)
    assert periodic_error(uv[:, 0], azimuth(p64) / (2 * np.pi), 1.0).max() < TOL
    np.testing.assert_allclose(uv[:, 1], (p64[:, 2] + 1.5) / 4.0, atol=TOL)
    assert ((uv[:, 0] >= 0) & (uv[:, 0] < 1)).all()


def test_cylindrical_u_wraps_at_the_seam_and_grows_counter_clockwise() -> None:
    eps = 1e-4
    angles = np.array([0.0, eps, np.pi / 2, np.pi, 3 * np.pi / 2, 2 * np.pi - eps])
    p = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=-1)
    u = mapping.cylindrical(p, z_min=0.0, height=1.0)[:, 0]
    np.testing.assert_allclose(
        u, [0, eps / (2 * np.pi), 0.25, 0.5, 0.75, 1 - eps / (2 * np.pi)], atol=TOL
    )
    assert u[-1] < 1.0


def test_cylindrical_defaults_span_the_points_z_range() -> None:
    p = np.array([[1, 0, 2.0], [0, 1, 3.0], [-1, 0, 6.0]])
    np.testing.assert_allclose(mapping.cylindrical(p)[:, 1], [0.0, 0.25, 1.0], atol=TOL)
    np.testing.assert_allclose(mapping.cylindrical(p, z_min=0.0)[:, 1], [1 / 3, 0.5, 1.0], atol=TOL)


# ---- spherical ----------------------------------------------------------------------------


def test_full_sphere_is_theta_over_two_pi_and_phi_over_pi(rng: np.random.Generator) -> None:
    p = points(rng)
    uv = mapping.spherical(p)
    p64 = p.astype(np.float64)
    assert periodic_error(uv[:, 0], azimuth(p64) / (2 * np.pi), 1.0).max() < TOL
    np.testing.assert_allclose(uv[:, 1], polar(p64) / np.pi, atol=TOL)


def test_full_sphere_poles_and_equator() -> None:
    p = [[0, 0, 2], [0, 0, -2], [3, 0, 0], [0, 3, 0], [-3, 0, 0], [0, -3, 0]]
    np.testing.assert_allclose(
        mapping.spherical(p),
        [[0, 0], [0, 1], [0, 0.5], [0.25, 0.5], [0.5, 0.5], [0.75, 0.5]],
        atol=TOL,
    )


def test_partial_sphere_maps_its_range_to_the_unit_square(rng: np.random.Generator) -> None:
    # A cap above 60° latitude over a half turn straddling the seam.
    r = mapping.SphereRange(-np.pi / 2, np.pi / 2, 0.0, np.pi / 6)
    theta = rng.uniform(r.theta_min, r.theta_max, 2000)
    phi = rng.uniform(r.phi_min, r.phi_max, 2000)
    p = np.stack([np.sin(phi) * np.cos(theta), np.sin(phi) * np.sin(theta), np.cos(phi)], axis=-1)
    uv = mapping.spherical(p, partial=r)
    u_expected = (theta - r.theta_min) / (r.theta_max - r.theta_min)
    v_expected = (phi - r.phi_min) / (r.phi_max - r.phi_min)
    # u's period is one turn in units of the range's width. Near the pole float32 θ loses
    # ~6e-8 / sin φ rad; keeping sin φ > 1e-2 bounds the u error by ~2e-6, so 1e-5 holds.
    keep = np.sin(phi) > 1e-2
    period = 2 * np.pi / (r.theta_max - r.theta_min)
    assert periodic_error(uv[keep, 0], u_expected[keep], period).max() < 1e-5
    np.testing.assert_allclose(uv[:, 1], v_expected, atol=1e-5)
    assert (uv[keep, 0] >= -1e-6).all() and (uv[keep, 0] <= 1 + 1e-6).all()
    # A tuple works as well as a SphereRange.
    np.testing.assert_array_equal(mapping.spherical(p, partial=tuple(r)), uv)


# ---- cubic --------------------------------------------------------------------------------

# The documented face table as data: face -> (u, v) as functions of q.
CUBIC_TABLE = {
    0: lambda q: (q[:, 1], q[:, 2]),
    1: lambda q: (1 - q[:, 1], q[:, 2]),
    2: lambda q: (1 - q[:, 0], q[:, 2]),
    3: lambda q: (q[:, 0], q[:, 2]),
    4: lambda q: (q[:, 0], q[:, 1]),
    5: lambda q: (1 - q[:, 0], q[:, 1]),
}


def test_cubic_uses_the_dominant_axis_face_and_the_table(rng: np.random.Generator) -> None:
    p, n = points(rng), rng.normal(size=(5000, 3)).astype(np.float32)
    lower, upper = np.array([-3, -3, -3.0]), np.array([3, 3, 3.0])
    faces, uv = mapping.cubic(p, n, bounds=(lower, upper))
    assert faces.dtype == np.int8 and uv.dtype == np.float32 and uv.shape == (5000, 2)
    axis = np.argmax(np.abs(n), axis=1)  # random normals have no ties
    np.testing.assert_array_equal(faces, 2 * axis + (n[np.arange(5000), axis] < 0))
    q = (p.astype(np.float64) - lower) / (upper - lower)
    for face, formula in CUBIC_TABLE.items():
        sel = faces == face
        assert sel.sum() > 500
        u, v = formula(q[sel])
        np.testing.assert_allclose(uv[sel], np.stack([u, v], axis=-1), atol=TOL)


def test_cubic_ties_go_to_z_then_y_and_the_box_defaults_to_the_points() -> None:
    n = [[1, 1, 1], [1, -1, 0], [-1, 0, -1], [0, 1, 1], [2, 0, 0]]
    faces, _ = mapping.cubic(np.zeros((5, 3)), n, bounds=([0, 0, 0], [1, 1, 1]))
    assert faces.tolist() == [4, 3, 5, 4, 0]
    p = np.array([[0, 0, 0], [2, 4, 8], [1, 1, 2.0]])
    _, uv = mapping.cubic(p, [0, 0, 1])
    np.testing.assert_allclose(uv, [[0, 0], [1, 1], [0.5, 0.25]], atol=TOL)


def test_shapes_broadcast_and_are_kept() -> None:
    p = np.broadcast_to([1.0, 2.0, 3.0], (4, 5, 3))
    assert mapping.cylindrical(p, z_min=0, height=1).shape == (4, 5, 2)
    assert mapping.spherical(p[0]).shape == (5, 2)
    faces, uv = mapping.cubic(p, [0, 0, 1], bounds=([0, 0, 0], [4, 4, 4]))
    assert faces.shape == (4, 5) and uv.shape == (4, 5, 2)
    assert mapping.spherical([1.0, 0, 0]).shape == (2,)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: mapping.cylindrical([[0, 0, 1], [0, np.nan, 0]]), "points at index (1,)"),
        (lambda: mapping.cylindrical([[0, 0, 1]], z_min=0, height=0), "height = 0"),
        (lambda: mapping.cylindrical([[0, 0, 1], [1, 0, 1]]), "no z extent"),
        (lambda: mapping.cylindrical([[0, 0]]), "shape (..., 3)"),
        (lambda: mapping.spherical([[1, 0, 0]], partial=(1.0, 0.5, 0, 1)), "theta_max"),
        (lambda: mapping.spherical([[1, 0, 0]], partial=(0, 7.0, 0, 1)), "theta_max"),
        (lambda: mapping.spherical([[1, 0, 0]], partial=(0, 1, 0, 4.0)), "phi_max"),
        (lambda: mapping.spherical([[1, 0, 0]], partial=(0, 1)), "partial"),
        (lambda: mapping.spherical([["a", "b", "c"]]), "real numbers"),
        (lambda: mapping.cylindrical([[True, False, True]]), "got dtype bool"),
        (lambda: mapping.cubic([[0, 0, 0]], [[0, 0, 0]]), "normals at index (0,) is a zero vector"),
        (lambda: mapping.cubic([[0, 0, 0]], [0, 0, 1], bounds=([0, 0, 0], [1, -1, 1])), "upper.y"),
        (lambda: mapping.cubic([[0, 0, 0]], [0, 0, 1], bounds=([0, 0], [1, 1])), "bounds"),
        (lambda: mapping.cubic(np.zeros((2, 3)), np.ones((3, 3))), "broadcast"),
    ],
)
def test_bad_input_is_rejected_with_a_clear_message(
    call: Callable[[], object], message: str
) -> None:
    with pytest.raises(envmap.InvalidInputError) as info:
        call()
    assert message in str(info.value)
