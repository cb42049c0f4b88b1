"""C-grid around an airfoil (lecture 3.1's wake cut): the j = 0 line runs from the lower outflow
along the wake to the trailing edge, clockwise around the airfoil and back along the wake to the
upper outflow; the two wake halves are the cut, coincident point for point. The grid is marched
from that line to the farfield (marching.py) and, with method "elliptic", solved on
(elliptic_smoothing.py).

Around a blunt trailing edge the C-grid's wake lines leave the two trailing-edge points and a base
block fills the wake between them (i from the base to the outflow, j from the lower to the upper
wake line), connected to the C block along both wake lines (base_block.py). The base is a wall and
is resolved as one: the wake lines leave it with the first cell, and its points across are
clustered from both corners with the first cell (base_across); the surface is graded toward the
corners (te_growth, BASE_GROWTH by default). Lengths are in chords unless a chord is given.
"""
from __future__ import annotations

import numpy as np

from .._core import InputError
from ..structured.stretching import tanh_one_sided
from .base_block import BASE_GROWTH, clustered_base, with_base_block
from .elliptic_smoothing import smooth_marched
from .marching import march
from .section import Airfoil, redistribute, usual_te_spacing
from .surface_spacing import unramped_note, usual_le_spacing

__all__ = ["c_grid"]


def c_grid(airfoil: Airfoil, ni: int, nj: int, first_cell: float, farfield: float, method: str, notes: list[str], *,
           wake_points: int | None, le_spacing: float | None, te_spacing: float | None, te_growth: float | None,
           dissipation: float, interior_control: str, tolerance: float, max_iterations: int, progress) -> tuple:
    """The C-grid of airfoil_grid (its arguments, checked there; lengths in chords): ni points
    along the j = 0 line, wake_points (default ni // 7, at least 5) on each wake half, the rest on
    the surface, redistributed with le_spacing and te_spacing (defaults that suit the point count;
    around a blunt trailing edge the first cell, ramped by te_growth), nj from the wall to the
    farfield. The notes are appended to ``notes``. Returns (grid, wall, cuts, blocks, walls,
    marched_to) as AirfoilGrid takes them: blocks (the C block and the base block) and walls only
    around a blunt trailing edge, cuts (the wake cut) only around a sharp one."""
    chord = airfoil.chord
    n_wake = int(wake_points or max(ni // 7, 5))
    n_surf = ni - 2 * (n_wake - 1)
    if n_surf < 21:
        raise InputError(f"ni = {ni} leaves {n_surf} points on the airfoil after {n_wake} per wake half: "
                         "use a larger ni or fewer wake_points")
    # A blunt base is a wall: the wake lines leave its corners with the first cell (the base
    # block's cells off the base), and the surface meets them there with the same spacing. With
    # the usual TE spacing the C block's wall line jumped ~300x at the corners and the march
    # folded (NACA 0012, 350 x 100, first cell 1e-5: layer 5). From the corners the spacing
    # grows by BASE_GROWTH up to the usual TE spacing, and the usual tanh runs on from there:
    # without that ramp the tanh from the first cell left the mid-chord spacing 0.028 chords
    # (0.014 with the usual TE spacing; 0.0205 with the ramp, which takes 32 points a side).
    te = te_spacing or (usual_te_spacing(n_surf) if airfoil.sharp_te else first_cell)
    growth = te_growth
    if growth is None and not airfoil.sharp_te and not te_spacing:
        growth = BASE_GROWTH
    le = le_spacing or usual_le_spacing(n_surf, airfoil)
    # The base block's points across the base come from base_across, not redistribute's.
    n_base = None if airfoil.sharp_te else 2
    unramped_note(notes, te_growth, te, usual_te_spacing(n_surf))
    try:
        foil = redistribute(airfoil, n_surf, le, te, n_base, te_growth=growth,
                            te_blend_spacing=None if growth is None else usual_te_spacing(n_surf))
    except InputError as error:
        if te_growth is not None:
            raise
        # Too few surface points for the ramp (e.g. ni 120, first cell 1e-5: it would take 38 of
        # the 44 points on each side, and the tanh on the other 6 jump): the tanh from the
        # first cell, as without it.
        foil = redistribute(airfoil, n_surf, le, te, n_base)
        notes.append(f"the surface is not graded from the trailing-edge corners ({error}); its spacing grows "
                     "from the first cell as one tanh")
    surface = foil.points[::-1]  # clockwise: lower TE -> LE -> upper TE
    te_ds = float(np.linalg.norm(surface[1] - surface[0])) if airfoil.sharp_te else first_cell * chord
    jump = float(np.linalg.norm(surface[1] - surface[0])) / te_ds
    jump = max(jump, 1 / jump)
    if jump > 1.5:  # only a te_spacing the user gave
        notes.append(f"the C block's wall line jumps {jump:.3g}x in spacing at the blunt trailing edge's corners "
                     f"(te_spacing {te:g} on the surface, the first cell {first_cell:g} along the wake lines); "
                     "a te_spacing near the first cell avoids it")
    x_out = float(max(surface[0, 0], surface[-1, 0])) + farfield * chord
    lower_wake = _wake(surface[0], te_ds, x_out - surface[0, 0], n_wake)
    upper_wake = _wake(surface[-1], te_ds, x_out - surface[-1, 0], n_wake)
    curve = np.vstack([lower_wake[::-1][:-1], surface, upper_wake[1:]])
    name = f"{airfoil.name or 'airfoil'}-C"
    marched = march(curve, "C", name, airfoil, nj, first_cell, farfield, method == "layers", dissipation, progress,
                    notes, wake_cut=n_wake if airfoil.sharp_te else None)
    grid, marched_to = marched.grid, marched.marched_to
    wall = (n_wake - 1, n_wake - 1 + n_surf - 1)
    cuts = [((0, n_wake - 1), (ni - 1, ni - n_wake))] if airfoil.sharp_te else []
    blocks, walls = None, None
    if not airfoil.sharp_te:
        base = clustered_base(foil.base[0], foil.base[-1], first_cell * chord)
        blocks = with_base_block(grid, base, lower_wake, upper_wake, wall)
        walls = [(0, "jmin", wall), (1, "imin", (0, len(base) - 1))]
        notes.append(f"a base block of {n_wake} x {len(base)} points fills the wake behind the blunt trailing "
                     f"edge, clustered from both corners with the first cell across the base and along the wake")
    if method == "elliptic":
        # Around a blunt TE the wake lines border the base block: they stay where they are (no cut).
        grid, marched_to = smooth_marched(marched, "C", farfield, first_cell * chord, interior_control, tolerance,
                                          max_iterations, progress, notes, wake_cut=n_wake if airfoil.sharp_te else 0)
        if blocks is not None:  # the base block as built, around the solved C block
            blocks = with_base_block(grid, blocks.blocks[1].points[0], blocks.blocks[1].points[:, 0],
                                     blocks.blocks[1].points[:, -1], wall)
    return grid, wall, cuts, blocks, walls, marched_to


def _wake(te: np.ndarray, first: float, length: float, n: int) -> np.ndarray:
    """n points from the trailing edge downstream along +x (the free-stream direction)."""
    s = tanh_one_sided(n, first, length) * length
    return np.stack([te[0] + s, np.full(n, te[1])], axis=-1)
