"""Marching a grid whose outer boundary reaches a requested distance from the body.

The hyperbolic marching's smoothing and area averaging take a share of every step, and its
catch-up of lagging lines is bounded, so with few large outer steps the lines fall short where
they fan out (NACA 0012 C 121 x 31 from a first cell of 1e-5: 11.4 of 15 chords at the nose; a
blunt NACA 2412 O 350 x 31 from 1e-6: 8.5 of 15 all round). Each march takes milliseconds, so the
grid is marched again toward a farther distance, found from the measured shortfall. The first cell
stays what the march function makes it: it re-solves its layers from the first cell to the new
distance. A stronger catch-up in the solver (the lagging lines' gain allowed up to 4 instead of
1.5) was tried first: it folded NACA 2412 blunt O 350 x 31 at layer 24 and 23012 C 250 x 31 at 30.
``nearest_distances`` measures the reach: each outer point's distance from the nearest contour point.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from .._core import InputError, MeshingError

__all__ = ["Reach", "march_to_farfield", "nearest_distances", "REACHED"]

REACHED = 0.99  # the nearest outer point is at the farfield from this fraction of it


@dataclass
class Reach:
    """What ``march_to_farfield`` built: the march's result, the distance it was marched to, how
    near its outer boundary came, and why the corrections stopped short (None if they did not)."""

    grid: Any
    aimed: float
    reached: float
    passes: int  # corrective marches kept (0: the first march reached)
    first: Any  # the march to the farfield itself, for a caller whose next step fails on ``grid``
    stopped: str | None = None


def march_to_farfield(march: Callable[[float], Any], farfield: float, nearest: Callable[[Any], float],
                      passes: int = 2) -> Reach:
    """``march(distance)`` marched toward ``farfield`` or, while the nearest point of its outer
    boundary (``nearest(result)``) is below REACHED of it, toward a farther distance: first the
    distance scaled by the shortfall (the reach grows about in proportion), then the secant
    through the last two marches. At most ``passes`` corrections. A correction that folds
    (MeshingError) or comes no nearer ends them with the best grid so far, and ``stopped`` says why."""
    if not farfield > 0:
        raise InputError(f"farfield must be a positive distance, got {farfield!r}")
    if isinstance(passes, bool) or not isinstance(passes, int) or passes < 0:
        raise InputError(f"passes must be a whole number >= 0, got {passes!r}")
    grid = march(farfield)
    best = Reach(grid, farfield, float(nearest(grid)), 0, grid)
    tried = [(0.0, 0.0), (farfield, best.reached)]
    for n in range(1, passes + 1):
        if best.reached >= REACHED * farfield:
            break
        (a0, r0), (a1, r1) = tried[-2:]
        slope = (r1 - r0) / (a1 - a0)
        if not slope > 0:
            best.stopped = f"marching farther (to {a1:.3g}) came no nearer"
            break
        aim = a1 + (farfield - r1) / slope
        try:
            grid = march(aim)
        except MeshingError as error:
            best.stopped = f"marching to {aim:.3g} folds ({error})"
            break
        reached = float(nearest(grid))
        tried.append((aim, reached))
        if reached <= best.reached:
            best.stopped = f"marching to {aim:.3g} came no nearer ({reached:.3g})"
            break
        best = Reach(grid, aim, reached, n, best.first)
    return best


def nearest_distances(points: np.ndarray, queries: np.ndarray) -> np.ndarray:
    """Per point of ``queries`` (float64 (m, 2)) the distance to the nearest of ``points`` (float64
    (n, 2)), exact: all pairs, in chunks of about 4M. A KD-tree (scipy.spatial) answers the same,
    but importing it took 0.34 s in a fresh process, 20 times the hyperbolic C-grid it served
    (NACA 0012, 350 x 100: 17 ms); all pairs of its 201 contour and 350 outer points take ~1 ms."""
    out = np.empty(len(queries))
    step = max(1, (1 << 22) // max(1, len(points)))
    for a in range(0, len(queries), step):
        d = queries[a:a + step, None, :] - points[None, :, :]
        out[a:a + step] = np.sqrt(np.einsum("ijk,ijk->ij", d, d).min(axis=1))
    return out
