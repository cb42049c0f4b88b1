"""Orienting a triangle surface outward, open ends and all.

    orient_outward(surface) -> Orientation(surface, flipped, components)

1. Consistent winding: two triangles that share an edge agree when they run along it in opposite
   directions. Each triangle gets two states (as given, flipped) and every shared edge joins the
   states that agree; the connected components of that graph (scipy) are the two consistent
   windings of each piece of the surface, or one, with both states of a triangle in it, where the
   surface is not orientable (a Moebius band: InputError). Per piece, the winding that keeps the
   lowest-numbered state is chosen.
2. Outward: the signed volume of each connected component with its boundary loops capped (a fan
   from each loop's centroid closing it in the winding of its triangles) must be positive; a
   component with a negative one is flipped. An open surface that encloses nothing (a flat sheet)
   keeps its winding.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._core import InputError
from .open_ends import boundary_loops
from .triangle_surface import TriangleSurface, require_surface

__all__ = ["Orientation", "orient_outward"]


@dataclass
class Orientation:
    """The outward-oriented ``surface``; ``flipped`` how many triangles were turned over (to make
    the winding consistent or to point outward); ``components`` how many connected pieces."""

    surface: TriangleSurface
    flipped: int
    components: int


def _consistent(triangles: np.ndarray) -> np.ndarray:
    """bool (M,): the triangles to flip so that neighbours agree."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    m = len(triangles)
    directed = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    owner = np.tile(np.arange(m), 3)
    key = np.sort(directed, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    key, directed, owner = key[order], directed[order], owner[order]
    same_edge = np.all(key[1:] == key[:-1], axis=1)
    # only edges of exactly two triangles (others were refused before, or are rims)
    first = np.flatnonzero(same_edge & np.concatenate([[True], ~same_edge[:-1]]) &
                           np.concatenate([~same_edge[1:], [True]]))
    t, u = owner[first], owner[first + 1]
    agree = directed[first, 0] != directed[first + 1, 0]  # opposite directions along the edge
    # node 2 t + s: triangle t in state s (0 as given, 1 flipped)
    rows = np.concatenate([2 * t, 2 * t + 1])
    cols = np.concatenate([np.where(agree, 2 * u, 2 * u + 1), np.where(agree, 2 * u + 1, 2 * u)])
    graph = coo_matrix((np.ones(len(rows), np.int8), (rows, cols)), shape=(2 * m, 2 * m))
    _, label = connected_components(graph, directed=False)
    as_given, flipped = label[0::2], label[1::2]
    if np.any(as_given == flipped):
        k = int(np.flatnonzero(as_given == flipped)[0])
        raise InputError(f"the surface is not orientable (a Moebius band: no winding makes triangle {k}'s "
                         "neighbours agree all the way round); a vessel surface has an inside and an outside")
    return as_given > flipped


def orient_outward(surface: TriangleSurface) -> Orientation:
    """``surface`` with a consistent winding whose normals point out of the enclosed volume (see
    the module documentation). InputError for a non-orientable surface."""
    require_surface(surface)
    tri = surface.triangles.copy()
    if len(tri) == 0:
        return Orientation(surface, 0, 0)
    flip = _consistent(tri)
    tri[flip] = tri[flip][:, ::-1]
    oriented = TriangleSurface(surface.points, tri, surface.patch, dict(surface.patch_names))
    component = oriented.components()
    count = int(component.max()) + 1
    p = oriented.points
    reference = p[tri].reshape(-1, 3).mean(axis=0)  # volumes about a nearby point: less cancellation
    a, b, c = (p[tri[:, k]] - reference for k in range(3))
    volume = np.bincount(component, np.einsum("ij,ij->i", a, np.cross(b, c)), minlength=count)
    vertex_component = np.full(len(p), -1)
    vertex_component[tri.reshape(-1)] = np.repeat(component, 3)
    for loop in boundary_loops(oriented):
        rim = p[loop] - reference
        centre = rim.mean(axis=0)
        nxt = np.roll(rim, -1, axis=0)
        # the cap's triangles (centre, next, this) continue the winding of the rim's triangles
        volume[vertex_component[loop[0]]] += np.einsum("ij,ij->", nxt, np.cross(rim, centre[None, :]))
    scale = np.abs(np.einsum("ij,ij->i", a, np.cross(b, c))).sum() + 1e-300
    outward_flip = volume < -1e-12 * scale
    flip_now = outward_flip[component]
    tri[flip_now] = tri[flip_now][:, ::-1]
    total = int(np.count_nonzero(flip ^ flip_now))
    return Orientation(TriangleSurface(surface.points, tri, surface.patch, dict(surface.patch_names)), total, count)
