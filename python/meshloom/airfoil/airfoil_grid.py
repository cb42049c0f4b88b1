"""Body-fitted grids around airfoils: ``airfoil_grid`` and its result ``AirfoilGrid``. C-, O- and
H-topologies (lecture 3.1's branch cuts), each built in its own module: c_grid.py (the wake cut,
with a base block behind a blunt trailing edge), o_grid.py (the branch cut) and h_grid.py (two TFI
blocks). C and O grids are marched by the hyperbolic solver, optionally solved on by the elliptic
solver (method "elliptic": the hyperbolic grid is its initial grid and its interior control;
elliptic_smoothing.py), or built by successive layers (method "layers", lecture 3.3, continued by
hyperbolic marching where its layers grow thicker than the surface spacing); the march to the
farfield is marching.py. Here: the checks, nj from max_growth, the fold check and the report.
Lengths are in chords unless a chord is given.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .._arrays import integer_at_least, non_negative_number, positive_number
from .._core import InputError, MeshingError
from ..progress import prepare as prepare_progress
from ..structured.elliptic import INTERIOR_CONTROLS
from ..structured.folds import check_unfolded, folded_mask
from ..structured.grid import StructuredGrid
from ..structured.multiblock import BoundaryPatch, Connection, MultiBlockGrid, face_points, face_range
from ..structured.quality import grid_quality, max_growth_along_i, wall_offsets
from .base_block import base_interface_size_ratio
from .c_grid import c_grid
from .farfield_reach import REACHED, nearest_distances
from .h_grid import h_grid
from .o_grid import o_grid
from .section import Airfoil, growth_ratio
from .wall_spacing import check_first_cell_resolved, points_for_growth

__all__ = ["AirfoilGrid", "airfoil_grid", "TOPOLOGIES", "METHODS"]

TOPOLOGIES = ("C", "O", "H")
METHODS = ("hyperbolic", "elliptic", "layers")
MAX_LAYERS = 2001  # points from the wall that max_growth may ask for


@dataclass
class AirfoilGrid:
    """A grid around an airfoil with what a solver needs to know about it. ``grid`` is the main
    block (the C or O block, the H-grid's upper block); ``multiblock()`` has all of them."""

    grid: StructuredGrid
    airfoil: Airfoil
    topology: str
    method: str
    first_cell: float
    farfield: float
    wall: tuple[int, int]          # i-range (inclusive) of the j = 0 line on the airfoil surface
    cuts: list[tuple[tuple[int, int], tuple[int, int]]]  # j = 0 ranges that coincide point for point
    seconds: float
    notes: list[str] = field(default_factory=list)
    blocks: MultiBlockGrid | None = None  # H-grids and blunt C-grids: every block, connections, boundaries
    walls: list[tuple[int, str, tuple[int, int]]] | None = None  # (block, face, range) on the airfoil
    # Chords to which the C or O march's layers were solved from the first cell (layer_distances):
    # the farfield, or farther where the marching fell short of it (farfield_reach). None for H.
    marched_to: float | None = None

    def multiblock(self) -> MultiBlockGrid:
        """The grid with its cuts as connections and named boundaries (wall, farfield, outflow),
        as CGNS and SU2 files need them."""
        if self.blocks is not None:
            return self.blocks
        ni = self.grid.points.shape[0]
        if self.topology == "C":
            (a0, a1), (b0, b1) = self.cuts[0]
            cut = Connection(0, "jmin", 0, "jmin", (-1,), "wake-cut", range_a=(a0, a1), range_b=(b1, b0))
            patches = [BoundaryPatch(0, "jmin", "wall", "airfoil", range=self.wall),
                       BoundaryPatch(0, "jmax", "farfield", "farfield"),
                       BoundaryPatch(0, "imin", "outflow", "outflow-lower"),
                       BoundaryPatch(0, "imax", "outflow", "outflow-upper")]
        else:
            cut = Connection(0, "imin", 0, "imax", (1,), "branch-cut")
            patches = [BoundaryPatch(0, "jmin", "wall", "airfoil", range=(0, ni - 1)),
                       BoundaryPatch(0, "jmax", "farfield", "farfield")]
        grid = MultiBlockGrid([self.grid], [cut], patches)
        grid.check()
        return grid

    def wall_lines(self) -> list[tuple[int, np.ndarray, np.ndarray]]:
        """(block, wall points, first points off the wall) of every wall range, ends included."""
        walls = self.walls or [(0, "jmin", self.wall)]
        blocks = self.multiblock().blocks
        out = []
        for n, face, (a, b) in walls:
            p = blocks[n].points
            line = {"jmin": (p[:, 0], p[:, 1]), "jmax": (p[:, -1], p[:, -2]),
                    "imin": (p[0], p[1]), "imax": (p[-1], p[-2])}[face]
            out.append((n, line[0][a:b + 1], line[1][a:b + 1]))
        return out

    def report(self) -> dict:
        """Quality figures a CFD user checks before running: folds, skew, growth in each direction
        (normal: along the wall-normal lines, outward; tangential: along the i-lines, either way),
        wall orthogonality and first-cell height achieved against requested, farfield distance."""
        multi = self.multiblock()
        qualities = [grid_quality(b) for b in multi.blocks]
        angles, heights, base, where = [], [], [], []
        for (_, face, (i0, _)), (n, wall, first) in zip(self.walls or [(0, "jmin", self.wall)], self.wall_lines()):
            angle, h = wall_offsets(wall, first)
            angles.append(angle[1:-1])  # the edges are corners
            # A blunt C-grid's base (an i-face of the base block) has the wake's first spacing.
            (heights if face[0] == "j" else base).append(h[1:-1])
            if face[0] == "j":
                where += [(n, i0 + k, wall[k]) for k in range(1, len(wall) - 1)]
        angle, height = np.concatenate(angles), np.concatenate(heights)
        growths = []
        for n, b in enumerate(multi.blocks):
            faces = [f for k, f, _ in (self.walls or [(0, "jmin", None)]) if k == n and f[0] == "j"]
            if faces:  # along the wall-normal lines, outward
                p = b.points if faces[0] == "jmin" else b.points[:, ::-1]
                spacing = np.linalg.norm(np.diff(p, axis=1), axis=-1)
                growths.append(spacing[:, 1:] / spacing[:, :-1] - 1)
        growth = np.concatenate(growths)
        far = self.farfield_distances()
        skew = [q.fields["max_angle_deviation_deg"] for q in qualities]
        edge_cells = self._edge_cells()
        skew_off_edges = [np.delete(s, edge_cells.get(n, []), axis=0) for n, s in enumerate(skew)]
        solves = [b.metadata["elliptic"] for b in multi.blocks if "elliptic" in b.metadata]
        return {
            "topology": self.topology, "method": self.method, "points": list(self.grid.points.shape[:2]),
            "blocks": [list(b.index_shape) for b in multi.blocks],
            "seconds": self.seconds,
            # Dart-shaped cells included, as the cascade report counts them (folds.py).
            "folded_cells": int(sum(np.count_nonzero(folded_mask(q.fields)) for q in qualities)),
            "max_skew_deg": float(max(np.nanmax(s) for s in skew)),
            "max_skew_deg_excluding_trailing_edge": float(max(np.nanmax(s) for s in skew_off_edges if s.size)),
            "max_normal_growth": float(growth.max()),
            "median_normal_growth": float(np.median(growth.max(axis=1))),
            "max_tangential_growth": max_growth_along_i(multi.blocks),
            "wall_orthogonality_max_deviation_deg": float(angle.max()),
            "first_cell_requested": self.first_cell,
            "first_cell_min": float(height.min() / self.airfoil.chord),
            "first_cell_max": float(height.max() / self.airfoil.chord),
            "farfield_requested": self.farfield, "farfield_min": float(far.min() / self.airfoil.chord),
            "farfield_max": float(far.max() / self.airfoil.chord),
            "base_first_cell": float(np.concatenate(base).min() / self.airfoil.chord) if base else None,
            "base_interface_size_ratio": base_interface_size_ratio(multi) if base else None,
            # None without an elliptic solve; the worst block's figures for H-grids.
            "converged": all(s["converged"] for s in solves) if solves else None,
            "elliptic_residual": max(s["residual"] for s in solves) if solves else None,
            "elliptic_iterations": max(s["iterations"] for s in solves) if solves else None,
            # The residual that round-off leaves at these first cells (elliptic.residual_floor): a
            # tolerance below it cannot be met, whatever the iterations.
            "elliptic_residual_floor": max(s["residual_floor"] for s in solves) if solves else None,
            "notes": list(self.notes) + self._first_cell_misses(height, where),
        }

    def _first_cell_misses(self, height: np.ndarray, where: list) -> list[str]:
        """A note when the first cell off the wall is more than 1 % from the request somewhere
        (the solvers aim at it, but e.g. an O-grid's sharp trailing edge or the H-grid's nose and
        tail pieces do not reach it): how far, at which point."""
        ratio = height / (self.first_cell * self.airfoil.chord)
        names = [b.name for b in self.multiblock().blocks]
        parts = []
        for k, side in ((int(np.argmin(ratio)), "below"), (int(np.argmax(ratio)), "above")):
            if abs(ratio[k] - 1) > 0.01:
                n, i, (x, y) = where[k]
                parts.append(f"{ratio[k] * self.first_cell:.3g} ({abs(ratio[k] - 1) * 100:.3g} % {side}) at i = {i} "
                             f"of block '{names[n]}' (x = {x:.4g}, y = {y:.4g})")
        if not parts:
            return []
        return [f"the first cell misses the requested {self.first_cell:g} chords by more than 1 %: "
                + "; ".join(parts)]

    def farfield_distances(self) -> np.ndarray:
        """Distance of each farfield boundary point from the airfoil's nearest contour point, in the
        contour's units."""
        multi = self.multiblock()
        outer = np.concatenate([_patch_points(multi, p) for p in multi.boundaries if p.kind == "farfield"])
        return nearest_distances(self.airfoil.points, outer)

    def _edge_cells(self) -> dict[int, list[int]]:
        """Cell columns (i) of each block at the ends of its wall ranges: the trailing edge of C and
        O grids, the leading and trailing edges of H blocks (left out of one skew figure)."""
        out: dict[int, list[int]] = {}
        for n, face, (i0, i1) in self.walls or [(0, "jmin", self.wall)]:
            if face[0] != "j":
                continue
            size = self.multiblock().blocks[n].index_shape[0] - 1
            cells = {i0 - 1, i0, i1 - 1, i1}
            out.setdefault(n, []).extend(sorted(c for c in cells if 0 <= c < size))
        return out


def _patch_points(multi: MultiBlockGrid, patch: BoundaryPatch) -> np.ndarray:
    b = multi.blocks[patch.block]
    (a, z), = face_range(b, patch.face, patch.range, patch.label)
    return face_points(b, patch.face)[a:z + 1]


def airfoil_grid(airfoil: Airfoil, topology: str = "C", ni: int = 350, nj: int | None = None, first_cell: float = 1e-5,
                 farfield: float = 15.0, method: str = "hyperbolic", wake_points: int | None = None,
                 le_spacing: float | None = None, te_spacing: float | None = None, dissipation: float = 0.4,
                 interior_control: str = "initial", max_growth: float | None = None, tolerance: float = 1e-8,
                 max_iterations: int = 200, te_growth: float | None = None, progress=None) -> AirfoilGrid:
    """A body-fitted grid around ``airfoil`` (a meshloom.airfoil.Airfoil).

    topology: "C" (wake cut; around a blunt trailing edge a base block fills the wake between the
        two trailing-edge points), "O" (branch cut) or "H" (upper and lower blocks meeting on the
        cuts ahead of the leading edge and behind the trailing edge; ni x nj points each, half of
        ni on each surface; sharp trailing edges only). See h_grid.py.
    method: "hyperbolic", "elliptic" (on the hyperbolic grid) or "layers" (successive layers,
        lecture 3.3) for C and O; H-grids are algebraic (TFI with Hermite blending at the wall),
        and with "elliptic" each H block is then solved with wall control on its surface (see
        h_grid.elliptic_h_blocks); "hyperbolic" and "layers" do not apply to them: the result's
        method is "tfi", with a note.
    ni x nj points (C and O): around the airfoil and the wake x wall to farfield. first_cell and
    farfield are in chords; le_spacing / te_spacing (chords) default to values that suit ni (the
    LE spacing at most 0.6 of the section's nose radius; around a blunt trailing edge the C-grid's
    TE spacing is first_cell, see below, graded by te_growth). The C and O marching falls short of the
    farfield where its lines fan out when the outer steps are few and large; such a grid is marched
    again, from the same first cell, toward a farther distance until its nearest outer point is at
    the farfield (farfield_reach.py; ``marched_to`` and the notes say how far it was marched, its
    farthest point lies farther out). A shortfall that remains is noted, with how much it is.
    A blunt C-grid's base block has wake_points x m points: its lines along the wake are the C block's
    wake lines (first spacing first_cell off the base, a wall) and the m points across the base are
    clustered from both corners with first_cell, growing by at most BASE_GROWTH (base_across).
    te_growth: C- and O-grids: the largest ratio (> 1) of neighbouring surface spacings on a
        geometric ramp from each TE point, from the TE spacing up to the one that suits the surface's
        point count (0.8 / points on the surface, chords), where the usual two-sided tanh to the LE
        spacing takes over (redistribute's te_growth). Default None: BASE_GROWTH (1.2) for a blunt
        C-grid whose TE spacing defaulted to first_cell, so that the surface gets back toward the
        usual spacing mid-chord (NACA 0012 blunt, 350 x 100, 1e-5: 0.0205 chords, 0.0283 without
        the ramp, 0.0141 for the sharp TE; the ramp takes 32 of the 126 points a side); no ramp
        otherwise. A default ramp that does not fit the surface's points (too few for the ramp
        and a tanh growing by at most BASE_GROWTH) falls back to no ramp, with a note; a te_growth
        given that does not fit is an InputError.
    wake_points: points on each wake half of a C-grid (default ni // 7).
    interior_control: the elliptic method's interior control, "initial" (from the hyperbolic grid),
        "thomas-middlecoff" or "none" (see meshloom.structured.elliptic).
    tolerance, max_iterations: the elliptic method's stopping rule (relative residual, iteration
        count; see meshloom.structured.elliptic). A solve that stops at max_iterations is returned
        with a note, and report()["converged"] False.
    nj: points from the wall to the farfield (default 100), or
    max_growth: the largest ratio of consecutive wall-normal spacings allowed (e.g. 1.15), which
        chooses nj: the fewest points whose layers from ``first_cell`` to ``farfield`` grow by at
        most that much, and a few more per try (at most four) while the built grid's
        max_normal_growth is still above it (the marching adds ~0.004 near a C-grid's trailing
        edge); the notes say which nj, and whether the bound was met. A retry that folds, that
        would need more than MAX_LAYERS points, or that took off less than half the excess (the
        geometry sets the growth there, e.g. an O-grid's sharp trailing edge) ends the tries with
        the last grid built.
    """
    # Checked here, before max_growth counts points with them: a string or None raised TypeError.
    if not isinstance(airfoil, Airfoil):
        raise InputError(f"airfoil must be an Airfoil (from naca, read_airfoil or airfoil_from_points), got {airfoil!r}")
    first_cell = positive_number(first_cell, "first_cell")
    farfield = positive_number(farfield, "farfield")
    # Before any first-cell check: a farfield inside the body is the problem, not the first cell.
    if farfield <= 0.5:
        raise InputError(f"farfield {farfield:g} chords lies inside or at the body; use several chords (15 is usual)")
    reach = float(np.max(np.abs(airfoil.points))) / airfoil.chord + farfield
    check_first_cell_resolved(first_cell, reach, "its coordinates reach ~farfield + the section's size")
    dissipation = non_negative_number(dissipation, "dissipation")
    tolerance = positive_number(tolerance, "tolerance")
    max_iterations = integer_at_least(max_iterations, "max_iterations", 1)
    if wake_points is not None:
        wake_points = integer_at_least(wake_points, "wake_points", 2)
    if te_growth is not None:
        te_growth = growth_ratio(te_growth, "te_growth")
    build = dict(te_growth=te_growth, topology=topology, ni=ni, first_cell=first_cell, farfield=farfield, method=method,
                 wake_points=wake_points, le_spacing=le_spacing, te_spacing=te_spacing, dissipation=dissipation,
                 interior_control=interior_control, tolerance=tolerance, max_iterations=max_iterations,
                 progress=progress)
    if max_growth is None:
        return _airfoil_grid(airfoil, nj=100 if nj is None else nj, **build)
    if nj is not None:
        raise InputError(f"give nj or max_growth, not both: max_growth {max_growth!r} chooses nj")
    if isinstance(max_growth, bool) or not isinstance(max_growth, (int, float, np.integer, np.floating)):
        raise InputError(f"max_growth must be a number > 1, got {max_growth!r}")

    def layers_for(count: int) -> int:
        if count > MAX_LAYERS:
            raise InputError(f"max_growth {max_growth:g} needs {count} points from a first cell of {first_cell:g} to "
                             f"the farfield {farfield:g} chords away (more than {MAX_LAYERS}): allow a larger ratio")
        return count

    # A huge ratio needs 3 points; the grids need 5.
    nj = layers_for(max(5, points_for_growth(first_cell, farfield, float(max_growth))))
    result, met = None, "not met after five tries"
    for _ in range(5):
        try:
            trial = _airfoil_grid(airfoil, nj=nj, **build)
        except MeshingError as error:
            if result is None:
                raise
            # A retry's grid folded (successive layers marched further, NACA 44012 C 350, 1e-6 to
            # 50 at 1.05: layer 318): the last grid built is kept, and the note says why.
            met = f"not met; with nj = {nj} the grid folds: {error}"
            break
        before = None if result is None else growth
        trial_growth = trial.report()["max_normal_growth"]
        if result is None or trial_growth < growth:  # keep the best grid: a retry may come out worse
            result, growth = trial, trial_growth
        if trial_growth <= max_growth - 1:
            met = "met"
            break
        if before is not None and before - trial_growth < 0.5 * (before - (max_growth - 1)):
            # Less than half the excess went: the geometry sets the growth here, not the layer count
            # (an O-grid's sharp trailing edge: 0.21, 0.16, 0.15, 0.14 at 66, 190, 500, 1208 points).
            met = f"not met; it fell only to {trial_growth:.4f} from {before:.4f} with more points"
            break
        # Ratios fall about like 1 / nj: ask for the excess back, at least two points more.
        more = nj + max(2, math.ceil(nj * (trial_growth - (max_growth - 1)) / (max_growth - 1)))
        if more > MAX_LAYERS:
            # Where the geometry, not the layer count, sets the growth (a sharp trailing edge's
            # corner line) the estimate runs away: 278 geometric points asked 7817, refused.
            met = f"not met; more points would be {more}, beyond {MAX_LAYERS}"
            break
        nj = more
    nj = result.grid.index_shape[1]
    result.notes.append(f"max_growth {max_growth:g}: nj = {nj} (max normal growth {growth:.4f}, bound {met})")
    return result


def _airfoil_grid(airfoil: Airfoil, topology: str, ni: int, nj: int, first_cell: float, farfield: float, method: str,
                  wake_points: int | None, le_spacing: float | None, te_spacing: float | None, dissipation: float,
                  interior_control: str, tolerance: float, max_iterations: int, te_growth: float | None,
                  progress) -> AirfoilGrid:
    """One grid with nj points from the wall (airfoil_grid's checks passed, nj given or chosen by
    max_growth): the checks that need nj, the topology's own function (c_grid, o_grid, h_grid),
    timed from here, the fold check and the note for a farfield that remains short."""
    topology = str(topology).upper()
    if topology not in TOPOLOGIES:
        raise InputError(f"topology must be one of {', '.join(TOPOLOGIES)}, got '{topology}'")
    if method not in METHODS:
        raise InputError(f"method '{method}' is not available for airfoil grids (available: {', '.join(METHODS)})")
    if interior_control not in INTERIOR_CONTROLS:
        raise InputError(f"interior_control must be one of {', '.join(INTERIOR_CONTROLS)}, got {interior_control!r}")
    if not (isinstance(ni, (int, np.integer)) and isinstance(nj, (int, np.integer)) and ni >= 21 and nj >= 5):
        raise InputError(f"ni must be a whole number >= 21 and nj one >= 5, got {ni!r} x {nj!r}")
    chord = airfoil.chord
    if not (first_cell > 0 and farfield > 0):
        raise InputError("first_cell and farfield must be positive (chords)")
    if first_cell * (nj - 1) >= farfield:
        raise InputError(f"first cell {first_cell} chords with {nj} points cannot grow toward a farfield "
                         f"{farfield} chords away: it is too large (uniform spacing would be {farfield / (nj - 1):.3g})")
    notes: list[str] = list(airfoil.notes)
    prepare_progress(progress)
    start = time.perf_counter()  # the grid's work only: no imports below it
    shared = dict(le_spacing=le_spacing, te_spacing=te_spacing, te_growth=te_growth, interior_control=interior_control,
                  tolerance=tolerance, max_iterations=max_iterations, progress=progress)
    if topology == "C":
        built = c_grid(airfoil, ni, nj, first_cell, farfield, method, notes, wake_points=wake_points,
                       dissipation=dissipation, **shared)
    elif topology == "O":
        built = o_grid(airfoil, ni, nj, first_cell, farfield, method, notes, dissipation=dissipation, **shared)
    else:
        built = h_grid(airfoil, ni, nj, first_cell, farfield, method, notes, **shared)
        if method != "elliptic":
            method = "tfi"  # what was built, for the report (h_grid notes that marching does not apply)
    grid, wall, cuts, blocks, walls, marched_to = built
    # The solvers refuse cells of non-positive area; a dart (one reflex corner) passes that test,
    # e.g. an O-grid's second layer at a blunt trailing edge's corners when the first cell is
    # thicker than the base. Never return one.
    for b in (blocks.blocks if blocks is not None else [grid]):
        check_unfolded(b.points, f"{topology}-grid's block '{b.name}'",
                       "try a smaller first_cell (below the surface spacing), more points or another topology")
    seconds = time.perf_counter() - start
    result = AirfoilGrid(grid, airfoil, topology, method, first_cell, farfield, wall, cuts, seconds, notes,
                         blocks, walls, marched_to)
    # The march corrects the shortfall of the marching where its lines fan out; one that remains
    # (a correction folded, or came no nearer) is said, with how much is missing.
    nearest = float(result.farfield_distances().min()) / chord
    if nearest < REACHED * farfield:
        notes.append(f"the outer boundary is {nearest:.3g} chords from the airfoil at its nearest ({farfield:g} "
                     f"requested, {100 * (1 - nearest / farfield):.2g} % short): the marching falls short where its "
                     "lines fan out; more points from the wall (nj, or a smaller max_growth) bring it nearer")
    return result
