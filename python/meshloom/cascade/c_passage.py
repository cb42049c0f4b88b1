"""C-type passage grid of a cascade: a C block around the blade and its wake inside an H block.

The C block runs around the blade and its wake (from the trailing edge along the outlet angle to
the outlet; the wake cut is a connection of the block with itself), marched by the hyperbolic
solver from the first cell at the wall; the H block of the passage (h_passage.passage_block)
runs from the inlet to the outlet around the C block's outer line (see inner_block.py for what
the O and C blocks share). The C block's ends are held on the outlet plane: where a steep outlet
folds them at the default thickness, thinner blocks are tried (THINNER_C_BLOCKS, ``c_type``).
Behind a blunt trailing edge a base block fills the strip between the two wake lines
(blunt_edge.py).
"""
from __future__ import annotations

import numpy as np

from .._arrays import positive_number
from .._core import InputError, MeshingError
from ..airfoil.cut_lines import stretched_line
from ..structured.folds import check_unfolded, folded_cells
from ..structured.grid import StructuredGrid
from ..structured.multiblock import BoundaryPatch, Connection, MultiBlockGrid
from .blade_section import segments_cross
from .blunt_edge import checked_base_block, outlet_lines
from .h_passage import PassageGrid, auto_shifts, passage_block
from .inner_block import DEFAULT_BLOCK_THICKNESS, block_layers, half_difference, inner_block_note
from .periodic_shift import explicit_shift, least_skew, shift_candidates, shift_note, shifted_pairs

__all__ = ["c_type", "THINNER_C_BLOCKS"]

THINNER_C_BLOCKS = (0.05, 0.025)  # chords: tried in turn when the default C block folds on the outlet plane


def c_type(placed, s, chord, gamma, beta1, beta2, n_blade, n_rest, upstream, downstream, nj, first_cell, o_thickness,
           o_layers, le_ds, te_ds, nose, orthogonal, progress, notes, base=None, shift=(0, 0)) -> PassageGrid:
    """The C-type passage grid (see _c_type_at; le_ds and te_ds in chords) with a C block
    ``o_thickness`` chords thick as given, or by default (None) DEFAULT_BLOCK_THICKNESS chords,
    thinner (THINNER_C_BLOCKS in turn, with a note) where that folds on the outlet plane only."""
    def build(thickness, trial_notes):
        return _c_type_at(placed, s, chord, gamma, beta1, beta2, n_blade, n_rest, upstream, downstream, nj,
                          first_cell, thickness, o_layers, le_ds * chord, te_ds * chord, nose, orthogonal, progress,
                          trial_notes, base, shift)
    if o_thickness is not None:
        try:
            return build(o_thickness, notes)
        except _OutletPlaneFold as folded:  # no retry for a thickness the user chose: a plain MeshingError
            raise MeshingError(str(folded)) from None
    try:
        return build(DEFAULT_BLOCK_THICKNESS, list(notes))
    except _OutletPlaneFold as folded:
        where = str(folded).split(';')[0]
    # Thinner blocks while the folds stay on the outlet plane (NACA 23012, pitch 0.6, stagger -60:
    # 0.05 chords still folds there, 0.025 builds).
    for thin in THINNER_C_BLOCKS:
        try:
            return build(thin, notes + [f"the default {DEFAULT_BLOCK_THICKNESS:g}-chord C block folds where its "
                                        f"ends meet the outlet plane ({where}): built {thin:g} chords thick"])
        except _OutletPlaneFold:
            continue
        except (InputError, MeshingError) as error:
            # Its message names an o_thickness the user did not give: say where it came from.
            kind = InputError if isinstance(error, InputError) else MeshingError
            raise kind(f"the default {DEFAULT_BLOCK_THICKNESS:g}-chord C block folds where its ends meet the "
                       f"outlet plane ({where}), and the {thin:g}-chord one tried instead fails: {error}") from None
    tried = ", ".join(f"{t:g}" for t in (DEFAULT_BLOCK_THICKNESS, *THINNER_C_BLOCKS))
    raise MeshingError(f"the C block around the blade folds where its ends meet the outlet plane at every "
                       f"thickness tried ({tried} chords; {where}): the outlet angle is too steep for a C block "
                       "here, use topology 'O' or 'H', or more points")


