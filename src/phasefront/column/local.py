"""Pointwise (nodal) terms of the column's stress and incremental potential.

Nominal stress at a node, backward Euler with step ``Δt`` from ``λ_n``:

``σ(λ) = φ'(λ) − a ξ + η (λ − λ_n)/Δt − p_f S(z)``,  ``z = −(λ − λ_n)/(ε Δt)``

- ``φ`` the stored energy, ``a ξ`` the heterogeneity's local pressure shift (Pa);
- ``η`` the viscosity (Pa·s);
- ``p_f S(z)`` the rate-independent friction resistance (physics.md §8): ``S`` is the C¹
  smooth step ``z²(3 − 2z)`` on ``[0, 1]`` (0 below, 1 above), so the resistance is off while the
  material expands or rests and fully on once it compacts faster than ``ε`` (1/s).

The matching incremental potential density is
``π(λ) = φ(λ) − a ξ (λ − 1) + η/(2Δt) (λ − λ_n)² + p_f ε Δt F(z)``, ``F' = S``, convex in the
last two terms; ``σ = π'``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..energy import Energy

__all__ = ["LocalLaw", "smooth_step"]

Array = NDArray[np.float64]


def smooth_step(z: Array) -> tuple[Array, Array, Array]:
    """``(F, S, S')`` of the C¹ step ``S(z) = z²(3 − 2z)`` on ``[0, 1]``; ``F = ∫_0^z S``."""
    zc = np.clip(z, 0.0, 1.0)
    S = zc * zc * (3.0 - 2.0 * zc)
    dS = np.where((z > 0.0) & (z < 1.0), 6.0 * zc * (1.0 - zc), 0.0)
    F = np.where(z < 1.0, zc**3 - 0.5 * zc**4, 0.5 + (z - 1.0))
    return F, S, dS


@dataclass(frozen=True)
class LocalLaw:
    """The nodal constitutive terms of one column (see module docstring).

    Attributes
    ----------
    energy
        Stored energy φ (the friction term removed when it is treated as dissipation).
    shift
        ``a ξ`` at the nodes, Pa (zeros without heterogeneity), or ``None``.
    eta
        Viscosity, Pa·s.
    p_f
        Friction resistance, Pa (0: none).
    eps_rate
        Regularisation rate ``ε`` of the resistance, 1/s.
    """

    energy: Energy
    shift: Array | None
    eta: float
    p_f: float
    eps_rate: float

    def stress(self, lam: Array, lam_n: Array, dt: float) -> tuple[Array, Array]:
        """Nodal stress ``σ`` and its derivative ``dσ/dλ`` (Pa)."""
        s = self.energy.dphi(lam) + self.eta * (lam - lam_n) / dt
        ds = self.energy.d2phi(lam) + self.eta / dt
        if self.shift is not None:
            s = s - self.shift
        if self.p_f > 0.0:
            w = self.eps_rate * dt
            _, S, dS = smooth_step(-(lam - lam_n) / w)
            s = s - self.p_f * S
            ds = ds + self.p_f * dS / w
        return s, ds

    def potential(self, lam: Array, lam_n: Array, dt: float) -> Array:
        """Nodal incremental potential density ``π`` (Pa)."""
        pi = self.energy.phi(lam) + 0.5 * self.eta / dt * (lam - lam_n) ** 2
        if self.shift is not None:
            pi = pi - self.shift * (lam - 1.0)
        if self.p_f > 0.0:
            w = self.eps_rate * dt
            F, _, _ = smooth_step(-(lam - lam_n) / w)
            pi = pi + self.p_f * w * F
        return pi

    def stored(self, lam: Array) -> Array:
        """Stored energy density ``φ(λ) − a ξ (λ − 1)`` (Pa)."""
        e = self.energy.phi(lam)
        return e - self.shift * (lam - 1.0) if self.shift is not None else e

    def resistance_work(self, lam: Array, lam_n: Array, dt: float) -> Array:
        """Work dissipated by the friction resistance over the step, per volume (Pa)."""
        if self.p_f == 0.0:
            return np.zeros_like(lam)
        _, S, _ = smooth_step(-(lam - lam_n) / (self.eps_rate * dt))
        return self.p_f * S * (lam_n - lam)
