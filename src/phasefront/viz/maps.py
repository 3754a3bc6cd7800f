"""Figures of parameter maps: a quantity of :func:`phasefront.sweeps.maxwell_map` (e.g. ``p_t``)
over two energy parameters. Matplotlib is imported inside :func:`plot_map` only."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..sweeps import MaxwellMap

__all__ = ["plot_map", "LABELS"]

#: Axis and colour-bar labels of the map quantities.
LABELS: dict[str, str] = {
    "p_t": "transformation pressure p_t (Pa)",
    "lam_L": "λ_L",
    "lam_H": "λ_H",
    "p_spinodal_L": "L spinodal pressure (Pa)",
    "p_spinodal_H": "H spinodal pressure (Pa)",
}


def plot_map(m: MaxwellMap, quantity: str = "p_t", ax: Any = None, contours: int = 8,
             cmap: str = "viridis") -> Any:
    """Colour map of one quantity of a two-parameter :class:`~phasefront.sweeps.MaxwellMap`.

    Parameters
    ----------
    m
        A map over exactly two parameters (first on the horizontal axis).
    quantity
        ``"p_t"`` (default), ``"lam_L"``, ``"lam_H"``, ``"p_spinodal_L"`` or ``"p_spinodal_H"``;
        or ``"jump"`` for ``λ_L − λ_H``. Points without a transformation (NaN) stay blank.
    ax
        Matplotlib axes to draw into; a new figure otherwise.
    contours
        Number of labelled contour lines drawn over the colours (0: none).
    cmap
        Matplotlib colour map name.

    Returns
    -------
    The matplotlib figure.
    """
    import matplotlib.pyplot as plt

    if len(m.names) != 2:
        raise ValueError(f"plot_map needs a map over two parameters, got {len(m.names)} "
                         f"({', '.join(m.names)})")
    if quantity == "jump":
        z = np.asarray(m.lam_L - m.lam_H, dtype=float)
        label = "transformation strain λ_L − λ_H"
    elif quantity in LABELS:
        z = np.asarray(m[quantity], dtype=float)
        label = LABELS[quantity]
    else:
        raise ValueError(f"quantity {quantity!r}: choose one of {', '.join([*LABELS, 'jump'])}")
    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
    else:
        fig = ax.figure
    x, y = m.axes
    # z has shape (len(x), len(y)); pcolormesh wants rows along y
    mesh = ax.pcolormesh(x, y, z.T, shading="nearest", cmap=cmap)
    fig.colorbar(mesh, ax=ax, label=label)
    finite = np.isfinite(z)
    if contours and x.size > 1 and y.size > 1 and np.count_nonzero(finite) > 3 and (
            np.nanmax(z) > np.nanmin(z)):
        cs = ax.contour(x, y, np.ma.masked_invalid(z.T), levels=contours, colors="k",
                        linewidths=0.6)
        ax.clabel(cs, fontsize=7, fmt="%.4g")
    ax.set_xlabel(m.names[0])
    ax.set_ylabel(m.names[1])
    model = getattr(m.result.energy, "model", None) or type(m.result.energy).__name__
    ax.set_title(f"{label.split(' (')[0]} — {model}")
    return fig
