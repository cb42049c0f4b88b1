"""Elliptic (Winslow / Thompson-Thames-Mastin) grid generation in 2-D, lecture 3.4.

Solves alpha (x_xixi + P x_xi) - 2 beta x_xieta + gamma (x_etaeta + Q x_eta) = 0 from an initial
grid, with interior control taken from that grid or Thomas-Middlecoff, Hilgenstock-White wall control
at j = 0 (90-degree lines and the requested first-cell height), periodic cuts and sliding boundary
points. See cpp/include/meshloom/structured/elliptic.hpp.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._core import InputError
from .._core import structured as _s
from ..progress import ProgressArg, progress_callback
from .grid import StructuredGrid

__all__ = ["EllipticResult", "elliptic", "residual_floor", "floor_note"]

WALL_CONTROLS = ("hilgenstock-white", "hold", "none")
INTERIOR_CONTROLS = ("initial", "thomas-middlecoff", "none")
SIDES = ("i_min", "i_max", "j_min", "j_max")
LINEAR_SOLVERS = ("direct", "multigrid")


@dataclass
class EllipticResult:
    grid: StructuredGrid
    iterations: int          # outer (Picard) iterations, one linear solve each
    factorizations: int      # sparse LU factorizations (or multigrid set-ups) among them
    residual: float          # relative residual reached (largest Jacobi correction / local spacing)
    initial_residual: float
    converged: bool
    wall_angle_max_deg: float    # largest deviation from 90 deg of the first line at the j = 0 wall
    first_cell_max_error: float  # largest |first height / requested - 1| there
    multigrid: bool              # the linear solves ran on multigrid to the end (no fallback to LU)
    krylov_iterations: int       # BiCGSTAB iterations over all multigrid solves
    residual_floor: float = 0.0  # round-off floor of the residual on the result (residual_floor())

    def summary(self) -> dict:
        """Whether the solve converged, its residual, iterations and round-off floor, as plain
        values (for reports)."""
        return {"converged": bool(self.converged), "residual": float(self.residual),
                "iterations": int(self.iterations), "residual_floor": float(self.residual_floor)}


def residual_floor(points) -> float:
    """The relative residual that round-off alone leaves on a grid (float64 (ni, nj, 2)): a stored
    position is exact to about eps = 2.2e-16 of its size |r|, and the residual is a point's
    Jacobi correction over its smaller local spacing min(|r_xi|, |r_eta|) (central differences),
    so it cannot fall much below eps |r| / min(|r_xi|, |r_eta|), the largest over the interior
    points. A C-grid's wake lines keep the first cell out to the outflow, ~farfield chords from
    the origin: eps (farfield + 1) / first cell. An O-grid's first cells are at the body, |r| ~ 1
    chord. Measured (NACA 0012, 350 x 100, tolerance 1e-8, 150-300 iterations): C-grids at
    farfield 5, 15 and 40 and first cells 3e-8 - 3e-7 stalled at 0.9-1.7 times this floor, the
    O-grid at 1e-8 at 1.01 times; with a tolerance of 2-4 times the floor they converged in 17-30
    iterations (C and O down to first cells of 1e-11)."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 3 or p.shape[0] < 3 or p.shape[1] < 3:
        return 0.0
    r_xi = 0.5 * np.linalg.norm(p[2:, 1:-1] - p[:-2, 1:-1], axis=-1)
    r_eta = 0.5 * np.linalg.norm(p[1:-1, 2:] - p[1:-1, :-2], axis=-1)
    spacing = np.minimum(r_xi, r_eta)
    size = np.linalg.norm(p[1:-1, 1:-1], axis=-1)
    ok = spacing > 0
    return float(np.finfo(float).eps * np.max(size[ok] / spacing[ok])) if np.any(ok) else 0.0


# A solve that stops unconverged with its residual within this factor of its round-off floor has
# met the floor, not too few iterations; a tolerance of MET_FACTOR times the floor is met (C-grids
# stalled at up to 1.7 times it and converged with 2-4 times it).
NEAR_FLOOR = 5.0
MET_FACTOR = 4.0


def floor_note(summary: dict, tolerance: float, what: str = "elliptic solve") -> str | None:
    """For a solve's summary() that stopped unconverged near its round-off floor: a note that the
    tolerance is below the floor, with a tolerance that can be met; None otherwise."""
    met = meetable_tolerance(summary)
    if met is None:
        return None
    floor = summary["residual_floor"]
    return (f"{what}: the tolerance {tolerance:g} is below the round-off floor of this grid's first cells: positions "
            f"round at ~2.2e-16 of their distance from the origin, {floor:.2g} of the smallest local spacing there, "
            f"and the residual stalls near that ({summary['residual']:.2g}; more iterations do not help); a tolerance "
            f"of {met:g} can be met, or a larger first cell lowers the floor")


