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
them run from one blade's nose to the periodic line just ahead of the next blade's (cascade.py
builds them along the corners' bisectors). Where the edges are clustered (fine LE spacing, the
round front of an O or C block) these lines can be worse than the unshifted ones, so cascade.py
builds the passage with the offsets, with half and with none of the upstream one, and unshifted,
and keeps the one whose worst cell is least skewed, among those with no cell whose Jacobian is
non-positive at a corner (a dart passes a sign test of the diagonals): "auto" never makes the
worst cell worse. The index offsets are bounded by the extensions' points (|m| <= n - 2).
"""
from __future__ import annotations

import math
import numbers

import numpy as np

from .._core import InputError

__all__ = ["resolve_shift", "deviations", "best_shift", "shifted_pairs"]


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
