"""Pressure drops in a press curve: the nucleation overshoot and other transients.

The quasi-static model's ram pressure never decreases in a loading. A measured or simulated
curve can drop: at nucleation (a column without a seed stays on the L branch beyond ``p_t``,
up to about the L spinodal, then the pressure falls as the first H layer forms) and when the
front reaches the bottom (the diffuse interface leaves). :func:`find_transients` finds every
drop larger than ``drop`` (relative to the running maximum) and returns

- ``metastable``: the points before the first drop, up to ``(1 − drop)`` times its peak, fitted
  with the L branch alone (a column that has not nucleated; identical to the convexified model
  below ``p_t``). The last few per cent below the peak are left out: there the L branch
  softens toward its spinodal and rate effects (viscous stress) are largest;
- ``excluded``: the points of each transient, left out of the fit. For the first drop, from
  there to where the pressure is back at the peak: after that the front has consumed the L
  material that the overshoot compacted and that wall friction and the friction resistance
  held, and the column is in the quasi-static state again (measured on the column: within
  0.2 % of the model from there on). For later drops, from the peak to the recovery.

Both masks depend on the data only, so the least-squares objective stays smooth.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..energy.base import FloatArray

__all__ = ["Transients", "find_transients"]


@dataclass(frozen=True)
class Transients:
    """Masks over a curve's points (see the module docstring) and the drops found."""

    metastable: np.ndarray
    excluded: np.ndarray
    drops: list[tuple[int, int]]  # (peak index, recovery index) of each drop

    def to_dict(self) -> dict[str, object]:
        """Counts and the index ranges, for JSON."""
        return {"metastable_points": int(self.metastable.sum()),
                "excluded_points": int(self.excluded.sum()),
                "drops": [list(x) for x in self.drops]}


def find_transients(p: FloatArray, drop: float = 0.05) -> Transients:
    """Masks of the nucleation overshoot and later drops of a ram-pressure series ``p``.

    Parameters
    ----------
    p
        Ram pressure, Pa, in loading order.
    drop
        Smallest relative fall below the running maximum that counts as a drop (keep it well
        above the noise); ``0`` or less: no transients (all points quasi-static).
    """
    n = p.size
    metastable = np.zeros(n, bool)
    excluded = np.zeros(n, bool)
    drops: list[tuple[int, int]] = []
    if drop <= 0:
        return Transients(metastable, excluded, drops)
    start = 0
    first = True
    while start < n:
        runmax = np.maximum.accumulate(p[start:])
        fall = np.flatnonzero(p[start:] < (1 - drop) * runmax)
        if fall.size == 0:
            break
        j = start + int(fall[0])
        i = start + int(np.argmax(p[start:j]))  # the peak
        back = np.flatnonzero(p[j:] >= p[i])
        k = j + int(back[0]) if back.size else n
        if first:
            r = int(np.flatnonzero(p[:i + 1] >= (1 - drop) * p[i])[0])
            metastable[:r] = True
            excluded[r:k] = True
            first = False
        else:
            excluded[i:k] = True
        drops.append((i, k))
        start = k
    return Transients(metastable, excluded, drops)
