"""The block around the blade in O- and C-type passages (o_passage.py, c_passage.py), inside an H
block (h_passage.py).

The inner block is marched by the hyperbolic solver from the first cell at the wall to its
thickness (``o_thickness``, default DEFAULT_BLOCK_THICKNESS chords). Its outer line is shared
point for point with the H block: its upper half on the H block's j = 0 line, its lower half (one
pitch up, a periodic connection) on j = nj - 1. With a periodic shift (m1, m2) the two walls of the
H block differ by the offsets' difference in points, so the outer line is split that many points
off the middle (half_difference).
"""
from __future__ import annotations

import math

from .._arrays import integer_at_least
from .._core import InputError

__all__ = ["DEFAULT_BLOCK_THICKNESS", "block_layers", "half_difference", "inner_block_note"]

DEFAULT_BLOCK_THICKNESS = 0.1  # chords: the O or C block around the blade


def block_layers(layers: int | None, nj: int, first_cell: float, thickness: float, kind: str,
                 notes: list[str]) -> int:
    """Points across the O or C block: ``layers`` (o_layers) as given, by default nj // 2 (at least 9)
    or, where those do not fit a first cell that large in the block (NACA 2412, first cell 5e-3,
    nj 49: 24 points need 0.115 chords of 0.1), the points that take 3/4 of the uniform count."""
    n = integer_at_least(max(nj // 2, 9) if layers is None else layers, "o_layers", 5)
    if layers is None and first_cell * (n - 1) >= thickness:
        fit = math.floor(0.75 * thickness / first_cell + 1e-9)
        if fit >= 5:
            notes.append(f"the {kind} block has {fit} points across, not the default {n}: from a first cell of "
                         f"{first_cell:g} chords those do not fit in {thickness:g} chords")
            return fit
    if first_cell * (n - 1) >= thickness:
        change = "fewer o_layers" if layers is not None else "a smaller first_cell"
        raise InputError(f"first cell {first_cell:g} chords cannot grow over {n} {kind}-block points to "
                         f"o_thickness {thickness:g} chords: use a thicker {kind} block or {change}")
    return n


def half_difference(shift, difference: int, n: int, block: str) -> int:
    """Half the offsets' difference: the points by which the inner block's outer line moves its front
    split. InputError unless the difference is even and leaves points on both halves."""
    if difference % 2:
        raise InputError(f"periodic shift {shift}: around {block} the two offsets must differ by an even "
                         f"number of points (they differ by {difference})")
    if abs(difference) // 2 > n - 9:
        raise InputError(f"periodic shift {shift}: around {block} the two offsets may differ by at most "
                         f"{2 * (n - 9)} points here (they differ by {difference})")
    return difference // 2


def inner_block_note(notes: list[str], kind: str) -> None:
    """The passage block's fallback note, reworded: around an O or C block it is not at the wall."""
    fallback = "Hermite (orthogonal) blending at the blade folded this passage; the grid is linear TFI"
    if fallback in notes:
        notes[notes.index(fallback)] = (f"the passage block around the {kind} block is linear TFI (Hermite blending "
                                        f"there folded); the {kind} block holds the wall spacing and orthogonality")
