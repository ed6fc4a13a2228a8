"""envmap.sweep: the grid's checks, the rows against direct comparisons, executors, resume.

The reference for every row is a direct ``envmap.compare`` of the scene document edited by
hand (plain dict indexing, not the sweep's pointer code) and read by ``envmap.load_scene``:
a row must equal it exactly, whichever executor computed it. One Dask LocalCluster (two
single-threaded worker processes) is shared by the module's tests through ``scheduler=``.
"""

from __future__ import annotations

import concurrent.futures as cf
import copy
import csv
import json
import sys
from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap import sweep_worker
from envmap.compare import Label

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ROOM = EXAMPLES / "compare_room_probe_box.json"
SPHERE = 36  # the room's mirror sphere
CENTERS = [[1.2, -0.2, -1.0], [0.0, 1.0, 0.0], [0.6, 0.4, -0.5]]
TINTS = [[1.0, 1.0, 1.0], [0.5, 0.75, 1.0]]  # the file leaves tint at its default
GRID = {f"/objects/{SPHERE}/center": CENTERS, f"/objects/{SPHERE}/material/tint": TINTS}
SIZE = {"width": 24, "height": 20}


def _direct_stats(center: list[float], tint: list[float], scale: float | None = None) -> dict:
    """envmap compare of the room edited by hand at one point (as `envmap compare` runs it)."""
    document = json.loads(ROOM.read_text())
    document["objects"][SPHERE]["center"] = center
    document["objects"][SPHERE]["material"]["tint"] = tint
    if scale is not None:
        document["environment"]["scale"] = scale
    document["camera"]["width"], document["camera"]["height"] = SIZE["width"], SIZE["height"]
    loaded = envmap.load_scene(document, base_dir=EXAMPLES)
    scene, camera, options = loaded
    options = {k: v for k, v in options.items() if k != "probe"}
    return envmap.compare(scene, camera, probe=loaded.probe.probe, **options).stats


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as local:
        yield local


@pytest.fixture(scope="module")
def serial() -> envmap.Sweep:
    return envmap.sweep(ROOM, GRID, executor="serial", **SIZE)


def test_rows_are_in_grid_order_with_the_values_under_their_pointers(serial) -> None:
    assert len(serial) == 6
    points = [(c, t) for c in CENTERS for t in TINTS]  # the first axis outermost
    for index, (row, (center, tint)) in enumerate(zip(serial.rows, points)):
        assert row["index"] == index
        assert row[f"/objects/{SPHERE}/center"] == center
        assert row[f"/objects/{SPHERE}/material/tint"] == tint
        assert list(row["stats"]) == [label.name for label in Label]


def test_each_row_equals_a_direct_compare_of_the_hand_edited_scene(serial) -> None:
    for row in serial.rows:
        expected = _direct_stats(
            row[f"/objects/{SPHERE}/center"], row[f"/objects/{SPHERE}/material/tint"]
        )
        assert row["stats"] == expected
    # The points differ (else equal rows would prove little), and the sweep read them through
    # its cache of the environment and the probe, not in full each time.
    assert len({json.dumps(row["stats"]) for row in serial.rows}) == 6
    assert sweep_worker.STATS["cached_reads"] >= 5


def test_two_dask_workers_and_a_thread_pool_give_the_serial_rows_bit_for_bit(
    serial, cluster
) -> None:
    on_dask = envmap.sweep(ROOM, GRID, scheduler=cluster.scheduler_address, **SIZE)
    with cf.ThreadPoolExecutor(3) as pool:
        on_threads = envmap.sweep(ROOM, GRID, executor=pool, **SIZE)
    assert on_dask.rows == serial.rows
    assert on_threads.rows == serial.rows
    assert json.dumps(on_dask.rows) == json.dumps(serial.rows)  # the same text to the last bit


def test_a_client_executor_is_an_executor_too(serial, cluster) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.Client(cluster) as client:
        rows = envmap.sweep(ROOM, GRID, executor=client.get_executor(), **SIZE).rows
    assert rows == serial.rows


