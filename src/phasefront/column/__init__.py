"""The 1D column: P1 finite elements in the stretch λ with the ram pressure as a border unknown.

See :mod:`phasefront.column.model` for the model and its governing equations.
"""

from .model import ColumnModel

__all__ = ["ColumnModel"]
