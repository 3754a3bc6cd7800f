"""Compiled twin of :mod:`phasefront.column.predictor` (numba): the front-following predictor
of a column step for :func:`._step_kernel.step_setup`, the same operations in the same order
as the numpy reference (loops instead of array expressions; the Lagrange weights are the
reference's own function, compiled), so both paths start Newton from the same bits. Imported
only by the compiled column path.
"""

from __future__ import annotations

import math
from typing import Any

import numba

from . import predictor
from .predictor import INNER, OUTER

__all__ = ["crossing", "shifted_into", "comoving_into", "choice"]

_NJ = dict(cache=True, nogil=True, error_model="numpy")

weights6 = numba.njit(**_NJ, inline="always")(predictor.weights6)


@numba.njit(**_NJ)
def crossing(lam: Any, level: float, lo: int, hi: int) -> float:
    """:func:`.predictor.crossing` among the nodes ``lo … hi − 1``."""
    count = 0
    at = 0
    for i in range(lo, hi - 1):
        if (lam[i] < level) != (lam[i + 1] < level):
            count += 1
            at = i
    if count != 1:
        return math.nan
    t = (level - lam[at]) / (lam[at + 1] - lam[at])
    return float(at) + t


@numba.njit(**_NJ)
def shifted_into(out: Any, lam: Any, lo: int, hi: int, shift: float, g: float,
                 first: bool) -> None:
    """``out[i − lo] (+)= g λ(i + shift)`` for ``i = lo … hi − 1``
    (:func:`.predictor.shifted` times ``g``; ``first``: assign, else add)."""
    m = math.floor(shift)
    w0, w1, w2, w3, w4, w5 = weights6(shift - m)
    top = lam.shape[0] - 1
    base = int(m) - 2
    a = min(max(lo, -base), hi)  # the interior: every read inside the column, no clamps
    b = max(min(hi, top - 5 - base + 1), a)
    for i in range(lo, hi):
        j = i + base
        if i >= a and i < b:
            v = w0 * lam[j]
            v = v + w1 * lam[j + 1]
            v = v + w2 * lam[j + 2]
            v = v + w3 * lam[j + 3]
            v = v + w4 * lam[j + 4]
            v = v + w5 * lam[j + 5]
        else:
            v = w0 * lam[min(max(j, 0), top)]
            v = v + w1 * lam[min(max(j + 1, 0), top)]
            v = v + w2 * lam[min(max(j + 2, 0), top)]
            v = v + w3 * lam[min(max(j + 3, 0), top)]
            v = v + w4 * lam[min(max(j + 4, 0), top)]
            v = v + w5 * lam[min(max(j + 5, 0), top)]
        if first:
            out[i - lo] = g * v
        else:
            out[i - lo] = out[i - lo] + g * v


@numba.njit(**_NJ)
def _displacement(l0: Any, lk: Any, lo: int, hi: int) -> float:
    acc = 0.0
    for i in range(lo, hi):
        acc = acc + (l0[i] - lk[i])
    return acc


@numba.njit(**_NJ)
def comoving_into(guess: Any, nlev: int, l0: Any, l1: Any, l2: Any, l3: Any, g0: float,
                  g1: float, g2: float, g3: float, level: float, width: float, lam_H: float,
                  lam_L: float, work: Any) -> tuple[bool, int, int]:
    """:func:`.predictor.comoving_guess` in place on ``guess`` for the ``nlev`` (2–4) levels
    ``l0 …`` with weights ``g0 …`` (``work``: at least ``N`` long); returns ``(applied, lo,
    hi)``, the nodes it may have changed."""
    if not width > 0.0:
        return False, 0, 0
    n = guess.shape[0]
    f0 = crossing(l0, level, 0, n)
    if not math.isfinite(f0):
        return False, 0, 0
    outer = OUTER * width
    wlo = max(int(math.floor(f0 - 2.0 * outer)), 0)
    whi = min(int(math.ceil(f0 + 2.0 * outer)) + 1, n)
    for k in range(1, nlev):
        lk = l1 if k == 1 else (l2 if k == 2 else l3)
        f = crossing(lk, level, wlo, whi)
        if not (math.isfinite(f) and abs(f - f0) <= outer):
            return False, 0, 0
    sign = 1.0 if l0[wlo] < level else -1.0
    jump = lam_L - lam_H
    p1 = f0 + sign * (_displacement(l0, l1, wlo, whi) / jump)
    p2 = f0 + sign * (_displacement(l0, l2, wlo, whi) / jump) if nlev >= 3 else 0.0
    p3 = f0 + sign * (_displacement(l0, l3, wlo, whi) / jump) if nlev >= 4 else 0.0
    star = 0.0
    star = star + g0 * f0
    star = star + g1 * p1
    if nlev >= 3:
        star = star + g2 * p2
    if nlev >= 4:
        star = star + g3 * p3
    lo = max(int(math.floor(star - outer)), 0)
    hi = min(int(math.ceil(star + outer)) + 1, n)
    if lo >= hi:
        return False, 0, 0
    shifted_into(work, l0, lo, hi, f0 - star, g0, True)
    shifted_into(work, l1, lo, hi, p1 - star, g1, False)
    if nlev >= 3:
        shifted_into(work, l2, lo, hi, p2 - star, g2, False)
    if nlev >= 4:
        shifted_into(work, l3, lo, hi, p3 - star, g3, False)
    inv_span = 1.0 / ((OUTER - INNER) * width)
    for i in range(lo, hi):
        b = min(max((outer - abs(i - star)) * inv_span, 0.0), 1.0)
        b = b * b * (3.0 - 2.0 * b)
        if b > 0.0:
            guess[i] = guess[i] + b * (work[i - lo] - guess[i])
    return True, lo, hi


@numba.njit(**_NJ)
def choice(pointwise: Any, comoving: Any, lam: Any, flag: float, lo: int, hi: int) -> float:
    """:func:`.predictor.choice` (the two guesses differ only among the nodes
    ``lo … hi − 1``)."""
    e_c = 0.0
    e_p = 0.0
    differ = False
    for i in range(lo, hi):
        if comoving[i] != pointwise[i]:
            differ = True
            e_c = max(e_c, abs(comoving[i] - lam[i]))
            e_p = max(e_p, abs(pointwise[i] - lam[i]))
    if not differ:
        return flag
    return 1.0 if e_c < e_p else 0.0
