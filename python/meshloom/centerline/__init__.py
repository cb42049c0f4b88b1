"""Centerlines, radii, the branch graph, bifurcation angles and the reconstruction of a vessel tree
from truncated cones (chapter 7.3), one module per algorithm, named as its C++ header in
cpp/include/meshloom/centerline/: tree (the CenterlineTree type every step shares); extraction from
an image or a surface and the reconstruction land here next (issue 15)."""
from .reconstruct import Bifurcation, BranchDirection, SegmentTable, bifurcations, reconstruct, segments
from .tree import BranchPoint, CenterlineTree

__all__ = ["BranchPoint", "CenterlineTree"]
__all__ += ["Bifurcation", "BranchDirection", "SegmentTable", "bifurcations", "reconstruct", "segments"]
