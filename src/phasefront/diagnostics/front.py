"""Front tracking on a P1 stretch profile: level crossings of ``λ_mid = (λ_L + λ_H)/2``.

A node is in H where ``λ < λ_mid``. The front is the first crossing from H to L counted from the
ram (``X = 0``), located by linear interpolation inside the element (sub-element accuracy);
``0`` when the ram node is not in H (no nucleus at the ram).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["front_crossings", "h_fraction"]

Array = NDArray[np.float64]


def front_crossings(X: Array, lam: Array, level: float) -> tuple[float, int]:
    """``(X_f, n_H)``: reference position of the ram-side front and the number of H domains."""
    below = lam < level
    starts = int(np.count_nonzero(below[1:] & ~below[:-1])) + int(below[0])
    if not below[0]:
        return 0.0, starts
    exits = np.flatnonzero(below[:-1] & ~below[1:])
    if exits.size == 0:
        return float(X[-1]), starts
    i = int(exits[0])
    t = (level - lam[i]) / (lam[i + 1] - lam[i])
    return float(X[i] + t * (X[i + 1] - X[i])), starts


def h_fraction(X: Array, lam: Array, level: float) -> float:
    """Reference length where the P1 interpolant of ``λ`` is below ``level`` (m)."""
    a, b = lam[:-1] - level, lam[1:] - level
    h = np.diff(X)
    both = (a < 0) & (b < 0)
    mixed = (a < 0) != (b < 0)
    frac = np.zeros_like(h)
    frac[both] = 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(mixed, a / (a - b), 0.0)
    frac[mixed] = np.where(a[mixed] < 0, t[mixed], 1.0 - t[mixed])
    return float(np.sum(frac * h))
