"""What makes a triangle surface unusable as a vessel wall, found and named.

    degenerate_triangles(s)   non_manifold_edges(s)   non_manifold_vertices(s)
    self_intersections(s) -> (k, 2) triangle pairs   check_units(s)   check_surface(s)

- degenerate: a triangle that repeats a vertex, or whose height is below DEGENERATE_HEIGHT x its
  longest edge (zero area: no normal);
- non-manifold edge: an edge of three or more triangles; non-manifold vertex: a vertex whose
  triangles form two or more fans joined only at it (two cones touching at their tips);
- self-intersection: two triangles that cross without sharing the edge or vertex where they meet.
  Candidate pairs come from a uniform grid of cells the size of a typical triangle (CELL x the
  median triangle's largest extent; each triangle listed in every cell its bounding box touches, a
  pair kept in the one cell that holds the lower corner of the overlap of their boxes), then, in
  numpy over all pairs at once, the pairs one of whose triangles lies strictly on one side of the
  other's plane are dropped (most neighbours), and the exact test runs on the rest: an edge of one
  triangle crossing the other strictly inside (signs of orientation determinants), plus the
  coplanar overlaps and the folds of two triangles sharing an edge.
  Touching is not crossing: contacts within rounding (1e-10 of the pair's size) are not reported.
- units: a vessel surface is read as millimetres; its bounding box must span MIN_EXTENT_MM to
  MAX_EXTENT_MM. A surface 0.003 across is a 3 mm vessel written in metres, one of 30 000 a 30 mm
  vessel in micrometres; the message names the likely unit and the scale that fixes it.
"""
from __future__ import annotations

import numpy as np

from .._core import InputError
from .triangle_surface import TriangleSurface, require_surface

__all__ = ["degenerate_triangles", "non_manifold_edges", "non_manifold_vertices", "self_intersections",
           "check_units", "check_surface", "DEGENERATE_HEIGHT", "MIN_EXTENT_MM", "MAX_EXTENT_MM", "UNITS", "CELL"]

DEGENERATE_HEIGHT = 1e-10
MIN_EXTENT_MM = 1.0     # smaller than any vessel a scanner shows whole
MAX_EXTENT_MM = 2000.0  # larger than a body
UNITS = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "um": 1e-3}  # mm per unit
CELL = 1.0  # grid cell side, times the median triangle's largest extent
_TOUCH = 1e-10  # relative size of a determinant that counts as zero (touching, not crossing)


def _at(point) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in point) + ")"


def _corners(surface: TriangleSurface):
    p, t = surface.points, surface.triangles
    return p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]


def degenerate_triangles(surface: TriangleSurface, height: float = DEGENERATE_HEIGHT) -> np.ndarray:
    """int64 indices of the triangles that repeat a vertex or whose height is below ``height`` x
    their longest edge."""
    t = surface.triangles
    a, b, c = _corners(surface)
    twice_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    longest = np.max([np.linalg.norm(b - a, axis=1), np.linalg.norm(c - b, axis=1), np.linalg.norm(a - c, axis=1)],
                     axis=0)
    repeated = (t[:, 0] == t[:, 1]) | (t[:, 1] == t[:, 2]) | (t[:, 2] == t[:, 0])
    return np.flatnonzero(repeated | (twice_area <= height * longest ** 2)).astype(np.int64)


def non_manifold_edges(surface: TriangleSurface) -> np.ndarray:
    """int64 (k, 2): the edges shared by three or more triangles."""
    edges, counts = surface.edges()
    return edges[counts > 2]