def meetable_tolerance(summary: dict) -> float | None:
    """For a solve's summary() (or a report with its keys) that stopped unconverged within
    NEAR_FLOOR of its round-off floor: a tolerance that can be met; None otherwise."""
    floor = summary.get("residual_floor") or 0.0
    if summary["converged"] or not floor > 0 or summary["residual"] > NEAR_FLOOR * floor:
        return None
    return _one_digit_up(max(MET_FACTOR * floor, summary["residual"]))


def _one_digit_up(value: float) -> float:
    """``value`` rounded up to one significant digit (3.2e-8 -> 4e-8)."""
    scale = 10.0 ** np.floor(np.log10(value))
    return float(np.ceil(value / scale * (1 - 1e-12)) * scale)


def elliptic(grid, *, periodic_i: bool = False, wake_points: int = 0, wall_control: bool | str = True,
             first_cell: float = 0.0, periodic_cut: bool = True, interior_control: bool | str = True,
             smoothing_passes: int | tuple[int, int] = 5, wall_decay: float = 0.4, sliding: tuple[str, ...] = (),
             linear_solver: str = "multigrid", tolerance: float = 1e-8, max_iterations: int = 200,
             wall_range: tuple[int, int] | None = None, wall_range_top: tuple[int, int] | None = None,
             translated_pairs=(), translation=(0.0, 0.0), progress: ProgressArg = None) -> EllipticResult:
    """Solve the elliptic grid equations from ``grid`` (a StructuredGrid or float64 (ni, nj, 2) array).

    periodic_i: O-grid, the first and last i-lines are the same points (the branch cut).
    wake_points: C-grid, the first and last ``wake_points`` points of j = 0 coincide (the wake cut).
    wall_control: the lines leave j = 0 (its wall part) at 90 degrees with first-cell height
        ``first_cell`` (0 keeps the initial grid's heights). "hilgenstock-white" (or True):
        iterated P, Q corrections on the first line decaying as exp(-wall_decay (j - 1)) into the
        field, frozen once the first line is within 1e-4 of its height of the targets; "hold":
        the first line is placed on the wall normals and held; "none" (or False).
    interior_control: "initial" (or True): P, Q from the initial grid (its point distributions
        kept, its kinks smoothed over ``smoothing_passes``: P along eta and Q along xi, or a pair
        (P passes, Q passes)); "thomas-middlecoff": from the boundary
        point distributions, blended across (a C-grid's wake-cut points from the distribution across
        the cut); it assumes straight crossing lines, so around a strongly curved body with a very
        thin first cell (an airfoil at 1e-5 chord) the lines fold onto the nose or into the trailing
        edge: use "initial" there; "none" (or False): plain Winslow off the wall.
    sliding: sides ("i_min", "i_max", "j_min", "j_max") whose points slide along their initial
        polyline so that grid lines meet them at 90 degrees (corners stay).
    linear_solver: "multigrid" (default: BiCGSTAB with a line-relaxation multigrid preconditioner,
        cost ~N per solve; it falls back to the LU when a solve stalls or its step folds a cell:
        check ``multigrid`` in the result) or "direct" (sparse LU in nested-dissection order).
    wall_range: (i0, i1), the wall part of j = 0 (its end points, where the wall meets the rest of
        j = 0, are corners and left out); the rest of j = 0 stays fixed, e.g. an airfoil H block's
        cuts. None: all of j = 0 but its ends and a wake cut (grids with no cut only).
    wall_range_top: (i0, i1), a wall on j = nj - 1 under the same wall control (a cascade passage's
        second blade; its end points are corners, left out). None: j = nj - 1 stays fixed.
    translated_pairs: periodic pairs one ``translation`` (x, y) apart, as (first, last, offset)
        triples: point i of j = 0 (first <= i <= last) plus the translation is point i + offset of
        j = nj - 1 (a cascade passage's periodic lines, matched with an index offset). The j = 0
        points strictly inside a range are solved through the pair (their stencils reach the
        partner's neighbours, the j = nj - 1 points follow one translation away), so grid lines
        cross the periodic boundary smoothly; the ranges' end points stay. Under wall control
        ``wall_range`` must then say which part of j = 0 is wall.
    periodic_cut: False holds the cut points where they are (a Dirichlet cut: lecture 3.4's kink, or
        an O-grid's cut from a sharp trailing edge; its wall point is then not under wall control
        and not in ``wall_angle_max_deg``/``first_cell_max_error``).
    Iterates until the relative residual is below ``tolerance`` or ``max_iterations`` is reached
    (check ``converged``). Raises MeshingError if the iteration cannot avoid folding a cell.
    """
    points = grid.points if isinstance(grid, StructuredGrid) else grid
    name = grid.name if isinstance(grid, StructuredGrid) else "elliptic"
    for label, value in (("wake_points", wake_points), ("max_iterations", max_iterations)):
        if not _count(value):
            raise InputError(f"{label} must be a non-negative integer, got {value!r}")
    passes = (smoothing_passes, smoothing_passes) if np.ndim(smoothing_passes) == 0 else tuple(smoothing_passes)
    if len(passes) != 2 or not all(_count(v) for v in passes):
        raise InputError(f"smoothing_passes must be a non-negative integer or a pair of them (P passes, Q passes), "
                         f"got {smoothing_passes!r}")
    p_passes, q_passes = passes
    wall = _choice("wall_control", wall_control, WALL_CONTROLS, {True: "hilgenstock-white", False: "none"})
    interior = _choice("interior_control", interior_control, INTERIOR_CONTROLS, {True: "initial", False: "none"})
    sides = [sliding] if isinstance(sliding, str) else list(sliding)
    for side in sides:
        if side not in SIDES:
            raise InputError(f"sliding sides are {', '.join(SIDES)}; got {side!r}")
    wall_range = _wall_range(wall_range, "wall_range", "the wall part of j = 0", wall)
    wall_range_top = _wall_range(wall_range_top, "wall_range_top", "a wall on j = nj - 1", wall)
    pairs = _translated_pairs(translated_pairs)
    move = np.asarray(translation, dtype=float) if np.shape(translation) == (2,) else None
    if move is None or not np.all(np.isfinite(move)):
        raise InputError(f"translation must be two finite numbers (x, y), got {translation!r}")
    if not pairs and np.any(move != 0):
        raise InputError("translation moves translated_pairs' points onto their partners: give the pairs too")
    if linear_solver not in LINEAR_SOLVERS:
        raise InputError(f"linear_solver must be one of {', '.join(LINEAR_SOLVERS)}, got {linear_solver!r}")
    with progress_callback(progress, int(np.prod(np.shape(points)[:2]))) as callback:
        out = _s.elliptic_2d(points, bool(periodic_i), int(wake_points), wall != "none", float(first_cell),
                             bool(periodic_cut), interior != "none", int(p_passes), float(tolerance),
                             int(max_iterations), callback, wall_mode="hold" if wall == "hold" else "hilgenstock-white",
                             wall_decay=float(wall_decay),
                             interior_source="thomas-middlecoff" if interior == "thomas-middlecoff" else "initial",
                             sliding=sides, linear_solver=linear_solver,
                             wall_range=(int(wall_range[0]), int(wall_range[1])), smoothing_passes_q=int(q_passes),
                             translated_pairs=pairs, translation=(float(move[0]), float(move[1])),
                             wall_range_top=(int(wall_range_top[0]), int(wall_range_top[1])))
    return EllipticResult(StructuredGrid(out["points"], name=name), int(out["iterations"]),
                          int(out["factorizations"]), float(out["residual"]), float(out["initial_residual"]),
                          bool(out["converged"]), float(out["wall_angle_max_deg"]), float(out["first_cell_max_error"]),
                          bool(out["multigrid"]), int(out["krylov_iterations"]), residual_floor(out["points"]))


