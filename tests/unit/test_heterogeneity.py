"""The seeded random field: kept across calls by its exact inputs, bit for bit, never aliased."""

from __future__ import annotations

import numpy as np

from phasefront import heterogeneity
from phasefront.heterogeneity import random_field


def _direct(x: np.ndarray, ell: float, seed: int, modes: int = 256) -> np.ndarray:
    """The field's formula, computed here (no store)."""
    rng = np.random.default_rng(seed)
    k = rng.standard_normal((modes, 1)) / ell
    beta = rng.uniform(0.0, 2.0 * np.pi, modes)
    return np.sqrt(2.0 / modes) * np.cos(x[:, None] @ k.T + beta).sum(axis=1)


def test_kept_field_is_the_same_bits_and_not_aliased() -> None:
    x = np.linspace(0.0, 0.2, 401)
    first = random_field(x, 0.01, 3)
    assert np.array_equal(first, _direct(x, 0.01, 3))
    first[:] = 0.0                      # the caller's copy, not the kept one
    again = random_field(x.copy(), 0.01, 3)
    assert np.array_equal(again, _direct(x, 0.01, 3))
    assert not np.array_equal(random_field(x, 0.01, 4), again)       # the seed is in the key
    assert not np.array_equal(random_field(x, 0.02, 3), again)       # so is ℓ
    shifted = x.copy()
    shifted[7] = np.nextafter(shifted[7], 1.0)                       # and the points' bits
    assert np.array_equal(random_field(shifted, 0.01, 3), _direct(shifted, 0.01, 3))
    assert len(heterogeneity._FIELDS._values) <= 8
