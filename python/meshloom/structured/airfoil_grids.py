"""Body-fitted grids around airfoils: C- and O-topologies (lecture 3.1's branch cuts) marched by
the hyperbolic solver, optionally solved on by the elliptic solver (method "elliptic": the
hyperbolic grid is its initial grid and its interior control).

C-grid (wake cut): the j = 0 line runs from the lower outflow along the wake to the trailing
edge, clockwise around the airfoil and back along the wake to the upper outflow; the two wake
halves are the cut, coincident point for point. O-grid (branch cut): the j = 0 line runs
clockwise around the closed contour (a blunt trailing edge's base included) and the first and
last i-lines are the cut. Lengths are in chords unless a chord is given.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .._core import InputError
from .airfoil import Airfoil, redistribute
from .grid import StructuredGrid
from .elliptic import elliptic
from .hyperbolic import hyperbolic, layer_distances
from .multiblock import BoundaryPatch, Connection, MultiBlockGrid
from .quality import grid_quality
from .stretching import tanh_one_sided

__all__ = ["AirfoilGrid", "airfoil_grid", "TOPOLOGIES", "METHODS"]

TOPOLOGIES = ("C", "O")
METHODS = ("hyperbolic", "elliptic")


@dataclass
class AirfoilGrid:
    """A grid around an airfoil with what a solver needs to know about it."""

    grid: StructuredGrid
    airfoil: Airfoil
    topology: str
    method: str
    first_cell: float
    farfield: float
    wall: tuple[int, int]          # i-range (inclusive) of the j = 0 line on the airfoil surface
    cuts: list[tuple[tuple[int, int], tuple[int, int]]]  # j = 0 ranges that coincide point for point
    seconds: float
    notes: list[str] = field(default_factory=list)

    def multiblock(self) -> MultiBlockGrid:
        """The grid with its cut as a connection and named boundaries (wall, farfield, outflow),
        as CGNS and SU2 files need them."""
        ni = self.grid.points.shape[0]
        if self.topology == "C":
            (a0, a1), (b0, b1) = self.cuts[0]
            cut = Connection(0, "jmin", 0, "jmin", (-1,), "wake-cut", range_a=(a0, a1), range_b=(b1, b0))
            patches = [BoundaryPatch(0, "jmin", "wall", "airfoil", range=self.wall),
                       BoundaryPatch(0, "jmax", "farfield", "farfield"),
                       BoundaryPatch(0, "imin", "outflow", "outflow-lower"),
                       BoundaryPatch(0, "imax", "outflow", "outflow-upper")]
        else:
            cut = Connection(0, "imin", 0, "imax", (1,), "branch-cut")
            patches = [BoundaryPatch(0, "jmin", "wall", "airfoil", range=(0, ni - 1)),
                       BoundaryPatch(0, "jmax", "farfield", "farfield")]
        grid = MultiBlockGrid([self.grid], [cut], patches)
        grid.check()
        return grid

    def report(self) -> dict:
        """Quality figures a CFD user checks before running: folds, skew, growth, wall
        orthogonality and first-cell height achieved against requested, farfield distance."""
        p = self.grid.points
        q = grid_quality(self.grid)
        i0, i1 = self.wall
        wall, first = p[i0:i1 + 1, 0], p[i0:i1 + 1, 1]
        tangent = np.gradient(wall, axis=0)
        off = first - wall
        cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
        angle = np.degrees(np.arctan2(np.abs(np.einsum("ij,ij->i", tangent, off)), np.abs(cross)))
        height = np.abs(cross) / np.linalg.norm(tangent, axis=1)
        normal_spacing = np.linalg.norm(np.diff(p, axis=1), axis=-1)
        growth = normal_spacing[:, 1:] / normal_spacing[:, :-1] - 1
        surface = self.airfoil.points
        outer = p[:, -1]
        far = np.min(np.linalg.norm(outer[:, None, :] - surface[None, ::4, :], axis=-1), axis=1)
        skew = q.fields["max_angle_deviation_deg"]
        return {
            "topology": self.topology, "method": self.method, "points": list(p.shape[:2]),
            "seconds": self.seconds, "folded_cells": int(q.folded),
            "max_skew_deg": float(np.nanmax(skew)),
            "max_skew_deg_excluding_trailing_edge": float(np.nanmax(np.delete(skew, self._te_cells(), axis=0))),
            "max_normal_growth": float(growth.max()),
            "median_normal_growth": float(np.median(growth.max(axis=1))),
            "wall_orthogonality_max_deviation_deg": float(angle[1:-1].max()),
            "first_cell_requested": self.first_cell,
            "first_cell_min": float(height[1:-1].min()), "first_cell_max": float(height[1:-1].max()),
            "farfield_requested": self.farfield, "farfield_min": float(far.min()), "farfield_max": float(far.max()),
            "notes": list(self.notes),
        }

    def _te_cells(self) -> list[int]:
        i0, i1 = self.wall
        cells = {i0 - 1, i0, i1 - 1, i1}
        return sorted(c for c in cells if 0 <= c < self.grid.points.shape[0] - 1)


def _wake(te: np.ndarray, first: float, length: float, n: int) -> np.ndarray:
    """n points from the trailing edge downstream along +x (the free-stream direction)."""
    s = tanh_one_sided(n, first, length) * length
    return np.stack([te[0] + s, np.full(n, te[1])], axis=-1)


def _le_spacing(n: int) -> float:
    """A leading-edge spacing (chords) that suits n surface points: about a fifth of uniform."""
    return 0.4 / n


def _te_spacing(n: int) -> float:
    return 0.8 / n


def airfoil_grid(airfoil: Airfoil, topology: str = "C", ni: int = 350, nj: int = 100, first_cell: float = 1e-5,
                 farfield: float = 15.0, method: str = "hyperbolic", wake_points: int | None = None,
                 le_spacing: float | None = None, te_spacing: float | None = None, dissipation: float = 0.4,
                 progress=None) -> AirfoilGrid:
    """A body-fitted grid of ni x nj points around ``airfoil`` (a meshloom.structured.airfoil.Airfoil).

    first_cell and farfield are in chords; le_spacing / te_spacing (chords) default to values that
    suit ni. wake_points: points on each wake half of a C-grid (default ni // 7).
    """
    topology = topology.upper()
    if topology not in TOPOLOGIES:
        raise InputError(f"topology must be one of {', '.join(TOPOLOGIES)}, got '{topology}' "
                         "(H-grids around airfoils are not implemented yet)")
    if method not in METHODS:
        raise InputError(f"method '{method}' is not available for airfoil grids yet (available: {', '.join(METHODS)})")
    if not (isinstance(ni, (int, np.integer)) and isinstance(nj, (int, np.integer)) and ni >= 21 and nj >= 5):
        raise InputError(f"ni must be >= 21 and nj >= 5, got {ni} x {nj}")
    chord = airfoil.chord
    if not (first_cell > 0 and farfield > 0):
        raise InputError("first_cell and farfield must be positive (chords)")
    if first_cell * (nj - 1) >= farfield:
        raise InputError(f"first cell {first_cell} chords with {nj} points cannot grow toward a farfield "
                         f"{farfield} chords away: it is too large (uniform spacing would be {farfield / (nj - 1):.3g})")
    if farfield <= 0.5:
        raise InputError(f"farfield {farfield} chords lies inside or at the body; use several chords (15 is usual)")
    notes: list[str] = list(airfoil.notes)
    start = time.perf_counter()
    distances = layer_distances(nj, first_cell * chord, farfield * chord)

    if topology == "C":
        if not airfoil.sharp_te:
            raise InputError("a C-grid around a blunt trailing edge needs a block behind the base, which is not "
                             "implemented yet: use topology O (it closes around the base) or a sharp trailing edge")
        n_wake = int(wake_points or max(ni // 7, 5))
        n_surf = ni - 2 * (n_wake - 1)
        if n_surf < 21:
            raise InputError(f"ni = {ni} leaves {n_surf} points on the airfoil after {n_wake} per wake half: "
                             "use a larger ni or fewer wake_points")
        foil = redistribute(airfoil, n_surf, le_spacing or _le_spacing(n_surf), te_spacing or _te_spacing(n_surf))
        surface = foil.points[::-1]  # clockwise: lower TE -> LE -> upper TE
        te_ds = float(np.linalg.norm(surface[1] - surface[0]))
        wake = _wake(surface[0], te_ds, farfield * chord, n_wake)
        curve = np.vstack([wake[::-1][:-1], surface, wake[1:]])
        grid = hyperbolic(curve, distances, ends=("constant-x", "constant-x"), dissipation=dissipation,
                          progress=progress, name=f"{airfoil.name or 'airfoil'}-C")
        wall = (n_wake - 1, n_wake - 1 + n_surf - 1)
        cuts = [((0, n_wake - 1), (ni - 1, ni - n_wake))]  # lower wake <-> upper wake, reversed
    else:
        if airfoil.sharp_te:
            foil = redistribute(airfoil, ni, le_spacing or _le_spacing(ni), te_spacing or _te_spacing(ni))
            loop = foil.points[::-1][:-1]  # clockwise; a closed loop does not repeat its first point
            notes.append("an O-grid around a sharp trailing edge has a singular corner there; a C-grid fits better")
        else:
            gap = float(np.linalg.norm(airfoil.points[0] - airfoil.points[-1]))
            te = te_spacing or _te_spacing(ni)
            n_base = max(3, int(np.ceil(gap / te)) + 1)
            n_surf = ni + 1 - n_base
            foil = redistribute(airfoil, n_surf, le_spacing or _le_spacing(n_surf), te, n_base)
            # Clockwise: lower TE -> LE -> upper TE, then down the base (its corners are on the surface).
            loop = np.vstack([foil.points[::-1], foil.base[::-1][1:-1]])
        grid = hyperbolic(loop, distances, periodic=True, dissipation=dissipation, progress=progress,
                          name=f"{airfoil.name or 'airfoil'}-O")
        wall = (0, len(loop))
        cuts = [((0, 0), (len(loop), len(loop)))]  # the first and last i-lines
    if method == "elliptic":
        # Hilgenstock-White wall control brings the lines to 90 degrees and the first cell to the
        # request; the cut is solved through.
        wake_cut = cuts[0][0][1] + 1 if topology == "C" else 0
        solved = elliptic(grid, periodic_i=topology == "O", wake_points=wake_cut, first_cell=first_cell * chord,
                          progress=progress)
        if not solved.converged:
            notes.append(f"elliptic solve stopped at residual {solved.residual:.2e} after {solved.iterations} "
                         "iterations (not converged)")
        notes.append(f"elliptic: {solved.iterations} iterations, residual {solved.residual:.2e}")
        grid = StructuredGrid(solved.grid.points, name=grid.name)
    seconds = time.perf_counter() - start
    return AirfoilGrid(grid, airfoil, topology, method, first_cell, farfield, wall, cuts, seconds, notes)
