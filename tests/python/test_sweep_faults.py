"""A sweep survives a worker process killed mid-sweep: every point once, each row as serial.

Its own LocalCluster (a killed worker is restarted by its nanny, but the module's other tests
should not share a cluster that lost one).
"""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path

import envmap
import pytest

distributed = pytest.importorskip("distributed")

ROOM = Path(__file__).resolve().parents[2] / "examples" / "compare_room_probe_box.json"
GRID = {"/objects/36/center": [[1.2, -0.2, -1.0], [0.9, 0.0, -0.8], [0.6, 0.2, -0.6],
                               [0.3, 0.5, -0.4], [0.0, 1.0, 0.0], [-0.3, 1.2, 0.2]],
        "/camera/fov_y": [30.0, 36.0]}  # fmt: skip
SIZE = {"width": 48, "height": 40}


def test_killing_a_worker_mid_sweep_loses_and_duplicates_no_point(tmp_path) -> None:
    serial = envmap.sweep(ROOM, GRID, executor="serial", **SIZE)
    killed: list[int] = []
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        pids = client.run(os.getpid)

        def kill_a_busy_worker(row: dict) -> None:
            if killed:
                return
            busy = [address for address, keys in client.processing().items() if keys]
            address = busy[0] if busy else next(iter(pids))
            killed.append(pids[address])
            os.kill(pids[address], signal.SIGKILL)

        results = tmp_path / "results.jsonl"
        swept = envmap.sweep(
            ROOM,
            GRID,
            scheduler=cluster.scheduler_address,
            results=results,
            on_row=kill_a_busy_worker,
            **SIZE,
        )
        client.wait_for_workers(2, timeout=60)
        after = client.run(os.getpid)
    assert killed and killed[0] not in after.values()  # the worker did die (and was replaced)
    assert swept.rows == serial.rows and not swept.errors
    lines = [json.loads(line) for line in results.read_text().splitlines()]
    assert sorted(row["index"] for row in lines) == list(range(12))  # each point once
    assert sorted(lines, key=lambda row: row["index"]) == serial.rows


def test_ctrl_c_closes_the_local_cluster_and_keeps_the_finished_rows(tmp_path) -> None:
    import multiprocessing

    before = set(multiprocessing.active_children())
    results = tmp_path / "results.jsonl"

    def interrupt(row: dict) -> None:
        raise KeyboardInterrupt  # Ctrl-C as the first point finishes

    with pytest.raises(KeyboardInterrupt):
        envmap.sweep(ROOM, GRID, workers=2, results=results, on_row=interrupt, **SIZE)
    assert set(multiprocessing.active_children()) <= before  # its worker processes are gone
    kept = [json.loads(line) for line in results.read_text().splitlines()]
    assert len(kept) == 1
    serial = envmap.sweep(ROOM, GRID, executor="serial", **SIZE)
    assert kept[0] == serial.rows[kept[0]["index"]]
    resumed = envmap.sweep(ROOM, GRID, executor="serial", resume=results, **SIZE)
    assert resumed.computed == len(serial) - 1 and resumed.rows == serial.rows
