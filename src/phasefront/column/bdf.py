"""The column's variable-step BDF schemes (``numerics.scheme``): orders, the BDF3 rate
coefficients and the extra history a BDF3 state carries.

BDF3 writes the rate at ``t = t_n + Δt`` as the derivative of the cubic through
``(t, λ), (t_n, λ_n), (t_{n−1}, λ_{n−1}), (t_{n−2}, λ_{n−2})``:
``λ_t ≈ c₀λ + c₁λ_n + c₂λ_{n−1} + c₃λ_{n−2}`` — third order in ``Δt``; variable-step BDF3
is stable when (almost) all adjacent step ratios are below 2.553 (Z. Li, H.-l. Liao,
"Stability of variable-step BDF2 and BDF3 methods", arXiv:2201.00527), and the driver grows
``Δt`` by at most 2 per step. Its states carry ``dt_prev``,
``dt_prev2`` (``Δt_{n−1}``, ``Δt_{n−2}``), ``u_prev2`` and ``lam_prev3`` besides BDF2's
``lam_prev``, ``lam_prev2``, ``u_prev``; the error estimate is Milne's with the cubic extrapolation
(:func:`phasefront.stepping.time_error.milne_error`).
"""

from __future__ import annotations

from typing import Any

__all__ = ["SCHEME_ORDER", "EFFECTIVE_STEP_FACTOR", "bdf3_coefficients", "bdf3_history",
           "quadratic_extrapolation", "cubic_extrapolation"]

#: ``numerics.scheme`` → order of the time integration.
SCHEME_ORDER = {"euler": 1, "bdf2": 2, "bdf3": 3}

#: ``Δt/Δt*`` at constant steps (``Δt*`` the effective step of the viscous rate
#: ``η(λ − λ*)/Δt*``): 1, 3/2, 11/6. The step limit of a spinodal state bounds ``Δt*``.
EFFECTIVE_STEP_FACTOR = {1: 1.0, 2: 1.5, 3: 11.0 / 6.0}


def bdf3_coefficients(dt: float, dt_n: float, dt_n1: float) -> tuple[float, float, float, float]:
    """``(c₀, c₁, c₂, c₃)`` (1/s) of the BDF3 rate for the steps ``Δt``, ``Δt_n``, ``Δt_{n−1}``:
    with ``a = Δt``, ``b = a + Δt_n``, ``c = b + Δt_{n−1}`` (the distances back from ``t``),
    ``c₀ = 1/a + 1/b + 1/c``, ``c₁ = −bc/(a(b−a)(c−a))``, ``c₂ = ac/(b(b−a)(c−b))``,
    ``c₃ = −ab/(c(c−a)(c−b))``; constant steps: ``(11/6, −3, 3/2, −1/3)/Δt``. The compiled path
    runs this function compiled by numba (:mod:`._bdf_kernel`)."""
    a = dt
    b = a + dt_n
    c = b + dt_n1
    c0 = 1.0 / a + 1.0 / b + 1.0 / c
    c1 = -(b * c) / (a * (b - a) * (c - a))
    c2 = (a * c) / (b * (b - a) * (c - b))
    c3 = -(a * b) / (c * (c - a) * (c - b))
    return c0, c1, c2, c3


def quadratic_extrapolation(dt: float, dt_n: float, dt_n1: float) -> tuple[float, float, float]:
    """Weights ``(w₀, w₁, w₂)`` of ``λ_n, λ_{n−1}, λ_{n−2}`` in the quadratic extrapolation to
    ``t_n + Δt`` — BDF3's Newton predictor (BDF2's is linear): with ``a, b, c`` as in
    :func:`bdf3_coefficients`, ``w₀ = bc/(Δt_n(Δt_n + Δt_{n−1}))``, ``w₁ = −ac/(Δt_n Δt_{n−1})``,
    ``w₂ = ab/((Δt_n + Δt_{n−1})Δt_{n−1})``; constant steps: ``(3, −3, 1)``."""
    a = dt
    b = a + dt_n
    c = b + dt_n1
    return (b * c) / (dt_n * (dt_n + dt_n1)), -(a * c) / (dt_n * dt_n1), \
        (a * b) / ((dt_n + dt_n1) * dt_n1)


def cubic_extrapolation(dt: float, dt_n: float, dt_n1: float,
                        dt_n2: float) -> tuple[float, float, float, float]:
    """Weights ``(w₀, w₁, w₂, w₃)`` of ``λ_n … λ_{n−3}`` in the cubic extrapolation to
    ``t_n + Δt`` — BDF3's Newton predictor once four states exist (22 % fewer Newton iterations
    than the quadratic on the δ = L/200 benchmark at rtol 1e-3). With ``a, b, c`` as in
    :func:`bdf3_coefficients`, ``e = c + Δt_{n−2}`` and ``s₁ = Δt_n``, ``s₂ = s₁ + Δt_{n−1}``,
    ``s₃ = s₂ + Δt_{n−2}``: ``w₀ = bce/(s₁s₂s₃)``, ``w₁ = −ace/(s₁Δt_{n−1}(Δt_{n−1} + Δt_{n−2}))``,
    ``w₂ = abe/(s₂Δt_{n−1}Δt_{n−2})``, ``w₃ = −abc/(s₃(Δt_{n−1} + Δt_{n−2})Δt_{n−2})``; constant
    steps: ``(4, −6, 4, −1)``."""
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


def bdf3_history(state: dict[str, Any]) -> dict[str, Any]:
    """The BDF3 entries of the state after ``state``: its step as ``dt_prev`` and its
    ``dt_prev`` as ``dt_prev2``, its ``u_prev`` as ``u_prev2`` and its ``lam_prev2`` as
    ``lam_prev3`` (those it has)."""
    out: dict[str, Any] = {"dt_prev": float(state.get("dt", 0.0)),
                           "dt_prev2": float(state.get("dt_prev", 0.0))}
    if "u_prev" in state:
        out["u_prev2"] = state["u_prev"]
    if "lam_prev2" in state:
        out["lam_prev3"] = state["lam_prev2"]
    return out
