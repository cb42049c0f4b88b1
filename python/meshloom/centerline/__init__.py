"""Centerlines, radii, the branch graph, bifurcation angles and the reconstruction of a vessel tree
from truncated cones (chapter 7.3), one module per step, named as its C++ header in
cpp/include/meshloom/centerline/:

- tree: the CenterlineTree type every step shares;
- boundary_field (7.3.1): wall points with inward vectors, the root and the open ends, from an image
  (its sub-voxel boundary points of the vessel grown from a seed) or a surface (its vertices);
- extract (7.3.2): the tree from those points by the vector field on their Delaunay
  tetrahedrization; ``extract(volume_or_surface, ...)`` runs both steps;
- image_radii: an image's radii from the blur models of a cylinder (the wall peaks, the centre
  intensity);
- sacs: saccular aneurysms, which the centerlines pass (a branch drawn into a sac removed) and
  the report marks;
- reconstruct (7.3.3): the segment table, the angles at branch points, the tree as one closed
  surface of truncated cones.
"""
from .boundary_field import BoundaryField, boundary_field, image_boundary_field, surface_boundary_field
from .extract import extract, extract_from_field, extract_from_points
from .reconstruct import Bifurcation, BranchDirection, SegmentTable, bifurcations, reconstruct, segments
from .sacs import find_sacs
from .tree import BranchPoint, CenterlineTree

__all__ = ["BranchPoint", "CenterlineTree", "BoundaryField", "boundary_field", "image_boundary_field",
           "surface_boundary_field", "extract", "extract_from_field", "extract_from_points", "Bifurcation",
           "BranchDirection", "SegmentTable", "bifurcations", "reconstruct", "segments", "find_sacs"]
