"""Print each peer's runtime and plateau error on the benchmark quartic scene.

Run from the repository root: ``python benchmarks/peers/demo_peers.py [--quick]``.
Errors are relative to the linear-kinetics formula ``p_t + η v I/[λ]²`` and to the exact
quartic travelling wave (they differ by 1.4e-4 on this scene).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from benchmarks.peers import (  # noqa: E402
    PEERS,
    plateau,
    plateau_formula,
    plateau_travelling_wave,
    quartic_scene,
)

#: (peer, cells, rtol, keyword arguments) of the demo.
RUNS = {
    "mol_scipy": [(100, 1e-4, {}), (200, 1e-4, {}), (400, 1e-5, {})],
    "fipy": [(100, 1e-3, {}), (200, 1e-3, {}), (400, 1e-3, {})],
    "pypde": [(100, 1e-4, {}), (200, 1e-4, {}), (400, 1e-4, {})],
}


def main(argv: list[str] | None = None) -> int:
    """Run the demo; ``--quick`` keeps the first resolution of each peer only."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--peers", default=",".join(RUNS))
    args = ap.parse_args(argv)
    P = quartic_scene()
    form, tw = plateau_formula(P), plateau_travelling_wave(P)
    print(f"scene: quartic k=100, λ_H=0.8, λ_L=1, p_t={P.p_t}, κ={P.kappa:.4g}, η={P.eta}, "
          f"v={P.v:.4g}, δ=L/{P.L / P.interface_width:.0f}, t_end={P.t_end:.4g}")
    print(f"plateau: formula {form:.6f}, travelling wave {tw:.6f}")
    print(f"{'peer':10s} {'cells':>6s} {'rtol':>7s} {'runtime/s':>10s} {'compile/s':>10s} "
          f"{'plateau':>9s} {'err_formula':>12s} {'err_tw':>10s}")
    for name in args.peers.split(","):
        runs = RUNS[name][:1] if args.quick else RUNS[name]
        for cells, rtol, kw in runs:
            try:
                r = PEERS[name](P, cells, rtol, **kw)
            except ImportError as exc:
                print(f"{name:10s} skipped: {exc}")
                break
            pl = plateau(r.time, r.ram_pressure, front=r.front_position, L=P.L)
            print(f"{name:10s} {cells:6d} {rtol:7.0e} {r.runtime:10.3f} {r.compile_time:10.2f} "
                  f"{pl:9.6f} {(pl - form) / form:+12.2e} {(pl - tw) / tw:+10.2e}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
