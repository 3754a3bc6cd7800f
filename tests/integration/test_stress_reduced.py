"""The reduced stability stress matrix (benchmarks/bench_stress.py, ``REDUCED``) in CI.

Every run either converges (mass to 1e-10, energy residual ≤ 1e-2 of the ram work, plateau
within 3 % of the exact travelling wave where it applies) or stops with a clear reason; none
returns NaN/inf or a silently wrong (under-resolved and unwarned) answer. The wall-friction
case gets a 400-step budget here (it stops with ``max_steps``); ``make bench`` runs the full one.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import bench_stress  # noqa: E402

CASES = [c for c in bench_stress.CASES if c["name"] in bench_stress.REDUCED]


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_stress_case(case: dict) -> None:
    extra = {"numerics.max_steps": 400} if case["axis"] == "wall friction" else None
    row = bench_stress.run_case(case, 400, extra)
    assert row["finite"], row
    assert not row["verdict"].startswith("FAIL"), row
    assert row["verdict"] in ("converged", "stopped")
    if row["verdict"] == "stopped":
        assert row["stop_reason"], row
    else:
        assert row["mass_error"] <= bench_stress.MASS_TOL
    if case["name"] == "base":  # the reference case must be checked against theory
        assert row["plateau_err"] is not None and row["plateau_err"] < bench_stress.PLATEAU_TOL
