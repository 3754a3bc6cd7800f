"""The outcome of a Maxwell construction: :class:`MaxwellResult` (a frozen record with the
lever rule, densities and the convexified energy as methods)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..energy.base import Energy, FloatArray, as_array

__all__ = ["MaxwellResult"]

Value = Any  # float for a single energy, FloatArray of ``batch_shape`` for a batch


@dataclass(frozen=True)
class MaxwellResult:
    """One L→H transformation of an energy φ(λ): common tangent, spinodals, convergence.

    Scalars are Python floats for a single energy and arrays of ``energy.batch_shape`` for a
    batch (a family with array-valued parameters).

    Attributes
    ----------
    lam_L, lam_H
        Stretches of the coexisting loose (L) and dense (H) phases, ``lam_L > lam_H``.
    p_t
        Transformation pressure ``−φ'(λ_L) = −φ'(λ_H) = −(φ(λ_L) − φ(λ_H))/(λ_L − λ_H)``, Pa.
    lam_spinodal_L, lam_spinodal_H
        Stretches bounding the unstable range inside ``[λ_H, λ_L]``: the first zero of φ''
        seen from each tangent point (for a kinked φ, the kink).
    p_spinodal_L, p_spinodal_H
        Pressures there, Pa: the largest pressure on the L branch and the smallest on the H
        branch (``p_spinodal_H ≤ p_t ≤ p_spinodal_L``).
    jump
        ``λ_L − λ_H``, the transformation strain.
    min_d2phi
        Smallest φ'' sampled on ``[λ_H, λ_L]``, Pa (``−∞`` in truth for a kinked φ, whose
        sampled φ'' stays positive).
    converged
        Whether the Newton polish met its tolerance (bool, or a bool array for a batch).
    iterations
        Newton iterations used (the largest over a batch).
    energy
        The energy the construction belongs to.
    within
        The stretch range searched.
    """

    lam_L: Value
    lam_H: Value
    p_t: Value
    lam_spinodal_L: Value
    lam_spinodal_H: Value
    p_spinodal_L: Value
    p_spinodal_H: Value
    min_d2phi: Value
    converged: Value
    iterations: int
    energy: Energy = field(repr=False)
    within: tuple[float, float] = (0.0, 0.0)

    @property
    def jump(self) -> Value:
        """Transformation strain ``λ_L − λ_H`` (dimensionless)."""
        return self.lam_L - self.lam_H

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the batch (``()`` for a single energy)."""
        return tuple(np.shape(self.lam_L))

    # -- lever rule and densities ------------------------------------------------------------
    def alpha(self, lam_bar: ArrayLike) -> FloatArray:
        """Volume fraction (in the reference configuration) of the H phase at mean stretch λ̄.

        ``α = (λ_L − λ̄)/(λ_L − λ_H)`` clipped to ``[0, 1]`` (0 above λ_L, 1 below λ_H);
        ``lam_bar`` broadcasts against the batch.
        """
        lam_bar = as_array(lam_bar)
        return np.clip((as_array(self.lam_L) - lam_bar) / as_array(self.jump), 0.0, 1.0)

    def densities(self, rho0: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(ρ_L, ρ_H) = (ρ0/λ_L, ρ0/λ_H)`` in the units of ``rho0`` (kg/m³)."""
        rho0 = as_array(rho0)
        return rho0 / as_array(self.lam_L), rho0 / as_array(self.lam_H)

    # -- convexified energy ------------------------------------------------------------------
    def convexified(self, lam: ArrayLike) -> FloatArray:
        """φ̄(λ), Pa: φ outside ``[λ_H, λ_L]``, the common tangent inside.

        Only this transformation's interval is replaced; for an energy with several, combine
        the results of :func:`~phasefront.maxwell_all`.
        """
        lam = as_array(lam)
        lam_L, lam_H, p_t = as_array(self.lam_L), as_array(self.lam_H), as_array(self.p_t)
        inside = (lam > lam_H) & (lam < lam_L)
        line = self.energy.phi(lam_H) - p_t * (lam - lam_H)
        return np.where(inside, line, self.energy.phi(lam))

    def pressure_convexified(self, lam: ArrayLike) -> FloatArray:
        """``−φ̄'(λ)``, Pa: the pressure of the mixture, ``p_t`` inside ``[λ_H, λ_L]``."""
        lam = as_array(lam)
        inside = (lam > as_array(self.lam_H)) & (lam < as_array(self.lam_L))
        return np.where(inside, as_array(self.p_t) + 0 * lam, self.energy.pressure(lam))

    def take(self, index: int | tuple[int, ...]) -> MaxwellResult:
        """The result of one member of a batch (a single-energy result)."""
        if not self.batch_shape:
            raise TypeError("take() needs a batch result; this one is for a single energy")
        values: dict[str, Any] = {}
        for name in ("lam_L", "lam_H", "p_t", "lam_spinodal_L", "lam_spinodal_H",
                     "p_spinodal_L", "p_spinodal_H", "min_d2phi"):
            values[name] = float(np.asarray(getattr(self, name))[index])
        values["converged"] = bool(np.asarray(self.converged)[index])
        return replace(self, energy=self.energy.take(index), **values)

    def to_dict(self) -> dict[str, Any]:
        """The numbers as plain Python values (lists for a batch), for JSON output."""
        out: dict[str, Any] = {}
        for name in ("lam_L", "lam_H", "p_t", "jump", "lam_spinodal_L", "lam_spinodal_H",
                     "p_spinodal_L", "p_spinodal_H", "min_d2phi", "converged", "iterations"):
            v = np.asarray(getattr(self, name))
            out[name] = v.tolist()
        out["within"] = list(self.within)
        return out
