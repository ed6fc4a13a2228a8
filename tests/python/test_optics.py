"""envmap.reflect/refract/fresnel/schlick/IOR against physics written independently in numpy:
angles from dot and cross products, Snell's law in sines, the Fresnel equations in their
sine/tangent (textbook) form, Brewster's angle and the critical angle asin(n2/n1)."""

from __future__ import annotations

from collections.abc import Callable

import envmap
import numpy as np
import pytest
from helpers import unit_vectors


def pairs(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """n incident directions and normals facing against them (n · i < 0)."""
    i, nrm = unit_vectors(rng, n), unit_vectors(rng, n)
    return i, np.where(np.sum(i * nrm, axis=1, keepdims=True) > 0, -nrm, nrm)


def textbook_fresnel(theta_i: np.ndarray, n1: float, n2: float) -> np.ndarray:
    """Unpolarised reflectance from Hecht's sine/tangent form (normal incidence: the limit)."""
    s = n1 / n2 * np.sin(theta_i)
    with np.errstate(invalid="ignore", divide="ignore"):
        theta_t = np.arcsin(np.minimum(s, 1.0))
        rs = np.sin(theta_i - theta_t) / np.sin(theta_i + theta_t)
        rp = np.tan(theta_i - theta_t) / np.tan(theta_i + theta_t)
    r = 0.5 * (rs**2 + rp**2)
    r = np.where(theta_i == 0, ((n1 - n2) / (n1 + n2)) ** 2, r)
    return np.where(s > 1, 1.0, r)


def incident_at(theta: np.ndarray) -> np.ndarray:
    """Incident directions at angle theta from the normal +y, in the x-y plane."""
    theta = np.asarray(theta, dtype=np.float64)
    return np.stack([np.sin(theta), -np.cos(theta), np.zeros_like(theta)], axis=-1)


PAIRS = [(1.0, 1.5), (1.5, 1.0), (1.0, 2.417), (2.417, 1.0), (1.0003, 1.3333), (1.3333, 1.0)]


# ---- reflection ---------------------------------------------------------------------------


def test_reflection_is_unit_with_equal_angles_in_the_plane_of_incidence(
    rng: np.random.Generator,
) -> None:
    i, n = pairs(rng, 20000)
    r = envmap.reflect(i, n)
    # float64 rounding in a handful of operations on unit vectors: ~1e-16; 1e-12 leaves room.
    np.testing.assert_allclose(np.linalg.norm(r, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.sum(r * n, axis=1), -np.sum(i * n, axis=1), atol=1e-12)
    plane = np.cross(i, n)
    plane /= np.linalg.norm(plane, axis=1, keepdims=True)
    np.testing.assert_allclose(np.sum(r * plane, axis=1), 0.0, atol=1e-9)


def test_reflect_normalises_its_inputs_and_ignores_the_normals_sign(
    rng: np.random.Generator,
) -> None:
    i, n = pairs(rng, 1000)
    scale = rng.uniform(1e-3, 1e3, size=(1000, 1))
    np.testing.assert_allclose(
        envmap.reflect(scale * i, -n / scale), envmap.reflect(i, n), atol=1e-12
    )
    np.testing.assert_allclose(
        envmap.reflect([1e-30, -1e-30, 0], [0, 1e-30, 0]), [2**-0.5, 2**-0.5, 0]
    )


# ---- refraction ---------------------------------------------------------------------------


def test_refraction_obeys_snells_law(rng: np.random.Generator) -> None:
    i, n = pairs(rng, 20000)
    n1, n2 = rng.uniform(1.0, 2.5, size=20000), rng.uniform(1.0, 2.5, size=20000)
    t, tir = envmap.refract(i, n, n1 / n2)
    sin_i = np.linalg.norm(np.cross(i, n), axis=1)
    assert np.array_equal(tir, n1 * sin_i > n2), "TIR exactly where n1 sin θi > n2"
    ok = ~tir
    assert ok.sum() > 10000
    sin_t = np.linalg.norm(np.cross(t[ok], n[ok]), axis=1)
    # The issue asks for 1e-6; the float64 path holds 1e-9 (rounding is ~1e-15).
    np.testing.assert_allclose(n1[ok] * sin_i[ok], n2[ok] * sin_t, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(t[ok], axis=1), 1.0, atol=1e-12)
    assert (np.sum(t[ok] * n[ok], axis=1) < 0).all(), "t crosses to the far side"
    plane = np.cross(i[ok], n[ok])
    plane /= np.linalg.norm(plane, axis=1, keepdims=True)
    np.testing.assert_allclose(np.sum(t[ok] * plane, axis=1), 0.0, atol=1e-9)
    assert not t[tir].any(), "zero vector under TIR, as GLSL"


def test_refraction_bends_toward_the_normal_as_the_vector_form_says(
    rng: np.random.Generator,
) -> None:
    # t = η i + (η c1 − c2) n with c1 = −n·i, c2 = sqrt(1 − η²(1 − c1²)) (Heckbert's form).
    i, n = pairs(rng, 5000)
    eta = 1.0 / 1.5
    c1 = -np.sum(i * n, axis=1, keepdims=True)
    expected = eta * i + (eta * c1 - np.sqrt(1 - eta**2 * (1 - c1**2))) * n
    t, tir = envmap.refract(i, n, eta)
    assert not tir.any(), "entering a denser medium never reflects totally"
    np.testing.assert_allclose(t, expected, atol=1e-12)


def test_refract_accepts_the_normal_facing_either_way(rng: np.random.Generator) -> None:
    i, n = pairs(rng, 1000)
    t, tir = envmap.refract(i, n, 1.5)
    t2, tir2 = envmap.refract(i, -n, 1.5)
    np.testing.assert_array_equal(tir, tir2)
    np.testing.assert_allclose(t, t2, atol=1e-15)


@pytest.mark.parametrize("n1", [1.3333, 1.5, 2.417])
def test_total_internal_reflection_begins_exactly_at_the_critical_angle(n1: float) -> None:
    critical = np.arcsin(1.0 / n1)
    # 1e-9 rad moves sin²θt by ~1e-9, far above float64 rounding.
    t, tir = envmap.refract(incident_at([critical - 1e-9, critical + 1e-9]), [0, 1, 0], n1)
    assert tir.tolist() == [False, True]
    assert np.linalg.norm(t[0]) == pytest.approx(1.0, abs=1e-12)
    assert abs(t[0, 1]) < 1e-4, "just below the critical angle t grazes the surface"
    assert t[1].tolist() == [0.0, 0.0, 0.0]
    # float32: margins of 1e-3 rad, above its rounding of sin²θt (~1e-7).
    i32 = incident_at([critical - 1e-3, critical + 1e-3]).astype(np.float32)
    _, tir32 = envmap.refract(i32, np.float32([0, 1, 0]), np.float32(n1))
    assert tir32.tolist() == [False, True]


# ---- Fresnel ------------------------------------------------------------------------------


@pytest.mark.parametrize(("n1", "n2"), PAIRS)
def test_fresnel_matches_the_textbook_sine_tangent_form(n1: float, n2: float) -> None:
    theta = np.linspace(0.0, np.pi / 2, 4001)[:-1]
    expected = textbook_fresnel(theta, n1, n2)
    got = envmap.fresnel(np.cos(theta), n1, n2)
    # Both exact; rounding grows near the critical angle, where dR/dθ is unbounded.
    np.testing.assert_allclose(got, expected, atol=1e-9)


@pytest.mark.parametrize(("n1", "n2"), PAIRS)
def test_fresnel_is_r0_at_normal_incidence_and_one_at_grazing(n1: float, n2: float) -> None:
    r0 = ((n1 - n2) / (n1 + n2)) ** 2
    assert envmap.fresnel(1.0, n1, n2) == pytest.approx(r0, abs=1e-15)
    assert envmap.fresnel(0.0, n1, n2) == 1.0
    # Approaching grazing from the transmitting side, R rises monotonically to 1.
    r = envmap.fresnel(np.cos(np.linspace(1.2, np.pi / 2, 50)), n1, n2)
    assert (np.diff(r) >= -1e-15).all()
    assert r[-1] == pytest.approx(1.0, abs=1e-12)  # cos(π/2) is 6e-17 in float64


@pytest.mark.parametrize(("n1", "n2"), [(1.0, 1.5), (1.5, 1.0), (1.0, 2.417)])
def test_fresnel_at_brewsters_angle_is_half_of_rs(n1: float, n2: float) -> None:
    # Rp = 0 at tan θB = n2/n1, where θi + θt = 90°, so R = Rs/2 = cos²(2θB)/2.
    brewster = np.arctan(n2 / n1)
    assert envmap.fresnel(np.cos(brewster), n1, n2) == pytest.approx(
        0.5 * np.cos(2 * brewster) ** 2, abs=1e-14
    )


@pytest.mark.parametrize("n1", [1.3333, 1.5, 2.417])
def test_fresnel_is_continuous_at_the_critical_angle(n1: float) -> None:
    critical = np.arcsin(1.0 / n1)
    gaps = np.array([1e-2, 1e-4, 1e-6, 1e-8, 1e-10])
    r = envmap.fresnel(np.cos(critical - gaps), n1, 1.0)
    assert (np.diff(r) > 0).all()
    # 1 − R vanishes like sqrt(gap) (cos θt ~ sqrt of the distance to the critical angle).
    assert (1 - r < 30 * np.sqrt(gaps)).all(), (1 - r).tolist()
    assert envmap.fresnel(np.cos(critical + 1e-10), n1, 1.0) == 1.0


# Largest |schlick − fresnel| over θ, measured at 1e5 angles; the same for both directions.
SCHLICK_ERROR = {1.5: 0.0357, 1.3333: 0.0591, 2.417: 0.0754}


@pytest.mark.parametrize("n", sorted(SCHLICK_ERROR))
@pytest.mark.parametrize("entering", [True, False])
def test_schlick_is_within_its_known_error_of_the_exact_curve(n: float, entering: bool) -> None:
    n1, n2 = (1.0, n) if entering else (n, 1.0)
    cos_i = np.linspace(0.0, 1.0, 100001)
    worst = float(
        np.abs(envmap.schlick(cos_i, n1, n2) - textbook_fresnel(np.arccos(cos_i), n1, n2)).max()
    )
    # A 1e-3 band around the measured figure: close enough that a different formula fails.
    assert abs(worst - SCHLICK_ERROR[n]) < 1e-3, (worst, SCHLICK_ERROR[n])
    assert envmap.schlick(1.0, n1, n2) == pytest.approx(((n1 - n2) / (n1 + n2)) ** 2, abs=1e-15)
    assert envmap.schlick(0.0, n1, n2) == 1.0
    if not entering:  # 1 beyond the critical angle, as the exact curve
        beyond = np.cos(np.arcsin(1.0 / n) + 1e-6)
        assert envmap.schlick(beyond, n1, n2) == 1.0


# ---- large arrays, dtypes, broadcasting ---------------------------------------------------


def test_large_arrays_take_the_parallel_path_with_the_same_results(
    rng: np.random.Generator,
) -> None:
    i, n = pairs(rng, 100_003)  # several 16384-element chunks and a ragged tail
    r = envmap.reflect(i, n)
    np.testing.assert_allclose(r, i - 2 * np.sum(i * n, axis=1, keepdims=True) * n, atol=1e-12)
    cos_i = rng.uniform(0, 1, size=100_003)
    np.testing.assert_allclose(
        envmap.fresnel(cos_i, 1.0, 1.5), textbook_fresnel(np.arccos(cos_i), 1.0, 1.5), atol=1e-9
    )


def test_float32_in_float32_out_and_agrees_with_float64(rng: np.random.Generator) -> None:
    i, n = pairs(rng, 1000)
    i32, n32 = i.astype(np.float32), n.astype(np.float32)
    r32 = envmap.reflect(i32, n32)
    t32, _ = envmap.refract(i32, n32, np.float32(1 / 1.5))
    f32 = envmap.fresnel(np.float32([0.0, 0.5, 1.0]), 1.0, 1.5)
    assert r32.dtype == t32.dtype == f32.dtype == np.float32
    assert envmap.schlick(np.float32(0.5), 1.0, 1.5).dtype == np.float32
    # float32 has ~6e-8 relative precision; a few roundings stay below 1e-6.
    np.testing.assert_allclose(r32, envmap.reflect(i, n), atol=1e-6)
    np.testing.assert_allclose(t32, envmap.refract(i, n, 1 / 1.5)[0], atol=1e-6)
    np.testing.assert_allclose(f32, envmap.fresnel([0.0, 0.5, 1.0], 1.0, 1.5), atol=1e-6)


@pytest.mark.parametrize(
    "args",
    [
        ([[1.0, -1.0, 0.0]], [0, 1, 0]),  # lists
        (np.array([[1, -1, 0]]), np.array([0, 1, 0])),  # integers
        (np.float32([[1, -1, 0]]), np.array([0.0, 1.0, 0.0])),  # mixed float32 / float64
    ],
)
def test_anything_but_all_float32_gives_float64(args: tuple) -> None:
    assert envmap.reflect(*args).dtype == np.float64


def test_arguments_broadcast_like_numpy(rng: np.random.Generator) -> None:
    i = unit_vectors(rng, 5)[:, None, :]  # (5, 1, 3)
    i[..., 1] = -np.abs(i[..., 1]) - 0.1  # all toward the surfaces below
    n = np.tile([0.0, 1.0, 0.0], (4, 1))  # (4, 3)
    eta = rng.uniform(0.5, 1.5, size=(5, 4))
    t, tir = envmap.refract(i, n, eta)
    assert t.shape == (5, 4, 3) and tir.shape == (5, 4) and tir.dtype == np.bool_
    np.testing.assert_allclose(t[2, 3], envmap.refract(i[2, 0], n[3], eta[2, 3])[0], atol=1e-15)
    assert envmap.reflect(i, n).shape == (5, 4, 3)
    assert envmap.fresnel(rng.uniform(0, 1, (3, 1)), [1.0, 1.2, 1.5, 2.0], 1.5).shape == (3, 4)
    assert envmap.fresnel(0.5, 1.0, 1.5).shape == ()
    assert envmap.reflect([0, -1, 0], [0, 1, 0]).shape == (3,)
    assert envmap.refract(np.zeros((0, 3)), [0, 1, 0], 1.5)[0].shape == (0, 3)


# ---- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: envmap.reflect([[1, 0, 0], [0, 0, 0]], [0, 1, 0]),
            "i at index 1 is [0.0, 0.0, 0.0]",
        ),
        (lambda: envmap.reflect([1, 0, 0], [[0, 1, 0], [0, np.nan, 0]]), "n at index 1"),
        (lambda: envmap.reflect([1, 0, 0], [0, np.inf, 0]), "finite"),
        (lambda: envmap.reflect([1, 0], [0, 1, 0]), "shape (..., 3)"),
        (
            lambda: envmap.reflect(np.tile([1, 0, 0], (2, 1)), np.tile([0, 1, 0], (3, 1))),
            "broadcast",
        ),
        (lambda: envmap.reflect([1j, 0, 0], [0, 1, 0]), "real numbers"),
        (lambda: envmap.reflect("up", [0, 1, 0]), "real numbers"),
        (lambda: envmap.reflect([True, False, False], [0, 1, 0]), "got dtype bool"),
        (
            lambda: envmap.refract([1, -1, 0], [0, 1, 0], 0.0),
            "eta is 0.0; expected a finite number > 0",
        ),
        (lambda: envmap.refract([1, -1, 0], [0, 1, 0], [1.5, -1.0]), "eta at index 1 is -1.0"),
        (
            lambda: envmap.refract([1, -1, 0], [0, 1, 0], [[1.5, np.nan]]),
            "eta at index (0, 1) is nan",
        ),
        (lambda: envmap.fresnel([0.5, 1.1], 1.0, 1.5), "cos_i at index 1 is 1.1"),
        (lambda: envmap.fresnel(-0.1, 1.0, 1.5), "cos_i is -0.1"),
        (lambda: envmap.schlick(np.nan, 1.0, 1.5), "cos_i is nan"),
        (lambda: envmap.fresnel(0.5, 0.0, 1.5), "n1 is 0.0"),
        (lambda: envmap.schlick(0.5, 1.0, [1.5, -2]), "n2 at index 1 is -2.0"),
    ],
)
def test_bad_input_names_the_argument_and_the_first_offender(
    call: Callable[[], object], message: str
) -> None:
    with pytest.raises(envmap.InvalidInputError) as info:
        call()
    assert message in str(info.value)