def _wall_range(value, name: str, what: str, wall: str) -> tuple[int, int]:
    """A wall range option: None -> (0, 0); InputError unless two non-negative integers under wall control."""
    if value is None:
        return (0, 0)
    if not _index_pair(value):
        raise InputError(f"{name} must be two non-negative integers (i0, i1), got {value!r}")
    if wall == "none":
        raise InputError(f"{name} picks {what} for wall control, which is off (wall_control none)")
    return value


def _index_pair(value) -> bool:
    return np.shape(value) == (2,) and all(_count(i) for i in value)


def _translated_pairs(value) -> list[tuple[int, int, int]]:
    """(first, last, offset) triples: first, last non-negative, offset any integer (within 2^62)."""
    message = "translated_pairs must be a list of (first, last, offset) triples of integers, first and last >= 0"
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
        raise InputError(f"{message}, got {value!r}")
    out = []
    for pair in value:
        ok = np.shape(pair) == (3,) and _count(pair[0]) and _count(pair[1]) and _integer(pair[2])
        if not ok or max(pair[0], pair[1], abs(pair[2])) >= 2 ** 62:
            raise InputError(f"{message}, got {pair!r}")
        out.append((int(pair[0]), int(pair[1]), int(pair[2])))
    return out


def _integer(value) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool)


def _count(value) -> bool:
    return _integer(value) and value >= 0


def _choice(label, value, names, aliases):
    """A named option that also takes True / False for its usual on / off values."""
    if isinstance(value, bool):
        return aliases[value]
    if value not in names:
        raise InputError(f"{label} must be one of {', '.join(names)} (or True / False), got {value!r}")
    return value
