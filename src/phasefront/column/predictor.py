"""The front-following predictor: the first Newton iterate of a column step near a moving front.

The BDF predictors extrapolate each node in time, ``λᵖ_i = Σ_k g_k λ_k,i`` (``λ_0 = λ_n``,
``λ_1 = λ_{n−1}``, …; linear, quadratic or cubic weights ``g_k`` of :mod:`.bdf`). A front
crossing node ``i`` is a travelling wave there, ``λ(X, t) = Λ(X − s(t))``, which a polynomial in
``t`` follows poorly once ``Δt`` is a fair part of the front's transit time ``δ/V``: at
``δ = L/40``, 200 elements, BDF3 at rtol 1e-3 the cubic's error at the front is 5e-3 in ``λ``,
a first residual of 0.7 of the pressure scale, and Newton needs three iterations a step.

The same extrapolation in the frame that moves with the front is exact for a travelling wave
of any shape: with ``ξ_k`` the front's position in level ``k`` (the one crossing of the level
``λ_mid``, in node units), ``ξ* = Σ_k g_k ξ_k`` the extrapolated position,

    λᵖ(i) = Σ_k g_k λ_k(i − ξ* + ξ_k),

each level read between its nodes by 6-point Lagrange interpolation (clamped at the ends).
Within ``3δ`` of ``ξ*`` this replaces the pointwise extrapolation; between ``3δ`` and ``6δ``
the two are blended by a smoothstep; beyond ``6δ`` (the phases, where the pointwise one is
accurate and wall friction makes ``λ`` vary along the column) nothing changes. It is used
only when every level has exactly one crossing and the front moved less than ``6δ`` across
them; otherwise the pointwise extrapolation is the guess. Frictionless columns only: with
wall friction the pressure field's first iterate stays ``p_n`` and the front-following ``λ``
measured more iterations (the paper column with wall friction, 100 elements: 1379 → 1589).

Only Newton's starting point moves: the step's equations, its convergence test and the time
error estimate (Milne's device, on the pointwise extrapolation; :mod:`phasefront.stepping.
time_error`) are untouched. Measured (column, ``δ = L/200``, 1000 elements, BDF3, rtol 1e-3):
1296 → 783 Newton iterations at the same 421 steps and the same plateau to 1e-8.

:mod:`._predictor_kernel` is the compiled twin (loops, the same operations in the same order:
``tests/unit/test_column_predictor.py`` checks the two agree to the last bit).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .bdf import cubic_extrapolation, quadratic_extrapolation

__all__ = ["INNER", "OUTER", "STATE_KEY", "pointwise_guess", "crossing", "content", "sample",
           "comoving_guess", "choice"]

Array = NDArray[np.float64]

#: the blend's inner and outer radius around the extrapolated front, in interface widths δ
INNER, OUTER = 3.0, 6.0
#: the state entry that says which predictor the next step starts from (1.0: the
#: front-following one, 0.0: the pointwise one); see :func:`choice`
STATE_KEY = "front_following"


def pointwise_guess(state: Mapping[str, Any], dt: float, order: int,
                    base: Array) -> tuple[Array, list[Array], tuple[float, ...]]:
    """The BDF predictor of the step ``t_n → t_n + dt`` from ``state``: the cubic through the
    last four states (BDF3), the quadratic through three (BDF3's second step), the linear
    extrapolation of the last step (BDF2, backward Euler); ``base`` (the first step) when
    there is no history. Returns ``(guess, levels, weights)`` (``levels`` empty for ``base``);
    :func:`._step_kernel.step_setup` computes the same numbers."""
    lam_n = state["lam"]
    bdf3 = (order == 3 and state["dt"] > 0 and state.get("dt_prev", 0.0) > 0.0
            and "lam_prev2" in state and "u_prev2" in state)
    if bdf3 and state.get("dt_prev2", 0.0) > 0.0 and "lam_prev3" in state:  # BDF3: cubic
        g = cubic_extrapolation(dt, state["dt"], state["dt_prev"], state["dt_prev2"])
        lv = [lam_n, state["lam_prev"], state["lam_prev2"], state["lam_prev3"]]
        return g[0] * lv[0] + g[1] * lv[1] + g[2] * lv[2] + g[3] * lv[3], lv, g
    if bdf3:  # BDF3's second step: the quadratic
        g = quadratic_extrapolation(dt, state["dt"], state["dt_prev"])
        lv = [lam_n, state["lam_prev"], state["lam_prev2"]]
        return g[0] * lv[0] + g[1] * lv[1] + g[2] * lv[2], lv, g
    if state["dt"] > 0 and "lam_prev" in state:
        w = dt / state["dt"]
        return lam_n + w * (lam_n - state["lam_prev"]), [lam_n, state["lam_prev"]], (1.0 + w, -w)
    return base, [], ()


def crossing(lam: Array, level: float) -> float:
    """Position (node units, ``i + t``) of the one crossing of ``level`` by ``λ`` (linear
    between the nodes); ``nan`` unless ``λ`` crosses it exactly once."""
    below = lam < level
    idx = np.flatnonzero(below[1:] != below[:-1])
    if idx.size != 1:
        return math.nan
    i = int(idx[0])
    t = (level - lam[i]) / (lam[i + 1] - lam[i])
    return float(i + t)


def sample(lam: Array, xi: Array) -> Array:
    """``λ`` at the node-unit positions ``xi``: 6-point Lagrange interpolation on the nodes
    ``⌊ξ⌋ − 2 … ⌊ξ⌋ + 3`` (indices clamped to the column; ``ξ`` outside it reads the end
    value). Sixth order: at ``δ = 4.5 h`` the 4-point rule's error made the front-following
    guess worse than the pointwise one at rtol 1e-4 (489 against 401 Newton iterations)."""
    n = lam.shape[0]
    fi = np.minimum(np.maximum(np.floor(xi), 0.0), n - 2.0)
    t = np.minimum(np.maximum(xi - fi, 0.0), 1.0)
    i = fi.astype(np.intp)
    top = n - 1
    dm2, dm1, d0, d1, d2, d3 = t + 2.0, t + 1.0, t, t - 1.0, t - 2.0, t - 3.0
    out = (dm1 * d0 * d1 * d2 * d3 / -120.0) * lam[np.maximum(i - 2, 0)]
    out = out + (dm2 * d0 * d1 * d2 * d3 / 24.0) * lam[np.maximum(i - 1, 0)]
    out = out + (dm2 * dm1 * d1 * d2 * d3 / -12.0) * lam[i]
    out = out + (dm2 * dm1 * d0 * d2 * d3 / 12.0) * lam[i + 1]
    out = out + (dm2 * dm1 * d0 * d1 * d3 / -24.0) * lam[np.minimum(i + 2, top)]
    return out + (dm2 * dm1 * d0 * d1 * d2 / 120.0) * lam[np.minimum(i + 3, top)]


def content(lam: Array, lo: int, hi: int, lam_H: float, lam_L: float) -> float:
    """The H content ``Σ_{lo ≤ i < hi} (λ_L − λ_i)/(λ_L − λ_H)`` of the nodes ``lo … hi − 1``
    (node units; summed in node order). A profile translating by ``Δ`` nodes with its tails
    inside the window changes it by ``Δ`` to within the aliasing of the sampled profile
    (``~e^{−π² w}`` for a tanh of ``w`` nodes): the front's displacement between levels,
    where the crossing of ``λ_mid`` interpolated linearly between two nodes is off by up to
    ~1e-2 nodes (more than the whole guess error it would cause, amplified by ``Σ|g_k|``)."""
    terms = (lam_L - lam[lo:hi]) / (lam_L - lam_H)
    return float(np.add.accumulate(terms)[-1]) if terms.size else 0.0  # sequential


def comoving_guess(guess: Array, levels: Sequence[Array], weights: Sequence[float],
                   level: float, width: float, lam_H: float, lam_L: float) -> Array:
    """The front-following predictor (module docstring): ``guess`` (the pointwise
    extrapolation ``Σ_k g_k λ_k``) with the co-moving extrapolation blended in around the
    front; ``guess`` itself when it does not apply. ``levels``/``weights``: ``λ_0, λ_1, …``
    and ``g_k``; ``width``: the interface width δ in node units (``δ/h``; ≤ 0: off). The
    front's positions: the crossing of ``level`` in ``λ_0``, displaced by the change of
    :func:`content` over ``12δ`` around it for the older levels."""
    if not width > 0.0:
        return guess
    fronts = [crossing(lam, level) for lam in levels]
    if not all(math.isfinite(f) for f in fronts):
        return guess
    outer = OUTER * width
    if any(abs(f - fronts[0]) > outer for f in fronts):
        return guess
    n = guess.shape[0]
    lo = max(int(math.floor(fronts[0] - 2.0 * outer)), 0)
    hi = min(int(math.ceil(fronts[0] + 2.0 * outer)) + 1, n)
    sign = 1.0 if levels[0][lo] < level else -1.0  # H at the low end: H content grows ahead
    c0 = content(levels[0], lo, hi, lam_H, lam_L)
    pos = [fronts[0]] + [fronts[0] + sign * (content(lam, lo, hi, lam_H, lam_L) - c0)
                         for lam in levels[1:]]
    star = 0.0
    for g, f in zip(weights, pos):
        star = star + g * f
    lo = max(int(math.floor(star - outer)), 0)
    hi = min(int(math.ceil(star + outer)) + 1, n)
    if lo >= hi:
        return guess
    rel = np.arange(lo, hi, dtype=np.float64) - star
    b = np.minimum(np.maximum((outer - np.abs(rel)) / ((OUTER - INNER) * width), 0.0), 1.0)
    b = b * b * (3.0 - 2.0 * b)
    new = weights[0] * sample(levels[0], rel + pos[0])
    for g, lam, f in zip(weights[1:], levels[1:], pos[1:]):
        new = new + g * sample(lam, rel + f)
    out = guess.copy()
    seg = out[lo:hi]
    on = b > 0.0
    seg[on] = seg[on] + b[on] * (new[on] - seg[on])
    return out


def choice(pointwise: Array, comoving: Array, lam: Array, flag: float) -> float:
    """The predictor the next step starts from (:data:`STATE_KEY`): 1.0 if the front-following
    guess of this step was closer to its converged ``λ`` than the pointwise one (max norm over
    the nodes where the two differ), 0.0 if not; ``flag`` when they do not differ.

    A front pinned by the lattice (``h`` near ``δ/3``) moves in jumps, not as a translating
    profile; there the pointwise extrapolation is the better guess, and this choice, made on
    the step just taken, keeps it (the seeded quartic column at 160 elements, BDF3, rtol 1e-3:
    median guess errors 2.1e-3 pointwise against 8.2e-3 front-following)."""
    on = comoving != pointwise
    if not np.any(on):
        return flag
    e_c = float(np.max(np.abs(comoving[on] - lam[on])))
    e_p = float(np.max(np.abs(pointwise[on] - lam[on])))
    return 1.0 if e_c < e_p else 0.0
