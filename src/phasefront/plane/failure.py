"""Why a 2D step failed: which term, and where (the stop reason of a run that cannot go on).

When Newton fails (``newton``, ``line_search``, ``domain``, ``nan``) the driver cuts the step
and, below ``Δt_min``, stops with ``step failed: <reason> at t = …``. :func:`describe_failure`
turns the bare reason into one naming the cause and the place:

- **element inversion** when the iterate, or the full Newton step of a line search whose
  trials mostly (≥ 6 of 12) left the energy's domain, has ``J`` outside it or within
  :data:`COLLAPSE` of its lower end (``J → λ_min``: an element collapsed or inverted), at the
  quadrature point of smallest (largest) ``J``;
- otherwise the free dof with the largest scaled residual (the Newton norm's entry), its node
  ``(x, y)`` and the residual split by term at that node — **wall friction**, **plates**,
  **resistance** (the friction resistance ``p_f``) and the **bulk** (elastic, viscous,
  capillary and ram terms) — from assemblies with each term switched off (shares of the
  node's forces). The named cause is a nonsmooth term in its switching zone there (wall
  friction at a wall node, or plates, whose slip from the anchors is below
  :data:`SWITCHING` regularisation slips — the stick/slip transition where Newton's iterates
  flip regime; the resistance when it carries ≥ 25 % of the forces), else **nucleation** when
  ``J`` there lies in the spinodal range ``(λ_sH, λ_sL)`` (a point transforming), else the
  bulk; **round-off** when the stalled residual is below
  :data:`ROUNDING` × the load level (the ram pressure over the pressure scale ``p_s`` of the
  Newton norm): the tolerance is not attainable at that load.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .assembly import Assembler, AssemblyResult

__all__ = ["describe_failure", "COLLAPSE"]

FloatArray = NDArray[np.float64]

#: A ``J`` closer than this × ``(1 − λ_min)`` to the lower end ``λ_min`` of the energy's domain
#: counts as collapsed.
COLLAPSE = 1e-2
#: A nonsmooth term is in its switching zone when its slip is below this many regularisation
#: slips ``s`` or its normal stress below this many ``ε_n``.
SWITCHING = 10.0
#: A scaled residual below this × the load level (ram pressure / pressure scale) is round-off.
ROUNDING = 1e-9


class _NoProfile:
    """Swallows the assembly timings of the diagnosis."""

    assembly = 0.0
    assemblies = 0


def _variant(asm: Assembler, **changes: float) -> Assembler:
    out = copy.copy(asm)
    out.profile = _NoProfile()
    for name, value in changes.items():
        if name == "p_f":
            out.mat = dataclasses.replace(asm.mat, p_f=value)
        else:
            setattr(out, name, value)
    return out


def _spinodals(energy: Any) -> tuple[float, float] | None:
    from ..common_tangent import maxwell
    from ..errors import NoTransformation

    try:
        mx = maxwell(energy)
    except (NoTransformation, ValueError, ArithmeticError):
        return None
    return float(mx.lam_spinodal_H), float(mx.lam_spinodal_L)


def _where(x: FloatArray) -> str:
    return f"(x, y) = ({x[0]:.4g}, {x[1]:.4g}) m"


def describe_failure(model: Any, res: Any, kind: str,
                     assemble_with: Callable[[Assembler, FloatArray, FloatArray],
                                             AssemblyResult | None],
                     load_pressure: float, u_anchor: FloatArray) -> str:
    """The reason of a failed step: ``"<reason>: <cause> at (x, y) = … [details]"``.

    ``model`` is the :class:`phasefront.plane.model.PlaneModel`, ``res`` the
    :class:`.newton.NewtonResult`, ``kind`` the control kind and ``assemble_with(asm, u, θ)``
    the step's residual with an assembler ``asm``, ``load_pressure`` the ram pressure of the
    step (Pa; the prescribed one, or the last accepted), ``u_anchor`` the friction anchors
    (see the module docstring)."""
    geo, dofs, asm = model.geo, model.dofs, model.assembler
    lo, hi = asm.domain
    u, theta = res.u, res.theta
    F = geo.deformation_gradient(dofs.element_u(u))
    J = (F[..., 0] * F[..., 3] - F[..., 1] * F[..., 2]) * (F[..., 4] if geo.axisymmetric
                                                           else 1.0)
    probe = J
    many_out = res.trials_outside >= 6  # most line-search trials left the domain
    if res.direction is not None and many_out:
        du, _ = res.direction
        Ft = geo.deformation_gradient(dofs.element_u(u + du))  # the full Newton step
        probe = (Ft[..., 0] * Ft[..., 3] - Ft[..., 1] * Ft[..., 2]) * (
            Ft[..., 4] if geo.axisymmetric else 1.0)
    bad = (probe <= lo) | (probe >= hi)
    if res.r is None or np.any(bad) or probe.min() - lo < COLLAPSE * (1.0 - lo):
        low = probe.min() <= lo or not np.any(probe >= hi)
        e, q = np.unravel_index(int(np.argmin(probe) if low else np.argmax(probe)), probe.shape)
        what = "outside" if np.any(bad) or res.r is None else "at the end of"
        return (f"{res.reason}: element collapse or inversion (J = {probe[e, q]:.6g} {what} the energy's "
                f"domain ({lo:.4g}, {hi:.4g}); {res.trials_outside} of 12 line-search trials "
                f"left it) at {_where(geo.xq[e, q])}")
    _, free, _ = dofs.constraints(kind)
    n = dofs.n
    r = res.r
    scale = np.concatenate([np.full(2 * n, model.newton.force_scale),
                            np.full(n, model.newton.theta_scale)])
    scaled = np.where(free, np.abs(r) / scale, 0.0)
    i = int(np.argmax(scaled))
    node = i % n
    field = ("u_x", "u_y", "θ")[i // n]
    parts: dict[str, FloatArray] = {}
    for name, changes in (("wall friction", {"mu_wall": 0.0}), ("plates", {"c_plate": 0.0}),
                          ("resistance", {"p_f": 0.0})):
        active = {"wall friction": asm.mu_wall > 0, "plates": asm.c_plate > 0,
                  "resistance": asm.mat.p_f > 0}[name]
        if not active:
            continue
        off = assemble_with(_variant(asm, **changes), u, theta)
        if off is not None:
            parts[name] = r - off[0]
    rows = [node, n + node]
    size = {k: float(np.abs(v[rows]).sum()) for k, v in parts.items()}
    bulk = r - sum(parts.values()) if parts else r
    size["bulk"] = float(np.abs(bulk[rows]).sum())
    total = sum(size.values()) or 1.0
    adjacent = np.flatnonzero((model.mesh.cells == node).any(axis=1))
    Jn = J[adjacent]
    load = abs(load_pressure) / model.p_scale
    slip = float(np.abs(u[node] - u_anchor[node]).max()) / max(model.slip, 1e-300)
    switching = {  # the nonsmooth terms in their switching zone at this node
        "wall friction": node in set(dofs.wall_nodes.tolist()) and slip < SWITCHING,
        "plates": asm.c_plate > 0 and slip < SWITCHING,
        "resistance": asm.mat.p_f > 0 and size.get("resistance", 0.0) >= 0.25 * total,
    }
    sp = _spinodals(model.energy)
    if scaled[i] < ROUNDING * max(load, 1.0):
        cause = (f"round-off (the residual stalls below {ROUNDING:g} × the load level "
                 f"{load:.3g} p_s: the Newton tolerance is not attainable at this load)")
    elif any(switching.values()):
        cause = next(k for k, v in switching.items() if v)
        cause += f" (switching: slip {slip:.3g} s)" if cause != "resistance" else ""
    elif sp is not None and np.any((Jn > sp[0]) & (Jn < sp[1])):
        cause = f"nucleation (J inside the spinodal range ({sp[0]:.4g}, {sp[1]:.4g}))"
    else:
        cause = "bulk (elastic/viscous) equilibrium"
    terms = ", ".join(f"{k} {100 * v / total:.0f} %" for k, v in size.items())
    return (f"{res.reason}: {cause} at {_where(model.mesh.points[node])} [largest scaled "
            f"residual {scaled[i]:.3g} in {field} of node {node}; shares of the forces there: "
            f"{terms}; J = {Jn.min():.4g}…{Jn.max():.4g}]")
