"""Maxwell data of the uniaxial response the 2D models see: ``φ_1(λ) = φ(λ) + W_s(λ)``.

In uniaxial strain (``F = diag(1, λ[, 1])``, the laterally uniform state of a slip cell/die)
the isochoric shear term adds ``W_s = G/2 (1 − λ)²/λ`` (plane) or
``G/2 ((2 + λ²) λ^{−2/3} − 3)`` (axisymmetric) to the stored energy, so a 2D run reduces to
the 1D column with ``φ_1`` (equal to φ when ``G = 0``). This module finds ``λ_L > λ_H`` and
``p_t`` of ``φ_1`` (with :mod:`phasefront.common_tangent`) — used for the phase threshold
``(λ_L + λ_H)/2``, the Maxwell initial state and scales.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..energy import Custom, Energy

__all__ = ["MaxwellData", "uniaxial_energy", "maxwell_data", "critical_shear_modulus",
           "nonconvexity"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class MaxwellData:
    """``λ_L``, ``λ_H``, ``p_t`` (Pa) of an energy; ``None`` values when it is convex."""

    lam_L: float | None
    lam_H: float | None
    p_t: float | None

    @property
    def threshold(self) -> float | None:
        """Phase threshold ``(λ_L + λ_H)/2`` (``None`` without a transformation)."""
        if self.lam_L is None or self.lam_H is None:
            return None
        return 0.5 * (self.lam_L + self.lam_H)


def uniaxial_energy(energy: Energy, shear_modulus: float, axisymmetric: bool) -> Energy:
    """``φ(λ) + W_s(λ)`` in uniaxial strain (see module docstring); ``energy`` itself if G = 0."""
    G = float(shear_modulus)
    if G == 0:
        return energy

    def ws(lam: FloatArray) -> FloatArray:
        if axisymmetric:
            return 0.5 * G * ((2 + lam**2) * lam ** (-2 / 3) - 3)
        return 0.5 * G * (1 - lam) ** 2 / lam

    def dws(lam: FloatArray) -> FloatArray:
        if axisymmetric:
            return 0.5 * G * (2 * lam ** (1 / 3) - (2 / 3) * (2 + lam**2) * lam ** (-5 / 3))
        return 0.5 * G * (1 - lam**-2)

    def d2ws(lam: FloatArray) -> FloatArray:
        if axisymmetric:
            return 0.5 * G * ((2 / 3) * lam ** (-2 / 3) - (4 / 3) * lam ** (-2 / 3)
                              + (10 / 9) * (2 + lam**2) * lam ** (-8 / 3))
        return G / lam**3

    return energy + Custom(ws, dws, d2ws, domain=(1e-6, 1e6))  # type: ignore[call-arg]


def _d2ws_unit(lam: FloatArray, axisymmetric: bool) -> FloatArray:
    """``∂²W_s/∂λ²`` for ``G = 1`` (1/… dimensionless factor of G)."""
    if axisymmetric:
        return 0.5 * ((2 / 3) * lam ** (-2 / 3) - (4 / 3) * lam ** (-2 / 3)
                      + (10 / 9) * (2 + lam**2) * lam ** (-8 / 3))
    return 1.0 / lam**3


def critical_shear_modulus(energy: Energy, axisymmetric: bool, n: int = 4001) -> float:
    """Smallest ``G`` that makes ``φ + W_s`` convex: ``min over φ'' < 0 of −φ''/W_s''(λ; G=1)``
    (Pa); ``0`` for a convex ``φ``. Below it the uniaxial energy keeps a spinodal range, which
    is necessary (not sufficient for a Maxwell plateau close to φ's) for a transformation."""
    lo, hi = energy.domain
    lam = np.linspace(max(lo, 0.3), min(hi, 1.2), n)[1:-1]
    with np.errstate(all="ignore"):
        d2 = np.asarray(energy.d2phi(lam), dtype=float)
    neg = np.isfinite(d2) & (d2 < 0)
    if not np.any(neg):
        return 0.0
    return float(np.max(-d2[neg] / _d2ws_unit(lam[neg], axisymmetric)))


def maxwell_data(energy: Energy) -> MaxwellData:
    """Maxwell data of ``energy`` on its domain ∩ (0, 1.2]: the first transformation met in
    compaction (:func:`phasefront.common_tangent.maxwell`); ``None`` values when convex there."""
    from ..common_tangent import maxwell
    from ..errors import NoTransformation

    lo, hi = energy.domain
    try:
        r = maxwell(energy, within=(lo, min(hi, 1.2)))
    except NoTransformation:
        return MaxwellData(None, None, None)
    return MaxwellData(float(r.lam_L), float(r.lam_H), float(r.p_t))


def nonconvexity(stored: Energy, window: MaxwellData | None = None) -> float:
    """``max(−min φ'', 0)`` of ``stored`` (Pa) over the transformation range ± a quarter of its
    jump (``window`` with a transformation) or over ``[0.5, 1]``; when that is 0 (convex there),
    ``φ''(1) > 0`` instead — the scale of the micromorphic penalty ``H_θ``."""
    lo, hi = stored.domain
    m = window
    if m is not None and m.lam_L is not None and m.lam_H is not None:
        jump = m.lam_L - m.lam_H
        a, b = max(lo, m.lam_H - 0.25 * jump), min(hi, m.lam_L + 0.25 * jump)
    else:
        a, b = max(lo, 0.5), min(hi, 1.0)
    lam = np.linspace(a, b, 2001)
    with np.errstate(all="ignore"):
        d2 = np.asarray(stored.d2phi(lam), dtype=float)
    d2 = d2[np.isfinite(d2)]
    neg = max(-float(d2.min()), 0.0) if d2.size else 0.0
    if neg > 0 or m is None:
        return neg
    with np.errstate(all="ignore"):
        k1 = float(np.asarray(stored.d2phi(np.array(min(max(1.0, lo), hi)))))
    return max(k1, 1e-12)
