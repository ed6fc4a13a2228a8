"""envmap.compare's bookkeeping: arrays, stats recomputed in numpy, files read back with the
OpenImageIO wheel and json, the figure, and the `envmap compare` command line."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap.plot import ERROR_RANGE, LABEL_COLORS
from helpers import wheel_read

W, H = 96, 72

SCENE = {
    "camera": {"eye": [0.3, 1.0, 6.0], "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0],
               "fov_y": 45.0, "width": W, "height": H},
    "environment": {"builtin": "sky", "width": 128, "layout": "latlong"},
    "objects": [
        {"type": "sphere", "center": [-1.6, 0.0, 0.0], "radius": 0.75, "material": {"type": "mirror"}},
        {"type": "sphere", "center": [0.0, 0.0, 0.0], "radius": 0.75, "material": {"type": "mirror"}},
        {"type": "sphere", "center": [1.6, 0.0, 0.0], "radius": 0.75,
         "material": {"type": "glass", "ior": 1.5}},
    ],
}  # fmt: skip


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("compare") / "three_spheres.json"
    path.write_text(json.dumps(SCENE))
    return path


@pytest.fixture(scope="module")
def result(scene_file: Path) -> envmap.Comparison:
    scene, camera, _ = envmap.scene_io.load_scene(scene_file)
    return envmap.compare(scene, camera, filter="bilinear", spp=2)


def test_label_enum_matches_the_core() -> None:
    assert [label.name.lower() for label in envmap.Label] == list(envmap.probe.LABELS)
    assert [int(label) for label in envmap.Label] == list(range(11))
    assert envmap.Label.TIR.bit == 64


def test_arrays_and_error_recomputed(result: envmap.Comparison) -> None:
    assert result.envmap.shape == result.raytrace.shape == (H, W, 3)
    assert result.envmap.dtype == result.raytrace.dtype == np.float32
    assert result.error.shape == result.labels.shape == result.flags.shape == (H, W)
    assert result.labels.dtype == np.uint8 and result.flags.dtype == np.uint32
    # float32 arithmetic in the core against float64 here: a few ulps of values <= ~10.
    want = np.abs(result.envmap.astype(np.float64) - result.raytrace).mean(axis=-1)
    assert np.abs(result.error - want).max() <= 1e-6
    present = set(np.unique(result.labels).tolist())
    assert {0, 1, 3, 5} <= present, f"the scene should show AGREE, INTER, REFRACTION: {present}"
    # The label's own event is among the flags; BACKGROUND pixels have none. (AGREE pixels of
    # the glass sphere may carry the events of its weaker branch; mirrors do not split, so
    # their AGREE pixels carry none.)
    for code in present - {0, 1}:
        assert np.all(result.flags[result.labels == code] & (1 << code)), envmap.Label(code).name
    assert np.all(result.flags[result.labels == 0] == 0)
    mirrors = np.zeros((H, W), bool)
    mirrors[:, : W // 2 - 8] = True  # the left two spheres (the glass one is right of centre)
    assert np.all(result.flags[mirrors & (result.labels == 1)] == 0)
    assert np.all(result.flags < 256) and not np.any(result.flags & 0b11)


def test_stats_are_consistent_with_the_arrays(result: envmap.Comparison) -> None:
    stats = result.stats
    assert list(stats) == [label.name for label in envmap.Label]
    objects = int(np.count_nonzero(result.labels))
    assert result.object_pixels == objects > 0
    assert sum(s["pixels"] for s in stats.values()) == W * H
    assert sum(s["pixels"] for name, s in stats.items() if name != "BACKGROUND") == objects
    assert stats["BACKGROUND"]["fraction"] == 0.0
    assert sum(s["fraction"] for s in stats.values()) == pytest.approx(1.0, abs=1e-12)
    for label in envmap.Label:
        s, mask = stats[label.name], result.labels == label
        assert s["pixels"] == mask.sum(), label.name
        errors = result.error[mask].astype(np.float64)
        mean, top = (errors.mean(), errors.max()) if mask.any() else (0.0, 0.0)
        # Both sum float32 errors in float64; only the order of summation may differ.
        assert s["mean_error"] == pytest.approx(mean, rel=1e-12, abs=1e-15), label.name
        assert s["max_error"] == top, label.name
        if label != envmap.Label.BACKGROUND:
            assert s["fraction"] == pytest.approx(mask.sum() / objects, rel=1e-12), label.name


def test_deterministic_across_threads(scene_file: Path) -> None:
    scene, camera, _ = envmap.scene_io.load_scene(scene_file)
    a = envmap.compare(scene, camera, threads=1)
    b = envmap.compare(scene, camera, threads=2)
    for name in ("envmap", "raytrace", "error", "labels", "flags"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.stats == b.stats


def test_progress_rises_to_one(scene_file: Path) -> None:
    scene, camera, _ = envmap.scene_io.load_scene(scene_file)
    seen: list[float] = []
    envmap.compare(scene, camera, progress=seen.append)
    assert seen and seen[-1] == 1.0 and seen == sorted(seen), seen


def test_progress_exception_cancels(scene_file: Path) -> None:
    scene, _, _ = envmap.scene_io.load_scene(scene_file)
    camera = envmap.Camera.look_at((0.3, 1.0, 6.0), (0, 0, 0), (0, 1, 0), 45.0, 1024, 1024)

    def stop(fraction: float) -> None:
        raise RuntimeError(f"stop at {fraction}")

    with pytest.raises(RuntimeError, match="stop at"):
        envmap.compare(scene, camera, spp=16, progress=stop)


def test_save_writes_every_file(result: envmap.Comparison, tmp_path: Path) -> None:
    folder = tmp_path / "out" / "nested"
    paths = result.save(folder, title="three spheres")
    names = ["envmap.exr", "raytrace.exr", "envmap.png", "raytrace.png", "error.png",
             "flip.png", "labels.png", "stats.json", "report.png", "report.html"]  # fmt: skip
    assert [p.name for p in paths] == names and all(p.is_file() for p in paths)
    assert sorted(os.listdir(folder)) == sorted(names), "no temporary files left behind"
    assert np.array_equal(wheel_read(folder / "envmap.exr"), result.envmap)
    assert np.array_equal(wheel_read(folder / "raytrace.exr"), result.raytrace)
    # PNG renders: 8-bit sRGB of the clipped linear values, within 8-bit rounding.
    png = wheel_read(folder / "raytrace.png", "uint8").astype(np.float64) / 255
    x = np.clip(result.raytrace.astype(np.float64), 0, 1)
    srgb = np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)
    assert np.abs(png - srgb).max() <= 0.5 / 255 + 1e-6
    # Labels: exactly the documented colours.
    labels = wheel_read(folder / "labels.png", "uint8")
    assert np.array_equal(labels, np.asarray(LABEL_COLORS, np.uint8)[result.labels])
    # Error: matplotlib's inferno at log10 position between ERROR_RANGE, within 8-bit rounding.
    from matplotlib import colormaps

    lo, hi = np.log10(ERROR_RANGE)
    with np.errstate(divide="ignore"):
        position = np.clip((np.log10(result.error.astype(np.float64)) - lo) / (hi - lo), 0, 1)
    want = np.round(colormaps["inferno"](position)[..., :3] * 255)
    heat = wheel_read(folder / "error.png", "uint8").astype(np.float64)
    assert np.abs(heat - want).max() <= 1
    # FLIP: matplotlib's magma, linear from 0 to 1.
    want = np.round(
        colormaps["magma"](np.clip(result.flip.astype(np.float64), 0, 1))[..., :3] * 255
    )
    flip = wheel_read(folder / "flip.png", "uint8").astype(np.float64)
    assert np.abs(flip - want).max() <= 1
    stats = json.loads((folder / "stats.json").read_text())
    assert stats["stats"] == result.stats and stats["object_pixels"] == result.object_pixels
    assert stats["labels"] == {label.name: int(label) for label in envmap.Label}
    report = wheel_read(folder / "report.png", "uint8")
    assert report.shape[0] > 400 and report.shape[1] > 600 and report.std() > 10


def test_save_into_an_unwritable_place_raises_and_leaves_nothing(
    result: envmap.Comparison, tmp_path: Path
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(envmap.EnvmapIOError, match="file"):
        result.save(blocker / "out")
    assert blocker.read_text() == "not a folder" and not (blocker.parent / "out").exists()


def test_figure_has_the_panels(result: envmap.Comparison) -> None:
    figure = result.figure(title="t")
    titles = [ax.get_title() for ax in figure.axes]
    assert any("envmap" in t for t in titles) and any("raytrace" in t for t in titles)
    assert any("error" in t for t in titles) and any("label" in t for t in titles)
    assert any(ax.get_legend() is not None for ax in figure.axes)
    assert any(ax.tables for ax in figure.axes)


def test_bad_arguments_raise(scene_file: Path) -> None:
    scene, camera, _ = envmap.scene_io.load_scene(scene_file)
    for kwargs, needle in (
        ({"filter": "cubic"}, "cubic"),
        ({"max_depth": 0}, "max_depth"),
        ({"spp": 0}, "spp"),
        ({"probe": "room"}, "probe"),
        ({"spp": 1.5}, "spp"),
    ):
        with pytest.raises(envmap.InvalidInputError, match=needle):
            envmap.compare(scene, camera, **kwargs)
    with pytest.raises(envmap.InvalidInputError, match="scene"):
        envmap.compare("scene.json", camera)
    with pytest.raises(envmap.InvalidInputError, match="no objects"):
        envmap.compare(envmap.Scene(scene.environment), camera)


# ---- the command line ----


def _run(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "envmap", "compare", *map(str, args)],
        capture_output=True,
        text=True,
        check=False,
        env=os.environ.copy(),
        timeout=300,
    )


def test_cli_writes_files_and_prints_stats(scene_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "cli"
    proc = _run(scene_file, "-o", out, "--width", "48", "--height", "36", "--max-depth", "4",
                "--probe-at", "0,3,0", "--probe-size", "16", "--parallax", "box",
                "--proxy=-5,-1,-5,5,6,5")  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    stats = json.loads((out / "stats.json").read_text())["stats"]
    assert sum(s["pixels"] for s in stats.values()) == 48 * 36
    assert "REFRACTION" in proc.stdout and str(out / "report.png") in proc.stdout
    assert wheel_read(out / "envmap.exr").shape == (36, 48, 3)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("missing.json",), "missing.json"),
        (("{scene}", "--probe-at", "1,2"), "--probe-at"),
        (("{scene}", "--parallax", "box"), "--probe-at"),
        (("{scene}", "--probe-at", "0,0,0", "--parallax", "box"), "--proxy"),
        (("{scene}", "--probe-at", "0,0,0", "--parallax", "box", "--proxy", "1,2,3"), "--proxy"),
        (("{scene}", "--max-depth", "99"), "max_depth"),
    ],
)
def test_cli_bad_input_one_line_status_2(
    scene_file: Path, tmp_path: Path, args: tuple[str, ...], needle: str
) -> None:
    out = tmp_path / "never"
    proc = _run(*(a.format(scene=scene_file) for a in args), "-o", out)
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("envmap: error: "), proc.stderr
    assert needle in lines[0] and "Traceback" not in proc.stderr
    assert not out.exists(), "nothing is written on bad input"


# ---- the built-in comparison scenes show what they are named after ----

SHOWS = {
    "two_mirror_spheres": "INTER",
    "mirror_teapot_self": "SELF",
    "room_probe": "PARALLAX",
    "room_probe_box": "PARALLAX",
    "glass_sphere_true": "REFRACTION",
    "glass_teapot": "TIR",
}


@pytest.fixture(scope="module")
def scene_results() -> dict[str, envmap.Comparison]:
    from envmap import builtin_comparisons

    out = {}
    for name in builtin_comparisons.NAMES:
        scene, camera, options, probe = builtin_comparisons.build(name, 96, 96, 128, probe_size=64)
        out[name] = envmap.compare(scene, camera, probe=probe, **options)
    return out


@pytest.mark.parametrize("name", list(SHOWS))
def test_comparison_scene_shows_its_label(scene_results, name: str) -> None:
    stats = scene_results[name].stats[SHOWS[name]]
    assert stats["fraction"] >= 0.01, (name, scene_results[name].table())
    assert name == "room_probe_box" or stats["mean_error"] > 1e-2, "a broken assumption costs"


def test_box_parallax_correction_removes_most_room_error(scene_results) -> None:
    plain = scene_results["room_probe"].stats["PARALLAX"]["mean_error"]
    box = scene_results["room_probe_box"].stats["PARALLAX"]["mean_error"]
    assert box * 10 <= plain, (plain, box)
