"""The column's 1D grid: nodes, lumped (trapezoidal) weights and the P1 stiffness.

Nodes ``X_i = i h`` on ``[0, L]`` (``X = 0`` the ram face). With P1 elements and nodal
(trapezoidal) quadrature, ``∫ f w_i dX ≈ m_i f_i`` with ``m_i = h`` inside and ``h/2`` at the
ends, and ``∫ λ_X w_i' dX = (K λ)_i`` with ``K = tridiag(−1, 2, −1)/h`` (ends ``1/h``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

__all__ = ["Grid"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Grid:
    """Uniform grid of ``elements`` P1 elements on a column of height ``length`` (m)."""

    length: float
    elements: int

    @property
    def h(self) -> float:
        """Element size, m."""
        return self.length / self.elements

    @property
    def nodes(self) -> int:
        return self.elements + 1

    @cached_property
    def X(self) -> Array:
        """Reference coordinates of the nodes, m."""
        return np.linspace(0.0, self.length, self.nodes)

    @cached_property
    def weights(self) -> Array:
        """Lumped weights ``m_i`` (m): ``∫ f dX ≈ Σ m_i f_i``."""
        m = np.full(self.nodes, self.h)
        m[0] = m[-1] = 0.5 * self.h
        return m

    @cached_property
    def stiffness_diagonal(self) -> Array:
        """Diagonal of ``K`` (1/m)."""
        k = np.full(self.nodes, 2.0 / self.h)
        k[0] = k[-1] = 1.0 / self.h
        return k

    def laplacian(self, lam: Array) -> Array:
        """``K λ`` (1/m): the weak form of ``−λ_XX`` with natural ends."""
        d = np.diff(lam) / self.h
        out = np.zeros_like(lam)
        out[:-1] -= d
        out[1:] += d
        return out

    def gradient_energy(self, lam: Array) -> float:
        """``½ ∫ λ_X² dX`` for the P1 interpolant (1/m · m = dimensionless·m)."""
        return float(0.5 * np.sum(np.diff(lam) ** 2) / self.h)

    def integral(self, f: Array) -> float:
        """Trapezoidal ``∫ f dX``."""
        return float(np.dot(self.weights, f))

    def cumulative(self, f: Array) -> Array:
        """``∫_0^{X_i} f dX`` (trapezoidal) at every node."""
        out = np.zeros_like(f)
        out[1:] = np.cumsum(0.5 * self.h * (f[1:] + f[:-1]))
        return out
