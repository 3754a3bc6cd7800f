"""A scene-file table for any energy: exact where a form exists, else sampled into ``tabulated``.

:func:`energy_record` walks the energy: a family with a scene-file form (``model`` name) is
written exactly (:meth:`Energy.to_dict`), sums and scalings term by term, and a term without one
(a :class:`~phasefront.energy.Custom`, a user subclass) is sampled into a ``tabulated`` entry by
:func:`sample_tabulated`. A sampled term that splits off a friction resistance ``p_f``
(:meth:`Energy.split_dissipation`) is written as its sampled stored part plus a ``friction``
term, so a run that treats φ_f as dissipation does the same from the file.

Sampling: adaptive bisection of a uniform start until the not-a-knot cubic spline through the
samples (:class:`~phasefront.energy.Tabulated`) matches the term everywhere it was checked (the
quarter points of every interval)::

    |φ'_tab(λ) − φ'(λ)| ≤ rtol · max(|φ'(λ)|, P),   |φ_tab(λ) − φ(λ)| ≤ rtol · P · w,
    |φ''_tab(λ) − φ''(λ)| ≤ rtol_d2 · max(|φ''(λ)|, P/w)

with ``P`` the pressure scale (``max(|p_t|, p_s,L − p_s,H)`` of the whole energy, the spinodal
pressure span counting where ``p_t = 0``; else ``max |φ'|`` over the domain)
and ``w`` the jump ``λ_L − λ_H`` (else the domain width); defaults ``rtol = 1e-8``, ``rtol_d2 =
1e-7`` (the curvature matters too: the 2D models set their micromorphic penalty from ``min φ''``).
The spline's errors in slope and curvature are ``O(Δλ³)`` and ``O(Δλ²)``, so each bisection
divides them by about 8 and 4; an interval whose error stops falling (the original's own error,
e.g. a finite-difference ``dphi`` at a stiff edge) is left as it is. The Maxwell data of the
recorded energy are then compared with the original's (:class:`EnergyRecord`), and the sampling is
tightened until they agree to ``maxwell_rtol`` (default 1e-6 relative) or ``max_samples`` is
reached.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .base import Energy, Scaled, Sum

__all__ = ["EnergyRecord", "energy_record", "sample_tabulated"]

#: Uniform samples the adaptive sampling starts from.
START_SAMPLES = 257
#: Bisection passes at most (each halves the spacing where the tolerance is missed).
MAX_PASSES = 40


@dataclass(frozen=True)
class EnergyRecord:
    """A scene-file table of an energy and how faithful it is.

    Attributes
    ----------
    table
        ``{"model": ..., ...}`` for ``material.energy``; :func:`~phasefront.energy.from_dict`
        rebuilds the recorded energy from it.
    sampled
        One line per term that was sampled (``"Custom(phi, ...) → 1025 samples on [a, b]"``);
        empty when the record is exact.
    maxwell_error
        Largest relative difference of ``λ_L, λ_H, p_t`` (every transformation) between the
        recorded and the original energy; ``0.0`` when exact, ``None`` for a convex energy.
    pressure_error
        Largest checked ``|φ'_tab − φ'| / max(|φ'|, P)`` over the sampled terms.
    """

    table: dict[str, Any]
    sampled: tuple[str, ...] = ()
    maxwell_error: float | None = 0.0
    pressure_error: float = 0.0

    @property
    def exact(self) -> bool:
        """Whether every term was written in its own scene-file form."""
        return not self.sampled


def _scale(energy: Energy) -> tuple[float, float]:
    """Pressure scale ``P`` (Pa) and stretch scale ``w`` of an energy (module docstring)."""
    from ..common_tangent import maxwell_all
    from ..errors import NoTransformation

    try:
        mxs = maxwell_all(energy)
        # |p_t| alone is no scale when a transformation sits at p_t = 0 (the default Quartic):
        # the spinodal pressure span p_s,L − p_s,H is the nonconvex part's own scale.
        return (max(max(abs(float(m.p_t)), float(m.p_spinodal_L - m.p_spinodal_H))
                    for m in mxs),
                max(float(m.lam_L - m.lam_H) for m in mxs))
    except (NoTransformation, ValueError, ArithmeticError):
        lo, hi = (float(v) for v in energy.domain)
        lam = np.linspace(lo, hi, 1001)[1:-1]
        return float(np.max(np.abs(energy.dphi(lam)))) or 1.0, hi - lo


def sample_tabulated(energy: Energy, rtol: float = 1e-8, scale: tuple[float, float] | None = None,
                     max_samples: int = 200_000, rtol_d2: float = 1e-7) -> tuple[Any, float]:
    """Sample ``energy`` over its domain into a :class:`~phasefront.energy.Tabulated`.

    Parameters
    ----------
    energy
        A single energy with a finite domain.
    rtol
        Pointwise tolerance of the spline's slope and value (module docstring).
    rtol_d2
        Pointwise tolerance of its curvature, ``|φ''_tab − φ''| ≤ rtol_d2 · max(|φ''|, P/w)``
        (the 2D models set their micromorphic penalty from ``min φ''``).
    scale
        ``(P, w)``: pressure scale (Pa) and stretch scale; default from ``energy`` itself.
    max_samples
        Stop refining at this many samples (the returned error says how far it got).

    Returns
    -------
    (Tabulated, float)
        The sampled energy and the largest checked relative slope error, over the intervals
        where refinement still converged (those where it stopped helping — the reference's own
        error, e.g. a finite-difference ``dphi`` at a stiff edge — are left out).
    """
    from .tabulated import Tabulated

    lo, hi = (float(v) for v in energy.domain)
    P, w = scale if scale is not None else _scale(energy)
    lam = np.linspace(lo, hi, START_SAMPLES)
    parent = np.full(lam.size - 1, np.inf)   # error of the interval each one was bisected from
    quarters = np.array([0.25, 0.5, 0.75])
    passes = 0
    while True:
        values = energy.phi(lam)
        if not np.all(np.isfinite(values)):
            bad = float(lam[~np.isfinite(values)][0])
            raise ValueError(f"{energy!r}: φ is not finite at λ = {bad:.9g} of its domain "
                             f"[{lo:g}, {hi:g}]; it cannot be sampled")
        tab = Tabulated(lam, values)
        x = (lam[:-1, None] + np.diff(lam)[:, None] * quarters).ravel()
        ref = energy.dphi(x)
        err_p = np.abs(tab.dphi(x) - ref) / np.maximum(np.abs(ref), P)
        err_e = np.abs(tab.phi(x) - energy.phi(x)) / (P * w)
        ref2 = energy.d2phi(x)
        err_2 = np.abs(tab.d2phi(x) - ref2) / np.maximum(np.abs(ref2), P / w) * (rtol / rtol_d2)
        err = np.max(np.maximum(np.maximum(err_p, err_e), err_2).reshape(-1, 3), axis=1)
        # refine where the tolerance is missed and bisection still helps (the spline converges
        # as Δλ³; an error that no longer falls is the reference's own, e.g. a finite-difference
        # dphi near a stiff edge)
        bad = (err > rtol) & (err < 0.5 * parent)
        stalled = (err > rtol) & ~bad
        worst = float(np.max(err_p.reshape(-1, 3)[~stalled], initial=0.0))
        if not np.any(bad) or lam.size >= max_samples or passes >= MAX_PASSES:
            return tab, worst
        passes += 1
        # bisect the neighbours too (if no finer than the bad one), so the sample spacing stays
        # graded: a spline's error next to an abrupt change of spacing would creep outwards one
        # interval per pass
        dx = np.diff(lam)
        grow = np.zeros_like(bad)
        grow[1:] |= bad[:-1] & (dx[1:] >= dx[:-1])
        grow[:-1] |= bad[1:] & (dx[:-1] >= dx[1:])
        bad |= grow & ~stalled
        mids = 0.5 * (lam[:-1] + lam[1:])[bad]
        lam = np.sort(np.concatenate([lam, mids]))
        frozen_or_open = np.where(err > rtol, 0.0, np.inf)   # 0: never refined again
        parent = np.repeat(np.where(bad, err, frozen_or_open), np.where(bad, 2, 1))


def _maxwell_error(original: Energy, recorded: Energy) -> float | None:
    from ..common_tangent import maxwell_all
    from ..errors import NoTransformation

    try:
        ref = maxwell_all(original)
    except (NoTransformation, ValueError, ArithmeticError):
        return None
    try:
        got = maxwell_all(recorded)
    except (NoTransformation, ValueError, ArithmeticError):
        return float("inf")
    if len(got) != len(ref):
        return float("inf")
    err = 0.0
    for a, b in zip(ref, got):
        for name in ("lam_L", "lam_H", "p_t"):
            x, y = float(getattr(a, name)), float(getattr(b, name))
            err = max(err, abs(y - x) / max(abs(x), 1e-300))
    return err


def _walk(energy: Energy, rtol: float, scale: tuple[float, float], sampled: list[str],
          errors: list[float]) -> tuple[dict[str, Any], Energy]:
    """Table and rebuilt energy of ``energy``, sampling terms without a scene-file form."""
    from .ring import FrictionWork

    if isinstance(energy, Sum):
        parts = [_walk(t, rtol, scale, sampled, errors) for t in energy.terms]
        return ({"model": "sum", "terms": [p[0] for p in parts]},
                Sum(tuple(p[1] for p in parts)))
    if isinstance(energy, Scaled) and np.ndim(energy.factor) == 0:
        table, rebuilt = _walk(energy.base, rtol, scale, sampled, errors)
        return ({"model": "scaled", "factor": float(energy.factor), "energy": table},
                Scaled(rebuilt, energy.factor))
    try:
        return energy.to_dict(), energy
    except TypeError:
        pass
    stored, p_f = energy.split_dissipation()
    p_f = float(np.asarray(p_f)) if np.ndim(p_f) == 0 else p_f
    tab, err = sample_tabulated(stored if stored is not None else energy, rtol, scale)
    errors.append(err)
    lo, hi = tab.domain
    name = " ".join(repr(energy).split())[:120]  # one line: it goes into a TOML comment
    sampled.append(f"{name} -> {tab.lam.size} samples on [{lo:g}, {hi:g}]")
    if stored is not energy and np.ndim(p_f) == 0 and p_f > 0:
        friction = FrictionWork(p_f=p_f)
        return ({"model": "sum", "terms": [tab.to_dict(), friction.to_dict()]},
                Sum((tab, friction)))
    return tab.to_dict(), tab


def energy_record(energy: Energy, maxwell_rtol: float = 1e-6, rtol: float = 1e-8) -> EnergyRecord:
    """The scene-file table of ``energy``, sampling terms that have no form (module docstring).

    Parameters
    ----------
    energy
        Any single energy (the one a scene holds).
    maxwell_rtol
        Target relative agreement of the recorded energy's Maxwell data with the original's.
    rtol
        Starting pointwise tolerance of the sampling; divided by 10 (down to 1e-12) while the
        Maxwell data miss ``maxwell_rtol``.
    """
    try:
        return EnergyRecord(energy.to_dict())
    except TypeError:
        pass
    scale = _scale(energy)
    while True:
        sampled: list[str] = []
        errors: list[float] = []
        table, rebuilt = _walk(energy, rtol, scale, sampled, errors)
        mx_err = _maxwell_error(energy, rebuilt)
        if mx_err is None or mx_err <= maxwell_rtol or rtol <= 1e-12:
            return EnergyRecord(table, tuple(sampled), mx_err, max(errors, default=0.0))
        rtol /= 10.0
