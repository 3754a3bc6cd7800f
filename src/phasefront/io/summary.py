"""Run summaries as strict JSON, written atomically.

:func:`to_jsonable` turns the usual result contents into JSON types: NumPy scalars become Python
numbers, arrays become (nested) lists, tuples lists, paths strings, dataclasses dicts, mapping keys
strings. JSON has no NaN or infinity, so each non-finite float becomes ``null`` and its location
(``"key.sub[3]"``) is listed under the top-level key ``"_nonfinite"`` together with its value
(``"nan"``, ``"inf"``, ``"-inf"``): nothing is lost silently and any JSON reader can load it.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .atomic import StrPath, atomic_write_text

__all__ = ["NONFINITE_KEY", "read_summary", "to_jsonable", "write_summary"]

NONFINITE_KEY = "_nonfinite"
"""Top-level key listing where non-finite floats were replaced by ``null``."""


def _child(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def to_jsonable(obj: Any, where: str = "",
                nonfinite: dict[str, str] | None = None) -> Any:
    """Convert ``obj`` to JSON types, replacing non-finite floats by ``None``.

    Parameters
    ----------
    obj
        Nested dicts, lists, tuples, NumPy arrays and scalars, numbers, strings, paths,
        dataclass instances, ``None``.
    where
        Location of ``obj`` used in ``nonfinite`` keys and error messages.
    nonfinite
        If given, filled with location → ``"nan" | "inf" | "-inf"`` for every replaced float.

    Returns
    -------
    Any
        An object :func:`json.dumps` accepts with ``allow_nan=False``.

    Raises
    ------
    TypeError
        For values with no sensible JSON form (e.g. complex numbers); the message names the
        location.
    """
    if nonfinite is None:
        nonfinite = {}
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, np.generic):
        obj = obj.item()
        if isinstance(obj, bytes):
            obj = obj.decode("utf-8", "replace")
        return to_jsonable(obj, where, nonfinite)
    if isinstance(obj, int):
        return int(obj)
    if isinstance(obj, float):
        if math.isfinite(obj):
            return float(obj)
        nonfinite[where or "<root>"] = "nan" if math.isnan(obj) else (
            "inf" if obj > 0 else "-inf")
        return None
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind not in "biufUS?":
            raise TypeError(f"{where or '<root>'}: cannot write a {obj.dtype} array as JSON")
        if obj.ndim == 0:
            return to_jsonable(obj[()], where, nonfinite)
        return [to_jsonable(v, f"{where}[{i}]", nonfinite) for i, v in enumerate(obj)]
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        obj = {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}
    if isinstance(obj, Mapping):
        return {str(k): to_jsonable(v, _child(where, str(k)), nonfinite) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, set, frozenset)):
        items = sorted(obj, key=repr) if isinstance(obj, (set, frozenset)) else obj
        return [to_jsonable(v, f"{where}[{i}]", nonfinite) for i, v in enumerate(items)]
    raise TypeError(f"{where or '<root>'}: cannot write {type(obj).__name__} as JSON")


def write_summary(path: StrPath, data: Mapping[str, Any]) -> Path:
    """Write ``data`` as indented strict JSON, atomically.

    Parameters
    ----------
    path
        Destination ``.json`` file.
    data
        The summary; converted with :func:`to_jsonable`. If any float is NaN or infinite, it is
        written as ``null`` and the top-level key ``"_nonfinite"`` maps each location to its
        value (``{"front.speed": "nan"}``).

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    ValueError
        If ``data`` already has a ``"_nonfinite"`` key.
    TypeError
        If a value cannot be converted (message names its location).
    """
    if NONFINITE_KEY in data:
        raise ValueError(f"write_summary: {NONFINITE_KEY!r} is reserved for the list of "
                         "non-finite values; rename that key")
    nonfinite: dict[str, str] = {}
    out = to_jsonable(dict(data), "", nonfinite)
    if nonfinite:
        out[NONFINITE_KEY] = nonfinite
    text = json.dumps(out, indent=2, allow_nan=False, ensure_ascii=False) + "\n"
    return atomic_write_text(path, text)


def read_summary(path: StrPath) -> dict[str, Any]:
    """Read a JSON summary (``null`` stays ``None``; see the ``"_nonfinite"`` key)."""
    p = Path(path)
    try:
        return dict(json.loads(p.read_text(encoding="utf-8")))
    except json.JSONDecodeError as exc:
        raise ValueError(f"{p}: not valid JSON ({exc})") from exc
