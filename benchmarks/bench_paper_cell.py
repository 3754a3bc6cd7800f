"""The shipped paper cell against its uniform-mesh reference (issue 15, items 3 and 4).

Usage: ``python benchmarks/bench_paper_cell.py [--elements 150] [--lateral N]
[--set section.key=<TOML value> ...] [--reference benchmarks/reference/paper_cell_150x150.npz]
[--record out.npz] [--compare run.npz]``. Runs ``scenes/paper_cell.toml`` (``--elements``
along the height × ``--lateral`` across, default the shipped 150 × 150; no files) through its
whole stroke and prints wall and CPU time, peak memory, steps, Newton iterations, the tongue
statistics (the front depth's width average, lateral standard deviation and range over time)
and the accuracy figures of item 3 against the stored reference with pass/fail
(:mod:`paper_reference`). ``--record`` saves this run's record (to compare later or elsewhere);
``--compare run.npz`` compares a saved record without running; ``--reference history.csv``
compares against a run directory's history (a reference still running: the pressures and the
front over the span it has reached, no roughness). Saves
``benchmarks/results/bench_paper_cell.json``. Exit status 0 whether or not the targets pass.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402  (thread variables before numpy)
import paper_reference as pr  # noqa: E402
from bench_plane import parse_setting  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elements", type=int, default=None, help="along the height (shipped 150)")
    ap.add_argument("--lateral", type=int, default=None, help="across (default = --elements)")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    ap.add_argument("--reference", type=Path, default=pr.REFERENCE)
    ap.add_argument("--record", type=Path, default=None, help="save this run's record (.npz)")
    ap.add_argument("--compare", type=Path, default=None, help="a saved record: no run")
    ap.add_argument("--inside", type=float, default=0.01,
                    help="roughness: front at least this far (m) from the ram and the bottom")
    ap.add_argument("--after", type=float, default=0.0,
                    help="diagnostic: also compare from this much ram travel (m) after nucleation")
    ap.add_argument("--name", default="bench_paper_cell", help="results JSON name")
    a = ap.parse_args(argv)
    print(common.machine_line(), flush=True)
    payload: dict[str, object] = {"machine": common.machine()}
    if a.compare is not None:
        rec = pr.load_record(a.compare)
        label = str(a.compare)
    else:
        import tomllib

        shipped = tomllib.loads(pr.SCENE.read_text())["geometry"]
        n = a.elements or int(shipped["elements"])
        m = a.lateral or (n if a.elements else int(shipped.get("lateral_elements", n)))
        settings = [parse_setting(t) for t in a.set]
        d = pr.scene_dict(n, m, settings)
        r, cost = pr.run_scene(d)
        rec = pr.record_of(r)
        if a.record is not None:
            pr.save_record(a.record, rec)
        label = f"paper cell {n} × {m}" + "".join(f" {s}" for s in a.set)
        dofs = int(rec["dofs"])
        print(f"{label}, {dofs} dofs: wall {cost['wall_s']:.1f} s, CPU {cost['cpu_s']:.1f} s, peak RSS "
              f"{cost['rss_mb']:.0f} MiB, {cost['steps']} steps ({cost['rejected']} rejected, "
              f"{cost['failures']} failures), {cost['newton_iterations']} Newton iterations, "
              f"{cost['stop_reason']}", flush=True)
        payload.update(scene=d, elements=n, lateral=m, settings=a.set, cost=cost, ndof=dofs,
                       tongues=pr.tongue_table(rec))
    print("tongue statistics (front depth across the width):")
    print("\n".join(pr.tongue_lines(rec, max(1, rec["snap_t"].size // 10))))
    if not a.reference.exists():
        print(f"no reference at {a.reference}: run benchmarks/make_paper_reference.py")
        common.save_json(a.name, payload)
        return 0
    ref = (pr.record_from_history_csv(a.reference) if a.reference.suffix == ".csv"
           else pr.load_record(a.reference))  # a history.csv: a partial reference, no roughness
    acc = pr.compare(rec, ref, inside=a.inside)
    print(f"{label} against {a.reference.name}:")
    print("\n".join(acc.lines()), flush=True)
    payload["accuracy"] = acc.as_dict()
    if a.after > 0:
        late = pr.compare(rec, ref, inside=a.inside, after=a.after)
        print(f"the same from {a.after * 1e3:.1f} mm of ram travel after nucleation (diagnostic):")
        print("\n".join(late.lines()[1:-1]), flush=True)
        payload["accuracy_after"] = {"after": a.after, **late.as_dict()}
    common.save_json(a.name, payload)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
