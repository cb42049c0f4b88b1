"""Elliptic (Winslow / Thompson-Thames-Mastin) grid generation in 3-D, lecture 3.4.

Solves sum_ij G_ij r_{xi^i xi^j} + sum_i G_ii P_i r_{xi^i} = 0 (G_ij = J^2 g^ij, the metric
cofactors; P_i = P, Q, R) from an initial grid, with the control functions taken from that grid
(``control="initial"``) or zero (``"none"``, plain Winslow), periodic directions for branch cuts
and fixed boundary points. See cpp/include/meshloom/structured/elliptic_3d.hpp.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._core import InputError
from .._core import structured as _s
from ..progress import ProgressArg, progress_callback
from .grid import StructuredGrid

__all__ = ["Elliptic3DResult", "elliptic_3d"]

CONTROLS = ("initial", "none")


@dataclass
class Elliptic3DResult:
    grid: StructuredGrid
    iterations: int          # outer (Picard) iterations, one linear solve per coordinate each
    residual: float          # relative residual reached (largest Jacobi correction / local spacing)
    converged: bool
    initial_residual: float = float("nan")
    linear_iterations: int = 0  # multigrid-preconditioned BiCGSTAB iterations, all solves together


def elliptic_3d(grid, *, periodic=(False, False, False), control: str = "initial", smoothing_passes: int = 5,
                tolerance: float = 1e-8, max_iterations: int = 200, progress: ProgressArg = None) -> Elliptic3DResult:
    """Solve the 3-D elliptic grid equations from ``grid`` (a StructuredGrid or float64
    (ni, nj, nk, 3) array); boundary points stay where they are.

    periodic: per index direction, True if its first and last planes are the same points (a
        cylinder's or an annulus' branch cut); the cut is solved through, so lines cross it smoothly.
    control: "initial" takes P, Q, R from the initial grid (its point distributions kept, its kinks
        smoothed over ``smoothing_passes``); "none" solves plain Winslow (P = Q = R = 0).
    Iterates until the relative residual is below ``tolerance`` or ``max_iterations`` is reached
    (check ``converged``). Raises InputError for a folded initial grid or fewer than 3 points in a
    direction (4 if periodic), MeshingError if the iteration cannot avoid folding a cell.
    """
    points = grid.points if isinstance(grid, StructuredGrid) else grid
    name = grid.name if isinstance(grid, StructuredGrid) else "elliptic-3d"
    if control not in CONTROLS:
        raise InputError(f"control must be one of {CONTROLS}, got {control!r}")
    flags = tuple(periodic)
    if len(flags) != 3 or not all(isinstance(f, (bool, np.bool_)) for f in flags):
        raise InputError(f"periodic must be three booleans (one per index direction), got {periodic!r}")
    for label, value in (("max_iterations", max_iterations), ("smoothing_passes", smoothing_passes)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
            raise InputError(f"{label} must be a non-negative integer, got {value!r}")
    with progress_callback(progress, int(np.prod(np.shape(points)[:3]))) as callback:
        out = _s.elliptic_3d(points, [bool(f) for f in flags], control == "initial", int(smoothing_passes),
                             float(tolerance), int(max_iterations), callback)
    return Elliptic3DResult(StructuredGrid(out["points"], name=name), int(out["iterations"]), float(out["residual"]),
                            bool(out["converged"]), float(out["initial_residual"]), int(out["linear_iterations"]))
