"""The column's compiled path (numba): selection, the energy's term table, step wrappers.

``numerics.kernel`` chooses between the numpy reference implementation (:mod:`.frictionless`,
:mod:`.janssen`, :mod:`.newton`) and compiled twins of the same algorithms
(:mod:`._frictionless_kernel`, :mod:`._janssen_kernel`, with the energy evaluated inside the
kernel by :mod:`._energy_kernel`). ``"auto"`` takes the compiled path when numba is installed
and the stored energy is built in (RingTangent, BucklingRelaxation, FrictionWork, RingBuckling,
Quartic, TwoParabola, Tabulated, and sums and positive scalings of them); a user's
:class:`~phasefront.energy.Custom` energy is numpy code the kernel cannot compile, so such a
column runs on the numpy path, which evaluates φ once and φ', φ'' once per trial point,
vectorised over the nodes. The two paths agree to rounding (``tests/unit/test_column_kernels.py``,
``tests/verification/test_column_kernels.py``).

numba is imported only when a compiled kernel is first called (``import phasefront`` loads no
numba); the kernels are compiled on first use and cached on disk (``cache=True``).
"""

from __future__ import annotations

import importlib.util
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..energy import Energy
from ..energy.base import Scaled, Sum
from ..errors import SceneError

__all__ = ["available", "energy_table", "use_compiled", "EnergyTable"]

Array = NDArray[np.float64]
#: (kinds, params, factors, knots, coefs) — see :mod:`._energy_kernel`
EnergyTable = tuple[NDArray[np.int64], Array, Array, Array, Array]


@lru_cache(maxsize=1)
def available() -> bool:
    """Whether numba is installed (without importing it)."""
    return importlib.util.find_spec("numba") is not None


def _terms(energy: Energy, factor: float, out: list, splines: list) -> bool:
    """Append ``(kind, params, factor)`` of ``energy``'s terms; False if one is not built in."""
    from ..energy import Quartic, Tabulated, TwoParabola
    from ..energy.ring import BucklingRelaxation, FrictionWork, RingBuckling, RingTangent

    if energy.batch_shape != ():
        return False
    if isinstance(energy, Sum):
        return all(_terms(t, factor, out, splines) for t in energy.terms)
    if isinstance(energy, Scaled):
        return _terms(energy.base, factor * float(energy.factor), out, splines)
    f = float
    if type(energy) is RingBuckling:
        return all(_terms(t, factor, out, splines)
                   for t in (energy.tangent, energy.buckling, energy.friction))
    if type(energy) is RingTangent:
        out.append((0, [f(energy.E_t), f(energy.lam_c)], factor))
    elif type(energy) is BucklingRelaxation:
        out.append((1, [f(energy.W_b), f(energy.lam_b), f(energy.w_b)], factor))
    elif type(energy) is FrictionWork:
        out.append((2, [f(energy.p_f)], factor))
    elif type(energy) is Quartic:
        out.append((3, [f(energy.k), f(energy.l1), f(energy.l2), f(energy.m), f(energy.q)],
                    factor))
    elif type(energy) is TwoParabola:
        EH = energy.modulus if energy.modulus_H is None else energy.modulus_H
        out.append((4, [f(energy.a), f(energy.b), f(energy.c), f(energy.modulus), f(EH),
                        f(energy.smoothing)], factor))
    elif type(energy) is Tabulated:
        k0 = sum(len(s[0]) for s in splines)
        splines.append((energy._spline.x, energy._spline.c, energy._d1.c, energy._d2.c))
        out.append((5, [float(k0), float(energy._spline.x.size)], factor))
    else:
        return False
    return True