def _c_type_at(placed, s, chord, gamma, beta1, beta2, n, n_rest, upstream, downstream, nj, first_cell, thickness,
               layers, le_ds, te_ds, nose, orthogonal, progress, notes, base=None, shift=(0, 0)) -> PassageGrid:
    """C-type passage grid: a C block around blade 0 and its wake (the wake line leaves the trailing
    edge along the outlet angle to the outlet; the block is marched by the hyperbolic solver from
    the first cell to ``thickness`` chords, its ends on the outlet plane) and an H block of the
    passage from the inlet to the outlet between the C block's outer line (its upper branch on
    j = 0) and the next blade's (its lower branch + one pitch on j = nj - 1), both point for point.
    The wake cut is a connection of the C block with itself, as in an airfoil C-grid. Behind a blunt
    trailing edge (``base``, lower TE -> upper TE) a wake line leaves each TE point and both end on
    the outlet plane; a base block fills the strip between them, connected along both (block 2)."""
    from ..structured.hyperbolic import hyperbolic, layer_distances  # loaded already; tests patch it here

    thickness = positive_number(thickness, "o_thickness")
    n_c = block_layers(layers, nj, first_cell, thickness, "C", notes)
    n_up = min(max(5, int(round(n_rest * upstream / (upstream + downstream)))), n_rest - 5)
    n_wake = n_rest - n_up  # with the TE, so that the passage block gets ni points
    if base is None:
        lower_wake = upper_wake = stretched_line(placed[0], beta2, downstream * chord, te_ds, n_wake)
    else:  # both lines end on the outlet plane, downstream chords behind the TE midpoint
        lower_wake, upper_wake = outlet_lines(placed[-1], placed[0], beta2, downstream * chord, te_ds, n_wake)
    # The lower wake, the blade clockwise, the upper wake.
    curve = np.vstack([lower_wake[::-1][:-1], placed[::-1], upper_wake[1:]])
    distances = layer_distances(n_c, first_cell * chord, thickness * chord)
    c_block = hyperbolic(curve, distances, ends=("constant-x", "constant-x"), progress=progress,
                         name="c-block").points
    # Its ends are held on the outlet plane: a thick block at a steep outlet angle skews the end
    # cells into darts there (NACA 6412 at stagger 60, 0.1 chords thick; 0.05 built).
    bad = folded_cells(c_block)
    at_outlet = len(bad) > 0 and bool(np.all((bad[:, 0] < 2) | (bad[:, 0] >= len(c_block) - 3)))
    check_unfolded(c_block, "C block around the blade", f"use a thinner C block (o_thickness {thickness:g})",
                   _OutletPlaneFold if at_outlet else MeshingError)
    outer = c_block[:, -1]
    if segments_cross(outer, outer + [0.0, s]):
        raise InputError(f"the C block ({thickness:g} chords thick) of one blade overlaps the next blade's at "
                         f"pitch {s / chord:g} chords: use a thinner C block (o_thickness)")
    i_le = n_wake - 1 + n - 1
    total = len(curve)
    ds = lambda a, b: float(np.linalg.norm(a - b))  # noqa: E731

    def build(shift, trial_notes):
        m1, m2 = shift
        if abs(m2) > n_wake - 2:
            raise InputError(f"periodic shift {shift}: the downstream offset {m2} is out of range, |offset| must be "
                             f"at most {n_wake - 2} around a C block (the wake has {n_wake} points)")
        half = half_difference(shift, m1 - m2, n, "a C block")
        # The H block's walls: the outer line split opposite the LE, moved by (m1 - m2) / 2 points so
        # that the upper branch has m1 - m2 more points, each branch cut short by the downstream shift
        # (the outer line's last points past the H block's oblique outlet are outflow).
        split = i_le - half
        c_upper, c_lower = outer[split:total - max(0, -m2)], outer[max(0, m2):split + 1][::-1]  # front -> outlet
        # The upstream extension gives up what the upper branch gains: ni in all.
        return passage_block(c_upper, c_lower, s, chord, gamma, beta1, beta2,
                             n_up - (len(c_upper) - (total - i_le)), upstream, downstream,
                             ds(c_upper[1], c_upper[0]), te_ds, nj, distances[-1] - distances[-2], nose,
                             orthogonal, progress, trial_notes, to_outlet=True, shift=(m1, 0)), split

    if shift == "auto":  # downstream from the upper wake's outer line (its partner: the lower one's, a pitch up)
        m1, m2 = auto_shifts(outer[i_le], None, s, chord, beta1, beta2, n_up, upstream, downstream,
                             ds(outer[i_le + 1], outer[i_le]), te_ds, n, to_outlet=True,
                             down_line=outer[total - n_wake:])
        m2 += (m1 - m2) % 2  # the branches differ by an even count
        shift, (p, split) = least_skew(build, shift_candidates(m1, m2, parity=True), notes)
    else:
        p, split = explicit_shift(build, shift, notes)
    m1, m2 = shift
    points, h_le, h_end, orthogonal = p.points, p.i_le, len(p.points) - 1, p.orthogonal
    (up_a, up_b), _, teeth = shifted_pairs(h_le, h_end, h_end, m1, 0)
    inner_block_note(notes, "C")
    h = StructuredGrid(points, name="passage")
    blocks = [StructuredGrid(c_block, name="c-block"), h]
    if base is None:
        connections = [Connection(0, "jmin", 0, "jmin", (-1,), "wake-cut", range_a=(0, n_wake - 1),
                                  range_b=(total - n_wake, total - 1))]
    else:
        blocks.append(checked_base_block(base, lower_wake, upper_wake))
        connections = [Connection(0, "jmin", 2, "jmin", (-1,), "wake-lower", range_a=(0, n_wake - 1),
                                  range_b=(0, n_wake - 1)),
                       Connection(0, "jmin", 2, "jmax", (1,), "wake-upper", range_a=(total - n_wake, total - 1),
                                  range_b=(0, n_wake - 1))]
    connections += [Connection(1, "jmin", 0, "jmax", (1,), "c-upper", range_a=(h_le, h_end),
                               range_b=(split, total - 1 - max(0, -m2))),
                    Connection(1, "jmax", 0, "jmax", (-1,), "c-lower", range_a=(p.j_le, h_end),
                               range_b=(max(0, m2), split), translation=(0.0, -s)),
                    Connection(1, "jmin", 1, "jmax", (1,), "periodic_upstream", range_a=up_a, range_b=up_b,
                               translation=(0.0, s))]
    wall = (n_wake - 1, total - n_wake)
    boundaries = [BoundaryPatch(0, "jmin", "wall", "blade", range=wall),
                  BoundaryPatch(0, "imin", "outflow", "outlet"), BoundaryPatch(0, "imax", "outflow", "outlet"),
                  BoundaryPatch(1, "imin", "inflow", "inlet"), BoundaryPatch(1, "imax", "outflow", "outlet"),
                  BoundaryPatch(1, "jmin", "periodic", "periodic_lower", range=up_a),
                  BoundaryPatch(1, "jmax", "periodic", "periodic_upper", range=up_b)]
    boundaries += [BoundaryPatch(1, face, kind, "inlet", range=r) for face, r, kind in teeth]
    if m2:  # the outer line's points past the H block's outlet: the lower branch's (m2 > 0) or the upper's
        boundaries.append(BoundaryPatch(0, "jmax", "outflow", "outlet",
                                        range=(0, m2) if m2 > 0 else (total - 1 + m2, total - 1)))
    if base is not None:
        boundaries += [BoundaryPatch(2, "imin", "wall", "blade"), BoundaryPatch(2, "imax", "outflow", "outlet")]
        notes.append(f"a base block ({n_wake} x {len(base)} points) fills the wake behind the blunt trailing edge")
    multi = MultiBlockGrid(blocks, connections, boundaries)
    multi.check(1e-12)
    shift_note(notes, shift)
    # Behind the TE the H block lies between the two wakes' outer lines.
    wake = max(h_le + total - n_wake - split, p.j_le + split - (n_wake - 1))
    extensions = ((1, (0, min(h_le, p.j_le) - 1)), (1, (wake, h_end - 1)))
    return PassageGrid(multi, placed, [("jmin", wall)], None, notes, shift, extensions)


class _OutletPlaneFold(MeshingError):
    """A C block whose folded cells are all in its two end columns, on the outlet plane."""
