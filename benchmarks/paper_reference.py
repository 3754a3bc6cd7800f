"""The paper cell against its uniform-mesh reference (issue 15, item 3): records and metrics.

A *record* is what the comparison needs of one run of ``scenes/paper_cell.toml``, as a dict of
numpy arrays (saved as a compressed ``.npz``):

- ``h_<column>`` — every history column (one entry per accepted step and the initial state);
- ``snap_t`` (K,) — snapshot times (s); ``x`` (nx,) — lateral positions of the node lines (m);
  ``depth`` (K, nx) — current front depth below the ram on each line (m, 0 where the line has
  no H at the ram; :func:`phasefront.diagnostics.roughness.front_profile`); ``through``
  (K, nx) — whether the line is H down to the bottom.

Metrics (:func:`compare`), all *after nucleation* — ram displacement ``d ≥ d_n``, the later of
the two runs' first displacement with ``front_position > 0``:

- ram and bottom pressure as functions of ``d``: ``|p(d) − p_ref(d)| / |p_ref(d)|`` at the run's
  accepted steps (the reference, the finer history, linearly interpolated), median and max;
  targets 1 % and 3 %;
- width-averaged front depth (history ``front_position``) at the same points: max
  ``|x_f − x_f,ref|``, target 2 mm;
- roughness, the lateral standard deviation ``s(t)`` of the depth: ``|s − s_ref| / s_ref`` at the
  run's snapshot times where the front is *well inside* the cell in both runs (complete: every
  line has H at the ram and none is H through; width-averaged depth ≥ ``inside`` and deepest
  point ≤ height − ``inside``), the reference linearly interpolated in time; median, target 20 %.

The functions take records, so any mesh (uniform, anisotropic, front-following) compares alike.
"""

from __future__ import annotations

import json
import math
import subprocess
import time
import tomllib
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "scenes" / "paper_cell.toml"
REFERENCE_DIR = ROOT / "benchmarks" / "reference"
REFERENCE = REFERENCE_DIR / "paper_cell_150x150.npz"

#: Targets of issue 15, item 3 (relative, relative, m, relative).
TARGETS = {"pressure_median": 0.01, "pressure_max": 0.03, "front_max": 2e-3,
           "roughness_median": 0.20}

Record = dict[str, np.ndarray]


# --------------------------------------------------------------------------------------------
# running and recording


def scene_dict(elements: int, lateral: int | None = None,
               settings: list[tuple[str, str, object]] | None = None,
               every: float | None = None) -> dict[str, Any]:
    """The shipped paper cell at ``elements`` (height) × ``lateral`` (width) elements, no files
    (``[output]`` emptied; ``every`` s between snapshots, default the driver's 1/50 of the run),
    with ``section.key = value`` overrides applied last."""
    d = tomllib.loads(SCENE.read_text())
    d["geometry"].update(elements=int(elements),
                         lateral_elements=int(lateral if lateral is not None else elements))
    d["output"] = {} if every is None else {"every": float(every)}
    for section, key, value in settings or []:
        d.setdefault(section, {})[key] = value
    return d


def record_of(result: Any) -> Record:
    """The :data:`Record` of a 2D cell :class:`~phasefront.result.Result`."""
    from phasefront.diagnostics.roughness import _level, front_profile

    rec: Record = {f"h_{k}": np.asarray(v, dtype=float) for k, v in result.history.items()}
    level = _level(result)
    xs, ds, th, ts = [], [], [], []
    for s in result.snapshots:
        x, d, through = front_profile(s, level)
        xs.append(x)
        ds.append(d)
        th.append(through)
        ts.append(s.time)
    if len({x.size for x in xs}) > 1:  # a re-gridded mesh with changing node lines
        x0 = np.linspace(xs[0][0], xs[0][-1], max(x.size for x in xs))
        ds = [np.interp(x0, x, d) for x, d in zip(xs, ds)]
        th = [np.interp(x0, x, t.astype(float)) > 0.5 for x, t in zip(xs, th)]
        xs = [x0]
    rec.update(snap_t=np.asarray(ts, float), x=np.asarray(xs[0], float),
               depth=np.asarray(ds, float), through=np.asarray(th, bool))
    rec["height"] = np.asarray(float(result.scene.geometry.height))
    # unknowns u_x, u_y, θ per node (plane/dofs.py); the largest mesh of the run
    rec["dofs"] = np.asarray(3 * max(np.asarray(s["X"]).shape[0] for s in result.snapshots))
    return rec


def save_record(path: Path, rec: Record) -> None:
    """Compressed ``.npz`` of a record (float64 history, float32 depths: 0.1 µm is plenty)."""
    out = dict(rec)
    out["depth"] = rec["depth"].astype(np.float32)
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **out)


