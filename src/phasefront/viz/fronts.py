"""The 2D front across the width: its depth ``d(x)`` at several times and its roughness.

:func:`plot_front_depths` draws ``d(x)`` (mm below the current ram face, ram on top) at a few
snapshot times; :func:`plot_roughness` the lateral standard deviation and range of ``d`` over
time (:mod:`phasefront.diagnostics.roughness`). :func:`write_front_outputs` writes the figure
``front_depth.png`` and the tables ``front_depth.csv`` (``time, x, depth``: s, m, m, one row
per node line and snapshot) and ``tongues.csv`` (``time, mean, std, range, tongue_width,
complete``: s, m, m, m, m, 0/1). Matplotlib is imported inside the functions only.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["plot_front_depths", "plot_roughness", "write_front_outputs", "depth_times"]


def depth_times(result: Any, count: int = 6) -> list[float]:
    """Up to ``count`` snapshot times spread over the span where the front is fully formed and
    inside the cell (s)."""
    from ..diagnostics.roughness import roughness_history

    stats = [s for s in roughness_history(result) if s.complete]
    if not stats:
        return []
    idx = np.unique(np.linspace(0, len(stats) - 1, min(count, len(stats))).round().astype(int))
    return [stats[i].time for i in idx]


def plot_front_depths(result: Any, ax: Any = None, times: Any = None) -> Any:
    """Front depth below the ram (mm, down) against the lateral position (mm) at ``times`` (s;
    default :func:`depth_times`). Returns the axes."""
    from ..diagnostics.roughness import front_depth_table

    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    times = depth_times(result) if times is None else list(times)
    if times:
        x, t, D = front_depth_table(result, times)
        for k in range(t.size):
            ax.plot(1e3 * x, 1e3 * D[k], color=f"C{k % 10}", lw=1.4,
                    label=f"t = {t[k]:.3g} s, std {1e3 * np.std(D[k]):.2g} mm")
        ax.legend(loc="best", fontsize=7)
    ax.invert_yaxis()  # the ram on top
    ax.set_xlabel("lateral position $x$ (mm)")
    ax.set_ylabel("front depth below the ram (mm)")
    ax.set_title("Front across the width")
    return ax


def plot_roughness(result: Any, ax: Any = None) -> Any:
    """Lateral standard deviation and range of the front depth (mm) against time (s), and the
    tongue width (mm, right axis). Returns the axes."""
    from ..diagnostics.roughness import roughness_history

    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    stats = [s for s in roughness_history(result) if s.complete]
    t = np.array([s.time for s in stats])
    ax.plot(t, [1e3 * s.std for s in stats], "o-", color="C0", ms=3, label="std of depth")
    ax.plot(t, [1e3 * s.range for s in stats], "s--", color="C1", ms=3, label="range of depth")
    ax.set_xlabel("time $t$ (s)")
    ax.set_ylabel("front depth spread (mm)")
    ax.set_ylim(bottom=0.0)
    right = ax.twinx()
    right.plot(t, [1e3 * s.tongue_width for s in stats], "^:", color="C2", ms=3,
               label="tongue width")
    right.set_ylabel("tongue width (mm)", color="C2")
    right.set_ylim(bottom=0.0)
    lines = ax.get_legend_handles_labels()
    more = right.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], loc="best", fontsize=7)
    ax.set_title("Roughness of the front")
    return ax


def write_front_outputs(result: Any, directory: str | Path, dpi: int = 110) -> list[Path]:
    """Write ``front_depth.png``, ``front_depth.csv`` and ``tongues.csv`` (see the module
    docstring) into ``directory``; returns their paths (none without snapshots or without a
    transformation)."""
    from matplotlib.figure import Figure

    from ..diagnostics.roughness import front_depth_table, has_phases, roughness_history
    from ..io.atomic import atomic_write_bytes, atomic_write_text

    if not result.snapshots or not has_phases(result):
        return []

    out = Path(directory)
    x, t, D = front_depth_table(result)
    rows = [f"{tk:.9g},{xi:.9g},{d:.9g}" for tk, Dk in zip(t, D) for xi, d in zip(x, Dk)]
    written = [atomic_write_text(out / "front_depth.csv",
                                 "time,x,depth\n" + "\n".join(rows) + "\n")]
    stats = roughness_history(result)
    lines = ["time,mean,std,range,tongue_width,complete"] + [
        f"{s.time:.9g},{s.mean:.9g},{s.std:.9g},{s.range:.9g},{s.tongue_width:.9g},"
        f"{int(s.complete)}"
        for s in stats]
    written.append(atomic_write_text(out / "tongues.csv", "\n".join(lines) + "\n"))
    fig = Figure(figsize=(11, 4.2), constrained_layout=True)
    left, right = fig.subplots(1, 2)
    plot_front_depths(result, ax=left)
    plot_roughness(result, ax=right)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    written.insert(0, atomic_write_bytes(out / "front_depth.png", buf.getvalue()))
    return written
