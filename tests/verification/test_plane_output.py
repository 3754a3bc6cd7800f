"""``pf.run`` end to end on small 2D scenes with ``output.vtk = true``: the history, the PVD
collection and every VTU frame (read back with meshio and pyvista)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import phasefront as pf
from phasefront.io.pvd import read_pvd

pytestmark = [pytest.mark.verification,
              pytest.mark.filterwarnings("ignore:geometry.elements:UserWarning")]


def _scene(kind: str, directory: Path) -> dict:
    geom: dict[str, object] = {"kind": kind, "height": 0.05, "elements": 10, "lateral_elements": 4}
    if kind == "cell":
        geom.update(width=0.02, thickness=0.002)
        walls = {"plate_friction": 0.2}
    else:
        geom.update(diameter=0.04)
        walls = {"friction": 0.3}
    return {"geometry": geom, "material": {"shear_modulus": 1e3}, "walls": walls,
            "initial": {"state": "maxwell", "seed": 0.01},
            "ram": {"velocity": 1e-3, "stroke": 0.008},  # total travel from λ = 1
            "output": {"directory": str(directory), "vtk": True, "every": 0.5}}


@pytest.mark.parametrize("kind", ["cell", "die"])
def test_run_writes_readable_frames_and_history(kind: str, tmp_path: Path) -> None:
    meshio = pytest.importorskip("meshio")
    pv = pytest.importorskip("pyvista")
    r = pf.run(_scene(kind, tmp_path), progress=False)
    assert r.completed, r.stop_reason
    h = r.history
    for col in ("front_position", "front_reference", "alpha", "ram_pressure", "bottom_pressure",
                "energy_residual", "mass_error", "lam_min", "lam_max", "h_domains"):
        assert np.all(np.isfinite(h[col])), col
    assert h["ram_displacement"][-1] == pytest.approx(0.008) and h["ram_displacement"][0] > 0.003
    # the H layer at the ram grows; friction: less pressure at the bottom
    assert h["front_position"][-1] > h["front_position"][0] > 0
    assert h["alpha"][-1] > h["alpha"][0]
    assert h["bottom_pressure"][-1] < h["ram_pressure"][-1]
    assert np.max(h["mass_error"]) < 1e-9
    # the energy budget is recorded; its closure is tested in test_plane_energy.py on a mesh
    # that resolves the interface (this one does not: a few per cent stay unaccounted for)
    assert h["ram_work"][-1] > 0 and h["viscous_dissipation"][-1] > 0
    frames = read_pvd(tmp_path / "frames.pvd")
    times = [t for t, _ in frames]
    assert len(frames) >= 5 and np.all(np.diff(times) > 0)
    assert times[0] == 0.0 and times[-1] == pytest.approx(r.history["time"][-1])
    names = {"displacement", "stretch", "density", "pressure", "phase"}
    if kind == "die":
        names |= {"stress_radial", "stress_axial"}
    for _, path in frames:
        m = meshio.read(path)
        assert names <= set(m.point_data), set(m.point_data)
        assert m.point_data["displacement"].shape == (len(m.points), 3)
        grid = pv.read(path)
        assert grid.n_points == len(m.points) and names <= set(grid.point_data.keys())
        rho = grid.point_data["density"]
        assert np.all(rho >= 950.0 * 0.999)  # compaction only
    last = meshio.read(frames[-1][1])
    assert last.point_data["phase"].max() == 1.0 and last.point_data["phase"].min() == 0.0
    if kind == "die":
        sa = last.point_data["stress_axial"]
        assert np.median(sa) < 0  # compression
