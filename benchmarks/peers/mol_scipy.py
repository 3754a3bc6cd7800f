"""Peer (a): method of lines + ``scipy.integrate.solve_ivp(method="BDF")``.

Cell-centred second-order finite volumes on ``cells`` cells of width ``h = L/cells``; the
Neumann condition ``λ_X = 0`` is a zero flux through both end faces, so the discrete Laplacian
sums to zero and the discrete constraint ``h Σ(1 − λ_i) = d0 + v t`` holds exactly along the
ODE solution::

    η dλ_i/dt = −p − φ'(λ_i) + κ (λ_{i−1} − 2λ_i + λ_{i+1})/h²,
    p = η v/L − (1/cells) Σ_j φ'(λ_j).

The exact Jacobian is ``(1/η)[−diag φ'' + κ Δ_h + (1/cells) 𝟙 φ''ᵀ]``: tridiagonal plus a dense
rank-1 term. ``solve_ivp``'s BDF factorises ``I − c J`` with ``splu`` (sparse) or ``lu_factor``
(dense) and has no hook for a low-rank update, so the options are (``jacobian=``):

``"tridiagonal"``
    analytic sparse tridiagonal Jacobian, rank-1 term dropped (an inexact Newton matrix; BDF's
    simplified Newton still converges since the dropped term is ``O(1/cells)`` per entry).
``"sparsity"``
    ``jac_sparsity=`` tridiagonal pattern, finite-difference Jacobian by column groups. The
    rank-1 coupling leaks into every group: each diagonal entry picks up about ``mean φ''/3η``.
``"dense"`` (default)
    exact dense Jacobian (``O(cells³)`` LU).
``"none"``
    dense finite-difference Jacobian (solve_ivp's default; what a hurried user gets).
"""

from __future__ import annotations

import time as _time
from typing import Literal

import numpy as np
from scipy import sparse
from scipy.integrate import solve_ivp

from .problem import ColumnProblem, FloatArray, PeerResult, cell_centres
from .reference import front_position

__all__ = ["solve_mol_scipy", "laplacian"]

JacobianOption = Literal["tridiagonal", "sparsity", "dense", "none"]


def laplacian(cells: int, h: float) -> sparse.csr_matrix:
    """Cell-centred Neumann Laplacian ``(λ_{i−1} − 2λ_i + λ_{i+1})/h²`` (zero end fluxes)."""
    main = -2.0 * np.ones(cells)
    main[0] = main[-1] = -1.0
    off = np.ones(cells - 1)
    return sparse.diags([off, main, off], [-1, 0, 1], format="csr") / h**2


def solve_mol_scipy(problem: ColumnProblem, cells: int, rtol: float, t_end: float | None = None,
                    *, jacobian: JacobianOption = "dense", atol: float | None = None,
                    outputs: int = 401) -> PeerResult:
    """Integrate the column with ``solve_ivp(method="BDF")``.

    Parameters
    ----------
    problem
        The scene.
    cells
        Number of finite-volume cells.
    rtol
        ``solve_ivp`` relative tolerance.
    t_end
        End time (defaults to ``problem.t_end``).
    jacobian
        Jacobian option, see the module docstring.
    atol
        Absolute tolerance on ``λ``; defaults to ``rtol · [λ]``.
    outputs
        Number of equally spaced output times (dense output, ``t_eval``).

    Returns
    -------
    PeerResult
        ``info`` holds ``njev``, ``nlu`` and ``status``; ``front_position`` is in ``X``.
    """
    t_end = problem.t_end if t_end is None else float(t_end)
    energy, L, eta, kappa, v = problem.energy, problem.L, problem.eta, problem.kappa, problem.v
    h = L / cells
    X = cell_centres(L, cells)
    lam0 = problem.initial_stretch(X)
    A = laplacian(cells, h)
    kA = (kappa * A).tocsr()
    inv_eta = 1.0 / eta
    p_visc = eta * v / L

    def pressure(lam: FloatArray) -> FloatArray:
        return p_visc - np.mean(energy.dphi(lam), axis=0)

    def rhs(t: float, lam: FloatArray) -> FloatArray:
        dphi = energy.dphi(lam)
        p = p_visc - dphi.mean()
        return inv_eta * (-p - dphi + kA @ lam)

    kwargs: dict[str, object] = {}
    if jacobian == "tridiagonal":
        def jac(t: float, lam: FloatArray) -> sparse.csc_matrix:
            return (inv_eta * (kA - sparse.diags(energy.d2phi(lam)))).tocsc()
        kwargs["jac"] = jac
    elif jacobian == "sparsity":
        kwargs["jac_sparsity"] = (A != 0).astype(float).tocsc()
    elif jacobian == "dense":
        kA_dense = kA.toarray()

        def jac_dense(t: float, lam: FloatArray) -> FloatArray:
            d2 = energy.d2phi(lam)
            J = kA_dense.copy()
            J[np.diag_indices(cells)] -= d2
            J += d2[None, :] / cells
            return inv_eta * J
        kwargs["jac"] = jac_dense
    elif jacobian != "none":
        raise ValueError(f"unknown jacobian option {jacobian!r}")

    t_eval = np.linspace(0.0, t_end, outputs)
    atol_ = rtol * problem.jump if atol is None else atol
    start = _time.perf_counter()
    sol = solve_ivp(rhs, (0.0, t_end), lam0, method="BDF", t_eval=t_eval, rtol=rtol,
                    atol=atol_, **kwargs)
    runtime = _time.perf_counter() - start
    if sol.status < 0:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    lam_t = sol.y.T
    p = pressure(sol.y)
    front = front_position(X, lam_t, problem.lam_L, problem.lam_H)
    return PeerResult(name="mol_scipy", time=sol.t, ram_pressure=np.asarray(p),
                      front_position=np.asarray(front), runtime=runtime, cells=cells,
                      rhs_evaluations=int(sol.nfev), steps=None,
                      info={"njev": int(sol.njev), "nlu": int(sol.nlu), "jacobian": jacobian,
                            "status": int(sol.status)},
                      final_stretch=lam_t[-1].copy())
