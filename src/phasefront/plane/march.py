"""A minimal adaptive time loop for tests and benchmarks of the 2D models.

The production loop is :func:`phasefront.stepping.driver.drive`; this one has the same
acceptance rule in short form (accept when Newton converged and the model's error estimate
is below ``rtol``; cut ×¼ on failure, grow by ``0.9 √(rtol/err)`` up to ×2) so verification
does not depend on the driver.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..stepping.model import Control, Model, State

__all__ = ["MarchResult", "march"]


@dataclass
class MarchResult:
    """History rows, final state, step counts and the stop reason."""

    rows: list[dict[str, float]] = field(default_factory=list)
    state: State | None = None
    steps: int = 0
    rejected: int = 0
    failures: int = 0
    reason: str = ""


def march(model: Model, control_at: Callable[[float], Control], end_time: float, dt0: float,
          dt_max: float, rtol: float = 2e-3, dt_min: float = 1e-12, max_steps: int = 100000,
          state: State | None = None, every: int = 1,
          callback: Callable[[State], Any] | None = None) -> MarchResult:
    """Advance ``model`` from ``state`` (default its initial state) to ``end_time``."""
    st = model.initial_state() if state is None else state
    older: State | None = None
    out = MarchResult(state=st)
    out.rows.append({"time": st["t"], **model.diagnostics(st)})
    dt = dt0
    while st["t"] < end_time * (1 - 1e-12):
        if out.steps >= max_steps:
            out.reason = "max_steps"
            break
        dt = min(dt, dt_max, end_time - st["t"])
        t_new = st["t"] + dt
        res = model.step(st, t_new, dt, control_at(t_new))
        if not res.converged or res.state is None:
            out.failures += 1
            dt *= 0.25
            if dt < dt_min:
                out.reason = f"dt_min ({res.reason})"
                break
            continue
        err = model.error_estimate(res.state, st, older)
        if err > rtol and dt > dt_min * 4:
            out.rejected += 1
            dt *= max(0.2, 0.9 * (rtol / err) ** 0.5)
            continue
        older, st = st, res.state
        out.steps += 1
        if out.steps % every == 0 or st["t"] >= end_time * (1 - 1e-12):
            out.rows.append({"time": st["t"], "iterations": res.iterations,
                             **model.diagnostics(st)})
        if callback is not None:
            callback(st)
        dt *= min(2.0, 0.9 * (rtol / max(err, 1e-300)) ** 0.5)
    out.state = st
    out.reason = out.reason or "end_time"
    return out
