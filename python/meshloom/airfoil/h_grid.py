"""H-grid around an airfoil (lecture 3.1: two cuts, upper and lower blocks).

In the chord frame (leading edge at the origin, trailing edge at (chord, 0)) the upper block's
j = 0 line runs along the chord line from the inflow boundary x = -farfield to the leading edge
(the upstream cut), over the upper surface to the trailing edge and along the chord line to the
outflow boundary x = chord + farfield (the wake cut); its j = nj - 1 line is y = farfield. The
lower block is its mirror image below the chord line, j = 0 on y = -farfield and j = nj - 1 on
the cuts and the lower surface; both blocks run in +x along i, so the cuts are the same points in
both, i for i. The grid is then turned back into the airfoil's own frame.

Each block is transfinite interpolation in pieces cut by i-lines at the leading and trailing
edges (and a little behind and ahead of them), as the cascade H-grid is built: the edge lines
leave the edges along the bisector of the corner there, and the surface piece between them has
Hermite blending, so over that piece grid lines leave the wall orthogonally with the requested
first cell; in the nose and tail pieces the lines follow the edge lines, so the first cell there
is smaller and the lines lean (about 40 degrees at the edges): by 10-30 % for first cells up to
1e-4 chords, 10-35 % at 1e-3 and up to half at 1e-2 (NACA 0006-23021 on 81-350 points, farfields
5-50; report()["first_cell_min"] says how much). An H-grid's cells at
the leading edge are skewed by about half the corner angle there (90 degrees between the cut and
the surface): the price of the topology.

``h_grid`` builds the H-grid of airfoil_grid: those blocks (``_tfi_blocks``) and, with method
"elliptic", each of them solved by ``elliptic_h_blocks``: the elliptic equations with
Hilgenstock-White wall control on its surface (the cuts, inflow, outflow and farfield held, so the
blocks still match point for point), and the lines leave the whole surface at 90 degrees with the
requested first cell.
"""
from __future__ import annotations

import numpy as np

from .._core import InputError, MeshingError
from ..structured.elliptic import elliptic, floor_note
from ..structured.folds import fold_count
from ..structured.grid import StructuredGrid
from ..structured.multiblock import BoundaryPatch, Connection, MultiBlockGrid
from ..structured.stretching import tanh_one_sided
from ..structured.tfi import tfi
from .cut_lines import edge_line, nose_points, stretched_line
from .elliptic_smoothing import elliptic_advice
from .section import Airfoil, place_section, redistribute
from .surface_spacing import usual_le_spacing

__all__ = ["h_grid", "elliptic_h_blocks"]


def h_grid(airfoil: Airfoil, ni: int, nj: int, first_cell: float, farfield: float, method: str, notes: list[str], *,
           le_spacing: float | None, te_spacing: float | None, te_growth: float | None, interior_control: str,
           tolerance: float, max_iterations: int, progress) -> tuple:
    """The H-grid of airfoil_grid (its arguments, checked there; lengths in chords): the upper and
    lower TFI blocks of ni x nj points each (``_tfi_blocks``), le_spacing and te_spacing by default
    ones that suit the ni // 2 points on each surface; with method "elliptic" each block solved with
    wall control on its surface (``elliptic_h_blocks``). The marching methods do not apply: the TFI
    blocks, with a note (airfoil_grid reports the method as "tfi"). The notes are appended to
    ``notes``. Returns (grid, wall, cuts, blocks, walls, marched_to) as AirfoilGrid takes them: the
    upper block and its wall range, no cut within a block, both blocks and their walls, no march."""
    if te_growth is not None:
        raise InputError("te_growth grades the surface of C- and O-grids from the trailing edge; an H-grid's "
                         "blocks meet on the cut behind a sharp trailing edge with its te_spacing")

    n_side = ni // 2
    blocks, walls, h_notes = _tfi_blocks(airfoil, ni, nj, first_cell, farfield,
                                         le_spacing or usual_le_spacing(n_side, airfoil), te_spacing or 0.8 / n_side,
                                         progress=progress)
    notes += h_notes
    if method == "elliptic":
        if interior_control != "initial":
            raise InputError(f"interior_control '{interior_control}' applies to C- and O-grids: an H block is "
                             "solved with its TFI grid's own control functions")

        with elliptic_advice("H"):
            blocks, h_notes = elliptic_h_blocks(blocks, walls, first_cell * airfoil.chord, tolerance=tolerance,
                                                max_iterations=max_iterations, progress=progress)
        notes += h_notes
        notes += [n for b in blocks.blocks if "elliptic" in b.metadata
                  for n in [floor_note(b.metadata["elliptic"], tolerance, f"elliptic {b.name} block")] if n]
    else:
        notes.append(f"H-grids are algebraic (TFI with Hermite blending at the wall): method '{method}' "
                     "(marching) does not apply to them; method 'elliptic' smooths the TFI blocks")
    return blocks.blocks[0], walls[0][2], [], blocks, walls, None


