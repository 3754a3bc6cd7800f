"""Atomic file replacement: a file is either its old content or its complete new content.

Every file phasefront writes goes through :func:`atomic_path` (or the two helpers built on it).
The data go to a temporary sibling in the same directory, are ``fsync``-ed, and are then moved
onto the target with :func:`os.replace`, which is atomic on POSIX and Windows within one file
system. If the writer raises, or the process dies, the target keeps its previous content and the
temporary is removed (or, after a hard kill, left behind as a hidden ``.<name>.*.tmp<suffix>``).
"""

from __future__ import annotations

import contextlib
import os
import secrets
from collections.abc import Iterator
from pathlib import Path

__all__ = ["atomic_path", "atomic_write_bytes", "atomic_write_text"]

StrPath = str | os.PathLike[str]


def _temporary_sibling(path: Path) -> Path:
    """A fresh hidden name next to ``path`` that keeps its suffix (format sniffers need it)."""
    return path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp{path.suffix}")


def _fsync_file(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_directory(directory: Path) -> None:
    """Persist the rename itself; best effort (not possible on every platform)."""
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_path(path: StrPath) -> Iterator[Path]:
    """Yield a temporary sibling path that replaces ``path`` when the block succeeds.

    The caller writes a complete file at the yielded path (with any writer, e.g. meshio). On
    normal exit the file is ``fsync``-ed and moved onto ``path`` with :func:`os.replace`; if the
    block raises, the temporary is deleted and ``path`` is left untouched.

    Parameters
    ----------
    path
        Final destination. Its parent directory is created if missing.

    Yields
    ------
    Path
        Where to write; same directory and same suffix as ``path``.

    Raises
    ------
    FileNotFoundError
        If the block exits normally without having created the temporary file.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = _temporary_sibling(target)
    try:
        yield tmp
        if not tmp.exists():
            raise FileNotFoundError(f"atomic write to {target}: nothing was written at {tmp}")
        _fsync_file(tmp)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise
    _fsync_directory(target.parent)


def atomic_write_bytes(path: StrPath, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically.

    Parameters
    ----------
    path
        Destination file.
    data
        Complete new content.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.
    """
    target = Path(path)
    with atomic_path(target) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(data)
    return target


def atomic_write_text(path: StrPath, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically (newlines written as given, no translation).

    Parameters
    ----------
    path
        Destination file.
    text
        Complete new content.
    encoding
        Text encoding.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.
    """
    return atomic_write_bytes(path, text.encode(encoding))
