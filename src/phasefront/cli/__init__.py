"""Command-line interface: ``phasefront <command> ...``.

Each command module in :data:`COMMANDS` has ``register(subparsers)``, which adds its
sub-parser and sets ``func(args) -> int``. User errors (:class:`ValueError`) print one line
``phasefront: error: ...`` to stderr and exit with status 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

__all__ = ["main", "build_parser", "COMMANDS"]

#: Command modules (in this package), each with ``register(subparsers)``.
COMMANDS: list[str] = ["maxwell_cmd", "demo_cmd"]


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every command's sub-parser."""
    from .. import __version__

    parser = argparse.ArgumentParser(
        prog="phasefront",
        description="Two-phase densification of granular aggregates (Gioia & Cuitiño).")
    parser.add_argument("--version", action="version", version=f"phasefront {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status (0 success, 2 user error)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(args.func(args) or 0)
    except ValueError as exc:
        print(f"phasefront: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
