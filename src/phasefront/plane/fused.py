"""Fused element loop of the 2D residual and tangent (numba), the fast twin of the numpy path.

:meth:`PlaneModel._assemble` evaluates, per quadrature point, the volumetric stress
``s = ∂ψ_v/∂J`` and its derivative ``k`` with numpy (they call the user's energy), then either
builds the element vectors and matrices with batched numpy products (the reference path) or
hands ``s``, ``k`` to :func:`element_system`, which does the rest in one compiled pass without
``(ne, nq, nF, nF)`` temporaries:

- ``P = s cof + G/2 (2 J^{−β} F − β I₁ J^{−β}/J cof)`` (:mod:`phasefront.plane.forms`),
- ``A = k cof⊗cof + s ∂²J/∂F² + G [J^{−β} 1 − β J^{−β}/J (F⊗cof + cof⊗F)
  + β(β+1)/2 I₁ J^{−β}/J² cof⊗cof − β/2 I₁ J^{−β}/J ∂²J/∂F²]``,
- ``r_u = Σ_q w Bᵀ P``, ``K_uu = Σ_q w Bᵀ A B``, ``K_uθ = −H_θ Σ_q w (Bᵀ cof) Nᵀ``,
  ``r_θ = K_θθ θ_e − H_θ Σ_q w J N``,
- the plate friction body force ``b = −c_p τ sgn_ε(u̇)``, ``τ = −(P Fᵀ)_yy``, and its
  linearisation (:mod:`phasefront.plane.friction`),

and adds the element matrices straight into the CSR data. Identical to the numpy path to
rounding (``tests/unit/test_plane_fused.py``). Measured on the 100 × 100 paper cell (plates,
resistance, shear; 2-core VM): tangent assembly 86 ms (numpy) → 29 ms, residual 19 → 10 ms
(``benchmarks/bench_plane.py``). Used when numba imports (``pip install phasefront[fast2d]``);
compiled on first use and cached on disk (``cache=True``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["available", "element_system"]


def available() -> bool:
    """Whether numba imports (the fused path can be used)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


_KERNEL: Any = None


