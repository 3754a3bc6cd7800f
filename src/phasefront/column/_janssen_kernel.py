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

from ._energy_kernel import energy_derivs, rounded_clip_point, stress_point

__all__ = ["janssen_newton", "band_solve"]

KL, KU = 4, 3
W = 2 * KL + KU + 1  # band row width with the fill-in of partial pivoting
_NJ = dict(cache=True, nogil=True, error_model="numpy")


@numba.njit(**_NJ, inline="always")
def _eliminate(a: Any, o: int, l: float, c1: float, c2: float, c3: float, c4: float, c5: float,
               c6: float, c7: float) -> None:
    """Row update ``a[o + j] −= l c_j`` over the fill width; ``a[o]`` (the eliminated entry) ← 0."""
    a[o] = 0.0
    a[o + 1] -= l * c1
    a[o + 2] -= l * c2
    a[o + 3] -= l * c3
    a[o + 4] -= l * c4
    a[o + 5] -= l * c5
    a[o + 6] -= l * c6
    a[o + 7] -= l * c7


@numba.njit(**_NJ)
def band_solve(A: Any, b: Any) -> bool:
    """Solve ``A x = b`` in place (``b`` ← ``x``); ``A[i, j − i + KL]`` holds row ``i``
    (columns ``i − KL … i + KU + KL``, C-contiguous, entries past column ``n − 1`` zero),
    overwritten by the factors. Gaussian elimination with partial pivoting (LAPACK ``gbsv``'s
    pivot choice: the first largest ``|a|`` of the column).

    Every row update runs over the full fill width ``KU + KL`` with fixed bounds, the pivot row
    held in registers (no per-row bookkeeping of the last nonzero, no test for a zero
    multiplier): the extra terms are exact zeros (``a − l·0 = a``), so the factors and the
    solution are the same to the last bit as when skipping them. Away from the last ``KL`` rows
    the pivot search and the ``KL`` row updates are unrolled. False if singular.

    The cost is the dependency chain from one column (row) to the next, not the flops. Shorter
    chains (multipliers ``a_rk / a_kk``, a stored ``1/u_ii``, rows summed from the far end)
    make the Newton iteration 1.2x faster but change the solution by rounding, and the step
    controller
    amplifies that: ``dt`` of the kernel-agreement scenes then moves by up to 8e-12 relative,
    over the test's 1e-12 — so the operation order is kept (bit-identical iterates)."""
    n = b.shape[0]
    a = A.ravel()  # a view: row i, column j at a[i W + j − i + KL]
    s = W - 1      # step from (r, column k) to (r + 1, column k)
    for k in range(n):
        kb = k * W + KL  # the diagonal entry of row k
        inner = k + KL < n
        if inner:
            best = abs(a[kb])
            q = 0
            v = abs(a[kb + s])
            if v > best:
                best = v
                q = 1
            v = abs(a[kb + 2 * s])
            if v > best:
                best = v
                q = 2
            v = abs(a[kb + 3 * s])
            if v > best:
                best = v
                q = 3
            v = abs(a[kb + 4 * s])
            if v > best:
                best = v
                q = 4
        else:
            best = abs(a[kb])
            q = 0
            for r in range(1, n - k):
                v = abs(a[kb + r * s])
                if v > best:
                    best = v
                    q = r
        if best == 0.0 or not math.isfinite(best):
            return False
        if q != 0:
            pb = kb + q * s  # row k + q from column k on
            for j in range(KU + KL + 1):
                t = a[kb + j]
                a[kb + j] = a[pb + j]
                a[pb + j] = t
            t = b[k]
            b[k] = b[k + q]
            b[k + q] = t
        inv = 1.0 / a[kb]
        c1, c2, c3, c4 = a[kb + 1], a[kb + 2], a[kb + 3], a[kb + 4]
        c5, c6, c7 = a[kb + 5], a[kb + 6], a[kb + 7]
        bk = b[k]
        if inner:
            l1 = a[kb + s] * inv
            l2 = a[kb + 2 * s] * inv
            l3 = a[kb + 3 * s] * inv
            l4 = a[kb + 4 * s] * inv
            _eliminate(a, kb + s, l1, c1, c2, c3, c4, c5, c6, c7)
            _eliminate(a, kb + 2 * s, l2, c1, c2, c3, c4, c5, c6, c7)
            _eliminate(a, kb + 3 * s, l3, c1, c2, c3, c4, c5, c6, c7)
            _eliminate(a, kb + 4 * s, l4, c1, c2, c3, c4, c5, c6, c7)
            b[k + 1] -= l1 * bk
            b[k + 2] -= l2 * bk
            b[k + 3] -= l3 * bk
            b[k + 4] -= l4 * bk
        else:
            for r in range(1, n - k):
                l = a[kb + r * s] * inv
                _eliminate(a, kb + r * s, l, c1, c2, c3, c4, c5, c6, c7)
                b[k + r] -= l * bk
    for i in range(n - 1, -1, -1):
        acc = b[i]
        ib = i * W + KL
        if i + KU + KL < n:
            acc -= a[ib + 1] * b[i + 1]
            acc -= a[ib + 2] * b[i + 2]
            acc -= a[ib + 3] * b[i + 3]
            acc -= a[ib + 4] * b[i + 4]
            acc -= a[ib + 5] * b[i + 5]
            acc -= a[ib + 6] * b[i + 6]
            acc -= a[ib + 7] * b[i + 7]
        else:
            for j in range(1, n - i):
                acc -= a[ib + j] * b[i + j]
        b[i] = acc / a[ib]
    return True


@numba.njit(**_NJ, inline="always")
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
    energy_derivs(lam, n, kinds, params, factors, knots, coefs, e1, e2)  # φ not needed
    ff = 0.0
    rmax = 0.0
    for i in range(n):
        x = lam[i]
        p = z[3 * i + 1]
        u = z[3 * i + 2]
        _, s, dsi = stress_point(x, 0.0, e1[i], e2[i], lam_n[i], shift[i], lam_s[i],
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
