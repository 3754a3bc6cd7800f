"""Memo of the Maxwell construction within one run: :func:`memo` as a context manager.

:func:`phasefront.run` needs the same energy's Maxwell data in the scene checks, the pressure
scale and the model (four constructions of ~6 ms each for one result). Inside ``with memo():``
:func:`~.construct.maxwell` computes each ``(energy object, arguments)`` once and returns the
same :class:`~.result.MaxwellResult` (frozen) — or raises the same error — on later calls.
The memo keys on the energy's identity and holds a reference to it for the block, so no other
object can take its id; it is per context (:mod:`contextvars`: threads do not share it), and
nothing is kept after the block.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from contextvars import ContextVar
from typing import Any

__all__ = ["memo", "active"]

_MEMO: ContextVar[dict[Any, tuple[Any, Any, bool]] | None] = ContextVar("maxwell_memo",
                                                                        default=None)


@contextlib.contextmanager
def memo() -> Iterator[None]:
    """Memoise :func:`~.construct.maxwell` inside the block (nested blocks share the outer
    memo)."""
    if _MEMO.get() is not None:
        yield
        return
    token = _MEMO.set({})
    try:
        yield
    finally:
        _MEMO.reset(token)


def active() -> dict[Any, tuple[Any, Any, bool]] | None:
    """The memo of the enclosing :func:`memo` block: key → ``(energy, value or error,
    is_error)``; ``None`` outside one."""
    return _MEMO.get()
