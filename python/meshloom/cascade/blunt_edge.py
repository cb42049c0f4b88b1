"""Pieces of cascade passage grids around blades with a blunt (finite-thickness) trailing edge.

A blunt blade's contour does not close at the trailing edge: a base joins the lower-surface TE
point to the upper-surface one. The passage grids (cascade_grid) treat it as the airfoil grids do
(meshloom.airfoil.base_block): the O block closes around it, its base part of the wall loop; C- and H-type
passages continue one line from each TE point downstream and fill the strip between the two
lines with a base block (i from the base to the outlet, j from the lower line to the upper one).
That base is a wall: the lines leave it with the first cell, and its points are clustered from
both corners with the first cell (clustered_base), so that the base block's cells next to the
lines are as thick as the passage's and the C block's on the other side.

The O block's wall loop takes in the base and starts at its middle point, where the outer line's
halves meet. The lines from the two TE points both end on the outlet plane (outlet_lines) and
the base block fills the strip between them: the C block's two wake lines are connected to it
instead of to each other; in the H-grid the passage block's j = 0 line joins its upper side and
the passage's j = nj - 1 line, one pitch down, its lower side (the downstream periodic pair).
"""
from __future__ import annotations

import numpy as np

from ..airfoil.base_block import base_interface_size_ratio, base_points_for
from ..airfoil.cut_lines import stretched_line
from ..structured.folds import check_unfolded
from ..structured.grid import StructuredGrid
from ..structured.quality import wall_offsets
from ..structured.tfi import tfi

__all__ = ["base_point_count", "blunt_o_loop", "base_block", "checked_base_block", "outlet_lines", "base_figures"]


def base_point_count(gap: float, te_spacing: float) -> int:
    """Points on the base as for an airfoil's (meshloom.airfoil.base_block.base_points_for), made odd so that a
    middle point splits the O block's outer line into two equal halves."""
    n = base_points_for(gap, te_spacing)
    return n if n % 2 else n + 1


def blunt_o_loop(placed: np.ndarray, base: np.ndarray) -> np.ndarray:
    """The wall loop of an O block around a blunt blade, clockwise and without repeating its first
    point, starting at the base's middle point: down the base to the lower TE, the lower surface,
    the LE, the upper surface, the upper TE and up the base. ``placed`` is the surface in Selig
    order (2n - 1 points), ``base`` from the lower TE to the upper TE (an odd number m of points).
    Starting in the middle of the base makes the loop look like a sharp blade's from its trailing
    edge: the LE is at n + (m - 1) / 2 - 1 and both halves have the same number of points."""
    m = len(base)
    around = np.vstack([placed[::-1], base[::-1][1:-1]])  # clockwise from the lower TE
    return np.roll(around, -(len(placed) - 1 + (m - 1) // 2), axis=0)


def base_block(base: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The base block between the lines ``lower`` and ``upper`` that leave the two TE points (n
    points each, from the TE to the outlet): float64 (n, m, 2), i along the lines, j across the
    base (``base`` from the lower TE to the upper TE, m points). Its outlet edge is straight with
    the base's point distribution, so that the block's lines run along the strip; its j = 0 and
    j = m - 1 lines are ``lower`` and ``upper`` bit for bit (the connections)."""
    frac = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(base, axis=0), axis=1))])
    frac /= frac[-1]
    outlet = lower[-1] + np.outer(frac, upper[-1] - lower[-1])
    outlet[0], outlet[-1] = lower[-1], upper[-1]
    points = tfi(lower, outlet, upper[::-1], base[::-1], name="base").points
    points[:, 0], points[:, -1] = lower, upper
    return points


def base_figures(multi, chord: float) -> dict:
    """A base block's figures for a report: ``base_first_cell`` (chords), the smallest distance of
    its second i-line from the base (the corners left out), measured as AirfoilGrid.report measures
    a blunt airfoil's base (meshloom.structured.quality.wall_offsets), and ``base_interface_size_ratio``
    (meshloom.airfoil.base_block.base_interface_size_ratio); both None without a block named "base"."""
    n = next((k for k, b in enumerate(multi.blocks) if b.name == "base"), None)
    if n is None:
        return {"base_first_cell": None, "base_interface_size_ratio": None}
    p = multi.blocks[n].points
    height = wall_offsets(p[0], p[1])[1][1:-1]
    return {"base_first_cell": float(height.min() / chord),
            "base_interface_size_ratio": base_interface_size_ratio(multi, n)}


def outlet_lines(a: np.ndarray, b: np.ndarray, angle: float, downstream: float, first: float,
                 n: int) -> tuple[np.ndarray, np.ndarray]:
    """Lines from a blunt TE's two points a, b along the outlet angle, both ending on one outlet
    plane ``downstream`` behind the TE midpoint."""
    x_out = 0.5 * (a[0] + b[0]) + downstream
    return stretched_line(a, angle, x_out - a[0], first, n), stretched_line(b, angle, x_out - b[0], first, n)


def checked_base_block(base: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> StructuredGrid:
    """The base block between ``lower`` and ``upper`` (see base_block) as a grid named "base";
    MeshingError (check_unfolded) if it folds."""
    block = StructuredGrid(base_block(base, lower, upper), name="base")
    check_unfolded(block.points, "base block behind the blunt trailing edge",
                   "the outlet angle runs too close to the base's direction")
    return block
