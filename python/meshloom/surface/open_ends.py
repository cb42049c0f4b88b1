"""The open ends of a vessel surface: the boundary loops where inlets and outlets were cut off.

    boundary_loops(surface) -> [int64 (m,) vertex loops]   open_ends(surface) -> [OpenEnd]

A boundary edge is an edge of one triangle only; the boundary edges form loops, each traced in the
direction its triangles run along it. An open end is a *clean* loop: a cut across a vessel, which
:func:`open_ends` checks loop by loop (each failure an InputError naming the hole and where it is):

- simple: the rim passes no vertex twice and its projection on its best-fit plane does not cross
  itself;
- not a small hole: at least MIN_RIM_EDGES edges (a missing triangle or a missing vertex fan leaves
  a rim of 3 to 7 edges, a 3-voxel vessel cut across a Marching Tetrahedra surface about 15);
- not a crack: the enclosed area is at least MIN_ROUNDNESS of a circle's of the same perimeter
  (4 pi A / P^2: 1 for a circle, 0.84 for an ellipse of aspect 2, 0 for a slit);
- planar: no rim vertex leaves the best-fit plane by more than MAX_PLANE_DEVIATION x the radius;
- across the vessel: the wall at the rim runs through the plane (|wall normal . end normal| below
  MAX_WALL_ALIGNMENT on average); a hole punched into the wall has the wall lying in its plane.

Each end's ``centre`` is the area centroid of the rim polygon in its plane, ``normal`` the plane's
unit normal pointing out of the vessel (away from the wall next to the rim: the winding of the
triangles is not needed), ``radius`` the mean distance from the centre to the rim (weighted by the
edge lengths), ``area`` the enclosed area and ``rim`` the loop's vertex indices in order.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._core import InputError
from .triangle_surface import TriangleSurface

__all__ = ["OpenEnd", "boundary_loops", "open_ends", "MIN_RIM_EDGES", "MIN_ROUNDNESS", "MAX_PLANE_DEVIATION",
           "MAX_WALL_ALIGNMENT"]

MIN_RIM_EDGES = 8
MIN_ROUNDNESS = 0.2
MAX_PLANE_DEVIATION = 0.25
MAX_WALL_ALIGNMENT = 0.7


@dataclass
class OpenEnd:
    """An open end (inlet or outlet) of a vessel, or a cross-section where an image cuts a vessel:
    ``centre`` (3,) mm, ``normal`` (3,) unit, pointing out of the vessel, ``radius`` mm, ``area``
    mm^2 of the cross-section, ``rim`` int64 indices of the points around it (a surface's rim
    vertices in order, or the boundary points next to an image border), and ``where``: what it is
    ("boundary loop 2", "image border i = 0", ...)."""

    centre: np.ndarray
    normal: np.ndarray
    radius: float
    area: float
    rim: np.ndarray
    where: str = ""

    def as_dict(self) -> dict:
        return {"centre_mm": self.centre.tolist(), "normal": self.normal.tolist(), "radius_mm": float(self.radius),
                "area_mm2": float(self.area), "rim_points": int(len(self.rim)), "where": self.where}


def _at(point) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in point) + ") mm"


def boundary_loops(surface: TriangleSurface) -> list[np.ndarray]:
    """The loops of boundary edges (edges of one triangle), each an int64 array of vertex indices
    in the direction the triangles run along it, longest first. InputError where a rim passes a
    vertex twice (two holes touching at a vertex, or a rim that touches itself): no simple loop."""
    tri = surface.triangles
    if len(tri) == 0:
        return []
    directed = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    undirected = np.sort(directed, axis=1)
    _, inverse, counts = np.unique(undirected[:, 0] * len(surface.points) + undirected[:, 1], return_inverse=True,
                                   return_counts=True)
    rim = directed[counts[inverse] == 1]
    if len(rim) == 0:
        return []
    starts, outgoing = np.unique(rim[:, 0], return_counts=True)
    if np.any(outgoing > 1):
        v = int(starts[np.argmax(outgoing)])
        raise InputError(f"a hole's rim passes vertex {v} at {_at(surface.points[v])} more than once (holes that "
                         "touch at a vertex, or a rim that touches itself): not a clean open end")
    following = dict(zip(rim[:, 0].tolist(), rim[:, 1].tolist()))
    loops = []
    while following:
        first, v = next(iter(following.items()))
        loop = [first]
        del following[first]
        while v != first:
            loop.append(v)
            nxt = following.pop(v, None)
            if nxt is None:  # cannot happen on a surface of triangles (every rim vertex has one edge in, one out)
                raise InputError(f"the boundary edges at vertex {v} do not close into a loop")
            v = nxt
        loops.append(np.asarray(loop, dtype=np.int64))
    loops.sort(key=len, reverse=True)
    return loops


def _segments_cross(p: np.ndarray) -> bool:
    """Whether the closed 2-D polygon ``p`` (m, 2) has two non-adjacent edges that cross."""
    a, b = p, np.roll(p, -1, axis=0)
    m = len(p)
    i, j = np.triu_indices(m, 2)
    keep = (j - i) % m != m - 1  # the first and last edges are adjacent
    i, j = i[keep], j[keep]

    def side(o, u, v):
        return (u[..., 0] - o[..., 0]) * (v[..., 1] - o[..., 1]) - (u[..., 1] - o[..., 1]) * (v[..., 0] - o[..., 0])

    d1, d2 = side(a[i], b[i], a[j]), side(a[i], b[i], b[j])
    d3, d4 = side(a[j], b[j], a[i]), side(a[j], b[j], b[i])
    return bool(np.any((d1 * d2 < 0) & (d3 * d4 < 0)))


def _fit_loop(points: np.ndarray):
    """(centre, unit normal by the loop's winding, radius, area, largest deviation from the plane,
    perimeter, 2-D coordinates) of a closed polygon (m, 3)."""
    nxt = np.roll(points, -1, axis=0)
    length = np.linalg.norm(nxt - points, axis=1)
    weight = 0.5 * (length + np.roll(length, 1))
    mean = (weight[:, None] * points).sum(axis=0) / weight.sum()
    vector_area = 0.5 * np.cross(points - mean, nxt - mean).sum(axis=0)
    d = points - mean
    _, vectors = np.linalg.eigh((weight[:, None] * d).T @ d)
    normal = vectors[:, 0]
    if normal @ vector_area < 0:
        normal = -normal
    u = vectors[:, 2]
    v = np.cross(normal, u)
    flat = np.stack([d @ u, d @ v], axis=1)
    nflat = np.roll(flat, -1, axis=0)
    fan = 0.5 * (flat[:, 0] * nflat[:, 1] - flat[:, 1] * nflat[:, 0])
    area = float(fan.sum())
    centre2 = ((flat + nflat) / 3 * fan[:, None]).sum(axis=0) / area if abs(area) > 0 else flat.mean(axis=0)
    centre = mean + centre2[0] * u + centre2[1] * v
    radius = float((weight * np.linalg.norm(flat - centre2, axis=1)).sum() / weight.sum())
    deviation = float(np.abs(d @ normal).max())
    return centre, normal, radius, abs(area), deviation, float(length.sum()), flat


def open_ends(surface: TriangleSurface, loops: list[np.ndarray] | None = None) -> list[OpenEnd]:
    """The open ends of ``surface``, largest radius first (see the module documentation for the
    checks; InputError for the first hole that is not a clean open end). ``loops``: the surface's
    boundary loops when already traced (boundary_loops)."""
    loops = boundary_loops(surface) if loops is None else loops
    if not loops:
        return []
    tri = surface.triangles
    p = surface.points
    face_normal = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
    face_normal /= np.maximum(np.linalg.norm(face_normal, axis=1, keepdims=True), 1e-300)
    # for each directed rim edge (a, b): the triangle holding it and that triangle's third vertex
    directed = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    third = np.concatenate([tri[:, 2], tri[:, 0], tri[:, 1]])
    owner = np.tile(np.arange(len(tri)), 3)
    rim_vertex = np.zeros(len(p), bool)
    for loop in loops:
        rim_vertex[loop] = True
    candidate = np.flatnonzero(rim_vertex[directed[:, 0]] & rim_vertex[directed[:, 1]])
    by_edge = {(int(a), int(b)): k for k, (a, b) in zip(candidate, directed[candidate])}
    ends = []
    for n, loop in enumerate(loops):
        centre, normal, radius, area, deviation, perimeter, flat = _fit_loop(p[loop])
        where = f"a hole of {len(loop)} edges at {_at(centre)}"
        if len(loop) < MIN_RIM_EDGES:
            raise InputError(f"{where}, {2 * radius:.3g} mm across, is too small to be an open end (a cut vessel "
                             f"end has a rim of at least {MIN_RIM_EDGES} edges): close the hole or remove the "
                             "triangles around it")
        roundness = 4 * np.pi * area / perimeter ** 2
        if roundness < MIN_ROUNDNESS:
            raise InputError(f"{where} is a crack, not an open end: it encloses {area:.3g} mm^2 for a rim of "
                             f"{perimeter:.3g} mm ({100 * roundness:.0f} % of a circle's area, at least "
                             f"{100 * MIN_ROUNDNESS:.0f} % needed); close it")
        if deviation > MAX_PLANE_DEVIATION * radius:
            raise InputError(f"{where} is not planar: its rim leaves its best-fit plane by {deviation:.3g} mm "
                             f"({100 * deviation / radius:.0f} % of its radius {radius:.3g} mm, at most "
                             f"{100 * MAX_PLANE_DEVIATION:.0f} %); an open end is a cut across the vessel")
        if _segments_cross(flat):
            raise InputError(f"{where} is not a simple closed curve: its rim crosses itself")
        edges = [by_edge[(int(a), int(b))] for a, b in zip(loop, np.roll(loop, -1))]
        alignment = float(np.abs(face_normal[owner[edges]] @ normal).mean())
        if alignment > MAX_WALL_ALIGNMENT:
            raise InputError(f"{where} is a hole in the vessel wall, not an open end: the wall around it lies in "
                             f"its plane (|wall normal . hole normal| = {alignment:.2f} on average, at most "
                             f"{MAX_WALL_ALIGNMENT} for a cut across a vessel); close it")
        # out of the vessel: away from the wall next to the rim
        inner = p[third[edges]] - centre
        if (inner @ normal).mean() > 0:
            normal = -normal
        ends.append(OpenEnd(centre, normal, radius, area, loop.copy(), f"boundary loop {n}"))
    ends.sort(key=lambda e: e.radius, reverse=True)
    return ends
