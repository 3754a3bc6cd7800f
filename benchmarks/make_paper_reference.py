"""Run the paper cell's uniform-mesh reference once and store it (issue 15, item 3).

Usage: ``python benchmarks/make_paper_reference.py [--elements 150] [--lateral 150]
[--every 0.44] [--out benchmarks/reference/paper_cell_150x150.npz] [--directory out/ref]``.
Runs ``scenes/paper_cell.toml`` as shipped (no VTK or plots; snapshots every ``--every`` s, a
divisor of the default 1/50 of the stroke so the comparison's snapshot times are among the
reference's), then writes the record (:mod:`paper_reference`: history, front depth across the
width at every snapshot) as ``.npz`` and a ``.json`` beside it with the scene, commit, machine,
wall/CPU time, peak RSS, steps and Newton iterations. ``--directory`` keeps the run's
``history.csv`` and checkpoint (progress; resumable).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402  (thread variables before numpy; explicit settings win)
import paper_reference as pr  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elements", type=int, default=150)
    ap.add_argument("--lateral", type=int, default=None)
    ap.add_argument("--every", type=float, default=0.44, help="s between snapshots")
    ap.add_argument("--out", type=Path, default=pr.REFERENCE)
    ap.add_argument("--directory", default=None, help="run directory (history.csv, checkpoint)")
    ap.add_argument("--progress", action="store_true")
    a = ap.parse_args()
    d = pr.scene_dict(a.elements, a.lateral, every=a.every)
    if a.directory:
        d["output"]["directory"] = a.directory
    print(common.machine_line(), flush=True)
    machine = common.machine()
    commit = pr.git_commit()  # at the start: the code that ran
    r, cost = pr.run_scene(d, progress=a.progress)
    rec = pr.record_of(r)
    pr.save_record(a.out, rec)
    meta = {"scene": d, "commit": commit, "machine": machine,
            "machine_end": {"load_average": os.getloadavg()}, **cost,
            "snapshots": int(rec["snap_t"].size), "lateral_lines": int(rec["x"].size),
            "summary": r.summary(), "warnings": r.warnings}
    pr.write_meta(a.out.with_suffix(".json"), meta)
    print(f"reference {a.elements} × {a.lateral or a.elements}: {cost}", flush=True)
    print(f"wrote {a.out} ({a.out.stat().st_size / 1024:.0f} kB) and its .json", flush=True)


if __name__ == "__main__":
    main()
