"""Lower convex hull of sampled energies, vectorised over a batch, and its nonconvex bridges.

Contract: given a common grid ``x`` (shape ``(n,)``, increasing) and samples ``y`` (shape
``(B, n)``, one row per batch member), :func:`lower_hull` returns the mask of hull vertices and
:func:`bridges` the hull edges that skip samples *and* lie significantly below them: these are
the nonconvex stretches of φ, each bracketing one common tangent (one transformation).

Algorithm: iterated simultaneous pruning. A sample strictly above the chord of its current
alive neighbours is never a vertex of the lower hull (a vertex lies on a supporting line, which
is below every chord around it), so all such samples can be removed at once; the neighbours of
removed samples are re-tested until nothing changes. The alive samples are kept as a doubly
linked list over the flattened ``(B, n)`` array (the two ends of every row are never removed, so
links never cross rows); after the first full sweep only the neighbours of removed samples are
re-tested, so the cost is ``O(B n)`` plus ``O(number removed)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["lower_hull", "bridges", "Bridges"]

#: Alive samples re-tested on each side of a gap per round (peels long convex stretches fast).
WINDOW = 8

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


def lower_hull(x: FloatArray, y: FloatArray) -> NDArray[np.bool_]:
    """Mask of the lower-convex-hull vertices of the points ``(x, y[b])`` for every row ``b``.

    Parameters
    ----------
    x
        Shape ``(n,)``, strictly increasing, ``n ≥ 2``.
    y
        Shape ``(B, n)``, finite.

    Returns
    -------
    Boolean mask of shape ``(B, n)``; the first and last sample of each row are always vertices.
    Samples exactly on a chord (collinear) may be kept or dropped; either gives the same hull.
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.atleast_2d(np.asarray(y, dtype=np.float64))
    B, n = y.shape
    alive2 = np.ones((B, n), dtype=bool)
    if n <= 2:
        return alive2
    margin = 4 * np.finfo(float).eps
    scale = np.max(np.abs(y), axis=1, keepdims=True) + np.finfo(float).tiny
    # first sweep on slices (cheap, O(B n)): each sample against its two grid neighbours
    t0 = ((x[1:-1] - x[:-2]) / (x[2:] - x[:-2]))[None, :]
    alive2[:, 1:-1] = y[:, 1:-1] <= y[:, :-2] + t0 * (y[:, 2:] - y[:, :-2]) + margin * scale
    alive = alive2.ravel()
    yf = y.ravel()
    removed = np.flatnonzero(~alive)
    if not removed.size:
        return alive2
    N = B * n
    itype = np.int32 if N < 2**31 - 2 else np.intp
    prv = np.arange(-1, N - 1, dtype=itype)
    nxt = np.arange(1, N + 1, dtype=itype)
    sc = scale[:, 0]
    mark = np.zeros(N, dtype=bool)
    alive[removed] = True  # re-marked below, uniformly for every round
    while removed.size:
        alive[removed] = False
        # runs of consecutive removed samples: link the alive sample before each run to the
        # alive sample after it
        starts = removed[alive[prv[removed]]]
        ends = removed[alive[nxt[removed]]]
        left, right = prv[starts].astype(np.intp), nxt[ends].astype(np.intp)
        nxt[left] = right
        prv[right] = left
        # candidates: up to WINDOW alive samples on each side of every gap, each tested against
        # the chord from its outer neighbour to the sample across the gap (any two samples
        # around a point prove it is no vertex, alive or not)
        cands, partners, sides = [], [], []
        k_left, k_right = left, right
        for _ in range(WINDOW):
            ok_l = (k_left % n) > 0
            ok_r = (k_right % n) < n - 1
            if not (ok_l.any() or ok_r.any()):
                break
            cands += [k_left[ok_l], k_right[ok_r]]
            partners += [right[ok_l], left[ok_r]]
            sides += [np.zeros(ok_l.sum(), bool), np.ones(ok_r.sum(), bool)]
            k_left = np.where(ok_l, prv[k_left], k_left)[ok_l]
            right, left_kept = right[ok_l], left
            k_right = np.where(ok_r, nxt[k_right], k_right)[ok_r]
            left = left_kept[ok_r]
        cand = np.concatenate(cands)
        partner = np.concatenate(partners)
        right_side = np.concatenate(sides)
        outer = np.where(right_side, nxt[cand], prv[cand]).astype(np.intp)
        p = np.where(right_side, partner, outer)
        q = np.where(right_side, outer, partner)
        xc, xp, xq = x[cand % n], x[p % n], x[q % n]
        chord = yf[p] + (xc - xp) / (xq - xp) * (yf[q] - yf[p])
        hit = yf[cand] > chord + margin * sc[cand // n]
        mark[cand[hit & alive[cand]]] = True
        removed = np.flatnonzero(mark) if cand.size > N // 64 else np.unique(cand[mark[cand]])
        mark[removed] = False
    return alive.reshape(B, n)


@dataclass(frozen=True)
class Bridges:
    """Significant hull bridges, one row per bridge, sorted by row then by position.

    Attributes
    ----------
    row
        Batch row of each bridge, shape ``(k,)``.
    left, right
        Sample indices of the two hull vertices the bridge joins (``left < right − 1``).
    depth
        Largest height of a skipped sample above the bridge, in the units of ``y`` (Pa).
    """

    row: IntArray
    left: IntArray
    right: IntArray
    depth: FloatArray


def bridges(x: FloatArray, y: FloatArray, alive: NDArray[np.bool_],
            rel_tol: float = 1e-11) -> Bridges:
    """Hull edges that skip samples lying more than ``rel_tol·max|y|`` above them.

    Parameters
    ----------
    x, y
        The samples given to :func:`lower_hull`, shapes ``(n,)`` and ``(B, n)``.
    alive
        Its vertex mask, shape ``(B, n)``.
    rel_tol
        Depth threshold relative to the row's largest ``|y|``: shallower bridges are round-off
        (a convex φ sampled in floating point), not transformations.
    """
    y = np.atleast_2d(np.asarray(y, dtype=np.float64))
    B, n = y.shape
    flat = alive.ravel()
    vertices = np.flatnonzero(flat)
    skipped = np.flatnonzero(~flat)
    empty = np.zeros(0, dtype=np.intp)
    if not skipped.size:
        return Bridges(empty, empty, empty, np.zeros(0))
    # the hull vertices around each skipped sample (the row ends are vertices, so both exist
    # in the same row)
    pos = np.searchsorted(vertices, skipped)
    p, q = vertices[pos - 1], vertices[pos]
    yf = y.ravel()
    xs, xp, xq = x[skipped % n], x[p % n], x[q % n]
    depth = yf[skipped] - (yf[p] + (xs - xp) / (xq - xp) * (yf[q] - yf[p]))
    # one bridge per distinct left vertex; skipped samples are sorted, so groups are contiguous
    new = np.flatnonzero(np.r_[True, pos[1:] != pos[:-1]])
    seg = np.maximum.reduceat(depth, new)
    left_flat = p[new]
    right_flat = q[new]
    row, left = np.divmod(left_flat, n)
    right = right_flat - row * n
    tol = rel_tol * np.max(np.abs(y), axis=1)
    keep = seg > tol[row]
    return Bridges(row[keep], left[keep], right[keep], seg[keep])
