"""The Maxwell (common-tangent) construction of a nonconvex energy φ(λ).

Contract: :func:`maxwell` / :func:`maxwell_all` take any energy (single or a batch) and return
:class:`MaxwellResult` records with ``λ_L > λ_H``, ``p_t`` and the spinodals, solved to
round-off; a convex φ raises :class:`~phasefront.NoTransformation`, a tangent point on the edge
of the searched range a :class:`ValueError`. Global stage: lower convex hull of samples
(:mod:`.hull`); local stage: Newton polish (:mod:`.polish`); driver: :mod:`.construct`.
"""

from __future__ import annotations

from .construct import maxwell, maxwell_all
from .result import MaxwellResult

__all__ = ["maxwell", "maxwell_all", "MaxwellResult"]
