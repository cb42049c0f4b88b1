"""Index-shifted ("sheared") periodic matching of cascade passage H blocks.

In a staggered cascade the periodic lines of the inflow and outflow extensions run along the flow
angle beta. Matched point i <-> point i one pitch (0, s) up, the lines across the passage are
tangential and every cell there is a parallelogram skewed by beta. Pairing point i of the lower
periodic line with point i + m of the upper one (still exactly one pitch apart, point for point)
lets the lines across the passage run nearly normal to the flow: the normal from a point of the
lower line meets the upper line s sin(beta) further upstream (along the line), so m is about
s sin(beta) divided by the spacing there. Positive m: the upper line's partner lies upstream.

With a constant m the j = nj - 1 line's periodic part is the j = 0 line's points moved m places,
so one line runs m points past the other at the inlet (and at the outlet): those points have no
periodic partner and are part of the inflow (outflow) boundary, a saw tooth whose oblique part is
the inlet line across the passage. The spacing of an extension grows from the blade toward the
inlet, so no single m makes every line normal; ``best_shift`` picks the one with the smallest
largest deviation of the straight lines from the normal.

At a blade's edges the two walls' corners are then m points apart in i, and the lines between
them run from one blade's nose to the periodic line just ahead of the next blade's (h_passage.py
builds them along the corners' bisectors). Where the edges are clustered (fine LE spacing, the
round front of an O or C block) these lines can be worse than the unshifted ones, so the passage
is built with the offsets, with half and with none of the upstream one, and unshifted
(shift_candidates), and the one whose worst cell is least skewed is kept (least_skew), among
those with no cell whose Jacobian is non-positive at a corner (a dart passes a sign test of the
diagonals): "auto" never makes the worst cell worse. A shift the user gives is built as given,
with a note where it is worse (explicit_shift). The index offsets are bounded by the extensions'
points (|m| <= n - 2, check_shift_range).

In the passage grid (cascade_grid, periodic_shift="auto" by default) the upper wall then has
m2 - m1 more points than the lower (the H-grid's pressure side is redistributed with that count;
around an O or C block the outer line is split that many points off the middle), and at each
blade edge the two walls' corners are at different i: every cut between them follows the two
corners' bisectors, so the cuts run side by side. ``periodic_pairs`` gives the H block's
periodic connections and patches, the saw teeth included.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

from .._core import InputError, MeshingError
from ..structured.grid import StructuredGrid
from ..structured.multiblock import BoundaryPatch, Connection
from ..structured.quality import grid_quality

__all__ = ["resolve_shift", "deviations", "best_shift", "shifted_pairs", "periodic_pairs", "check_shift_range",
           "shift_candidates", "least_skew", "explicit_shift", "shift_note"]


def resolve_shift(value) -> str | tuple[int, int]:
    """``periodic_shift`` as "auto" or an (upstream, downstream) pair of index offsets: "auto",
    "none" (0, 0: axial matching, point i <-> point i), an integer for both ends or a pair of integers."""
    if isinstance(value, str):
        word = value.strip().lower()
        if word in ("auto", "none"):
            return "auto" if word == "auto" else (0, 0)
        raise InputError(f"periodic_shift must be 'auto', 'none', an integer or a pair of integers, got {value!r}")
    values = list(value) if isinstance(value, (tuple, list)) else [value, value]
    if len(values) != 2 or not all(isinstance(v, numbers.Integral) and not isinstance(v, bool) for v in values):
        raise InputError(f"periodic_shift must be 'auto', 'none', an integer or a pair of integers "
                         f"(upstream, downstream index offsets), got {value!r}")
    return int(values[0]), int(values[1])


def _positions(arc: np.ndarray, index: np.ndarray) -> np.ndarray:
    """Arc length at (possibly out of range) point indices, continued at the end spacings."""
    n = len(arc)
    inner = arc[np.clip(index, 0, n - 1)]
    before = arc[0] + index * (arc[1] - arc[0])
    after = arc[-1] + (index - (n - 1)) * (arc[-1] - arc[-2])
    return np.where(index < 0, before, np.where(index > n - 1, after, inner))


def deviations(line: np.ndarray, pitch: float, angle: float, m: int, blade_at_start: bool) -> np.ndarray:
    """Angles (deg) between the normal to the periodic ``line`` (points ordered downstream, along
    ``angle`` degrees) and the straight lines from its points k to point k - m of the line one
    ``pitch`` up, for every k whose partner is a periodic point: on the line, or past its far end
    (the saw tooth, continued at the end spacing) but not past the end at the blade
    (``blade_at_start``: the downstream line, from the TE; else the upstream one, to the LE)."""
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
    n = len(line)
    k = np.arange(n)
    k = k[k - m >= 0] if blade_at_start else k[k - m <= n - 1]
    along = arc[k] - _positions(arc, k - m)  # how far upstream the partner lies
    b = math.radians(angle)
    return np.degrees(np.abs(np.arctan2(pitch * math.sin(b) - along, pitch * math.cos(b))))


def best_shift(line: np.ndarray, pitch: float, angle: float, limit: int, blade_at_start: bool) -> int:
    """The offset m (|m| <= limit) whose lines across the passage deviate least from the normal
    to ``line`` (largest deviation over the line, ties to the smaller |m|; see ``deviations``)."""
    candidates = sorted(range(-limit, limit + 1), key=abs)
    return min(candidates, key=lambda m: float(deviations(line, pitch, angle, m, blade_at_start).max()))


def shifted_pairs(i_le: int, i_te: int, last: int, m1: int, m2: int):
    """For an H block whose j = 0 line has the LE at i_le, the TE at i_te and ``last`` + 1 points,
    shifted by m1 upstream and m2 downstream: the upstream and downstream periodic pairs as
    ((first, last) on j = 0, (first, last) on j = nj - 1), and the saw teeth without partner as
    (face, (first, last), "inflow" | "outflow")."""
    up = ((max(0, -m1), i_le), (max(0, m1), i_le + m1))
    down = ((i_te, last - max(0, m2)), (i_te + m2, last + min(0, m2)))
    teeth = []
    if m1:
        teeth.append(("jmax" if m1 > 0 else "jmin", (0, abs(m1)), "inflow"))
    if m2:
        teeth.append(("jmin" if m2 > 0 else "jmax", (last - abs(m2), last), "outflow"))
    return up, down, teeth


def periodic_pairs(block: int, pairs, pitch: float) -> tuple[list[Connection], list[BoundaryPatch]]:
    """The H passage block's periodic connections (upstream and downstream pairs, one pitch apart),
    the periodic patches on both of its periodic lines, and the saw-tooth inflow / outflow patches
    that a shifted matching leaves (``pairs`` from ``shifted_pairs``)."""
    connections = [Connection(block, "jmin", block, "jmax", (1,), name, range_a=ra, range_b=rb,
                              translation=(0.0, pitch))
                   for name, (ra, rb) in zip(("periodic_upstream", "periodic_downstream"), pairs[:2])]
    patches = [BoundaryPatch(block, face, "periodic", f"periodic_{side}", range=pair[k])
               for k, (face, side) in enumerate((("jmin", "lower"), ("jmax", "upper"))) for pair in pairs[:2]]
    patches += [BoundaryPatch(block, face, kind, "inlet" if kind == "inflow" else "outlet", range=r)
                for face, r, kind in pairs[2]]
    return connections, patches


def check_shift_range(shift: tuple[int, int], n_up: int, n_down: int | None) -> None:
    """InputError unless each offset leaves its extension's line (n points, the blade edge included)
    at least one periodic pair besides the edge: |m| <= n - 2, either sign (a partner further
    away runs past the inlet or outlet; n_down None: no downstream extension, checked elsewhere)."""
    for name, m, n in (("upstream", shift[0], n_up), ("downstream", shift[1], n_down)):
        if n is not None and abs(m) > n - 2:
            raise InputError(f"periodic shift {tuple(shift)}: the {name} offset {m} is out of range, |offset| must "
                             f"be at most {n - 2} (the {name} extension has {n} points): use a smaller shift, more "
                             "points or a longer extension")


def shift_candidates(m1: int, m2: int, parity: bool) -> list[tuple[int, int]]:
    """Shifts to try: the offsets from the flow angles, then less upstream shift (half, none: the
    lines between the two blades' leading edges suffer most from it), then the axial matching.
    ``parity``: keep m2 - m1 even (the O and C blocks' outer line is split in two halves)."""
    half = m1 // 2 if m1 >= 0 else -(-m1 // 2)
    out = [(m1, m2), (half, m2), (0, m2)]
    if parity:
        out = [(a, b - (b - a) % 2) for a, b in out]
    return out + [(0, 0)]


def least_skew(build, candidates, notes):
    """(shift, build's result) of the candidate shift whose passage block has the least largest
    skew (the first of equals). The offsets from the flow angle and spacing give the least skew in
    the extensions, but at the blade's edges the lines between the two walls' corners may be worse
    than unshifted ones (a fine LE spacing, a round O block's front): the axial matching (the last
    candidate) is always tried, so "auto" never makes the worst cell worse. A candidate whose
    blocks have a cell with a non-positive corner Jacobian is rejected (build raises MeshingError,
    see folds.check_unfolded). ``build(shift, notes)`` returns a tuple whose first item is the H block;
    if every candidate fails, the last one's error is raised (the axial grid's, naming the block,
    the cell and its position)."""
    best, error = None, None
    for shift in dict.fromkeys(candidates):
        trial_notes: list[str] = []
        try:
            result = build(shift, trial_notes)
        except (InputError, MeshingError) as failed:
            error = failed
            continue
        skew = _passage_skew(result[0])
        if best is None or skew < best[0]:
            best = (skew, shift, result, trial_notes)
    if best is None:
        raise error
    notes.extend(best[3])
    return best[1], best[2]


def _passage_skew(p) -> float:
    """The passage H block's (h_passage.passage_block's) largest corner-angle deviation from 90 deg."""
    return float(np.nanmax(grid_quality(StructuredGrid(p.points)).fields["max_angle_deviation_deg"]))


SKEW_WARNING = 80.0  # deg: a worst passage cell beyond this is near degenerate


def explicit_shift(build, shift, notes):
    """build(shift, notes) for a shift the user gave, with a note when its worst passage cell is
    worse than the axial matching's (built for the comparison) or beyond SKEW_WARNING: small
    offsets pair the fine LE spacing a few points apart and squeeze the cells between the two
    leading edges (NACA 6412 45 -> 15 deg, (1, 1): 89.3 deg against the axial grid's 60.9)."""
    result = build(shift, notes)
    if shift == (0, 0):
        return result
    skew = _passage_skew(result[0])
    try:
        axial = _passage_skew(build((0, 0), [])[0])
    except (InputError, MeshingError):
        axial = None
    if skew > SKEW_WARNING or (axial is not None and skew > axial):
        than = "" if axial is None else f" (the axial matching's: {axial:.1f} deg)"
        notes.append(f"periodic shift {tuple(shift)}: the worst passage cell is skewed {skew:.1f} deg{than}; "
                     "periodic_shift='auto' keeps the shift only where it is no worse")
    return result


def shift_note(notes: list[str], shift: tuple[int, int]) -> None:
    """The note of a shifted matching (none for the axial one)."""
    if shift != (0, 0):
        notes.append(f"periodic lines matched with index offsets {shift[0]} (upstream) and {shift[1]} (downstream): "
                     "the inlet and outlet are saw-toothed, their parts along the periodic lines are inflow / outflow")
