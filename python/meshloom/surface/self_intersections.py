"""Self-intersections of a triangle surface, in C++ (meshloom/surface/self_intersections.hpp): the
pairs of triangles that meet anywhere but in the edge or vertex they share. Candidate pairs are
those whose bounding boxes overlap (CGAL's box intersection); each is decided by exact predicates
(CGAL's Epick kernel), so no tolerance decides a near touch, and a touch counts: two triangles with
no vertex in common that meet at all; with one vertex in common, the edge opposite it of either
through the other, or in one plane an edge of one pointing into the other's corner; with an edge
in common, the two in one plane on the same side of it (a fold); the same triangle twice.
Vertices at the same position count as one (the two sides of a crack touch, they do not cross;
open_ends names cracks). Degenerate triangles are left to checks.degenerate_triangles.

    self_intersections(surface) -> int64 (k, 2) pairs i < j
"""
from __future__ import annotations

import numpy as np

from .._core import surface as _surface
from .triangle_surface import TriangleSurface, require_surface

__all__ = ["self_intersections"]


def self_intersections(surface: TriangleSurface) -> np.ndarray:
    """int64 (k, 2): the pairs of triangles (i < j) that intersect (see the module documentation),
    sorted; empty for a surface without self-intersections. 0.14 s for a Marching Tetrahedra
    surface of 58k triangles, 0.29 s for 98k, on the development machine."""
    require_surface(surface)
    if len(surface.triangles) < 2:
        return np.zeros((0, 2), np.int64)
    return _surface.self_intersections(surface.points, surface.triangles)
