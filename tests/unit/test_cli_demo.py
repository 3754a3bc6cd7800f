"""``phasefront demo --quick``: the paper's experiment, coarse; every promised file appears."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from phasefront.cli import main


def test_demo_quick_writes_everything(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "demo"
    assert main(["demo", "--quick", "--out", str(out), "--no-progress"]) == 0
    std = capsys.readouterr()
    expected = ["scene.toml", "history.csv", "summary.json", "frames.pvd",
                "pressure_displacement.png", "spacetime.png", "front.png", "profiles.png",
                "maxwell.png", "frames_density.png", "frames_density.gif"]
    for name in expected:
        assert (out / name).stat().st_size > 0, name
        assert str(out / name) in std.out, name
    assert len(list(out.glob("frames_*.vtu"))) > 5
    assert "ParaView" in std.out
    s = json.loads((out / "summary.json").read_text())
    # the paper's observation: one nucleus (at the ram), one front through the whole column,
    # the ram pressure above p_t and the bottom seeing less (Janssen)
    assert s["stop_reason"] == "completed" and s["nucleation_events"] == 1
    assert s["final_alpha"] > 0.99
    assert s["final_ram_pressure"] > s["p_t"] and s["transmitted_pressure_ratio"] < 0.8
    hist = np.genfromtxt(out / "history.csv", delimiter=",", names=True)
    assert np.nanmax(hist["h_domains"]) == 1