def test_a_bad_point_is_a_row_with_its_message_not_a_failed_sweep(cluster) -> None:
    grid = {f"/objects/{SPHERE}/radius": [0.5, 0.0, 0.8]}
    result = envmap.sweep(ROOM, grid, scheduler=cluster.scheduler_address, **SIZE)
    assert [("error" in row) for row in result.rows] == [False, True, False]
    assert f"/objects/{SPHERE}/radius: expected a number > 0, got 0" in result.rows[1]["error"]
    assert result.errors == [result.rows[1]]
    assert result.rows[2]["stats"] == _direct_stats(CENTERS[0], TINTS[0])


def test_zip_pairs_the_axes(serial) -> None:
    zipped = envmap.sweep(
        ROOM,
        {GRID_KEYS[0]: CENTERS[:2], GRID_KEYS[1]: TINTS},
        zip=True,
        executor="serial",
        **SIZE,
    )
    assert [r["stats"] for r in zipped.rows] == [serial.rows[0]["stats"], serial.rows[3]["stats"]]


GRID_KEYS = list(GRID)


# ---- bad grids: one error naming the pointer, before any work ----


@pytest.mark.parametrize(
    ("grid", "message"),
    [
        ({}, "grid: empty"),
        ({"/camera/eye": []}, "grid: /camera/eye: an empty list of values"),
        ({"camera/eye": [[0, 1, 5]]}, "grid: 'camera/eye': expected a JSON pointer"),
        (
            {f"/objects/{SPHERE}/centre": [[0, 0, 0]]},
            f'/objects/{SPHERE}/centre: names no field of the scene: no field "centre" (did you mean "center"?)',
        ),
        (
            {"/objects/37/center": [[0, 0, 0]]},
            "/objects/37/center: names no field of the scene: /objects has 37 elements",
        ),
        (
            {f"/objects/{SPHERE}/radius/x": [1]},
            f"/objects/{SPHERE}/radius/x: names no field of the scene: /objects/{SPHERE}/radius is a number",
        ),
        (
            {"/environment/scal": [2]},
            '/environment/scal: names no field of the scene: no field "scal"',
        ),
        (
            {f"/objects/{SPHERE}/radius": [0.5, "big"]},
            f'grid: /objects/{SPHERE}/radius: "big": expected a number',
        ),
        (
            {f"/objects/{SPHERE}/radius": [True]},
            f"grid: /objects/{SPHERE}/radius: true: expected a number",
        ),
        ({"/camera/eye": [[0, 1]]}, "grid: /camera/eye: [0, 1]: expected an array of 3 numbers"),
        (
            {f"/objects/{SPHERE}/material/tint": [1.0]},
            f"grid: /objects/{SPHERE}/material/tint: 1.0: expected an array",
        ),
        ({"/render/filter": [3]}, "grid: /render/filter: 3: expected a string"),
        ({"/camera/fov_y": [float("nan")]}, "grid: /camera/fov_y: nan is not a JSON value"),
    ],
)
def test_a_bad_grid_is_one_error_naming_the_pointer_before_any_work(
    grid, message, monkeypatch
) -> None:
    def no_work(*args, **kwargs):
        raise AssertionError("a point was computed")

    monkeypatch.setattr(sys.modules["envmap.sweep"], "run_points", no_work)
    with pytest.raises(envmap.InvalidInputError) as caught:
        envmap.sweep(ROOM, grid, executor="serial", **SIZE)
    assert message in str(caught.value)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"zip": True, "grid": {GRID_KEYS[0]: CENTERS, GRID_KEYS[1]: TINTS}},
            "zip=True needs axes of equal length",
        ),
        (
            {"spp": 2, "grid": {"/render/spp": [1, 2]}},
            "spp= and the grid's /render/spp set the same field",
        ),
        ({"sp": 2}, 'unknown render option "sp" (did you mean "spp"?)'),
        ({"mode": "draw"}, 'mode: expected "compare" or "render"'),
        ({"executor": "threads"}, "executor: expected"),
        ({"workers": 0, "executor": "dask"}, "workers: expected a whole number >= 1"),
        ({"scheduler": "tcp://x:1", "executor": "serial"}, "goes with executor='dask'"),
        (
            {"scheduler": "tcp://x:1", "workers": 2, "executor": "dask"},
            "workers=2 is the size of a local cluster",
        ),
    ],
)
def test_bad_options_are_refused(kwargs, message) -> None:
    kwargs = {"grid": {"/camera/fov_y": [30.0]}, "executor": "serial", **kwargs}
    grid = kwargs.pop("grid")
    with pytest.raises(envmap.InvalidInputError, match=None) as caught:
        envmap.sweep(ROOM, grid, **{**SIZE, **kwargs})
    assert message in str(caught.value)


