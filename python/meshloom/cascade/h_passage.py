"""The H passage block between two blades, and the H-type passage grid made of it.

H-grid (lecture 3.1, two periodic cuts): one block between blade 0 and blade 1 = blade 0 + (0, pitch).
The j = 0 line runs from the inlet along the lower periodic line to blade 0's leading edge, over
its upper (suction) surface to the trailing edge and along the periodic line to the outlet; the
j = nj - 1 line is the same periodic line translated by one pitch, with the lower (pressure)
surface of blade 1 between its leading and trailing edges. i runs from the inlet to the outlet;
with axial matching (periodic_shift="none") the j = 0 and j = nj - 1 lines start at x = x_le -
upstream * chord and end at x = x_te + downstream * chord, with the default shifted matching one
line starts m1 points further upstream (along the inlet angle) and one ends |m2| points further
downstream (see periodic_shift.py). The periodic parts of the two lines are point for point one
pitch apart; the interior is transfinite interpolation with Hermite blending, so that grid lines
leave the blade surfaces orthogonally with the requested first-cell height (except near the
edges, see ``cascade_grid``). Lengths are in chords unless a chord is given. Pieces of the block
are cut at the leading and trailing edges by i-lines that leave the edges along the bisector of
the corner there: an H-grid's cells at the edges are skewed by half that corner angle at least,
the price of the topology.

The O- and C-type passages (o_passage.py, c_passage.py) build the same block around the outer
line of their inner block instead of the blade (``passage_block``); every topology's builder
gives cascade_grid a ``PassageGrid``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._core import InputError
from ..airfoil.cut_lines import edge_line, nose_pair, stretched_line
from ..airfoil.section import place_section, redistribute
from ..structured.folds import check_unfolded, fold_count
from ..structured.grid import StructuredGrid
from ..structured.multiblock import BoundaryPatch, Connection, MultiBlockGrid
from ..structured.stretching import tanh_two_sided
from ..structured.tfi import tfi
from .blunt_edge import checked_base_block, outlet_lines
from .periodic_shift import (best_shift, check_shift_range, explicit_shift, least_skew, periodic_pairs,
                             shift_candidates, shift_note, shifted_pairs)

__all__ = ["PassageGrid", "HBlock", "h_type", "passage_block", "auto_shifts", "extension_rows"]


@dataclass
class PassageGrid:
    """What a topology's builder (h_type, o_passage.o_type, c_passage.c_type) gives cascade_grid for
    its CascadeGrid: the blocks and where their parts are (the CascadeGrid fields of the same names)."""

    multiblock: MultiBlockGrid
    blade: np.ndarray  # blade 0 as placed (H type, shifted: its pressure side with blade 1's point count)
    walls: list[tuple[str, tuple[int, int]]]
    orthogonal_range: tuple[int, int] | None
    notes: list[str]
    shift: tuple[int, int]
    extensions: tuple
    orthogonal_ranges: tuple = ()


def h_type(placed, section, s, chord, gamma, beta1, beta2, n_blade, n_rest, upstream, downstream, nj, first_cell,
           le_ds, te_ds, n_base, nose, orthogonal, progress, notes, base=None, shift=(0, 0)) -> PassageGrid:
    """H-type passage grid: the H block between blade 0 (``placed``, Selig order, n_blade points
    on each surface) and blade 1, one pitch ``s`` up (see the module documentation), and behind a
    blunt trailing edge (``base``, lower TE -> upper TE) a base block between its two downstream
    lines. ``section``: the section before redistribution, redistributed again (with le_ds, te_ds
    and n_base, chords) for blade 1's pressure side when a shift gives it more or fewer points."""
    upper = placed[:n_blade][::-1]  # LE -> TE
    lower = placed[n_blade - 1:]    # LE -> TE

    def build(shift, trial_notes):
        m1, m2 = shift
        check_shift_range(shift, *_extension_counts(n_rest, upstream, downstream, False))  # before the counts
        walls = lower, placed
        if m2 != m1:  # blade 1's pressure side gets m2 - m1 more points than blade 0's suction side
            n_top = n_blade + m2 - m1
            if n_top < 9:
                raise InputError(f"periodic shift {shift} leaves {n_top} points on the pressure side: use offsets "
                                 "nearer each other or more blade_points")
            other = redistribute(section, 2 * n_top - 1, le_ds, te_ds, n_base)
            top = place_section(other.points, other.leading_edge, other.trailing_edge, chord, gamma)[n_top - 1:]
            walls = top, np.vstack([placed[:n_blade], top[1:]])
        passage = passage_block(upper, walls[0], s, chord, gamma, beta1, beta2, n_rest, upstream, downstream,
                                le_ds * chord, te_ds * chord, nj, first_cell * chord, nose, orthogonal, progress,
                                trial_notes, shift=shift)
        if base is not None:  # the base block's lines depend on the shift: a candidate that folds it is rejected
            checked_base_block(base, passage.down_lines[1], passage.down_lines[0])
        return passage, walls[1]

    if shift == "auto":
        m1, m2 = auto_shifts(upper[0], upper[-1], s, chord, beta1, beta2, n_rest, upstream, downstream,
                             le_ds * chord, te_ds * chord, n_blade)
        shift, (p, placed) = least_skew(build, shift_candidates(m1, m2, parity=False), notes)
    else:
        p, placed = explicit_shift(build, shift, notes)
    m1, m2 = shift
    points, i_le, i_te = p.points, p.i_le, p.i_te
    g = StructuredGrid(points, name="passage")
    ni = len(points)
    pairs = shifted_pairs(i_le, i_te, ni - 1, m1, m2)
    connections, periodic_patches = periodic_pairs(0, pairs, s)
    boundaries = [BoundaryPatch(0, "jmin", "wall", "blade", range=(i_le, i_te)),
                  BoundaryPatch(0, "jmax", "wall", "blade", range=(p.j_le, p.j_te)),
                  BoundaryPatch(0, "imin", "inflow", "inlet"), BoundaryPatch(0, "imax", "outflow", "outlet")]
    boundaries += periodic_patches
    blocks = [g]
    if base is not None:
        # Behind a blunt TE the passage's two downstream lines start one base apart: a base block
        # between blade 0's lines makes the downstream pair periodic (passage j = nj - 1 one pitch
        # above the base block's j = 0) and joins the passage's j = 0 line point for point. Its
        # lines run as far as the longer of the two (the upper one past the passage's end when m2 < 0).
        upper_line, lower_line = p.down_lines
        blocks.append(checked_base_block(base, lower_line, upper_line))
        n_down, n_base_i = ni - i_te, len(upper_line)
        top_range = (p.j_te, ni - 1)  # the base block's lower line reaches as far as the upper wall's
        connections[1] = Connection(0, "jmax", 1, "jmin", (1,), "periodic_downstream", range_a=top_range,
                                    range_b=(0, top_range[1] - top_range[0]), translation=(0.0, -s))
        connections.append(Connection(0, "jmin", 1, "jmax", (1,), "base-upper", range_a=(i_te, ni - 1),
                                      range_b=(0, n_down - 1)))
        behind = min(i_te, p.j_te)  # the passage's patches behind the TE give way to the base block's
        boundaries = [b for b in boundaries if b.range is None or b.kind == "wall" or b.range[0] < behind]
        boundaries.append(BoundaryPatch(0, "jmax", "periodic", "periodic_upper", range=top_range))
        boundaries += [BoundaryPatch(1, "imin", "wall", "blade"), BoundaryPatch(1, "imax", "outflow", "outlet"),
                       BoundaryPatch(1, "jmin", "periodic", "periodic_lower",
                                     range=(0, top_range[1] - top_range[0]))]
        if m2 > 0:  # the base block's lower line runs m2 points past blade 1's: outflow
            boundaries.append(BoundaryPatch(1, "jmin", "outflow", "outlet", range=(n_base_i - 1 - m2, n_base_i - 1)))
        if m2 < 0:  # its upper line runs -m2 points past the passage block's j = 0 line
            boundaries.append(BoundaryPatch(1, "jmax", "outflow", "outlet", range=(n_down - 1, n_base_i - 1)))
        notes.append(f"a base block ({n_base_i} x {len(base)} points) fills the wake behind the blunt trailing "
                     "edge; the downstream periodic pair is the passage block's upper line and the base block's lower")
    multi = MultiBlockGrid(blocks, connections, boundaries)
    multi.check(1e-12)
    shift_note(notes, shift)
    walls = [("jmin", (i_le, i_te)), ("jmax", (p.j_le, p.j_te))]
    return PassageGrid(multi, placed, walls, _both(p.hermite) if p.orthogonal else None, notes, shift,
                       extension_rows(0, p, ni), p.hermite)


