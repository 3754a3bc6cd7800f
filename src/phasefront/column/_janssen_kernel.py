"""Compiled Newton solve of one column step with wall friction (numba), the twin of
:func:`phasefront.column.janssen.solve_janssen_step` with :func:`.newton.newton`.

Same interleaved unknowns ``[λ_0, p_0, u_0, λ_1, …]``, equations, row order and scaling, the
banded Jacobian (4 sub-, 3 super-diagonals) factorised by Gaussian elimination with partial
pivoting in band storage (LAPACK ``gbsv``'s algorithm; fill-in up to 7 super-diagonals), and
the ``|r|²`` backtracking search with its watchdog. Imported only by :mod:`.compiled`.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np

from ._energy_kernel import energy_arrays, rounded_clip_point, stress_point

__all__ = ["janssen_newton", "band_solve"]

KL, KU = 4, 3
W = 2 * KL + KU + 1  # band row width with the fill-in of partial pivoting
_NJ = dict(cache=True, nogil=True, error_model="numpy")


@numba.njit(**_NJ)
def band_solve(A: Any, b: Any) -> bool:
    """Solve ``A x = b`` in place (``b`` ← ``x``); ``A[i, j − i + KL]`` holds row ``i``
    (columns ``i − KL … i + KU + KL``), overwritten by the factors. Gaussian elimination with
    partial pivoting; each row's last nonzero column is tracked so the structural zeros of the
    band cost nothing. False if singular."""
    n = b.shape[0]
    last = np.empty(n, dtype=np.int64)  # last nonzero column of each row
    for i in range(n):
        j = min(i + KU, n - 1)
        while j > i and A[i, j - i + KL] == 0.0:
            j -= 1
        last[i] = j
    for k in range(n):
        rmax = min(k + KL + 1, n)
        p = k
        best = abs(A[k, KL])
        for r in range(k + 1, rmax):
            v = abs(A[r, k - r + KL])
            if v > best:
                best = v
                p = r
        if best == 0.0 or not math.isfinite(best):
            return False
        if p != k:
            jmax = max(last[k], last[p]) + 1
            for j in range(k, jmax):
                t = A[k, j - k + KL]
                A[k, j - k + KL] = A[p, j - p + KL]
                A[p, j - p + KL] = t
            t = b[k]
            b[k] = b[p]
            b[p] = t
            lt = last[k]
            last[k] = last[p]
            last[p] = lt
        inv = 1.0 / A[k, KL]
        jk = last[k] + 1
        for r in range(k + 1, rmax):
            l = A[r, k - r + KL] * inv
            if l != 0.0:
                A[r, k - r + KL] = 0.0
                for j in range(k + 1, jk):
                    A[r, j - r + KL] -= l * A[k, j - k + KL]
                b[r] -= l * b[k]
                if last[k] > last[r]:
                    last[r] = last[k]
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, last[i] + 1):
            acc -= A[i, j - i + KL] * b[j]
        b[i] = acc / A[i, KL]
    return True


@numba.njit(**_NJ)
def _compressive(p: float, eps: float) -> tuple[float, float]:
    """:func:`phasefront.column.janssen.compressive` at one point."""
    t = min(max(p / eps, 0.0), 1.0)
    if t < 1.0:
        return p * t * (2.0 - t), t * (4.0 - 3.0 * t)
    return p, 1.0


@numba.njit(**_NJ)
def _evaluate(z: Any, n: int, m: Any, kd: Any, lam_n: Any, shift: Any, lam_s: Any, lower: Any,
              u_w: Any, fp: Any, disp: bool, has_shift: bool, has_res: bool, kinds: Any,
              params: Any, factors: Any, knots: Any, coefs: Any, F: Any, ds: Any, sg: Any,
              dsg: Any, pp: Any, dpp: Any, e0: Any, e1: Any, e2: Any,
              lam: Any) -> tuple[float, float, bool]:
    """Unscaled residual ``F`` and the Jacobian's pointwise data; ``(|r|², max|r|, finite)`` of
    the scaled residual ``r = F/scale``."""
    h, kappa, eta, dt, p_f, w, p_scale = fp[0], fp[1], fp[2], fp[3], fp[4], fp[5], fp[6]
    cval, c, slip, eps = fp[10], fp[11], fp[12], fp[13]
    ch2 = 0.5 * c * h
    for i in range(n):
        lam[i] = z[3 * i]
    energy_arrays(lam, n, kinds, params, factors, knots, coefs, e0, e1, e2)
    ff = 0.0
    rmax = 0.0
    for i in range(n):
        x = lam[i]
        p = z[3 * i + 1]
        u = z[3 * i + 2]
        _, s, dsi = stress_point(x, e0[i], e1[i], e2[i], lam_n[i], shift[i], lam_s[i],
                                 lower[i], eta, dt, p_f, w, has_shift, has_res)
        ds[i] = dsi
        _, gq, dgq = rounded_clip_point(0.5 * ((u - u_w[i]) / slip + 1.0))
        sg[i] = 2.0 * gq - 1.0
        dsg[i] = dgq / slip
        pp[i], dpp[i] = _compressive(p, eps)
        lap = 0.0
        if i < n - 1:
            lap = -((z[3 * i + 3] - x) / h)
        if i > 0:
            lap = lap + (x - z[3 * i - 3]) / h
        Fi = m[i] * (s + p) + kappa * lap
        F[3 * i + 1] = Fi
        ri = Fi / (m[i] * p_scale)
        ff += ri * ri
        rmax = max(rmax, abs(ri))
        e0[i] = x * pp[i] * sg[i]  # g = λ p⁺ q (e0 is free again)
    if disp:
        F[0] = z[2] - cval
        ri = F[0] / h
    else:
        F[0] = z[1] - cval
        ri = F[0] / p_scale
    ff += ri * ri
    rmax = max(rmax, abs(ri))
    for i in range(n - 1):
        Fi = z[3 * i + 4] - z[3 * i + 1] + ch2 * (e0[i] + e0[i + 1])
        F[3 * i + 2] = Fi
        ri = Fi / p_scale
        ff += ri * ri
        rmax = max(rmax, abs(ri))
        Fi = z[3 * i + 5] - z[3 * i + 2] - 0.5 * h * (lam[i] + lam[i + 1]) + h
        F[3 * i + 3] = Fi
        ri = Fi / h
        ff += ri * ri
        rmax = max(rmax, abs(ri))
    F[3 * n - 1] = z[3 * n - 1]
    ri = F[3 * n - 1] / h
    ff += ri * ri
    rmax = max(rmax, abs(ri))
    return ff, rmax, math.isfinite(ff)


@numba.njit(**_NJ)
def _direction(z: Any, n: int, m: Any, kd: Any, fp: Any, disp: bool, F: Any, ds: Any, sg: Any,
               dsg: Any, pp: Any, dpp: Any, A: Any, dz: Any) -> bool:
    """Newton step: assemble the band Jacobian of the unscaled equations, solve ``J dz = −F``."""
    h, kappa, p_scale, c = fp[0], fp[1], fp[6], fp[11]
    ch2 = 0.5 * c * h
    size = 3 * n
    A[:, :] = 0.0
    if disp:
        A[0, 2 - 0 + KL] = 1.0
        dz[0] = -F[0]
    else:
        A[0, 1 - 0 + KL] = 1.0
        dz[0] = -F[0]
    for i in range(n):
        row = 3 * i + 1
        A[row, 3 * i - row + KL] = m[i] * ds[i] + kd[i]
        A[row, 3 * i + 1 - row + KL] = m[i]
        if i < n - 1:
            A[row, 3 * i + 3 - row + KL] = -kappa / h
        if i > 0:
            A[row, 3 * i - 3 - row + KL] = -kappa / h
        dz[row] = -F[row]
    for i in range(n - 1):
        row = 3 * i + 2
        la, lb = z[3 * i], z[3 * i + 3]
        A[row, 3 * i + 1 - row + KL] = -1.0 + ch2 * la * dpp[i] * sg[i]
        A[row, 3 * i + 4 - row + KL] = 1.0 + ch2 * lb * dpp[i + 1] * sg[i + 1]
        A[row, 3 * i - row + KL] = ch2 * pp[i] * sg[i]
        A[row, 3 * i + 3 - row + KL] = ch2 * pp[i + 1] * sg[i + 1]
        A[row, 3 * i + 2 - row + KL] = ch2 * la * pp[i] * dsg[i]
        A[row, 3 * i + 5 - row + KL] = ch2 * lb * pp[i + 1] * dsg[i + 1]
        dz[row] = -F[row]
        row = 3 * i + 3
        A[row, 3 * i + 5 - row + KL] = 1.0
        A[row, 3 * i + 2 - row + KL] = -1.0
        A[row, 3 * i - row + KL] = -0.5 * h
        A[row, 3 * i + 3 - row + KL] = -0.5 * h
        dz[row] = -F[row]
    A[size - 1, KL] = 1.0
    dz[size - 1] = -F[size - 1]
    if not band_solve(A, dz):
        return False
    for k in range(size):
        if not math.isfinite(dz[k]):
            return False
    return True


@numba.njit(**_NJ)
def _admissible(z: Any, n: int, lo: float, hi: float) -> bool:
    for i in range(n):
        x = z[3 * i]
        if not (x > lo and x < hi):
            return False
    for k in range(3 * n):
        if not math.isfinite(z[k]):
            return False
    return True


@numba.njit(**_NJ)
def janssen_newton(z0: Any, out: Any, m: Any, kd: Any, lam_n: Any, shift: Any, lam_s: Any,
                   lower: Any, u_w: Any, fp: Any, disp: bool, has_shift: bool, has_res: bool,
                   max_iter: int, kinds: Any, params: Any, factors: Any, knots: Any,
                   coefs: Any) -> tuple[int, int, float]:
    """Newton solve from ``z0`` (interleaved λ, p, u), the last iterate into ``out``;
    ``fp = [h, κ, η, Δt, p_f, w, p_scale, tol, λ_lo, λ_hi, control value, c, slip, ε]``.
    Returns ``(reason code, iterations, max|r|)`` as the frictionless kernel."""
    n = m.shape[0]
    size = 3 * n
    tol, lo, hi = fp[7], fp[8], fp[9]
    z = z0.copy()
    bufs = [np.empty(size) for _ in range(3)]  # F of z, of the trial, of the watchdog trial
    pts = [np.empty((6, n)) for _ in range(3)]  # ds, sg, dsg, pp, dpp per point
    e0, e1, e2, lam = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    A = np.empty((size, W))
    dz = np.empty(size)
    dz2 = np.empty(size)
    trial = np.empty(size)
    trial2 = np.empty(size)
    cur, tri, tri2 = 0, 1, 2
    if not _admissible(z, n, lo, hi):
        out[:] = z
        return 1, 0, math.inf
    P = pts[cur]
    f, rmax, fin = _evaluate(z, n, m, kd, lam_n, shift, lam_s, lower, u_w, fp, disp, has_shift,
                             has_res, kinds, params, factors, knots, coefs, bufs[cur], P[0],
                             P[1], P[2], P[3], P[4], e0, e1, e2, lam)
    if not fin:
        out[:] = z
        return 2, 0, math.inf
    for it in range(1, max_iter + 1):
        if rmax <= tol:
            out[:] = z
            return 0, it - 1, rmax
        P = pts[cur]
        if not _direction(z, n, m, kd, fp, disp, bufs[cur], P[0], P[1], P[2], P[3], P[4], A,
                          dz):
            out[:] = z
            return 3, it, rmax
        alpha = 1.0
        while True:
            ok = False
            for k in range(size):
                trial[k] = z[k] + alpha * dz[k]
            if _admissible(trial, n, lo, hi):
                Q = pts[tri]
                ft, rmt, fint = _evaluate(trial, n, m, kd, lam_n, shift, lam_s, lower, u_w, fp,
                                          disp, has_shift, has_res, kinds, params, factors,
                                          knots, coefs, bufs[tri], Q[0], Q[1], Q[2], Q[3], Q[4],
                                          e0, e1, e2, lam)
                if fint:
                    if ft <= (1.0 - 1e-4 * alpha) * f:
                        ok = True
                    elif alpha == 1.0:
                        # watchdog: a full step that first raises |r| is accepted if one more
                        # full step then lowers it
                        if _direction(trial, n, m, kd, fp, disp, bufs[tri], Q[0], Q[1], Q[2],
                                      Q[3], Q[4], A, dz2):
                            for k in range(size):
                                trial2[k] = trial[k] + dz2[k]
                            if _admissible(trial2, n, lo, hi):
                                S = pts[tri2]
                                f2, rm2, fin2 = _evaluate(
                                    trial2, n, m, kd, lam_n, shift, lam_s, lower, u_w, fp,
                                    disp, has_shift, has_res, kinds, params, factors, knots,
                                    coefs, bufs[tri2], S[0], S[1], S[2], S[3], S[4], e0, e1,
                                    e2, lam)
                                if fin2 and f2 <= (1.0 - 1e-4) * f:
                                    trial, trial2 = trial2, trial
                                    tri, tri2 = tri2, tri
                                    ft, rmt = f2, rm2
                                    ok = True
            if ok:
                break
            alpha *= 0.5
            if alpha < 2.0**-14:
                out[:] = z
                return 4, it, rmax
        z, trial = trial, z
        cur, tri = tri, cur
        f, rmax = ft, rmt
    out[:] = z
    return (0 if rmax <= tol else 5), max_iter, rmax
