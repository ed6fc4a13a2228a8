"""The direction <-> (u, v) conventions, held against independent statements of them.

The cube-map table is the OpenGL specification's (OpenGL 4.6 core, section 8.13, table 8.19
"Selection of cube map images"), written out below as data; the lat-long and sphere-map
formulas are docs/conventions.md's, written in numpy.
"""

from __future__ import annotations

import envmap
import numpy as np
import pytest
from helpers import latlong_dir, latlong_uv, unit_vectors

# face: (major axis, its sign, sc as (axis, sign), tc as (axis, sign)); axes 0 = x, 1 = y, 2 = z.
GL_CUBE_TABLE = {
    0: (0, +1, (2, -1), (1, -1)),  # +X: sc = -z, tc = -y
    1: (0, -1, (2, +1), (1, -1)),  # -X: sc = +z, tc = -y
    2: (1, +1, (0, +1), (2, +1)),  # +Y: sc = +x, tc = +z
    3: (1, -1, (0, +1), (2, -1)),  # -Y: sc = +x, tc = -z
    4: (2, +1, (0, +1), (1, -1)),  # +Z: sc = +x, tc = -y
    5: (2, -1, (0, -1), (1, -1)),  # -Z: sc = -x, tc = -y
}


def gl_face_st(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The table applied to directions whose major axis is unique."""
    axis = np.argmax(np.abs(d), axis=-1)
    sign = np.where(np.take_along_axis(d, axis[..., None], -1)[..., 0] < 0, -1, 1)
    face = np.empty(d.shape[:-1], dtype=np.int64)
    st = np.empty((*d.shape[:-1], 2))
    for f, (ma, ma_sign, (sa, ss), (ta, ts)) in GL_CUBE_TABLE.items():
        sel = (axis == ma) & (sign == ma_sign)
        m = np.abs(d[sel, ma])
        face[sel] = f
        st[sel, 0] = (ss * d[sel, sa] / m + 1) / 2
        st[sel, 1] = (ts * d[sel, ta] / m + 1) / 2
    return face, st


def gl_dir(face: int, st: np.ndarray) -> np.ndarray:
    """The inverse of the table: the cube point at (s, t) of `face`, normalised."""
    ma, ma_sign, (sa, ss), (ta, ts) = GL_CUBE_TABLE[face]
    d = np.zeros((*st.shape[:-1], 3))
    d[..., ma] = ma_sign
    d[..., sa] = ss * (2 * st[..., 0] - 1)
    d[..., ta] = ts * (2 * st[..., 1] - 1)
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def np_spheremap_st(r: np.ndarray) -> np.ndarray:
    r = r / np.linalg.norm(r, axis=-1, keepdims=True)
    m = 2 * np.sqrt(r[..., 0] ** 2 + r[..., 1] ** 2 + (r[..., 2] + 1) ** 2)
    return np.stack([r[..., 0] / m + 0.5, r[..., 1] / m + 0.5], -1)


# ---- cube ----


def test_cube_faces_follow_the_opengl_table(rng: np.random.Generator) -> None:
    d = unit_vectors(rng, 20000)
    face, st = envmap.cube_face_uv(d)
    gl_face, gl_st = gl_face_st(d)
    np.testing.assert_array_equal(face, gl_face)
    np.testing.assert_allclose(st, gl_st, rtol=0, atol=1e-15)
    for f in range(6):
        sel = face == f
        np.testing.assert_allclose(envmap.cube_dir(f, st[sel]), gl_dir(f, st[sel]), atol=1e-15)


def test_cube_face_centres_and_corners_of_face_images() -> None:
    # +Z: s grows with +x, t grows with -y (row 0 at the top is y = +1).
    face, st = envmap.cube_face_uv(
        np.array([[0.0, 0.0, 1.0], [1.0, 1.0, 1.0 + 1e-9], [-0.5, -0.5, 1.0]])
    )
    np.testing.assert_array_equal(face, [4, 4, 4])
    np.testing.assert_allclose(st, [[0.5, 0.5], [1.0, 0.0], [0.25, 0.75]], atol=1e-8)
    for f, (ma, sign, _, _) in GL_CUBE_TABLE.items():
        axis = np.zeros(3)
        axis[ma] = sign
        fc, sc = envmap.cube_face_uv(axis)
        assert int(fc) == f
        np.testing.assert_array_equal(sc, [0.5, 0.5])


@pytest.mark.parametrize("dtype, tol", [(np.float64, 1e-12), (np.float32, 1e-6)])
def test_cube_round_trip(rng: np.random.Generator, dtype: type, tol: float) -> None:
    d = unit_vectors(rng, 10000).astype(dtype)
    face, st = envmap.cube_face_uv(d)
    assert st.dtype == dtype and face.dtype == np.int32
    back = envmap.cube_dir(face, st)
    assert back.dtype == dtype
    np.testing.assert_allclose(back, d, atol=tol, rtol=0)


def test_cube_axis_ties_break_z_before_y_before_x() -> None:
    for sx in (1, -1):
        for sy in (1, -1):
            for sz in (1, -1):
                cases = {
                    (0.5 * sx, sy, sz): 4 if sz > 0 else 5,  # |y| == |z| -> Z
                    (sx, 0.5 * sy, sz): 4 if sz > 0 else 5,  # |x| == |z| -> Z
                    (sx, sy, 0.5 * sz): 2 if sy > 0 else 3,  # |x| == |y| -> Y
                    (sx, sy, sz): 4 if sz > 0 else 5,  # all equal (a corner) -> Z
                }
                for d, expected in cases.items():
                    face, _ = envmap.cube_face_uv(np.array(d, dtype=float))
                    assert int(face) == expected, (d, int(face), expected)


def test_directions_on_edges_and_corners_land_on_the_face_border() -> None:
    # On an edge the chosen face (by the tie rule) reads s or t exactly 0 or 1.
    d = np.array(
        [[1.0, 0.25, 1.0], [-1.0, 0.0, -1.0], [0.3, 1.0, 1.0], [1.0, -1.0, 0.2], [1.0, 1.0, 1.0]]
    )
    face, st = envmap.cube_face_uv(d)
    np.testing.assert_array_equal(face, [4, 5, 4, 3, 4])
    np.testing.assert_array_equal(
        st, [[1.0, 0.375], [1.0, 0.5], [0.65, 0.0], [1.0, 0.4], [1.0, 0.0]]
    )
    # Seen from the neighbouring face (the table's inverse), the same points sit on its border.
    for f, st_n, k in [
        (0, [0.0, 0.375], 0),
        (1, [0.0, 0.5], 1),
        (2, [0.65, 1.0], 2),
        (0, [0.4, 1.0], 3),
    ]:
        np.testing.assert_allclose(
            gl_dir(f, np.array(st_n)), d[k] / np.linalg.norm(d[k]), atol=1e-15
        )


# ---- lat-long ----


def test_latlong_matches_the_formula(rng: np.random.Generator) -> None:
    d = unit_vectors(rng, 20000)
    uv = envmap.latlong_uv(d)
    away = np.abs(d[:, 1]) < 0.999  # acos loses digits near the poles; atan2 does not
    np.testing.assert_allclose(uv[away], latlong_uv(d[away]), atol=1e-13, rtol=0)
    np.testing.assert_allclose(uv, latlong_uv(d), atol=1e-7, rtol=0)
    uv2 = rng.uniform(0, 1, size=(5000, 2))
    np.testing.assert_allclose(envmap.latlong_dir(uv2), latlong_dir(uv2), atol=1e-15)


def test_latlong_landmarks() -> None:
    d = np.array(
        [[0, 0, 1], [1, 0, 0], [-1, 0, 0], [0, 0, -1], [0, 1, 0], [0, -1, 0]], dtype=np.float64
    )
    uv = envmap.latlong_uv(d)
    np.testing.assert_allclose(
        uv[:4], [[0.5, 0.5], [0.25, 0.5], [0.75, 0.5], [0.0, 0.5]], atol=1e-15
    )
    np.testing.assert_allclose(uv[4:, 1], [0.0, 1.0], atol=1e-15)  # top row +y, bottom -y
    # -z sits on both the left and the right edge: u wraps to 0.
    for x in (-1e-18, 0.0, -0.0, 1e-18):
        assert envmap.latlong_uv(np.array([x, 0.0, -1.0]))[0] < 1e-12


@pytest.mark.parametrize("dtype, tol", [(np.float64, 1e-12), (np.float32, 1e-6)])
def test_latlong_round_trip(rng: np.random.Generator, dtype: type, tol: float) -> None:
    d = unit_vectors(rng, 10000).astype(dtype)
    uv = envmap.latlong_uv(d)
    assert uv.dtype == dtype
    assert (uv[:, 0] >= 0).all() and (uv[:, 0] < 1).all()
    np.testing.assert_allclose(envmap.latlong_dir(uv), d, atol=tol, rtol=0)


def test_latlong_poles_are_exact() -> None:
    for y in (1.0, -1.0):
        for eps in (0.0, 1e-300, 1e-12):
            uv = envmap.latlong_uv(np.array([eps, y, 0.0]))
            assert uv[1] == pytest.approx(0.0 if y > 0 else 1.0, abs=1e-11)
    np.testing.assert_allclose(
        envmap.latlong_dir(np.array([[0.3, 0.0], [0.8, 1.0]])), [[0, 1, 0], [0, -1, 0]], atol=1e-15
    )


def test_latlong_texel_centres_and_top_row() -> None:
    # A map whose texels hold their own (i, j): a nearest read at the formula's texel-centre
    # direction returns that texel, and the top row is +y.
    w, h = 16, 8
    j, i = np.mgrid[0:h, 0:w]
    image = np.stack([i, j, np.zeros_like(i)], -1).astype(np.float32)
    m = envmap.LatLongMap(image)
    uv = np.stack([(i + 0.5) / w, (j + 0.5) / h], -1)
    np.testing.assert_array_equal(m.sample(latlong_dir(uv), "nearest"), image)
    assert m.sample(np.array([0.0, 1.0, 0.0]), "nearest")[1] == 0  # row 0
    assert m.sample(np.array([0.0, 0.0, 1.0]), "nearest")[0] in (7, 8)  # the centre column is +z


# ---- sphere map ----


def test_spheremap_matches_the_formula(rng: np.random.Generator) -> None:
    r = unit_vectors(rng, 20000)
    r = r[r[:, 2] > -0.999]
    np.testing.assert_allclose(envmap.spheremap_uv(r), np_spheremap_st(r), atol=1e-14)
    # The report's form: coordinates in [-1, 1] are r.xy / sqrt(2 (r.z + 1)).
    st = envmap.spheremap_uv(r)
    np.testing.assert_allclose(2 * st - 1, r[:, :2] / np.sqrt(2 * (r[:, 2:] + 1)), atol=1e-12)


def test_spheremap_centre_and_rim() -> None:
    np.testing.assert_array_equal(envmap.spheremap_uv(np.array([0.0, 0.0, 1.0])), [0.5, 0.5])
    for a in (1e-3, 1e-6):
        st = envmap.spheremap_uv(np.array([[np.sin(a), 0, -np.cos(a)], [0, np.sin(a), -np.cos(a)]]))
        np.testing.assert_allclose(st, [[1.0, 0.5], [0.5, 1.0]], atol=1e-6)
    # The rim and everything outside it is the single direction -z.
    st = np.array([[1.0, 0.5], [0.5, 0.0], [0.95, 0.95], [2.0, -1.0]])
    np.testing.assert_allclose(
        envmap.spheremap_dir(st), np.tile([0.0, 0.0, -1.0], (4, 1)), atol=1e-15
    )
    np.testing.assert_allclose(envmap.spheremap_dir(np.array([0.5, 0.5])), [0, 0, 1], atol=1e-15)


@pytest.mark.parametrize("dtype, tol", [(np.float64, 1e-12), (np.float32, 1e-6)])
def test_spheremap_round_trip(rng: np.random.Generator, dtype: type, tol: float) -> None:
    r = unit_vectors(rng, 10000)
    r = r[r[:, 2] > -0.9].astype(dtype)  # the map is singular at -z
    st = envmap.spheremap_uv(r)
    assert st.dtype == dtype
    back = envmap.spheremap_dir(st)
    np.testing.assert_allclose(back, r, atol=tol * 10 if dtype == np.float32 else tol, rtol=0)


def test_spheremap_is_stored_like_a_photograph() -> None:
    # t = 1 is the TOP row: a map whose top half is 1 shows it for directions reflected upwards.
    s = 32
    image = np.zeros((s, s, 1), np.float32)
    image[: s // 2] = 1.0
    m = envmap.SphereMap(image)
    assert m.sample(np.array([0.0, 1.0, 0.0]))[0] == 1.0
    assert m.sample(np.array([0.0, -1.0, 0.0]))[0] == 0.0
    # Texel (i, j) is at s = (i + 0.5)/S, t = 1 - (j + 0.5)/S.
    j, i = np.mgrid[0:s, 0:s]
    st = np.stack([(i + 0.5) / s, 1 - (j + 0.5) / s], -1)
    inside = np.sum((2 * st - 1) ** 2, -1) < 0.95
    coded = np.stack([i, j], -1).astype(np.float32)
    m2 = envmap.SphereMap(coded)
    np.testing.assert_array_equal(
        m2.sample(envmap.spheremap_dir(st[inside]), "nearest"), coded[inside]
    )


def test_spheremap_view_is_eye_from_world() -> None:
    # Viewer looking down world +x (eye -z = world +x): the centre texel shows world -x.
    view = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # rows: eye axes in world
    np.testing.assert_allclose(view @ np.array([1.0, 0, 0]), [0, 0, -1])
    image = np.zeros((8, 8, 1), np.float32)
    image[3:5, 3:5] = 1.0
    m = envmap.SphereMap(image, view=view)
    assert m.sample(np.array([-1.0, 0.0, 0.0]))[0] == 1.0
    assert m.sample(np.array([0.0, 0.0, 1.0]))[0] == 0.0
    np.testing.assert_allclose(m.view, view)


# ---- input checking ----


@pytest.mark.parametrize(
    "call, needle",
    [
        (lambda: envmap.latlong_uv(np.zeros((2, 3))), "d"),
        (lambda: envmap.latlong_uv(np.array([[np.nan, 0, 1]])), "d"),
        (lambda: envmap.latlong_uv(np.ones((4, 2))), "(..., 3)"),
        (lambda: envmap.latlong_uv(np.ones((4, 3), dtype=np.int32)), "dtype"),
        (lambda: envmap.latlong_dir(np.array([np.inf, 0.5])), "uv"),
        (lambda: envmap.cube_face_uv(np.array([0.0, 0.0, 0.0])), "d"),
        (lambda: envmap.cube_dir(7, np.array([0.5, 0.5])), "face"),
        (lambda: envmap.cube_dir(1.5, np.array([0.5, 0.5])), "face"),
        (lambda: envmap.cube_dir(np.array([0, 1]), np.ones((3, 2))), "face"),
        (lambda: envmap.spheremap_uv(np.ones((3, 4))), "r"),
        (lambda: envmap.spheremap_dir(np.array([[np.nan, 0.5]])), "st"),
    ],
)
def test_bad_input_names_the_argument(call: object, needle: str) -> None:
    with pytest.raises(envmap.InvalidInputError) as info:
        call()  # type: ignore[operator]
    assert needle in str(info.value)


def test_shapes_broadcast_and_dtypes_are_kept() -> None:
    d = np.ones((2, 5, 3), np.float32)
    assert envmap.latlong_uv(d).shape == (2, 5, 2)
    assert envmap.latlong_uv(d).dtype == np.float32
    face, st = envmap.cube_face_uv(d)
    assert face.shape == (2, 5) and st.shape == (2, 5, 2)
    assert envmap.cube_dir(face, st).shape == (2, 5, 3)
    assert envmap.spheremap_dir(np.full((4, 2), 0.5)).dtype == np.float64
    assert envmap.latlong_uv([0, 0, 1]).dtype == np.float64  # Python numbers -> float64
