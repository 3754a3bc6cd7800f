"""``phasefront sweep``: run a scene over a grid of parameters, serially, on local workers, or on
a dask cluster; one run directory per point and ``summary.csv`` in ``--out``.

``--workers N`` starts a dask ``LocalCluster`` of N single-threaded worker processes (a
``ProcessPoolExecutor`` when dask is not installed); ``--scheduler ADDRESS`` connects to a
running dask scheduler (``tcp://host:8786``), whose workers must see ``--out`` (a shared file
system) and have phasefront installed. Without either, the runs go one after the other.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Iterator
from concurrent.futures import Executor
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["register", "run", "parse_grid", "parse_value", "executor_for"]


def register(subparsers: Any) -> None:
    """Add the ``sweep`` sub-parser."""
    p = subparsers.add_parser(
        "sweep", help="run a scene over a grid of parameters (locally or on a dask cluster)",
        description="Run SCENE at every point of the product of the --grid lists (the first "
        "--grid varies slowest). Writes DIR/point_000/ ... (one run directory each) and "
        "DIR/summary.csv (one row per run).")
    p.add_argument("scene", metavar="SCENE.toml", help="base scene file")
    p.add_argument("--grid", "-g", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="dotted scene key and its values (repeatable), e.g. "
                   "--grid walls.friction=0,0.1,0.3")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", "-j", type=int, metavar="N",
                       help="run on N local worker processes (a dask LocalCluster, or a process "
                       "pool without dask)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="dask scheduler of an existing cluster, e.g. tcp://host:8786")
    p.add_argument("--out", "-o", metavar="DIR",
                   help="sweep directory (default: out/<scene name>_sweep)")
    bar = p.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None,
                     help="always show the progress bar (default: only on a terminal)")
    bar.add_argument("--no-progress", dest="progress", action="store_false",
                     help="never show the progress bar")
    p.set_defaults(func=run)


def parse_value(text: str) -> Any:
    """A grid value from the command line: int, float, ``true``/``false``, else the string."""
    t = text.strip()
    if t.lower() in ("true", "false"):
        return t.lower() == "true"
    for kind in (int, float):
        try:
            return kind(t)
        except ValueError:
            pass
    return t


def parse_grid(items: list[str]) -> dict[str, list[Any]]:
    """``["walls.friction=0,0.1", ...]`` → ``{"walls.friction": [0, 0.1], ...}``.

    Raises
    ------
    ValueError
        For an item without ``=``, an empty key or value, or a key given twice.
    """
    grid: dict[str, list[Any]] = {}
    for item in items:
        key, sep, values = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ValueError(f"--grid expects KEY=V1,V2,..., got {item!r}")
        if key in grid:
            raise ValueError(f"--grid {key}: given twice; list all its values once")
        parts = [v for v in values.split(",")]
        if not values.strip() or any(not v.strip() for v in parts):
            raise ValueError(f"--grid {key}: empty value in {values!r}")
        grid[key] = [parse_value(v) for v in parts]
    return grid


@contextlib.contextmanager
def executor_for(workers: int | None, scheduler: str | None) -> Iterator[Executor | None]:
    """The executor of ``--workers``/``--scheduler`` (``None``: serial), shut down on exit."""
    if scheduler is not None:
        try:
            from distributed import Client
        except ImportError:
            raise ValueError("--scheduler needs dask.distributed (pip install 'dask[distributed]')") from None
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise ValueError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        try:
            yield client.get_executor()
        finally:
            client.close()
        return
    if workers is None:
        yield None
        return
    if workers < 1:
        raise ValueError(f"--workers must be ≥ 1, got {workers}")
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
            yield pool
        return
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        yield client.get_executor()


def _format_table(table: dict[str, np.ndarray]) -> str:
    names = list(table)
    cells = [[f"{v:.6g}" if isinstance(v, (float, np.floating)) else str(v) for v in table[n]]
             for n in names]
    widths = [max(len(n), *(len(c) for c in col)) for n, col in zip(names, cells)]
    lines = ["  ".join(n.rjust(w) for n, w in zip(names, widths))]
    for i in range(len(cells[0]) if cells else 0):
        lines.append("  ".join(col[i].rjust(w) for col, w in zip(cells, widths)))
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Execute ``phasefront sweep``."""
    from ..scenes import Scene
    from ..sweeps import SUMMARY_CSV, sweep, sweep_points, sweep_table

    scene = Scene.from_toml(args.scene)
    grid = parse_grid(args.grid)
    if not grid:
        raise ValueError("give at least one --grid KEY=V1,V2,...")
    sweep_points(scene, grid)  # validate every point before any worker starts
    out = Path(args.out) if args.out else Path("out") / f"{Path(args.scene).stem}_sweep"
    with executor_for(args.workers, args.scheduler) as executor:
        results = sweep(scene, grid, executor=executor, directory=out, progress=args.progress)
    table = sweep_table(results)
    print(_format_table({k: v for k, v in table.items()
                         if k in grid or k in ("p_t", "plateau_pressure", "final_alpha",
                                               "transmitted_pressure_ratio", "runtime",
                                               "stop_reason")}))
    print(f"{len(results)} runs in {out}/point_*; summary: {out / SUMMARY_CSV}", file=sys.stderr)
    return 0