@dataclass
class HBlock:
    """The H block of a passage and where its parts are: the j = 0 line has the LE at i_le and the
    TE at i_te, the j = nj - 1 line at j_le = i_le + m1 and j_te = i_te + m2 (m1, m2 the shifts).
    ``hermite``: where each wall's grid lines leave it orthogonally (when ``orthogonal``)."""

    points: np.ndarray
    i_le: int
    i_te: int
    j_le: int
    j_te: int
    hermite: tuple  # each wall's (first, last) i with Hermite blending: j = 0, j = nj - 1
    orthogonal: bool
    down_lines: tuple | None = None  # a blunt TE's two downstream lines, equally long (for the base block)


def _extension_counts(n_rest: int, upstream: float, downstream: float, to_outlet: bool) -> tuple[int, int]:
    """(upstream, downstream) points of the periodic lines, the LE and TE counted on both sides."""
    n_up = max(5, int(round(n_rest * upstream / (upstream + downstream))))
    n_up = n_rest if to_outlet else min(n_up, n_rest - 5)
    return n_up, n_rest - n_up


def passage_block(upper, lower, s, chord, gamma, beta1, beta2, n_rest, upstream, downstream, le_ds, te_ds, nj,
                  wall_spacing, nose, orthogonal, progress, notes, to_outlet: bool = False,
                  shift: tuple[int, int] = (0, 0)) -> HBlock:
    """The H block between ``upper`` (LE -> TE, the passage's lower wall) and ``lower`` + (0, s)
    (its upper wall) with the inflow and outflow extensions; lengths in grid units except upstream,
    downstream and nose (chords). ``to_outlet``: upper and lower already reach the outlet (the
    C-type passage), there is no downstream extension and n_rest points go upstream. When upper
    and lower end at different points (a blunt TE) each gets its own downstream line.

    ``shift`` = (m1, m2) (see periodic_shift.py): upstream, point i of the j = 0 line is paired with
    point i + m1 of the j = nj - 1 line one pitch up, downstream with i + m2; lower then has
    len(upper) + m2 - m1 points (len(upper) - m1 with to_outlet, where m2 must be 0: the caller
    trims the walls). The j = nj - 1 line's periodic parts are the j = 0 line's points shifted by
    the offsets, continued at their end spacing where they run past it, so the inlet and outlet
    lines (straight from the first to the last point of each j-line) are oblique when shifted."""
    m1, m2 = shift
    le, te = upper[0], upper[-1]
    n_up, n_down = _extension_counts(n_rest, upstream, downstream, to_outlet)
    if to_outlet and m2:
        raise ValueError("a C-type passage's downstream shift is made by its caller")
    if len(lower) != len(upper) + m2 - m1:
        raise ValueError(f"walls of {len(upper)} and {len(lower)} points do not fit the shifts {shift}")
    check_shift_range(shift, n_up, None if to_outlet else n_down)
    # Periodic lines: upstream from the LE along the inlet angle, downstream from the TE along the outlet angle.
    up = _upstream_line(le, beta1, upstream * chord, le_ds, n_up, m1 != 0)
    jump = float(np.linalg.norm(up[-1] - up[-2])) / le_ds
    if jump > 1.2:  # see _upstream_line: grading it from le_ds squeezed the cells between the two LEs
        notes.append(f"the upstream periodic lines' spacing next to the leading edge is {jump:.2g} times the blade's "
                     "there (a shifted upstream pair); periodic_shift='none' or an upstream offset of 0 avoids it")
    down = stretched_line(te, beta2, downstream * chord, te_ds, n_down) if n_down else te[None]
    down_top = down
    if n_down and not np.array_equal(lower[-1], te):
        # A blunt TE: a line from each TE point, both ending downstream chords behind the TE midpoint.
        down, down_top = outlet_lines(te, lower[-1], beta2, downstream * chord, te_ds, n_down)
    down_lines = None
    if down_top is not down:  # the base block needs both lines as long as the longer one used
        down_lines = (_continued(down, max(0, -m2)), _continued(down_top, max(0, -m2)))
    up_top = _continued(up[::-1], m1)[::-1] if m1 >= 0 else up[-m1:]
    down_top = _continued(down_top, -m2) if m2 <= 0 else down_top[:len(down_top) - m2]
    bottom = np.vstack([up[:-1], upper, down[1:]])
    top = np.vstack([up_top[:-1], lower, down_top[1:]]) + [0.0, s]  # blade 1's pressure side between the periodic parts
    i_le, i_te = n_up - 1, n_up - 1 + len(upper) - 1
    j_le, j_te = i_le + m1, i_te + m2

    # Inlet and outlet: straight across the passage, clustered toward the periodic lines / walls so
    # that the interior follows the wall clustering (the first cell relative to the passage width).
    width = s * math.cos(math.radians(gamma))
    frac = min(wall_spacing / width, 0.4 / (nj - 1))
    across = tanh_two_sided(nj, frac, frac)
    inlet = up[0] + np.outer(across, [0.0, s] if m1 == 0 else top[0] - bottom[0])
    outlet = down[-1] + np.outer(across, top[-1] - bottom[-1] if to_outlet or m2 or down_lines else [0.0, s])
    # The block is built in TFI pieces (upstream, nose, blade, tail, downstream; with shifts the
    # two walls' edges are at different i, each cutting a piece) that share their i-lines. A
    # straight i-line between the leading edges of neighbouring blades leaves them tangent to the
    # nose (or outside the passage, when staggered) and linear TFI folds, so the edge lines leave
    # each edge along the bisector of the corner the boundary makes there. Hermite blending folds
    # where the nose faces upstream, so each wall has it only between ``nose`` chords from its own
    # edges and past the corners' cuts, which follow the bisectors (see _borrowed_ends) rather
    # than the wall normal; the nose and tail pieces are linear. With shifts the two walls' noses
    # are at different i and the pieces between them have it on one wall; where that folds, both
    # walls get the part that is clear of both noses (one range), and where that folds too, none.
    k_bottom, k_top = nose_pair(upper, lower, nose)
    front = max(i_le, j_le) + 1
    noses = (max(i_le + k_bottom, front), max(j_le + k_top, front))
    if to_outlet:
        tails = (len(bottom) - 1, len(bottom) - 1)
    else:
        k_bottom, k_top = nose_pair(upper[::-1], lower[::-1], nose)
        back = min(i_te, j_te) - 1
        tails = (min(i_te - k_bottom, back), min(j_te - k_top, back))
    if min(tails) <= max(noses) + 1:
        raise InputError(f"{len(upper)} blade_points leave no surface points between the nose and the tail "
                         f"({nose:g} chords from each edge): use more blade_points or a smaller nose")
    corners = {i_le, j_le} if to_outlet else {i_le, j_le, i_te, j_te}
    # Edge lines bulge to follow their bisectors; the nose and tail lines (no corner) stay straighter,
    # nearer the Hermite piece's own lines (a pull of 0.3 gave the least skew in trials).
    # Shifted, the edge cuts of a corner run side by side (see _borrowed_ends): less bulge (0.5
    # rather than 1, the least skew of 0.3-1 in trials) keeps them apart.
    def pull(i: int) -> float:
        if i not in corners:
            return 0.3
        return 0.5 if (m1 and i in (i_le, j_le)) or (m2 and i in (i_te, j_te)) else 1.0

    own = tuple(zip(noses, tails))
    common = ((max(noses), min(tails)),) * 2

    def build(hermite: tuple | None) -> np.ndarray:
        """The block with Hermite blending at wall w over hermite[w] (j = 0, j = nj - 1; None: linear)."""
        ranges = hermite or common  # linear: cut where the one range would be
        inside = corners | {r[0] for r in ranges} | (set() if to_outlet else {r[1] for r in ranges})
        bounds = [0] + sorted(inside) + [len(bottom) - 1]
        if len(set(bounds)) != len(bounds):
            raise InputError(f"periodic shift {shift} puts a blade edge on the inlet or outlet line: use a smaller "
                             "shift or longer extensions")
        cuts = [inlet] + [edge_line(bottom, top, i, across, pull(i), _borrowed_ends(i, (i_le, i_te), (j_le, j_te)))
                          for i in bounds[1:-1]] + [outlet]
        parts = []
        for k in range(len(bounds) - 1):
            rows = slice(bounds[k], bounds[k + 1] + 1)
            sides = {side: wall_spacing for side, (a, b) in zip(("bottom", "top"), hermite or ())
                     if a <= bounds[k] and bounds[k + 1] <= b}
            try:
                piece = tfi(bottom[rows], cuts[k + 1], top[rows][::-1], cuts[k][::-1],
                            orthogonal=sides or None, progress=progress)
            except InputError as error:
                if "clockwise" not in str(error):
                    raise
                # TFI's orientation check, in the terms of the passage that the user chose.
                raise InputError(f"the passage between i = {bounds[k]} and {bounds[k + 1]} turns inside out (its "
                                 "lines across the pitch cross its periodic or blade lines): try angles nearer the "
                                 "stagger, a larger pitch, longer upstream/downstream extensions or another "
                                 "periodic shift") from None
            parts.append(piece.points if k == len(bounds) - 2 else piece.points[:-1])
        points = np.concatenate(parts)
        # A cut inside a wall's Hermite part is a cubic, its first point off the wall only near the
        # normal and wall spacing (1.6 deg, 0.92 in trials): put it where the pieces around it have theirs.
        for (a, b), (j0, j1, sign) in zip(hermite or (), ((0, 1, 1.0), (-1, -2, -1.0))):
            for i in (i for i in bounds if a < i < b):
                t = points[i + 1, j0] - points[i - 1, j0]
                points[i, j1] = points[i, j0] + sign * wall_spacing * np.array([-t[1], t[0]]) / np.linalg.norm(t)
        return points

    trials = ([own] if own != common else []) + [common] if orthogonal else []
    for hermite in trials:
        points = build(hermite)
        if not fold_count(points)[0]:
            break
    else:
        hermite = None
        if orthogonal:
            notes.append("Hermite (orthogonal) blending at the blade folded this passage; the grid is linear TFI")
            orthogonal = False
        points = build(None)
    check_unfolded(points, "passage H block", "try more points, a larger pitch, angles nearer the stagger or "
                   "another periodic shift")
    if hermite == common and own != common:
        notes.append(f"Hermite blending from each wall's own nose folded this passage: both walls have it over "
                     f"i = {common[0][0]}..{common[0][1]} only, clear of both noses")
    return HBlock(points, i_le, i_te, j_le, j_te, hermite or (), orthogonal, down_lines)


