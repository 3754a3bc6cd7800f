"""Compiled Newton solve of one frictionless column step (numba), the twin of
:func:`phasefront.column.frictionless.solve_frictionless_step` with :func:`.newton.newton`.

Same unknowns ``z = [λ_0 … λ_N, P]``, residual scaling, bordered tridiagonal direction
(``A x₁ = −R``, ``A x₂ = m``, ``δP = (mᵀx₁ − G)/(mᵀx₂)``, LAPACK ``gtsv``'s partial-pivoting
elimination), Armijo search on the incremental potential Π with the ``|r|²`` search and its
watchdog as fallback, and the same convergence test and failure reasons. One pass over the
nodes evaluates π, σ and σ' together (the energy's transcendental functions once per point).
Imported only by :mod:`.compiled`.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np

from ._energy_kernel import energy_arrays, stress_point
from ._step_kernel import advance
from .newton import MERIT_NOISE

_NJ = dict(cache=True, nogil=True, error_model="numpy")

__all__ = ["frictionless_newton", "fused_step", "step_setup"]



@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _add(s: float, c: float, x: float) -> tuple[float, float]:
    """Neumaier's compensated summation step: ``s + c`` is the running sum."""
    t = s + x
    if abs(s) >= abs(x):
        c += (s - t) + x
    else:
        c += (x - t) + s
    return t, c


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _evaluate(z: Any, n: int, m: Any, kd: Any, lam_n: Any, shift: Any, lam_s: Any, lower: Any,
              fp: Any, disp: bool, has_shift: bool, has_res: bool, kinds: Any, params: Any,
              factors: Any, knots: Any, coefs: Any, r: Any, R: Any, diag: Any, e0: Any,
              e1: Any, e2: Any) -> tuple:
    """Residual ``r`` (scaled), ``R``, the Jacobian diagonal (and the energy ``(φ, φ', φ'')``
    into ``e0, e1, e2``); returns ``(merit, G, |r|², max|r|,
    finite, merit scale)``. The sums that cancel (Π, ``G``) are compensated (Neumaier)."""
    h, kappa, eta, dt, p_f, w, p_scale = fp[0], fp[1], fp[2], fp[3], fp[4], fp[5], fp[6]
    cval = fp[10]
    P = z[n] if disp else cval
    pi_sum = 0.0
    pi_c = 0.0
    pi_abs = 0.0
    G = 0.0
    G_c = 0.0
    grad = 0.0
    mlam = 0.0
    ff = 0.0
    rmax = 0.0
    d_left = 0.0  # (λ_i − λ_{i−1})/h, the previous node's forward difference
    energy_arrays(z, n, kinds, params, factors, knots, coefs, e0, e1, e2)
    for i in range(n):
        x = z[i]
        pi, s, ds = stress_point(x, e0[i], e1[i], e2[i], lam_n[i], shift[i], lam_s[i], lower[i], eta,
                                 dt, p_f, w, has_shift, has_res)
        lap = 0.0
        di = 0.0
        if i < n - 1:
            step = z[i + 1] - x
            di = step / h
            lap = -di
            grad += step ** 2
        if i > 0:
            lap = lap + d_left
        d_left = di
        Ri = m[i] * (s + P) + kappa * lap
        R[i] = Ri
        ri = Ri / (m[i] * p_scale)
        r[i] = ri
        diag[i] = m[i] * ds + kd[i]
        pi_sum, pi_c = _add(pi_sum, pi_c, m[i] * pi)
        pi_abs += m[i] * abs(pi)
        G, G_c = _add(G, G_c, m[i] * (1.0 - x))
        mlam += m[i] * x
        ff += ri * ri
        a = abs(ri)
        if not a <= rmax:  # also catches NaN
            rmax = a
    gradE = kappa * (0.5 * grad / h)
    merit = (pi_sum + pi_c) + gradE
    scale = pi_abs + gradE
    if disp:
        G = (G - cval) + G_c
        r[n] = G / h
    else:
        G = 0.0
        r[n] = 0.0
        merit = merit + cval * mlam
        scale = scale + abs(cval * mlam)
    ff += r[n] * r[n]
    a = abs(r[n])
    if not a <= rmax:
        rmax = a
    finite = math.isfinite(ff) and math.isfinite(merit)
    return merit, G, ff, rmax, finite, scale


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _direction(n: int, m: Any, off: float, R: Any, diag: Any, G: float, disp: bool, dl: Any,
               dd: Any, du: Any, x1: Any, x2: Any, dz: Any) -> bool:
    """Newton step ``dz`` of the bordered tridiagonal system ``A x₁ = −R``, ``A x₂ = m``
    (``A``: diagonal ``diag``, off-diagonals ``off``), ``δP = (mᵀx₁ − G)/(mᵀx₂)``; False if
    singular or not finite. The solve is LAPACK dgtsv's Gaussian elimination with partial
    pivoting for both right-hand sides, operation for operation, with the running row held
    in registers (``dl``, ``dd``, ``du`` receive the factors, ``x1``, ``x2`` the solutions)."""
    # forward elimination; row i (d_i, du_i, b1_i, b2_i) is carried, row i + 1 read fresh
    d_i = diag[0]
    du_i = off
    b1_i = -R[0]
    b2_i = m[0]
    for i in range(n - 1):
        d_n = diag[i + 1]
        b1_n = -R[i + 1]
        b2_n = m[i + 1]
        if abs(d_i) >= abs(off):
            if d_i == 0.0:
                return False
            fact = off / d_i
            d_n = d_n - fact * du_i
            b1_n = b1_n - fact * b1_i
            b2_n = b2_n - fact * b2_i
            dl[i] = 0.0
            du_n = off
        else:
            fact = d_i / off
            d_i, temp = off, d_n
            d_n = du_i - fact * temp
            if i < n - 2:
                dl[i] = off
                du_n = -fact * off
            else:
                dl[i] = 0.0
                du_n = off
            du_i = temp
            b1_i, b1_n = b1_n, b1_i - fact * b1_n
            b2_i, b2_n = b2_n, b2_i - fact * b2_n
        dd[i] = d_i
        du[i] = du_i
        x1[i] = b1_i
        x2[i] = b2_i
        d_i, du_i, b1_i, b2_i = d_n, du_n, b1_n, b2_n
    if d_i == 0.0:
        return False
    # back substitution, the two previous solution values carried
    y1 = b1_i / d_i
    y2 = b2_i / d_i
    x1[n - 1] = y1
    x2[n - 1] = y2
    if n > 1:
        z1 = y1
        z2 = y2
        y1 = (x1[n - 2] - du[n - 2] * z1) / dd[n - 2]
        y2 = (x2[n - 2] - du[n - 2] * z2) / dd[n - 2]
        x1[n - 2] = y1
        x2[n - 2] = y2
        for i in range(n - 3, -1, -1):
            v1 = (x1[i] - du[i] * y1 - dl[i] * z1) / dd[i]
            v2 = (x2[i] - du[i] * y2 - dl[i] * z2) / dd[i]
            x1[i] = v1
            x2[i] = v2
            z1, y1 = y1, v1
            z2, y2 = y2, v2
    if disp:
        a = 0.0
        ac = 0.0
        b = 0.0
        for i in range(n):
            a, ac = _add(a, ac, m[i] * x1[i])
            b += m[i] * x2[i]
        dP = ((a - G) + ac) / b
        for i in range(n):
            dz[i] = x1[i] - dP * x2[i]
        dz[n] = dP
    else:
        for i in range(n):
            dz[i] = x1[i]
        dz[n] = 0.0
    for i in range(n + 1):
        if not math.isfinite(dz[i]):
            return False
    return True


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _admissible(z: Any, n: int, lo: float, hi: float) -> bool:
    for i in range(n):
        if not (z[i] > lo and z[i] < hi):
            return False
    return math.isfinite(z[n])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def frictionless_newton(z0: Any, out: Any, m: Any, kd: Any, lam_n: Any, shift: Any, lam_s: Any,
                        lower: Any, fp: Any, disp: bool, has_shift: bool, has_res: bool,
                        max_iter: int, kinds: Any, params: Any, factors: Any, knots: Any,
                        coefs: Any) -> tuple[int, int, float]:
    """Newton solve from ``z0``, the last iterate written to ``out``; ``fp = [h, κ, η, Δt, p_f,
    w, p_scale, tol, λ_lo, λ_hi, control value]``. Returns ``(reason code, iterations,
    max|r|)``, code 0 when converged (see :data:`.compiled.REASONS`)."""
    n = z0.shape[0] - 1
    z = z0.copy()
    h, kappa, tol, lo, hi = fp[0], fp[1], fp[7], fp[8], fp[9]
    off = -kappa / h
    r = np.empty(n + 1)
    R = np.empty(n)
    diag = np.empty(n)
    rt = np.empty(n + 1)
    Rt = np.empty(n)
    diagt = np.empty(n)
    r2 = np.empty(n + 1)
    R2 = np.empty(n)
    diag2 = np.empty(n)
    dz = np.empty(n + 1)
    dz2 = np.empty(n + 1)
    trial = np.empty(n + 1)
    trial2 = np.empty(n + 1)
    dl = np.empty(max(n - 1, 1))
    du = np.empty(max(n - 1, 1))
    dd = np.empty(n)
    x1 = np.empty(n)
    x2 = np.empty(n)
    e0 = np.empty(n)
    e1 = np.empty(n)
    e2 = np.empty(n)
    if not _admissible(z, n, lo, hi):
        out[:] = z
        return 1, 0, math.inf
    merit, G, f, rmax, fin, scale = _evaluate(z, n, m, kd, lam_n, shift, lam_s, lower, fp, disp,
                                       has_shift, has_res, kinds, params, factors, knots,
                                       coefs, r, R, diag, e0, e1, e2)
    if not fin:
        out[:] = z
        return 2, 0, math.inf
    for it in range(1, max_iter + 1):
        if rmax <= tol:
            out[:] = z
            return 0, it - 1, rmax
        if not _direction(n, m, off, R, diag, G, disp, dl, dd, du, x1, x2, dz):
            out[:] = z
            return 3, it, rmax
        # Armijo search on the potential Π (slope RᵀΔλ − P mᵀΔλ under displacement control)
        s0 = 0.0
        mdz = 0.0
        for i in range(n):
            s0 += R[i] * dz[i]
            mdz += m[i] * dz[i]
        if disp:
            s0 = s0 - z[n] * mdz
        found = False
        if s0 < 0.0 and -s0 > MERIT_NOISE * scale:  # as newton._potential_search
            alpha = 1.0
            while alpha >= 2.0**-14:
                for i in range(n + 1):
                    trial[i] = z[i] + alpha * dz[i]
                if _admissible(trial, n, lo, hi):
                    mt, Gt, ft, rmt, fint, sct = _evaluate(trial, n, m, kd, lam_n, shift, lam_s,
                                                      lower, fp, disp, has_shift, has_res,
                                                      kinds, params, factors, knots, coefs,
                                                      rt, Rt, diagt, e0, e1, e2)
                    if math.isfinite(mt) and mt <= merit + 1e-4 * alpha * s0 and fint:
                        found = True
                        break
                alpha *= 0.5
        if not found:
            alpha = 1.0
            while True:
                ok = False
                for i in range(n + 1):
                    trial[i] = z[i] + alpha * dz[i]
                if _admissible(trial, n, lo, hi):
                    mt, Gt, ft, rmt, fint, sct = _evaluate(trial, n, m, kd, lam_n, shift, lam_s,
                                                      lower, fp, disp, has_shift, has_res,
                                                      kinds, params, factors, knots, coefs,
                                                      rt, Rt, diagt, e0, e1, e2)
                    if math.isfinite(ft):
                        if ft <= (1.0 - 1e-4 * alpha) * f:
                            ok = True
                        elif alpha == 1.0:
                            # watchdog: accept a full step if one more full step lowers |r|
                            if _direction(n, m, off, Rt, diagt, Gt, disp, dl, dd, du, x1, x2,
                                          dz2):
                                for i in range(n + 1):
                                    trial2[i] = trial[i] + dz2[i]
                                if _admissible(trial2, n, lo, hi):
                                    m2, G2, f2, rm2, fin2, sc2 = _evaluate(
                                        trial2, n, m, kd, lam_n, shift, lam_s, lower, fp, disp,
                                        has_shift, has_res, kinds, params, factors, knots,
                                        coefs, r2, R2, diag2, e0, e1, e2)
                                    if math.isfinite(f2) and f2 <= (1.0 - 1e-4) * f:
                                        trial, trial2 = trial2, trial
                                        rt, r2 = r2, rt
                                        Rt, R2 = R2, Rt
                                        diagt, diag2 = diag2, diagt
                                        mt, Gt, ft, rmt, sct = m2, G2, f2, rm2, sc2
                                        ok = True
                if ok:
                    break
                alpha *= 0.5
                if alpha < 2.0**-14:
                    out[:] = z
                    return 4, it, rmax
        z, trial = trial, z
        r, rt = rt, r
        R, Rt = Rt, R
        diag, diagt = diagt, diag
        merit, G, f, rmax, scale = mt, Gt, ft, rmt, sct
    out[:] = z
    return (0 if rmax <= tol else 5), max_iter, rmax