# ---- presets ------------------------------------------------------------------------------


def test_ior_presets_are_the_reports_table() -> None:
    table = {
        "vacuum": 1.0,
        "air": 1.0003,
        "water": 1.3333,
        "glass": 1.5,
        "plastic": 1.5,
        "diamond": 2.417,
    }
    assert dict(envmap.IOR) == table and list(envmap.IOR) == list(table)
    assert envmap.IOR["glass"] == envmap.IOR.glass == 1.5
    assert envmap.IOR.diamond == 2.417 and "water" in envmap.IOR and len(envmap.IOR) == 6
    assert envmap.fresnel(1.0, envmap.IOR.air, envmap.IOR.glass) == pytest.approx(
        (0.4997 / 2.5003) ** 2
    )


def test_ior_presets_are_read_only_and_unknown_names_say_what_exists() -> None:
    with pytest.raises(AttributeError):
        envmap.IOR.glass = 2.0
    with pytest.raises(TypeError):
        envmap.IOR["glass"] = 2.0  # type: ignore[index]
    with pytest.raises(KeyError, match="diamond"):
        envmap.IOR["unobtainium"]
    with pytest.raises(AttributeError, match="diamond"):
        _ = envmap.IOR.unobtainium
    assert envmap.IOR.glass == 1.5
