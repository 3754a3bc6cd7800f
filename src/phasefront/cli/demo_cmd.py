"""``phasefront demo`` (temporary): the Maxwell construction of the default RingBuckling energy,
printed and written to ``DIR/maxwell.json`` and ``DIR/maxwell.png``. To be replaced by the
simulation demo."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ..common_tangent import maxwell
from ..energy import RingBuckling
from .maxwell_cmd import format_result, result_dict

__all__ = ["register", "run"]

RHO0 = 950.0


def register(subparsers: Any) -> None:
    """Add the ``demo`` sub-parser."""
    p = subparsers.add_parser("demo", help="Maxwell construction of the default energy")
    p.add_argument("--out", default="out/demo", metavar="DIR", help="output directory")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``phasefront demo``."""
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    r = maxwell(RingBuckling())
    print("RingBuckling() defaults:")
    print(format_result(r, RHO0))
    (out / "maxwell.json").write_text(json.dumps(result_dict(r, RHO0), indent=2) + "\n")
    import matplotlib

    matplotlib.use("Agg")
    from ..viz.maxwell_plot import plot_maxwell

    fig = plot_maxwell(r)
    fig.savefig(out / "maxwell.png", dpi=120)
    import matplotlib.pyplot as plt

    plt.close(fig)
    print(f"wrote {out / 'maxwell.json'} and {out / 'maxwell.png'}")
    return 0
