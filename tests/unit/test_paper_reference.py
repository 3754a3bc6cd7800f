"""The paper-cell reference comparison (benchmarks/paper_reference.py) on synthetic records."""

from __future__ import annotations

import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import paper_reference as pr  # noqa: E402

H = 0.2
V = 1e-3
D_NUC = 0.005


def synthetic(n_steps: int = 400, every: float = 0.44, nx: int = 151, amplitude: float = 2e-3,
              p_scale: float = 1.0, front_shift: float = 0.0, wavelength: float = 0.05,
              d_nuc: float = D_NUC) -> pr.Record:
    """A record with a front nucleating at ``d_nuc`` and sinusoidal tongues of ``amplitude``."""
    d = np.linspace(0.0, 0.044, n_steps + 1)
    t = d / V
    after = d >= d_nuc
    front = np.where(after, 0.02 + 3.0 * (d - d_nuc) + front_shift, 0.0)
    ram = 3000.0 + 4e5 * d
    rec: pr.Record = {"h_time": t, "h_ram_displacement": d,
                      "h_ram_pressure": np.where(after, p_scale, 1.0) * ram,
                      "h_bottom_pressure": np.where(after, p_scale, 1.0) * 0.5 * ram,
                      "h_front_position": front}
    st = np.arange(0.0, 44.0 + 1e-9, every)
    x = np.linspace(0.0, 0.2, nx)
    mean = np.interp(st, t, front)
    depth = mean[:, None] + amplitude * np.sin(2 * np.pi * x / wavelength)[None, :]
    depth = np.where(mean[:, None] > 0.0, depth, 0.0)
    rec.update(snap_t=st, x=x, depth=depth, through=np.zeros(depth.shape, bool),
               height=np.asarray(H), dofs=np.asarray(3 * nx * nx))
    return rec


def test_identical_records_agree_exactly() -> None:
    ref = synthetic()
    a = pr.compare(ref, ref)
    assert a.nucleation_displacement == pytest.approx(ref["h_ram_displacement"][
        np.flatnonzero(ref["h_front_position"] > 0)[0]])
    assert a.ram_max == 0.0 and a.bottom_max == 0.0 and a.front_max == 0.0
    assert a.roughness_max == pytest.approx(0.0, abs=1e-12)
    assert a.roughness_times > 50 and a.points > 300
    assert all(a.passes().values())


def test_pressure_difference_after_nucleation_is_measured() -> None:
    ref = synthetic()
    a = pr.compare(synthetic(p_scale=1.02), ref)
    assert a.ram_median == pytest.approx(0.02, rel=1e-9)
    assert a.bottom_max == pytest.approx(0.02, rel=1e-9)
    ok = a.passes()
    assert not ok["ram_median"] and ok["ram_max"] and not ok["bottom_median"]


def test_pressure_before_nucleation_is_ignored() -> None:
    ref = synthetic()
    run = synthetic()
    before = run["h_ram_displacement"] < D_NUC
    run["h_ram_pressure"] = np.where(before, 2.0, 1.0) * run["h_ram_pressure"]
    assert pr.compare(run, ref).ram_max == 0.0


def test_coarse_history_against_a_fine_reference() -> None:
    """The reference is interpolated at the run's steps: a coarser run of the same (piecewise
    linear) histories has no error."""
    ref = synthetic(n_steps=880)
    a = pr.compare(synthetic(n_steps=88, every=0.88), ref)
    assert a.ram_max < 1e-12 and a.front_max < 1e-12
    assert a.roughness_max < 1e-6 and a.roughness_times > 20


def test_front_depth_difference_in_metres() -> None:
    ref = synthetic()
    assert pr.compare(synthetic(front_shift=3e-3), ref).front_max == pytest.approx(3e-3)
    assert not pr.compare(synthetic(front_shift=3e-3), ref).passes()["front_max"]
    assert pr.compare(synthetic(front_shift=1e-3), ref).passes()["front_max"]


def test_smoothed_tongues_fail_the_roughness_target() -> None:
    ref = synthetic()
    a = pr.compare(synthetic(amplitude=1e-3), ref)  # half the tongue depth
    assert a.roughness_median == pytest.approx(0.5, rel=1e-6)
    assert not a.passes()["roughness_median"]
    # the same tongues sampled on a coarser lateral grid: nearly the same std
    b = pr.compare(synthetic(nx=61), ref)
    assert b.roughness_median < 0.02 and b.passes()["roughness_median"]