@numba.njit(**_NJ, inline="always")
def _ramp(x: float) -> float:
    zc = min(max(x, 0.0), 1.0)
    return zc * zc * (3.0 - 2.0 * zc)


@numba.njit(**_NJ)
def step_setup(lam_n: Any, lam_prev: Any, has_prev: bool, dt_n: float, dt: float, bdf2: bool,
               disp: bool, cval: float, d_n: float, window: bool, lam_H: float, lam_L: float,
               h: float, kappa: float, eta: float, p_scale: float, ntol: float, lo: float,
               hi: float, L: float, two: float) -> tuple[Any, float, float, Any, bool, Any]:
    """What a compiled step needs before its Newton solve, as :meth:`.model.ColumnModel.step`
    computes it: the history point ``(λ*, Δt*)`` (BDF2 with ω = Δt/Δt_n, backward Euler on the
    first step), the Newton tolerance with its round-off floor, the predictor (uniform
    compaction to the new ram position, then linear extrapolation of the last step; ``λ_n`` if
    it leaves the domain) and whether it moved, and the resistance's lower bound ``−χ(λ_n)``.
    ``two`` is passed at run time (2.0) so ``x ** two`` calls libm's pow, as Python's
    ``x ** 2`` does; a literal 2 compiles to ``x * x``, which differs from it by an ulp now and
    then (and that ulp, in the history point, moves a step of a rejection-rich run by 1e-12)."""
    n = lam_n.shape[0]
    lam_star = np.empty(n)
    if bdf2 and dt_n > 0.0 and has_prev:
        om = dt / dt_n
        a = (1 + om) ** two / (1 + 2 * om)
        b = om * om / (1 + 2 * om)
        dt_eff = dt * (1 + om) / (1 + 2 * om)
        for i in range(n):
            lam_star[i] = a * lam_n[i] - b * lam_prev[i]
    else:
        dt_eff = dt
        for i in range(n):
            lam_star[i] = lam_n[i]
    floor = 64.0 * 2.220446049250313e-16 * (eta / dt_eff + 4.0 * kappa / h**two)
    tol = max(ntol, floor / p_scale)
    guess = np.empty(n)
    moved = False
    for i in range(n):
        guess[i] = lam_n[i]
    if disp:
        for i in range(n):
            guess[i] = lam_n[i] - (cval - d_n) / L
        moved = True
    if dt_n > 0 and has_prev:
        for i in range(n):
            guess[i] = lam_n[i] + (dt / dt_n) * (lam_n[i] - lam_prev[i])
        moved = True
    if moved:
        for i in range(n):
            if not (guess[i] > lo and guess[i] < hi):
                moved = False
                for j in range(n):
                    guess[j] = lam_n[j]
                break
    lower = np.zeros(n)
    if window:
        wd = 0.1 * (lam_L - lam_H)
        for i in range(n):
            lower[i] = -(_ramp((lam_n[i] - lam_H) / wd) * _ramp((lam_L - lam_n[i]) / wd))
    return lam_star, dt_eff, tol, guess, moved, lower


