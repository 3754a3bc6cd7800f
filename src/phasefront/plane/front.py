"""Front tracking in 2D: the depth of the H layer below the ram along vertical lines.

Along each vertical line of reference nodes (structured meshes), or of points sampled by
linear interpolation (unstructured meshes), the front is the first level crossing of
``θ = (λ_L + λ_H)/2`` met from the ram face downward (``θ`` the micromorphic stretch, a
smooth nodal version of ``J``). Its depth is measured in the **current** configuration:
``(H + u_y(ram)) − (Y_f + u_y(Y_f))``; 0 where the material at the ram is not H, the current
column length where the whole line is H. :func:`front_positions` also returns the reference
depth ``H − Y_f``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .mesh import PlaneMesh

__all__ = ["front_depths", "front_positions", "line_front"]

FloatArray = NDArray[np.float64]


def line_front(y: FloatArray, uy: FloatArray, theta: FloatArray, threshold: float) -> float:
    """Current depth of the front on one line (``y`` increasing, ram at ``y[-1]``), m."""
    return line_front_both(y, uy, theta, threshold)[0]


def line_front_both(y: FloatArray, uy: FloatArray, theta: FloatArray,
                    threshold: float) -> tuple[float, float]:
    """``(current depth, reference depth)`` of the front on one line, m."""
    top = y[-1] + uy[-1]
    h = theta < threshold
    if not h[-1]:
        return 0.0, 0.0
    above = np.flatnonzero(~h)
    if above.size == 0:
        return float(top - (y[0] + uy[0])), float(y[-1] - y[0])
    j = int(above[-1])  # last L node below the H layer; j + 1 is H
    t0, t1 = theta[j], theta[j + 1]
    s = (t0 - threshold) / (t0 - t1)
    yf = y[j] + s * (y[j + 1] - y[j])
    uf = uy[j] + s * (uy[j + 1] - uy[j])
    return float(top - (yf + uf)), float(y[-1] - yf)


def front_depths(mesh: PlaneMesh, u: FloatArray, theta: FloatArray, threshold: float) -> FloatArray:
    """Current depth of the front along each vertical line (see module docstring), m."""
    return front_positions(mesh, u, theta, threshold)[0]


def _line_sampler(mesh: PlaneMesh) -> tuple[FloatArray, FloatArray, Any]:
    """Vertical sample lines of an unstructured mesh and the sparse linear-interpolation
    matrix from nodal values to their points (Delaunay of the nodes; NaN rows outside),
    cached on the mesh object."""
    cached = getattr(mesh, "_line_sampler", None)
    if cached is not None and cached[2].shape[1] == mesh.n_nodes:
        return cached  # type: ignore[no-any-return]
    import scipy.sparse as sp
    from scipy.spatial import Delaunay

    n_lines = max(4, int(np.sqrt(mesh.n_nodes)))
    xs = np.linspace(mesh.points[:, 0].min(), mesh.points[:, 0].max(), n_lines + 2)[1:-1]
    ys = np.linspace(0.0, mesh.height, 4 * n_lines + 1)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    q = np.column_stack([X.ravel(), Y.ravel()])
    tri = Delaunay(mesh.points)
    simplex = tri.find_simplex(q)
    inside = simplex >= 0
    T = tri.transform[simplex[inside]]
    b2 = np.einsum("nij,nj->ni", T[:, :2], q[inside] - T[:, 2])
    bary = np.column_stack([b2, 1.0 - b2.sum(1)])
    rows = np.repeat(np.flatnonzero(inside), 3)
    cols = tri.simplices[simplex[inside]].ravel()
    W = sp.csr_matrix((bary.ravel(), (rows, cols)), shape=(len(q), mesh.n_nodes))
    outside = np.flatnonzero(~inside)
    if outside.size:  # mark rows outside the hull: a NaN weight on node 0
        W = W + sp.csr_matrix((np.full(outside.size, np.nan), (outside, np.zeros_like(outside))),
                              shape=W.shape)
    out = (xs, ys, W)
    mesh._line_sampler = out  # type: ignore[attr-defined]
    return out


def front_positions(mesh: PlaneMesh, u: FloatArray, theta: FloatArray,
                    threshold: float) -> tuple[FloatArray, FloatArray]:
    """Current and reference depths of the front along each vertical line, m (arrays of the
    same length: one per node line of a structured mesh, sampled lines otherwise)."""
    if mesh.grid is not None:
        g = mesh.grid
        y = mesh.points[g[0], 1]
        both = np.array([line_front_both(y, u[col, 1], theta[col], threshold) for col in g])
        return both[:, 0], both[:, 1]
    xs, ys, W = _line_sampler(mesh)
    n_lines = len(xs)
    vals = (W @ np.column_stack([u[:, 1], theta])).reshape(n_lines, len(ys), 2)
    out = []
    for i in range(n_lines):
        ok = np.isfinite(vals[i, :, 0])
        if ok.sum() >= 2:
            out.append(line_front_both(ys[ok], vals[i, ok, 0], vals[i, ok, 1], threshold))
    arr = np.asarray(out) if out else np.zeros((1, 2))
    return arr[:, 0], arr[:, 1]
