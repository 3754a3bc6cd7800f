"""Stored-energy models φ(λ) of a cohesive granular aggregate (pure, vectorised).

Families: :class:`TwoParabola`, :class:`Quartic`, :class:`RingBuckling` (the paper's
``φ_t + φ_b + φ_f``), :class:`Tabulated` (samples), :class:`Custom` (callables). Energies add
(``a + b``) and scale (``2.0 * a``); :func:`from_dict` builds one from a scene-file table.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import DerivativeCheck, Energy, Scaled, Sum
from .custom import Custom
from .parabola import TwoParabola
from .quartic import Quartic
from .ring import BucklingRelaxation, FrictionWork, RingBuckling, RingTangent
from .tabulated import Tabulated

__all__ = [
    "Energy", "Sum", "Scaled", "DerivativeCheck", "Custom", "TwoParabola", "Quartic",
    "RingBuckling", "RingTangent", "BucklingRelaxation", "FrictionWork", "Tabulated",
    "MODELS", "from_dict",
]

#: Scene-file model names and the classes they build.
MODELS: dict[str, type[Energy]] = {
    cls.model: cls  # type: ignore[misc]
    for cls in (TwoParabola, Quartic, RingBuckling, RingTangent, BucklingRelaxation, FrictionWork,
                Tabulated)
}


def from_dict(table: dict[str, Any], key: str = "material.energy") -> Energy:
    """Build an energy from ``{"model": name, **parameters}`` (a scene-file table).

    ``{"model": "sum", "terms": [...]}`` and ``{"model": "scaled", "factor": f, "energy": {...}}``
    compose. Errors name ``key`` and list what is allowed.
    """
    from ..errors import SceneError

    if not isinstance(table, dict):
        raise SceneError(key, f"must be a table with a 'model' key, got {type(table).__name__}")
    params = dict(table)
    name = params.pop("model", None)
    allowed = sorted([*MODELS, "sum", "scaled"])
    if name is None:
        raise SceneError(f"{key}.model", f"missing; allowed: {', '.join(allowed)}")
    if name == "sum":
        terms = params.pop("terms", None)
        if not isinstance(terms, list) or not terms or params:
            raise SceneError(key, "a sum takes exactly one key 'terms', a non-empty list of tables")
        return Sum(tuple(from_dict(t, f"{key}.terms[{i}]") for i, t in enumerate(terms)))
    if name == "scaled":
        if set(params) != {"factor", "energy"}:
            raise SceneError(key, "a scaled energy takes exactly the keys 'factor' and 'energy'")
        return Scaled(from_dict(params["energy"], f"{key}.energy"), np.asarray(params["factor"], float))
    if name not in MODELS:
        raise SceneError(f"{key}.model", f"unknown model {name!r}; allowed: {', '.join(allowed)}")
    cls = MODELS[name]
    import inspect

    accepted = [p for p in inspect.signature(cls).parameters]
    unknown = sorted(set(params) - set(accepted))
    if unknown:
        raise SceneError(f"{key}.{unknown[0]}",
                         f"unknown parameter of model {name!r}; allowed: {', '.join(accepted)}")
    for pkey, value in params.items():
        if isinstance(value, bool) or not isinstance(value, (int, float, list)):
            raise SceneError(f"{key}.{pkey}", f"must be a number (or list), got {value!r}")
        if isinstance(value, (int, float)) and not np.isfinite(value):
            raise SceneError(f"{key}.{pkey}", f"must be finite, got {value!r}")
    try:
        return cls(**{k: (np.asarray(v, float) if isinstance(v, list) and name != "tabulated" else v)
                      for k, v in params.items()})
    except (TypeError, ValueError) as exc:
        raise SceneError(key, str(exc)) from exc
