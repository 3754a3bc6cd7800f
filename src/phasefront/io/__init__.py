"""Files phasefront writes: atomic replacement, VTU frames, PVD collections, histories,
checkpoints and JSON summaries.

Every writer goes through :mod:`phasefront.io.atomic`, so an interrupted run never leaves a
half-written file. Importing this package loads only NumPy and the standard library; meshio is
imported by :func:`write_frame` / :func:`read_frame` when first called.
"""

from __future__ import annotations

from .atomic import atomic_path, atomic_write_bytes, atomic_write_text
from .checkpoint import load_checkpoint, save_checkpoint
from .history import HistoryWriter, read_history
from .pvd import PvdWriter, read_pvd, write_pvd
from .summary import read_summary, to_jsonable, write_summary
from .vtu import pad3, read_frame, write_frame

__all__ = [
    "atomic_path", "atomic_write_bytes", "atomic_write_text",
    "HistoryWriter", "read_history",
    "write_frame", "read_frame", "pad3",
    "PvdWriter", "read_pvd", "write_pvd",
    "save_checkpoint", "load_checkpoint",
    "write_summary", "read_summary", "to_jsonable",
]