def _compile() -> Any:
    import numba

    @numba.njit(cache=True, nogil=True)
    def kernel(B: Any, N: Any, w: Any, F: Any, s: Any, k: Any, J: Any, shear: float,
               beta: float, H: float, Ktt: Any, the: Any, cp: float, vq: Any, vt: Any,
               eps: float, dt: float, tangent: bool, scatter: Any, re: Any, data: Any) -> float:
        ne, nq, nF, nu = B.shape
        nn = N.shape[1]
        nd = nu + nn
        Ke = np.zeros((nd, nd))
        cof = np.zeros(nF)
        HJ = np.zeros((nF, nF))
        P = np.zeros(nF)
        A = np.zeros((nF, nF))
        BA = np.zeros((nu, nF))
        v = np.zeros(nu)
        dtau = np.zeros(nF)
        dtau_du = np.zeros(nu)
        comp = np.array([[0, 1, 4], [2, 3, -1]])
        ncomp = np.array([3 if nF == 5 else 2, 2])
        plate_power = 0.0
        for e in range(ne):
            if tangent:
                Ke[:, :] = 0.0
            for a in range(nd):
                re[e, a] = 0.0
            for q in range(nq):
                wq = w[e, q]
                f0, f1, f2, f3 = F[e, q, 0], F[e, q, 1], F[e, q, 2], F[e, q, 3]
                f33 = F[e, q, 4] if nF == 5 else 1.0
                cof[0], cof[1], cof[2], cof[3] = f3 * f33, -f2 * f33, -f1 * f33, f0 * f33
                HJ[:, :] = 0.0
                HJ[0, 3] = f33
                HJ[3, 0] = f33
                HJ[1, 2] = -f33
                HJ[2, 1] = -f33
                if nF == 5:
                    cof[4] = f0 * f3 - f1 * f2
                    HJ[0, 4] = f3
                    HJ[4, 0] = f3
                    HJ[3, 4] = f0
                    HJ[4, 3] = f0
                    HJ[1, 4] = -f2
                    HJ[4, 1] = -f2
                    HJ[2, 4] = -f1
                    HJ[4, 2] = -f1
                sq, kq, Jq = s[e, q], k[e, q], J[e, q]
                for i in range(nF):
                    P[i] = sq * cof[i]
                c1 = c2 = c3 = c4 = 0.0
                if shear > 0.0:
                    I1 = 0.0
                    for i in range(nF):
                        I1 += F[e, q, i] * F[e, q, i]
                    Jb = Jq ** (-beta)
                    for i in range(nF):
                        P[i] += 0.5 * shear * (2.0 * F[e, q, i] * Jb - beta * I1 * Jb / Jq * cof[i])
                    c1 = shear * Jb
                    c2 = shear * beta * Jb / Jq
                    c3 = 0.5 * shear * beta * (beta + 1.0) * I1 * Jb / (Jq * Jq)
                    c4 = 0.5 * shear * beta * I1 * Jb / Jq
                # residual: r_u += w Bᵀ P, r_θ −= H w J N
                for a in range(nu):
                    cset = 0 if a < nn else 1
                    acc = 0.0
                    for ii in range(ncomp[cset]):
                        i = comp[cset, ii]
                        acc += B[e, q, i, a] * P[i]
                    re[e, a] += wq * acc
                for a in range(nn):
                    re[e, nu + a] -= H * wq * Jq * N[q, a]
                if tangent:
                    for i in range(nF):
                        for j in range(nF):
                            A[i, j] = ((kq + c3) * cof[i] * cof[j] + (sq - c4) * HJ[i, j]
                                       - c2 * (F[e, q, i] * cof[j] + cof[i] * F[e, q, j]))
                        A[i, i] += c1
                    # B is block sparse: x dofs (a < nn) carry components comp[0] (xx, xy
                    # [, θθ]), y dofs comp[1] (yx, yy)
                    for a in range(nu):
                        cset = 0 if a < nn else 1
                        va = 0.0
                        for j in range(nF):
                            acc = 0.0
                            for ii in range(ncomp[cset]):
                                i = comp[cset, ii]
                                acc += B[e, q, i, a] * A[i, j]
                            BA[a, j] = wq * acc
                        for ii in range(ncomp[cset]):
                            i = comp[cset, ii]
                            va += B[e, q, i, a] * cof[i]
                        v[a] = wq * va
                    for b in range(nu):
                        cset = 0 if b < nn else 1
                        for a in range(nu):
                            acc = 0.0
                            for jj in range(ncomp[cset]):
                                j = comp[cset, jj]
                                acc += BA[a, j] * B[e, q, j, b]
                            Ke[a, b] += acc
                    for a in range(nu):
                        for b in range(nn):
                            Ke[a, nu + b] -= H * v[a] * N[q, b]
                            Ke[nu + b, a] -= H * v[a] * N[q, b]
                if cp > 0.0:
                    vx, vy = vq[e, q, 0], vq[e, q, 1]
                    qn = np.sqrt(vx * vx + vy * vy + eps * eps)
                    g0, g1 = vx / qn, vy / qn
                    tau = -(P[2] * f2 + P[3] * f3)
                    coef = wq * cp * tau
                    plate_power += coef * (g0 * vt[e, q, 0] + g1 * vt[e, q, 1])
                    for a in range(nn):
                        re[e, a] += coef * g0 * N[q, a]
                        re[e, nn + a] += coef * g1 * N[q, a]
                    if tangent:
                        for i in range(nF):
                            dtau[i] = -(A[2, i] * f2 + A[3, i] * f3)
                        dtau[2] -= P[2]
                        dtau[3] -= P[3]
                        for b in range(nu):
                            cset = 0 if b < nn else 1
                            acc = 0.0
                            for ii in range(ncomp[cset]):
                                i = comp[cset, ii]
                                acc += B[e, q, i, b] * dtau[i]
                            dtau_du[b] = acc
                        dtau_dth = H * (cof[2] * f2 + cof[3] * f3)
                        dg00 = (1.0 - g0 * g0) / qn
                        dg01 = -g0 * g1 / qn
                        dg11 = (1.0 - g1 * g1) / qn
                        for ci in range(2):
                            gc = g0 if ci == 0 else g1
                            for a in range(nn):
                                row = ci * nn + a
                                wgN = wq * cp * gc * N[q, a]
                                for b in range(nu):
                                    Ke[row, b] += wgN * dtau_du[b]
                                for b in range(nn):
                                    Ke[row, nu + b] += wgN * dtau_dth * N[q, b]
                                for di in range(2):
                                    dg = dg00 if ci + di == 0 else (dg11 if ci + di == 2 else dg01)
                                    cN = coef * dg / dt * N[q, a]
                                    for b in range(nn):
                                        Ke[row, di * nn + b] += cN * N[q, b]
            for a in range(nn):
                acc = 0.0
                for b in range(nn):
                    acc += Ktt[e, a, b] * the[e, b]
                re[e, nu + a] += acc
            if tangent:
                for a in range(nn):
                    for b in range(nn):
                        Ke[nu + a, nu + b] += Ktt[e, a, b]
                base = 0
                for a in range(nd):
                    for b in range(nd):
                        data[scatter[e * nd * nd + base + b]] += Ke[a, b]
                    base += nd
        return plate_power

    return kernel


def element_system(B: Any, N: Any, w: Any, F: Any, s: Any, k: Any, J: Any, shear: float,
                   beta: float, H: float, Ktt: Any, the: Any, cp: float, vq: Any, vt: Any,
                   eps: float, dt: float, tangent: bool, scatter: Any, nnz: int
                   ) -> tuple[np.ndarray, np.ndarray, float]:
    """Element residuals ``(ne, 3 nn)``, the CSR tangent data (``nnz``, empty without
    ``tangent``) and the plate friction power ``Σ_q w c_p τ g·u̇_ε`` (W per unit thickness).

    ``B (ne, nq, nF, 2nn)``, ``N (nq, nn)``, ``w``, ``s``, ``k``, ``J (ne, nq)``,
    ``F (ne, nq, nF)``, ``Ktt (ne, nn, nn)``, ``the (ne, nn)``, ``vq (ne, nq, 2)`` the slip rate
    of the plate friction from the anchors and ``vt`` the true velocity of its power (m/s; any
    3D array when ``cp = 0``), ``scatter`` the element-to-CSR map.
    ``shear`` is ``G`` (Pa), ``beta`` the isochoric exponent, ``H`` the micromorphic penalty.
    """
    global _KERNEL
    if _KERNEL is None:
        _KERNEL = _compile()
    ne, nq, nF, nu = B.shape
    nn = N.shape[1]
    re = np.empty((ne, nu + nn))
    data = np.zeros(nnz if tangent else 0)
    power = _KERNEL(B, N, w, F, s, k, J, float(shear), float(beta), float(H), Ktt, the,
                    float(cp), vq, vt, float(eps), float(dt), bool(tangent), scatter, re, data)
    return re, data, float(power)
