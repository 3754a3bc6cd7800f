"""One mesh frame as a VTK XML unstructured-grid file (``.vtu``), readable by ParaView.

Arrays in, file out. Points of shape ``(n, 1)`` or ``(n, 2)`` and 2-component vector fields are
padded with zeros to 3 columns before writing: VTK reads a ``.vtu`` whose points have fewer than
three components as a grid with zero points, so unpadded 1D/2D output would open empty in
ParaView. The file is written by meshio (imported on first use) to a temporary sibling and moved
into place atomically (:mod:`phasefront.io.atomic`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .atomic import StrPath, atomic_path

if TYPE_CHECKING:
    import meshio

__all__ = ["CellBlock", "pad3", "read_frame", "write_frame"]

CellBlock = tuple[str, ArrayLike]
"""A block of cells of one type, as in meshio: ``(cell_type, connectivity)``, connectivity of
shape ``(n_cells, nodes_per_cell)`` with 0-based point indices."""

_NODES_PER_CELL = {"vertex": 1, "line": 2, "line3": 3, "triangle": 3, "triangle6": 6,
                   "quad": 4, "quad8": 8, "quad9": 9, "tetra": 4, "hexahedron": 8}


def pad3(array: ArrayLike) -> np.ndarray:
    """Pad an array of shape ``(n,)``, ``(n, 1)`` or ``(n, 2)`` with zero columns to ``(n, 3)``.

    Arrays of shape ``(n, 3)`` are returned unchanged (as an array); other shapes raise.
    """
    a = np.asarray(array)
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2 or a.shape[1] > 3:
        raise ValueError(f"expected shape (n,), (n, 1), (n, 2) or (n, 3), got {a.shape}")
    if a.shape[1] == 3:
        return a
    out = np.zeros((a.shape[0], 3), dtype=np.result_type(a.dtype, np.float64)
                   if a.dtype.kind not in "fc" else a.dtype)
    out[:, : a.shape[1]] = a
    return out


def _pad_vector(name: str, values: ArrayLike, n: int, where: str) -> np.ndarray:
    a = np.asarray(values)
    if a.shape[:1] != (n,):
        raise ValueError(f"{where} {name!r}: expected {n} values along axis 0, got shape "
                         f"{a.shape}")
    if a.ndim == 2 and a.shape[1] == 2:
        return pad3(a)
    return a


def _check_cells(cells: Sequence[CellBlock], n_points: int) -> list[tuple[str, np.ndarray]]:
    if not cells:
        raise ValueError("write_frame: give at least one cell block")
    out = []
    for k, block in enumerate(cells):
        cell_type, conn = block
        c = np.asarray(conn)
        if c.ndim != 2 or c.dtype.kind not in "iu":
            raise ValueError(f"cells[{k}] ({cell_type!r}): connectivity must be a 2-D integer "
                             f"array, got shape {c.shape} dtype {c.dtype}")
        expected = _NODES_PER_CELL.get(cell_type)
        if expected is not None and c.shape[1] != expected:
            raise ValueError(f"cells[{k}]: a {cell_type!r} cell has {expected} nodes, "
                             f"connectivity has {c.shape[1]} columns")
        if c.size and (c.min() < 0 or c.max() >= n_points):
            raise ValueError(f"cells[{k}] ({cell_type!r}): point indices must lie in "
                             f"[0, {n_points}), got [{c.min()}, {c.max()}]")
        out.append((cell_type, c))
    return out


def _cell_data_blocks(name: str, values: Any, counts: Sequence[int]) -> list[np.ndarray]:
    """Accept one array per block (meshio's layout) or one array over all cells in order."""
    if isinstance(values, (list, tuple)) and len(values) == len(counts) and all(
            np.ndim(v) >= 1 for v in values) and all(
            np.shape(v)[0] == m for v, m in zip(values, counts)):
        blocks = [np.asarray(v) for v in values]
    else:
        a = np.asarray(values)
        if a.ndim == 0 or a.shape[0] != sum(counts):
            raise ValueError(f"cell_data {name!r}: expected one array per cell block with "
                             f"{list(counts)} rows, or one array of {sum(counts)} rows; got "
                             f"shape {a.shape}")
        blocks = np.split(a, np.cumsum(counts)[:-1])
    return [_pad_vector(name, b, m, "cell_data") for b, m in zip(blocks, counts)]


def write_frame(path: StrPath, points: ArrayLike, cells: Sequence[CellBlock],
                point_data: Mapping[str, ArrayLike] | None = None,
                cell_data: Mapping[str, Any] | None = None) -> Path:
    """Write one mesh with its fields as a ``.vtu`` file, atomically.

    Parameters
    ----------
    path
        Destination file (``.vtu``).
    points
        Node coordinates, shape ``(n, 1)``, ``(n, 2)`` or ``(n, 3)`` (or ``(n,)`` for 1D), m.
        Written padded with zeros to ``(n, 3)``.
    cells
        Cell blocks ``[(cell_type, connectivity), ...]`` with meshio type names, e.g.
        ``("line", (m, 2))``, ``("triangle", (m, 3))``, ``("quad", (m, 4))``.
    point_data
        Field name → array with ``n`` rows: scalars ``(n,)`` or vectors ``(n, 2|3)``; 2-column
        vectors are padded to 3.
    cell_data
        Field name → one array per cell block (meshio layout) or one array over all cells in
        block order; 2-column vectors are padded to 3.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.
    """
    import meshio

    pts = pad3(np.asarray(points, dtype=np.float64))
    n = pts.shape[0]
    blocks = _check_cells(cells, n)
    pdata = {name: _pad_vector(name, v, n, "point_data")
             for name, v in (point_data or {}).items()}
    counts = [c.shape[0] for _, c in blocks]
    cdata = {name: _cell_data_blocks(name, v, counts) for name, v in (cell_data or {}).items()}
    mesh = meshio.Mesh(pts, blocks, point_data=pdata, cell_data=cdata)
    target = Path(path)
    with atomic_path(target) as tmp:
        meshio.write(tmp, mesh, file_format="vtu")
    return target


def read_frame(path: StrPath) -> meshio.Mesh:
    """Read a ``.vtu`` (or any meshio-readable) file.

    Parameters
    ----------
    path
        The file.

    Returns
    -------
    meshio.Mesh
        Points as stored, i.e. ``(n, 3)`` for files written by :func:`write_frame`.
    """
    import meshio

    return meshio.read(Path(path))
