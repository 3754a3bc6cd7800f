"""The table of every scene key — dotted name, default, unit, documentation — generated from the
section dataclasses (:data:`~phasefront.scenes.SECTIONS`, :func:`~phasefront.scenes.fields.describe`).

``phasefront validate --keys`` prints :func:`key_table`; ``key_table(markdown=True)`` is the
README/documentation version. Nothing here is typed twice: a new key appears as soon as it is
declared in :mod:`phasefront.scenes.sections`.
"""

from __future__ import annotations

from typing import Any

from .fields import describe
from .sections import SECTIONS

__all__ = ["key_rows", "key_table", "format_default"]


def format_default(value: Any) -> str:
    """A default as it would be written in TOML (``none`` when the key is optional)."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {format_default(v)}" for k, v in value.items()) + "}"
    return repr(value)


def key_rows() -> list[tuple[str, str, str, str]]:
    """``(dotted key, default, unit, doc)`` for every key of every section, in file order."""
    rows: list[tuple[str, str, str, str]] = []
    for name, cls in SECTIONS.items():
        for dotted, default, unit, doc in describe(cls, name):
            rows.append((dotted, format_default(default), unit or "–", doc))
    return rows


def key_table(markdown: bool = False) -> str:
    """All scene keys as plain aligned text (default) or a Markdown table."""
    rows = key_rows()
    if markdown:
        lines = ["| key | default | unit | meaning |", "|---|---|---|---|"]
        lines += [f"| `{k}` | `{d}` | {u} | {doc.replace('|', '/')} |" for k, d, u, doc in rows]
        return "\n".join(lines)
    wk = max(len(r[0]) for r in rows)
    wd = min(24, max(len(r[1]) for r in rows))
    wu = max(len(r[2]) for r in rows)
    return "\n".join(f"{k:<{wk}}  {d:<{wd}}  {u:<{wu}}  {doc}" for k, d, u, doc in rows)
