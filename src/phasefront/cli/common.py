"""Shared pieces of the ``run`` and ``demo`` commands: loading a scene file, choosing the run
directory, running, and reporting what was written."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

__all__ = ["load_scene", "run_directory", "execute", "report", "exit_status", "SUMMARY_KEYS"]

#: Summary scalars printed after a run, with their units.
SUMMARY_KEYS: list[tuple[str, str]] = [
    ("lam_L", ""), ("lam_H", ""), ("p_t", "Pa"), ("rho_L", "kg/m^3"), ("rho_H", "kg/m^3"),
    ("plateau_pressure", "Pa"), ("final_alpha", ""), ("final_ram_displacement", "m"),
    ("final_ram_pressure", "Pa"), ("transmitted_pressure_ratio", ""), ("nucleation_events", ""),
    ("max_mass_error", ""), ("energy_residual_relative", ""), ("steps_accepted", ""),
    ("runtime", "s"),
]

#: Files a run directory may hold, in the order they are listed.
RUN_FILES = ["scene.toml", "history.csv", "summary.json", "checkpoint.npz", "frames.pvd",
             "pressure_displacement.png", "spacetime.png", "front.png", "profiles.png",
             "frames_density.png", "frames_density.gif", "maxwell.png", "front_depth.png",
             "front_depth.csv", "tongues.csv"]


def load_scene(path: str | Path) -> Any:
    """Read and validate a scene file; a missing file is a :class:`FileNotFoundError` naming it."""
    from ..scenes import Scene

    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"scene file not found: {p}")
    return Scene.from_toml(p)


def run_directory(scene: Any, scene_path: str | Path | None, out: str | None,
                  default_name: str = "run") -> Path:
    """``--out``, else ``output.directory``, else ``out/<scene file stem>``."""
    if out:
        return Path(out)
    if scene.output.directory:
        return Path(scene.output.directory)
    stem = Path(scene_path).stem if scene_path else default_name
    return Path("out") / stem


def execute(scene: Any, directory: Path, resume: bool = False, progress: bool | None = None) -> Any:
    """:func:`phasefront.run` into ``directory`` (the progress bar only on a terminal by default)."""
    from ..simulate import run

    return run(scene, progress=progress, resume=resume, directory=directory)


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return "nan" if math.isnan(value) else f"{value:.6g}"
    return str(value)


def report(result: Any, directory: Path, extra: list[Path] | None = None) -> str:
    """Text listing the files written, the stop reason and the summary scalars."""
    lines = [f"run directory: {directory}"]
    names = [f for f in RUN_FILES if (directory / f).exists()]
    vtu = sorted(directory.glob("frames_*.vtu"))
    for name in names:
        note = f"  ({len(vtu)} .vtu frames; open in ParaView)" if name == "frames.pvd" else ""
        lines.append(f"  {directory / name}{note}")
    for p in extra or []:
        if p.name not in names:
            lines.append(f"  {p}")
    lines.append(f"stop reason: {result.stop_reason}")
    summary = result.summary()
    width = max(len(k) for k, _ in SUMMARY_KEYS)
    for key, unit in SUMMARY_KEYS:
        if key in summary:
            lines.append(f"  {key:<{width}} = {_fmt(summary[key])}{' ' + unit if unit else ''}")
    for w in result.warnings:
        lines.append(f"warning: {w}")
    return "\n".join(lines)


def exit_status(result: Any) -> int:
    """0 completed, 130 interrupted, 1 any other stop (max_steps, step-size collapse, ...)."""
    if result.stop_reason == "completed":
        return 0
    return 130 if result.stop_reason == "interrupted" else 1