def _upstream_line(le: np.ndarray, beta1: float, length_x: float, le_ds: float, n_up: int,
                   shifted: bool) -> np.ndarray:
    """The upstream periodic line, inlet -> LE. Shifted, its spacing near the LE is half its mean
    spacing instead of the blade's LE spacing: a constant index offset pairs points a fixed number
    of places apart, so the lines across the passage are normal only where m spacings make
    s sin(beta); the blade's fine LE spacing on the periodic line would leave the lines next to
    the LE (between the two blades' leading edges) nearly tangential and squeezed. The price is a
    spacing jump at the LE along i (4.4 times the blade's for NACA 6412 45 -> 15 deg, noted in
    the grid's notes): graded from the blade's spacing by at most 1.2 per point instead, the
    cells between the leading edges reached 67 deg (auto then kept the axial grid, 60.9) and
    offsets of 2-4 folded there."""
    first = 0.5 * length_x / math.cos(math.radians(beta1)) / (n_up - 1) if shifted else le_ds
    return stretched_line(le, beta1, -length_x, first, n_up)[::-1]


def _continued(line: np.ndarray, k: int) -> np.ndarray:
    """``line`` with k more points past its end at its last spacing (a straight periodic line
    continued for a shifted partner)."""
    if k <= 0:
        return line
    return np.vstack([line, line[-1] + np.outer(np.arange(1, k + 1), line[-1] - line[-2])])


