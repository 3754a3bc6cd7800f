"""Uncertainties and identifiability from the Jacobian at the optimum.

With residuals ``r(z)`` (weighted, in units of the pressure scale) and their Jacobian ``J`` in
the scaled parameters ``z = x/s``, the linearised covariance is ``C_z = σ̂² (JᵀJ)⁺`` with
``σ̂² = ‖r‖²/(m − n)`` (``m`` points used, ``n`` parameters), computed from the singular value
decomposition ``J = U Σ Vᵀ``: ``C_z = σ̂² V Σ⁻² Vᵀ``. Physical parameters: ``C_x = S C_z S``
(``S = diag(s)``). The Maxwell data ``y = (λ_L, λ_H, p_t)`` are propagated through the Jacobian
``G = ∂y/∂z`` of :func:`phasefront.maxwell` (central differences): ``C_y = G C_z Gᵀ``.

Identifiability: the singular values ``Σ`` of the scaled Jacobian, relative to the largest, say
how well each combination ``V_k`` of the (relative) parameters is fixed by the data: its
relative standard error is ``σ̂/Σ_k``. A combination with ``Σ_k/Σ_0 < rcond`` (``10⁻³``: weak
whatever the noise) or a relative standard error above ``rel_stderr`` (10 %) is *not
determined*; it is reported by the parameters that dominate it, and :class:`IllConditionedFit`
is warned. Numerically singular directions (``Σ_k/Σ_0 < 10⁻¹⁰``) are left out of ``C_z`` and
``C_y`` (their parameters get an infinite standard error). The Maxwell data's sensitivity along
each undetermined combination, ``|G V_k|/|y|``, is reported, so a user sees how much of the
indeterminacy reaches λ_L, λ_H, p_t (typically little: a press curve fixes them well).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..energy.base import FloatArray

__all__ = ["IllConditionedFit", "Identifiability", "covariance", "propagate"]

#: Relative singular value below which a parameter combination counts as undetermined.
RCOND = 1e-3
#: Relative standard error above which a parameter combination counts as undetermined.
REL_STDERR = 0.1
#: Relative singular value below which a direction is numerically singular (infinite variance).
SINGULAR = 1e-10


class IllConditionedFit(UserWarning):
    """The data do not determine every fitted parameter (names them); fix or tie some."""


@dataclass(frozen=True)
class Identifiability:
    """What the data determine.

    Attributes
    ----------
    singular_values
        Of the Jacobian in relative parameters ``x/s`` (unitless), largest first.
    combinations
        Right singular vectors (rows), the parameter combinations in the same order.
    undetermined
        Indices of combinations with ``Σ_k/Σ_0 < rcond``.
    condition
        ``Σ_0/Σ_{n−1}`` (``inf`` if singular).
    names
        The parameter names of the columns.
    """

    singular_values: FloatArray
    combinations: FloatArray
    undetermined: list[int]
    condition: float
    names: tuple[str, ...]
    rcond: float = RCOND
    maxwell_sensitivity: list[list[float]] = field(default_factory=list)

    @property
    def ill_conditioned(self) -> bool:
        """Whether some combination is undetermined."""
        return bool(self.undetermined)

    def describe(self, k: int, limit: int = 3) -> str:
        """Combination ``k`` as its dominant terms, e.g. ``0.71 W_b − 0.70 lam_b``."""
        v = self.combinations[k]
        order = np.argsort(-np.abs(v))[:limit]
        terms = [f"{v[i]:+.2f} {self.names[i]}" for i in order if abs(v[i]) > 0.1]
        return " ".join(terms).lstrip("+")

    def poorly_determined(self) -> list[str]:
        """Names of the parameters that take part in an undetermined combination."""
        out: list[str] = []
        for k in self.undetermined:
            for i in np.flatnonzero(np.abs(self.combinations[k]) > 0.3):
                if self.names[i] not in out:
                    out.append(self.names[i])
        return out

    def report(self) -> str:
        """A few lines: the singular values, the best-determined and the undetermined
        combinations."""
        rel = self.singular_values / self.singular_values[0] if self.singular_values.size else []
        lines = [f"condition number {self.condition:.3g}; relative singular values "
                 + ", ".join(f"{s:.2g}" for s in rel)]
        best = [k for k in range(min(2, len(rel))) if k not in self.undetermined]
        if best:
            lines.append("best determined: " + "; ".join(self.describe(k) for k in best))
        for j, k in enumerate(self.undetermined):
            sens = self.maxwell_sensitivity[j] if j < len(self.maxwell_sensitivity) else None
            extra = (f" (λ_L, λ_H, p_t change by {sens[0]:.1e}, {sens[1]:.1e}, {sens[2]:.1e} "
                     "relative per unit step)") if sens else ""
            lines.append(f"undetermined: {self.describe(k)}{extra}")
        return "\n".join(lines)

    def to_dict(self) -> dict[str, object]:
        """Plain values for JSON."""
        return {"singular_values": self.singular_values.tolist(), "condition": self.condition,
                "undetermined": [self.describe(k) for k in self.undetermined],
                "poorly_determined": self.poorly_determined(), "rcond": self.rcond,
                "maxwell_sensitivity": self.maxwell_sensitivity}


def covariance(jac: FloatArray, residual: FloatArray, names: tuple[str, ...],
               rcond: float = RCOND, rel_stderr: float = REL_STDERR
               ) -> tuple[FloatArray, float, Identifiability]:
    """``C_z`` (scaled parameters), ``σ̂²`` and the identifiability of a fit (module docstring).

    Directions with ``Σ_k/Σ_0 < 10⁻¹⁰`` are numerically singular: they are left out of ``C_z``
    and the parameters taking part in them get an infinite variance. A combination is reported
    *undetermined* when ``Σ_k/Σ_0 < rcond`` (structurally weak, whatever the noise) or its
    relative standard error ``σ̂/Σ_k`` exceeds ``rel_stderr``.
    """
    m, n = jac.shape
    dof = max(m - n, 1)
    s2 = float(residual @ residual) / dof
    _, sv, vt = np.linalg.svd(jac, full_matrices=False)
    if sv.size == 0 or not sv[0] > 0:
        return np.full((n, n), np.inf), s2, Identifiability(
            sv, vt, list(range(n)), float("inf"), names, rcond)
    rel = sv / sv[0]
    singular = rel < SINGULAR
    inv = np.where(singular, 0.0, 1.0 / np.where(sv > 0, sv, 1.0) ** 2)
    cz = s2 * (vt.T * inv) @ vt
    for k in np.flatnonzero(singular):
        for i in np.flatnonzero(np.abs(vt[k]) > 1e-3):
            cz[i, i] = np.inf
    with np.errstate(divide="ignore"):
        err = np.sqrt(s2) / sv
    bad = [int(k) for k in np.flatnonzero((rel < rcond) | (err > rel_stderr))]
    cond = float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf")
    return cz, s2, Identifiability(sv, vt, bad, cond, names, rcond)


def propagate(func: Callable[[FloatArray], FloatArray], z: FloatArray, cz: FloatArray,
              ident: Identifiability, step: float = 1e-6) -> tuple[FloatArray, FloatArray]:
    """``C_y = G C_z Gᵀ`` for ``y = func(z)`` (central differences with relative ``step``),
    and ``|G V_k|/|y|`` along each undetermined combination ``V_k`` (rows)."""
    n = z.size
    y0 = np.asarray(func(z), float)
    G = np.empty((y0.size, n))
    for i in range(n):
        h = step * max(1.0, abs(z[i]))
        e = np.zeros(n)
        e[i] = h
        G[:, i] = (np.asarray(func(z + e)) - np.asarray(func(z - e))) / (2 * h)
    finite = np.isfinite(np.diag(cz))
    czf = np.where(np.outer(finite, finite), cz, 0.0)
    cy = G @ czf @ G.T
    sens = np.array([np.abs(G @ ident.combinations[k]) / np.abs(y0) for k in ident.undetermined])
    return cy, sens.reshape(len(ident.undetermined), y0.size)
