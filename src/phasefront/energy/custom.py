"""User-supplied φ(λ) as Python callables, with derivatives filled in numerically if missing.

Missing derivatives use 4th-order finite differences (central inside the domain, one-sided
within two steps of an edge, so the callable is never evaluated outside ``domain``):

- ``dphi`` from ``phi``: step ``h = 1e-3·w`` (``w`` the domain width); truncation ``O(h⁴)`` and
  round-off ``~ε|φ|/h`` give a relative error of about 1e-11 for smooth energies.
- ``d2phi`` from ``dphi`` (given or numerical) with the same stencil, about 1e-9 relative when
  both are numerical.

The Maxwell polish then solves the tangent equations to the accuracy of ``dphi`` (≈ 1e-11).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .base import Energy, FloatArray, as_array

__all__ = ["Custom"]

Func = Callable[[FloatArray], Any]

_CENTRAL = (np.array([-2.0, -1.0, 1.0, 2.0]), np.array([1.0, -8.0, 8.0, -1.0]) / 12.0)
_FORWARD = (np.array([0.0, 1.0, 2.0, 3.0, 4.0]), np.array([-25.0, 48.0, -36.0, 16.0, -3.0]) / 12.0)


def _derivative(f: Func, lam: FloatArray, h: float, lo: float, hi: float) -> FloatArray:
    """4th-order finite-difference derivative of ``f`` at ``lam`` staying inside ``[lo, hi]``."""
    lam = as_array(lam)
    out = np.empty_like(lam)
    flat, res = lam.ravel(), out.ravel()
    near_lo = flat - 2 * h < lo
    near_hi = (flat + 2 * h > hi) & ~near_lo
    inner = ~(near_lo | near_hi)
    for mask, (offsets, weights), sign in ((inner, _CENTRAL, 1.0), (near_lo, _FORWARD, 1.0),
                                           (near_hi, _FORWARD, -1.0)):
        if np.any(mask):
            x = flat[mask]
            acc = sum(w * _call(f, x + sign * o * h) for o, w in zip(offsets, weights))
            res[mask] = sign * acc / h
    return out


def _call(f: Func, x: FloatArray) -> FloatArray:
    y = np.asarray(f(x), dtype=np.float64)
    if y.shape != x.shape:
        y = np.asarray(np.vectorize(lambda v: float(f(v)))(x), dtype=np.float64)
    return y


class Custom(Energy):
    """An energy from callables.

    Parameters
    ----------
    phi
        ``φ(λ)``, Pa; should accept numpy arrays (scalar-only callables are vectorised, slowly).
    dphi, d2phi
        Optional analytic derivatives; computed numerically when omitted (see module docstring).
    domain
        ``(lam_min, lam_max)`` over which the callables are defined.
    """

    model = None

    def __init__(self, phi: Func, dphi: Func | None = None, d2phi: Func | None = None,
                 domain: tuple[float, float] = (0.5, 1.5)) -> None:
        if not callable(phi):
            raise ValueError("Custom: phi must be callable")
        for name, f in (("dphi", dphi), ("d2phi", d2phi)):
            if f is not None and not callable(f):
                raise ValueError(f"Custom: {name} must be callable or None")
        lo, hi = (float(v) for v in domain)
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
            raise ValueError(f"Custom: domain must be finite with 0 < lam_min < lam_max, got {domain}")
        self._phi, self._dphi, self._d2phi = phi, dphi, d2phi
        self._domain = (lo, hi)
        self._h = 1e-3 * (hi - lo)

    def __repr__(self) -> str:
        return f"Custom({getattr(self._phi, '__name__', 'phi')}, domain={self._domain})"

    @property
    def domain(self) -> tuple[float, float]:
        return self._domain

    @property
    def batch_shape(self) -> tuple[int, ...]:
        return ()

    def _parameters(self) -> dict[str, Any]:
        return {}

    @property
    def numerical_derivatives(self) -> tuple[bool, bool]:
        """Whether ``(dphi, d2phi)`` are computed by finite differences."""
        return self._dphi is None, self._d2phi is None

    def phi(self, lam: ArrayLike) -> FloatArray:
        return _call(self._phi, as_array(lam))

    def dphi(self, lam: ArrayLike) -> FloatArray:
        if self._dphi is not None:
            return _call(self._dphi, as_array(lam))
        return _derivative(self._phi, as_array(lam), self._h, *self._domain)

    def d2phi(self, lam: ArrayLike) -> FloatArray:
        if self._d2phi is not None:
            return _call(self._d2phi, as_array(lam))
        return _derivative(self.dphi, as_array(lam), self._h, *self._domain)

    def take(self, index: int | tuple[int, ...]) -> Energy:
        return self
