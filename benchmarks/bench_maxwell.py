"""Benchmark of the Maxwell construction: median time and max error against closed forms.

Single calls (TwoParabola, Quartic, RingBuckling) and vectorised batches of 10, 10², 10³, 10⁴
(TwoParabola with unequal moduli against ``closed_form()``; RingBuckling p_f sweep against
``p_t(p_f) = p_t(0) + p_f``). Prints a table and writes ``benchmarks/results/bench_maxwell.json``.
Run: ``python benchmarks/bench_maxwell.py``.
"""

from __future__ import annotations

from common import cpu_model as _cpu  # first: it pins BLAS threads before numpy loads

import json
import platform
import statistics
import time
from pathlib import Path

import numpy as np

import phasefront as pf
from phasefront.energy import Quartic, RingBuckling, TwoParabola


def _median_time(f, repeat: int) -> float:  # type: ignore[no-untyped-def]
    f()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> dict:
    rows = []
    tp = TwoParabola(a=1.0, b=0.8, c=0.01, modulus=1.0, modulus_H=3.0)
    q = Quartic(k=2.0, l1=0.8, l2=1.0, m=-0.05)

    def err_tp(e, r):  # type: ignore[no-untyped-def]
        L, H, p = e.closed_form()
        return float(max(np.max(np.abs(r.lam_L - L)), np.max(np.abs(r.lam_H - H)),
                         np.max(np.abs(r.p_t - p))))

    def err_q(e, r):  # type: ignore[no-untyped-def]
        L, H, p = e.closed_form()
        sL, sH, pL, pH = e.spinodals()
        return float(max(abs(r.lam_L - L), abs(r.lam_H - H), abs(r.p_t - p),
                         abs(r.lam_spinodal_L - sL), abs(r.lam_spinodal_H - sH),
                         abs(r.p_spinodal_L - pL), abs(r.p_spinodal_H - pH)))

    base = pf.maxwell(RingBuckling(p_f=0.0))
    for name, e, err in (("single TwoParabola (unequal moduli)", tp, err_tp),
                         ("single Quartic (incl. spinodals)", q, err_q),
                         ("single RingBuckling", RingBuckling(),
                          lambda e, r: abs(r.p_t - (base.p_t + 1.9e3)))):
        r = pf.maxwell(e)
        rows.append(dict(case=name, batch=1, median_s=_median_time(lambda: pf.maxwell(e), 30),
                         max_error=err(e, r)))
    for n in (10, 100, 1000, 10000):
        e = TwoParabola(a=1.0, b=np.linspace(0.6, 0.85, n), c=np.linspace(-0.01, 0.004, n),
                        modulus=1.0, modulus_H=np.linspace(0.5, 2.0, n), lam_min=0.3,
                        lam_max=1.3)
        r = pf.maxwell(e)
        rows.append(dict(case="batch TwoParabola", batch=n,
                         median_s=_median_time(lambda: pf.maxwell(e), 5), max_error=err_tp(e, r)))
        p_f = np.linspace(0.0, 3e3, n)
        e = RingBuckling(p_f=p_f, W_b=150.0 + 0 * p_f)
        r = pf.maxwell(e)
        rows.append(dict(case="batch RingBuckling (p_f sweep)", batch=n,
                         median_s=_median_time(lambda: pf.maxwell(e), 5),
                         max_error=float(np.max(np.abs(r.p_t - (base.p_t + p_f))))))
    machine = dict(platform=platform.platform(), python=platform.python_version(), cpu=_cpu(),
                   numpy=np.__version__)
    print(f"machine: {machine}")
    print(f"{'case':40s} {'batch':>6s} {'median [ms]':>12s} {'per member [µs]':>16s} {'max error':>10s}")
    for row in rows:
        print(f"{row['case']:40s} {row['batch']:6d} {1e3 * row['median_s']:12.3f} "
              f"{1e6 * row['median_s'] / row['batch']:16.1f} {row['max_error']:10.2e}")
    out = Path(__file__).parent / "results"
    out.mkdir(exist_ok=True)
    result = dict(machine=machine, rows=rows)
    (out / "bench_maxwell.json").write_text(json.dumps(result, indent=2))
    return result


if __name__ == "__main__":
    main()
