"""The base block behind a blunt trailing edge (C-grids, and the cascade passages built the same
way): the base, a wall, resolved with the first cell from both corners and growing by at most
BASE_GROWTH; the block between the two wake lines, connected to the C block point for point; and the
size jump across those connections."""
from __future__ import annotations

import math

import numpy as np

from ..structured.grid import StructuredGrid
from ..structured.multiblock import BoundaryPatch, Connection, MultiBlockGrid
from ..structured.stretching import geometric
from ..structured.tfi import tfi

__all__ = ["BASE_GROWTH", "base_across", "clustered_base", "base_points_for", "with_base_block",
           "base_interface_size_ratio"]


BASE_GROWTH = 1.2  # largest ratio of neighbouring spacings across a C-grid's base, from each corner


def base_across(gap: float, first: float) -> np.ndarray:
    """Positions (0 to 1, an odd count) across a blunt trailing edge's base of length ``gap`` for
    the base block: the spacing ``first`` at both corners (the base meets the surface there, and
    the C block's cells along the wake lines are ``first`` high), growing geometrically toward the
    middle by at most BASE_GROWTH per cell, the usual bound for resolved boundary layers. The
    two halves meet with equal spacings. A base shorter than about two first cells cannot take
    the request: it is split uniformly, the whole count of cells whose spacing is nearest
    ``first`` (as a ratio), so that the cells across the lines from the corners jump least."""
    half = 0.5 * gap
    cells = 1
    while first * (BASE_GROWTH ** cells - 1) / (BASE_GROWTH - 1) < half * (1 - 1e-12):
        cells += 1
    if cells * first >= half:  # would shrink toward the middle: uniform instead
        x = half / first
        cells = min({max(1, math.floor(x)), math.ceil(x)}, key=lambda n: abs(math.log(x / n)))
        side = np.linspace(0.0, half, cells + 1)
    else:
        side = geometric(cells + 1, first, half) * half
    return np.concatenate([side, gap - side[::-1][1:]]) / gap


def clustered_base(lower_te: np.ndarray, upper_te: np.ndarray, first: float) -> np.ndarray:
    """A base block's base, float64 (m, 2) from ``lower_te`` to ``upper_te`` (both bit for bit),
    straight, ``first`` apart at both corners (base_across): the base is a wall."""
    points = lower_te + np.outer(base_across(float(np.linalg.norm(upper_te - lower_te)), first), upper_te - lower_te)
    points[0], points[-1] = lower_te, upper_te
    return points


def base_points_for(gap: float, te_spacing: float) -> int:
    """Points on a blunt trailing edge's base of ``gap`` chords, corners included: about the TE
    spacing apart (so that cells do not jump in size around the corners), at least 3."""
    return max(3, int(np.ceil(gap / te_spacing)) + 1)


def with_base_block(grid: StructuredGrid, base: np.ndarray, lower_wake: np.ndarray, upper_wake: np.ndarray,
                     wall: tuple[int, int]) -> MultiBlockGrid:
    """A blunt trailing edge's C-grid: the C block plus the base block between its two wake lines
    (i from the base to the outflow, j from the lower wake line to the upper one), connected to the
    C block along both wake lines point for point."""
    ni, n_wake = grid.index_shape[0], len(lower_wake)
    # The outflow edge takes the base's point distribution, so the block's lines run parallel.
    frac = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(base, axis=0), axis=1))])
    frac /= frac[-1]
    outlet = lower_wake[-1] + np.outer(frac, upper_wake[-1] - lower_wake[-1])
    block = tfi(lower_wake, outlet, upper_wake[::-1], base[::-1], name="base").points
    block[:, 0], block[:, -1] = lower_wake, upper_wake  # the interfaces bit for bit
    base_grid = StructuredGrid(block, name="base")
    connections = [Connection(0, "jmin", 1, "jmin", (-1,), "wake-lower", range_a=(0, n_wake - 1),
                              range_b=(0, n_wake - 1)),
                   Connection(0, "jmin", 1, "jmax", (1,), "wake-upper", range_a=(ni - n_wake, ni - 1),
                              range_b=(0, n_wake - 1))]
    patches = [BoundaryPatch(0, "jmin", "wall", "airfoil", range=wall),
               BoundaryPatch(1, "imin", "wall", "airfoil"),
               BoundaryPatch(0, "jmax", "farfield", "farfield"),
               BoundaryPatch(0, "imin", "outflow", "outflow-lower"),
               BoundaryPatch(0, "imax", "outflow", "outflow-upper"),
               BoundaryPatch(1, "imax", "outflow", "outflow-base")]
    multi = MultiBlockGrid([grid, base_grid], connections, patches)
    multi.check(1e-12)
    return multi


def _sizes_off(block: np.ndarray, j: int, step: int) -> np.ndarray:
    """Per edge of the i-line j of ``block``: the size normal to it of the cell on the side j + step,
    the cell's area over the edge's length."""
    a, b, c, d = block[:-1, j], block[1:, j], block[1:, j + step], block[:-1, j + step]
    u, v = c - a, d - b
    return 0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]) / np.linalg.norm(b - a, axis=1)


def base_interface_size_ratio(multi: MultiBlockGrid, block: int = 1) -> float:
    """The largest ratio (>= 1, either way) of the sizes normal to the interface of the two cells
    that share an edge of a connection between ``block`` (a base block) and another block; its
    connections are on j-faces (the lines from the trailing-edge corners)."""
    worst = 1.0
    for c in multi.connections:
        if block not in (c.block_a, c.block_b) or c.block_a == c.block_b:
            continue
        sides = []
        for n, face, r in ((c.block_a, c.face_a, c.range_a), (c.block_b, c.face_b, c.range_b)):
            p = multi.blocks[n].points
            a, z = r if r is not None else (0, p.shape[0] - 1)
            sides.append(_sizes_off(p[a:z + 1], 0, 1) if face == "jmin" else _sizes_off(p[a:z + 1], -1, -1))
        q = sides[0] / (sides[1][::-1] if tuple(c.transform) == (-1,) else sides[1])
        worst = max(worst, float(np.max(np.maximum(q, 1 / q))))
    return worst
