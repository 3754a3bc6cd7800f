"""A ParaView time collection (``.pvd``) of ``.vtu`` frames that is valid at every instant.

:class:`PvdWriter` writes frame ``k`` as ``<name>_<k:05d>.vtu`` in its directory and then
rewrites ``<name>.pvd`` (atomically) to list every frame written so far, so a reader, or a run
killed at any moment, only ever sees a collection whose files all exist. Times must increase
strictly. :meth:`PvdWriter.resume` reopens a collection so that a restarted run continues it.

The ``.pvd`` format is a small XML file (meshio has no writer for it)::

    <VTKFile type="Collection" version="0.1">
      <Collection>
        <DataSet timestep="0.5" group="" part="0" file="name_00001.vtu"/>
      </Collection>
    </VTKFile>

``file`` is relative to the ``.pvd``; ``timestep`` is ``repr(float)``, which reads back exactly.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

from numpy.typing import ArrayLike

from .atomic import StrPath, atomic_write_text
from .vtu import CellBlock, write_frame

__all__ = ["PvdWriter", "read_pvd", "write_pvd"]


def write_pvd(path: StrPath, frames: Sequence[tuple[float, StrPath]]) -> Path:
    """Write a ``.pvd`` collection listing ``frames`` atomically.

    Parameters
    ----------
    path
        Destination ``.pvd`` file.
    frames
        ``(time, file)`` pairs, s and paths; relative paths are taken as relative to the
        ``.pvd``'s directory, absolute ones are written relative to it where possible.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.
    """
    target = Path(path)
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for time, file in frames:
        f = Path(file)
        if f.is_absolute():
            try:
                f = f.relative_to(target.parent.resolve())
            except ValueError:
                pass
        lines.append(f'    <DataSet timestep="{float(time)!r}" group="" '
                     f'part="0" file={quoteattr(f.as_posix())}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    return atomic_write_text(target, "\n".join(lines))


def read_pvd(path: StrPath) -> list[tuple[float, Path]]:
    """Read the ``(time, file)`` list of a ``.pvd`` collection.

    Parameters
    ----------
    path
        The ``.pvd`` file.

    Returns
    -------
    list of (float, Path)
        Times (s) and frame paths (resolved against the ``.pvd``'s directory), in file order.

    Raises
    ------
    ValueError
        If the file is not a well-formed VTK collection (the message names the path).
    """
    p = Path(path)
    try:
        root = ET.parse(p).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"{p}: not a readable .pvd collection ({exc})") from exc
    collection = root.find("Collection")
    if root.tag != "VTKFile" or collection is None:
        raise ValueError(f"{p}: not a VTK collection file (no <VTKFile><Collection>)")
    frames = []
    for ds in collection.iter("DataSet"):
        try:
            time = float(ds.attrib.get("timestep", "0"))
            file = ds.attrib["file"]
        except (KeyError, ValueError) as exc:
            raise ValueError(f"{p}: bad <DataSet> entry {ds.attrib}") from exc
        frames.append((time, p.parent / file))
    return frames


_INDEX = re.compile(r"_(\d+)\.vtu$")


class PvdWriter:
    """Write a sequence of ``.vtu`` frames and keep their ``.pvd`` collection current.

    Parameters
    ----------
    directory
        Where the frames and the ``.pvd`` go (created if missing).
    name
        Base name: frames are ``<name>_00000.vtu``, ``<name>_00001.vtu``, …; the collection is
        ``<name>.pvd``. A new writer starts an empty collection: an existing ``<name>.pvd`` is
        replaced at the first :meth:`add` (use :meth:`resume` to continue it instead).
    """

    def __init__(self, directory: StrPath, name: str) -> None:
        if not name or "/" in name or "\\" in name:
            raise ValueError(f"PvdWriter: name must be a plain file stem, got {name!r}")
        self.directory = Path(directory)
        self.name = name
        self._frames: list[tuple[float, Path]] = []
        self._next_index = 0

    @property
    def pvd_path(self) -> Path:
        """The ``.pvd`` collection file."""
        return self.directory / f"{self.name}.pvd"

    @property
    def frames(self) -> list[tuple[float, Path]]:
        """``(time, path)`` of every frame in the collection, in order (a copy)."""
        return list(self._frames)

    @property
    def last_time(self) -> float | None:
        """Time of the last frame, or ``None`` if the collection is empty."""
        return self._frames[-1][0] if self._frames else None

    def __len__(self) -> int:
        return len(self._frames)

    def frame_path(self, index: int) -> Path:
        """Path of frame number ``index``."""
        return self.directory / f"{self.name}_{index:05d}.vtu"

    def add(self, time: float, points: ArrayLike, cells: Sequence[CellBlock],
            point_data: Mapping[str, ArrayLike] | None = None,
            cell_data: Mapping[str, Any] | None = None) -> Path:
        """Write one frame, then rewrite the ``.pvd`` to list it.

        Parameters
        ----------
        time
            Simulation time of the frame, s; finite and greater than :attr:`last_time`.
        points, cells, point_data, cell_data
            As for :func:`phasefront.io.vtu.write_frame`.

        Returns
        -------
        Path
            The ``.vtu`` file written.

        Raises
        ------
        ValueError
            If ``time`` is not finite or not strictly greater than the previous frame's.
        """
        t = float(time)
        if not math.isfinite(t):
            raise ValueError(f"PvdWriter.add: time must be finite, got {time!r}")
        if self._frames and not t > self._frames[-1][0]:
            raise ValueError(f"PvdWriter.add: times must increase strictly; got {t!r} after "
                             f"{self._frames[-1][0]!r} ({self.pvd_path})")
        path = self.frame_path(self._next_index)
        write_frame(path, points, cells, point_data, cell_data)
        self._frames.append((t, path))
        self._next_index += 1
        self._write_collection()
        return path

    def _write_collection(self) -> None:
        write_pvd(self.pvd_path, [(t, p.name) for t, p in self._frames])

    @classmethod
    def resume(cls, directory: StrPath, name: str, after_time: float | None = None, *,
               missing_ok: bool = False) -> PvdWriter:
        """Reopen an existing collection so that a restarted run continues it.

        Entries whose file no longer exists are dropped, and so are entries with
        ``time >= after_time`` when ``after_time`` is given (typically the checkpoint time the
        run restarts from: those frames are about to be recomputed). If anything was dropped the
        ``.pvd`` is rewritten at once. Dropped frame files are not deleted; new frames are
        numbered after the highest kept one.

        Parameters
        ----------
        directory, name
            As for the constructor.
        after_time
            Drop entries at or after this time, s.
        missing_ok
            If the ``.pvd`` does not exist, return an empty writer instead of raising.

        Returns
        -------
        PvdWriter
            Ready for :meth:`add` with times greater than its :attr:`last_time`.

        Raises
        ------
        FileNotFoundError
            If the ``.pvd`` is missing and ``missing_ok`` is false.
        ValueError
            If the ``.pvd`` is unreadable or its times do not increase strictly.
        """
        writer = cls(directory, name)
        if not writer.pvd_path.exists():
            if missing_ok:
                return writer
            raise FileNotFoundError(f"PvdWriter.resume: no collection at {writer.pvd_path}")
        listed = read_pvd(writer.pvd_path)
        kept = [(t, p) for t, p in listed
                if p.is_file() and (after_time is None or t < after_time)]
        for (t0, _), (t1, p1) in zip(kept, kept[1:]):
            if not t1 > t0:
                raise ValueError(f"{writer.pvd_path}: times do not increase ({t1!r} after "
                                 f"{t0!r} at {p1.name})")
        writer._frames = kept
        kept_indices = [int(m.group(1)) for _, p in kept if (m := _INDEX.search(p.name))]
        writer._next_index = max(kept_indices, default=-1) + 1
        if len(kept) != len(listed):
            writer._write_collection()
        return writer
