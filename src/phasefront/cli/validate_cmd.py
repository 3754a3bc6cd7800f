"""``phasefront validate SCENE.toml``: check a scene file; ``--keys``: list every scene key."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from .common import load_scene

__all__ = ["register", "run"]

EPILOG = """\
A valid scene prints 'OK: FILE' and the resolved scene (every key, defaults filled in) as TOML.
An invalid one prints one line naming the key, e.g.
  phasefront: error: material.viscosity: must be > 0, got -1
and exits with status 2.

examples:
  phasefront validate scenes/wall_friction_column.toml
  phasefront validate --keys
  phasefront validate --keys --markdown > docs/scene_keys.md"""


def register(subparsers: Any) -> None:
    """Add the ``validate`` sub-parser."""
    p = subparsers.add_parser(
        "validate", help="check a scene file, or list every scene key", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Validate SCENE.toml and print the resolved scene, or with --keys print "
        "the table of every scene key with its default, unit and meaning.")
    p.add_argument("scene", metavar="SCENE.toml", nargs="?", help="scene file")
    p.add_argument("--keys", action="store_true", help="print the table of all scene keys")
    p.add_argument("--markdown", action="store_true", help="with --keys: a Markdown table")
    p.add_argument("--brief", action="store_true", help="print only 'OK: FILE'")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``phasefront validate``."""
    if args.keys:
        from ..scenes.docs import key_table

        print(key_table(markdown=args.markdown))
        if args.scene is None:
            return 0
    if args.scene is None:
        raise ValueError("give a SCENE.toml to validate, or --keys")
    scene = load_scene(args.scene)
    from ..scenes import validate_physics

    validate_physics(scene)  # the checks that need the energy's Maxwell data
    from ..scenes.physics import excessive_shear_modulus, missing_nucleation_site, unstressed_start

    for text in (missing_nucleation_site(scene), unstressed_start(scene),
                 excessive_shear_modulus(scene)):
        if text is not None:
            print(f"warning: {text}", file=sys.stderr)
    print(f"OK: {args.scene}")
    if not args.brief:
        print(scene.to_toml(), end="")
    return 0
