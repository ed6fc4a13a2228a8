"""envmap sweep SWEEP.json -o DIR: the files it writes, --resume, its messages, Dask workers.

Rows are checked against the API's serial sweep of the same grid (itself checked against direct
comparisons in test_sweep.py), the per-point reports against the rows, plot.png through the
OpenImageIO wheel.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import envmap
import pytest
from envmap.cli import main
from helpers import wheel_read

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
GRID = {"/objects/36/center": [[1.2, -0.2, -1.0], [0.0, 1.0, 0.0]], "/camera/fov_y": [30.0, 34.0]}


@pytest.fixture
def sweep_file(tmp_path: Path) -> Path:
    shutil.copy(EXAMPLES / "compare_room_probe_box.json", tmp_path / "room.json")
    path = tmp_path / "sweep.json"
    spec = {"scene": "room.json", "grid": GRID, "width": 24, "height": 20, "keep_images": True}
    path.write_text(json.dumps(spec))
    return path


def _csv(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


def test_writes_results_in_grid_order_a_plot_and_each_points_report(sweep_file, tmp_path) -> None:
    out = tmp_path / "out"
    assert main(["sweep", str(sweep_file), "-o", str(out), "--executor", "serial"]) == 0
    expected = envmap.sweep(tmp_path / "room.json", GRID, executor="serial", width=24, height=20)
    table = _csv(out / "results.csv")
    assert [int(r["index"]) for r in table] == [0, 1, 2, 3]
    for line, row in zip(table, expected.rows):
        assert json.loads(line["/objects/36/center"]) == row["/objects/36/center"]
        assert float(line["PARALLAX.mean_error"]) == row["stats"]["PARALLAX"]["mean_error"]
    lines = [json.loads(t) for t in (out / "results.jsonl").read_text().splitlines()]
    assert sorted(lines, key=lambda r: r["index"]) == expected.rows
    for row in expected.rows:
        report = out / "points" / f"{row['index']:05d}"
        assert json.loads((report / "stats.json").read_text())["stats"] == row["stats"]
        assert (report / "report.png").is_file()
    plot = wheel_read(out / "plot.png", fmt="uint8")
    assert plot.ndim == 3 and plot.shape[0] > 100 and plot.shape[1] > 100
    assert plot.std() > 0  # a picture, not a blank canvas


def test_resume_computes_only_the_missing_points(sweep_file, tmp_path, monkeypatch, capsys) -> None:
    out = tmp_path / "out"
    assert main(["sweep", str(sweep_file), "-o", str(out), "--executor", "serial"]) == 0
    first = (out / "results.csv").read_text()
    lines = (out / "results.jsonl").read_text().splitlines()
    (out / "results.jsonl").write_text("\n".join(lines[:1] + lines[3:]) + "\n")  # two lost
    calls = []
    real = envmap.compare

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(sys.modules["envmap.compare"], "compare", counting)
    capsys.readouterr()
    argv = ["sweep", str(sweep_file), "-o", str(out), "--executor", "serial", "--resume"]
    assert main(argv) == 0
    assert len(calls) == 2
    assert "4 points: 2 computed, 2 from" in capsys.readouterr().out
    assert (out / "results.csv").read_text() == first


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        (
            {"scene": "room.json", "grid": GRID, "widht": 8},
            'sweep.json: /widht: unknown field "widht" (did you mean "width"?)',
        ),
        ({"grid": GRID}, 'sweep.json: missing required field "scene"'),
        (
            {"scene": "room.json", "grid": {"/objects/36/raduis": [1.0]}},
            "grid: /objects/36/raduis: names no field of the scene",
        ),
        (
            {"scene": "room.json", "grid": {"/objects/36/radius": ["1"]}},
            'grid: /objects/36/radius: "1": expected a number',
        ),
        ({"scene": "room.json", "grid": {}}, "grid: empty"),
        ({"scene": "nowhere.json", "grid": GRID}, "nowhere.json: file not found"),
    ],
)
def test_bad_sweep_files_are_one_line_naming_the_problem(
    spec, message, sweep_file, tmp_path, capsys
) -> None:
    sweep_file.write_text(json.dumps(spec))
    out = tmp_path / "out"
    assert main(["sweep", str(sweep_file), "-o", str(out), "--executor", "serial"]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("envmap: error: ") and message in error and "\n" not in error
    assert not (out / "results.csv").exists()


@pytest.mark.slow
def test_two_dask_workers_write_the_serial_results(sweep_file, tmp_path) -> None:
    serial, dask = tmp_path / "serial", tmp_path / "dask"
    assert main(["sweep", str(sweep_file), "-o", str(serial), "--executor", "serial"]) == 0
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "envmap",
            "sweep",
            str(sweep_file),
            "-o",
            str(dask),
            "--workers",
            "2",
        ],
        capture_output=True,
        text=True,
        timeout=600,
        env=dict(os.environ),
    )
    assert run.returncode == 0, run.stderr
    assert (dask / "results.csv").read_text() == (serial / "results.csv").read_text()
    for index in range(4):
        report = f"points/{index:05d}/stats.json"
        assert (dask / report).read_text() == (serial / report).read_text()
