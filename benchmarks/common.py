"""Shared helpers of the benchmark scripts: thread settings, machine description, timing, output.

Import this module **before numpy** in every benchmark script: it pins the BLAS/OpenMP thread
pools to one thread (``OMP_NUM_THREADS=1``, ``OPENBLAS_NUM_THREADS=1``, ``MKL_NUM_THREADS=1``)
unless the caller set them, so that solve_ivp's dense LAPACK does not spread over the cores of a
shared machine and every solver is measured single-threaded alike.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import resource  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from collections.abc import Callable, Sequence  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

RESULTS = ROOT / "benchmarks" / "results"

__all__ = ["ROOT", "RESULTS", "machine", "machine_line", "median_time", "save_json", "rss_mb",
           "table", "quiet", "loglog_plot"]


def cpu_model() -> str:
    """The CPU model name from /proc/cpuinfo (or the platform's processor string)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict[str, Any]:
    """Platform, CPU model, cores, library versions and thread settings of this run."""
    import scipy

    info: dict[str, Any] = {
        "platform": platform.platform(),
        "python": platform.python_version(),
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "threads": {v: os.environ.get(v) for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                                                    "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")},
        "load_average": os.getloadavg() if hasattr(os, "getloadavg") else None,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }
    try:
        import phasefront

        info["phasefront"] = getattr(phasefront, "__version__", "dev")
    except ImportError:  # pragma: no cover
        pass
    return info


def machine_line(info: dict[str, Any] | None = None) -> str:
    """One line naming the machine (printed at the top of every benchmark)."""
    m = info or machine()
    th = m["threads"]
    load = m.get("load_average")
    load_s = f", load {load[0]:.1f}" if load else ""
    return (f"machine: {m['platform']} | {m['cpu']} | {m['cores']} cores{load_s} | python "
            f"{m['python']}, numpy {m['numpy']}, scipy {m['scipy']} | threads: "
            f"OMP_NUM_THREADS={th['OMP_NUM_THREADS']} OPENBLAS_NUM_THREADS="
            f"{th['OPENBLAS_NUM_THREADS']} (set before importing numpy)")


def median_time(f: Callable[[], Any], repeat: int) -> tuple[float, Any, list[float]]:
    """Run ``f`` ``repeat`` times; ``(median wall time, last return value, all times)``."""
    times, out = [], None
    for _ in range(max(1, repeat)):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out, times


def rss_mb() -> float:
    """Peak resident set size of this process so far (MiB).

    ``VmHWM`` from ``/proc/self/status`` where available: Linux keeps ``ru_maxrss`` across
    ``exec``, so a subprocess would report its parent's peak. ``ru_maxrss`` (KiB) otherwise.
    """
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return float(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.floating, float)):
        v = float(x)
        return v if math.isfinite(v) else str(v)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.bool_,)):
        return bool(x)
    return x


def save_json(name: str, payload: dict[str, Any]) -> Path:
    """Write ``benchmarks/results/<name>.json`` (non-finite floats as strings)."""
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / f"{name}.json"
    path.write_text(json.dumps(_jsonable(payload), indent=1))
    return path


def table(rows: Sequence[dict[str, Any]], columns: Sequence[tuple[str, str, str]]) -> str:
    """Fixed-width text table; ``columns`` are ``(key, header, format)``."""
    cells = [[h for _, h, _ in columns]]
    for r in rows:
        line = []
        for k, _, fmt in columns:
            v = r.get(k, "")
            if v is None or v == "":
                line.append("–")
            elif isinstance(v, str):
                line.append(v)
            else:
                try:
                    line.append(format(v, fmt))
                except (TypeError, ValueError):
                    line.append(str(v))
        cells.append(line)
    widths = [max(len(c[i]) for c in cells) for i in range(len(columns))]
    return "\n".join("  ".join(c[i].rjust(widths[i]) for i in range(len(columns))) for c in cells)


class quiet:
    """Context manager silencing warnings (resolution warnings of deliberately coarse runs)."""

    def __enter__(self) -> None:
        self._cm = warnings.catch_warnings()
        self._cm.__enter__()
        warnings.simplefilter("ignore")

    def __exit__(self, *exc: Any) -> None:
        self._cm.__exit__(*exc)


def loglog_plot(path: Path, series: dict[str, tuple[Sequence[float], Sequence[float]]],
                xlabel: str, ylabel: str, title: str, subtitle: str = "") -> Path | None:
    """Log–log scatter/line plot of several ``name → (x, y)`` series (matplotlib, Agg)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover
        return None
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    markers = "osD^vP*X"
    for i, (name, (x, y)) in enumerate(series.items()):
        x, y = np.asarray(x, float), np.asarray(y, float)
        ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
        if ok.any():
            ax.loglog(x[ok], y[ok], marker=markers[i % len(markers)], ls="-" if ok.sum() > 1 else "",
                      label=name, alpha=0.85)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    if subtitle:
        fig.text(0.01, 0.005, subtitle, fontsize=6, ha="left", va="bottom")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    RESULTS.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
