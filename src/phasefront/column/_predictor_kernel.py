"""Compiled twin of :mod:`phasefront.column.predictor` (numba): the front-following predictor
of a column step for :func:`._step_kernel.step_setup`, the same operations in the same order
as the numpy reference (loops instead of array expressions), so both paths start Newton from
the same bits. Imported only by the compiled column path.
"""

from __future__ import annotations

import math
from typing import Any

import numba

from .predictor import INNER, OUTER

__all__ = ["crossing", "content", "sample_point", "comoving_into", "choice"]

_NJ = dict(cache=True, nogil=True, error_model="numpy")


@numba.njit(**_NJ)
def crossing(lam: Any, level: float) -> float:
    """:func:`.predictor.crossing`."""
    n = lam.shape[0]
    count = 0
    at = 0
    for i in range(n - 1):
        if (lam[i] < level) != (lam[i + 1] < level):
            count += 1
            at = i
            if count > 1:
                return math.nan
    if count != 1:
        return math.nan
    t = (level - lam[at]) / (lam[at + 1] - lam[at])
    return at + t


@numba.njit(**_NJ, inline="always")
def sample_point(lam: Any, xi: float) -> float:
    """One point of :func:`.predictor.sample`."""
    n = lam.shape[0]
    fi = min(max(math.floor(xi), 0.0), n - 2.0)
    t = min(max(xi - fi, 0.0), 1.0)
    i = int(fi)
    top = n - 1
    dm2, dm1, d0, d1, d2, d3 = t + 2.0, t + 1.0, t, t - 1.0, t - 2.0, t - 3.0
    out = (dm1 * d0 * d1 * d2 * d3 / -120.0) * lam[max(i - 2, 0)]
    out = out + (dm2 * d0 * d1 * d2 * d3 / 24.0) * lam[max(i - 1, 0)]
    out = out + (dm2 * dm1 * d1 * d2 * d3 / -12.0) * lam[i]
    out = out + (dm2 * dm1 * d0 * d2 * d3 / 12.0) * lam[i + 1]
    out = out + (dm2 * dm1 * d0 * d1 * d3 / -24.0) * lam[min(i + 2, top)]
    return out + (dm2 * dm1 * d0 * d1 * d2 / 120.0) * lam[min(i + 3, top)]


@numba.njit(**_NJ)
def content(lam: Any, lo: int, hi: int, lam_H: float, lam_L: float) -> float:
    """:func:`.predictor.content`."""
    jump = lam_L - lam_H
    acc = 0.0
    for i in range(lo, hi):
        acc = acc + (lam_L - lam[i]) / jump
    return acc


@numba.njit(**_NJ)
def comoving_into(guess: Any, nlev: int, l0: Any, l1: Any, l2: Any, l3: Any, g0: float,
                  g1: float, g2: float, g3: float, level: float, width: float, lam_H: float,
                  lam_L: float) -> bool:
    """:func:`.predictor.comoving_guess` in place on ``guess`` for the ``nlev`` (2–4) levels
    ``l0 …`` with weights ``g0 …``; whether it applied."""
    if not width > 0.0:
        return False
    f0 = crossing(l0, level)
    f1 = crossing(l1, level)
    f2 = crossing(l2, level) if nlev >= 3 else f0
    f3 = crossing(l3, level) if nlev >= 4 else f0
    if not (math.isfinite(f0) and math.isfinite(f1) and math.isfinite(f2)
            and math.isfinite(f3)):
        return False
    outer = OUTER * width
    if abs(f1 - f0) > outer or abs(f2 - f0) > outer or abs(f3 - f0) > outer:
        return False
    n = guess.shape[0]
    lo = max(int(math.floor(f0 - 2.0 * outer)), 0)
    hi = min(int(math.ceil(f0 + 2.0 * outer)) + 1, n)
    sign = 1.0 if l0[lo] < level else -1.0
    c0 = content(l0, lo, hi, lam_H, lam_L)
    p1 = f0 + sign * (content(l1, lo, hi, lam_H, lam_L) - c0)
    p2 = f0 + sign * (content(l2, lo, hi, lam_H, lam_L) - c0) if nlev >= 3 else 0.0
    p3 = f0 + sign * (content(l3, lo, hi, lam_H, lam_L) - c0) if nlev >= 4 else 0.0
    star = 0.0
    star = star + g0 * f0
    star = star + g1 * p1
    if nlev >= 3:
        star = star + g2 * p2
    if nlev >= 4:
        star = star + g3 * p3
    lo = max(int(math.floor(star - outer)), 0)
    hi = min(int(math.ceil(star + outer)) + 1, n)
    span = (OUTER - INNER) * width
    for i in range(lo, hi):
        rel = float(i) - star
        b = min(max((outer - abs(rel)) / span, 0.0), 1.0)
        b = b * b * (3.0 - 2.0 * b)
        if not b > 0.0:
            continue
        new = g0 * sample_point(l0, rel + f0)
        new = new + g1 * sample_point(l1, rel + p1)
        if nlev >= 3:
            new = new + g2 * sample_point(l2, rel + p2)
        if nlev >= 4:
            new = new + g3 * sample_point(l3, rel + p3)
        guess[i] = guess[i] + b * (new - guess[i])
    return lo < hi


@numba.njit(**_NJ)
def choice(pointwise: Any, comoving: Any, lam: Any, flag: float) -> float:
    """:func:`.predictor.choice`."""
    e_c = 0.0
    e_p = 0.0
    differ = False
    for i in range(lam.shape[0]):
        if comoving[i] != pointwise[i]:
            differ = True
            e_c = max(e_c, abs(comoving[i] - lam[i]))
            e_p = max(e_p, abs(pointwise[i] - lam[i]))
    if not differ:
        return flag
    return 1.0 if e_c < e_p else 0.0