def _half(surface: np.ndarray, up: np.ndarray, down: np.ndarray, far: float, nj: int, first: float,
          nose: float, strip: float, orthogonal: bool, progress) -> tuple[np.ndarray, bool]:
    """The block above the chord line over ``surface`` (LE -> TE, y >= 0), i along +x; returns the
    points and whether Hermite blending was kept."""
    bottom = np.vstack([up[:-1], surface, down[1:]])
    i_le, i_te = len(up) - 1, len(up) - 1 + len(surface) - 1
    # The farfield's points over the chord follow the surface's arc length, not its x: near the
    # leading edge the surface rises almost vertically, and its x steps there (1.6e-4 chord against
    # 2.3e-3 of arc, NACA 0012 350 x 100) made a 13-fold spacing jump along the farfield.
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(surface, axis=0), axis=1))]
    top_x = bottom[:, 0].copy()
    top_x[i_le:i_te + 1] = surface[0, 0] + arc / arc[-1] * (surface[-1, 0] - surface[0, 0])
    top = np.stack([top_x, np.full(len(bottom), far)], axis=-1)
    across = tanh_one_sided(nj, first, far)
    inlet = np.stack([np.full(nj, bottom[0, 0]), across * far], axis=-1)
    outlet = np.stack([np.full(nj, bottom[-1, 0]), across * far], axis=-1)
    i_nose = i_le + nose_points(surface, surface, nose)
    i_tail = i_te - nose_points(surface[::-1], surface[::-1], nose)
    if i_tail <= i_nose + 1:
        raise InputError("too few surface points between the nose and the tail of the H-grid: use a larger ni")
    bounds = (0, i_le, i_nose, i_tail, i_te, len(bottom) - 1)
    # Edge lines follow the corner bisector only near the wall: a short pull (in units of the far
    # distance) keeps them from bulging chords upstream over a farfield of many chords.
    pull = {i_le: 0.05, i_te: 0.05, i_nose: 0.02, i_tail: 0.02}
    cuts = [inlet] + [edge_line(bottom, top, i, across, pull[i]) for i in bounds[1:-1]] + [outlet]

    parts = []
    for k in range(len(bounds) - 1):
        rows = slice(bounds[k], bounds[k + 1] + 1)
        piece = tfi(bottom[rows], cuts[k + 1], top[rows][::-1], cuts[k][::-1], progress=progress)
        parts.append(piece.points if k == len(bounds) - 2 else piece.points[:-1])
    points = np.concatenate(parts)
    if not orthogonal:
        return points, False
    # Hermite blending over the whole height pushes lines along the wall normals by up to ~15 % of
    # the far distance, and the tilted normals near the edges cross the edge lines. So it is applied
    # in a strip near the wall (to the j-line about ``strip`` chords out) between the nose and tail
    # lines, inside the linear grid: its other three sides are lines of that grid.
    jk = int(min(nj - 2, max(2, np.searchsorted(across * far, strip))))
    for a, b in ((i_le, i_te), (i_nose, i_tail)):  # the whole surface if it does not fold
        inner = tfi(points[a:b + 1, 0], points[b, :jk + 1], points[a:b + 1, jk][::-1], points[a, :jk + 1][::-1],
                    orthogonal={"bottom": first}, progress=progress).points
        if not fold_count(inner)[0]:
            points[a:b + 1, :jk + 1] = inner
            return points, True
    return points, False