def test_roughness_only_where_the_front_is_well_inside() -> None:
    ref = synthetic()
    run = synthetic()
    k = 60
    run["through"][k, 3] = True  # the front reached the bottom on one line
    run["depth"][k + 1, 5] = 0.0  # one line without H at the ram
    mask = pr.inside_mask(run, 0.01)
    assert not mask[k] and not mask[k + 1] and mask[k + 2]
    # shallow fronts (< inside) are left out
    assert not np.any(mask[(run["depth"].mean(axis=1) < 0.01)])
    run["depth"][k] *= 3.0  # a wrong std at an excluded time does not count
    assert pr.compare(run, ref).roughness_max == pytest.approx(0.0, abs=1e-12)


def test_later_nucleation_starts_the_comparison_later() -> None:
    ref = synthetic()
    a = pr.compare(synthetic(d_nuc=0.008), ref)
    assert a.nucleation_displacement == pytest.approx(0.008, abs=0.044 / 400)
    assert a.nucleation_displacement_ref == pytest.approx(D_NUC, abs=0.044 / 400)
    assert a.front_max > 0.008  # 3 m/m × 3 mm later nucleation


def _fake_result(nx: int = 8, ny: int = 20) -> SimpleNamespace:
    """A 2D result with a flat front at depth 0.05 m except one line 0.01 m deeper."""
    from phasefront.result import Snapshot

    xs, ys = np.meshgrid(np.linspace(0, 0.2, nx + 1), np.linspace(0, H, ny + 1))
    X = np.column_stack([xs.ravel(), ys.ravel()])
    depth = np.full(X.shape[0], 0.05)
    depth[np.isclose(X[:, 0], 0.1)] = 0.06
    lam = np.where(H - X[:, 1] < depth, 0.7, 1.0)  # H (dense) near the ram
    snaps = [Snapshot(1.0, {"X": X, "lam": lam, "u": np.zeros_like(X)})]
    hist = {"time": np.array([0.0, 1.0]), "ram_displacement": np.array([0.0, 1e-3]),
            "ram_pressure": np.array([0.0, 1.0]), "bottom_pressure": np.array([0.0, 0.5]),
            "front_position": np.array([0.0, 0.05])}
    return SimpleNamespace(history=hist, snapshots=snaps,
                           maxwell=SimpleNamespace(lam_L=1.0, lam_H=0.7),
                           scene=SimpleNamespace(geometry=SimpleNamespace(height=H)))


def test_record_of_a_result(tmp_path: Path) -> None:
    rec = pr.record_of(_fake_result())
    assert rec["x"].shape == (9,) and rec["depth"].shape == (1, 9)
    assert int(rec["dofs"]) == 3 * 9 * 21
    d = rec["depth"][0]
    # the level crossing lies midway between the last H and the first L node (0.01 m apart)
    assert np.all(np.abs(d - np.where(np.isclose(rec["x"], 0.1), 0.06, 0.05)) <= 0.01)
    assert np.argmax(d) == 4 and d[4] - d[0] == pytest.approx(0.01)
    pr.save_record(tmp_path / "r.npz", rec)
    back = pr.load_record(tmp_path / "r.npz")
    assert np.allclose(back["depth"], rec["depth"], atol=1e-7)
    assert np.array_equal(back["h_ram_pressure"], rec["h_ram_pressure"])


def test_partial_history_reference(tmp_path: Path) -> None:
    """A reference's history.csv (no snapshots, part of the stroke): the pressures and the front
    over the span it covers, no roughness."""
    ref = synthetic()
    cols = ["time", "ram_displacement", "ram_pressure", "bottom_pressure", "front_position"]
    n = 200  # half the stroke
    data = np.column_stack([ref[f"h_{c}"][:n] for c in cols])
    path = tmp_path / "history.csv"
    np.savetxt(path, data, delimiter=",", header=",".join(cols), comments="")
    part = pr.record_from_history_csv(path)
    assert part["snap_t"].size == 0 and part["h_ram_pressure"].size == n
    a = pr.compare(synthetic(p_scale=1.02), part)
    assert a.ram_median == pytest.approx(0.02, rel=1e-9)
    assert a.points == np.count_nonzero((ref["h_ram_displacement"] >= D_NUC)
                                        & (ref["h_ram_displacement"] <= data[-1, 1]))
    assert a.roughness_times == 0 and np.isnan(a.roughness_median)
    assert not a.passes()["roughness_median"]


def test_after_skips_the_nucleation_transient() -> None:
    ref = synthetic()
    run = synthetic()
    d = run["h_ram_displacement"]
    late = (d >= D_NUC) & (d < D_NUC + 1e-3)
    run["h_ram_pressure"] = np.where(late, 1.1, 1.0) * run["h_ram_pressure"]
    assert pr.compare(run, ref).ram_max == pytest.approx(0.1, rel=1e-9)
    assert pr.compare(run, ref, after=1e-3).ram_max == 0.0
