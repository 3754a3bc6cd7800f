"""Peer (b): FiPy — backward Euler, Newton-linearised reaction, lagged mean term, sweeps.

The FiPy formulation on a ``Grid1D`` of ``cells`` cells (cell-centred finite volumes; FiPy's
default no-flux faces are the natural condition ``λ_X = 0``)::

    TransientTerm(η) == DiffusionTerm(κ) + S0 + ImplicitSourceTerm(S1)

with, around the current sweep iterate ``λ*``, ``S1 = −φ''(λ*)`` and
``S0 = −φ'(λ*) + φ''(λ*) λ* − p*``, ``p* = η v/L − mean φ'(λ*)`` (the global mean term lagged,
as FiPy's phase-field examples lag their nonlinear coefficients). Sweeps repeat until the RMS
change of ``λ`` falls below ``sweep_tol · rtol`` of the error scale; at convergence the step is
the exact backward-Euler step of the same equations as :mod:`.mol_scipy`, and the discrete
constraint ``h Σ(1 − λ) = d0 + v t`` holds to the sweep tolerance.

Time steps adapt with the usual backward-Euler estimate: the local error is
``Δt/(Δt + Δt_prev) · (λ − λ_pred)``, ``λ_pred`` the linear extrapolation of the last two steps,
measured in the RMS norm scaled by ``atol + rtol |λ|``; steps whose sweeps do not converge are
halved.

Pitfall: FiPy's ``ImplicitSourceTerm`` puts its coefficient on the diagonal only where that
keeps the diagonal dominant (``S1 < 0``, i.e. ``φ'' > 0``); in the spinodal cells it is treated
explicitly with the current iterate, so the sweeps are Newton only outside the spinodal region
(linear convergence there). The converged step is the same.
"""

from __future__ import annotations

import math
import os
import time as _time
import warnings
from typing import Literal

import numpy as np

from .problem import ColumnProblem, FloatArray, PeerResult, cell_centres
from .reference import front_position

__all__ = ["solve_fipy", "fipy_version"]

os.environ.setdefault("FIPY_SOLVERS", "scipy")


def _import_fipy():  # type: ignore[no-untyped-def]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # FiPy's import-time deprecation warnings
        import fipy
    return fipy


def fipy_version() -> str:
    """Installed FiPy version."""
    return str(_import_fipy().__version__)


