"""Time-series storage: scalar diagnostics per step, kept in memory, flushed as one CSV.

The CSV has one header line (the column names, comma-separated) and one line per row. Floats are
written as ``repr(float)``, the shortest string that reads back to the same double, so
:func:`read_history` returns them bit-exactly (NaN and ±inf included). Rows are formatted when
appended (≈ 8 µs per 8-column row); each :meth:`HistoryWriter.flush` then only joins and rewrites
the whole file atomically (≈ 5 ms for 10⁴ rows × 8 columns), so the file on disk is always a
complete, readable prefix of the run. How often to flush is the caller's choice.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from .atomic import StrPath, atomic_write_text

__all__ = ["HistoryWriter", "read_history"]


def _format(value: float) -> str:
    return repr(value)


class HistoryWriter:
    """Accumulate rows of floats and write them as a CSV file.

    Parameters
    ----------
    path
        Destination ``.csv`` file.
    columns
        Column names, in order; must be unique, non-empty and contain no comma or newline.

    Examples
    --------
    >>> h = HistoryWriter("history.csv", ["t", "front"])  # doctest: +SKIP
    >>> h.append({"t": 0.0, "front": 1.0}); h.append([0.1, 0.98]); h.flush()  # doctest: +SKIP
    """

    def __init__(self, path: StrPath, columns: Sequence[str]) -> None:
        cols = [str(c) for c in columns]
        if not cols:
            raise ValueError("HistoryWriter: give at least one column name")
        if len(set(cols)) != len(cols):
            raise ValueError(f"HistoryWriter: column names must be unique, got {cols}")
        bad = [c for c in cols if not c or any(ch in c for ch in ",\n\r\"")]
        if bad:
            raise ValueError(f"HistoryWriter: column names must be non-empty without , \" or "
                             f"newlines, got {bad}")
        self.path = Path(path)
        self.columns: tuple[str, ...] = tuple(cols)
        self._index = {c: i for i, c in enumerate(cols)}
        self._lines: list[str] = []

    @classmethod
    def resume(cls, path: StrPath, *, time_column: str | None = None,
               after_time: float | None = None) -> HistoryWriter:
        """Reopen an existing history so that a resumed run appends to it.

        Parameters
        ----------
        path
            A CSV written by :class:`HistoryWriter`.
        time_column, after_time
            If both are given, rows whose ``time_column`` value is ``>= after_time`` are dropped
            (they belong to the part of the run that is about to be recomputed).

        Returns
        -------
        HistoryWriter
            Holding the kept rows exactly as written; nothing is rewritten until :meth:`flush`.
        """
        data = read_history(path)
        writer = cls(path, list(data))
        keep = np.ones(len(next(iter(data.values()))), dtype=bool)
        if (time_column is None) != (after_time is None):
            raise ValueError("HistoryWriter.resume: give both time_column and after_time, "
                             "or neither")
        if time_column is not None and after_time is not None:
            if time_column not in data:
                raise ValueError(f"{path}: no column {time_column!r}; columns are {list(data)}")
            keep = ~(data[time_column] >= after_time)
        lines = Path(path).read_text(encoding="utf-8").splitlines()[1:]
        writer._lines = [ln for ln, k in zip([ln for ln in lines if ln], keep) if k]
        return writer

    def __len__(self) -> int:
        return len(self._lines)

    def append(self, row: Mapping[str, float] | Sequence[float]) -> None:
        """Add one row.

        Parameters
        ----------
        row
            Either a mapping with exactly the column names as keys, or a sequence of
            ``len(columns)`` numbers in column order. Values are converted with ``float``.

        Raises
        ------
        ValueError
            If keys or length do not match the columns.
        """
        if isinstance(row, Mapping):
            if row.keys() != self._index.keys():
                missing = [c for c in self.columns if c not in row]
                extra = [k for k in row if k not in self._index]
                raise ValueError(f"HistoryWriter row: missing columns {missing}, "
                                 f"unknown columns {extra}")
            values = [row[c] for c in self.columns]
        else:
            values = list(row)
            if len(values) != len(self.columns):
                raise ValueError(f"HistoryWriter row: expected {len(self.columns)} values "
                                 f"({', '.join(self.columns)}), got {len(values)}")
        self._lines.append(",".join(_format(float(v)) for v in values))

    def rows(self) -> dict[str, np.ndarray]:
        """Return the rows accumulated so far, one float64 array per column."""
        return _parse(self.columns, self._lines)

    def flush(self) -> Path:
        """Rewrite the whole CSV atomically with every row so far.

        Returns
        -------
        Path
            The CSV path.
        """
        text = ",".join(self.columns) + "\n"
        if self._lines:
            text += "\n".join(self._lines) + "\n"
        return atomic_write_text(self.path, text)


def _parse(columns: Sequence[str], lines: Sequence[str]) -> dict[str, np.ndarray]:
    data = np.empty((len(lines), len(columns)), dtype=np.float64)
    for i, line in enumerate(lines):
        fields = line.split(",")
        if len(fields) != len(columns):
            raise ValueError(f"row {i + 1}: expected {len(columns)} fields, got {len(fields)}")
        data[i] = [float(f) for f in fields]
    return {c: data[:, j].copy() for j, c in enumerate(columns)}


def read_history(path: StrPath) -> dict[str, np.ndarray]:
    """Read a CSV written by :class:`HistoryWriter`.

    Parameters
    ----------
    path
        The ``.csv`` file.

    Returns
    -------
    dict
        Column name → float64 array of shape ``(n_rows,)``, in file column order.

    Raises
    ------
    ValueError
        If the file is empty or a row has the wrong number of fields (message names the path).
    """
    p = Path(path)
    lines = p.read_text(encoding="utf-8").splitlines()
    if not lines or not lines[0]:
        raise ValueError(f"{p}: empty history file (no header line)")
    columns = lines[0].split(",")
    try:
        return _parse(columns, [ln for ln in lines[1:] if ln])
    except ValueError as exc:
        raise ValueError(f"{p}: {exc}") from exc

