"""Body-fitted grids around airfoils: C-, O- and H-topologies (lecture 3.1's branch cuts). C and O
grids are marched by the hyperbolic solver, optionally solved on by the elliptic solver (method
"elliptic": the hyperbolic grid is its initial grid and its interior control), or built by
successive layers (method "layers", lecture 3.3, continued by hyperbolic marching where its layers
grow thicker than the surface spacing; see ``_layers``). H-grids are two TFI blocks (h_grid.py).

C-grid (wake cut): the j = 0 line runs from the lower outflow along the wake to the trailing
edge, clockwise around the airfoil and back along the wake to the upper outflow; the two wake
halves are the cut, coincident point for point. O-grid (branch cut): the j = 0 line runs
clockwise around the closed contour (a blunt trailing edge's base included) and the first and
last i-lines are the cut. Around a blunt trailing edge the C-grid's wake lines leave the two
trailing-edge points and a base block fills the wake between them (i from the base to the outflow,
j from the lower to the upper wake line), connected to the C block along both wake lines. The base
is a wall and is resolved as one: the wake lines leave it with the first cell, and its points
across are clustered from both corners with the first cell (base_across). Lengths are in chords
unless a chord is given.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .._arrays import integer_at_least, non_negative_number, positive_number
from .._core import InputError, MeshingError
from ..progress import prepare as prepare_progress
from ..structured.elliptic import INTERIOR_CONTROLS, floor_note
from ..structured.folds import check_unfolded, folded_mask
from ..structured.grid import StructuredGrid
from ..structured.multiblock import BoundaryPatch, Connection, MultiBlockGrid, face_points, face_range
from ..structured.quality import grid_quality, max_growth_along_i, wall_offsets
from ..structured.stretching import tanh_one_sided
from .base_block import BASE_GROWTH, base_interface_size_ratio, base_points_for, clustered_base, with_base_block
from .elliptic_smoothing import elliptic_advice, smooth_marched
from .farfield_reach import REACHED, nearest_distances
from .h_grid import elliptic_h_blocks, h_grid
from .marching import march
from .section import Airfoil, growth_ratio, redistribute, usual_te_spacing
from .surface_spacing import unramped_note, usual_le_spacing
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


def _wake(te: np.ndarray, first: float, length: float, n: int) -> np.ndarray:
    """n points from the trailing edge downstream along +x (the free-stream direction)."""
    s = tanh_one_sided(n, first, length) * length
    return np.stack([te[0] + s, np.full(n, te[1])], axis=-1)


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
    blocks, walls = None, None
    marched = None  # C and O: the march to the farfield (marching.Marched)

    if topology == "H":
        if te_growth is not None:
            raise InputError("te_growth grades the surface of C- and O-grids from the trailing edge; an H-grid's "
                             "blocks meet on the cut behind a sharp trailing edge with its te_spacing")

        n_side = ni // 2
        blocks, walls, h_notes = h_grid(airfoil, ni, nj, first_cell, farfield,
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
            method = "tfi"  # what was built, for the report
        grid = blocks.blocks[0]
        wall, cuts = walls[0][2], []
    elif topology == "C":
        n_wake = int(wake_points or max(ni // 7, 5))
        n_surf = ni - 2 * (n_wake - 1)
        if n_surf < 21:
            raise InputError(f"ni = {ni} leaves {n_surf} points on the airfoil after {n_wake} per wake half: "
                             "use a larger ni or fewer wake_points")
        # A blunt base is a wall: the wake lines leave its corners with the first cell (the base
        # block's cells off the base), and the surface meets them there with the same spacing. With
        # the usual TE spacing the C block's wall line jumped ~300x at the corners and the march
        # folded (NACA 0012, 350 x 100, first cell 1e-5: layer 5). From the corners the spacing
        # grows by BASE_GROWTH up to the usual TE spacing, and the usual tanh runs on from there:
        # without that ramp the tanh from the first cell left the mid-chord spacing 0.028 chords
        # (0.014 with the usual TE spacing; 0.0205 with the ramp, which takes 32 points a side).
        te = te_spacing or (usual_te_spacing(n_surf) if airfoil.sharp_te else first_cell)
        growth = te_growth
        if growth is None and not airfoil.sharp_te and not te_spacing:
            growth = BASE_GROWTH
        le = le_spacing or usual_le_spacing(n_surf, airfoil)
        # The base block's points across the base come from base_across, not redistribute's.
        n_base = None if airfoil.sharp_te else 2
        unramped_note(notes, te_growth, te, usual_te_spacing(n_surf))
        try:
            foil = redistribute(airfoil, n_surf, le, te, n_base, te_growth=growth,
                                te_blend_spacing=None if growth is None else usual_te_spacing(n_surf))
        except InputError as error:
            if te_growth is not None:
                raise
            # Too few surface points for the ramp (e.g. ni 120, first cell 1e-5: it would take 38 of
            # the 44 points on each side, and the tanh on the other 6 jump): the tanh from the
            # first cell, as without it.
            foil = redistribute(airfoil, n_surf, le, te, n_base)
            notes.append(f"the surface is not graded from the trailing-edge corners ({error}); its spacing grows "
                         "from the first cell as one tanh")
        surface = foil.points[::-1]  # clockwise: lower TE -> LE -> upper TE
        te_ds = float(np.linalg.norm(surface[1] - surface[0])) if airfoil.sharp_te else first_cell * chord
        jump = float(np.linalg.norm(surface[1] - surface[0])) / te_ds
        jump = max(jump, 1 / jump)
        if jump > 1.5:  # only a te_spacing the user gave
            notes.append(f"the C block's wall line jumps {jump:.3g}x in spacing at the blunt trailing edge's corners "
                         f"(te_spacing {te:g} on the surface, the first cell {first_cell:g} along the wake lines); "
                         "a te_spacing near the first cell avoids it")
        x_out = float(max(surface[0, 0], surface[-1, 0])) + farfield * chord
        lower_wake = _wake(surface[0], te_ds, x_out - surface[0, 0], n_wake)
        upper_wake = _wake(surface[-1], te_ds, x_out - surface[-1, 0], n_wake)
        curve = np.vstack([lower_wake[::-1][:-1], surface, upper_wake[1:]])
        name = f"{airfoil.name or 'airfoil'}-C"
        marched = march(curve, "C", name, airfoil, nj, first_cell, farfield, method == "layers", dissipation, progress,
                        notes, wake_cut=n_wake if airfoil.sharp_te else None)
        grid = marched.grid
        wall = (n_wake - 1, n_wake - 1 + n_surf - 1)
        cuts = [((0, n_wake - 1), (ni - 1, ni - n_wake))] if airfoil.sharp_te else []
        if not airfoil.sharp_te:
            base = clustered_base(foil.base[0], foil.base[-1], first_cell * chord)
            blocks = with_base_block(grid, base, lower_wake, upper_wake, wall)
            walls = [(0, "jmin", wall), (1, "imin", (0, len(base) - 1))]
            notes.append(f"a base block of {n_wake} x {len(base)} points fills the wake behind the blunt trailing "
                         f"edge, clustered from both corners with the first cell across the base and along the wake")
    else:
        if airfoil.sharp_te:
            te = te_spacing or usual_te_spacing(ni)
            unramped_note(notes, te_growth, te, usual_te_spacing(ni))
            foil = redistribute(airfoil, ni, le_spacing or usual_le_spacing(ni, airfoil), te, te_growth=te_growth,
                                te_blend_spacing=None if te_growth is None else usual_te_spacing(ni))
            loop = foil.points[::-1][:-1]  # clockwise; a closed loop does not repeat its first point
            # The marching treats the TE as a convex corner (hyperbolic.hpp): its line leaves along
            # the bisector with the requested spacing, but the wall meets it at nearly 180 degrees.
            notes.append("an O-grid around a sharp trailing edge has a singular corner there (the two cells at "
                         "the trailing edge are skewed by about 90 deg minus half the trailing-edge angle); "
                         "a C-grid fits better")
        else:
            te = te_spacing or usual_te_spacing(ni)
            n_base = _base_points(airfoil, te)
            n_surf = ni + 1 - n_base
            unramped_note(notes, te_growth, te, usual_te_spacing(n_surf))
            foil = redistribute(airfoil, n_surf, le_spacing or usual_le_spacing(n_surf, airfoil), te, n_base,
                                te_growth=te_growth,
                                te_blend_spacing=None if te_growth is None else usual_te_spacing(n_surf))
            # Clockwise: lower TE -> LE -> upper TE, then down the base (its corners are on the surface).
            loop = np.vstack([foil.points[::-1], foil.base[::-1][1:-1]])
            # The base's corners end wall ranges, so that the report leaves them out as edges: the
            # wall tangent there is no tangent, and the corner line's height read across it was
            # 1.29 times the first cell (NACA 6409, 121 x 31, 1e-3).
            walls = [(0, "jmin", (0, n_surf - 1)), (0, "jmin", (n_surf - 1, len(loop)))]
        marched = march(loop, "O", f"{airfoil.name or 'airfoil'}-O", airfoil, nj, first_cell, farfield, method == "layers",
                        dissipation, progress, notes)
        grid = marched.grid
        wall = (0, len(loop))
        cuts = [((0, 0), (len(loop), len(loop)))]  # the first and last i-lines
    if method == "elliptic" and topology != "H":
        # Around a blunt TE the wake lines border the base block: they stay where they are (no cut).
        wake_cut = cuts[0][0][1] + 1 if topology == "C" and cuts else 0
        # An O-grid's branch cut from a sharp trailing edge leaves a singular corner: solved through,
        # the corner line is pulled into the edge and folds its cells; it is held on the edge's
        # bisector where the hyperbolic march put it (a Dirichlet cut, the edge point without wall control).
        held_cut = topology == "O" and airfoil.sharp_te
        if held_cut:
            notes.append("elliptic: the branch cut from the sharp trailing edge is held on the edge's bisector")
        grid, marched.marched_to = smooth_marched(marched, topology, farfield, first_cell * chord, interior_control,
                                                  tolerance, max_iterations, progress, notes, wake_cut=wake_cut,
                                                  held_cut=held_cut)
        if blocks is not None:
            blocks = with_base_block(grid, blocks.blocks[1].points[0], blocks.blocks[1].points[:, 0],
                                      blocks.blocks[1].points[:, -1], wall)
    # The solvers refuse cells of non-positive area; a dart (one reflex corner) passes that test,
    # e.g. an O-grid's second layer at a blunt trailing edge's corners when the first cell is
    # thicker than the base. Never return one.
    for b in (blocks.blocks if blocks is not None else [grid]):
        check_unfolded(b.points, f"{topology}-grid's block '{b.name}'",
                       "try a smaller first_cell (below the surface spacing), more points or another topology")
    seconds = time.perf_counter() - start
    result = AirfoilGrid(grid, airfoil, topology, method, first_cell, farfield, wall, cuts, seconds, notes,
                         blocks, walls, None if marched is None else marched.marched_to)
    # march() corrects the shortfall of the marching where its lines fan out; one that remains
    # (a correction folded, or came no nearer) is said, with how much is missing.
    nearest = float(result.farfield_distances().min()) / chord
    if nearest < REACHED * farfield:
        notes.append(f"the outer boundary is {nearest:.3g} chords from the airfoil at its nearest ({farfield:g} "
                     f"requested, {100 * (1 - nearest / farfield):.2g} % short): the marching falls short where its "
                     "lines fan out; more points from the wall (nj, or a smaller max_growth) bring it nearer")
    return result


def _base_points(airfoil: Airfoil, te_spacing: float) -> int:
    return base_points_for(airfoil.te_gap / airfoil.chord, te_spacing)
