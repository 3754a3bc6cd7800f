"""Regularised Coulomb friction of the 2D models (non-potential terms of the step).

- Regularised sign: ``sgn_ε(v) = v/√(|v|² + ε²)`` (scalar or in-plane vector), exact as
  ``ε → 0``; ``ε = s/Δt`` with ``s`` the friction slip (m; ``numerics.friction_slip`` × H,
  defaulted by :meth:`phasefront.scenes.sections.Numerics.slip`), i.e. ``sgn(Δu/s)`` of the
  slip from the anchors — rate-independent like the column's regularisation.
- **Plates** (quasi-2D cell of gap ``t``): a body force per reference area
  ``b = −c_p τ sgn_ε(u̇)``, ``c_p = 2 μ_p K/t`` (1/m), ``τ = J p`` with ``p = −σ_yy`` the axial
  (Cauchy) pressure, so ``τ = −(P Fᵀ)_yy``; the factor ``J`` is the current plate contact area
  per reference area (physics.md §3, §9).
- **Side / die walls**: nodal Coulomb forces. The wall-normal force of a wall node is the
  reaction of its normal constraint, ``N_i = −n_i · r_i`` (``r`` the residual without wall
  friction, ``n`` the outward normal); the tangential force is ``−μ_w N_i sgn_ε(u̇_t,i)``. Its
  linearisation uses the rows of the internal tangent (``∂N_i/∂u = −n_i · K_i``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["sgn", "dsgn", "vector_sgn"]

FloatArray = NDArray[np.float64]


def sgn(v: FloatArray, eps: float) -> FloatArray:
    """Regularised sign ``v/√(v² + ε²)``."""
    return v / np.sqrt(v * v + eps * eps)


def dsgn(v: FloatArray, eps: float) -> FloatArray:
    """Derivative ``ε²/(v² + ε²)^{3/2}`` of :func:`sgn`."""
    return eps * eps / (v * v + eps * eps) ** 1.5


def vector_sgn(v: FloatArray, eps: float) -> tuple[FloatArray, FloatArray]:
    """``g = v/√(|v|² + ε²)`` and ``∂g/∂v`` for in-plane vectors ``v (..., 2)``."""
    q = np.sqrt((v * v).sum(-1) + eps * eps)
    g = v / q[..., None]
    dg = (np.eye(2) - g[..., :, None] * g[..., None, :]) / q[..., None, None]
    return g, dg
