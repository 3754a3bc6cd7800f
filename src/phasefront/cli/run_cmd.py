"""``phasefront run SCENE.toml``: simulate a scene file into a run directory."""

from __future__ import annotations

import argparse
from typing import Any

from .common import exit_status, execute, load_scene, report, run_directory

__all__ = ["register", "run"]

EPILOG = """\
The run directory is --out, else the scene's output.directory, else out/<scene file stem>.
It holds scene.toml (a copy), history.csv (one row per time step), summary.json, checkpoint.npz
and, with output.vtk (or --vtk), frames.pvd + frames_NNNNN.vtu for ParaView; with output.plots
(or --plots), pressure_displacement.png, spacetime.png, front.png, profiles.png (a 2D cell
also front_depth.png, front_depth.csv and tongues.csv: the front across the width).
Ctrl-C finishes the current step, writes everything and exits with status 130; --resume
continues from checkpoint.npz. Exit status: 0 completed, 1 stopped early, 2 bad input.

examples:
  phasefront run scenes/wall_friction_column.toml
  phasefront run scenes/frictionless_column.toml --out out/plateau --plots
  phasefront run scenes/frictionless_column.toml --out out/plateau --plots --resume"""


def register(subparsers: Any) -> None:
    """Add the ``run`` sub-parser."""
    p = subparsers.add_parser(
        "run", help="simulate a scene file", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Simulate the scene in SCENE.toml (see 'phasefront validate --keys') and "
        "write the history, summary, checkpoint, and optionally VTK frames and plots.")
    p.add_argument("scene", metavar="SCENE.toml", help="scene file")
    p.add_argument("--out", metavar="DIR", help="run directory (default: output.directory or "
                   "out/<scene stem>)")
    p.add_argument("--resume", action="store_true", help="continue from DIR/checkpoint.npz")
    p.add_argument("--no-progress", action="store_true", help="no progress bar (none is shown "
                   "anyway when stderr is not a terminal)")
    p.add_argument("--plots", action="store_true", help="write the standard plots (output.plots)")
    p.add_argument("--vtk", action="store_true", help="write .vtu frames and frames.pvd "
                   "(output.vtk)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``phasefront run``."""
    scene = load_scene(args.scene)
    changes: dict[str, Any] = {}
    if args.plots:
        changes["output.plots"] = True
    if args.vtk:
        changes["output.vtk"] = True
    if changes:
        scene = scene.replace(changes)
    directory = run_directory(scene, args.scene, args.out)
    result = execute(scene, directory, resume=args.resume,
                     progress=False if args.no_progress else None)
    print(report(result, directory))
    return exit_status(result)
