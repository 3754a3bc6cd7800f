"""The column's history row from its reduced quantities (shared by the numpy and compiled paths).

Energy budget: ``residual = W_ram − (E_stored − E_stored,0) − (D_visc + D_wall + D_resist)``
(J/m²); mass error ``|∫λ dX − (L − d)|/L``.
"""

from __future__ import annotations

from typing import Any

__all__ = ["history_row"]


def history_row(state: dict[str, Any], length: float, x_f: float, X_f: float, alpha: float,
                domains: float, stored: float, integral: float, lam_min: float,
                lam_max: float) -> dict[str, float]:
    """The diagnostics row of a column state; ``length`` L (m), ``x_f``/``X_f`` the front's
    current/reference depth (m), ``alpha`` the H fraction, ``stored`` the stored energy (J/m²),
    ``integral`` ``∫λ dX`` (m)."""
    dissipated = (state["viscous_dissipation"] + state["wall_dissipation"]
                  + state["resistance_dissipation"])
    return {
        "ram_displacement": state["d"],
        "ram_pressure": state["P"],
        "bottom_pressure": float(state["p"][-1]),
        "front_position": x_f,
        "front_reference": X_f,
        "alpha": alpha,
        "h_domains": domains,
        "stored_energy": stored,
        "ram_work": state["ram_work"],
        "viscous_dissipation": state["viscous_dissipation"],
        "wall_dissipation": state["wall_dissipation"],
        "resistance_dissipation": state["resistance_dissipation"],
        "energy_residual": state["ram_work"] - (stored - state["stored_energy0"]) - dissipated,
        "mass_error": abs(integral - (length - state["d"])) / length,
        "lam_min": lam_min,
        "lam_max": lam_max,
    }
