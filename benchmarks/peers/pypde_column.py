"""Peer (c): py-pde — a custom ``PDEBase`` with a numba right-hand side, adaptive explicit RK.

The same cell-centred discretisation as :mod:`.mol_scipy`: a ``CartesianGrid([[0, L]], cells)``
(cell-centred), the Neumann condition ``{"derivative": 0}`` through py-pde's ``laplace``
operator (zero end fluxes), and the nonlocal pressure ``p = η v/L − mean φ'(λ)`` evaluated
inside the right-hand side. Time integration: py-pde's adaptive explicit Runge–Kutta 5(4)
(``RungeKuttaSolver(adaptive=True)``, tolerance = ``rtol · λ_L`` on the max-norm local error).
The diffusion limit ``Δt ≲ 2.8 η h²/(4κ)`` sets the step, so the cost grows like ``cells³``.

py-pde's ``ImplicitSolver`` is backward Euler with a *fixed-point* iteration (no Newton), which
converges only for ``Δt ‖J‖ < 1`` — no better than explicit for this stiff problem; it is
available as ``scheme="implicit"`` (fixed ``dt``) for completeness.

Numba path: the energy is re-expressed as numba kernels for :class:`~phasefront.energy.Quartic`
and :class:`~phasefront.energy.TwoParabola` (kinked or smoothed, any moduli). Other energies use
the numpy backend (``backend="numpy"``), which calls ``energy.dphi`` directly.

The right-hand side is supplied through ``make_evolution_rate(state, backend)`` (py-pde ≥ 0.50);
the older ``_make_pde_rhs_numba`` hook is deprecated (``DeprecationWarning`` in 0.59).
"""

from __future__ import annotations

import math
import time as _time
import warnings
from collections.abc import Callable
from typing import Any, Literal

import numpy as np

from .problem import ColumnProblem, FloatArray, PeerResult, cell_centres
from .reference import front_position

__all__ = ["solve_pypde", "pypde_version", "numba_energy"]


def pypde_version() -> str:
    """Installed py-pde version."""
    import pde

    return str(pde.__version__)


def numba_energy(energy: Any) -> tuple[int, FloatArray]:
    """``(kind, parameters)`` of the numba kernels for ``energy``.

    ``kind`` 0: quartic ``(k, l1, l2, m)``; 1: two parabolas ``(a, b, c, E_L, E_H, s)``.

    Raises
    ------
    TypeError
        For energies without a numba kernel.
    """
    name = type(energy).__name__
    if name == "Quartic":
        return 0, np.array([energy.k, energy.l1, energy.l2, energy.m], dtype=float)
    if name == "TwoParabola":
        E_H = energy.modulus if energy.modulus_H is None else energy.modulus_H
        return 1, np.array([energy.a, energy.b, energy.c, energy.modulus, E_H,
                            energy.smoothing], dtype=float)
    raise TypeError(f"no numba kernel for {name}; use backend='numpy'")


def _make_kernels() -> Callable[..., Any]:
    import numba

    @numba.njit(cache=False)
    def dphi(x: float, kind: int, q: FloatArray) -> float:  # pragma: no cover - numba
        if kind == 0:
            x1 = x - q[1]
            x2 = x - q[2]
            return 2.0 * q[0] * x1 * x2 * (x1 + x2) + q[3]
        a, b, c, EL, EH, s = q[0], q[1], q[2], q[3], q[4], q[5]
        f1 = 0.5 * EL * (x - a) ** 2
        f2 = 0.5 * EH * (x - b) ** 2 + c
        g1 = EL * (x - a)
        g2 = EH * (x - b)
        d = f1 - f2
        r = math.sqrt(d * d + s * s)
        w = 0.5 * (1.0 - d / r) if r > 0.0 else 0.5
        return w * g1 + (1.0 - w) * g2

    return dphi


def _make_pde_class() -> type:
    from pde import PDEBase, ScalarField

    class ColumnPDE(PDEBase):  # type: ignore[misc]
        """``η λ_t = −p − φ'(λ) + κ λ_XX`` with ``p = η v/L − mean φ'(λ)``, Neumann ends."""

        def __init__(self, problem: ColumnProblem) -> None:
            super().__init__()
            self.problem = problem
            self.bc = {"derivative": 0}

        def evolution_rate(self, state: Any, t: float = 0) -> Any:
            P = self.problem
            d1 = P.energy.dphi(state.data)
            p = P.eta * P.v / P.L - d1.mean()
            lap = state.laplace(bc=self.bc)
            return ScalarField(state.grid, (-p - d1 + P.kappa * lap.data) / P.eta)

        def make_evolution_rate(self, state: Any, backend: Any) -> Callable[..., Any]:
            P = self.problem
            laplace = state.grid.make_operator("laplace", bc=self.bc, backend=backend,
                                               dtype=state.dtype)
            if getattr(backend, "name", str(backend)) != "numba":
                def rhs_numpy(state_data: FloatArray, t: float = 0) -> FloatArray:
                    d1 = P.energy.dphi(state_data)
                    p = P.eta * P.v / P.L - d1.mean()
                    return (-p - d1 + P.kappa * laplace(state_data, args={"t": t})) / P.eta
                return rhs_numpy
            kind, q = numba_energy(P.energy)
            dphi = _make_kernels()
            inv_eta, kappa, p_visc = 1.0 / P.eta, float(P.kappa), P.eta * P.v / P.L

            def rhs(state_data: FloatArray, t: float = 0) -> FloatArray:  # pragma: no cover
                lap = laplace(state_data, args={"t": t})
                n = state_data.size
                out = np.empty_like(state_data)
                total = 0.0
                for i in range(n):
                    out[i] = dphi(state_data[i], kind, q)
                    total += out[i]
                p = p_visc - total / n
                for i in range(n):
                    out[i] = inv_eta * (-p - out[i] + kappa * lap[i])
                return out

            return rhs

    return ColumnPDE