def load_record(path: Path = REFERENCE) -> Record:
    with np.load(path) as z:
        rec = {k: z[k] for k in z.files}
    rec["depth"] = rec["depth"].astype(float)
    return rec


def record_from_history_csv(path: Path, height: float = 0.2) -> Record:
    """A history-only record from a run directory's ``history.csv`` (e.g. a reference still
    running): no snapshots, so :func:`compare` gives no roughness figures."""
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    cols, data = rows[0], np.array([[float(v) for v in r] for r in rows[1:] if len(r) == len(rows[0])])
    rec: Record = {f"h_{c}": data[:, i] for i, c in enumerate(cols)}
    rec.update(snap_t=np.zeros(0), x=np.zeros(0), depth=np.zeros((0, 0)),
               through=np.zeros((0, 0), bool), height=np.asarray(height), dofs=np.asarray(0))
    return rec


def git_commit() -> str:
    try:
        return subprocess.check_output(["git", "rev-parse", "HEAD"], cwd=ROOT, text=True).strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def peak_rss_mb() -> float:
    """Peak resident set size of this process (MiB, ``VmHWM``)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return float(line.split()[1]) / 1024.0
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def run_scene(d: dict[str, Any], directory: str | None = None,
              progress: bool = False) -> tuple[Any, dict[str, Any]]:
    """Run a scene dict; ``(result, cost)`` with wall and CPU time (s), peak RSS (MiB), steps."""
    import warnings

    import phasefront as pf

    t0, c0 = time.perf_counter(), time.process_time()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # coarse meshes under-resolve the interface
        r = pf.run(d, progress=progress, directory=directory)
    cost = {"wall_s": time.perf_counter() - t0, "cpu_s": time.process_time() - c0,
            "rss_mb": peak_rss_mb(), "completed": bool(r.completed), "stop_reason": r.stop_reason,
            "steps": int(r.stats.get("accepted", len(r.history["time"]) - 1)),
            "rejected": int(r.stats.get("rejected", 0)),
            "failures": int(r.stats.get("failures", 0)),
            "newton_iterations": int(r.stats.get("newton_iterations",
                                                 r.history["newton_iterations"].sum())),
            "runtime_s": float(r.runtime)}
    return r, cost


# --------------------------------------------------------------------------------------------
# metrics


def nucleation_displacement(rec: Record) -> float:
    """Ram displacement (m) at the first step with a front (``front_position > 0``); inf if none."""
    hit = np.flatnonzero(rec["h_front_position"] > 0.0)
    return float(rec["h_ram_displacement"][hit[0]]) if hit.size else math.inf


def relative_difference(d: np.ndarray, y: np.ndarray, d_ref: np.ndarray,
                        y_ref: np.ndarray) -> np.ndarray:
    """``|y − y_ref(d)| / |y_ref(d)|`` at the points ``d`` (``y_ref`` linear in ``d_ref``)."""
    yr = np.interp(d, d_ref, y_ref)
    return np.abs(y - yr) / np.maximum(np.abs(yr), 1e-300)


def lateral_std(rec: Record) -> np.ndarray:
    """Lateral standard deviation of the front depth at each snapshot (m)."""
    return np.std(rec["depth"], axis=1)


def inside_mask(rec: Record, inside: float) -> np.ndarray:
    """Snapshots whose front is complete and well inside the cell (see the module docstring)."""
    D = rec["depth"]
    height = float(rec["height"])
    complete = np.all(D > 0.0, axis=1) & ~np.any(rec["through"], axis=1)
    return complete & (D.mean(axis=1) >= inside) & (D.max(axis=1) <= height - inside)


@dataclass(frozen=True)
class Accuracy:
    """The item-3 figures of one run against the reference (relative; front in m)."""

    nucleation_displacement: float
    nucleation_displacement_ref: float
    points: int
    ram_median: float
    ram_max: float
    bottom_median: float
    bottom_max: float
    front_max: float
    roughness_times: int
    roughness_median: float
    roughness_max: float
    std_ref_median: float

    def passes(self) -> dict[str, bool]:
        """Pass/fail of each target (NaN fails)."""
        t = TARGETS
        return {"ram_median": self.ram_median <= t["pressure_median"],
                "ram_max": self.ram_max <= t["pressure_max"],
                "bottom_median": self.bottom_median <= t["pressure_median"],
                "bottom_max": self.bottom_max <= t["pressure_max"],
                "front_max": self.front_max <= t["front_max"],
                "roughness_median": self.roughness_median <= t["roughness_median"]}

    def as_dict(self) -> dict[str, Any]:
        return {**asdict(self), "pass": self.passes()}

    def lines(self) -> list[str]:
        ok = self.passes()

        def m(key: str) -> str:
            return "pass" if ok[key] else "FAIL"

        return [
            f"after nucleation (d ≥ {self.nucleation_displacement * 1e3:.3f} mm; reference "
            f"nucleates at {self.nucleation_displacement_ref * 1e3:.3f} mm), {self.points} steps:",
            f"  ram pressure    rel. diff median {self.ram_median:.2%} [{m('ram_median')} ≤ 1 %]"
            f"  max {self.ram_max:.2%} [{m('ram_max')} ≤ 3 %]",
            f"  bottom pressure rel. diff median {self.bottom_median:.2%} [{m('bottom_median')} "
            f"≤ 1 %]  max {self.bottom_max:.2%} [{m('bottom_max')} ≤ 3 %]",
            f"  width-averaged front depth max |diff| {self.front_max * 1e3:.2f} mm "
            f"[{m('front_max')} ≤ 2 mm]",
            f"  roughness (lateral std of the depth; reference median "
            f"{self.std_ref_median * 1e3:.2f} mm) rel. diff median {self.roughness_median:.1%} "
            f"[{m('roughness_median')} ≤ 20 %]  max {self.roughness_max:.1%} over "
            f"{self.roughness_times} snapshots"]


def _bracket_ok(t: np.ndarray, t_ref: np.ndarray, ok_ref: np.ndarray) -> np.ndarray:
    """Whether ``ok_ref`` holds at the reference snapshot(s) a time ``t`` is interpolated from:
    the coinciding one, or both neighbours."""
    j = np.clip(np.searchsorted(t_ref, t), 0, t_ref.size - 1)
    same = np.isclose(t, t_ref[j], rtol=1e-9, atol=1e-12)
    prev = np.maximum(j - 1, 0)
    return np.where(same, ok_ref[j], ok_ref[j] & ok_ref[prev] & (j > 0))


def compare(rec: Record, ref: Record, inside: float = 0.01, after: float = 0.0) -> Accuracy:
    """The item-3 figures of ``rec`` against ``ref`` (module docstring); ``inside`` m.

    ``after`` (m): start the pressure and front comparison this much ram travel after the later
    nucleation instead (a diagnostic separating the nucleation transient; the target is 0)."""
    dn_ref = nucleation_displacement(ref)
    dn = max(nucleation_displacement(rec), dn_ref) + after
    d = rec["h_ram_displacement"]
    d_ref = ref["h_ram_displacement"]
    sel = (d >= dn) & (d <= d_ref[-1])
    nan = float("nan")

    def stats(col: str) -> tuple[float, float]:
        if not sel.any():
            return nan, nan
        e = relative_difference(d[sel], rec[col][sel], d_ref, ref[col])
        return float(np.median(e)), float(np.max(e))

    ram = stats("h_ram_pressure")
    bottom = stats("h_bottom_pressure")
    front = (float(np.max(np.abs(rec["h_front_position"][sel] - np.interp(
        d[sel], d_ref, ref["h_front_position"])))) if sel.any() else nan)
    # roughness at the run's snapshot times inside the reference's span, both fronts inside
    t, t_ref = rec["snap_t"], ref["snap_t"]
    ok_ref = inside_mask(ref, inside) if t_ref.size else np.zeros(0, bool)
    s_ref_all = lateral_std(ref) if t_ref.size else np.zeros(0)
    use = np.zeros(t.size, bool)
    if t_ref.size:
        use = inside_mask(rec, inside) & (t >= t_ref[0]) & (t <= t_ref[-1])
        use &= _bracket_ok(t, t_ref, ok_ref)
    if use.any():
        s_ref = np.interp(t[use], t_ref, s_ref_all)
        e = np.abs(lateral_std(rec)[use] - s_ref) / np.maximum(s_ref, 1e-300)
        rough = (float(np.median(e)), float(np.max(e)), float(np.median(s_ref)))
    else:
        rough = (nan, nan, nan)
    return Accuracy(dn, dn_ref, int(sel.sum()), *ram, *bottom, front, int(use.sum()), *rough)


def tongue_lines(rec: Record, every: int = 10) -> list[str]:
    """A few rows of the front's statistics over time (mean, std, range of the depth, mm)."""
    D = rec["depth"]
    out = ["  t (s)  mean (mm)  std (mm)  range (mm)"]
    for k in range(0, D.shape[0], every):
        out.append(f"  {rec['snap_t'][k]:5.1f}  {D[k].mean() * 1e3:9.2f}  {D[k].std() * 1e3:8.2f}"
                   f"  {np.ptp(D[k]) * 1e3:10.2f}")
    return out


def tongue_table(rec: Record) -> dict[str, list[float]]:
    """Time (s) and the front depth's width average, lateral std and range (m) per snapshot."""
    D = rec["depth"]
    return {"time": rec["snap_t"].tolist(), "mean": D.mean(axis=1).tolist(),
            "std": D.std(axis=1).tolist(), "range": np.ptp(D, axis=1).tolist()}


def write_meta(path: Path, payload: dict[str, Any]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(payload, indent=1, default=str) + "\n")
