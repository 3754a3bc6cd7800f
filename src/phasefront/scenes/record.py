"""The scene as a run directory records it: re-runnable TOML for any energy.

:func:`record_scene` writes a scene whose ``material.energy`` has a scene-file form exactly
(:meth:`Scene.to_toml`); an energy without one (a :class:`~phasefront.energy.Custom`, a user
subclass) is sampled into a ``tabulated`` entry by :func:`~phasefront.energy.record.energy_record`
(Maxwell data within 1e-6 relative of the original, measured and stated in a comment), so
``phasefront run scene.toml`` of the copy re-runs it. The canonical text (no comment) is what a
checkpoint stores and ``--resume`` compares: the same Python scene, and the written file read
back, give the same text; any other scene does not.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..energy.record import EnergyRecord, energy_record
from ..errors import SceneError
from .scene import Scene

__all__ = ["SceneRecord", "record_scene"]


@dataclass(frozen=True)
class SceneRecord:
    """TOML texts of a scene for a run directory.

    Attributes
    ----------
    text
        Canonical TOML (what a checkpoint stores and a resume compares).
    annotated
        ``text`` with a comment before the energy table when it was sampled (the file).
    energy
        How the energy was recorded (:class:`~phasefront.energy.record.EnergyRecord`).
    """

    text: str
    annotated: str
    energy: EnergyRecord

    @property
    def warning(self) -> str | None:
        """``"material.energy: ..."`` when the energy was sampled, else ``None``."""
        if self.energy.exact:
            return None
        return (f"material.energy: has no scene-file form; the run directory's scene.toml "
                f"records it sampled into a tabulated energy ({self.summary})")

    @property
    def summary(self) -> str:
        """What was sampled and how faithful the sample is (one line)."""
        e = self.energy
        mx = ("no transformation to compare" if e.maxwell_error is None else
              f"Maxwell data λ_L, λ_H, p_t within {e.maxwell_error:.1e} relative")
        return (f"{'; '.join(e.sampled)}; {mx}; pressure within {e.pressure_error:.1e} of "
                f"max(|p|, p scale) where resolved")


def record_scene(scene: Scene) -> SceneRecord:
    """The canonical and annotated TOML of ``scene`` (module docstring)."""
    import tomli_w

    try:
        rec = energy_record(scene.material.energy)
    except (TypeError, ValueError, ArithmeticError) as exc:
        raise SceneError("material.energy", f"cannot be written to a file: {exc}") from None
    text = tomli_w.dumps(scene.tables(rec.table))
    out = SceneRecord(text=text, annotated=text, energy=rec)
    if rec.exact:
        return out
    comment = "".join(f"# {part}\n" for part in (
        "material.energy: sampled from a Python energy (it has no scene-file form) by",
        "phasefront.energy.record into a tabulated energy (cubic spline through the samples):",
        *out.summary.split("; ")))
    lines = text.splitlines(keepends=True)
    at = next((i for i, line in enumerate(lines)
               if line.lstrip("[").startswith("material.energy")), 0)
    return SceneRecord(text=text, annotated="".join(lines[:at]) + comment + "".join(lines[at:]),
                       energy=rec)