def test_fields_at_their_default_are_fields() -> None:
    # The room leaves the light, the tint and /environment/scale at their defaults; the writer
    # omits a scale of 1 altogether, and the reader still knows it.
    result = envmap.sweep(
        ROOM,
        {"/environment/scale": [1, 0.5], "/light/position": [[5, 5, 5]]},
        executor="serial",
        **SIZE,
    )
    assert not result.errors
    assert result.rows[0]["stats"] == _direct_stats(CENTERS[0], TINTS[0])
    assert result.rows[1]["stats"] == _direct_stats(CENTERS[0], TINTS[0], scale=0.5)
    assert result.rows[1]["stats"] != result.rows[0]["stats"]


# ---- resume ----


def _count_compares(monkeypatch) -> list[int]:
    calls: list[int] = []
    real = envmap.compare

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(sys.modules["envmap.compare"], "compare", counting)
    return calls


def test_resume_after_an_interrupt_computes_only_the_missing_points(
    serial, tmp_path, monkeypatch
) -> None:
    results = tmp_path / "results.jsonl"
    seen: list[dict] = []

    def interrupt_after_two(row: dict) -> None:
        seen.append(row)
        if len(seen) == 2:
            raise KeyboardInterrupt  # Ctrl-C while the third point waits

    with pytest.raises(KeyboardInterrupt):
        envmap.sweep(
            ROOM, GRID, executor="serial", results=results, on_row=interrupt_after_two, **SIZE
        )
    kept = [json.loads(line) for line in results.read_text().splitlines()]
    assert kept == serial.rows[:2]
    with results.open("a") as torn:  # and a run killed while writing its third row
        torn.write(json.dumps(serial.rows[2])[:40])

    calls = _count_compares(monkeypatch)
    resumed = envmap.sweep(ROOM, GRID, executor="serial", resume=results, **SIZE)
    assert len(calls) == 4 and resumed.computed == 4
    assert resumed.rows == serial.rows
    lines = [json.loads(line) for line in results.read_text().splitlines()]
    assert sorted(row["index"] for row in lines) == list(range(6))

    calls.clear()
    again = envmap.sweep(ROOM, GRID, executor="serial", resume=results, **SIZE)
    assert calls == [] and again.computed == 0 and again.rows == serial.rows


def test_resume_recomputes_rows_of_another_grid_and_failed_rows(
    serial, tmp_path, monkeypatch
) -> None:
    results = tmp_path / "results.jsonl"
    other = copy.deepcopy(serial.rows[0])
    other[GRID_KEYS[0]] = [9.0, 9.0, 9.0]  # index 0, but not this grid's point 0
    failed = {"index": 1, GRID_KEYS[0]: CENTERS[0], GRID_KEYS[1]: TINTS[1], "error": "killed"}
    results.write_text("".join(json.dumps(r) + "\n" for r in [other, failed, serial.rows[2]]))
    calls = _count_compares(monkeypatch)
    resumed = envmap.sweep(ROOM, GRID, executor="serial", resume=results, **SIZE)
    assert len(calls) == 5
    assert resumed.rows == serial.rows


# ---- outputs ----


def test_csv_and_jsonl_hold_the_rows_in_grid_order(serial, tmp_path) -> None:
    serial.to_jsonl(tmp_path / "rows.jsonl")
    back = [json.loads(line) for line in (tmp_path / "rows.jsonl").read_text().splitlines()]
    assert back == serial.rows
    serial.to_csv(tmp_path / "rows.csv")
    with (tmp_path / "rows.csv").open() as f:
        table = list(csv.DictReader(f))
    assert [int(r["index"]) for r in table] == list(range(6))
    for line, row in zip(table, serial.rows):
        assert json.loads(line[GRID_KEYS[0]]) == row[GRID_KEYS[0]]
        for label, stats in row["stats"].items():
            for name, value in stats.items():
                assert type(value)(line[f"{label}.{name}"]) == value  # exact, read back
        assert line["error"] == ""


