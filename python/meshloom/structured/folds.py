"""Folded cells of a 2-D block as the airfoil and cascade grids count them: a cell with a
non-positive Jacobian at any corner or at its centre. A dart-shaped (non-convex) cell passes the
centre and diagonal tests, but a solver sees a negative volume at its reflex corner, so it counts.
"""
from __future__ import annotations

import numpy as np

from .._arrays import real_array
from .._core import InputError, MeshingError

__all__ = ["folded_mask", "folded_cells", "fold_count", "check_unfolded"]


def folded_mask(fields: dict) -> np.ndarray:
    """Per cell, True where folded, from a grid_quality result's ``fields``."""
    return (fields["min_corner_jacobian"] <= 0) | (fields["jacobian"] <= 0)


def folded_cells(points: np.ndarray) -> np.ndarray:
    """(i, j) of the folded cells of a planar (ni, nj, 2) block (InputError for any other shape): the
    corner Jacobians of grid_quality (the centre one is their mean, so it cannot be the only
    non-positive one), computed here alone: the whole quality report cost as much as marching an
    airfoil grid."""
    p = real_array(points, "block points", ndim=3, last=(2,))
    if p.shape[0] < 2 or p.shape[1] < 2:
        raise InputError(f"block points: a block needs at least 2 x 2 points, got {p.shape[0]} x {p.shape[1]}")
    a, b, c, d = p[:-1, :-1], p[1:, :-1], p[1:, 1:], p[:-1, 1:]  # corners (0,0), (1,0), (1,1), (0,1)

    def cross(u, v):
        return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

    low_i, high_i, low_j, high_j = b - a, c - d, d - a, c - b  # edges along increasing index
    corners = np.minimum(np.minimum(cross(low_i, low_j), cross(low_i, high_j)),
                         np.minimum(cross(high_i, low_j), cross(high_i, high_j)))
    return np.argwhere(~(corners > 0))


def fold_count(points: np.ndarray) -> tuple[int, tuple[int, int] | None]:
    """(number of folded cells, the first of them or None)."""
    bad = folded_cells(points)
    return len(bad), (tuple(int(v) for v in bad[0]) if len(bad) else None)


def check_unfolded(points: np.ndarray, block: str, advice: str, error: type = MeshingError) -> None:
    """MeshingError (or ``error``) naming the block, the count, the first folded cell and where it is."""
    count, where = fold_count(points)
    if count:
        i, j = where
        x, y = points[i:i + 2, j:j + 2].reshape(-1, 2).mean(axis=0)
        raise error(f"the {block} folds: {count} cell(s) with a non-positive corner Jacobian, the first at "
                    f"cell (i={i}, j={j}) near ({x:.4g}, {y:.4g}); {advice}")
