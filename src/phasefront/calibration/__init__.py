"""Calibration of φ from press curves: ``calibrate(data, scene) -> Calibration``.

Modules: :mod:`.data` (loading and validation of curves), :mod:`.transients` (nucleation
overshoot and other pressure drops), :mod:`.quasistatic` (the sharp-interface column with
Janssen friction, vectorised), :mod:`.forward` (the quasi-static and simulation forward models),
:mod:`.parameters` (names, scaling, bounds), :mod:`.fit` (the least-squares fit),
:mod:`.uncertainty` (covariance, Maxwell propagation, identifiability), :mod:`.result`
(:class:`Calibration`).
"""

from __future__ import annotations

from .data import PressCurve, load_curves
from .fit import calibrate
from .quasistatic import QuasistaticColumn
from .result import Calibration
from .uncertainty import IllConditionedFit, Identifiability

__all__ = ["calibrate", "Calibration", "IllConditionedFit", "Identifiability", "PressCurve",
           "load_curves", "QuasistaticColumn"]