def test_repr_and_notebook_table(serial) -> None:
    text = repr(serial)
    assert "6 points (3 x 2)" in text and GRID_KEYS[0] in text and "0 failed" in text
    table = serial._repr_html_()
    assert table.count("<tr>") == 7  # the header and six rows
    assert "PARALLAX mean error" in table
    assert f"{serial.rows[0]['stats']['PARALLAX']['mean_error']:.4g}" in table


def test_a_one_axis_plot_is_error_against_distance(tmp_path) -> None:
    result = envmap.sweep(ROOM, {GRID_KEYS[0]: CENTERS}, executor="serial", **SIZE)
    figure = result.plot(labels=["PARALLAX", "AGREE"])
    (ax,) = figure.axes
    lines = {line.get_label(): line for line in ax.lines}
    distance = np.linalg.norm(np.array(CENTERS) - CENTERS[0], axis=1)
    for name in ("PARALLAX", "AGREE"):
        np.testing.assert_array_equal(lines[name].get_xdata(), distance)
        expected = [row["stats"][name]["mean_error"] for row in result.rows]
        np.testing.assert_array_equal(lines[name].get_ydata(), expected)


def test_a_two_axis_plot_is_a_heat_map_per_label(serial) -> None:
    figure = serial.plot(labels=["PARALLAX"])
    heat = figure.axes[0].images[0].get_array()
    expected = np.array([r["stats"]["PARALLAX"]["mean_error"] for r in serial.rows]).reshape(3, 2)
    np.testing.assert_array_equal(np.asarray(heat), expected)
    with pytest.raises(envmap.InvalidInputError, match="series="):
        serial.plot(series="/camera/eye")


def test_keep_images_and_render_mode() -> None:
    kept = envmap.sweep(
        ROOM, {GRID_KEYS[0]: CENTERS[:2]}, executor="serial", keep_images=True, **SIZE
    )
    assert [image.stats for image in kept.images] == [row["stats"] for row in kept.rows]
    rendered = envmap.sweep(
        ROOM,
        {GRID_KEYS[0]: CENTERS[:1]},
        mode="render",
        executor="serial",
        keep_images=True,
        **SIZE,
    )
    image = rendered.images[0].image.astype(np.float64)
    np.testing.assert_array_equal(
        rendered.rows[0]["stats"]["mean"], image.reshape(-1, 3).mean(axis=0)
    )
    np.testing.assert_array_equal(
        rendered.rows[0]["stats"]["max"], image.reshape(-1, 3).max(axis=0)
    )


def test_a_material_sweep_reuses_the_scene_and_equals_direct_compares() -> None:
    # Only materials and the light change: each point takes the last point's scene (its
    # Embree scenes built once) with the new materials set; every row must still be the
    # direct comparison of the edited file.
    teapot = EXAMPLES / "mirror_teapot.json"
    materials = [{"type": "glass", "ior": 1.3}, {"type": "mirror", "tint": [1, 0.5, 0.5]},
                 {"type": "glass", "ior": 1.5, "tint": [0.9, 1, 0.9]}]  # fmt: skip
    lights = [[6.0, 8.0, 10.0], [-6.0, 8.0, 10.0]]
    grid = {"/objects/0/material": materials, "/light/position": lights}
    before = sweep_worker.STATS["scene_reuses"]
    result = envmap.sweep(teapot, grid, executor="serial", **SIZE)
    assert sweep_worker.STATS["scene_reuses"] - before == 5
    for row in result.rows:
        document = json.loads(teapot.read_text())
        document["objects"][0]["material"] = row["/objects/0/material"]
        document["light"]["position"] = row["/light/position"]
        document["camera"]["width"], document["camera"]["height"] = SIZE["width"], SIZE["height"]
        scene, camera, options = envmap.load_scene(document, base_dir=EXAMPLES)
        assert row["stats"] == envmap.compare(scene, camera, **options).stats
    assert len({json.dumps(row["stats"]) for row in result.rows}) == 3  # the light: no effect
