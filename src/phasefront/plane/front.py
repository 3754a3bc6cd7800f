"""Front tracking in 2D: the depth of the H layer below the ram along vertical lines.

Along each vertical line of reference nodes (structured meshes), or of points sampled by
linear interpolation (unstructured meshes), the front is the first level crossing of
``θ = (λ_L + λ_H)/2`` met from the ram face downward (``θ`` the micromorphic stretch, a
smooth nodal version of ``J``). Its depth is measured in the **current** configuration:
``(H + u_y(ram)) − (Y_f + u_y(Y_f))``; 0 where the material at the ram is not H, the current
column length where the whole line is H.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .mesh import PlaneMesh

__all__ = ["front_depths", "line_front"]

FloatArray = NDArray[np.float64]


def line_front(y: FloatArray, uy: FloatArray, theta: FloatArray, threshold: float) -> float:
    """Current depth of the front on one line (``y`` increasing, ram at ``y[-1]``), m."""
    top = y[-1] + uy[-1]
    h = theta < threshold
    if not h[-1]:
        return 0.0
    above = np.flatnonzero(~h)
    if above.size == 0:
        return float(top - (y[0] + uy[0]))
    j = int(above[-1])  # last L node below the H layer; j + 1 is H
    t0, t1 = theta[j], theta[j + 1]
    s = (t0 - threshold) / (t0 - t1)
    yf = y[j] + s * (y[j + 1] - y[j])
    uf = uy[j] + s * (uy[j + 1] - uy[j])
    return float(top - (yf + uf))


def front_depths(mesh: PlaneMesh, u: FloatArray, theta: FloatArray, threshold: float) -> FloatArray:
    """Depth of the front along each vertical line (see module docstring), m."""
    if mesh.grid is not None:
        g = mesh.grid
        y = mesh.points[g[0], 1]
        return np.array([line_front(y, u[col, 1], theta[col], threshold) for col in g])
    from scipy.interpolate import LinearNDInterpolator

    n_lines = max(4, int(np.sqrt(mesh.n_nodes)))
    xs = np.linspace(mesh.points[:, 0].min(), mesh.points[:, 0].max(), n_lines + 2)[1:-1]
    ys = np.linspace(0.0, mesh.height, 4 * n_lines + 1)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    interp = LinearNDInterpolator(mesh.points, np.column_stack([u[:, 1], theta]))
    vals = interp(np.column_stack([X.ravel(), Y.ravel()])).reshape(n_lines, len(ys), 2)
    out = []
    for i in range(n_lines):
        ok = np.isfinite(vals[i, :, 0])
        if ok.sum() >= 2:
            out.append(line_front(ys[ok], vals[i, ok, 0], vals[i, ok, 1], threshold))
    return np.asarray(out) if out else np.zeros(1)
