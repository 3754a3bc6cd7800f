"""``phasefront maxwell`` (the demo is tested in test_cli_demo.py)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import phasefront as pf
from phasefront.cli import main
from phasefront.energy import Quartic, RingBuckling


def test_maxwell_default_text(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["maxwell"]) == 0
    out = capsys.readouterr().out
    r = pf.maxwell(RingBuckling())
    for key in ("lambda_L", "lambda_H", "p_t", "rho_L", "rho_H", "spinodal L", "spinodal H"):
        assert key in out
    assert f"{r.lam_L:.10g}" in out and f"{950 / r.lam_H:.6g}" in out


def test_maxwell_json_params(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["maxwell", "--model", "quartic", "--param", "m=-0.05", "-p", "k=2",
                 "--json", "--density", "1000"]) == 0
    data = json.loads(capsys.readouterr().out)
    lam_L, lam_H, p_t = Quartic(k=2.0, m=-0.05).closed_form()
    assert data["lam_L"] == pytest.approx(float(lam_L), abs=1e-12)
    assert data["p_t"] == pytest.approx(float(p_t), abs=1e-12)
    assert data["rho_H"] == pytest.approx(1000 / float(lam_H))


def test_maxwell_csv_and_plot(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:  # type: ignore[no-untyped-def]
    e = RingBuckling()
    lam = np.linspace(0.7, 1.2, 400)
    csv = tmp_path / "phi.csv"
    np.savetxt(csv, np.c_[lam, e.phi(lam)], delimiter=",", header="lam,phi", comments="")
    png = tmp_path / "m.png"
    assert main(["maxwell", "--csv", str(csv), "--json", "--plot", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["lam_L"] == pytest.approx(pf.maxwell(e).lam_L, abs=1e-6)
    assert png.stat().st_size > 1000


@pytest.mark.parametrize("argv, match", [
    (["maxwell", "--model", "nope"], "--model: unknown model"),
    (["maxwell", "--param", "zz=1"], "--param zz"),
    (["maxwell", "--param", "p_f"], "K=V"),
    (["maxwell", "--model", "ring_tangent"], "convex"),
])
def test_user_errors_one_line_exit_2(argv: list[str], match: str,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("phasefront: error: ") and match in err
    assert err.count("\n") == 1 and "Traceback" not in err