@numba.njit(**_NJ)
def fused_step(lam_n: Any, lam_prev: Any, has_prev: bool, dt_n: float, dt: float, bdf2: bool,
               disp: bool, cval: float, P_n: float, d_n: float, lam_s: Any, has_res: bool,
               window: bool, lam_H: float, lam_L: float, shift: Any, has_shift: bool, m: Any,
               kd: Any, fp: Any, max_iter: int, kinds: Any, params: Any, factors: Any,
               knots: Any, coefs: Any, lam: Any, u: Any, lam_s_new: Any, res: Any) -> int:
    """One whole frictionless step of :meth:`.model.ColumnModel.step` (history point, Newton
    tolerance, predictor, projection, Newton with its retry from ``λ_n``, the energy budget
    and the internal variables), for the compiled path's per-step cost. ``fp = [h, κ, η, p_f,
    w, p_scale, newton_tol, λ_lo, λ_hi, L]``. Writes ``λ``, ``u``, ``λ_s`` and ``res = [P, d,
    viscous, resistance, iterations, max|r|, Δt*]``; returns the reason code (0 converged,
    6: a non-finite new state)."""
    n = lam_n.shape[0]
    h, kappa, eta, p_f, w, p_scale, ntol, lo, hi, L = (fp[0], fp[1], fp[2], fp[3], fp[4],
                                                        fp[5], fp[6], fp[7], fp[8], fp[9])
    lam_star, dt_eff, tol, guess, moved, lower = step_setup(
        lam_n, lam_prev, has_prev, dt_n, dt, bdf2, disp, cval, d_n, window, lam_H, lam_L, h,
        kappa, eta, p_scale, ntol, lo, hi, L, 2.0)
    fpn = np.empty(11)
    fpn[0], fpn[1], fpn[2], fpn[3], fpn[4], fpn[5] = h, kappa, eta, dt_eff, p_f, w
    fpn[6], fpn[7], fpn[8], fpn[9], fpn[10] = p_scale, tol, lo, hi, cval
    z0 = np.empty(n + 1)
    out = np.empty(n + 1)
    code = 1
    its = 0
    rmax = math.inf
    for attempt in range(2):
        if attempt == 1:
            if code == 0 or not moved:
                break
            for i in range(n):
                guess[i] = lam_n[i]
        for i in range(n):
            z0[i] = guess[i]
        z0[n] = P_n if disp else cval
        if disp:  # project onto the constraint, as the numpy path
            acc = 0.0
            msum = 0.0
            for i in range(n):
                acc += m[i] * (1.0 - z0[i])
                msum += m[i]
            shift_c = (acc - cval) / msum
            for i in range(n):
                z0[i] += shift_c
        code, its, rmax = frictionless_newton(z0, out, m, kd, lam_star, shift, lam_s, lower,
                                              fpn, disp, has_shift, has_res, max_iter, kinds,
                                              params, factors, knots, coefs)
    res[4] = its
    res[5] = rmax
    res[6] = dt_eff
    if code != 0:
        return code
    for i in range(n):
        lam[i] = out[i]
    P = out[n] if disp else cval
    if disp:
        d = cval
    else:
        d = 0.0
        for i in range(n):
            d += m[i] * (1.0 - lam[i])
    visc, resist, _, finite = advance(lam, lam_n, lam_star, dt_eff, m, h, eta, lam_s, lower,
                                      p_f, w, has_res, lam, u, u, u, 0.0, 1.0, 1.0, True, d,
                                      lam_s_new, lam_s_new)
    res[0], res[1], res[2], res[3] = P, d, visc, resist
    if not (finite and math.isfinite(P) and math.isfinite(d)):
        return 6
    return 0
