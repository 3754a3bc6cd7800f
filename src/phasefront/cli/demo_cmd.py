"""``phasefront demo``: the paper's experiment — wet glass beads in the cell under a ram.

The scene (:data:`DEMO_SCENE`, also shipped as ``scenes/paper_cell_column.toml``) is the
quasi-2D cell of Gioia & Cuitiño (PRL 88, 204302, 2002) as a column: width 0.2 m × gap
1.9 mm cross-section whose plates and walls act as Janssen wall friction, RingBuckling
energy, relaxed start, ram at constant speed, small heterogeneity. One front nucleates at the
ram and sweeps down. The demo writes the run directory (history, summary, .pvd + .vtu frames),
the standard plots (pressure–displacement with p_t and the sharp-interface reference,
space–time density map, front, profiles), the Maxwell diagram, and a PNG + GIF of the frames,
and prints where they are.

Switching to the 2D cell is the one line ``kind = "column"`` → ``kind = "cell"`` in
:data:`DEMO_SCENE` (slow until the 2D speedups land).
"""

from __future__ import annotations

import argparse
import tomllib
from pathlib import Path
from typing import Any

from .common import exit_status, execute, report

__all__ = ["register", "run", "DEMO_SCENE", "demo_scene", "QUICK"]

#: The demo scene (TOML), identical to ``scenes/paper_cell_column.toml``.
DEMO_SCENE = '''\
# The paper's experiment (Gioia & Cuitiño, PRL 88, 204302, 2002, Fig. 2) as a column: wet glass
# beads poured into a 20 cm tall cell of width 0.2 m and gap 1.9 mm, pressed by a ram at
# constant speed. The cell's front/back plates and side walls act as Janssen wall friction on
# the column's rectangular cross-section (P/A = 2(w+t)/(w t), c = μ K P/A ≈ 4.3 /m, c·L ≈ 0.85).
# Shows: one H nucleus at the ram, a single front sweeping down, ram pressure rising above p_t
# as p_t·exp(c x_f) (the sharp-interface reference) while the bottom sees less.
# This is the scene `phasefront demo` runs. Switch to the 2D cell by changing the one line
# `kind = "column"` to `kind = "cell"`: the cell takes the plates' friction from
# walls.plate_friction and the side walls' from walls.friction; the column counts both in its
# perimeter with walls.friction (same μ here, so both describe the same cell).

[geometry]
kind = "column"
height = 0.2
elements = 400
width = 0.2
thickness = 0.0019

[material]
energy = { model = "ring_buckling" }

[walls]
friction = 0.01
plate_friction = 0.01
lateral_ratio = 0.4

[ram]
velocity = 0.001
stroke = 0.044

[initial]
state = "relaxed"

[heterogeneity]
amplitude = 10.0
seed = 1

[output]
vtk = true
plots = true
'''

#: ``--quick``: a coarser column for tests (the same physics, about 3× cheaper, still resolving the interface).
QUICK: dict[str, Any] = {"geometry.elements": 200, "output.every": 2.0}

EPILOG = """\
Files (in DIR, default out/demo): scene.toml, history.csv, summary.json, checkpoint.npz,
frames.pvd + frames_NNNNN.vtu (open frames.pvd in ParaView: Warp By Vector on 'displacement',
colour by 'density'), pressure_displacement.png, spacetime.png, front.png, profiles.png,
maxwell.png, frames_density.png (last frame) and frames_density.gif.

examples:
  phasefront demo
  phasefront demo --out /tmp/demo --quick
  phasefront validate scenes/paper_cell_column.toml   the same scene as a file"""


def demo_scene(quick: bool = False) -> Any:
    """The demo :class:`~phasefront.scenes.Scene` (``quick``: the coarse test version)."""
    from ..scenes import Scene

    scene = Scene.from_dict(tomllib.loads(DEMO_SCENE))
    return scene.replace(QUICK) if quick else scene


def register(subparsers: Any) -> None:
    """Add the ``demo`` sub-parser."""
    p = subparsers.add_parser(
        "demo", help="the paper's experiment: one front sweeping down the cell", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run the default scene — wet glass beads in the 20 cm cell with wall "
        "friction, ram at constant speed (the cell as a column until the 2D model is fast) — "
        "and write the VTK frames, the plots and renders.")
    p.add_argument("--out", default="out/demo", metavar="DIR", help="output directory "
                   "(default out/demo)")
    p.add_argument("--quick", action="store_true", help="coarse and fast (for tests, < 10 s)")
    p.add_argument("--no-render", action="store_true", help="skip the pyvista PNG/GIF")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``phasefront demo``."""
    out = Path(args.out)
    scene = demo_scene(args.quick)
    print(f"phasefront demo: {scene.geometry.kind} {scene.geometry.height} m, "
          f"{scene.geometry.elements} elements, ram {scene.ram.velocity} m/s, wall friction "
          f"{scene.walls.friction} — writing {out}")
    result = execute(scene, out, progress=False if args.no_progress else None)
    extra: list[Path] = []
    from matplotlib.figure import Figure

    from ..viz.maxwell_plot import plot_maxwell

    fig = Figure(figsize=(10, 4), constrained_layout=True)
    plot_maxwell(result.maxwell, ax=fig.subplots(1, 2))
    fig.savefig(out / "maxwell.png", dpi=110)
    if not args.no_render:
        from .render_cmd import render_directory

        written = render_directory(out, max_frames=12 if args.quick else 40,
                                   window_size=(480, 360) if args.quick else (800, 600))
        extra.extend(written.values())
    print(report(result, out, extra))
    print(f"open {out / 'frames.pvd'} in ParaView (Warp By Vector: displacement; colour: density)")
    return exit_status(result)
