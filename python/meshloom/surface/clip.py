"""Cutting a triangle surface by a plane: the part behind it, with a clean planar rim.

    clip_by_plane(surface, point, normal, within=None) -> TriangleSurface

The part where (x - point) . normal <= 0 is kept. Triangles wholly in front go, those wholly behind
stay, and a triangle the plane crosses is cut along it (Sutherland-Hodgman on its three edges; the
kept triangle or quadrilateral is split into triangles). The cut point of an edge is shared by both
triangles of the edge, so the rim is one closed curve in the plane per piece cut off. Vertices
within SNAP x the median edge length of the plane are moved onto it first, so no sliver triangle
is cut off a vertex that nearly touches the plane. Patch ids follow their triangles.

``within`` (mm) makes the cut local, to open one branch of a tree: only the pieces in front of the
plane (connected through edges in front of it) that come within ``within`` of ``point`` are cut
away; the surface elsewhere in front of the plane stays whole.
"""
from __future__ import annotations

import numpy as np

from .._core import InputError
from .triangle_surface import TriangleSurface, require_surface

__all__ = ["clip_by_plane", "SNAP"]

SNAP = 1e-3


def clip_by_plane(surface: TriangleSurface, point, normal, within: float | None = None) -> TriangleSurface:
    """The part of ``surface`` behind the plane through ``point`` (3,) with ``normal`` (3,), or,
    with ``within`` (mm), without the pieces in front of it near ``point`` only (see the module
    documentation). Unused vertices are dropped."""
    require_surface(surface)
    point = np.asarray(point, dtype=np.float64).reshape(-1)
    normal = np.asarray(normal, dtype=np.float64).reshape(-1)
    if point.shape != (3,) or normal.shape != (3,) or not (np.all(np.isfinite(point)) and np.all(np.isfinite(normal))):
        raise InputError("the plane needs a finite point (3,) and normal (3,)")
    length = np.linalg.norm(normal)
    if length == 0:
        raise InputError("the plane's normal is zero")
    normal = normal / length
    points = surface.points.copy()
    tri = surface.triangles
    if len(tri) == 0:
        return TriangleSurface(points, tri, surface.patch, dict(surface.patch_names))
    edges, _ = surface.edges()
    snap = SNAP * float(np.median(np.linalg.norm(points[edges[:, 1]] - points[edges[:, 0]], axis=1)))
    d = (points - point) @ normal
    near = np.abs(d) <= snap
    points[near] -= d[near, None] * normal
    d[near] = 0.0
    if within is not None:
        d[_front_elsewhere(edges, d, np.linalg.norm(points - point, axis=1) <= float(within))] = -1.0
    front = d[tri] > 0
    keep = ~front.any(axis=1)
    cut = np.flatnonzero(front.any(axis=1) & ~front.all(axis=1))
    new_points, crossing = [], {}

    def cross(u: int, v: int) -> int:
        key = (min(u, v), max(u, v))
        if key not in crossing:
            s = d[u] / (d[u] - d[v])
            new_points.append(points[u] + s * (points[v] - points[u]))
            crossing[key] = len(points) + len(new_points) - 1
        return crossing[key]

    pieces, owners = [], []
    for f in cut.tolist():
        polygon = []
        for k in range(3):
            u, v = int(tri[f, k]), int(tri[f, (k + 1) % 3])
            if d[u] <= 0:
                polygon.append(u)
            if (d[u] < 0 < d[v]) or (d[v] < 0 < d[u]):
                polygon.append(cross(u, v))
        for k in range(1, len(polygon) - 1):
            pieces.append((polygon[0], polygon[k], polygon[k + 1]))
            owners.append(f)
    all_points = np.vstack([points, np.asarray(new_points).reshape(-1, 3)])
    triangles = np.vstack([tri[keep], np.asarray(pieces, dtype=np.int64).reshape(-1, 3)])
    owner = np.concatenate([np.flatnonzero(keep), np.asarray(owners, dtype=np.int64)])
    used, triangles = np.unique(triangles, return_inverse=True)
    patch = None if surface.patch is None else surface.patch[owner]
    return TriangleSurface(all_points[used], triangles.reshape(-1, 3), patch, dict(surface.patch_names))


def _front_elsewhere(edges: np.ndarray, d: np.ndarray, near: np.ndarray) -> np.ndarray:
    """bool per vertex: in front of the plane, in a piece (joined by edges in front) with no vertex
    ``near`` the plane's point."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(d)
    both = edges[(d[edges[:, 0]] > 0) & (d[edges[:, 1]] > 0)]
    graph = coo_matrix((np.ones(len(both), np.int8), (both[:, 0], both[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    cut = np.zeros(label.max() + 1, bool)
    cut[label[near & (d > 0)]] = True
    return (d > 0) & ~cut[label]
