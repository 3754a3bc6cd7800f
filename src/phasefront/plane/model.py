"""The 2D finite-strain models: a plane quasi-2D cell and an axisymmetric r–z die.

Geometry and sign conventions are those of :mod:`phasefront.plane.mesh`: bottom at ``y = 0``,
ram face at ``y = H`` moving toward −y by the ram displacement ``d ≥ 0``. Unknowns: the
displacement ``u`` (bilinear quads or linear triangles) and the micromorphic stretch ``θ``
(same interpolation). Each backward-Euler step solves the stationarity of

``Π(u, θ) = ∫ [φ_s(J) − aξ(J − 1) + η/(2Δt)(J − J_n)² + p_f w Γ((J_s − J)/w) + W_s(F)
             + κ/2 |∇θ|² + H_θ/2 (θ − J)²] dV``

plus the (non-potential) plate and wall friction of :mod:`phasefront.plane.friction`, with
Newton's method and a backtracking line search on the residual norm (see
:mod:`phasefront.plane.forms` for the terms). The equilibrium equations are
``Div P + b = 0``, ``−κ Δθ + H_θ(θ − J) = 0`` with ``P = ∂ψ/∂F``.

Micromorphic penalty: ``H_θ = penalty_factor × max(−min φ_s'', …)`` (Pa). In 1D the model is
``s = φ'(J) − κ θ''``, ``θ − J = (κ/H_θ) θ''``: the gradient model of physics.md §3 up to a
relative correction ``ℓ_θ²/δ²`` with ``ℓ_θ = √(κ/H_θ)``; for the quartic
``ℓ_θ²/δ² = |min φ''|/(8 H_θ)``, i.e. 1.25·10⁻⁴ at the default factor 1000 — the interface
width δ of the gradient model is reproduced (verified against a gradient 1D reference in
``tests/verification/test_plane_column.py``).

Time integration: ``numerics.scheme`` ``bdf2`` (variable-step BDF2 of the viscous rate
``J_t ≈ (J − J*)/Δt*``, :meth:`PlaneModel.history_point`, as the column) or ``euler``; the
friction directions use the step's slip ``u − u_n`` (rate-independent). Newton is a modified
Newton: the tangent is factorised (PARDISO, :mod:`.linear_solver`) only when reusing the last
factors — across iterations *and* steps — fails to contract the residual by
:attr:`PlaneModel.contraction`; a fresh tangent gets a backtracking line search. The
predictor extrapolates ``u`` and ``θ`` with their last rates. Element loops: numba-compiled
(:mod:`.fused`) when numba is installed, batched numpy otherwise (``assembly=``).

Boundary conditions: bottom ``u_y = 0`` (``stick``: also ``u_x = 0``); ram ``u_y = −d``
(displacement control) or a uniform dead-load traction ``−p e_y`` per reference area (pressure
control), ``stick`` fixing ``u_x``; side / die walls ``u·n = 0`` (walls must be vertical); the
axis ``u_r = 0``. Energies and works in :meth:`PlaneModel.diagnostics` are per unit reference
cross-section (J/m², comparable with the 1D column).
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..stepping.model import Control, Frame, State, StepOutcome
from ..stepping.time_error import step_error
from . import fused
from .forms import Material2D, point_response, volumetric_response
from .friction import dsgn, sgn, vector_sgn
from .front import front_depths, front_positions
from .kinematics import ElementGeometry, element_geometry
from .linear_solver import LinearSolver, make_solver
from .mesh import PlaneMesh, read_gmsh, structured_mesh
from .phases import MaxwellData, critical_shear_modulus, maxwell_data, uniaxial_energy

__all__ = ["PlaneModel", "build_plane_model", "StepProfile"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass
class StepProfile:
    """Wall-clock seconds spent in assembly and linear solves, and counts."""

    assembly: float = 0.0
    solve: float = 0.0
    assemblies: int = 0
    solves: int = 0
    factorisations: int = 0
    factor_time: float = 0.0
    reuses_rejected: int = 0
    newton_failures: list[tuple[float, str]] = field(default_factory=list)


class PlaneModel:
    """2D cell (plane) or die (axisymmetric) model implementing the driver's ``Model`` protocol.

    Parameters
    ----------
    scene
        A :class:`phasefront.scenes.Scene` with ``geometry.kind`` ``cell``, ``die`` or ``mesh``
        (a gmsh file; axisymmetric when ``geometry.diameter`` is given).
    penalty_factor
        ``H_θ`` in units of the energy's nonconvexity ``max(−min φ_s'', 0)`` (or of ``φ_s''(1)``
        for a convex energy).
    linear_solver
        ``"auto"``, ``"pardiso"``, ``"splu"`` or ``"splu:<ordering>"``
        (:func:`.linear_solver.make_solver`).
    mesh
        Use this mesh instead of the one the scene describes.
    assembly
        Element loop: ``"auto"`` (``"fused"`` when numba imports, else ``"numpy"``),
        ``"fused"`` (:mod:`.fused`) or ``"numpy"`` (the batched reference path).
    """

    #: Modified Newton: reused factors must cut the residual norm at least by this factor.
    contraction: float = 0.3

    def __init__(self, scene: Any, *, penalty_factor: float = 32.0,
                 linear_solver: str = "auto", mesh: PlaneMesh | None = None,
                 assembly: str = "auto") -> None:
        g, mat, walls = scene.geometry, scene.material, scene.walls
        if assembly not in ("auto", "numpy", "fused"):
            raise ValueError(f"assembly = {assembly!r}: use auto, numpy or fused")
        #: The element loop: numba-compiled (:mod:`.fused`) or batched numpy (the reference).
        self.assembly = ("fused" if fused.available() else "numpy") if assembly == "auto" else assembly
        if g.kind not in ("cell", "die", "mesh"):
            raise ValueError(f"geometry.kind = {g.kind!r}: the plane models take cell, die or mesh")
        self.scene = scene
        self.axisymmetric = g.kind == "die" or (g.kind == "mesh" and g.diameter is not None)
        if mesh is None:
            mesh = self._build_mesh(g)
        self.mesh = mesh
        self.geo: ElementGeometry = element_geometry(mesh, self.axisymmetric)
        energy = mat.energy
        if mat.friction_dissipation:
            stored, p_f = energy.split_dissipation()
        else:
            stored, p_f = energy, 0.0
        self.energy = energy
        self.stored = stored
        self.uniaxial = uniaxial_energy(energy, mat.shear_modulus, self.axisymmetric)
        self.maxwell: MaxwellData = maxwell_data(self.uniaxial)
        nan = float("nan")
        #: Maxwell data for :class:`phasefront.result.Result` (NaN without a transformation).
        self.mx = self.maxwell if self.maxwell.lam_L is not None else MaxwellData(nan, nan, nan)
        self.penalty = float(penalty_factor) * self._nonconvexity(stored)
        H = float(g.height)
        self.mat = Material2D(stored, float(np.asarray(p_f)), float(mat.viscosity),
                              float(mat.capillarity), float(mat.shear_modulus), self.penalty,
                              float(getattr(scene.numerics, "resistance_stretch", 2e-4)),
                              self.axisymmetric)
        self.mu_wall = float(walls.friction)
        self.c_plate = 0.0
        if not self.axisymmetric and walls.plate_friction > 0:
            if g.thickness is None:
                raise ValueError("walls.plate_friction needs geometry.thickness")
            self.c_plate = 2.0 * walls.plate_friction * walls.lateral_ratio / float(g.thickness)
        het = scene.heterogeneity
        ne, nq = self.geo.w.shape
        if het.amplitude > 0:
            from ..heterogeneity import random_field

            ell = het.correlation_length if het.correlation_length is not None else H / 50
            self.xi_shift: FloatArray = het.amplitude * random_field(
                self.geo.xq.reshape(-1, 2), ell, het.seed).reshape(ne, nq)
        else:
            self.xi_shift = np.zeros((ne, nq))
        symmetric = self.c_plate == 0.0 and self.mu_wall == 0.0
        self.solver: LinearSolver = make_solver(linear_solver, symmetric=symmetric,
                                                ndof=3 * self.mesh.n_nodes)
        self._factored: str | None = None  # constraint kind of the current factors
        self._stale = False  # the current factors failed to contract: refactorise
        # Which factorisation is loaded (ids are unique in this process); every accepted state
        # records the inputs of the factors it ends with, so a resumed run rebuilds them and
        # continues bit-for-bit (see _sync_factors).
        self._factor_id = -1
        self._next_factor_id = 0
        self._factor_record: dict[str, Any] | None = None
        self.profile = StepProfile()
        lo, hi = stored.domain
        self._domain = (lo, hi)
        lam_ref = np.linspace(max(lo, 0.5), min(hi, 1.0), 64)
        with np.errstate(all="ignore"):
            ps = np.abs(energy.dphi(lam_ref))
        self.p_scale = float(max(np.nanmax(ps[np.isfinite(ps)]) if np.any(np.isfinite(ps)) else 1.0,
                                 abs(self.maxwell.p_t or 0.0), 1e-12))
        #: Interface width estimate δ = √(2κ/|min φ_s''|) (m), exact for the quartic at p_t.
        self.interface_width = float(np.sqrt(2 * self.mat.capillarity / max(
            self.penalty / penalty_factor, 1e-300)))
        self.order = 2 if getattr(scene.numerics, "scheme", "euler") == "bdf2" else 1
        self.slip = float(scene.numerics.slip(self.mat.p_f > 0.0)) * H
        self._setup_dofs()
        self.warnings: list[str] = []
        self._check_physics(stored)

    def _warn(self, message: str) -> None:
        self.warnings.append(message)
        warnings.warn(message, stacklevel=4)

    def _check_physics(self, stored: Any) -> None:
        """Warn when the shear term makes a nonconvex φ convex in uniaxial strain (no
        transformation possible), without capillarity, or when ``h > δ/4`` (physics.md §4)."""
        mat = self.scene.material
        G = float(mat.shear_modulus)
        nonconvex_1d = self._nonconvexity_raw(stored) > 0
        #: Interface width δ = [λ] √(κ/(2 max ΔW)) of the uniaxial energy (m); 0 if convex.
        self.delta = 0.0
        if self.maxwell.lam_L is None:
            if nonconvex_1d and G > 0:
                gc = critical_shear_modulus(stored, self.axisymmetric)
                self._warn(f"material.shear_modulus = {G:.4g} Pa makes the uniaxial energy "
                           f"φ + W_s convex: no transformation is possible (the stored energy alone "
                           f"is nonconvex); use G well below {gc:.3g} Pa")
            # a convex φ is a legitimate choice (Janssen compaction): no warning
            return
        from ..scenes.physics import missing_nucleation_site

        uniform = missing_nucleation_site(self.scene)
        if uniform is not None:
            self._warn(uniform)
        if mat.capillarity == 0.0:
            self._warn("material.capillarity = 0: viscosity only; the front runs near the spinodal "
                       "pressure, not at the transformation pressure p_t (physics.md §4)")
            return
        from ..column.model import interface_width

        self.delta = interface_width(self.uniaxial, self.maxwell, float(mat.capillarity))
        h = self.mesh.h_max
        if h > 0.25 * self.delta:
            n_need = int(np.ceil(4 * self.mesh.height / self.delta))
            self._warn(f"geometry.elements: the interface (width δ = {self.delta:.3g} m) is "
                       f"under-resolved by h = {h:.3g} m > δ/4; fronts may be pinned or slowed "
                       f"(physics.md §4) — use at least {n_need} elements along the height")

    def default_stroke(self) -> float:
        """Ram travel that transforms the whole height plus a margin (m); 10 % of the height
        without a transformation."""
        L = self.mesh.height
        mx = self.maxwell
        if mx.lam_L is None or mx.lam_H is None:
            return 0.1 * L
        return L * (1.0 - mx.lam_H) + 0.05 * L * (mx.lam_L - mx.lam_H)

    # -- construction ------------------------------------------------------------------------
    @staticmethod
    def _build_mesh(g: Any) -> PlaneMesh:
        ny = int(g.elements)
        if g.kind == "cell":
            width = float(g.width)
        elif g.kind == "die":
            width = 0.5 * float(g.diameter)
        else:
            return read_gmsh(g.mesh, axisymmetric=g.diameter is not None)
        nx = int(g.lateral_elements) if g.lateral_elements else max(1, round(ny * width / g.height))
        return structured_mesh(width, float(g.height), nx, ny, axisymmetric=g.kind == "die")

    def _nonconvexity_raw(self, stored: Any) -> float:
        lam = np.linspace(max(stored.domain[0], 0.5), min(stored.domain[1], 1.0), 2001)
        with np.errstate(all="ignore"):
            d2 = np.asarray(stored.d2phi(lam), dtype=float)
        d2 = d2[np.isfinite(d2)]
        return max(-float(d2.min()), 0.0) if d2.size else 0.0

    def _nonconvexity(self, stored: Any) -> float:
        lo, hi = stored.domain
        m = self.maxwell
        if m.lam_L is not None and m.lam_H is not None:
            jump = m.lam_L - m.lam_H
            a, b = max(lo, m.lam_H - 0.25 * jump), min(hi, m.lam_L + 0.25 * jump)
        else:
            a, b = max(lo, 0.5), min(hi, 1.0)
        lam = np.linspace(a, b, 2001)
        with np.errstate(all="ignore"):
            d2 = np.asarray(stored.d2phi(lam), dtype=float)
        d2 = d2[np.isfinite(d2)]
        neg = max(-float(d2.min()), 0.0) if d2.size else 0.0
        if neg > 0:
            return neg
        with np.errstate(all="ignore"):
            k1 = float(np.asarray(stored.d2phi(np.array(min(max(1.0, lo), hi)))))
        return max(k1, 1e-12)

    def _setup_dofs(self) -> None:
        m = self.mesh
        n = m.n_nodes
        self.n = n
        self.ndof = 3 * n
        c = m.cells
        self.edofs: IntArray = np.hstack([c, c + n, c + 2 * n])
        ne, nd = self.edofs.shape
        rows = np.repeat(self.edofs, nd, axis=1).ravel()
        cols = np.tile(self.edofs, (1, nd)).ravel()
        keys = rows.astype(np.int64) * self.ndof + cols
        ukeys, inv = np.unique(keys, return_inverse=True)
        self._scatter: IntArray = inv.astype(np.int64)
        self.nnz = len(ukeys)
        r_u, c_u = ukeys // self.ndof, ukeys % self.ndof
        self._entry_row, self._entry_col = r_u, c_u
        self._indptr = np.searchsorted(r_u, np.arange(self.ndof + 1)).astype(np.int32)
        self._indices = c_u.astype(np.int32)
        diag = np.flatnonzero(r_u == c_u)
        self._diag = np.empty(self.ndof, np.int64)
        self._diag[r_u[diag]] = diag
        # lumped nodal weights, θ blocks (constant)
        geo = self.geo
        self.node_weight = np.bincount(c.ravel(), weights=np.einsum("eq,qa->ea", geo.w, geo.N).ravel(),
                                       minlength=n)
        kap, H = self.mat.capillarity, self.penalty
        self._Ktt = (kap * np.einsum("eq,eqai,eqbi->eab", geo.w, geo.dN, geo.dN)
                     + H * np.einsum("eq,qa,qb->eab", geo.w, geo.N, geo.N))
        # ram face weights (∫ N dS, ×r axisymmetric)
        xr = m.points[m.ram, 0]
        order = np.argsort(xr)
        ram_sorted = m.ram[order]
        xs = xr[order]
        wts = np.zeros(len(xs))
        L = np.diff(xs)
        if self.axisymmetric:
            wts[:-1] += L * (2 * xs[:-1] + xs[1:]) / 6
            wts[1:] += L * (xs[:-1] + 2 * xs[1:]) / 6
        else:
            wts[:-1] += L / 2
            wts[1:] += L / 2
        self.ram_nodes, self.ram_weights = ram_sorted, wts
        self.area = float(wts.sum())
        # walls: normal must be ±x
        wn = m.wall_normals
        if np.any(np.abs(np.abs(wn[:, 0]) - 1) > 1e-6):
            raise ValueError("the 2D models need vertical walls (wall normals ±x)")
        sc = self.scene.walls
        fixed = [m.walls, m.axis, n + m.bottom]  # normal constraints
        if sc.bottom == "stick":
            fixed.append(m.bottom)
        if sc.ram == "stick":
            fixed.append(m.ram)
        self._base_fixed = np.unique(np.concatenate(fixed)).astype(np.int64)
        self.wall_nodes = m.walls
        self.wall_nx = wn[:, 0]
        # CSR segments of wall x rows and y rows (identical column sets)
        ip = self._indptr.astype(np.int64)
        xr_rows, yr_rows = self.wall_nodes, self.wall_nodes + n
        lens = ip[xr_rows + 1] - ip[xr_rows]
        self._wall_seg_x = np.concatenate([np.arange(ip[r], ip[r + 1]) for r in xr_rows]) if len(
            xr_rows) else np.zeros(0, np.int64)
        self._wall_seg_y = np.concatenate([np.arange(ip[r], ip[r + 1]) for r in yr_rows]) if len(
            yr_rows) else np.zeros(0, np.int64)
        self._wall_seg_owner = np.repeat(np.arange(len(xr_rows)), lens)
        self._fixed_cache: dict[str, tuple[IntArray, NDArray[np.bool_], NDArray[np.bool_]]] = {}
        Bt = np.ascontiguousarray(geo.B.transpose(0, 1, 3, 2))
        self._Bt = Bt  # (ne, nq, 2nn, nF)
        self._Bflat = np.ascontiguousarray(geo.B.reshape(geo.B.shape[0], -1, geo.B.shape[-1]))
        self.force_scale = self.p_scale * float(self.node_weight.mean()) / m.h_vertical
        self.theta_scale = self.p_scale * float(self.node_weight.mean())

    def _constraints(self, kind: str) -> tuple[IntArray, NDArray[np.bool_], NDArray[np.bool_]]:
        """Fixed dofs, the free-dof mask and the CSR-entry mask of fixed rows/columns."""
        if kind not in self._fixed_cache:
            fixed = self._base_fixed
            if kind == "displacement":
                fixed = np.unique(np.concatenate([fixed, self.n + self.ram_nodes]))
            is_fixed = np.zeros(self.ndof, bool)
            is_fixed[fixed] = True
            entry = is_fixed[self._entry_row] | is_fixed[self._entry_col]
            self._fixed_cache[kind] = (fixed, ~is_fixed, entry)
        return self._fixed_cache[kind]

    # -- protocol ----------------------------------------------------------------------------
    def initial_state(self) -> State:
        """Relaxed (``λ = 1``) or Maxwell (L at ``λ_L``, an H layer of ``initial.seed`` at the
        ram, in uniaxial strain) state at ``t = 0``."""
        n = self.n
        u = np.zeros((n, 2))
        init = self.scene.initial
        y = self.mesh.points[:, 1]
        H = self.mesh.height
        if init.state == "maxwell":
            mx = self.maxwell
            if mx.lam_L is None or mx.lam_H is None:
                raise ValueError("initial.state = 'maxwell' needs a nonconvex energy (this one has "
                                 "no transformation)")
            y_seed = H - init.seed
            # λ(Y) = λ_L + (λ_H − λ_L) ½(1 + tanh((Y − y_seed)/w)), w = interface_width/2;
            # u_y(y) = ∫_0^y (λ − 1) dY in closed form (log cosh)
            w = 0.5 * self.interface_width
            jump = mx.lam_H - mx.lam_L

            def lc(z: FloatArray) -> FloatArray:
                az = np.abs(z)
                return az + np.log1p(np.exp(-2 * az)) - np.log(2.0)

            u[:, 1] = ((mx.lam_L - 1) * y + 0.5 * jump * (y + w * (lc((y - y_seed) / w)
                                                                   - lc(-y_seed / w))))
        Fq = self.geo.deformation_gradient(self._element_u(u))
        from .forms import jacobian

        J = jacobian(Fq)[0]
        theta = self._theta_equilibrium(J)
        d = float(-u[self.ram_nodes, 1] @ self.ram_weights / self.area)
        state: State = {"t": 0.0, "dt": 0.0, "u": u, "theta": theta, "J": J,
                        "u_rate": np.zeros((n, 2)), "theta_rate": np.zeros(n), "d": d,
                        "ram_displacement": d, "ram_pressure": 0.0, "bottom_pressure": 0.0,
                        "viscous_dissipation": 0.0, "ram_work": 0.0, "friction_dissipation": 0.0, "plate_friction_work": 0.0,
                        "wall_friction_work": 0.0, "resistance_dissipation": 0.0, "iterations": 0}
        if self.mat.p_f > 0:
            state["J_s"] = J + (self.mat.resistance_stretch if init.state == "maxwell" else 0.0)
        if self.c_plate > 0 or self.mu_wall > 0:
            state["u_w"] = u.copy()  # friction anchors: nothing mobilised at t = 0
        if init.state == "maxwell":
            r, _, aux = self._assemble(u, theta, J, u, 1.0, False, 1.0, None, state.get("J_s"))
            p = self._pressures(r, "displacement", None)
            state["ram_pressure"], state["bottom_pressure"] = p
        state["stored_energy0"] = self._stored_energy(state)
        return state

    def history_point(self, state: State, dt: float) -> tuple[FloatArray, float]:
        """``(J*, Δt*)`` such that the scheme's rate is ``J_t ≈ (J − J*)/Δt*``.

        Backward Euler: ``J* = J_n``, ``Δt* = Δt``. Variable-step BDF2 with ``ω = Δt/Δt_n``:
        ``Δt* = Δt (1+ω)/(1+2ω)``, ``J* = [(1+ω)² J_n − ω² J_{n−1}]/(1+2ω)`` (as the column,
        :meth:`phasefront.column.ColumnModel.history_point`); the first step is backward Euler.
        """
        if self.order == 1 or state.get("dt", 0.0) <= 0.0 or "J_prev" not in state:
            return state["J"], dt
        w = dt / state["dt"]
        a, b = (1 + w) ** 2 / (1 + 2 * w), w * w / (1 + 2 * w)
        return a * state["J"] - b * state["J_prev"], dt * (1 + w) / (1 + 2 * w)

    def _predictor(self, state: State, dt: float, kind: str, control: Control) -> FloatArray:
        """Previous velocity, then an affine correction meeting the ram displacement and BCs."""
        u = state["u"] + dt * state["u_rate"]
        H = self.mesh.height
        y = self.mesh.points[:, 1]
        if kind == "displacement":
            target = -float(control.value)
            mismatch = target - u[self.ram_nodes, 1]
            u[:, 1] += float(mismatch.mean()) * y / H
            u[self.ram_nodes, 1] = target
        u[self.mesh.bottom, 1] = 0.0
        u[self.mesh.walls, 0] = 0.0
        u[self.mesh.axis, 0] = 0.0
        if self.scene.walls.bottom == "stick":
            u[self.mesh.bottom, 0] = 0.0
        if self.scene.walls.ram == "stick":
            u[self.ram_nodes, 0] = 0.0
        return u

    def _resistance_lower(self, J_n: FloatArray) -> FloatArray | float:
        """``b = −χ(J_n)``: the resistance also opposes expansion inside (λ_H, λ_L) (see
        :mod:`phasefront.column.local`); 0 without a resistance or a transformation."""
        mx = self.maxwell
        if self.mat.p_f <= 0 or mx.lam_L is None or mx.lam_H is None:
            return 0.0
        from ..column.local import rearrangement_window

        return -rearrangement_window(J_n, mx.lam_H, mx.lam_L)

    def _sync_factors(self, state: State) -> None:
        """Make the loaded factorisation a function of ``state`` alone.

        Modified Newton reuses factors across steps, so the iterates depend on which factors
        are loaded. A state without a record (the initial one) starts from none; a state with
        one gets exactly the factors it recorded — rebuilt from the recorded inputs when the
        loaded ones differ (after a resume, or after a failed attempt refactorised). This costs
        one refactorisation per such retry and makes runs and resumed runs identical.
        """
        rec_id = state.get("factor_id")
        if rec_id is None:
            self._factored, self._stale, self._factor_id = None, False, -1
            return
        rec_id = int(rec_id)
        self._stale = bool(state["factor_stale"])
        if self._factored is not None and self._factor_id == rec_id:
            return
        kind = str(state["factor_kind"])
        fixed, _, entry_mask = self._constraints(kind)
        tan = self._assemble(state["factor_u"], state["factor_theta"], state["factor_J_star"],
                             state["factor_u_n"], float(state["factor_dt"]), True,
                             float(state["factor_eps_v"]),
                             float(state["factor_p_ram"]) if state["factor_has_p_ram"] else None,
                             state.get("factor_J_s"), float(state["factor_dt_eff"]),
                             lower=state.get("factor_lower", 0.0))
        self._factorize(tan[1], fixed, entry_mask, kind)
        self._factor_id = rec_id
        self._next_factor_id = max(self._next_factor_id, rec_id + 1)
        # ... and the record itself, so a step that only reuses these factors records them too
        self._factor_record = {k[len("factor_"):]: v for k, v in state.items()
                               if k.startswith("factor_") and k not in ("factor_id", "factor_stale")}

    def _factor_keys(self) -> dict[str, Any]:
        """State entries recording the loaded factorisation (for :meth:`_sync_factors`)."""
        rec = self._factor_record
        if rec is None or self._factored is None:
            return {}
        out = {f"factor_{k}": v for k, v in rec.items() if v is not None}
        out["factor_id"] = float(self._factor_id)
        out["factor_stale"] = float(self._stale)
        return out

    def _factorize(self, data: FloatArray, fixed: IntArray, entry_mask: NDArray[np.bool_],
                   kind: str) -> None:
        data = data.copy()
        data[entry_mask] = 0.0
        data[self._diag[fixed]] = 1.0
        K = sp.csr_matrix((data, self._indices, self._indptr), shape=(self.ndof, self.ndof))
        t0 = time.perf_counter()
        self.solver.factorize(K)
        self.profile.factor_time += time.perf_counter() - t0
        self.profile.factorisations += 1
        self._factored = kind
        self._factor_id = self._next_factor_id
        self._next_factor_id += 1

    def _solve(self, r: FloatArray, fixed: IntArray) -> FloatArray:
        rhs = -r
        rhs[fixed] = 0.0
        t0 = time.perf_counter()
        dx = self.solver.solve(rhs)
        self.profile.solve += time.perf_counter() - t0
        self.profile.solves += 1
        return dx

    def step(self, state: State, t: float, dt: float, control: Control) -> StepOutcome:
        """One implicit step to ``t = state["t"] + dt`` (see module docstring).

        Modified Newton: each iteration solves with the current factors; a reused
        factorisation must reduce the scaled residual norm by :attr:`contraction` with the full
        step, otherwise the tangent at the current iterate is assembled and factorised and the
        iteration repeated with a backtracking line search (``‖r(x + α dx)‖ < (1 − 10⁻⁴α)‖r‖``).
        After one such failure the rest of the step is full Newton (no further reuse attempts,
        each of which costs an assembly and a solve); the next step tries reuse again.
        """
        if dt <= 0:
            raise ValueError(f"dt must be > 0, got {dt}")
        kind = control.kind
        if kind not in ("displacement", "pressure"):
            raise ValueError(f"control.kind must be displacement or pressure, got {kind!r}")
        fixed, free, entry_mask = self._constraints(kind)
        self._sync_factors(state)
        u_n, th_n = state["u"], state["theta"]
        J_star, dt_eff = self.history_point(state, dt)
        J_s = state.get("J_s")
        num = self.scene.numerics
        # rate-independent: sgn_ε(u̇) with ε = s/Δt is sgn(Δu/s), s = friction_slip × H
        eps_v = self.slip / dt
        p_ram = float(control.value) if kind == "pressure" else None
        u = self._predictor(state, dt, kind, control)
        theta = th_n + dt * state["theta_rate"] if "theta_rate" in state else th_n.copy()
        max_it = int(num.max_newton)
        tol = float(num.newton_tol)

        # Friction slips are measured from the anchors u_w (elastic regularisation, as in the
        # column): full friction once a point has slid by a few s, at any step size.
        u_anchor = state.get("u_w", u_n)
        lower = self._resistance_lower(state["J"])

        def assemble(uu: FloatArray, tt: FloatArray, tangent: bool) -> Any:
            return self._assemble(uu, tt, J_star, u_anchor, dt, tangent, eps_v, p_ram, J_s,
                                  dt_eff, u_old=u_n, lower=lower)

        res = assemble(u, theta, False)
        if res is None:
            return StepOutcome(None, False, 0, "domain")
        r, _, aux = res
        norm = self._norm(r, free)
        it = 0
        converged = norm <= tol
        fresh = False
        reuse = True
        pending: Any = None  # the tangent at u, θ if the accepted trial already assembled it
        prev_norm = np.inf
        while not converged and it < max_it:
            it += 1
            if self._factored != kind or self._stale:
                tan = pending if pending is not None else assemble(u, theta, True)
                pending = None
                if tan is None:
                    return StepOutcome(None, False, it, "domain", norm)
                try:
                    self._factorize(tan[1], fixed, entry_mask, kind)
                    self._factor_record = {
                        "u": u.copy(), "theta": theta.copy(), "J_star": J_star, "u_n": u_anchor,
                        "dt": float(dt), "eps_v": float(eps_v), "dt_eff": float(dt_eff),
                        "p_ram": 0.0 if p_ram is None else float(p_ram),
                        "has_p_ram": 0.0 if p_ram is None else 1.0, "J_s": J_s, "kind": kind,
                        "lower": lower}
                except Exception:  # singular or solver failure: cut the step
                    self._factored = None
                    self.profile.newton_failures.append((t, "singular"))
                    return StepOutcome(None, False, it, "newton", norm)
                fresh, self._stale = True, False
            dx = self._solve(r, fixed)
            if not np.all(np.isfinite(dx)):
                self._factored = None
                return StepOutcome(None, False, it, "nan", norm)
            du = np.column_stack([dx[: self.n], dx[self.n: 2 * self.n]])
            dth = dx[2 * self.n:]
            trial: Any = None
            if not fresh:  # reused factors: accept only a clear contraction
                trial = assemble(u + du, theta + dth, False)
                nt = self._norm(trial[0], free) if trial is not None else np.inf
                if nt <= self.contraction * norm or nt <= tol:
                    u, theta = u + du, theta + dth
                else:
                    self._stale = True
                    self.profile.reuses_rejected += 1
                    reuse = False  # not again in this step: the chord is not contracting here
                    continue
            else:
                # Without reuse the next iteration factorises the tangent at the accepted point:
                # assemble it with the full step's residual (one assembly instead of two),
                # unless the iteration is expected to converge (the last contraction again).
                ratio = min(1.0, norm / prev_norm) if np.isfinite(prev_norm) else 1.0
                want = not reuse and norm * ratio > tol
                alpha, accepted = 1.0, False
                for _ls in range(12):
                    ut, tht = u + alpha * du, theta + alpha * dth
                    trial = assemble(ut, tht, want and alpha == 1.0)
                    if trial is not None:
                        nt = self._norm(trial[0], free)
                        if nt < (1 - 1e-4 * alpha) * norm or nt <= tol:
                            accepted = True
                            break
                    alpha *= 0.5
                if not accepted:
                    self._stale = True
                    self.profile.newton_failures.append((t, "line_search"))
                    return StepOutcome(None, False, it, "line_search", norm)
                u, theta = ut, tht
                fresh = False  # the next iteration reuses these factors, unless reuse failed
                self._stale = not reuse
            pending = trial if len(trial[1]) else None
            r, _, aux = trial
            prev_norm, norm = norm, nt
            converged = norm <= tol
        if not converged:
            self._stale = True
            self.profile.newton_failures.append((t, "newton"))
            return StepOutcome(None, False, it, "newton", norm)
        self._stale = False  # the last factors are the newest tangent: the next step may reuse
        new = self._new_state(state, t, dt, u, theta, r, aux, kind, control, J_star, dt_eff,
                              lower)
        new.update(self._factor_keys())
        new["iterations"] = it
        return StepOutcome(new, True, it, "", norm)

    def error_estimate(self, new: State, old: State, older: State | None) -> float:
        """Local time error of the step in ``J`` over the quadrature points
        (``numerics.error_norm``: max or the area-weighted rms), Milne's device as in the
        column (:mod:`phasefront.stepping.time_error`): backward Euler from the last two
        states, BDF2 from the last three. 0 for the first step."""
        return step_error(new, old, older, "J", self.order, self.scene.numerics.error_norm,
                          self.geo.w)

    def _stored_energy(self, state: State) -> float:
        """``∫ [φ_s(J) − aξ(J − 1) + W_s + κ/2 |∇θ|² + H_θ/2 (θ − J)²] dV`` per unit reference
        cross-section (J/m²)."""
        geo = self.geo
        Fq = geo.deformation_gradient(self._element_u(state["u"]))
        th = state["theta"][self.mesh.cells]
        tq = np.einsum("qa,ea->eq", geo.N, th)
        resp = point_response(self._stored_only(), Fq, tq, state["J"], 1.0, self.xi_shift,
                              want_tangent=False)
        grad = np.einsum("eqai,ea->eqi", geo.dN, th)
        total = (geo.w * (resp.energy + 0.5 * self.mat.capillarity * (grad**2).sum(-1))).sum()
        return float(total) / self.area

    def diagnostics(self, state: State) -> dict[str, float]:
        """History row (columns of :data:`phasefront.result.HISTORY_COLUMNS`): ram displacement
        (m), pressures (Pa), front position (m, width-averaged current depth below the ram) and
        its reference depth, α, the number of H domains (connected H elements), and the energy
        budget per unit reference cross-section (J/m²): ``energy_residual = ram_work −
        (stored − stored₀) − dissipation`` (viscous + wall/plate friction + resistance)."""
        J = state["J"]
        geo = self.geo
        thr = self.maxwell.threshold
        vol = float(geo.w.sum())
        if thr is not None:
            hq = J < thr
            alpha = float((geo.w * hq).sum() / vol)
            depths, ref = self._fronts(state)
            front, front_ref = float(np.mean(depths)), float(np.mean(ref))
            domains = float(self._h_domains(hq.mean(1) > 0.5))
        else:
            alpha = front = front_ref = domains = 0.0
        stored = self._stored_energy(state)
        wall = float(state["wall_friction_work"] + state["plate_friction_work"])
        resist = float(state.get("resistance_dissipation", 0.0))
        visc = float(state["viscous_dissipation"])
        residual = (float(state["ram_work"]) - (stored - float(state.get("stored_energy0", stored)))
                    - visc - wall - resist)
        d = float(state["d"])
        current = float((geo.w * J).sum())
        return {
            "ram_displacement": d,
            "ram_pressure": float(state["ram_pressure"]),
            "bottom_pressure": float(state["bottom_pressure"]),
            "front_position": front,
            "front_reference": front_ref,
            "alpha": alpha,
            "h_domains": domains,
            "stored_energy": stored,
            "ram_work": float(state["ram_work"]),
            "viscous_dissipation": visc,
            "wall_dissipation": wall,
            "resistance_dissipation": resist,
            "energy_residual": residual,
            "mass_error": abs(current - self.area * (self.mesh.height - d)) / vol,
            "lam_min": float(J.min()),
            "lam_max": float(J.max()),
            "friction_dissipation": float(state["friction_dissipation"]),
            "wall_friction_work": float(state["wall_friction_work"]),
            "plate_friction_work": float(state["plate_friction_work"]),
            "mean_stretch": current / vol,
            "newton_iterations": float(state.get("iterations", 0)),
        }

    def frame(self, state: State) -> Frame:
        """Nodal fields (reference coordinates): displacement, stretch J, density ρ0/J,
        pressure (mean Cauchy pressure −tr σ/3 axisymmetric, −(σ_xx + σ_yy)/2 plane), phase, θ;
        in the die also ``stress_radial`` σ_rr and ``stress_axial`` σ_zz (Pa, tension > 0)."""
        geo = self.geo
        Fq = geo.deformation_gradient(self._element_u(state["u"]))
        tq = np.einsum("qa,ea->eq", geo.N, state["theta"][self.mesh.cells])
        resp = point_response(self._stored_only(), Fq, tq, state["J"], 1.0, self.xi_shift,
                              want_tangent=False)
        P, J = resp.P, resp.J
        sxx = (P[..., 0] * Fq[..., 0] + P[..., 1] * Fq[..., 1]) / J
        syy = (P[..., 2] * Fq[..., 2] + P[..., 3] * Fq[..., 3]) / J
        if self.axisymmetric:
            stt = P[..., 4] * Fq[..., 4] / J
            pq = -(sxx + syy + stt) / 3
        else:
            pq = -(sxx + syy) / 2
        Jn = self._project(J)
        thr = self.maxwell.threshold
        pd: dict[str, np.ndarray] = {
            "displacement": state["u"].copy(), "stretch": Jn,
            "density": self.scene.material.density / Jn, "pressure": self._project(pq),
            "phase": (Jn < thr).astype(float) if thr is not None else np.zeros(self.n),
            "theta": state["theta"].copy(),
        }
        if self.axisymmetric:
            pd["stress_radial"] = self._project(sxx)
            pd["stress_axial"] = self._project(syy)
        return Frame(self.mesh.points.copy(), [(self.mesh.cell_type, self.mesh.cells.copy())], pd)

    # -- helpers -----------------------------------------------------------------------------
    def front_depths(self, state: State) -> FloatArray:
        """Current depth of the front below the ram along each vertical line, m (0 where the
        ram face is not H)."""
        thr = self.maxwell.threshold
        if thr is None:
            return np.zeros(1)
        return front_depths(self.mesh, state["u"], state["theta"], thr)

    def _fronts(self, state: State) -> tuple[FloatArray, FloatArray]:
        """Current and reference front depths along the vertical lines, m."""
        thr = self.maxwell.threshold
        assert thr is not None
        return front_positions(self.mesh, state["u"], state["theta"], thr)

    def _h_domains(self, h_elements: NDArray[np.bool_]) -> int:
        """Number of connected regions of H elements (elements sharing a node are connected)."""
        if not np.any(h_elements):
            return 0
        from scipy.sparse.csgraph import connected_components

        if not hasattr(self, "_elem_graph"):
            ne = self.mesh.cells.shape[0]
            inc = sp.csr_matrix((np.ones(self.mesh.cells.size), (np.repeat(
                np.arange(ne), self.mesh.cells.shape[1]), self.mesh.cells.ravel())),
                shape=(ne, self.n))
            self._elem_graph = (inc @ inc.T).tocsr()
        sel = np.flatnonzero(h_elements)
        return int(connected_components(self._elem_graph[sel][:, sel], directed=False)[0])

    def _theta_equilibrium(self, J: FloatArray) -> FloatArray:
        """θ solving ``−κΔθ + H_θ(θ − J) = 0`` (natural BCs) for a given ``J`` field."""
        import scipy.sparse.linalg as spla

        c, n, geo = self.mesh.cells, self.n, self.geo
        nn = c.shape[1]
        rows = np.repeat(c, nn, axis=1).ravel()
        cols = np.tile(c, (1, nn)).ravel()
        K = sp.csr_matrix((self._Ktt.ravel(), (rows, cols)), shape=(n, n))
        b = self.penalty * np.bincount(c.ravel(), weights=np.einsum("eq,qa->ea", geo.w * J,
                                                                   geo.N).ravel(), minlength=n)
        return np.asarray(spla.spsolve(K.tocsc(), b))

    def _stored_only(self) -> Material2D:
        m = self.mat
        return Material2D(m.stored, 0.0, 0.0, m.capillarity, m.shear_modulus, m.penalty,
                          m.resistance_stretch, m.axisymmetric)

    def _element_u(self, u: FloatArray) -> FloatArray:
        c = self.mesh.cells
        return np.hstack([u[c, 0], u[c, 1]])

    def _project(self, q: FloatArray) -> FloatArray:
        """Lumped L² projection of a quadrature field to the nodes."""
        geo = self.geo
        num = np.bincount(self.mesh.cells.ravel(),
                          weights=np.einsum("eq,qa,eq->ea", geo.w, geo.N, q).ravel(), minlength=self.n)
        return num / self.node_weight

    def _norm(self, r: FloatArray, free: NDArray[np.bool_]) -> float:
        n = self.n
        ru = np.abs(r[: 2 * n][free[: 2 * n]])
        rt = np.abs(r[2 * n:][free[2 * n:]])
        a = float(ru.max()) / self.force_scale if ru.size else 0.0
        b = float(rt.max()) / self.theta_scale if rt.size else 0.0
        return max(a, b)

    def _pressures(self, r: FloatArray, kind: str, p_ram: float | None) -> tuple[float, float]:
        n = self.n
        bottom = self.mesh.bottom
        xb = self.mesh.points[bottom, 0]
        p_bot = float(r[n + bottom].sum()) / self.area if len(xb) else 0.0
        if kind == "pressure" and p_ram is not None:
            return p_ram, p_bot
        p_top = -float(r[n + self.ram_nodes].sum()) / self.area
        return p_top, p_bot

    def _assemble(self, u: FloatArray, theta: FloatArray, J_n: FloatArray, u_n: FloatArray,
                  dt: float, tangent: bool, eps_v: float = 1.0, p_ram: float | None = None,
                  J_s: FloatArray | None = None, dt_visc: float | None = None,
                  u_old: FloatArray | None = None, lower: FloatArray | float = 0.0) -> tuple[FloatArray, FloatArray, dict[str, Any]] | None:
        """Residual (and CSR data of the tangent) at ``(u, θ)``; ``None`` outside the domain.

        ``J_n`` and ``dt_visc`` (default ``dt``) define the viscous rate ``(J − J_n)/dt_visc``
        (``J*``, ``Δt*`` of :meth:`history_point`); ``u_n``, ``dt`` the friction slip rate.
        Element matrices are batched matrix products over the quadrature points
        (``K_uu = Σ_q Bᵀ (w A) B`` as one ``(2nn × nq nF) @ (nq nF × 2nn)`` product).
        """
        t0 = time.perf_counter()
        geo, mat, mesh = self.geo, self.mat, self.mesh
        c = mesh.cells
        nn = c.shape[1]
        ne, nq = geo.w.shape
        nF = geo.nF
        if self.assembly == "fused":
            F, J = fused.deformation(geo.B, c, u)
        else:
            F = geo.deformation_gradient(self._element_u(u))
            J = (F[..., 0] * F[..., 3] - F[..., 1] * F[..., 2]) * (F[..., 4] if geo.axisymmetric
                                                                   else 1.0)
        lo, hi = self._domain
        if not (np.all(J > lo) and np.all(J < hi)):
            return None
        the = theta[c]
        tq = the @ geo.N.T
        if self.assembly == "fused":
            return self._assemble_fused(u, F, J, the, tq, J_n, u_n, dt, tangent, eps_v, p_ram,
                                        J_s, dt_visc, u_old, lower, t0)
        resp = point_response(mat, F, tq, J_n, dt if dt_visc is None else dt_visc, self.xi_shift,
                              want_tangent=tangent, J_s=J_s, lower=lower, want_energy=False)
        if not np.all(np.isfinite(resp.s)):
            return None
        w = geo.w
        H = self.penalty
        Bt = self._Bt  # (ne, nq, 2nn, nF)
        wP = w[..., None] * resp.P
        r_u = np.einsum("eqak,eqk->ea", Bt, wP)
        r_t = np.einsum("eab,eb->ea", self._Ktt, the) - H * ((w * J) @ geo.N)
        aux: dict[str, Any] = {"J": resp.J}
        if tangent:
            wA = w[..., None, None] * resp.A
            BA = np.matmul(Bt, wA).transpose(0, 2, 1, 3).reshape(ne, 2 * nn, nq * nF)
            Kuu = BA @ self._Bflat
            v = np.matmul(Bt, (w[..., None] * resp.cof)[..., None])[..., 0]  # (ne, nq, 2nn)
            Kut = -H * (v.transpose(0, 2, 1) @ geo.N)
        if self.c_plate > 0:
            cp = self.c_plate
            vq = np.einsum("qa,eac->eqc", geo.N, (u - u_n)[c]) / dt
            g, dg = vector_sgn(vq, eps_v)
            P, A = resp.P, resp.A
            tau = -(P[..., 2] * F[..., 2] + P[..., 3] * F[..., 3])
            coef = w * cp * tau
            r_u[:, :nn] += (coef * g[..., 0]) @ geo.N
            r_u[:, nn:] += (coef * g[..., 1]) @ geo.N
            v_true = vq if u_old is None else np.einsum("qa,eac->eqc", geo.N, (u - u_old)[c]) / dt
            aux["plate_power"] = (coef[..., None] * g * v_true).sum()
            if tangent:
                dtau = -(A[..., 2, :] * F[..., 2, None] + A[..., 3, :] * F[..., 3, None])
                dtau[..., 2] -= P[..., 2]
                dtau[..., 3] -= P[..., 3]
                dtau_du = np.einsum("eqbl,eql->eqb", Bt, dtau)  # (ne, nq, 2nn)
                dtau_dth = H * (resp.cof[..., 2] * F[..., 2] + resp.cof[..., 3] * F[..., 3])
                NT = geo.N.T[None]  # (1, nn, nq)
                for ci in range(2):
                    sl = slice(ci * nn, (ci + 1) * nn)
                    wg = (w * cp * g[..., ci])[:, None, :]
                    Kuu[:, sl, :] += (NT * wg) @ dtau_du
                    Kut[:, sl, :] += (NT * (wg * dtau_dth[:, None, :])) @ geo.N
                    for di in range(2):
                        Kuu[:, sl, di * nn:(di + 1) * nn] += (
                            NT * (coef * dg[..., ci, di] / dt)[:, None, :]) @ geo.N
        re = np.hstack([r_u, r_t])
        r = np.bincount(self.edofs.ravel(), weights=re.ravel(), minlength=self.ndof)
        data = np.zeros(0)
        if tangent:
            nd = 3 * nn
            Ke = np.empty((ne, nd, nd))
            Ke[:, : 2 * nn, : 2 * nn] = Kuu
            Ke[:, : 2 * nn, 2 * nn:] = Kut
            Ke[:, 2 * nn:, : 2 * nn] = -H * (geo.N.T @ v)  # K_θu = K_uθᵀ without plate terms
            Ke[:, 2 * nn:, 2 * nn:] = self._Ktt
            data = np.bincount(self._scatter, weights=Ke.ravel(), minlength=self.nnz)
        return self._finish_assembly(r, data, aux, u, u_n, dt, tangent, eps_v, p_ram, u_old, t0)

    def _assemble_fused(self, u: FloatArray, F: FloatArray, J: FloatArray, the: FloatArray,
                        tq: FloatArray, J_n: FloatArray, u_n: FloatArray, dt: float,
                        tangent: bool, eps_v: float, p_ram: float | None,
                        J_s: FloatArray | None, dt_visc: float | None, u_old: FloatArray | None,
                        lower: FloatArray | float, t0: float
                        ) -> tuple[FloatArray, FloatArray, dict[str, Any]] | None:
        """:meth:`_assemble` with the element loop of :mod:`.fused` (same arguments)."""
        geo, mat = self.geo, self.mat
        s, k, _ = volumetric_response(mat, J, tq, J_n, dt if dt_visc is None else dt_visc,
                                      self.xi_shift, J_s, lower, want_energy=False)
        if not np.all(np.isfinite(s)):
            return None
        aux: dict[str, Any] = {"J": J}
        if self.c_plate > 0:  # nodal slip rates of the plate friction (from its anchors, true)
            du_a = (u - u_n) / dt
            du_t = du_a if u_old is None else (u - u_old) / dt
        else:
            du_a = du_t = u  # unused without plates
        re, data, power = fused.element_system(
            geo.B, geo.N, geo.w, F, s, k, J, mat.shear_modulus, mat.isochoric[0], self.penalty,
            self._Ktt, the, self.c_plate, self.mesh.cells, du_a, du_t, eps_v, dt, tangent,
            self._scatter, self.nnz)
        if self.c_plate > 0:
            aux["plate_power"] = power
        r = np.bincount(self.edofs.ravel(), weights=re.ravel(), minlength=self.ndof)
        return self._finish_assembly(r, data, aux, u, u_n, dt, tangent, eps_v, p_ram, u_old, t0)

    def _finish_assembly(self, r: FloatArray, data: FloatArray, aux: dict[str, Any],
                         u: FloatArray, u_n: FloatArray, dt: float, tangent: bool, eps_v: float,
                         p_ram: float | None, u_old: FloatArray | None, t0: float
                         ) -> tuple[FloatArray, FloatArray, dict[str, Any]]:
        """The nodal terms of :meth:`_assemble`: the ram's dead load and the wall friction."""
        if p_ram is not None:
            r[self.n + self.ram_nodes] += p_ram * self.ram_weights
        if self.mu_wall > 0 and len(self.wall_nodes):
            n = self.n
            wn, nx = self.wall_nodes, self.wall_nx
            N = -nx * r[wn]
            vy = (u[wn, 1] - u_n[wn, 1]) / dt
            gy = sgn(vy, eps_v)
            r[n + wn] += self.mu_wall * N * gy
            vy_true = vy if u_old is None else (u[wn, 1] - u_old[wn, 1]) / dt
            aux["wall_power"] = float((self.mu_wall * N * gy * vy_true).sum())
            if tangent:
                coeff = self.mu_wall * gy * (-nx)
                data[self._wall_seg_y] += coeff[self._wall_seg_owner] * data[self._wall_seg_x]
                data[self._diag[n + wn]] += self.mu_wall * N * dsgn(vy, eps_v) / dt
        self.profile.assembly += time.perf_counter() - t0
        self.profile.assemblies += 1
        return r, data, aux

    def _new_state(self, old: State, t: float, dt: float, u: FloatArray, theta: FloatArray,
                   r: FloatArray, aux: dict[str, Any], kind: str, control: Control,
                   J_star: FloatArray | None = None, dt_eff: float | None = None,
                   lower: FloatArray | float = 0.0) -> State:
        geo = self.geo
        J = aux["J"]
        J_n = old["J"]
        J_star = J_n if J_star is None else J_star
        dt_eff = dt if dt_eff is None else dt_eff
        if kind == "displacement":
            d = float(control.value)
        else:
            d = float(-u[self.ram_nodes, 1] @ self.ram_weights / self.area)
        p_top, p_bot = self._pressures(r, kind, float(control.value) if kind == "pressure" else None)
        dJ = J - J_n
        visc = float((geo.w * self.mat.viscosity * (J - J_star) / dt_eff * dJ).sum()) / self.area
        fric = 0.0
        extra: dict[str, Any] = {}
        if self.mat.p_f > 0 and old.get("J_s") is not None:
            wres = self.mat.resistance_stretch
            from ..column.local import clip_between

            g = clip_between((old["J_s"] - J) / wres, lower)[1]  # the step's window
            fric = float((geo.w * self.mat.p_f * g * (-dJ)).sum()) / self.area
            extra["J_s"] = J + wres * g
        if "J_prev" in old:
            extra["J_prev2"] = old["J_prev"]
        if "u_w" in old:  # anchors follow once the slip exceeds 30 s (|g| > 0.9994)
            w_slip = u - old["u_w"]
            norm = np.sqrt((w_slip * w_slip).sum(axis=1))
            cap = 30.0 * self.slip
            scale = np.where(norm > cap, cap / np.maximum(norm, 1e-300), 1.0)
            extra["u_w"] = u - w_slip * scale[:, None]
        plate = float(aux.get("plate_power", 0.0)) * dt / self.area
        wall = float(aux.get("wall_power", 0.0)) * dt / self.area
        work = 0.5 * (p_top + old["ram_pressure"]) * (d - old["d"])
        return {"t": float(t), "dt": float(dt), "u": u, "theta": theta, "J": J, "J_prev": J_n,
                "u_rate": (u - old["u"]) / dt, "theta_rate": (theta - old["theta"]) / dt,
                "d": d, "ram_displacement": d,
                "ram_pressure": p_top, "bottom_pressure": p_bot,
                "viscous_dissipation": old["viscous_dissipation"] + visc,
                "ram_work": old["ram_work"] + work,
                "friction_dissipation": old["friction_dissipation"] + fric + plate + wall,
                "resistance_dissipation": old.get("resistance_dissipation", 0.0) + fric,
                "plate_friction_work": old["plate_friction_work"] + plate,
                "wall_friction_work": old["wall_friction_work"] + wall,
                "stored_energy0": old.get("stored_energy0", 0.0),
                "iterations": 0, **extra}


def build_plane_model(scene: Any, **kwargs: Any) -> PlaneModel:
    """Factory: the 2D model of ``scene`` (``geometry.kind`` cell, die or mesh)."""
    return PlaneModel(scene, **kwargs)

