"""Pointwise (nodal) terms of the column's stress and incremental potential.

Nominal stress at a node, backward Euler with step ``Δt`` from ``λ_n``:

``σ(λ) = φ'(λ) − a ξ + η (λ − λ_n)/Δt − r(λ)``

- ``φ`` the stored energy, ``a ξ`` the heterogeneity's local pressure shift (Pa);
- ``η`` the viscosity (Pa·s);
- ``r ∈ [0, p_f]`` the rate-independent friction resistance (physics.md §8), acting only while
  the material compacts. It is regularised *elastically*, like a stiff spring in series with a
  slider: ``r = p_f g(x)``, ``x = k (λ_s − λ)/p_f`` with ``k = p_f/w`` and ``g`` a clip to
  ``[0, 1]`` with C¹-rounded corners. ``λ_s`` is the slider's stretch (an internal variable):
  compaction by more than ``w`` mobilises the full ``p_f``; expansion releases it at once; at
  rest the resistance sticks anywhere in ``[0, p_f]``. After the step ``λ_s ← λ + r/k``.
  Unlike a rate regularisation this is rate-independent and its stiffness ``k`` does not grow
  as ``Δt → 0``, so Newton stays well conditioned.

The matching incremental potential density is
``π(λ) = φ(λ) − a ξ (λ − 1) + η/(2Δt) (λ − λ_n)² + (p_f²/k) Γ(x)``, ``Γ' = g``, convex in the
last two terms; ``σ = π'``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..energy import Energy

__all__ = ["LocalLaw", "rounded_clip"]

Array = NDArray[np.float64]
_B = 0.05  # half-width of the rounded corners of the clip, in units of x


def rounded_clip(x: Array) -> tuple[Array, Array, Array]:
    """``(Γ, g, g')``: ``g`` clips ``x`` to ``[0, 1]`` with quadratic corners of half-width
    0.05 (C¹); ``Γ(x) = ∫_{−∞}^x g``."""
    b = _B
    g = np.clip(x, 0.0, 1.0)
    dg = ((x > b) & (x < 1.0 - b)).astype(np.float64)
    G = np.where(x <= -b, 0.0, np.where(x < 1.0 + b, 0.5 * g * g, 0.5 + (x - 1.0)))
    lo = (x > -b) & (x < b)
    if np.any(lo):
        xl = x[lo]
        g[lo] = (xl + b) ** 2 / (4 * b)
        dg[lo] = (xl + b) / (2 * b)
        G[lo] = (xl + b) ** 3 / (12 * b)
    mid = (x >= b) & (x <= 1.0 - b)
    G[mid] = b * b / 3.0 + 0.5 * (x[mid] ** 2 - b * b)
    hi = (x > 1.0 - b) & (x < 1.0 + b)
    if np.any(hi):
        xh = x[hi]
        g[hi] = 1.0 - (1.0 + b - xh) ** 2 / (4 * b)
        dg[hi] = (1.0 + b - xh) / (2 * b)
        G1 = b * b / 3.0 + 0.5 * ((1.0 - b) ** 2 - b * b)
        G[hi] = G1 + (xh - (1.0 - b)) - ((2 * b) ** 3 - (1.0 + b - xh) ** 3) / (12 * b)
    top = x >= 1.0 + b
    G1 = b * b / 3.0 + 0.5 * ((1.0 - b) ** 2 - b * b) + 2 * b - (2 * b) ** 3 / (12 * b)
    G[top] = G1 + (x[top] - (1.0 + b))
    return G, g, dg


@dataclass(frozen=True)
class LocalLaw:
    """The nodal constitutive terms of one column (see module docstring).

    Attributes
    ----------
    energy
        Stored energy φ (the friction term removed when it is treated as dissipation).
    shift
        ``a ξ`` at the nodes, Pa, or ``None`` without heterogeneity.
    eta
        Viscosity, Pa·s.
    p_f
        Friction resistance, Pa (0: none).
    w
        Stretch over which the resistance is mobilised (``k = p_f/w``).
    """

    energy: Energy
    shift: Array | None
    eta: float
    p_f: float
    w: float

    @property
    def k(self) -> float:
        """Stiffness of the resistance's regularising spring, Pa."""
        return self.p_f / self.w

    def _x(self, lam: Array, lam_s: Array) -> Array:
        return (lam_s - lam) / self.w

    def stress(self, lam: Array, lam_n: Array, lam_s: Array | None, dt: float) -> tuple[Array, Array]:
        """Nodal stress ``σ`` and its derivative ``dσ/dλ`` (Pa)."""
        s = self.energy.dphi(lam) + self.eta * (lam - lam_n) / dt
        ds = self.energy.d2phi(lam) + self.eta / dt
        if self.shift is not None:
            s = s - self.shift
        if self.p_f > 0.0 and lam_s is not None:
            _, g, dg = rounded_clip(self._x(lam, lam_s))
            s = s - self.p_f * g
            ds = ds + self.k * dg
        return s, ds

    def potential(self, lam: Array, lam_n: Array, lam_s: Array | None, dt: float) -> Array:
        """Nodal incremental potential density ``π`` (Pa)."""
        pi = self.energy.phi(lam) + 0.5 * self.eta / dt * (lam - lam_n) ** 2
        if self.shift is not None:
            pi = pi - self.shift * (lam - 1.0)
        if self.p_f > 0.0 and lam_s is not None:
            G, _, _ = rounded_clip(self._x(lam, lam_s))
            pi = pi + self.p_f * self.w * G
        return pi

    def stored(self, lam: Array) -> Array:
        """Stored energy density ``φ(λ) − a ξ (λ − 1)`` (Pa)."""
        e = self.energy.phi(lam)
        return e - self.shift * (lam - 1.0) if self.shift is not None else e

    def resistance(self, lam: Array, lam_s: Array | None) -> Array:
        """Mobilised resistance ``r`` (Pa)."""
        if self.p_f == 0.0 or lam_s is None:
            return np.zeros_like(lam)
        return self.p_f * rounded_clip(self._x(lam, lam_s))[1]

    def slider_update(self, lam: Array, lam_s: Array | None) -> Array | None:
        """The slider after the step: ``λ_s ← λ + r/k``."""
        if self.p_f == 0.0 or lam_s is None:
            return lam_s
        return lam + self.resistance(lam, lam_s) / self.k
