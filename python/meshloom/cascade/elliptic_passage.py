"""Elliptic smoothing of a cascade passage's H block (``cascade_grid(..., method="elliptic")``).

The algebraic H passage (transfinite interpolation in pieces cut at the blade edges, Hermite
blending only between the noses) has kinks where its pieces meet and lines that leave the blades
28-44 degrees off the normal near the leading and trailing edges, with first cells 0.69-1.46
times the request there. The elliptic solver (lecture 3.4) solves it from that start with
Hilgenstock-White wall control on both blades, j = 0 and j = nj - 1 (``wall_range`` and
``wall_range_top``) and the requested first cell, and interior control from the algebraic grid:
P (the spacing along i) smoothed along the lines across the passage, which irons out the kinks
of the cut lines, and Q (the spacing across) kept, the algebraic grid's wall clustering.
Smoothing Q along i too lowered the worst cell more (59.5 -> 52.3 deg, NACA 6412 at stagger 30)
but mixed the spacing of the lines that fan into a blade edge into their neighbours: next to the
edges the second cell off the wall became 2-3.5 times the first (normal growth 0.31 -> 1.9-2.5).
Boundary points stay; the blade edges are corners and keep the topology's skew. O- and C-type
passages are not smoothed: their inner blocks are hyperbolic (orthogonal at the wall already) and
smoothing the H block around them, its interface held, folded or worsened half the trials.

The periodic lines are held where the algebraic grid put them (point for point one pitch apart, as
before). The solver can take them as translated pairs instead (``elliptic(translated_pairs=...)``)
and they then float so that lines cross them smoothly. On the eleven passages of
benchmarks/cascade_elliptic.py floating downstream pairs removed the kinks there (8-21 deg ->
0.6-1.4 deg), unfolded, but took 30-188 iterations instead of 28-44 (23 s at 321 x 97: a floating
line's place along the periodic line is tied only weakly, through the thin cells beside it) and
made NACA 23012's worst cell worse (62.4 -> 70.1 deg); upstream, where an H-grid's lines fan into
the leading edge from both sides of the periodic line (kinks up to 80 deg next to it), floating
lines bent into the nose and folded. Held lines are the default for that reason.
"""
from __future__ import annotations

import dataclasses

from .._core import InputError, MeshingError
from ..structured.elliptic import elliptic, floor_note
from ..structured.grid import StructuredGrid

__all__ = ["smooth_passage", "check_method", "METHODS"]

METHODS = ("algebraic", "elliptic")


def check_method(method: str, topology: str) -> None:
    """InputError unless ``method`` is one of METHODS and fits ``topology``."""
    if method not in METHODS:
        raise InputError(f"cascade method must be one of {', '.join(METHODS)}, got {method!r}")
    if method == "elliptic" and topology != "H":
        raise InputError(f"method 'elliptic' is for H-type passages, not {topology}: the {topology} block's lines "
                         "already leave the blade orthogonally (hyperbolic), and smoothing the H block around it "
                         "with the interface held folded 4 of 10 trial passages and made the worst cell worse in "
                         "4 more")


def smooth_passage(grid, tolerance: float = 1e-8, max_iterations: int = 300, progress=None):
    """``grid`` (a CascadeGrid) with its passage block solved by the elliptic equations (see the
    module documentation). The result's ``elliptic`` holds iterations, residual, converged, the
    residual's round-off floor and the
    smoothing passes (P, Q) used: (5, 0), or (0, 0) (the algebraic grid's control kept, wall
    control only) where smoothed control folds a cell. MeshingError if both fold."""
    check_method("elliptic", grid.topology)
    blocks = grid.multiblock.blocks
    index = 0  # the passage block (a blunt TE's base block, 1, stays algebraic)
    ranges = {face: r for face, r in grid.walls}
    passage = blocks[index]
    errors = []
    for passes in ((5, 0), (0, 0)):
        try:
            out = elliptic(passage, wall_control=True, first_cell=grid.first_cell * grid.chord,
                           wall_range=ranges["jmin"], wall_range_top=ranges["jmax"], smoothing_passes=passes,
                           tolerance=tolerance, max_iterations=max_iterations, progress=progress)
            break
        except MeshingError as error:
            errors.append(f"smoothing passes {passes}: {error}")
    else:
        raise MeshingError("elliptic smoothing of the cascade passage folds a cell (" + "; ".join(errors) +
                           "): use method 'algebraic', more points or another periodic_shift")
    new_blocks = list(blocks)
    new_blocks[index] = StructuredGrid(out.grid.points, name=passage.name)
    multi = dataclasses.replace(grid.multiblock, blocks=new_blocks)
    multi.check(1e-12)
    notes = list(grid.notes)
    if passes == (0, 0):
        notes.append("elliptic smoothing with smoothed control folded the passage: its control is the algebraic "
                     "grid's (wall control only)")
    if not out.converged:
        notes.append(f"the elliptic passage did not converge: residual {out.residual:.2g} after {out.iterations} "
                     f"iterations (tolerance {tolerance:g})")
    info = {**out.summary(), "smoothing_passes": list(passes), "wall_angle_max_deg": out.wall_angle_max_deg,
            "first_cell_max_error": out.first_cell_max_error}
    notes += [n for n in [floor_note(info, tolerance, "elliptic passage")] if n]
    return dataclasses.replace(grid, multiblock=multi, notes=notes, method="elliptic", elliptic=info)
