"""Built-in environments against the lat-long convention restated here in numpy (docs/conventions.md):
texel (i, j) at u = (i + 0.5)/W, v = (j + 0.5)/H looks along
d = (sin 2πu sin πv, cos πv, −cos 2πu sin πv)."""

from __future__ import annotations

from collections.abc import Callable

import envmap
import numpy as np
import pytest
from envmap import environments

AXES = {
    "+x": (1, 0, 0),
    "-x": (-1, 0, 0),
    "+y": (0, 1, 0),
    "-y": (0, -1, 0),
    "+z": (0, 0, 1),
    "-z": (0, 0, -1),
}
DOCUMENTED_HUES = {
    "+x": (1, 0, 0),  # red
    "-x": (0, 1, 1),  # cyan
    "+y": (0, 1, 0),  # green
    "-y": (1, 0, 1),  # magenta
    "+z": (0, 0, 1),  # blue
    "-z": (1, 1, 0),  # yellow
}


def texel_directions(width: int) -> np.ndarray:
    h = width // 2
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(h) + 0.5) / h
    uu, vv = np.meshgrid(u, v)
    return np.stack(
        [
            np.sin(2 * np.pi * uu) * np.sin(np.pi * vv),
            np.cos(np.pi * vv),
            -np.cos(2 * np.pi * uu) * np.sin(np.pi * vv),
        ],
        axis=-1,
    )


def hue(rgb: np.ndarray) -> np.ndarray:
    """Colour scaled so its largest channel is 1 (brightness removed)."""
    return rgb / rgb.max(axis=-1, keepdims=True)


# ---- axes ---------------------------------------------------------------------------------


def test_axis_hue_table_is_documented_and_six_distinct_colours() -> None:
    table = environments.axis_hues()
    assert table == {k: tuple(float(c) for c in v) for k, v in DOCUMENTED_HUES.items()}
    assert len(set(table.values())) == 6
    table["+x"] = (0.0, 0.0, 0.0)
    assert environments.axis_hues()["+x"] == (1.0, 0.0, 0.0), "a copy, not the module's table"


@pytest.mark.parametrize("width", [64, 512])
@pytest.mark.parametrize("name", list(AXES))
def test_the_texel_at_each_axis_shows_its_hue(width: int, name: str) -> None:
    image = environments.axes(width)
    d = texel_directions(width)
    j, i = np.unravel_index(np.argmax(d @ np.array(AXES[name], dtype=float)), d.shape[:2])
    np.testing.assert_array_equal(
        hue(image[j, i]), DOCUMENTED_HUES[name], err_msg=f"{name} at {(j, i)}"
    )


def test_every_texel_has_the_hue_of_its_dominant_axis() -> None:
    width = 256
    image, d = environments.axes(width), texel_directions(width)
    a = np.abs(d)
    top2 = np.sort(a, axis=-1)[..., -2:]
    clear = top2[..., 1] - top2[..., 0] > 1e-9  # skip exact ties (none at texel centres, but safe)
    axis = np.argmax(a, axis=-1)
    sign = np.take_along_axis(d, axis[..., None], axis=-1)[..., 0] < 0
    names = np.array(list(DOCUMENTED_HUES))[2 * axis + sign]
    expected = np.array([DOCUMENTED_HUES[n] for n in names.ravel()]).reshape(image.shape)
    np.testing.assert_array_equal(hue(image)[clear], expected[clear])


def test_grid_lines_lie_every_30_degrees() -> None:
    width = 512
    image, d = environments.axes(width), texel_directions(width)
    shaded = image.max(axis=-1) < 1.0
    assert set(np.unique(image.max(axis=-1)).tolist()) == {0.25, 1.0}
    lat = np.degrees(np.arcsin(d[..., 1]))
    lon = np.degrees(np.arctan2(-d[..., 0], d[..., 2]))
    texel = 360.0 / width
    off_lat = np.abs(lat - 30 * np.round(lat / 30))
    off_lon = np.abs(lon - 30 * np.round(lon / 30)) * np.cos(np.radians(lat))
    # Lines are documented 1.5 texels wide: shaded within 0.75 texel of a line, never beyond.
    off = np.minimum(off_lat, off_lon)
    far = (off_lat > 1.0 * texel) & (off_lon > 1.0 * texel)
    assert not (shaded & ~(off < 0.76 * texel)).any(), "a shaded texel away from every 30° line"
    # Away from the poles (where only the axis meridians continue) every line texel is shaded.
    assert shaded[(off < 0.74 * texel) & (np.abs(lat) < 55)].all()
    assert not shaded[far].any()
    assert 0.03 < shaded.mean() < 0.2


