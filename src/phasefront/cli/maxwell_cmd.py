"""``phasefront maxwell``: the Maxwell construction of a named energy or of tabulated samples."""

from __future__ import annotations

import argparse
import json
from typing import Any

from ..common_tangent import MaxwellResult, maxwell
from ..energy import MODELS, Energy, Tabulated, from_dict

__all__ = ["register", "run", "build_energy", "format_result"]


def register(subparsers: Any) -> None:
    """Add the ``maxwell`` sub-parser."""
    p = subparsers.add_parser("maxwell", help="common-tangent construction of an energy",
                              description="Print λ_L, λ_H, p_t, the phase densities and the "
                              "spinodals of an energy's first L→H transformation.")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--model", default="ring_buckling",
                     help=f"energy model ({', '.join(sorted(MODELS))}; default ring_buckling)")
    src.add_argument("--csv", metavar="FILE", help="two columns λ, φ (Pa): a tabulated energy")
    p.add_argument("--param", "-p", action="append", default=[], metavar="K=V",
                   help="model parameter (repeatable), e.g. --param p_f=1500")
    p.add_argument("--within", nargs=2, type=float, metavar=("LO", "HI"),
                   help="stretch range to search (default: the energy's domain)")
    p.add_argument("--density", type=float, default=950.0,
                   help="reference density ρ0, kg/m³ (default 950)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.add_argument("--plot", metavar="FILE", help="save the Maxwell figure (PNG, PDF, ...)")
    p.set_defaults(func=run)


def build_energy(args: argparse.Namespace) -> Energy:
    """The energy named by ``--model/--param`` or read by ``--csv``."""
    if args.csv:
        if args.param:
            raise ValueError("--param does not apply to --csv")
        return Tabulated.from_csv(args.csv)
    table: dict[str, Any] = {"model": args.model}
    for item in args.param:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ValueError(f"--param expects K=V, got {item!r}")
        try:
            table[key.strip()] = float(value)
        except ValueError:
            raise ValueError(f"--param {key}: not a number: {value!r}") from None
    from ..errors import SceneError

    try:
        return from_dict(table, key="energy")
    except SceneError as exc:
        k = exc.key.removeprefix("energy").lstrip(".")
        where = "--model" if k in ("", "model") else f"--param {k}"
        raise ValueError(f"{where}: {exc.detail}") from None


def format_result(r: MaxwellResult, rho0: float) -> str:
    """Human-readable summary of a single-energy result."""
    rho_L, rho_H = r.densities(rho0)
    lines = [
        f"lambda_L   = {r.lam_L:.10g}",
        f"lambda_H   = {r.lam_H:.10g}",
        f"p_t        = {r.p_t:.10g} Pa",
        f"jump       = {r.jump:.10g}",
        f"rho_L      = {float(rho_L):.6g} kg/m^3",
        f"rho_H      = {float(rho_H):.6g} kg/m^3   (rho0 = {rho0:g})",
        f"spinodal L = {r.lam_spinodal_L:.10g}  (p = {r.p_spinodal_L:.8g} Pa)",
        f"spinodal H = {r.lam_spinodal_H:.10g}  (p = {r.p_spinodal_H:.8g} Pa)",
        f"min phi''  = {r.min_d2phi:.6g} Pa",
        f"converged  = {r.converged} ({r.iterations} Newton iterations)",
    ]
    return "\n".join(lines)


def result_dict(r: MaxwellResult, rho0: float) -> dict[str, Any]:
    """JSON-ready numbers of a result, with the densities."""
    out = r.to_dict()
    rho_L, rho_H = r.densities(rho0)
    out.update(rho0=rho0, rho_L=float(rho_L), rho_H=float(rho_H))
    return out


def run(args: argparse.Namespace) -> int:
    """Execute ``phasefront maxwell``."""
    if not args.density > 0:
        raise ValueError(f"--density must be > 0, got {args.density}")
    energy = build_energy(args)
    r = maxwell(energy, within=tuple(args.within) if args.within else None)
    if args.json:
        print(json.dumps(result_dict(r, args.density), indent=2))
    else:
        print(format_result(r, args.density))
    if args.plot:
        from ..viz.maxwell_plot import plot_maxwell

        fig = plot_maxwell(r)
        fig.savefig(args.plot, dpi=120)
        import matplotlib.pyplot as plt

        plt.close(fig)
    return 0
