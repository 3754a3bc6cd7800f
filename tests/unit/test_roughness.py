"""Tongue statistics of a 2D front (:mod:`phasefront.diagnostics.roughness`) on synthetic fronts
with closed-form statistics."""

from __future__ import annotations

import numpy as np
import pytest

from phasefront.diagnostics.roughness import front_profile, tongue_statistics

H, W = 0.1, 0.2
LAM_L, LAM_H = 0.95, 0.75
LEVEL = 0.5 * (LAM_L + LAM_H)


def _snapshot(depth: np.ndarray, nx: int = 201, ny: int = 401) -> dict[str, np.ndarray]:
    """Structured nodes, ram at y = H, H (λ_H) above the front ``H − depth(x)``, L below, with a
    linear transition one node spacing wide centred on the front; no displacement."""
    x = np.linspace(0.0, W, nx)
    y = np.linspace(0.0, H, ny)
    X, Y = np.meshgrid(x, y, indexing="xy")
    yf = H - depth(X)
    hy = y[1] - y[0]
    s = np.clip((Y - yf) / hy + 0.5, 0.0, 1.0)  # 0 below (L), 1 above (H)
    lam = LAM_L + s * (LAM_H - LAM_L)
    return {"X": np.column_stack([X.ravel(), Y.ravel()]), "lam": lam.ravel(),
            "u": np.zeros(X.size)}


def test_sinusoidal_front_statistics() -> None:
    """d(x) = d0 + A cos(2πx/Λ) over a whole number of wavelengths: mean d0, std A/√2, range 2A
    (closed forms; tolerance one node spacing in depth, 5e-4 m, since the front is located by
    linear interpolation of a one-spacing-wide transition), tongue width Λ/2 (the first zero of
    the autocorrelation of a cosine is Λ/4; 3 % for the biased estimator over 4 wavelengths)."""
    d0, A, wavelength = 0.04, 0.005, W / 4
    snap = _snapshot(lambda x: d0 + A * np.cos(2 * np.pi * x / wavelength))
    st = tongue_statistics(snap, LEVEL)
    assert st.complete
    assert st.mean == pytest.approx(d0, abs=2.5e-4)
    assert st.std == pytest.approx(A / np.sqrt(2), abs=2.5e-4)
    assert st.range == pytest.approx(2 * A, abs=5e-4)
    assert st.tongue_width == pytest.approx(wavelength / 2, rel=0.03)


def test_flat_front_has_zero_spread_and_no_tongue_width() -> None:
    """A straight front: std and range 0 to round-off (1e-12 of the depth; invariant), tongue
    width undefined (NaN)."""
    st = tongue_statistics(_snapshot(lambda x: 0.03 + 0 * x), LEVEL)
    assert st.complete and st.std < 1e-12 * st.mean and st.range < 1e-12 * st.mean
    assert np.isnan(st.tongue_width)
    assert st.mean == pytest.approx(0.03, abs=2.5e-4)


def test_incomplete_and_through_fronts_are_flagged() -> None:
    """Lines without H at the ram give depth 0; lines H to the bottom give the line length;
    neither counts as a complete front."""
    part = tongue_statistics(_snapshot(lambda x: np.where(x < W / 2, 0.02, -1.0)), LEVEL)
    assert not part.complete
    x, d, through = front_profile(_snapshot(lambda x: np.where(x < W / 2, 0.02, 2 * H)), LEVEL)
    assert np.all(through[x > W / 2]) and not np.any(through[x < W / 2])
    assert np.allclose(d[x > W / 2], H)


def test_front_profile_rejects_a_column_snapshot() -> None:
    with pytest.raises(ValueError, match="2D snapshot"):
        front_profile({"X": np.linspace(0, 1, 5), "lam": np.ones(5), "u": np.zeros(5)}, LEVEL)