# ---- sky ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "sun", [(0.45, 0.55, 0.7), (-1.0, 0.2, -0.3), (0.0, 1.0, 0.0), (0.3, 0.0, 1.0)]
)
def test_the_brightest_texel_is_the_sun_in_its_direction(sun: tuple[float, float, float]) -> None:
    width = 512
    image = environments.sky(width, sun_direction=sun)
    assert image.shape == (256, 512, 3) and image.dtype == np.float32 and np.isfinite(image).all()
    j, i = np.unravel_index(np.argmax(image.sum(axis=-1)), image.shape[:2])
    s = np.array(sun) / np.linalg.norm(sun)
    angle = np.degrees(np.arccos(np.clip(texel_directions(width)[j, i] @ s, -1, 1)))
    # The nearest texel centre is at most ~0.7 texel from any direction (a texel is 360/W deg).
    assert angle < 360.0 / width, (angle, (j, i))
    assert image[j, i].max() > 40, "HDR sun, ~50"


def test_sky_has_a_gradient_a_visible_horizon_and_a_patterned_darker_ground() -> None:
    image = environments.sky(1024, sun_direction=(0.0, 0.5, 1.0))
    d = texel_directions(1024)
    y = d[..., 1]
    away = d @ (np.array([0.0, 0.5, 1.0]) / np.sqrt(1.25)) < 0.5  # 60° or more from the sun
    luminance = image @ np.array([0.2126, 0.7152, 0.0722])
    zenith = image[(y > 0.95) & away].mean(axis=0)
    horizon_sky = image[(y > 0) & (y < 0.05) & away].mean(axis=0)
    assert zenith[2] / zenith[0] > 2 * horizon_sky[2] / horizon_sky[0], (
        "deep blue above, pale below"
    )
    just_above = luminance[(y > 0) & (y < 0.02) & away].mean()
    just_below = luminance[(y < 0) & (y > -0.02) & away].mean()
    assert just_above > 1.5 * just_below, (just_above, just_below)
    ground = luminance[y < -0.5]
    assert ground.mean() < 0.5 * luminance[(y > 0) & away].mean()
    # The checker: two clearly separated levels under the viewer.
    assert np.percentile(ground, 90) > 2 * np.percentile(ground, 10)
    assert (image > 0).all()


# ---- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize("make", [environments.axes, environments.sky])
@pytest.mark.parametrize("width", [0, 1, 3, 511, -2, 65538, 100_000, 2.5, "512", True, None])
def test_bad_widths_are_rejected(make: Callable[[int], np.ndarray], width: object) -> None:
    with pytest.raises(envmap.InvalidInputError, match="width"):
        make(width)  # type: ignore[arg-type]


def test_smallest_width_works() -> None:
    assert environments.axes(2).shape == (1, 2, 3)
    assert environments.sky(2).shape == (1, 2, 3)
    assert environments.sky(np.int64(8)).shape == (4, 8, 3)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"sun_direction": (0, 0, 0)}, "nonzero"),
        ({"sun_direction": (0, np.nan, 1)}, "finite"),
        ({"sun_direction": (0, -0.1, 1)}, "horizon"),
        ({"sun_direction": (0, 1)}, "3-vector"),
        ({"sun_intensity": 0.0}, "sun_intensity"),
        ({"sun_intensity": np.inf}, "sun_intensity"),
        ({"sun_intensity": "bright"}, "sun_intensity"),
    ],
)
def test_bad_sun_is_rejected(kwargs: dict, message: str) -> None:
    with pytest.raises(envmap.InvalidInputError, match=message):
        environments.sky(64, **kwargs)