def energy_table(energy: Energy) -> EnergyTable | None:
    """The term table of a built-in energy for the compiled kernels; ``None`` if some term is
    not built in (e.g. :class:`~phasefront.energy.Custom`) or the energy is a batch."""
    terms: list = []
    splines: list = []
    if not _terms(energy, 1.0, terms, splines):
        return None
    kinds = np.array([t[0] for t in terms], dtype=np.int64)
    params = np.zeros((len(terms), 6))
    for i, t in enumerate(terms):
        params[i, :len(t[1])] = t[1]
    factors = np.array([t[2] for t in terms], dtype=np.float64)
    nk = sum(len(s[0]) for s in splines)
    knots = np.zeros(max(nk, 1))
    coefs = np.zeros((max(nk, 1), 12))
    k0 = 0
    for x, c0, c1, c2 in splines:
        knots[k0:k0 + x.size] = x
        coefs[k0:k0 + x.size - 1, 0:4] = c0.T
        coefs[k0:k0 + x.size - 1, 4:7] = c1.T
        coefs[k0:k0 + x.size - 1, 8:10] = c2.T
        k0 += x.size
    return kinds, params, factors, knots, coefs


def use_compiled(kernel: str, energy: Energy) -> EnergyTable | None:
    """The energy table when ``numerics.kernel`` selects the compiled path, else ``None``.

    Raises
    ------
    SceneError
        ``numerics.kernel = "compiled"`` without numba or with an energy the kernel cannot
        compile.
    """
    if kernel == "numpy":
        return None
    if not available():
        if kernel == "compiled":
            raise SceneError("numerics.kernel", "'compiled' needs numba (pip install numba); "
                             "use 'auto' or 'numpy'")
        return None
    table = energy_table(energy)
    if table is None and kernel == "compiled":
        raise SceneError("numerics.kernel", f"'compiled' needs a built-in energy; "
                         f"{type(energy).__name__} is numpy code the kernel cannot compile "
                         "(use 'auto' or 'numpy')")
    return table


def _kernels() -> Any:
    from . import _frictionless_kernel  # numba loads here, not at import

    return _frictionless_kernel


def _janssen() -> Any:
    from . import _janssen_kernel  # numba loads here, not at import

    return _janssen_kernel


def frictionless_newton(table: EnergyTable, z0: Array, m: Array, kd: Array, lam_n: Array,
                        shift: Array | None, lam_s: Array | None, lower: Array | float,
                        fp: Array, displacement: bool, max_iter: int) -> tuple[Array, int, int, float]:
    """Call the compiled frictionless Newton solve; ``(z, reason code, iterations, max|r|)``."""
    kern = _kernels()
    n = m.size
    sh = shift if shift is not None else _zeros(n)
    ls = lam_s if lam_s is not None else _zeros(n)
    lw = lower if isinstance(lower, np.ndarray) else np.full(n, float(lower))
    out = np.empty_like(z0)
    code, its, res = kern.frictionless_newton(z0, out, m, kd, lam_n, sh, ls, lw, fp,
                                              displacement, shift is not None,
                                              lam_s is not None and fp[4] > 0.0, max_iter,
                                              *table)
    return out, code, its, res


def janssen_newton(table: EnergyTable, z0: Array, m: Array, kd: Array, lam_n: Array,
                   shift: Array | None, lam_s: Array | None, lower: Array | float, u_w: Array,
                   fp: Array, displacement: bool, max_iter: int) -> tuple[Array, int, int, float]:
    """Call the compiled Newton solve with wall friction; ``(z, reason code, iterations,
    max|r|)``."""
    kern = _janssen()
    n = m.size
    sh = shift if shift is not None else _zeros(n)
    ls = lam_s if lam_s is not None else _zeros(n)
    lw = lower if isinstance(lower, np.ndarray) else np.full(n, float(lower))
    out = np.empty_like(z0)
    code, its, res = kern.janssen_newton(z0, out, m, kd, lam_n, sh, ls, lw, u_w, fp,
                                         displacement, shift is not None,
                                         lam_s is not None and fp[4] > 0.0, max_iter, *table)
    return out, code, its, res


_ZEROS: dict[int, Array] = {}


def _zeros(n: int) -> Array:
    z = _ZEROS.get(n)
    if z is None:
        z = _ZEROS[n] = np.zeros(n)
    return z
