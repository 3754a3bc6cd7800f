"""Exceptions raised for user and programmer errors.

Numerical failure inside a run is *reported* (``Result.stop_reason``), never raised; the classes
here are for input that cannot give a meaningful answer.
"""

from __future__ import annotations

__all__ = ["NoTransformation", "SceneError", "EnergyDomainError"]


class NoTransformation(ValueError):
    """The energy is convex over the searched range: there is no L→H transformation.

    Raised by :func:`phasefront.maxwell` instead of returning a meaningless number.
    """


class SceneError(ValueError):
    """A scene key has a missing, unknown or invalid value.

    The message starts with the dotted key (``material.viscosity: must be > 0, got -1``).
    """

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        self.detail = message
        super().__init__(f"{key}: {message}" if key else message)


class EnergyDomainError(ValueError):
    """A stretch requested lies outside the domain over which the energy is defined."""