def _tfi_blocks(airfoil: Airfoil, ni: int, nj: int, first_cell: float, farfield: float, le_spacing: float,
                te_spacing: float, nose: float = 0.05, progress=None):
    """Upper and lower H blocks of ni x nj points each around a sharp-trailing-edge ``airfoil``
    (lengths in chords; ni // 2 points on each surface). Returns (MultiBlockGrid, walls, notes):
    walls lists (block, face, (i0, i1)) of the surface, notes what was given up."""
    if not airfoil.sharp_te:
        raise InputError("an H-grid continues the wake cut from a sharp trailing edge; this airfoil has a blunt one "
                         "(use topology C, which adds a base block, or O, which closes around the base)")
    chord = airfoil.chord
    n_blade = ni // 2
    n_rest = ni - n_blade + 2  # the LE and TE belong to both the surface and a cut
    if n_rest < 10:
        raise InputError(f"ni = {ni} is too small for an H-grid: use ni >= {n_blade + 8}")
    foil = redistribute(airfoil, 2 * n_blade - 1, le_spacing, te_spacing)
    le0, te0 = foil.leading_edge.copy(), foil.trailing_edge.copy()
    placed = place_section(foil.points, le0, te0, chord, 0.0)
    upper, lower = placed[:n_blade][::-1].copy(), placed[n_blade - 1:].copy()  # both LE -> TE
    le, te = np.array([0.0, 0.0]), np.array([chord, 0.0])
    upper[0] = lower[0] = le  # the cuts meet the surfaces bit for bit
    upper[-1] = lower[-1] = te
    far = farfield * chord
    n_up = max(5, min(n_rest - 5, n_rest // 2))
    up = stretched_line(le, 0.0, -far, le_spacing * chord, n_up)[::-1]
    down = stretched_line(te, 0.0, far, te_spacing * chord, n_rest - n_up)
    up[:, 1] = down[:, 1] = 0.0
    notes = []
    strip = 0.3 * chord
    top, kept_top = _half(upper, up, down, far, nj, first_cell * chord, nose, strip, True, progress)
    mirrored, kept_bottom = _half(lower * [1.0, -1.0], up, down, far, nj, first_cell * chord, nose, strip, True,
                                  progress)
    bottom = (mirrored * [1.0, -1.0])[:, ::-1]  # back below the chord line, j from y = -farfield up
    if not (kept_top and kept_bottom):
        notes.append("Hermite (orthogonal) blending folded an H block; it is linear TFI at the wall")
    # Back to the airfoil's frame: rotate about the leading edge by the chord line's angle.
    d = te0 - le0
    c, s = d / np.linalg.norm(d)
    rotate = np.array([[c, -s], [s, c]])
    blocks = [StructuredGrid(le0 + top @ rotate.T, name="upper"), StructuredGrid(le0 + bottom @ rotate.T, name="lower")]
    for b in blocks:
        count, where = fold_count(b.points)
        if count:
            x, y = b.points[where]
            raise MeshingError(f"the H-grid's {b.name} block folds: {count} cell(s) with non-positive area, the first "
                               f"at cell (i={where[0]}, j={where[1]}) near ({x:.4g}, {y:.4g}); try more points")
    i_le, i_te = n_up - 1, n_up - 1 + n_blade - 1
    total = blocks[0].index_shape[0]
    connections = [Connection(0, "jmin", 1, "jmax", (1,), "cut-upstream", range_a=(0, i_le), range_b=(0, i_le)),
                   Connection(0, "jmin", 1, "jmax", (1,), "cut-wake", range_a=(i_te, total - 1),
                              range_b=(i_te, total - 1))]
    patches = [BoundaryPatch(0, "jmin", "wall", "airfoil", range=(i_le, i_te)),
               BoundaryPatch(1, "jmax", "wall", "airfoil", range=(i_le, i_te)),
               BoundaryPatch(0, "jmax", "farfield", "farfield"), BoundaryPatch(1, "jmin", "farfield", "farfield"),
               BoundaryPatch(0, "imin", "farfield", "farfield"), BoundaryPatch(1, "imin", "farfield", "farfield"),
               BoundaryPatch(0, "imax", "outflow", "outflow"), BoundaryPatch(1, "imax", "outflow", "outflow")]
    multi = MultiBlockGrid(blocks, connections, patches)
    multi.check(1e-12)
    walls = [(0, "jmin", (i_le, i_te)), (1, "jmax", (i_le, i_te))]
    return multi, walls, notes


def elliptic_h_blocks(multi: MultiBlockGrid, walls, first_cell: float, tolerance: float = 1e-8,
                      max_iterations: int = 200, progress=None) -> tuple[MultiBlockGrid, list[str]]:
    """The H blocks of ``h_grid`` solved by ``elliptic`` with wall control on each block's surface
    (``walls``: (block, face, (i0, i1)), face jmin or jmax; a jmax wall is solved with j reversed)
    and the TFI grid's own control functions, not smoothed: smoothing them (5 passes) moved the
    largest skew by under a degree on NACA 0012 350 x 100 (the leading-edge corner sets it) and
    folded the farfield cell over the leading edge while the farfield's spacing there still
    followed the surface's x. The cut, inflow, outflow and farfield points stay, so the blocks keep
    matching. Returns the new grid and notes; each solved block's metadata["elliptic"] says whether
    its solve converged (to ``tolerance`` within ``max_iterations``), its residual and iterations."""
    blocks = [b.points.copy() for b in multi.blocks]
    records = [{} for _ in blocks]
    notes = []
    for b, face, (i0, i1) in walls:
        flip = face == "jmax"
        start = blocks[b][:, ::-1] if flip else blocks[b]
        r = elliptic(start, first_cell=first_cell, wall_range=(i0, i1), smoothing_passes=0, tolerance=tolerance,
                     max_iterations=max_iterations, progress=progress)
        records[b] = {"elliptic": r.summary()}
        blocks[b] = r.grid.points[:, ::-1] if flip else r.grid.points
        name = multi.blocks[b].name
        if not r.converged:
            notes.append(f"elliptic {name} block stopped at residual {r.residual:.2e} after {r.iterations} iterations "
                         "(not converged)")
        notes.append(f"elliptic {name} block: {r.iterations} iterations, residual {r.residual:.2e}, wall "
                     f"{r.wall_angle_max_deg:.1e} deg off the normal")
    solved = MultiBlockGrid([StructuredGrid(p, name=b.name, metadata=m)
                             for p, b, m in zip(blocks, multi.blocks, records)],
                            multi.connections, multi.boundaries)
    solved.check(1e-12)
    return solved, notes