def _borrowed_ends(i: int, bottom_edges: tuple[int, int], top_edges: tuple[int, int]) -> tuple[int, int]:
    """Which bisectors the cut at i follows (see edge_line). With shifted periodic pairs the two
    walls' leading (trailing) edges are at different i, each cutting the block; the normals of the
    boundaries between the two cuts point across the corners' cuts (the nose faces upstream), so
    every cut from one edge's i to the other's leaves and meets the boundaries along the bisectors
    of the two corners: the cuts there run side by side."""
    for own, other in zip(bottom_edges, top_edges):
        if min(own, other) <= i <= max(own, other):
            return own, other
    return i, i


def auto_shifts(le, te, s, chord, beta1, beta2, n_rest, upstream, downstream, le_ds, te_ds, n_blade,
                to_outlet: bool = False, down_line: np.ndarray | None = None) -> tuple[int, int]:
    """(m1, m2) from the periodic lines an H block will get (see periodic_shift.best_shift), the
    offsets kept within the extensions and at most n_blade // 2 apart (the difference is taken
    from or given to the upper wall's points). ``down_line``: the downstream line when it is not
    an extension (the C block's wake)."""
    n_up, n_down = _extension_counts(n_rest, upstream, downstream, to_outlet)
    up = _upstream_line(le, beta1, upstream * chord, le_ds, n_up, True)
    m1 = best_shift(up, s, beta1, n_up - 2, blade_at_start=False)
    if down_line is None:
        down_line = stretched_line(te, beta2, downstream * chord, te_ds, n_down)
    m2 = best_shift(down_line, s, beta2, len(down_line) - 2, blade_at_start=True)
    room = n_blade // 2
    return m1, min(max(m2, m1 - room), m1 + room)


def _both(ranges: tuple) -> tuple[int, int]:
    """The i-range that every wall's range covers."""
    return max(a for a, _ in ranges), min(b for _, b in ranges)


def extension_rows(block: int, p: HBlock, ni: int) -> tuple:
    """Cell rows of the passage block in the inflow and outflow extensions (both walls periodic)."""
    return (block, (0, min(p.i_le, p.j_le) - 1)), (block, (max(p.i_te, p.j_te), ni - 2))
