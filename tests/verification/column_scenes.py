"""Scenes and measurements shared by the column verification tests.

Each builder returns a plain dict for :meth:`phasefront.Scene.from_dict`; the parameters are
chosen so that the interface is resolved (``h ≤ δ/4``) and a run takes about a second.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

import phasefront as pf
from phasefront.energy import Quartic

#: The quartic of the frictionless checks: λ_H = 0.8, λ_L = 0.95, p_t = 1 kPa (exact).
QUARTIC = Quartic(k=1e5, l1=0.8, l2=0.95, m=-1e3)
ETA, KAPPA, V_RAM, HEIGHT = 50.0, 1e-3, 1e-3, 0.1


def seeded_column(elements: int = 400, **sections: Any) -> dict[str, Any]:
    """Frictionless column, Maxwell start with an H seed of 1 cm at the ram."""
    scene: dict[str, Any] = {
        "geometry": {"height": HEIGHT, "elements": elements},
        "material": {"energy": QUARTIC, "viscosity": ETA, "capillarity": KAPPA},
        "ram": {"velocity": V_RAM, "stroke": 0.012},
        "initial": {"state": "maxwell", "seed": 0.01},
    }
    for name, table in sections.items():
        scene[name] = {**scene.get(name, {}), **table}
    return scene


def run_quiet(scene: dict[str, Any] | pf.Scene) -> Any:
    """``pf.run`` with the resolution warnings silenced (tests assert on them separately)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return pf.run(scene, progress=False)


def sweep_window(result: Any, lo: float = 0.2, hi: float = 0.8) -> np.ndarray:
    """Mask of the history rows while the H fraction α is in ``(lo, hi)``."""
    a = result.history["alpha"]
    return (a > lo) & (a < hi)


def front_speed_fit(result: Any, lo: float, hi: float) -> float:
    """Least-squares slope of the reference front position in time between ``lo`` and ``hi`` (m)."""
    h = result.history
    sel = (h["front_reference"] > lo) & (h["front_reference"] < hi)
    assert sel.sum() > 5, "the front did not sweep the measuring window"
    return float(np.polyfit(h["time"][sel], h["front_reference"][sel], 1)[0])