def non_manifold_vertices(surface: TriangleSurface) -> np.ndarray:
    """int64 indices of the vertices whose triangles form more than one fan (joined at the vertex
    only). Each corner of a triangle is a node; two corners at the same vertex are joined when
    their triangles share an edge through it; a vertex with corners in two components is
    non-manifold."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    t = surface.triangles
    m = len(t)
    if m == 0:
        return np.zeros(0, np.int64)
    # corner node 3 f + k is vertex t[f, k]; the edge (k, k+1) of triangle f joins corners k and k+1
    directed = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    node_a = np.concatenate([3 * np.arange(m) + 0, 3 * np.arange(m) + 1, 3 * np.arange(m) + 2])
    node_b = np.concatenate([3 * np.arange(m) + 1, 3 * np.arange(m) + 2, 3 * np.arange(m) + 0])
    key = np.sort(directed, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    key, directed, node_a, node_b = key[order], directed[order], node_a[order], node_b[order]
    i = np.flatnonzero(np.all(key[1:] == key[:-1], axis=1))  # the same edge in triangles i and j = i + 1
    j = i + 1

    def corner(k, end):  # the corner node of row k's triangle at vertex key[k, end]
        return np.where(directed[k, 0] == key[k, end], node_a[k], node_b[k])

    rows = np.concatenate([corner(i, 0), corner(i, 1)])
    cols = np.concatenate([corner(j, 0), corner(j, 1)])
    graph = coo_matrix((np.ones(len(rows), np.int8), (rows, cols)), shape=(3 * m, 3 * m))
    _, label = connected_components(graph, directed=False)
    vertex = t.reshape(-1)
    fan = np.unique(vertex * (3 * m) + label)  # one entry per (vertex, fan)
    fans = np.bincount(fan // (3 * m), minlength=len(surface.points))
    return np.flatnonzero(fans > 1).astype(np.int64)


# ------------------------------------------------------------------------------ self-intersections

def _orient(a, b, c, d):
    """det[b - a, c - a, d - a] (vectorized): > 0 when d lies on the side of (a, b, c)'s normal."""
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)


def _edge_crosses(p, q, a, b, c, tol):
    """bool: segment p-q crosses triangle a-b-c strictly inside both (all arrays (n, 3))."""
    sp, sq = _orient(a, b, c, p), _orient(a, b, c, q)
    cross = ((sp > tol) & (sq < -tol)) | ((sp < -tol) & (sq > tol))
    o1, o2, o3 = _orient(p, q, a, b), _orient(p, q, b, c), _orient(p, q, c, a)
    inside = ((o1 > tol) & (o2 > tol) & (o3 > tol)) | ((o1 < -tol) & (o2 < -tol) & (o3 < -tol))
    return cross & inside


def _coplanar_overlap(A, B, shared, tol2):
    """bool: coplanar triangles A, B (n, 3, 3) overlap in more than an edge or vertex: two edges
    cross strictly, or a vertex of one not shared with the other lies strictly inside it."""
    normal = np.cross(A[:, 1] - A[:, 0], A[:, 2] - A[:, 0])
    drop = np.argmax(np.abs(normal), axis=1)  # project on the plane of the two other axes
    keep = np.array([[1, 2], [0, 2], [0, 1]])[drop]
    a2 = np.take_along_axis(A, keep[:, None, :], axis=2)
    b2 = np.take_along_axis(B, keep[:, None, :], axis=2)

    def side(o, u, v):
        return (u[:, 0] - o[:, 0]) * (v[:, 1] - o[:, 1]) - (u[:, 1] - o[:, 1]) * (v[:, 0] - o[:, 0])

    hit = np.zeros(len(A), bool)
    for i in range(3):
        for j in range(3):
            p, q = a2[:, i], a2[:, (i + 1) % 3]
            r, s = b2[:, j], b2[:, (j + 1) % 3]
            d1, d2, d3, d4 = side(p, q, r), side(p, q, s), side(r, s, p), side(r, s, q)
            hit |= (d1 * d2 < -tol2) & (d3 * d4 < -tol2)
    for X, Y, own in ((a2, b2, shared[:, :, 0]), (b2, a2, shared[:, :, 1])):
        area = side(Y[:, 0], Y[:, 1], Y[:, 2])
        for k in range(3):
            inside = np.ones(len(X), bool)
            for e in range(3):
                inside &= side(Y[:, e], Y[:, (e + 1) % 3], X[:, k]) * np.sign(area) > np.sqrt(tol2)
            hit |= inside & ~own[:, k]
    return hit