def solve_fipy(problem: ColumnProblem, cells: int, rtol: float, t_end: float | None = None,
               *, atol: float | None = None, dt0: float | None = None, max_sweeps: int = 30,
               sweep_tol: float = 1e-2, outputs: int = 401, fixed_dt: float | None = None,
               coupling: Literal["constraint", "lagged"] = "constraint") -> PeerResult:
    """Integrate the column with FiPy.

    Parameters
    ----------
    problem
        The scene.
    cells
        Number of cells of the ``Grid1D``.
    rtol
        Relative tolerance of the step-size control (RMS local error per step).
    t_end
        End time (defaults to ``problem.t_end``).
    atol
        Absolute tolerance on ``λ``; defaults to ``rtol · [λ]``.
    dt0
        First step; defaults to ``1e-4 · t_end``.
    max_sweeps
        Sweeps per step before the step is halved.
    sweep_tol
        Sweeps stop when the scaled RMS change of ``λ`` is below ``sweep_tol``.
    outputs
        Number of equally spaced output times (linear interpolation of the accepted steps).
    fixed_dt
        A fixed step instead of the adaptive control.
    coupling
        ``"lagged"``: ``p*`` from the previous sweep iterate (FiPy-docs style; converges only
        linearly, with factor ``≈ Δt φ''/(η + Δt φ'')`` in the mean mode). ``"constraint"``
        (default): two solves per sweep with the same linearisation, ``S0`` without ``p`` and
        with a unit ``p``, superposed with the ``p`` that satisfies the discrete constraint
        ``mean λ = mean λ(0) − v t/L`` exactly (Newton in the mean mode as well).

    Returns
    -------
    PeerResult
        ``rhs_evaluations`` counts sweeps (one matrix assembly and LU solve each); ``info``
        holds ``rejected`` steps and the FiPy version. ``rhs_evaluations`` counts linear solves.
    """
    fp = _import_fipy()
    t_end = problem.t_end if t_end is None else float(t_end)
    energy, L, eta, kappa, v = problem.energy, problem.L, problem.eta, problem.kappa, problem.v
    h = L / cells
    X = cell_centres(L, cells)
    atol_ = rtol * problem.jump if atol is None else atol
    p_visc = eta * v / L

    mesh = fp.Grid1D(nx=cells, dx=h)
    lam = fp.CellVariable(mesh=mesh, name="lambda", value=problem.initial_stretch(X),
                          hasOld=True)
    S0 = fp.CellVariable(mesh=mesh, value=0.0)
    S1 = fp.CellVariable(mesh=mesh, value=0.0)
    eq = (fp.TransientTerm(coeff=eta) == fp.DiffusionTerm(coeff=kappa) + S0
          + fp.ImplicitSourceTerm(coeff=S1))
    # FiPy 4's default criterion stops once the residual is below 1e-5 of the initial one and
    # may skip the solve entirely on a nearly converged sweep: ask for a real direct solve.
    solver = fp.LinearLUSolver(tolerance=1e-12, criterion="RHS")

    def pressure(x: FloatArray) -> float:
        return float(p_visc - np.mean(energy.dphi(x)))

    times = [0.0]
    lam_now = np.array(lam.value, dtype=float)
    pres = [pressure(lam_now)]
    fronts = [float(front_position(X, lam_now, problem.lam_L, problem.lam_H))]
    mean0 = float(lam_now.mean())  # the discrete constraint: mean λ = mean0 − v t/L
    t = 0.0
    dt = fixed_dt if fixed_dt is not None else (dt0 if dt0 is not None else 1e-4 * t_end)
    dt_prev: float | None = None
    lam_prev: FloatArray | None = None
    sweeps = steps = rejected = 0
    start = _time.perf_counter()
    while t < t_end * (1 - 1e-12):
        dt = min(dt, t_end - t)
        lam.updateOld()
        old = lam_now
        # predictor as the first iterate
        if lam_prev is not None and dt_prev is not None:
            pred = old + (dt / dt_prev) * (old - lam_prev)
        else:
            pred = old.copy()
        lam.value = pred
        converged = False
        for _ in range(max_sweeps):
            it = np.array(lam.value, dtype=float)
            d1, d2 = energy.dphi(it), energy.d2phi(it)
            S1.value = -d2
            if coupling == "lagged":
                p_star = p_visc - d1.mean()
                S0.value = -d1 + d2 * it - p_star
                eq.solve(var=lam, dt=dt, solver=solver)
                sweeps += 1
                new = np.array(lam.value, dtype=float)
            else:  # superpose two solves: λ(p) = λ_0 − p w, p from the constraint
                S0.value = -d1 + d2 * it
                eq.solve(var=lam, dt=dt, solver=solver)
                lam_0 = np.array(lam.value, dtype=float)
                lam.value = it
                S0.value = -d1 + d2 * it - 1.0
                eq.solve(var=lam, dt=dt, solver=solver)
                sweeps += 2
                w = lam_0 - np.array(lam.value, dtype=float)
                target = mean0 - (t + dt - 0.0) * v / L
                p_star = (lam_0.mean() - target) / w.mean()
                new = lam_0 - p_star * w
                lam.value = new
            change = np.sqrt(np.mean(((new - it) / (atol_ + rtol * np.abs(new))) ** 2))
            if not np.all(np.isfinite(new)):
                break
            if change < sweep_tol:
                converged = True
                break
        if not converged:
            rejected += 1
            lam.value = old
            if fixed_dt is not None:
                raise RuntimeError(f"FiPy sweeps did not converge at t={t:g} with dt={dt:g}")
            dt *= 0.5
            continue
        if fixed_dt is None and lam_prev is not None and dt_prev is not None:
            extrap = old + (dt / dt_prev) * (old - lam_prev)
            le = dt / (dt + dt_prev) * (new - extrap)
            err = math.sqrt(float(np.mean((le / (atol_ + rtol * np.abs(new))) ** 2)))
            if err > 1.0:
                rejected += 1
                lam.value = old
                dt *= max(0.2, 0.9 / math.sqrt(err))
                continue
            factor = min(2.0, max(0.2, 0.9 / math.sqrt(max(err, 1e-10))))
        else:
            factor = 1.0 if fixed_dt is not None else 1.5
        t += dt
        steps += 1
        lam_prev, dt_prev, lam_now = old, dt, new
        times.append(t)
        pres.append(pressure(new))
        fronts.append(float(front_position(X, new, problem.lam_L, problem.lam_H)))
        if fixed_dt is None:
            dt *= factor
    runtime = _time.perf_counter() - start
    t_arr = np.array(times)
    t_out = np.linspace(0.0, t_arr[-1], outputs)
    return PeerResult(name="fipy", time=t_out, ram_pressure=np.interp(t_out, t_arr, pres),
                      front_position=np.interp(t_out, t_arr, fronts), runtime=runtime,
                      cells=cells, rhs_evaluations=sweeps, steps=steps,
                      info={"rejected": rejected, "sweeps": sweeps,
                            "fipy": str(fp.__version__), "step_times": t_arr},
                      final_stretch=lam_now.copy())
