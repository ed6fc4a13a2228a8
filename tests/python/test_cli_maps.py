"""`envmap convert` and `envmap info`, run as subprocesses, checked with numpy and the OIIO wheel.

The input is a lat-long map whose colour *is* the direction of each texel (linear EXR, so
negative values survive), written by the OpenImageIO wheel from the formula of docs/conventions.md. Every
output texel must then hold, as its colour, the direction the convention assigns to it: for
cube faces, the OpenGL cube-map table below (written out from the specification, not taken
from envmap); for sphere maps, the GL_SPHERE_MAP formula.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import pytest

# OpenGL 4.6 core profile, table 8.19: face -> (major axis, its sign, sc, tc), sc / tc as
# (axis, sign): s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2. Face image row 0 is t = 0.
GL_CUBE_TABLE = {
    "+X": (0, +1, (2, -1), (1, -1)),
    "-X": (0, -1, (2, +1), (1, -1)),
    "+Y": (1, +1, (0, +1), (2, +1)),
    "-Y": (1, -1, (0, +1), (2, -1)),
    "+Z": (2, +1, (0, +1), (1, -1)),
    "-Z": (2, -1, (0, -1), (1, -1)),
}
FACES = ["+X", "-X", "+Y", "-Y", "+Z", "-Z"]
FILE_NAMES = dict(zip(FACES, ["posx", "negx", "posy", "negy", "posz", "negz"]))
# (column, row) of each face in the horizontal cross (docs/conventions.md) and the vertical cross
# (map_io.h; its -Z is turned 180 degrees).
CROSS = {"+Y": (1, 0), "-X": (0, 1), "+Z": (1, 1), "+X": (2, 1), "-Z": (3, 1), "-Y": (1, 2)}
VCROSS = {"+Y": (1, 0), "-X": (0, 1), "+Z": (1, 1), "+X": (2, 1), "-Y": (1, 2), "-Z": (1, 3)}


def gl_face_dirs(face: str, n: int) -> np.ndarray:
    """Unit directions of the n x n texel centres of `face` (row 0 = t = 0)."""
    major, sign, (sc_axis, sc_sign), (tc_axis, tc_sign) = GL_CUBE_TABLE[face]
    st = (np.arange(n) + 0.5) / n * 2 - 1
    sc, tc = np.meshgrid(st, st)  # sc varies along a row, tc down the rows
    d = np.zeros((n, n, 3))
    d[..., major] = sign
    d[..., sc_axis] = sc_sign * sc  # sc = sc_sign * d[sc_axis]
    d[..., tc_axis] = tc_sign * tc
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def latlong_dirs(h: int, w: int) -> np.ndarray:
    """d = (sin 2πu sin πv, cos πv, -cos 2πu sin πv) at texel centres (docs/conventions.md)."""
    uu, vv = np.meshgrid((np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h)
    s = np.sin(np.pi * vv)
    return np.stack(
        [np.sin(2 * np.pi * uu) * s, np.cos(np.pi * vv), -np.cos(2 * np.pi * uu) * s], -1
    )


def wheel_write(path: Path, pixels: np.ndarray) -> None:
    pixels = np.ascontiguousarray(pixels, dtype=np.float32)
    out = oiio.ImageOutput.create(str(path))
    assert out is not None, oiio.geterror()
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], "float")
    assert out.open(str(path), spec) and out.write_image(pixels), out.geterror()
    out.close()


def wheel_read(path: Path) -> np.ndarray:
    inp = oiio.ImageInput.open(str(path))
    assert inp is not None, oiio.geterror()
    spec = inp.spec()
    pixels = np.asarray(inp.read_image("float")).reshape(spec.height, spec.width, spec.nchannels)
    inp.close()
    return pixels


def run(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "envmap", *map(str, args)],
        capture_output=True,
        text=True,
        check=False,
        env=os.environ.copy(),
        timeout=120,
    )


def angle_error(colour: np.ndarray, want: np.ndarray) -> np.ndarray:
    """Angle in radians between each colour (read as a vector) and the wanted unit direction."""
    c = colour / np.linalg.norm(colour, axis=-1, keepdims=True)
    return np.arccos(np.clip(np.sum(c * want, axis=-1), -1, 1))


# Source 256 x 128: texels 1.4 degrees apart. An output texel holds the filtered average of
# the direction field over its footprint, which points along its centre direction up to the
# curvature of the field across the footprint and bilinear interpolation between source
# texels (both second order in the texel angle, ~2e-4 rad here); 3e-3 rad (0.17 degree,
# an eighth of a source texel) leaves margin and still catches any half-texel offset
# (0.012 rad), flip or swapped face (> 1 rad).
TOLERANCE = 3e-3


@pytest.fixture
def direction_map(tmp_path: Path) -> Path:
    path = tmp_path / "directions.exr"
    wheel_write(path, latlong_dirs(128, 256))
    return path


def completed(proc: subprocess.CompletedProcess[str]) -> subprocess.CompletedProcess[str]:
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    return proc


@pytest.mark.parametrize("layout", ["cross", "vcross", "strip", "faces"])
def test_convert_to_cube_puts_every_texel_where_the_opengl_table_says(
    tmp_path: Path, direction_map: Path, layout: str
) -> None:
    n = 16
    out = tmp_path / ("cube_{face}.exr" if layout == "faces" else f"cube_{layout}.exr")
    completed(run("convert", direction_map, out, "--to", "cube", "--size", n, "--layout", layout))
    for k, face in enumerate(FACES):
        if layout == "faces":
            pixels = wheel_read(tmp_path / f"cube_{FILE_NAMES[face]}.exr")
        else:
            image = wheel_read(out)
            if layout == "strip":
                assert image.shape[:2] == (n, 6 * n)
                pixels = image[:, k * n : (k + 1) * n]
            else:
                cells = CROSS if layout == "cross" else VCROSS
                assert image.shape[:2] == ((3 * n, 4 * n) if layout == "cross" else (4 * n, 3 * n))
                col, row = cells[face]
                pixels = image[row * n : (row + 1) * n, col * n : (col + 1) * n]
                if layout == "vcross" and face == "-Z":
                    pixels = pixels[::-1, ::-1]
        error = angle_error(pixels, gl_face_dirs(face, n))
        assert error.max() < TOLERANCE, (
            layout,
            face,
            error.max(),
            np.unravel_index(error.argmax(), error.shape),
        )


def test_cube_back_to_latlong_and_mirrored_faces(tmp_path: Path, direction_map: Path) -> None:
    cross = tmp_path / "cross.exr"
    completed(run("convert", direction_map, cross, "--to", "cube", "--size", 32))
    back = tmp_path / "back.exr"
    completed(run("convert", cross, back, "--to", "latlong", "--size", 128))
    image = wheel_read(back)
    assert image.shape == (64, 128, 3)
    error = angle_error(image, latlong_dirs(64, 128))
    # Two conversions: 2 x TOLERANCE, except around the cube's eight corners, where three faces
    # meet and a bilinear footprint has only three texels, so seamless filtering is approximate
    # there (measured 0.0088 rad); a fifth of a cube texel (2/32 rad) bounds every texel.
    assert np.mean(error > 2 * TOLERANCE) < 0.05, np.mean(error > 2 * TOLERANCE)
    assert error.max() < 0.2 * 2 / 32, error.max()
    # Faces authored the other way (each mirrored left-right) read back right with --mirror.
    n = 32
    mirrored = wheel_read(cross).copy()
    for col, row in CROSS.values():
        cell = mirrored[row * n : (row + 1) * n, col * n : (col + 1) * n]
        cell[:] = cell[:, ::-1].copy()
    wheel_write(tmp_path / "mirrored.exr", mirrored)
    fixed = tmp_path / "fixed.exr"
    completed(
        run(
            "convert",
            tmp_path / "mirrored.exr",
            fixed,
            "--to",
            "latlong",
            "--size",
            128,
            "--mirror",
        )
    )
    np.testing.assert_allclose(wheel_read(fixed), image, atol=1e-6)  # as if never mirrored
    completed(run("convert", tmp_path / "mirrored.exr", fixed, "--to", "latlong", "--size", 128))
    assert angle_error(wheel_read(fixed), latlong_dirs(64, 128)).max() > 0.5  # really mirrored


def test_convert_to_sphere_map_follows_gl_sphere_map(tmp_path: Path, direction_map: Path) -> None:
    size = 64
    out = tmp_path / "sphere.exr"
    completed(run("convert", direction_map, out, "--to", "sphere", "--size", size))
    image = wheel_read(out)
    assert image.shape == (size, size, 3)
    # Texel (i, j): s = (i + 0.5) / S, t = 1 - (j + 0.5) / S (t = 1 on the top row). The mirror
    # ball's normal n = (x, y, sqrt(1 - x² - y²)) with (x, y) = 2 (s, t) - 1 reflects the eye ray
    # (0, 0, -1) into r = (2 x n_z, 2 y n_z, 2 n_z² - 1), the inverse of s = r_x / m + 1/2.
    c = (np.arange(size) + 0.5) / size * 2 - 1
    x, y = np.meshgrid(c, -c)
    inside = x**2 + y**2 < 0.8**2  # the rim squeezes half the sphere into a thin ring
    nz = np.sqrt(np.clip(1 - x**2 - y**2, 0, 1))
    r = np.stack([2 * x * nz, 2 * y * nz, 2 * nz**2 - 1], -1)
    error = angle_error(image[inside], r[inside])
    assert error.max() < 2 * TOLERANCE, error.max()


def test_info_reports_shape_layout_and_statistics(tmp_path: Path) -> None:
    rng = np.random.default_rng(5)
    image = rng.uniform(-1, 4, size=(16, 32, 3)).astype(np.float32)
    image[3, 4, 1] = np.nan
    image[5, 6, 1] = np.inf
    image[7, 8, 2] = -np.inf
    path = tmp_path / "stats.exr"
    wheel_write(path, image)
    proc = completed(run("info", path))
    lines = proc.stdout.splitlines()
    assert "32 x 16" in proc.stdout and "3 (R, G, B)" in proc.stdout
    assert any(line.startswith("layout") and "latlong" in line for line in lines), proc.stdout
    rows = {
        line.split()[0]: line.split()[1:]
        for line in lines
        if line.split()[:1] in (["R"], ["G"], ["B"])
    }
    for c, name in enumerate("RGB"):
        values = image[..., c]
        finite = values[np.isfinite(values)]
        lo, hi, mean, nans, infs = rows[name]
        np.testing.assert_allclose(
            [float(lo), float(hi), float(mean)],
            [finite.min(), finite.max(), finite.mean()],
            rtol=1e-5,
        )
        assert (int(nans), int(infs)) == (int(np.isnan(values).sum()), int(np.isinf(values).sum()))
    wheel_write(tmp_path / "odd.exr", np.zeros((10, 17, 1)))
    assert "layout    none" in completed(run("info", tmp_path / "odd.exr")).stdout


def assert_one_line_error(proc: subprocess.CompletedProcess[str], *needles: str) -> None:
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("envmap: error: "), proc.stderr
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])


def test_bad_input_gives_one_line_and_status_2(tmp_path: Path, direction_map: Path) -> None:
    missing = tmp_path / "missing.exr"
    assert_one_line_error(
        run("convert", missing, tmp_path / "o.exr", "--to", "cube", "--size", 8), str(missing)
    )
    assert_one_line_error(run("info", missing), str(missing))
    wheel_write(tmp_path / "odd.exr", np.zeros((10, 17, 3)))
    assert_one_line_error(
        run("convert", tmp_path / "odd.exr", tmp_path / "o.exr", "--to", "cube", "--size", 8),
        "odd.exr",
        "2:1",
    )
    (tmp_path / "corrupt.exr").write_bytes(b"\x76\x2f\x31\x01" + b"\0" * 40)
    assert_one_line_error(run("info", tmp_path / "corrupt.exr"), "corrupt.exr")
    out = tmp_path / "nowhere" / "o.exr"
    assert_one_line_error(
        run("convert", direction_map, out, "--to", "cube", "--size", 8), "nowhere"
    )
    assert_one_line_error(
        run("convert", direction_map, tmp_path / "o.gif", "--to", "cube", "--size", 8),
        "o.gif",
        ".exr",
    )
    assert_one_line_error(
        run(
            "convert",
            direction_map,
            tmp_path / "o.exr",
            "--to",
            "latlong",
            "--size",
            8,
            "--layout",
            "strip",
        ),
        "--layout",
    )
    assert_one_line_error(
        run("convert", direction_map, tmp_path / "o.exr", "--to", "latlong", "--size", 9),
        "--size 9",
    )
    proc = run("convert", direction_map, tmp_path / "o.exr", "--to", "cube", "--size", 0)
    assert proc.returncode == 2 and "--size" in proc.stderr and "Traceback" not in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "corrupt.exr",
        "directions.exr",
        "odd.exr",
    ]


def test_convert_writes_py360convert_dice_and_mirrored_output(
    tmp_path: Path, direction_map: Path
) -> None:
    n = 16
    dice = tmp_path / "dice.exr"
    completed(
        run(
            "convert",
            direction_map,
            dice,
            "--to",
            "cube",
            "--size",
            n,
            "--convention",
            "py360convert",
        )
    )
    image = wheel_read(dice)
    # py360convert's dice: +X left of +Z, faces mirrored (seen from inside).
    want = gl_face_dirs("+X", n)[:, ::-1]
    assert angle_error(image[n : 2 * n, 0:n], want).max() < 0.1
    mirrored = tmp_path / "mirrored.exr"
    completed(
        run("convert", direction_map, mirrored, "--to", "cube", "--size", n, "--mirror-output")
    )
    col, row = CROSS["+X"]
    cell = wheel_read(mirrored)[row * n : (row + 1) * n, col * n : (col + 1) * n]
    assert angle_error(cell, want).max() < 0.1
    # --mirror still means IN: reading the mirrored cross back with it gives the OpenGL faces.
    back = tmp_path / "back.exr"
    completed(run("convert", mirrored, back, "--to", "cube", "--size", n, "--mirror"))
    cell = wheel_read(back)[row * n : (row + 1) * n, col * n : (col + 1) * n]
    assert angle_error(cell, gl_face_dirs("+X", n)).max() < 0.1
