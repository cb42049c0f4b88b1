"""Centerlines, radii, the branch graph, bifurcation angles and the reconstruction of a vessel tree
from truncated cones (chapter 7.3), one module per algorithm, named as its C++ header in
cpp/include/meshloom/centerline/: tree (the CenterlineTree type every step shares); boundary_field
(7.3.1: boundary points with inward vectors, the root and the open ends, from an image or a
surface); extraction and the reconstruction land here next (issue 15)."""
from .boundary_field import BoundaryField, boundary_field, image_boundary_field, surface_boundary_field
from .tree import BranchPoint, CenterlineTree

__all__ = ["BranchPoint", "CenterlineTree", "BoundaryField", "boundary_field", "image_boundary_field",
           "surface_boundary_field"]
