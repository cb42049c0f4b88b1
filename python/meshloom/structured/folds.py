"""Folded cells of a 2-D block as the airfoil and cascade grids count them: a cell with a
non-positive Jacobian at any corner or at its centre. A dart-shaped (non-convex) cell passes the
centre and diagonal tests, but a solver sees a negative volume at its reflex corner, so it counts.
"""
from __future__ import annotations

import numpy as np

from .._core import MeshingError
from .grid import StructuredGrid
from .quality import grid_quality

__all__ = ["folded_mask", "folded_cells", "fold_count", "check_unfolded"]


def folded_mask(fields: dict) -> np.ndarray:
    """Per cell, True where folded, from a grid_quality result's ``fields``."""
    return (fields["min_corner_jacobian"] <= 0) | (fields["jacobian"] <= 0)


def folded_cells(points: np.ndarray) -> np.ndarray:
    """(i, j) of the folded cells of an (ni, nj, 2) block."""
    return np.argwhere(folded_mask(grid_quality(StructuredGrid(points)).fields))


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
