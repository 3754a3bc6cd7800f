"""Figure of a Maxwell construction: φ with its common tangent, and the equal-area rule on the
stress–stretch curve. Matplotlib is imported inside :func:`plot_maxwell` only."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..common_tangent import MaxwellResult

__all__ = ["plot_maxwell"]


def plot_maxwell(result: MaxwellResult, ax: Any = None, n: int = 600) -> Any:
    """Two panels: φ(λ) with the common tangent and φ̄; pressure vs λ with the equal areas.

    Parameters
    ----------
    result
        A single-energy :class:`~phasefront.MaxwellResult`.
    ax
        Optional pair of matplotlib axes ``(ax_energy, ax_pressure)``; a new figure otherwise.
    n
        Points per curve.

    Returns
    -------
    The matplotlib figure.
    """
    import matplotlib.pyplot as plt

    if result.batch_shape:
        raise ValueError("plot_maxwell takes a single result; use result.take(i) for a batch")
    if ax is None:
        fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    else:
        axes = list(ax)
        fig = axes[0].figure
    e = result.energy
    lam_L, lam_H, p_t = result.lam_L, result.lam_H, result.p_t
    jump = lam_L - lam_H
    lo = max(result.within[0], lam_H - 0.6 * jump)
    hi = min(result.within[1], lam_L + 0.6 * jump)
    lam = np.linspace(lo, hi, n)
    phi = e.phi(lam)
    a0, a1 = axes[0], axes[1]
    a0.plot(lam, phi, color="C0", label="φ")
    a0.plot(lam, result.convexified(lam), color="C1", ls="--", label="φ̄ (convexified)")
    a0.plot(lam, e.phi(lam_H) - p_t * (lam - lam_H), color="0.5", lw=0.8, label="common tangent")
    a0.plot([lam_H, lam_L], [e.phi(lam_H), e.phi(lam_L)], "ko", ms=4)
    a0.set_xlabel("stretch λ = ρ0/ρ")
    a0.set_ylabel("φ (Pa)")
    a0.legend(fontsize=8)
    p = e.pressure(lam)
    a1.plot(lam, p, color="C0", label="p = −φ'(λ)")
    a1.axhline(p_t, color="C1", ls="--", label=f"p_t = {p_t:.4g} Pa")
    inner = np.linspace(lam_H, lam_L, n)
    pi = e.pressure(inner)
    a1.fill_between(inner, pi, p_t, where=pi >= p_t, color="C2", alpha=0.3, label="equal areas")
    a1.fill_between(inner, pi, p_t, where=pi <= p_t, color="C3", alpha=0.3)
    for x, lab in ((lam_L, "λ_L"), (lam_H, "λ_H")):
        a1.axvline(x, color="0.4", lw=0.7)
        a1.annotate(lab, (x, p_t), textcoords="offset points", xytext=(3, 5), fontsize=8)
    a1.plot([result.lam_spinodal_L, result.lam_spinodal_H],
            [result.p_spinodal_L, result.p_spinodal_H], "kv", ms=5, label="spinodals")
    a1.set_xlabel("stretch λ")
    a1.set_ylabel("pressure p (Pa)")
    a1.legend(fontsize=8)
    return fig
