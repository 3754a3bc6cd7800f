"""A sweep on a dask ``LocalCluster`` of two worker processes equals the serial sweep exactly."""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import phasefront as pf
from phasefront.sweeps import sweep, sweep_table

distributed = pytest.importorskip("distributed")

GRID = {"walls.friction": [0.0, 0.3], "ram.velocity": [1e-4, 2e-4]}


def tiny_scene() -> pf.Scene:
    """A 60-element column started at the Maxwell state with an H seed (< 1 s per run)."""
    return pf.Scene.from_dict({
        "geometry": {"height": 0.01, "elements": 60, "diameter": 0.05},
        "initial": {"state": "maxwell", "seed": 0.001},
        "ram": {"velocity": 1e-4, "stroke": 0.001},
    })


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


@pytest.fixture(scope="module")
def serial() -> list[pf.Result]:
    return sweep(tiny_scene(), GRID, progress=False)


def test_dask_sweep_equals_serial_exactly(client: Any, serial: list[pf.Result],
                                          tmp_path: Path) -> None:
    results = sweep(tiny_scene(), GRID, executor=client.get_executor(), directory=tmp_path,
                    progress=False)
    assert len(results) == len(serial) == 4
    combos = list(itertools.product(*GRID.values()))
    assert [(r.scene.walls.friction, r.scene.ram.velocity) for r in results] == combos
    assert len(client.scheduler_info()["workers"]) == 2
    for i, (a, b) in enumerate(zip(serial, results)):
        assert b.directory == tmp_path / f"point_{i:03d}" and (b.directory / "summary.json").is_file()
        assert a.scene == b.scene and a.stop_reason == b.stop_reason
        assert list(a.history) == list(b.history)
        for k in a.history:
            assert np.array_equal(a.history[k], b.history[k], equal_nan=True), (i, k)
        assert len(a.snapshots) == len(b.snapshots)
        for sa, sb in zip(a.snapshots, b.snapshots):
            assert sa.time == sb.time
            assert all(np.array_equal(sa[k], sb[k]) for k in sa.fields)
        assert a.stats == b.stats and a.events == b.events
    ta, tb = sweep_table(serial), sweep_table(results)
    for name in ta:
        if name != "runtime":
            np.testing.assert_array_equal(ta[name], tb[name])
    assert (tmp_path / "summary.csv").is_file()


def test_dask_executor_runs_in_worker_processes(client: Any) -> None:
    """What the sweep submits runs in the two worker processes, not in this one."""
    import os

    ex = client.get_executor()
    pids = {f.result() for f in [ex.submit(os.getpid) for _ in range(8)]}
    assert os.getpid() not in pids and 1 <= len(pids) <= 2
