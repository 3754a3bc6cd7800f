"""Benchmark of :func:`phasefront.sweep`: the same grid serially, on a 2-process pool and on a dask
``LocalCluster`` of 2 workers; wall time (start-up counted separately), speed-up, and whether
every history is bit-identical to the serial one. Also times one vectorised
:func:`~phasefront.sweeps.maxwell_map` against the equivalent scalar :func:`~phasefront.maxwell`
calls.

Run: ``python benchmarks/bench_sweep.py [--points N] [--elements E]``. The machine (CPU model,
logical CPUs and the CPU time actually available to this process) is printed with the numbers:
on a shared or CPU-quota-limited machine two workers cannot beat the available cores.
"""

from __future__ import annotations

from common import cpu_model as _cpu  # first: it pins BLAS threads before numpy loads

import argparse
import multiprocessing
import os
import platform
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

import phasefront as pf
from phasefront.energy import RingBuckling
from phasefront.sweeps import maxwell_map, sweep


def _available_cpus(seconds: float = 0.5) -> float:
    """CPU-seconds two busy processes get per wall second (≈ usable cores, ≤ 2)."""
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        list(pool.map(_spin, [0.01, 0.01]))  # start-up
        t = time.perf_counter()
        cpu = sum(pool.map(_spin, [seconds, seconds]))
        return cpu / (time.perf_counter() - t)


def _spin(seconds: float) -> float:
    t0, c0 = time.perf_counter(), time.process_time()
    while time.perf_counter() - t0 < seconds:
        pass
    return time.process_time() - c0


def scene(elements: int) -> pf.Scene:
    return pf.Scene.from_dict({
        "geometry": {"height": 0.01, "elements": elements, "diameter": 0.05},
        "initial": {"state": "maxwell", "seed": 0.001},
        "ram": {"velocity": 1e-4, "stroke": 0.002},
    })


def _same(a: list[pf.Result], b: list[pf.Result]) -> bool:
    return all(x.scene == y.scene and all(np.array_equal(x.history[k], y.history[k], equal_nan=True)
                                          for k in x.history) for x, y in zip(a, b))


def paper_sweep(points: int) -> None:
    """A 2-parameter sweep of the demo scene on two worker processes (issue 13's target: 1000
    points in under 2 minutes)."""
    root = Path(__file__).resolve().parents[1]
    base = pf.Scene.from_toml(str(root / "scenes" / "paper_cell_column.toml")).replace(
        {"output.vtk": False, "output.plots": False})
    n_v = 2 if points < 20 else 4
    n_mu = max(1, points // n_v)
    grid: dict[str, Any] = {"walls.friction": list(np.linspace(0.005, 0.02, n_mu)),
                            "ram.velocity": list(np.linspace(5e-4, 2e-3, n_v))}
    print(f"machine: {platform.node()} — {_cpu()}, {os.cpu_count()} logical CPUs, "
          f"~{_available_cpus():.2f} CPUs available to 2 busy processes, load "
          f"{os.getloadavg()[0]:.1f}")
    t = time.perf_counter()
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        list(pool.map(abs, [1, 2]))
        t_up = time.perf_counter() - t
        t = time.perf_counter()
        res = sweep(base, grid, executor=pool, progress=False)
        wall = time.perf_counter() - t
    n = len(res)
    ok = sum(r.completed for r in res)
    own = sum(r.runtime for r in res)
    tail = ("" if n >= 1000 else f"; extrapolated to 1000 points: {wall / n * 1000:.0f} s (this "
            "counts the workers' first runs, ~1.2 s of imports and kernel loading each, "
            f"{1000 // n} times)")
    print(f"paper_cell_column.toml sweep: {n} points ({n_mu} friction × {n_v} speeds), 2 workers:"
          f" {wall:.1f} s (+ {t_up:.1f} s start-up), {ok}/{n} completed, mean run "
          f"{own / n:.3f} s, {sum(r.runtime for r in res[:2]) / 2:.2f} s for the first two{tail}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=8, help="grid points (friction values × 2 speeds)")
    ap.add_argument("--elements", type=int, default=120)
    ap.add_argument("--paper", type=int, default=0, metavar="N",
                    help="instead: N points of scenes/paper_cell_column.toml over walls.friction "
                    "× ram.velocity on 2 worker processes (in memory, no VTK/plots), timed and "
                    "extrapolated to 1000 points")
    args = ap.parse_args()
    if args.paper:
        paper_sweep(args.paper)
        return
    n_mu = max(1, args.points // 2)
    grid: dict[str, Any] = {"walls.friction": list(np.linspace(0.0, 0.3, n_mu)),
                            "ram.velocity": [1e-4, 2e-4]}
    base = scene(args.elements)
    print(f"machine: {platform.node()} — {_cpu()}, {os.cpu_count()} logical CPUs, "
          f"~{_available_cpus():.2f} CPUs available to 2 busy processes; "
          f"Python {platform.python_version()}, {platform.system()} {platform.release()}")
    print(f"grid: {n_mu} friction values × 2 ram speeds = {2 * n_mu} runs of a "
          f"{args.elements}-element column\n")

    t = time.perf_counter()
    ref = sweep(base, grid, progress=False)
    t_serial = time.perf_counter() - t
    runs = sum(r.runtime for r in ref)
    rows = [("serial", 0.0, t_serial, True)]

    t = time.perf_counter()
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        list(pool.map(abs, [1, 2]))  # start the workers
        t_up = time.perf_counter() - t
        t = time.perf_counter()
        pooled = sweep(base, grid, executor=pool, progress=False)
        rows.append(("ProcessPool(2)", t_up, time.perf_counter() - t, _same(ref, pooled)))

    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("(dask.distributed not installed: LocalCluster row skipped)")
    else:
        t = time.perf_counter()
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            t_up = time.perf_counter() - t
            t = time.perf_counter()
            dasked = sweep(base, grid, executor=client.get_executor(), progress=False)
            rows.append(("dask LocalCluster(2)", t_up, time.perf_counter() - t,
                         _same(ref, dasked)))

    print(f"{'executor':22s} {'start-up s':>10s} {'sweep s':>8s} {'speed-up':>8s}  identical")
    for name, up, wall, same in rows:
        print(f"{name:22s} {up:10.2f} {wall:8.2f} {t_serial / wall:8.2f}  {same}")
    print(f"(sum of the serial runs' own runtimes: {runs:.2f} s)\n")

    p_f = np.linspace(500.0, 3000.0, 40)
    W_b = np.linspace(60.0, 240.0, 30)
    t = time.perf_counter()
    m = maxwell_map(RingBuckling, {"p_f": p_f, "W_b": W_b})
    t_map = time.perf_counter() - t
    t = time.perf_counter()
    scalar = np.array([[pf.maxwell(RingBuckling(p_f=a, W_b=b)).p_t for b in W_b] for a in p_f])
    t_scalar = time.perf_counter() - t
    err = float(np.nanmax(np.abs(m.p_t - scalar) / np.abs(scalar)))
    print(f"maxwell_map 40×30 RingBuckling(p_f, W_b): {t_map * 1e3:.1f} ms vectorised vs "
          f"{t_scalar * 1e3:.0f} ms in 1200 scalar calls ({t_scalar / t_map:.0f}×), "
          f"max relative p_t difference {err:.1e}")


if __name__ == "__main__":
    main()
