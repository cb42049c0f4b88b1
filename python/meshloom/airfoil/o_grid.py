"""O-grid around an airfoil (lecture 3.1's branch cut): the j = 0 line runs clockwise around the
closed contour (a blunt trailing edge's base included) and the first and last i-lines are the cut.
The grid is marched from that line to the farfield (marching.py) and, with method "elliptic",
solved on (elliptic_smoothing.py). Lengths are in chords unless a chord is given.
"""
from __future__ import annotations

import numpy as np

from .base_block import base_points_for
from .elliptic_smoothing import smooth_marched
from .marching import march
from .section import Airfoil, redistribute, usual_te_spacing
from .surface_spacing import unramped_note, usual_le_spacing

__all__ = ["o_grid"]


def o_grid(airfoil: Airfoil, ni: int, nj: int, first_cell: float, farfield: float, method: str, notes: list[str], *,
           le_spacing: float | None, te_spacing: float | None, te_growth: float | None, dissipation: float,
           interior_control: str, tolerance: float, max_iterations: int, progress) -> tuple:
    """The O-grid of airfoil_grid (its arguments, checked there; lengths in chords): ni points
    around the contour (a blunt trailing edge's base included, about te_spacing apart), redistributed
    with le_spacing and te_spacing (defaults that suit the point count) and te_growth, nj from the
    wall to the farfield. The notes are appended to ``notes``. Returns (grid, wall, cuts, blocks,
    walls, marched_to) as AirfoilGrid takes them: one block (blocks None), walls only around a
    blunt trailing edge (the surface and the base, whose corners end them)."""
    walls = None
    if airfoil.sharp_te:
        te = te_spacing or usual_te_spacing(ni)
        unramped_note(notes, te_growth, te, usual_te_spacing(ni))
        foil = redistribute(airfoil, ni, le_spacing or usual_le_spacing(ni, airfoil), te, te_growth=te_growth,
                            te_blend_spacing=None if te_growth is None else usual_te_spacing(ni))
        loop = foil.points[::-1][:-1]  # clockwise; a closed loop does not repeat its first point
        # The marching treats the TE as a convex corner (hyperbolic.hpp): its line leaves along
        # the bisector with the requested spacing, but the wall meets it at nearly 180 degrees.
        notes.append("an O-grid around a sharp trailing edge has a singular corner there (the two cells at "
                     "the trailing edge are skewed by about 90 deg minus half the trailing-edge angle); "
                     "a C-grid fits better")
    else:
        te = te_spacing or usual_te_spacing(ni)
        n_base = _base_points(airfoil, te)
        n_surf = ni + 1 - n_base
        unramped_note(notes, te_growth, te, usual_te_spacing(n_surf))
        foil = redistribute(airfoil, n_surf, le_spacing or usual_le_spacing(n_surf, airfoil), te, n_base,
                            te_growth=te_growth,
                            te_blend_spacing=None if te_growth is None else usual_te_spacing(n_surf))
        # Clockwise: lower TE -> LE -> upper TE, then down the base (its corners are on the surface).
        loop = np.vstack([foil.points[::-1], foil.base[::-1][1:-1]])
        # The base's corners end wall ranges, so that the report leaves them out as edges: the
        # wall tangent there is no tangent, and the corner line's height read across it was
        # 1.29 times the first cell (NACA 6409, 121 x 31, 1e-3).
        walls = [(0, "jmin", (0, n_surf - 1)), (0, "jmin", (n_surf - 1, len(loop)))]
    marched = march(loop, "O", f"{airfoil.name or 'airfoil'}-O", airfoil, nj, first_cell, farfield, method == "layers",
                    dissipation, progress, notes)
    grid, marched_to = marched.grid, marched.marched_to
    wall = (0, len(loop))
    cuts = [((0, 0), (len(loop), len(loop)))]  # the first and last i-lines
    if method == "elliptic":
        # An O-grid's branch cut from a sharp trailing edge leaves a singular corner: solved through,
        # the corner line is pulled into the edge and folds its cells; it is held on the edge's
        # bisector where the hyperbolic march put it (a Dirichlet cut, the edge point without wall control).
        if airfoil.sharp_te:
            notes.append("elliptic: the branch cut from the sharp trailing edge is held on the edge's bisector")
        grid, marched_to = smooth_marched(marched, "O", farfield, first_cell * airfoil.chord, interior_control,
                                          tolerance, max_iterations, progress, notes, held_cut=airfoil.sharp_te)
    return grid, wall, cuts, None, walls, marched_to


def _base_points(airfoil: Airfoil, te_spacing: float) -> int:
    return base_points_for(airfoil.te_gap / airfoil.chord, te_spacing)