def _candidate_pairs(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """int64 (k, 2) pairs i < j of boxes (lo, hi) (m, 3) that overlap, found through a grid: every
    box is listed in each cell it touches, the boxes sharing a cell are paired, and a pair is kept
    in the one cell that holds the lower corner of the two boxes' overlap (so once, unsorted)."""
    m = len(lo)
    size = np.max(hi - lo, axis=1)
    cell = max(CELL * float(np.median(size)), 1e-300)
    origin = lo.min(axis=0)
    while True:  # coarsen until no more than 16 cells per box on average (long slivers)
        first = np.floor((lo - origin) / cell).astype(np.int64)
        last = np.floor((hi - origin) / cell).astype(np.int64)
        span = last - first + 1
        count = np.prod(span, axis=1)
        if count.sum() <= 16 * m + 64:
            break
        cell *= 2.0
    dims = last.max(axis=0) + 1
    owner = np.repeat(np.arange(m), count)
    local = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    sx, sy = span[owner, 0], span[owner, 1]
    key = (first[owner, 0] + local % sx) + dims[0] * ((first[owner, 1] + (local // sx) % sy)
                                                     + dims[1] * (first[owner, 2] + local // (sx * sy)))
    order = np.argsort(key, kind="stable")
    key, owner = key[order], owner[order]
    starts = np.flatnonzero(np.concatenate([[True], key[1:] != key[:-1]]))
    group = np.diff(np.append(starts, len(key)))
    later = np.repeat(starts + group, group) - np.arange(len(key)) - 1  # partners after each entry in its cell
    a = np.repeat(np.arange(len(key)), later)
    b = a + 1 + np.arange(len(a)) - np.repeat(np.cumsum(later) - later, later)
    u, v = owner[a], owner[b]
    low = np.maximum(lo[u], lo[v])
    corner = np.floor((low - origin) / cell).astype(np.int64)
    keep = np.all(low <= np.minimum(hi[u], hi[v]), axis=1) & \
        (corner[:, 0] + dims[0] * (corner[:, 1] + dims[1] * corner[:, 2]) == key[a])
    u, v = u[keep], v[keep]
    return np.stack([np.minimum(u, v), np.maximum(u, v)], axis=1)


def self_intersections(surface: TriangleSurface) -> np.ndarray:
    """int64 (k, 2): the pairs of triangles (i < j) that cross each other (see the module
    documentation); empty for a surface without self-intersections. 1.8 s for a Marching Tetrahedra
    surface of 145k triangles (1.0M pairs of overlapping boxes) on the development machine."""
    t = surface.triangles
    if len(t) < 2:
        return np.zeros((0, 2), np.int64)
    a, b, c = _corners(surface)
    tri = np.stack([a, b, c], axis=1)
    lo, hi = tri.min(axis=1), tri.max(axis=1)
    pairs = _candidate_pairs(lo, hi)
    if len(pairs) == 0:
        return pairs
    i, j = pairs[:, 0], pairs[:, 1]
    ti, tj = t[i], t[j]
    shared = ti[:, :, None] == tj[:, None, :]  # (k, 3, 3): corner r of i is corner s of j
    own_i = shared.any(axis=2)  # corner r of i is a vertex of j
    own_j = shared.any(axis=1)
    nshared = own_i.sum(axis=1)
    extent = np.max(hi - lo, axis=1)
    tol = _TOUCH * np.maximum(extent[i], extent[j]) ** 3
    # which side of the other's plane each vertex lies on: a pair whose unshared vertices of one
    # lie strictly on one side of the other's plane cannot cross (most pairs, the neighbours, go here)
    normal = np.cross(b - a, c - a)
    offset = np.einsum("ij,ij->i", normal, a)
    p = surface.points
    side_b = np.einsum("kd,kmd->km", normal[i], p[tj]) - offset[i][:, None]
    side_a = np.einsum("kd,kmd->km", normal[j], p[ti]) - offset[j][:, None]

    def separated(side, own):
        return np.all((side > tol[:, None]) | own, axis=1) | np.all((side < -tol[:, None]) | own, axis=1)

    hit = nshared >= 3  # the same triangle twice
    look = np.flatnonzero(~(separated(side_b, own_j) | separated(side_a, own_i)) & (nshared < 3))
    if len(look):
        # the exact tests on the pairs left, in coordinates centred on each pair (less rounding)
        A, B = tri[i[look]], tri[j[look]]
        centre = A.mean(axis=1, keepdims=True)
        A, B = A - centre, B - centre
        tol_l, own_il, own_jl = tol[look], own_i[look], own_j[look]
        found = np.zeros(len(look), bool)
        for r in range(3):  # edges (r, r+1) of one triangle against the other, where they share no vertex
            s = (r + 1) % 3
            for X, Y, own in ((A, B, own_il), (B, A, own_jl)):
                idx = np.flatnonzero(~(own[:, r] | own[:, s]))
                if len(idx):
                    found[idx] |= _edge_crosses(X[idx, r], X[idx, s], Y[idx, 0], Y[idx, 1], Y[idx, 2], tol_l[idx])
        # coplanar pairs (every vertex of one in the other's plane) and folds over a shared edge
        flat = np.stack([_orient(A[:, 0], A[:, 1], A[:, 2], B[:, k]) for k in range(3)], axis=1)
        idx = np.flatnonzero(np.all(np.abs(flat) <= tol_l[:, None], axis=1))
        if len(idx):
            scale2 = (tol_l[idx] / _TOUCH) ** (2 / 3)
            found[idx] |= _coplanar_overlap(A[idx], B[idx], shared[look[idx]], (_TOUCH * scale2) ** 2)
        hit[look] |= found
    return pairs[hit]


# ----------------------------------------------------------------------------------------- units

def check_units(surface: TriangleSurface) -> None:
    """InputError unless the surface's bounding box spans MIN_EXTENT_MM to MAX_EXTENT_MM, read
    as millimetres; the message names the unit the numbers are likely in."""
    if len(surface.triangles) == 0:
        return
    used = surface.points[np.unique(surface.triangles)]
    extent = used.max(axis=0) - used.min(axis=0)
    largest = float(extent.max())
    box = " x ".join(f"{e:.3g}" for e in extent)
    if largest < MIN_EXTENT_MM:
        guess = "metres (scale by 1000, or units='m')" if largest < 0.5 else "centimetres (scale by 10, or units='cm')"
        raise InputError(f"the surface spans {box}: read as millimetres it is smaller than {MIN_EXTENT_MM:g} mm, "
                         f"smaller than any vessel a scanner shows; it is probably in {guess}")
    if largest > MAX_EXTENT_MM:
        raise InputError(f"the surface spans {box}: read as millimetres it is larger than {MAX_EXTENT_MM:g} mm, "
                         "larger than a body; it is probably in micrometres (scale by 0.001, or units='um')")


def check_surface(surface: TriangleSurface, *, intersections: bool = True) -> None:
    """InputError naming the first problem that makes ``surface`` unusable as a vessel wall:
    no triangles, degenerate triangles, non-manifold edges or vertices, wrong units, and (when
    ``intersections``) self-intersections. Holes are open_ends'."""
    require_surface(surface)
    if len(surface.triangles) == 0:
        raise InputError("the surface has no triangles")
    if not np.all(np.isfinite(surface.points)):
        raise InputError("the surface has non-finite (NaN or infinite) point coordinates")
    p, t = surface.points, surface.triangles
    problems = (  # (what was found, its message from the count and the first one)
        (degenerate_triangles, lambda n, k: f"{n} degenerate (zero-area) triangle(s), the first {k} with corners "
                                            f"{t[k].tolist()} at {_at(p[t[k]].mean(axis=0))}: remove them (or merge "
                                            "their short edges) first"),
        (non_manifold_edges, lambda n, e: f"{n} non-manifold edge(s) (shared by three or more triangles), the first "
                                          f"between vertices {e[0]} and {e[1]} at {_at(p[e].mean(axis=0))}: a vessel "
                                          "wall has two triangles at every edge (one at an open end)"),
        (non_manifold_vertices, lambda n, v: f"{n} non-manifold vertex/vertices (where pieces of the surface touch at "
                                             f"a point only), the first {v} at {_at(p[v])}: separate the pieces or "
                                             "join them by triangles"),
    )
    for find, message in problems:
        found = find(surface)
        if len(found):
            raise InputError(message(len(found), found[0].tolist()))
    check_units(surface)
    if intersections:
        pairs = self_intersections(surface)
        if len(pairs):
            i, j = (int(v) for v in pairs[0])
            where = surface.points[surface.triangles[[i, j]].reshape(-1)].mean(axis=0)
            raise InputError(f"the surface intersects itself: {len(pairs)} pair(s) of triangles cross, the first "
                             f"{i} and {j} near {_at(where)}; a vessel wall must not pass through itself")
