"""Sparse direct solvers for the Newton systems of the 2D models.

The tangent is non-symmetric with friction and indefinite at a front, so a direct LU is used.
:class:`SparseLU` wraps SuperLU (``scipy.sparse.linalg.splu``) with a chosen column ordering;
:class:`ReusedLU` keeps the factors and uses them as a GMRES preconditioner for later
systems, refactorising only when GMRES fails (the default); when scikit-umfpack is installed,
:class:`Umfpack` factorises with UMFPACK reusing the symbolic analysis. Measured here
(``benchmarks/bench_plane.py``, 2 cores): SuperLU with ``MMD_AT_PLUS_A`` took 11–17 s at 50×50
on this (θ-coupled, indefinite) matrix against 0.14 s with ``COLAMD``; at 100×100 COLAMD
factorises in 1.6 s, at 200×200 in 11 s.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

__all__ = ["LinearSolver", "SparseLU", "ReusedLU", "Umfpack", "make_solver"]

FloatArray = NDArray[np.float64]


class LinearSolver(Protocol):
    """Solve ``K x = b`` for a CSR matrix of fixed sparsity pattern."""

    name: str

    def solve(self, K: sp.csr_matrix, b: FloatArray) -> FloatArray:
        """The solution ``x``."""
        ...


class SparseLU:
    """SuperLU with a column ordering (``"MMD_AT_PLUS_A"``, ``"COLAMD"``, …)."""

    def __init__(self, permc_spec: str = "COLAMD", symmetric_mode: bool = False) -> None:
        self.permc_spec = permc_spec
        self.symmetric_mode = symmetric_mode
        self.name = f"splu/{permc_spec}" + ("/symmetric" if symmetric_mode else "")

    def solve(self, K: sp.csr_matrix, b: FloatArray) -> FloatArray:
        lu = spla.splu(K.tocsc(), permc_spec=self.permc_spec,
                       options={"SymmetricMode": self.symmetric_mode})
        return np.asarray(lu.solve(b))


class ReusedLU:
    """LU factors reused across Newton iterations and steps as a GMRES preconditioner.

    ``solve`` first tries right-preconditioned GMRES with the last factorisation (relative
    residual ``rtol``, at most ``maxiter`` iterations); when that fails it refactorises
    (SuperLU, ``permc_spec``) and solves directly. The tangent changes slowly between Newton
    iterations and steps, so most solves cost a few triangular solves instead of a factorisation.
    """

    def __init__(self, permc_spec: str = "COLAMD", rtol: float = 1e-10, maxiter: int = 25) -> None:
        self.permc_spec = permc_spec
        self.rtol = rtol
        self.maxiter = maxiter
        self.name = f"reused-lu/{permc_spec}"
        self._lu: spla.SuperLU | None = None
        self.factorisations = 0
        self.reuses = 0

    def _factor(self, K: sp.csr_matrix) -> None:
        self._lu = spla.splu(K.tocsc(), permc_spec=self.permc_spec)
        self.factorisations += 1

    def solve(self, K: sp.csr_matrix, b: FloatArray) -> FloatArray:
        if self._lu is not None and self._lu.shape == K.shape:
            lu = self._lu
            M = spla.LinearOperator(K.shape, matvec=lu.solve, dtype=np.float64)
            x, info = spla.gmres(K, b, M=M, rtol=self.rtol, atol=0.0, restart=self.maxiter,
                                 maxiter=1)
            if info == 0 and np.all(np.isfinite(x)):
                self.reuses += 1
                return np.asarray(x)
        self._factor(K)
        assert self._lu is not None
        return np.asarray(self._lu.solve(b))


class Umfpack:
    """UMFPACK via scikit-umfpack, reusing the symbolic factorisation."""

    name = "umfpack"

    def __init__(self) -> None:
        import scikits.umfpack as um  # noqa: F401  (raises ImportError when missing)

        self._ctx = None
        self._pattern: tuple[int, int] | None = None

    def solve(self, K: sp.csr_matrix, b: FloatArray) -> FloatArray:
        import scikits.umfpack as um

        A = K.tocsc()
        A.sort_indices()
        A.indptr = A.indptr.astype(np.int64)
        A.indices = A.indices.astype(np.int64)
        key = (A.shape[0], A.nnz)
        if self._ctx is None or self._pattern != key:
            self._ctx = um.UmfpackContext("dl")
            self._ctx.symbolic(A)
            self._pattern = key
        self._ctx.numeric(A)
        return np.asarray(self._ctx.solve(um.UMFPACK_A, A, b, autoTranspose=True))


def make_solver(name: str = "auto") -> LinearSolver:
    """``"auto"`` (UMFPACK if installed, else :class:`ReusedLU`), ``"umfpack"``, ``"reused"``,
    or ``"splu"``/``"splu:<ordering>"``."""
    if name in ("auto", "umfpack"):
        try:
            return Umfpack()
        except ImportError:
            if name == "umfpack":
                raise
    if name == "auto" or name == "reused":
        return ReusedLU()
    if name == "splu":
        return SparseLU()
    if name.startswith("splu:"):
        return SparseLU(name.split(":", 1)[1])
    raise ValueError(f"unknown linear solver {name!r}; use auto, umfpack, splu or splu:<ordering>")
