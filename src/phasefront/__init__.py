"""phasefront: two-phase densification of cohesive granular aggregates.

The Maxwell (common-tangent) construction of a nonconvex energy φ(λ) and finite-element models
of the L→H rearrangement front driven by a ram (Gioia & Cuitiño, PRL 88, 204302, 2002).

Conventions: stretch ``λ = ρ0/ρ`` (``λ < 1`` is compaction), pressure ``p = −dφ/dλ`` in Pa,
positive in compression. Importing this package loads numpy and scipy only; plotting, VTK and
distributed engines load when first used.
"""

from __future__ import annotations

from typing import Any

from . import energy
from .errors import NoTransformation, SceneError

__version__ = "0.1.0"

__all__ = [
    "energy", "maxwell", "maxwell_all", "MaxwellResult", "NoTransformation", "SceneError",
    "Scene", "run", "Result", "sweep", "calibrate", "Calibration", "__version__",
]

_LAZY = {
    "maxwell": ("phasefront.common_tangent", "maxwell"),
    "maxwell_all": ("phasefront.common_tangent", "maxwell_all"),
    "MaxwellResult": ("phasefront.common_tangent", "MaxwellResult"),
    "Scene": ("phasefront.scenes", "Scene"),
    "run": ("phasefront.simulate", "run"),
    "Result": ("phasefront.result", "Result"),
    "sweep": ("phasefront.sweeps", "sweep"),
    "calibrate": ("phasefront.calibration", "calibrate"),
    "Calibration": ("phasefront.calibration", "Calibration"),
}


def __getattr__(name: str) -> Any:
    """Load the public names of heavier modules on first use (PEP 562)."""
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        value = getattr(importlib.import_module(module), attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'phasefront' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
