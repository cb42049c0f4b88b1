"""Successive-layer grid generation (lecture 3.3): cells built on the bisector normals of a base
curve, one layer at a time, with the cell areas of eq. 3.3.5 and damping of oscillations.

How the lecture is read (new point from the area ratio, first cell rectangular, damping, concave
corners) is written out in cpp/include/meshloom/structured/successive_layers.hpp.
"""
from __future__ import annotations

import numbers
from typing import Optional

import numpy as np

from .._arrays import real_array
from .._core import InputError
from .._core import structured as _s
from ..progress import ProgressArg, progress_callback
from .grid import StructuredGrid

__all__ = ["successive_layers"]


def _count(value, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise InputError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def successive_layers(curve_points, L: float, N: int, s: float, epsilon: float = 0.25, damping: int = 5,
                      closed: Optional[bool] = None, corner_angle: float = 30.0, progress: ProgressArg = None, *,
                      corner_factor: float = 0.3, corner_width: int = 5, name: str = "layers") -> StructuredGrid:
    """N layers of cells over ``curve_points`` (float (n, 2), n >= 3 distinct points).

    L, N, s: the layer distances of eq. 3.3.1, delta_i = L (1 - exp(s i/N)) / (1 - exp(s)).
    epsilon: the cell-size control factor of eq. 3.3.5 in [0, 1] (0: areas from the wall edges, 1: from
    the current base curve). damping: passes of normal-distance averaging per layer (0: none).
    closed: None (closed when the first and last points coincide), True or False. An open curve's grid
    lies on the left of its point order; a closed curve's grid lies outside (a counter-clockwise curve
    is taken as p0, p[n-1], ..., p1, recorded as ``metadata["reversed"]``).
    corner_angle: concave turning angle [deg] above which h_i is varied linearly near the point, from
    ``corner_factor`` at the corner back to 1 over ``corner_width`` edges.

    Returns a StructuredGrid of shape (n, N + 1, 2), line j = 0 being the curve. Raises InputError for
    bad input (fewer than 3 points, NaN, repeated points, a self-touching curve, N < 1, epsilon
    outside [0, 1], ...) and MeshingError naming the layer and points where cells would fold.
    """
    p = real_array(curve_points, "curve_points", ndim=2, last=(2,))
    N = _count(N, "N", 1)
    damping = _count(damping, "damping", 0)
    corner_width = _count(corner_width, "corner_width", 1)
    if closed is not None and not isinstance(closed, (bool, np.bool_)):
        raise InputError(f"closed must be None, True or False, got {closed!r}")
    with progress_callback(progress, len(p) * (N + 1)) as callback:
        points = _s.successive_layers(p, float(L), N, float(s), float(epsilon), damping,
                                      None if closed is None else bool(closed), float(corner_angle),
                                      float(corner_factor), corner_width, callback)
    extent = float(np.abs(p - p[0]).max())
    ends_meet = bool(np.linalg.norm(p[-1] - p[0]) <= 1e-12 * extent)
    is_closed = bool(closed) if closed is not None else ends_meet
    loop = p[:-1] if ends_meet else p
    area2 = float(np.sum(loop[:, 0] * np.roll(loop[:, 1], -1) - np.roll(loop[:, 0], -1) * loop[:, 1]))
    metadata = {"method": "successive-layers", "L": float(L), "N": N, "s": float(s), "epsilon": float(epsilon),
                "damping": damping, "closed": is_closed, "reversed": is_closed and area2 > 0}
    return StructuredGrid(points, name=name, metadata=metadata)
