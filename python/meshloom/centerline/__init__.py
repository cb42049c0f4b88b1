"""Centerlines, radii, the branch graph, bifurcation angles and the reconstruction of a vessel tree
from truncated cones (chapter 7.3), one module per algorithm, named as its C++ header in
cpp/include/meshloom/centerline/: tree (the CenterlineTree type every step shares), extract (the tree
from wall points with inward vectors); the front-ends for images and surfaces and the reconstruction
land here next (issue 15)."""
from .extract import extract_from_points
from .tree import BranchPoint, CenterlineTree

__all__ = ["BranchPoint", "CenterlineTree", "extract_from_points"]
