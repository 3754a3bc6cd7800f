"""``phasefront render DIR``: PNG of the last frame and an animated GIF from ``DIR/frames.pvd``."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

__all__ = ["register", "run", "render_directory"]

EPILOG = """\
Needs a run written with output.vtk = true (or 'phasefront run --vtk'). Writes
DIR/frames_<field>.png (the last frame) and DIR/frames_<field>.gif (the run, fixed colour
range and camera), off-screen with pyvista (headless machines: Mesa EGL).

examples:
  phasefront render out/demo
  phasefront render out/friction --field pressure --no-gif"""


def register(subparsers: Any) -> None:
    """Add the ``render`` sub-parser."""
    p = subparsers.add_parser(
        "render", help="PNG + GIF of a run's frames.pvd", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Render the VTK frames of a run directory: the last frame to PNG and the "
        "collection to an animated GIF, coloured by a field, warped by the displacement, with "
        "the front drawn.")
    p.add_argument("directory", metavar="DIR", help="run directory holding frames.pvd")
    p.add_argument("--field", default="density", help="field to colour by (default density; "
                   "also stretch, pressure, phase)")
    p.add_argument("--no-gif", action="store_true", help="only the PNG of the last frame")
    p.add_argument("--max-frames", type=int, default=60, help="GIF frames at most (default 60)")
    p.add_argument("--size", nargs=2, type=int, default=(800, 600), metavar=("W", "H"),
                   help="image size in pixels (default 800 600)")
    p.set_defaults(func=run)


def render_directory(directory: str | Path, field: str = "density", gif: bool = True,
                     max_frames: int = 60, window_size: tuple[int, int] = (800, 600),
                     **options: Any) -> dict[str, Path]:
    """Render ``directory/frames.pvd`` into ``directory``; ``options`` (``front_field``,
    ``front_level``, ...) and the rest as for :func:`phasefront.viz.render.render_collection`."""
    pvd = Path(directory) / "frames.pvd"
    if not pvd.is_file():
        raise FileNotFoundError(f"{pvd} not found: run the scene with output.vtk = true "
                                "(or 'phasefront run --vtk')")
    if max_frames < 1:
        raise ValueError(f"--max-frames must be ≥ 1, got {max_frames}")
    from ..viz.render import render_collection

    return render_collection(pvd, directory, field=field, gif=gif, max_frames=max_frames,
                             window_size=window_size, **options)


def run(args: argparse.Namespace) -> int:
    """Execute ``phasefront render``."""
    written = render_directory(args.directory, args.field, not args.no_gif, args.max_frames,
                               tuple(args.size))
    for kind, path in written.items():
        print(f"wrote {path}")
    return 0
