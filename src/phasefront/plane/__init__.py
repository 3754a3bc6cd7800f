"""2D finite-element models of the densification front (issue "Two dimensions").

- :class:`PlaneModel` / :func:`build_plane_model`: finite-strain plane cell and axisymmetric
  die with a micromorphic gradient regularisation of ``J``, wall and plate friction, and the
  driver's ``Model`` protocol (:mod:`phasefront.stepping.model`).
- :mod:`.mesh` (structured meshes, gmsh files), :mod:`.kinematics` (quadrature, ``F``),
  :mod:`.forms` (constitutive kernels), :mod:`.friction`, :mod:`.front`, :mod:`.phases`
  (uniaxial Maxwell data), :mod:`.linear_solver`, :mod:`.march` (a minimal adaptive loop for
  tests and benchmarks).

Importing this package does not import meshio.
"""

from .mesh import PlaneMesh, read_gmsh, structured_mesh
from .model import PlaneModel, StepProfile, build_plane_model

__all__ = ["PlaneModel", "build_plane_model", "StepProfile", "PlaneMesh", "structured_mesh",
           "read_gmsh"]
