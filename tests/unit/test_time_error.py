"""The local time-error estimate (Milne's device) and its norms (stepping/time_error.py).

Checked against what the estimate must do exactly: backward Euler's vanishes on trajectories
linear in t (its extrapolation is exact) and not on quadratic ones; BDF2's vanishes on
quadratics at unequal steps; the rms of an error confined to a fraction f of the weight is
``max · f^{1/2}``.
"""

from __future__ import annotations

import numpy as np
import pytest

import phasefront as pf
from phasefront.errors import SceneError
from phasefront.stepping.time_error import milne_error, reduce_error


T0, DT0, DT1, T = 1.0, 0.3, 0.1, 1.7  # unequal steps: 0.1, 0.3, then 0.7
POINTS = np.linspace(-1.0, 2.0, 7)


def history(f):
    return f(T), f(T0), f(T0 - DT0), f(T0 - DT0 - DT1)


def test_backward_euler_estimate_is_exact_for_linear_trajectories():
    y, y0, y1, _ = history(lambda t: 0.3 + POINTS * t)
    assert np.max(milne_error(y, T, y0, T0, y1, DT0)) < 1e-15


def test_bdf2_estimate_is_exact_for_quadratics_and_euler_is_not():
    y, y0, y1, y2 = history(lambda t: 1.0 + POINTS * t - 0.5 * POINTS * t * t)
    assert np.max(milne_error(y, T, y0, T0, y1, DT0, y2, DT1)) < 1e-14
    be = milne_error(y, T, y0, T0, y1, DT0)
    # y'' = −POINTS: the linear extrapolation misses ½|y''| (t − t0)(t − t0 + dt0)
    dt = T - T0
    expected = dt / (dt + DT0) * 0.5 * np.abs(POINTS) * dt * (dt + DT0)
    np.testing.assert_allclose(be, expected, rtol=1e-12, atol=1e-15)


def test_rms_of_a_local_event_is_max_times_root_of_its_area_fraction():
    w = np.full(400, 0.25)
    e = np.zeros(400)
    e[:4] = 3e-3  # 1 % of the area
    assert reduce_error(e, "max", w) == pytest.approx(3e-3)
    assert reduce_error(e, "rms", w) == pytest.approx(3e-3 * np.sqrt(0.01), rel=1e-12)
    # integration weights count: the same errors on heavier points weigh more
    w2 = w.copy()
    w2[:4] = 1.0
    assert reduce_error(e, "rms", w2) > reduce_error(e, "rms", w)
    # (ne, nq) errors with (ne, nq) weights, as in 2D
    assert reduce_error(e.reshape(100, 4), "rms", w.reshape(100, 4)) == pytest.approx(3e-4)
    with pytest.raises(ValueError, match="max"):
        reduce_error(e, "l2", w)


def test_scene_rejects_an_unknown_error_norm():
    with pytest.raises(SceneError, match="numerics.error_norm.*'max', 'rms'"):
        pf.Scene.from_dict({"numerics": {"error_norm": "l2"}})


def test_step_error_picks_the_estimate_from_the_states():
    """``step_error`` (what the models call): 0 for the first step, backward Euler without a
    third state, BDF2 with one — on a quadratic history BDF2's estimate vanishes, Euler's not."""
    from phasefront.stepping.time_error import step_error

    y, y0, y1, y2 = history(lambda t: 1.0 + POINTS * t - 0.5 * POINTS * t * t)
    w = np.ones_like(POINTS)
    new = {"t": T, "y": y}
    first = {"t": T0, "dt": 0.0, "y": y0}
    assert step_error(new, first, None, "y", 2, "max", w) == 0.0
    old = {"t": T0, "dt": DT0, "y": y0, "y_prev": y1, "y_prev2": y2}
    euler = milne_error(y, T, y0, T0, y1, DT0)
    assert step_error(new, old, None, "y", 2, "max", w) == pytest.approx(euler.max(), rel=1e-14)
    assert step_error(new, old, {"dt": DT1}, "y", 1, "rms", w) == pytest.approx(
        reduce_error(euler, "rms", w), rel=1e-14)
    assert step_error(new, old, {"dt": DT1}, "y", 2, "max", w) < 1e-14


def test_bdf3_estimate_is_exact_for_cubics_and_bdf2_is_not():
    """BDF3's Milne estimate (cubic extrapolation of four states, unequal steps) vanishes on a
    cubic trajectory; BDF2's does not; ``step_error`` picks BDF3's at order 3 when ``old``
    carries ``y_prev3`` and ``older`` its ``dt_prev``, BDF2's otherwise."""
    from phasefront.stepping.time_error import step_error

    DT2 = 0.2

    def f(t: float) -> np.ndarray:
        return 1.0 + POINTS * t - 0.5 * POINTS * t * t + 0.3 * POINTS * t ** 3

    y, y0, y1, y2 = history(f)
    y3 = f(T0 - DT0 - DT1 - DT2)
    assert np.max(milne_error(y, T, y0, T0, y1, DT0, y2, DT1, y3, DT2)) < 1e-13
    bdf2 = milne_error(y, T, y0, T0, y1, DT0, y2, DT1)
    assert np.max(bdf2) > 1e-3
    w = np.ones_like(POINTS)
    new = {"t": T, "y": y}
    old = {"t": T0, "dt": DT0, "y": y0, "y_prev": y1, "y_prev2": y2, "y_prev3": y3}
    older = {"dt": DT1, "dt_prev": DT2}
    assert step_error(new, old, older, "y", 3, "max", w) < 1e-13
    assert step_error(new, old, older, "y", 2, "max", w) == pytest.approx(bdf2.max(), rel=1e-14)
    # without the fourth state (BDF3's second step) order 3 falls back to BDF2's estimate
    assert step_error(new, {k: v for k, v in old.items() if k != "y_prev3"}, older, "y", 3,
                      "max", w) == pytest.approx(bdf2.max(), rel=1e-14)
