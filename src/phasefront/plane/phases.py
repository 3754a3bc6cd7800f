"""Maxwell data of the 2D models, and the largest shear modulus their volumetric energy allows.

The 2D volumetric energy is ``φ_s(J) − W_s^uni(J)`` (:func:`phasefront.plane.forms.uniaxial_shear`),
so in uniaxial strain (``F = diag(1, λ[, 1])``, the laterally uniform state of a slip cell or
die) the 2D energy is φ itself for any ``G``: the Maxwell data of a 2D model are
``pf.maxwell(φ)`` — the same construction as the column's (:func:`maxwell_data`), used for the
phase threshold ``(λ_L + λ_H)/2``, the Maxwell initial state and scales.

The price is a volumetric part ``φ_v = φ − W_s^uni`` that is softer than φ by
``W_s^uni'' = G/J³`` (plane) or ``2G/9 (J^{−2/3} + 5J^{−8/3})`` (axisymmetric). Where
``φ_v'' < 0`` outside the transformation range the 2D bulk response is unstable (a state that
is not laterally uniform can lower its energy by changing volume isotropically; under all-round
pressure it collapses, and ``φ_v → −∞`` as ``J → 0`` when ``W_s^uni`` outgrows φ: elements
invert). :func:`critical_shear_modulus` is the largest ``G`` keeping ``φ_v'' ≥ 0`` on the
reachable range outside ``(λ_H, λ_L)`` (:func:`stable_range`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..energy import Energy

__all__ = ["MaxwellData", "maxwell_data", "critical_shear_modulus", "stable_range",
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


def maxwell_data(energy: Energy) -> MaxwellData:
    """``pf.maxwell(energy)`` (:func:`phasefront.common_tangent.maxwell`, the column's
    construction) as :class:`MaxwellData`; ``None`` values when ``energy`` is convex."""
    from ..common_tangent import maxwell
    from ..errors import NoTransformation

    try:
        r = maxwell(energy)
    except NoTransformation:
        return MaxwellData(None, None, None)
    return MaxwellData(float(r.lam_L), float(r.lam_H), float(r.p_t))


def _d2ws_unit(lam: FloatArray, axisymmetric: bool) -> FloatArray:
    """``W_s^uni''(λ)`` for ``G = 1`` (dimensionless)."""
    if axisymmetric:
        return (2.0 / 9.0) * (lam ** (-2.0 / 3.0) + 5.0 * lam ** (-8.0 / 3.0))
    return 1.0 / lam**3


def stable_range(energy: Energy, mx: MaxwellData) -> list[tuple[float, float]]:
    """The stretch intervals where ``φ_v`` must stay convex: ``[λ_H − [λ], λ_H]`` and
    ``[λ_L, 1 + [λ]/2]`` with ``[λ] = λ_L − λ_H`` (the compaction a run reaches beyond the
    transformation, and unloading into tension), clipped to the energy's domain; ``[0.5, 1.1]``
    for a convex energy (50 % compaction, 10 % tension)."""
    lo, hi = energy.domain
    if mx.lam_L is None or mx.lam_H is None:
        return [(max(lo, 0.5), min(hi, 1.1))]
    jump = mx.lam_L - mx.lam_H
    return [(max(lo, mx.lam_H - jump), mx.lam_H), (mx.lam_L, min(hi, 1.0 + 0.5 * jump))]


def critical_shear_modulus(energy: Energy, axisymmetric: bool, mx: MaxwellData | None = None,
                           n: int = 2001) -> tuple[float, float]:
    """The largest ``G`` with ``φ_v'' = φ'' − W_s^uni'' ≥ 0`` on :func:`stable_range`:
    ``G_c = min φ''(λ)/W_s^uni''(λ; G = 1)`` (Pa), and the stretch where the minimum is
    (``G_c`` is where ``φ_v''`` first turns negative as ``G`` grows). ``mx`` defaults to
    :func:`maxwell_data` of ``energy``."""
    mx = maxwell_data(energy) if mx is None else mx
    best, where = np.inf, float("nan")
    for a, b in stable_range(energy, mx):
        if not b > a:
            continue
        lam = np.linspace(a, b, n)
        if lam[0] <= energy.domain[0]:
            lam = lam[1:]
        with np.errstate(all="ignore"):
            ratio = np.asarray(energy.d2phi(lam), dtype=float) / _d2ws_unit(lam, axisymmetric)
        ok = np.isfinite(ratio)
        if np.any(ok):
            i = int(np.argmin(np.where(ok, ratio, np.inf)))
            if ratio[i] < best:
                best, where = float(ratio[i]), float(lam[i])
    return max(best, 0.0), where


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
