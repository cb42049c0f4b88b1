"""Centerlines, radii, the branch graph, bifurcation angles and the reconstruction of a vessel tree
from truncated cones (chapter 7.3). Not built yet: this package is where that work lands (issue 15),
one module per algorithm, named as its C++ header (extract, reconstruct, ...)."""
