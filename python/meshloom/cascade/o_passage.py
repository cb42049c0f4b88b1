"""O-type passage grid of a cascade: an O block around the blade inside an H block.

The O block is marched by the hyperbolic solver a short distance from the wall (lines orthogonal
to the blade, the first cell exact); the H block of the passage (h_passage.passage_block) is built
around the O block's outer line, which has no corners, instead of around the blade (see
inner_block.py for what the O and C blocks share). Around a blunt trailing edge the O block
closes around the base (blunt_edge.blunt_o_loop).
"""
from __future__ import annotations

import numpy as np

from .._arrays import positive_number
from .._core import InputError, MeshingError
from ..structured.folds import check_unfolded
from ..structured.grid import StructuredGrid
from ..structured.multiblock import BoundaryPatch, Connection, MultiBlockGrid
from .blade_section import segments_cross
from .blunt_edge import blunt_o_loop
from .h_passage import PassageGrid, auto_shifts, extension_rows, passage_block
from .inner_block import DEFAULT_BLOCK_THICKNESS, block_layers, half_difference, inner_block_note
from .periodic_shift import explicit_shift, least_skew, periodic_pairs, shift_candidates, shift_note, shifted_pairs

__all__ = ["o_type"]


def o_type(placed, s, chord, gamma, beta1, beta2, n_blade, n_rest, upstream, downstream, nj, first_cell, o_thickness,
           o_layers, nose, orthogonal, progress, notes, base=None, shift=(0, 0)) -> PassageGrid:
    """O-type passage grid: an O block around blade 0 (clockwise from its trailing edge, marched
    by the hyperbolic solver from the first cell to ``o_thickness`` chords) and the H block of the
    passage built around the O block's outer line instead of the blade, which has no corners: the
    outer line's upper half is part of the H block's j = 0 line, its lower half + one pitch part of
    the j = nj - 1 line, both point for point (the second a periodic connection, one pitch apart).
    The H block's lines leave the outer line orthogonally with the O block's outer spacing.
    Around a blunt trailing edge the loop takes in the base (``base``, lower TE -> upper TE) and
    starts at its middle point, where the outer line's two halves then meet (see blunt_o_loop)."""
    from ..structured.hyperbolic import hyperbolic, layer_distances  # loaded already; tests patch it here

    o_thickness = positive_number(DEFAULT_BLOCK_THICKNESS if o_thickness is None else o_thickness, "o_thickness")
    n_o = block_layers(o_layers, nj, first_cell, o_thickness, "O", notes)
    # Clockwise from the TE (or the base's middle): lower surface, LE at n - 1, upper surface.
    loop = placed[::-1][:-1] if base is None else blunt_o_loop(placed, base)
    n = (len(loop) + 2) // 2
    n_rest -= n - n_blade  # the outer line's base part takes points from the extensions: ni in all
    if n_rest < 10:
        raise InputError(f"ni leaves {n_rest - 2} points for the inflow and outflow extensions after the O "
                         f"block's {n} on each side of the blade (its base included): use a larger ni")
    distances = layer_distances(n_o, first_cell * chord, o_thickness * chord)
    try:
        o_block = hyperbolic(loop, distances, periodic=True, progress=progress, name="o-block").points
    except MeshingError as error:
        if base is None:
            raise
        gap = float(np.linalg.norm(base[-1] - base[0])) / chord
        raise MeshingError(f"{error}: the O block does not turn around the blunt trailing edge's base ({gap:.3g} "
                           f"chords, {len(base)} points) with a first cell of {first_cell:g} chords; give a "
                           "te_spacing near the base's thickness, a smaller first_cell, or use topology 'C' or 'H' "
                           "(a base block behind the trailing edge)") from None
    check_unfolded(o_block, "O block around the blade", f"use a thinner O block (o_thickness {o_thickness:g})")
    outer = o_block[:, -1]
    closed = outer
    if segments_cross(closed, closed + [0.0, s]):
        raise InputError(f"the O block ({o_thickness:g} chords thick) of one blade overlaps the next blade's at "
                         f"pitch {s / chord:g} chords: use a thinner O block (o_thickness)")
    ds = lambda a, b: float(np.linalg.norm(a - b))  # noqa: E731
    spacing = distances[-1] - distances[-2]

    def build(shift, trial_notes):
        m1, m2 = shift
        half = half_difference(shift, m2 - m1, n, "an O block")
        # The outer line is split at the TE and opposite the LE, the front split moved by (m2 - m1) / 2
        # points so that its lower half, the upper wall, has m2 - m1 more points than its upper half.
        # (Moving the rear split instead, off the TE, folded the tail in every case tried.)
        split = n - 1 + half
        o_upper, o_lower = outer[split:2 * n - 1], outer[:split + 1][::-1]  # front -> rear
        # The extensions get the points the lower wall took from the upper: ni in all.
        return passage_block(o_upper, o_lower, s, chord, gamma, beta1, beta2, n_rest + (m2 - m1) // 2, upstream,
                             downstream, ds(o_upper[1], o_upper[0]), ds(o_upper[-1], o_upper[-2]), nj, spacing,
                             nose, orthogonal, progress, trial_notes, shift=shift), split

    if shift == "auto":  # from the spacings of the unshifted halves; the split moves by a few points only
        m1, m2 = auto_shifts(outer[n - 1], outer[0], s, chord, beta1, beta2, n_rest, upstream, downstream,
                             ds(outer[n], outer[n - 1]), ds(outer[1], outer[0]), n)
        m2 -= (m2 - m1) % 2  # the halves differ by an even count
        shift, (p, split) = least_skew(build, shift_candidates(m1, m2, parity=True), notes)
    else:
        p, split = explicit_shift(build, shift, notes)
    m1, m2 = shift
    points, i_le, i_te, orthogonal = p.points, p.i_le, p.i_te, p.orthogonal
    h = StructuredGrid(points, name="passage")
    ni = len(points)
    pairs = shifted_pairs(i_le, i_te, ni - 1, m1, m2)
    connections = [Connection(0, "imin", 0, "imax", (1,), "branch-cut"),
                   Connection(1, "jmin", 0, "jmax", (1,), "o-upper", range_a=(i_le, i_te), range_b=(split, 2 * n - 2)),
                   Connection(1, "jmax", 0, "jmax", (-1,), "o-lower", range_a=(p.j_le, p.j_te), range_b=(0, split),
                              translation=(0.0, -s))]
    periodic_connections, periodic_patches = periodic_pairs(1, pairs, s)
    connections += periodic_connections
    boundaries = [BoundaryPatch(0, "jmin", "wall", "blade"),
                  BoundaryPatch(1, "imin", "inflow", "inlet"), BoundaryPatch(1, "imax", "outflow", "outlet")]
    boundaries += periodic_patches
    multi = MultiBlockGrid([StructuredGrid(o_block, name="o-block"), h], connections, boundaries)
    multi.check(1e-12)
    inner_block_note(notes, "O")
    shift_note(notes, shift)
    if base is None:
        notes.append("an O block around a sharp trailing edge has a singular corner there")
    else:
        notes.append(f"the O block closes around the blunt trailing edge: its base is part of the wall "
                     f"({len(base)} points, corners included)")
    walls = [("jmin", (0, 2 * n - 2))]
    if base is not None:  # the base's corners end wall ranges, so the report leaves them out as edges
        corner = (len(base) - 1) // 2
        ends = (0, corner, 2 * n - 2 - corner, 2 * n - 2)
        walls = [("jmin", (a, b)) for a, b in zip(ends[:-1], ends[1:])]
    return PassageGrid(multi, placed, walls, None, notes, shift, extension_rows(1, p, ni))
