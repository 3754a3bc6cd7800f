"""Energy budget of the 2D models (as the column's, tests/verification/test_column_*.py):
ram work = Δ(stored energy) + viscous + friction + resistance dissipation, closed at the end of
a Maxwell-start run once the interface is resolved.

Tolerances are the column's: 0.1 % of the ram work without wall friction, 1 % with it (friction
then takes about half of the work). Measured (40 × 4 elements, h ≈ δ/4.5): cell 4.8e-4, cell
with plate friction 2.7e-3, die 3.9e-4, die with wall friction 2.8e-3. The closure degrades on
under-resolved meshes (10 elements, h ≈ δ: 4 %; 20: 0.9 %) — elements there snap through the spinodal range in a step,
where the one-step quadrature of the dissipation is poor — and barely with rtol (4.3 % → 3.4 %
for rtol 2e-3 → 2e-4), so this is the resolution the warning asks for, not the time step.
"""

from __future__ import annotations

import pytest

import phasefront as pf

pytestmark = pytest.mark.verification


def _scene(kind: str, walls: dict) -> dict:
    geom: dict[str, object] = {"kind": kind, "height": 0.05, "elements": 40, "lateral_elements": 4}
    if kind == "cell":
        geom.update(width=0.005, thickness=0.002)
    else:
        geom.update(diameter=0.01)
    return {"geometry": geom, "material": {"shear_modulus": 1e3}, "walls": walls,
            "initial": {"state": "maxwell", "seed": 0.01},
            "ram": {"velocity": 1e-3, "stroke": 0.008}}


@pytest.mark.parametrize("kind, walls, tol", [
    ("cell", {}, 1e-3), ("cell", {"plate_friction": 0.2}, 1e-2),
    ("die", {}, 1e-3), ("die", {"friction": 0.3}, 1e-2)])
def test_energy_budget_closes(kind: str, walls: dict, tol: float) -> None:
    r = pf.run(_scene(kind, walls), progress=False)
    assert r.completed, r.stop_reason
    h = r.history
    work = h["ram_work"][-1]
    assert work > 0
    if walls:
        assert h["wall_dissipation"][-1] > 0.05 * work  # friction takes a real share
    assert abs(h["energy_residual"][-1]) <= tol * work, h["energy_residual"][-1] / work
