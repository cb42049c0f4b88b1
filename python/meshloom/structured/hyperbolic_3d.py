"""Hyperbolic grid generation in 3-D: march orthogonal layers away from a structured surface patch.

The grid marches along r_xi x r_eta of the surface (right-handed i, j, k); order the surface so
that this normal points into the domain. See cpp/include/meshloom/structured/hyperbolic_3d.hpp.
"""
from __future__ import annotations

from .._arrays import real_array
from .._core import InputError
from .._core import structured as _s
from ..progress import ProgressArg, progress_callback
from .grid import StructuredGrid

__all__ = ["hyperbolic_3d", "EDGE_CONDITIONS"]

EDGE_CONDITIONS = ("free", "constant-x", "constant-y", "constant-z", "pole")
_EDGE_NAMES = ("i_min", "i_max", "j_min", "j_max")


def _edges(edges) -> tuple[str, str, str, str]:
    if isinstance(edges, str):
        return (edges,) * 4
    if isinstance(edges, dict):
        unknown = set(edges) - set(_EDGE_NAMES)
        if unknown:
            raise InputError(f"unknown edge name(s) {sorted(unknown)}; use {', '.join(_EDGE_NAMES)}")
        return tuple(str(edges.get(name, "free")) for name in _EDGE_NAMES)
    edges = tuple(edges)
    if len(edges) != 4:
        raise InputError("edges must give four conditions (i_min, i_max, j_min, j_max), a dict or one string")
    return tuple(str(e) for e in edges)


def hyperbolic_3d(surface, distances, *, periodic=(False, False), edges="free", dissipation: float = 0.4,
                  volume_smoothing: int = 10, progress: ProgressArg = None, name: str | None = None) -> StructuredGrid:
    """March a volume grid from ``surface`` ((ni, nj, 3) points or a surface StructuredGrid)
    through the layer ``distances`` (increasing; the first is the first-cell height, see
    ``layer_distances``). Returns a StructuredGrid of shape (ni[+1], nj[+1], len(distances) + 1, 3)
    whose k = 0 layer is the surface.

    periodic: (in i, in j); a periodic direction must not repeat its first line, the grid does.
    edges: condition of each non-periodic edge, as a 4-tuple (i_min, i_max, j_min, j_max), a dict
        with those keys (missing ones are "free") or one string for all: "free" (the edge point
        steps as far as its inner neighbour: along its own surface normal at the wall, turning
        to the neighbour's direction at the outer layer), "constant-x", "-y", "-z" (the edge
        stays on that symmetry plane; its points must lie on one) or "pole": the edge is one point
        (a sphere's or a body of revolution's axis in longitude-latitude order; the other direction
        must be periodic, with at least two rings beside each pole). The pole marches along its
        ring's mean normal by the layer distances, falling back further out toward its layer's
        smooth continuation where the ring lags (a sharp tip). A free edge whose
        points coincide across a periodic direction is a pole.
    dissipation: Chan-Steger smoothing coefficient, as in ``hyperbolic``.
    volume_smoothing: neighbour-averaging passes of the cell volumes per layer.
    Raises InputError for a bad surface (wrong shape, NaN, zero or parallel tangents, coincident
    points other than a pole's, a pole across a non-periodic direction) and MeshingError naming
    the layer and cell that would fold.
    """
    if isinstance(surface, StructuredGrid):
        name = name or surface.name
        surface = surface.points
    s = real_array(surface, "surface", ndim=3, last=(3,))
    d = real_array(distances, "distances", ndim=1)
    try:
        pi, pj = (bool(p) for p in periodic)
    except (TypeError, ValueError):
        raise InputError(f"periodic must be a pair of booleans (in i, in j), got {periodic!r}") from None
    e = _edges(edges)
    with progress_callback(progress, s.shape[0] * s.shape[1] * (len(d) + 1)) as callback:
        points = _s.hyperbolic_3d(s, d, pi, pj, *e, float(dissipation), int(volume_smoothing), callback)
    return StructuredGrid(points, name=name or "hyperbolic-3d")
