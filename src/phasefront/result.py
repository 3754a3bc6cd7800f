"""``Result``: what a run returns — history, snapshots, stop reason, Maxwell data, profile.

History columns (``Result.history[name]``, numpy arrays, one entry per accepted step and the
initial state): ``time`` (s), ``ram_displacement`` (m, from the unloaded λ = 1 state),
``ram_pressure``, ``bottom_pressure`` (Pa), ``front_position`` (m, current distance from the ram
face to the front; 0 before nucleation), ``front_reference`` (m, the same in the reference
coordinate X), ``front_speed`` (m/s, d front_reference/dt), ``alpha`` (H fraction of the
reference volume), ``h_domains`` (number of H regions), ``stored_energy``, ``ram_work``,
``viscous_dissipation``, ``wall_dissipation``, ``resistance_dissipation``, ``energy_residual``
(J/m², per unit cross-section in 1D), ``mass_error``, ``lam_min``, ``lam_max``, ``dt``,
``newton_iterations``, ``error_estimate``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["Result", "Snapshot", "HISTORY_COLUMNS"]

#: The history columns every model records (contract; see module docstring).
HISTORY_COLUMNS: tuple[str, ...] = (
    "time", "ram_displacement", "ram_pressure", "bottom_pressure", "front_position",
    "front_reference", "front_speed", "alpha", "h_domains", "stored_energy", "ram_work",
    "viscous_dissipation", "wall_dissipation", "resistance_dissipation", "energy_residual",
    "mass_error", "lam_min", "lam_max", "dt", "newton_iterations", "error_estimate",
)


@dataclass
class Snapshot:
    """Fields at one output time: ``X`` reference node coordinates (m) and ``lam``, ``u`` (m),
    ``p`` (Pa), ``rho`` (kg/m³) at the nodes."""

    time: float
    fields: dict[str, NDArray[np.float64]]

    def __getitem__(self, name: str) -> NDArray[np.float64]:
        return self.fields[name]


@dataclass
class Result:
    """Outcome of :func:`phasefront.run`."""

    scene: Any
    history: dict[str, NDArray[np.float64]]
    stop_reason: str
    snapshots: list[Snapshot]
    maxwell: Any
    runtime: float
    profile: dict[str, float] = field(default_factory=dict)
    stats: dict[str, int] = field(default_factory=dict)
    events: list[dict[str, Any]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    directory: Path | None = None

    @property
    def completed(self) -> bool:
        """Whether the run reached its end time."""
        return self.stop_reason == "completed"

    def plateau_pressure(self, lo: float = 0.2, hi: float = 0.8) -> float:
        """Median ram pressure while the H fraction α is between ``lo`` and ``hi`` (Pa); NaN if
        the run never got there."""
        a = self.history["alpha"]
        sel = (a > lo) & (a < hi)
        return float(np.median(self.history["ram_pressure"][sel])) if np.any(sel) else float("nan")

    def tongue_statistics(self) -> list[Any]:
        """Front depth statistics across the width at every snapshot of a 2D cell run (width
        average, lateral std and range, tongue width; m):
        :func:`phasefront.diagnostics.roughness.roughness_history`."""
        from .diagnostics.roughness import roughness_history

        return roughness_history(self)

    def summary(self) -> dict[str, Any]:
        """Scalars of the run (what ``summary.json`` holds)."""
        h = self.history
        mx = self.maxwell
        ram = float(h["ram_pressure"][-1])
        nan = float("nan")
        lam_L, lam_H, p_t = (mx.lam_L, mx.lam_H, mx.p_t) if mx is not None else (nan, nan, nan)
        out: dict[str, Any] = {
            "lam_L": lam_L, "lam_H": lam_H, "p_t": p_t,
            "rho_L": self.scene.material.density / lam_L,
            "rho_H": self.scene.material.density / lam_H,
            "plateau_pressure": self.plateau_pressure(),
            "final_alpha": float(h["alpha"][-1]),
            "final_time": float(h["time"][-1]),
            "final_ram_displacement": float(h["ram_displacement"][-1]),
            "final_ram_pressure": ram,
            "transmitted_pressure_ratio": float(h["bottom_pressure"][-1] / ram) if ram else float("nan"),
            "max_mass_error": float(np.max(h["mass_error"])),
            "energy_residual_relative": float(
                np.max(np.abs(h["energy_residual"])) / max(float(np.max(np.abs(h["ram_work"]))), 1e-300)),
            "runtime": self.runtime,
            "stop_reason": self.stop_reason,
            "nucleation_events": len([e for e in self.events if e.get("kind") == "nucleation"]),
        }
        out.update({f"steps_{k}": v for k, v in self.stats.items()})
        return out
