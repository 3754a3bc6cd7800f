"""The time-error norm in 2D (``numerics.error_norm``; stepping/time_error.py).

The shipped paper cell (plates, side walls, friction resistance, heterogeneity) at 16 × 16
through nucleation (12 s, a quarter of the cell transformed), against the same run at a 10×
tighter tolerance (max norm, rtol 2e-4). With the max norm the step is set by single
quadrature points (a slider starting to slip, a point nucleating); the area-weighted rms lets
those pass and takes fewer steps at a bounded loss of accuracy.

Measured here (2-core VM): max 105 steps, ram-pressure error 0.05 % (max over the history);
rms 64 steps, 0.19 % in the ram and 0.6 % in the bottom pressure. The bounds below are ~3× the
measured errors (the difference between two converged step sequences of a history with
nucleation events); at 40 × 40 over the whole stroke the rms run took 143 steps instead of
182 with transient errors of 1.4 % against 0.7 % (README, 2D section).
"""

from __future__ import annotations

import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest

import phasefront as pf

pytestmark = pytest.mark.verification

SCENE = Path(__file__).resolve().parents[2] / "scenes" / "paper_cell.toml"


def run_cell(**numerics: object) -> pf.Result:
    d = tomllib.loads(SCENE.read_text())
    d["geometry"].update(elements=16, lateral_elements=16)
    d["ram"]["stroke"] = 0.012
    d["output"] = {}
    d["numerics"] = dict(numerics)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the coarse mesh warns on resolution
        r = pf.run(d, progress=False)
    assert r.completed, r.stop_reason
    return r


@pytest.fixture(scope="module")
def reference() -> pf.Result:
    return run_cell(rtol=2e-4)


def errors(r: pf.Result, ref: pf.Result) -> tuple[float, float]:
    out = []
    for key in ("ram_pressure", "bottom_pressure"):
        p_ref = np.interp(r.history["time"], ref.history["time"], ref.history[key])
        out.append(float(np.max(np.abs(r.history[key] - p_ref)) / np.max(np.abs(p_ref))))
    return out[0], out[1]


def test_max_and_rms_time_errors_against_a_tight_reference(reference):
    assert reference.history["alpha"][-1] > 0.1  # nucleated: the events are in the window
    fine = run_cell()
    e_ram, e_bot = errors(fine, reference)
    assert e_ram < 2e-3 and e_bot < 2e-3, (e_ram, e_bot)
    fast = run_cell(error_norm="rms")
    e_ram, e_bot = errors(fast, reference)
    assert e_ram < 6e-3 and e_bot < 2e-2, (e_ram, e_bot)
    assert len(fast.history["time"]) < 0.8 * len(fine.history["time"])
    assert fast.history["alpha"][-1] == pytest.approx(reference.history["alpha"][-1], abs=0.01)