def solve_pypde(problem: ColumnProblem, cells: int, rtol: float, t_end: float | None = None,
                *, scheme: Literal["runge-kutta", "euler", "implicit"] = "runge-kutta",
                backend: Literal["numba", "numpy"] = "numba", dt: float | None = None,
                outputs: int = 401, warmup: bool = True) -> PeerResult:
    """Integrate the column with py-pde.

    Parameters
    ----------
    problem
        The scene.
    cells
        Grid cells.
    rtol
        Adaptive tolerance (max-norm local error per step is ``rtol · λ_L``); unused by
        ``scheme="implicit"`` (fixed step).
    t_end
        End time (defaults to ``problem.t_end``).
    scheme
        ``"runge-kutta"`` (adaptive RK 5(4)), ``"euler"`` (adaptive explicit Euler) or
        ``"implicit"`` (fixed-step backward Euler, fixed-point iteration).
    backend
        ``"numba"`` (Quartic and TwoParabola only) or ``"numpy"``.
    dt
        Initial (or fixed) step; defaults to ``0.2 η h²/κ``.
    outputs
        Number of equally spaced stored states.
    warmup
        Do a two-step run first, so first-call jit of py-pde's own helpers stays out of
        ``runtime`` (its wall time goes to ``info["warmup_time"]``).

    Returns
    -------
    PeerResult
        ``compile_time`` is py-pde's own ``compilation`` profile of the run (building and
        jitting the stepper; py-pde recompiles its closures for every run, so this cost recurs
        per solve); ``runtime`` is the wall time of the run minus that.
    """
    from pde import CartesianGrid, MemoryStorage, ScalarField
    from pde.solvers import Controller, ExplicitSolver, ImplicitSolver, RungeKuttaSolver

    t_end = problem.t_end if t_end is None else float(t_end)
    h = problem.L / cells
    grid = CartesianGrid([[0.0, problem.L]], [cells])
    X = cell_centres(problem.L, cells)
    if not np.allclose(grid.axes_coords[0], X):
        raise RuntimeError("py-pde grid is not the cell-centred grid of the other peers")
    pde_cls = _make_pde_class()
    eq = pde_cls(problem)
    dt0 = 0.2 * problem.eta * h**2 / problem.kappa if dt is None else dt

    def make_solver() -> Any:
        if scheme == "runge-kutta":
            return RungeKuttaSolver(eq, backend=backend, adaptive=True,
                                    tolerance=rtol * problem.lam_L)
        if scheme == "euler":
            return ExplicitSolver(eq, scheme="euler", backend=backend, adaptive=True,
                                  tolerance=rtol * problem.lam_L)
        if scheme == "implicit":
            return ImplicitSolver(eq, backend=backend)
        raise ValueError(f"unknown scheme {scheme!r}")

    def run(t_stop: float, storage: Any) -> tuple[float, Any]:
        state = ScalarField(grid, problem.initial_stretch(X))
        solver = make_solver()
        trackers = [storage.tracker(t_stop / (outputs - 1))] if storage is not None else []
        ctl = Controller(solver, t_range=t_stop, tracker=trackers)
        start = _time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", category=RuntimeWarning)  # numba/py-pde notices
            ctl.run(state, dt=dt0)
        return _time.perf_counter() - start, (ctl, solver)

    warmup_time = run(dt0 * 1.5, None)[0] if warmup else 0.0  # one-time jit of py-pde itself
    storage = MemoryStorage()
    total, (ctl, solver) = run(t_end, storage)
    prof = ctl.info.get("profiler", {})
    compile_in_run = float(prof.get("compilation", 0.0))
    times = np.asarray(storage.times, dtype=float)
    lam_t = np.array([np.asarray(d, dtype=float) for d in storage.data])
    p = problem.eta * problem.v / problem.L - problem.energy.dphi(lam_t).mean(axis=1)
    front = front_position(X, lam_t, problem.lam_L, problem.lam_H)
    stats = solver.info.get("dt_statistics", {})
    steps = solver.info.get("steps")
    return PeerResult(name="pypde", time=times, ram_pressure=np.asarray(p),
                      front_position=np.asarray(front),
                      runtime=max(total - compile_in_run, 0.0), cells=cells,
                      compile_time=compile_in_run, rhs_evaluations=None,
                      steps=int(steps) if steps is not None else None,
                      info={"scheme": scheme, "backend": backend,
                            "compilation_in_run": compile_in_run, "dt_statistics": stats,
                            "py-pde": pypde_version(), "total_wall": total,
                            "warmup_time": warmup_time},
                      final_stretch=lam_t[-1].copy())
