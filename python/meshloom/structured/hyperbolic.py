"""Hyperbolic grid generation in 2-D: march orthogonal layers away from a curve.

The grid marches to the left of the curve's direction; for the outside of an airfoil pass its
contour clockwise. See cpp/include/meshloom/structured/hyperbolic.hpp for the scheme.
"""
from __future__ import annotations

import numpy as np

from .._arrays import real_array
from .._core import InputError
from .._core import structured as _s
from ..progress import ProgressArg, progress_callback
from .grid import StructuredGrid
from .stretching import geometric

__all__ = ["hyperbolic", "layer_distances"]


def layer_distances(n: int, first_cell: float, distance: float) -> np.ndarray:
    """The n - 1 distances from the wall of layers 1..n-1 growing geometrically from
    ``first_cell`` to ``distance`` (the smallest possible largest growth ratio)."""
    return geometric(n, first_cell, distance)[1:] * distance


def hyperbolic(curve, distances, *, periodic: bool = False, ends=("free", "free"), dissipation: float = 0.4,
               area_smoothing: int = 10, progress: ProgressArg = None, name: str = "hyperbolic") -> StructuredGrid:
    """March a grid from ``curve`` ((n, 2) points) through the layer ``distances`` (increasing,
    the first one is the first-cell height; see ``layer_distances``).

    periodic: the curve is closed (do not repeat its first point); the grid gets n + 1 i-lines.
    ends: for open curves, what the first and last points do: "free", "constant-x" (stay on their
        x = const line, as a C-grid's outflow) or "constant-y".
    dissipation: Chan-Steger smoothing coefficient (scaled by the step-to-spacing ratio, the
        distance from the wall and a grid-convergence sensor; implicit = 2x explicit).
    area_smoothing: neighbour-averaging passes of the cell areas per layer, weighted from 0 at the
        wall to 1/2 at the outer layer (in full where the step is at least 4 spacings along the
        layer, less where it is shorter); they keep lines from converging at concave corners.
    Each line aims at its layer's distance: one that lags behind catches up, one ahead of it is
    not pulled back (that would undo the area smoothing that spreads converging lines).
    A sharp convex corner (the curve turning away from the grid by more than 120 degrees, such as
    an O-grid's sharp trailing edge) marches along the wall's bisector through exactly the
    requested distances and its neighbours fan out around it.
    Raises MeshingError naming the layer and point where a cell would fold.
    """
    c = real_array(curve, "curve", ndim=2, last=(2,))
    d = real_array(distances, "distances", ndim=1)
    if len(ends) != 2:
        raise InputError("ends must give two end conditions (first point, last point)")
    with progress_callback(progress, len(c) * (len(d) + 1)) as callback:
        points = _s.hyperbolic_2d(c, d, bool(periodic), ends[0], ends[1], float(dissipation), int(area_smoothing),
                                  callback)
    return StructuredGrid(points, name=name)
