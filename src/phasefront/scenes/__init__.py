"""Scenes: validated run descriptions, TOML ⇄ dataclasses (see :class:`Scene`)."""

from .physics import validate_physics
from .scene import Scene
from .sections import SECTIONS, Geometry, Heterogeneity, Initial, Material, Numerics, Output, Ram, Walls

__all__ = ["Scene", "validate_physics", "SECTIONS", "Geometry", "Material", "Walls", "Ram", "Initial",
           "Heterogeneity",
           "Numerics", "Output"]
