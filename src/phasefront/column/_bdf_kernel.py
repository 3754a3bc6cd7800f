"""The compiled twins of :mod:`phasefront.column.bdf` (BDF3's rate coefficients and its
predictors' extrapolation weights), for :func:`._step_kernel.step_setup`: the same operations
in the same order, so both paths compute the same numbers to the last bit."""

from __future__ import annotations

import numba

__all__ = ["bdf3_coefficients", "quadratic_extrapolation", "cubic_extrapolation"]

_NJ = dict(cache=True, nogil=True, error_model="numpy")


@numba.njit(**_NJ)
def bdf3_coefficients(dt: float, dt_n: float, dt_n1: float) -> tuple[float, float, float, float]:
    """``(c₀, c₁, c₂, c₃)`` of the variable-step BDF3 rate ``λ_t ≈ c₀λ + c₁λ_n + c₂λ_{n−1} +
    c₃λ_{n−2}`` (the derivative at ``t`` of the cubic through the four points; 1/s), with
    ``a = Δt``, ``b = a + Δt_n``, ``c = b + Δt_{n−1}`` the distances back from ``t``:
    ``c₀ = 1/a + 1/b + 1/c``, ``c₁ = −bc/(a(b−a)(c−a))``, ``c₂ = ac/(b(b−a)(c−b))``,
    ``c₃ = −ab/(c(c−a)(c−b))`` (constant steps: 11/6, −3, 3/2, −1/3 over Δt)."""
    a = dt
    b = a + dt_n
    c = b + dt_n1
    c0 = 1.0 / a + 1.0 / b + 1.0 / c
    c1 = -(b * c) / (a * (b - a) * (c - a))
    c2 = (a * c) / (b * (b - a) * (c - b))
    c3 = -(a * b) / (c * (c - a) * (c - b))
    return c0, c1, c2, c3


@numba.njit(**_NJ)
def quadratic_extrapolation(dt: float, dt_n: float, dt_n1: float) -> tuple[float, float, float]:
    """Weights of ``λ_n, λ_{n−1}, λ_{n−2}`` in the quadratic extrapolation to ``t_n + Δt``
    (:func:`phasefront.column.bdf.quadratic_extrapolation`, same operations)."""
    a = dt
    b = a + dt_n
    c = b + dt_n1
    return (b * c) / (dt_n * (dt_n + dt_n1)), -(a * c) / (dt_n * dt_n1), \
        (a * b) / ((dt_n + dt_n1) * dt_n1)


@numba.njit(**_NJ)
def cubic_extrapolation(dt: float, dt_n: float, dt_n1: float,
                        dt_n2: float) -> tuple[float, float, float, float]:
    """Weights of ``λ_n … λ_{n−3}`` in the cubic extrapolation to ``t_n + Δt``
    (:func:`phasefront.column.bdf.cubic_extrapolation`, same operations)."""
    a = dt
    b = a + dt_n
    c = b + dt_n1
    e = c + dt_n2
    s1 = dt_n
    s2 = s1 + dt_n1
    s3 = s2 + dt_n2
    q = dt_n1 + dt_n2
    return ((b * c * e) / (s1 * s2 * s3), -(a * c * e) / (s1 * dt_n1 * q),
            (a * b * e) / (s2 * dt_n1 * dt_n2), -(a * b * c) / (s3 * q * dt_n2))
