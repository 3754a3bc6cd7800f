"""Sparse direct solvers for the Newton systems of the 2D models.

The tangent is non-symmetric with friction and indefinite at a front, so a direct LU is used.
:class:`SparseLU` wraps SuperLU (``scipy.sparse.linalg.splu``) with a chosen column ordering;
when scikit-umfpack is installed, :class:`Umfpack` factorises with UMFPACK and reuses the
symbolic analysis across solves (the sparsity pattern of the model never changes).
:func:`make_solver` picks by name (``"auto"``: UMFPACK when available, else SuperLU with
``MMD_AT_PLUS_A``; measured in ``benchmarks/bench_plane.py``).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

__all__ = ["LinearSolver", "SparseLU", "Umfpack", "make_solver"]

FloatArray = NDArray[np.float64]


class LinearSolver(Protocol):
    """Solve ``K x = b`` for a CSR matrix of fixed sparsity pattern."""

    name: str

    def solve(self, K: sp.csr_matrix, b: FloatArray) -> FloatArray:
        """The solution ``x``."""
        ...


class SparseLU:
    """SuperLU with a column ordering (``"MMD_AT_PLUS_A"``, ``"COLAMD"``, …)."""

    def __init__(self, permc_spec: str = "MMD_AT_PLUS_A") -> None:
        self.permc_spec = permc_spec
        self.name = f"splu/{permc_spec}"

    def solve(self, K: sp.csr_matrix, b: FloatArray) -> FloatArray:
        lu = spla.splu(K.tocsc(), permc_spec=self.permc_spec,
                       options={"SymmetricMode": self.permc_spec.endswith("A_PLUS_A")})
        return np.asarray(lu.solve(b))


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
    """``"auto"``, ``"umfpack"``, or ``"splu"``/``"splu:<ordering>"``."""
    if name in ("auto", "umfpack"):
        try:
            return Umfpack()
        except ImportError:
            if name == "umfpack":
                raise
    if name == "auto" or name == "splu":
        return SparseLU()
    if name.startswith("splu:"):
        return SparseLU(name.split(":", 1)[1])
    raise ValueError(f"unknown linear solver {name!r}; use auto, umfpack, splu or splu:<ordering>")
