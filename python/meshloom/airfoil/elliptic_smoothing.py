"""Method "elliptic" of the airfoil grids: a marched C- or O-grid solved by the elliptic equations
(meshloom.structured.elliptic), the marched grid its initial grid and its interior control
(``smooth_marched``); and the advice, in airfoil_grid's terms, when a solve folds (``elliptic_advice``,
for the H blocks too)."""
from __future__ import annotations

from contextlib import contextmanager

from .._core import MeshingError
from ..structured.elliptic import elliptic, floor_note
from ..structured.grid import StructuredGrid
from .marching import Marched

__all__ = ["smooth_marched", "elliptic_advice"]


def smooth_marched(marched: Marched, topology: str, farfield: float, first_cell: float, interior_control: str,
                   tolerance: float, max_iterations: int, progress, notes: list[str], wake_cut: int = 0,
                   held_cut: bool = False) -> tuple[StructuredGrid, float]:
    """The grid of ``marched`` (``topology`` "C" or "O", marched to ``farfield`` chords) solved by
    ``elliptic`` with wall control for the first cell ``first_cell`` (in the contour's units) and
    ``interior_control``, to ``tolerance`` within ``max_iterations``. ``wake_cut``: the points of
    each half of a C-grid's wake cut (0: no cut); ``held_cut``: an O-grid's branch cut held where
    the march put it (a Dirichlet cut) instead of solved through. Where the grid marched farther
    than the farfield folds in the solve, the one marched to the farfield itself is solved instead
    (its correction's note is replaced by one that says so). The solve's notes are appended to
    ``notes``. Returns the solved grid (metadata["elliptic"]: the solve's summary) and the chords to
    which its layers were marched."""
    # Hilgenstock-White wall control brings the lines to 90 degrees and the first cell to the
    # request; the cut is solved through (unless held: a sharp trailing edge's O-grid, o_grid.py).
    # The marched lines all carry the same layer distances, so Q varies along xi only by the
    # wall's curvature, a real term: smoothing it along xi moved the first lines at thin noses.
    # P is smoothed along eta. Over NACA 0004-23012 O/C at 120x40-350x100 and first cells 1e-5 -
    # 1e-3 (90 grids): 90 converge unfolded (89 with Q smoothed too: 0004 O 200x60 at 1e-4
    # folded), the coarse grids less skewed (0012 C 120x40 at 1e-5: 38 against 51 degrees).
    def solve(initial: StructuredGrid):
        with elliptic_advice(topology, interior_control):
            return elliptic(initial, periodic_i=topology == "O", wake_points=wake_cut,
                            first_cell=first_cell, interior_control=interior_control,
                            periodic_cut=not held_cut, smoothing_passes=(5, 0), tolerance=tolerance,
                            max_iterations=max_iterations, progress=progress)

    grid, marched_to = marched.grid, marched.marched_to
    try:
        solved = solve(grid)
    except MeshingError:
        # The grid marched farther can fold where the one marched to the farfield itself
        # solves (NACA 6409 blunt O 121 x 31, first cell 1e-3, farfield 5: 5.58 folded).
        if marched.uncorrected is None:
            raise
        grid = marched.uncorrected
        notes.remove(marched.correction_note)
        notes.append(f"elliptic: the grid marched to {marched_to:.3g} chords (to reach the farfield at its "
                     f"nearest) folds in the solve; solved on the grid marched to {farfield:g} chords")
        marched_to = farfield
        solved = solve(grid)
    if not solved.converged:
        notes.append(f"elliptic solve stopped at residual {solved.residual:.2e} after {solved.iterations} "
                     "iterations (not converged)")
        notes += [n for n in [floor_note(solved.summary(), tolerance)] if n]
    notes.append(f"elliptic: {solved.iterations} iterations, residual {solved.residual:.2e}")
    return StructuredGrid(solved.grid.points, name=grid.name, metadata={"elliptic": solved.summary()}), marched_to


@contextmanager
def elliptic_advice(topology: str, interior_control: str = "initial"):
    """The elliptic solver's fold, with advice in the airfoil grid's terms: its own ("start from a
    better initial grid or smooth the control functions less") names nothing airfoil_grid takes."""
    try:
        yield
    except MeshingError as error:
        start = "algebraic" if topology == "H" else "hyperbolic"
        control = "" if interior_control == "initial" else ", interior_control 'initial'"
        raise MeshingError(f"the elliptic solve of the {topology}-grid folds ({error}); the {start} grid it starts "
                           f"from builds (method 'hyperbolic'), or try a smaller first_cell{control} or more "
                           "points") from None
