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

Boundary conditions: bottom ``u_y = 0`` (``stick``: also ``u_x = 0``); ram ``u_y = −d``
(displacement control) or a uniform dead-load traction ``−p e_y`` per reference area (pressure
control), ``stick`` fixing ``u_x``; side / die walls ``u·n = 0`` (walls must be vertical); the
axis ``u_r = 0``. Energies and works in :meth:`PlaneModel.diagnostics` are per unit reference
cross-section (J/m², comparable with the 1D column).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..stepping.model import Control, Frame, State, StepOutcome
from .forms import Material2D, point_response
from .friction import dsgn, sgn, vector_sgn
from .front import front_depths
from .kinematics import ElementGeometry, element_geometry
from .linear_solver import LinearSolver, make_solver
from .mesh import PlaneMesh, read_gmsh, structured_mesh
from .phases import MaxwellData, maxwell_data, uniaxial_energy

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
        ``"auto"``, ``"umfpack"``, ``"splu"`` or ``"splu:<ordering>"``.
    mesh
        Use this mesh instead of the one the scene describes.
    """

    def __init__(self, scene: Any, *, penalty_factor: float = 32.0,
                 linear_solver: str = "auto", mesh: PlaneMesh | None = None) -> None:
        g, mat, walls = scene.geometry, scene.material, scene.walls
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
        self.maxwell: MaxwellData = maxwell_data(
            uniaxial_energy(energy, mat.shear_modulus, self.axisymmetric))
        self.penalty = float(penalty_factor) * self._nonconvexity(stored)
        H = float(g.height)
        v_ram = scene.ram.velocity if scene.ram.velocity is not None else scene.ram.DEFAULT_VELOCITY
        self.v_ref = float(v_ram)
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
        self.solver: LinearSolver = make_solver(linear_solver)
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
        self._setup_dofs()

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
        state: State = {"t": 0.0, "u": u, "theta": theta, "J": J, "u_rate": np.zeros((n, 2)),
                        "ram_displacement": float(-u[self.ram_nodes, 1] @ self.ram_weights / self.area),
                        "ram_pressure": 0.0, "bottom_pressure": 0.0, "viscous_dissipation": 0.0,
                        "ram_work": 0.0, "friction_dissipation": 0.0, "plate_friction_work": 0.0,
                        "wall_friction_work": 0.0, "iterations": 0}
        if self.mat.p_f > 0:
            state["J_s"] = J + (self.mat.resistance_stretch if init.state == "maxwell" else 0.0)
        if init.state == "maxwell":
            r, _, aux = self._assemble(u, theta, J, u, 1.0, False, 1.0, None, state.get("J_s"))
            p = self._pressures(r, "displacement", None)
            state["ram_pressure"], state["bottom_pressure"] = p
        return state

    def step(self, state: State, t: float, dt: float, control: Control) -> StepOutcome:
        """One backward-Euler step to ``t = state["t"] + dt`` (see module docstring)."""
        if dt <= 0:
            raise ValueError(f"dt must be > 0, got {dt}")
        kind = control.kind
        if kind not in ("displacement", "pressure"):
            raise ValueError(f"control.kind must be displacement or pressure, got {kind!r}")
        fixed, free, entry_mask = self._constraints(kind)
        u_n, th_n, J_n = state["u"], state["theta"], state["J"]
        J_s = state.get("J_s")
        speed = abs(control.rate) if control.rate else self.v_ref
        num = self.scene.numerics
        if hasattr(num, "friction_slip"):
            # rate-independent: sgn_ε(u̇) with ε = s/Δt is sgn(Δu/s), s = numerics.friction_slip
            eps_v = float(num.friction_slip) / dt
        else:
            eps_v = float(num.friction_velocity) * max(speed, 1e-300)
        p_ram = float(control.value) if kind == "pressure" else None
        # predictor: previous velocity, then an affine correction to meet the ram displacement
        u = u_n + dt * state["u_rate"]
        theta = th_n.copy()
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
        max_it = int(self.scene.numerics.max_newton)
        tol = float(self.scene.numerics.newton_tol)
        res = self._assemble(u, theta, J_n, u_n, dt, True, eps_v, p_ram, J_s)
        if res is None:
            return StepOutcome(None, False, 0, "domain")
        r, data, aux = res
        norm = self._norm(r, free)
        it = 0
        converged = norm <= tol
        while not converged and it < max_it:
            it += 1
            data = data.copy()
            data[entry_mask] = 0.0
            data[self._diag[fixed]] = 1.0
            K = sp.csr_matrix((data, self._indices, self._indptr), shape=(self.ndof, self.ndof))
            rhs = -r
            rhs[fixed] = 0.0
            t0 = time.perf_counter()
            try:
                dx = self.solver.solve(K, rhs)
            except RuntimeError:
                self.profile.newton_failures.append((t, "singular"))
                return StepOutcome(None, False, it, "newton", norm)
            self.profile.solve += time.perf_counter() - t0
            self.profile.solves += 1
            if not np.all(np.isfinite(dx)):
                return StepOutcome(None, False, it, "nan", norm)
            du = np.column_stack([dx[: self.n], dx[self.n: 2 * self.n]])
            dth = dx[2 * self.n:]
            alpha, accepted = 1.0, False
            for _ls in range(12):
                ut, tht = u + alpha * du, theta + alpha * dth
                trial = self._assemble(ut, tht, J_n, u_n, dt, alpha == 1.0, eps_v, p_ram, J_s)
                if trial is not None:
                    nt = self._norm(trial[0], free)
                    if nt < (1 - 1e-4 * alpha) * norm or nt <= tol:
                        accepted = True
                        break
                alpha *= 0.5
            if not accepted:
                self.profile.newton_failures.append((t, "line_search"))
                return StepOutcome(None, False, it, "line_search", norm)
            u, theta = ut, tht
            r, data, aux = trial  # type: ignore[misc]
            norm = nt
            converged = norm <= tol
            if not converged and alpha < 1.0:
                res = self._assemble(u, theta, J_n, u_n, dt, True, eps_v, p_ram, J_s)
                if res is None:
                    return StepOutcome(None, False, it, "domain", norm)
                r, data, aux = res
        if not converged:
            self.profile.newton_failures.append((t, "newton"))
            return StepOutcome(None, False, it, "newton", norm)
        new = self._new_state(state, t, dt, u, theta, r, aux, kind, control)
        new["iterations"] = it
        return StepOutcome(new, True, it, "", norm)

    def error_estimate(self, new: State, old: State, older: State | None) -> float:
        """``max |J − J_pred|`` over quadrature points, ``J_pred`` the linear extrapolation from
        the two previous states (the change ``max |J − J_old|`` when only one exists)."""
        if older is None:
            return float(np.max(np.abs(new["J"] - old["J"])))
        dt_old = old["t"] - older["t"]
        if dt_old <= 0:
            return float(np.max(np.abs(new["J"] - old["J"])))
        ratio = (new["t"] - old["t"]) / dt_old
        pred = old["J"] + ratio * (old["J"] - older["J"])
        return float(0.5 * np.max(np.abs(new["J"] - pred)))

    def diagnostics(self, state: State) -> dict[str, float]:
        """History row: ram displacement (m), pressures (Pa), front position (m), α, and the
        energy budget per unit reference cross-section (J/m²)."""
        J = state["J"]
        geo = self.geo
        thr = self.maxwell.threshold
        vol = geo.w.sum()
        alpha = float((geo.w * (J < thr)).sum() / vol) if thr is not None else 0.0
        front = float(np.mean(self.front_depths(state))) if thr is not None else 0.0
        Fq = geo.deformation_gradient(self._element_u(state["u"]))
        tq = np.einsum("qa,ea->eq", geo.N, state["theta"][self.mesh.cells])
        resp = point_response(self._stored_only(), Fq, tq, J, 1.0, self.xi_shift, want_tangent=False)
        grad = np.einsum("eqai,ea->eqi", geo.dN, state["theta"][self.mesh.cells])
        stored = float((geo.w * (resp.energy + 0.5 * self.mat.capillarity * (grad**2).sum(-1))).sum())
        return {
            "ram_displacement": float(state["ram_displacement"]),
            "ram_pressure": float(state["ram_pressure"]),
            "bottom_pressure": float(state["bottom_pressure"]),
            "front_position": front,
            "alpha": alpha,
            "stored_energy": stored / self.area,
            "viscous_dissipation": float(state["viscous_dissipation"]),
            "ram_work": float(state["ram_work"]),
            "friction_dissipation": float(state["friction_dissipation"]),
            "wall_friction_work": float(state["wall_friction_work"]),
            "plate_friction_work": float(state["plate_friction_work"]),
            "mean_stretch": float((geo.w * J).sum() / vol),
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
                  J_s: FloatArray | None = None
                  ) -> tuple[FloatArray, FloatArray, dict[str, Any]] | None:
        """Residual (and CSR data of the tangent) at ``(u, θ)``; ``None`` outside the domain."""
        t0 = time.perf_counter()
        geo, mat, mesh = self.geo, self.mat, self.mesh
        c = mesh.cells
        nn = c.shape[1]
        ue = self._element_u(u)
        F = geo.deformation_gradient(ue)
        J = (F[..., 0] * F[..., 3] - F[..., 1] * F[..., 2]) * (F[..., 4] if geo.axisymmetric else 1.0)
        lo, hi = self._domain
        if not (np.all(J > lo) and np.all(J < hi)):
            return None
        the = theta[c]
        tq = np.einsum("qa,ea->eq", geo.N, the)
        resp = point_response(mat, F, tq, J_n, dt, self.xi_shift, want_tangent=tangent, J_s=J_s)
        if not np.all(np.isfinite(resp.s)):
            return None
        w = geo.w
        H = self.penalty
        wP = w[..., None] * resp.P
        r_u = np.einsum("eqk,eqka->ea", wP, geo.B)
        r_t = np.einsum("eab,eb->ea", self._Ktt, the) - H * np.einsum("eq,qa->ea", w * J, geo.N)
        aux: dict[str, Any] = {"resp": resp}
        if tangent:
            BA = np.einsum("eqka,eqkl->eqal", geo.B, w[..., None, None] * resp.A)
            Kuu = np.einsum("eqal,eqlb->eab", BA, geo.B)
            Kut = -H * np.einsum("eqka,eqk,qb->eab", geo.B, w[..., None] * resp.cof, geo.N)
        if self.c_plate > 0:
            cp = self.c_plate
            v = np.einsum("qa,eac->eqc", geo.N, (u - u_n)[c]) / dt
            g, dg = vector_sgn(v, eps_v)
            P, A = resp.P, resp.A
            tau = -(P[..., 2] * F[..., 2] + P[..., 3] * F[..., 3])
            coef = w * cp * tau
            r_u[:, :nn] += np.einsum("eq,qa->ea", coef * g[..., 0], geo.N)
            r_u[:, nn:] += np.einsum("eq,qa->ea", coef * g[..., 1], geo.N)
            aux["plate_power"] = (coef[..., None] * g * v).sum()
            if tangent:
                dtau = -(A[..., 2, :] * F[..., 2, None] + A[..., 3, :] * F[..., 3, None])
                dtau[..., 2] -= P[..., 2]
                dtau[..., 3] -= P[..., 3]
                dtau_du = np.einsum("eql,eqlb->eqb", dtau, geo.B)  # (ne, nq, 2nn)
                dtau_dth = H * (resp.cof[..., 2] * F[..., 2] + resp.cof[..., 3] * F[..., 3])
                for ci in range(2):
                    sl = slice(ci * nn, (ci + 1) * nn)
                    Kuu[:, sl, :] += np.einsum("eq,qa,eqb->eab", w * cp * g[..., ci], geo.N, dtau_du)
                    Kut[:, sl, :] += np.einsum("eq,qa,qb->eab", w * cp * g[..., ci] * dtau_dth,
                                               geo.N, geo.N)
                    for di in range(2):
                        Kuu[:, sl, di * nn:(di + 1) * nn] += np.einsum(
                            "eq,qa,qb->eab", coef * dg[..., ci, di] / dt, geo.N, geo.N)
        re = np.hstack([r_u, r_t])
        r = np.bincount(self.edofs.ravel(), weights=re.ravel(), minlength=self.ndof)
        data = np.zeros(0)
        if tangent:
            nd = 3 * nn
            Ke = np.empty((c.shape[0], nd, nd))
            Ke[:, : 2 * nn, : 2 * nn] = Kuu
            Ke[:, : 2 * nn, 2 * nn:] = Kut
            Ke[:, 2 * nn:, : 2 * nn] = np.swapaxes(-H * np.einsum(
                "eqka,eqk,qb->eab", geo.B, w[..., None] * resp.cof, geo.N), 1, 2)
            Ke[:, 2 * nn:, 2 * nn:] = self._Ktt
            data = np.bincount(self._scatter, weights=Ke.ravel(), minlength=self.nnz)
        if p_ram is not None:
            r[self.n + self.ram_nodes] += p_ram * self.ram_weights
        if self.mu_wall > 0 and len(self.wall_nodes):
            n = self.n
            wn, nx = self.wall_nodes, self.wall_nx
            N = -nx * r[wn]
            vy = (u[wn, 1] - u_n[wn, 1]) / dt
            gy = sgn(vy, eps_v)
            r[n + wn] += self.mu_wall * N * gy
            aux["wall_power"] = float((self.mu_wall * N * gy * vy).sum())
            if tangent:
                coeff = self.mu_wall * gy * (-nx)
                data[self._wall_seg_y] += coeff[self._wall_seg_owner] * data[self._wall_seg_x]
                data[self._diag[n + wn]] += self.mu_wall * N * dsgn(vy, eps_v) / dt
        self.profile.assembly += time.perf_counter() - t0
        self.profile.assemblies += 1
        return r, data, aux

    def _new_state(self, old: State, t: float, dt: float, u: FloatArray, theta: FloatArray,
                   r: FloatArray, aux: dict[str, Any], kind: str, control: Control) -> State:
        geo = self.geo
        J = aux["resp"].J
        J_n = old["J"]
        if kind == "displacement":
            d = float(control.value)
        else:
            d = float(-u[self.ram_nodes, 1] @ self.ram_weights / self.area)
        p_top, p_bot = self._pressures(r, kind, float(control.value) if kind == "pressure" else None)
        dJ = J - J_n
        visc = float((geo.w * self.mat.viscosity * dJ**2 / dt).sum()) / self.area
        fric = 0.0
        extra: dict[str, Any] = {}
        if self.mat.p_f > 0 and old.get("J_s") is not None:
            wres = self.mat.resistance_stretch
            from ..column.local import rounded_clip

            g = rounded_clip((old["J_s"] - J) / wres)[1]
            fric = float((geo.w * self.mat.p_f * g * (-dJ)).sum()) / self.area
            extra["J_s"] = J + wres * g
        plate = float(aux.get("plate_power", 0.0)) * dt / self.area
        wall = float(aux.get("wall_power", 0.0)) * dt / self.area
        work = 0.5 * (p_top + old["ram_pressure"]) * (d - old["ram_displacement"])
        return {"t": float(t), "dt": float(dt), "u": u, "theta": theta, "J": J,
                "u_rate": (u - old["u"]) / dt, "ram_displacement": d, "ram_pressure": p_top,
                "bottom_pressure": p_bot,
                "viscous_dissipation": old["viscous_dissipation"] + visc,
                "ram_work": old["ram_work"] + work,
                "friction_dissipation": old["friction_dissipation"] + fric + plate + wall,
                "plate_friction_work": old["plate_friction_work"] + plate,
                "wall_friction_work": old["wall_friction_work"] + wall,
                "iterations": 0, **extra}


def build_plane_model(scene: Any, **kwargs: Any) -> PlaneModel:
    """Factory: the 2D model of ``scene`` (``geometry.kind`` cell, die or mesh)."""
    return PlaneModel(scene, **kwargs)

