"""Grids through the passage of a linear blade cascade (turbomachinery blade rows unrolled to 2-D).

Coordinates: x is axial (the through-flow direction), y tangential (the direction of the blade
row). Blade k sits at y = k * pitch; the leading edge of blade 0 is at the origin.

Angles, in degrees, are measured from the axial direction x, positive counter-clockwise (toward
+y): a flow angle beta gives the direction (cos beta, sin beta). The blade section (chord along
+x, as ``naca`` builds it) is rotated by the stagger angle about its leading edge, so a positive
stagger lifts the trailing edge to y = chord sin(stagger). Given inlet and outlet flow angles
instead of a stagger, the stagger is their mean, a simple estimate (the blade's metal angles are
stagger +- half its camber angle); a section with positive camber then turns the flow clockwise
(inlet angle > outlet angle, as in a compressor or a turbine row with beta1 > beta2), with its
lower surface as the pressure side. The inflow and outflow extensions follow the inlet and outlet
angles (both the stagger when only a stagger is given).

H-grid (lecture 3.1, two periodic cuts): one block between blade 0 and blade 1 = blade 0 + (0, pitch).
The j = 0 line runs from the inlet along the lower periodic line to blade 0's leading edge, over
its upper (suction) surface to the trailing edge and along the periodic line to the outlet; the
j = nj - 1 line is the same periodic line translated by one pitch, with the lower (pressure)
surface of blade 1 between its leading and trailing edges. i runs from the inlet to the outlet;
with axial matching (periodic_shift="none") the j = 0 and j = nj - 1 lines start at x = x_le -
upstream * chord and end at x = x_te + downstream * chord, with the default shifted matching one
line starts m1 points further upstream (along the inlet angle) and one ends |m2| points further
downstream (see below). The periodic parts of the two lines are point for point one pitch apart;
the interior is transfinite interpolation with Hermite blending, so that grid lines leave the
blade surfaces orthogonally with the requested first-cell height (except near the edges, see
``cascade_grid``). Lengths are in chords unless a chord is given. Pieces of the block are cut at
the leading and trailing edges by i-lines that leave the edges along the bisector of the corner
there: an H-grid's cells at the edges are skewed by half that corner angle at least, the price of
the topology.

O-type (``_o_type``): an O block around the blade, marched by the hyperbolic solver a short
distance from the wall (lines orthogonal to the blade, the first cell exact), inside an H block
built as above around the O block's outer line, which has no corners. C-type (``_c_type``): a C
block around the blade and its wake (from the trailing edge along the outlet angle to the outlet;
the wake cut is a connection of the block with itself) inside an H block from the inlet to the
outlet. The inner block's outer line is shared point for point with the H block: its upper half
on the H block's j = 0 line, its lower half (one pitch up, a periodic connection) on j = nj - 1.

Periodic shift (the default): the periodic pairs are matched with an index offset per
extension, point i of the lower line with point i + m of the upper one, so that the lines across
the passage run nearly normal to the flow instead of along the pitch (periodic_shift.py: the
offsets, their choice and what they do to the walls).

Blunt trailing edges: a base block behind them (C and H types) or the O block around them, see
blunt_edge.py.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from .._arrays import integer_at_least, positive_number
from .._core import InputError, MeshingError
from ..airfoil.base_block import clustered_base
from ..airfoil.cut_lines import edge_line, nose_pair, stretched_line
from ..airfoil.section import place_section, redistribute
from ..airfoil.wall_spacing import check_first_cell_resolved
from ..progress import prepare as prepare_progress
from ..structured.folds import check_unfolded, fold_count, folded_cells, folded_mask
from ..structured.grid import StructuredGrid
from ..structured.multiblock import BoundaryPatch, Connection, MultiBlockGrid
from ..structured.quality import grid_quality, max_growth_along_i
from ..structured.stretching import tanh_two_sided
from ..structured.tfi import tfi
from .blade_section import blade_section, check_blades_apart, segments_cross
from .blunt_edge import base_figures, base_point_count, blunt_o_loop, checked_base_block, outlet_lines
from .elliptic_passage import check_method, smooth_passage
from .periodic_shift import (best_shift, check_shift_range, explicit_shift, least_skew, periodic_pairs, resolve_shift,
                             shift_candidates, shift_note, shifted_pairs)

__all__ = ["CascadeGrid", "cascade_grid", "cascade_angles", "TOPOLOGIES"]

TOPOLOGIES = ("H", "O", "C")
MAX_ANGLE = 89.0  # |angles| beyond this leave no room for a passage (degrees)


@dataclass
class CascadeGrid:
    """A passage grid of a blade cascade with what a solver needs to know about it."""

    multiblock: MultiBlockGrid
    blade: np.ndarray               # blade 0 as placed: float64 (n, 2), Selig order, in grid units
    chord: float
    pitch: float                    # blade spacing in grid units (pitch in chords * chord)
    stagger: float                  # degrees
    inlet_angle: float              # degrees
    outlet_angle: float             # degrees
    topology: str
    first_cell: float               # requested, in chords
    walls: list[tuple[str, tuple[int, int]]]   # (face, inclusive i-range) of the blade surfaces
    orthogonal_range: tuple[int, int] | None   # i-range with Hermite (orthogonal) blending at both walls
    seconds: float
    notes: list[str] = field(default_factory=list)
    base: np.ndarray | None = None  # a blunt TE's base as placed: (m, 2) from blade[-1] to blade[0]
    shift: tuple[int, int] = (0, 0)  # index offsets of the upstream and downstream periodic pairs
    extensions: tuple = ()  # (block, (first, last cell row i)) of the inflow and the outflow extension
    orthogonal_ranges: tuple = ()  # each wall's i-range with Hermite blending (as ``walls``; shifted they differ)
    method: str = "algebraic"       # or "elliptic": the passage block smoothed (elliptic_passage.py)
    elliptic: dict | None = None    # the elliptic solve's iterations, residual, converged, smoothing_passes

    @property
    def grid(self) -> StructuredGrid:
        """The block at the walls: the H-grid's passage block, the O- and C-type grids' O or C block."""
        return self.multiblock.blocks[0]

    @property
    def translation(self) -> tuple[float, float]:
        """From one passage (or blade) to the next."""
        return (0.0, self.pitch)

    def passages(self, count: int = 3) -> list[StructuredGrid]:
        """``count`` copies of the passage blocks, one pitch apart (for pictures)."""
        out = []
        for k in range(count):
            for b in self.multiblock.blocks:
                out.append(StructuredGrid(b.points + np.array([0.0, k * self.pitch]), name=f"{b.name}-{k}"))
        return out

    def report(self) -> dict:
        """Quality figures a CFD user checks before running: folds, skew, growth across the passage
        (normal) and along it (tangential, every block), wall orthogonality and first-cell height
        at the blade surfaces against the request, the
        largest gap between periodic point pairs (after the one-pitch translation) and, behind a
        blunt TE, the base block's first cell off the base and its interface size ratio (None
        otherwise, see blunt_edge.base_figures)."""
        p = self.grid.points
        qualities = [grid_quality(b) for b in self.multiblock.blocks]
        skew = np.concatenate([q.fields["max_angle_deviation_deg"].ravel() for q in qualities])
        angles, heights, hermite = [], [], []
        ranges = self.orthogonal_ranges or [self.orthogonal_range] * len(self.walls)
        for (face, (i0, i1)), part in zip(self.walls, ranges):
            wall, first = (p[:, 0], p[:, 1]) if face == "jmin" else (p[:, -1], p[:, -2])
            tangent = np.gradient(wall, axis=0)[i0 + 1:i1]  # leading and trailing edges left out: corners
            off = (first - wall)[i0 + 1:i1]
            cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
            angles.append(np.degrees(np.arctan2(np.abs(np.einsum("ij,ij->i", tangent, off)), np.abs(cross))))
            heights.append(np.abs(cross) / np.linalg.norm(tangent, axis=1))
            if part:
                a, b = part
                hermite.append(angles[-1][a - i0:b - i0 - 1])  # strictly inside: the ends are cut lines
        angle, height = np.concatenate(angles), np.concatenate(heights) / self.chord
        spacing = np.linalg.norm(np.diff(p, axis=1), axis=-1)
        growth = np.maximum(spacing[:, 1:] / spacing[:, :-1], spacing[:, :-1] / spacing[:, 1:]) - 1
        periodic = [c for c in self.multiblock.connections if c.translation is not None]
        return {
            "topology": self.topology, "method": self.method,
            "points": [list(b.index_shape) for b in self.multiblock.blocks],
            "seconds": self.seconds, "chord": self.chord, "pitch_chords": self.pitch / self.chord,
            "stagger_deg": self.stagger, "inlet_angle_deg": self.inlet_angle, "outlet_angle_deg": self.outlet_angle,
            # Any non-positive corner Jacobian: a dart-shaped cell is as unusable as a folded one.
            "folded_cells": int(sum(np.count_nonzero(folded_mask(q.fields)) for q in qualities)),
            "min_cell_area": float(min(np.min(q.fields["jacobian"]) for q in qualities)),
            "max_skew_deg": float(np.nanmax(skew)), "median_skew_deg": float(np.nanmedian(skew)),
            "max_normal_growth": float(growth.max()), "median_normal_growth": float(np.median(growth.max(axis=1))),
            "max_tangential_growth": max_growth_along_i(self.multiblock.blocks),
            "wall_orthogonality_max_deviation_deg": float(angle.max()),
            "wall_orthogonality_max_deviation_deg_orthogonal_part":
                float(np.concatenate(hermite).max()) if hermite else None,
            "orthogonal_part_i": list(self.orthogonal_range) if self.orthogonal_range else None,
            "orthogonal_part_i_by_wall": [list(r) for r in self.orthogonal_ranges] or None,
            "first_cell_requested": self.first_cell,
            "first_cell_min": float(height.min()), "first_cell_max": float(height.max()),
            "periodic_max_mismatch": max((self.multiblock.mismatch(c) for c in periodic), default=0.0),
            **base_figures(self.multiblock, self.chord),  # C and H types behind a blunt TE
            "periodic_shift": list(self.shift),
            "converged": self.elliptic["converged"] if self.elliptic else None,
            "elliptic_residual": self.elliptic["residual"] if self.elliptic else None,
            "elliptic_iterations": self.elliptic["iterations"] if self.elliptic else None,
            # The residual that round-off leaves at these first cells (elliptic.residual_floor).
            "elliptic_residual_floor": self.elliptic.get("residual_floor") if self.elliptic else None,
            **{f"max_skew_deg_{name}": float(np.nanmax(qualities[b].fields["max_angle_deviation_deg"][i0:i1 + 1]))
               for name, (b, (i0, i1)) in zip(("inflow", "outflow"), self.extensions)},
            "notes": list(self.notes),
        }


def _angle(value, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number of degrees, got {value!r}") from None
    if not math.isfinite(v) or abs(v) >= 90:
        raise InputError(f"{name} {value!r} deg is out of range: angles are measured from the axial direction "
                         "and must lie strictly between -90 and 90 deg")
    if abs(v) > MAX_ANGLE:
        raise InputError(f"{name} {v:g} deg is too close to 90 deg: the passage would be a sliver "
                         f"(at most {MAX_ANGLE:g} deg)")
    return v


def cascade_angles(stagger=None, inlet_angle=None, outlet_angle=None) -> tuple[float, float, float]:
    """(stagger, inlet angle, outlet angle) in degrees from what is given: a stagger alone (the
    extensions follow it), inlet and outlet angles (stagger = their mean), or all three."""
    if stagger is None and (inlet_angle is None or outlet_angle is None):
        raise InputError("give a stagger angle, or both inlet and outlet flow angles (degrees)")
    if (inlet_angle is None) != (outlet_angle is None):
        raise InputError("give both inlet and outlet flow angles, or neither")
    beta1 = None if inlet_angle is None else _angle(inlet_angle, "inlet angle")
    beta2 = None if outlet_angle is None else _angle(outlet_angle, "outlet angle")
    gamma = 0.5 * (beta1 + beta2) if stagger is None else _angle(stagger, "stagger")
    return gamma, gamma if beta1 is None else beta1, gamma if beta2 is None else beta2


DEFAULT_BLOCK_THICKNESS = 0.1  # chords: the O or C block around the blade
THINNER_C_BLOCKS = (0.05, 0.025)  # chords: tried in turn when the default C block folds on the outlet plane


def cascade_grid(blade, pitch: float, *, chord: float = 1.0, stagger: float | None = None,
                 inlet_angle: float | None = None, outlet_angle: float | None = None, topology: str = "H",
                 ni: int = 161, nj: int = 49, first_cell: float = 1e-3, upstream: float = 1.0,
                 downstream: float = 1.5, blade_points: int | None = None, le_spacing: float | None = None,
                 te_spacing: float | None = None, orthogonal: bool = True, nose: float = 0.1,
                 o_thickness: float | None = None, o_layers: int | None = None, periodic_shift="auto",
                 method: str = "algebraic", tolerance: float = 1e-8, max_iterations: int = 300,
                 progress=None) -> CascadeGrid:
    """A grid of ni x nj points through one passage of a linear cascade of ``blade`` sections.

    blade: an Airfoil, a NACA designation ("0012", "NACA 6412", sharp TE) or an airfoil coordinate
        file. A blunt trailing edge: the O block closes around it, its base points about
        te_spacing apart (odd count, at least 3); C- and H-type passages continue a line from each
        TE point to the outlet with a base block between them, its base a wall: first_cell along
        the lines off it and across it from both corners (see blunt_edge.py).
    pitch: blade spacing in chords (y-distance from one blade to the next).
    chord: the blade's chord in grid units; every other length is in chords.
    stagger / inlet_angle / outlet_angle: degrees from the axial direction x (see the module
        documentation): a stagger, both flow angles (stagger = their mean), or all three.
    ni: points from inlet to outlet; blade_points of them (default ni // 2) on blade 0's suction
        side, the j = 0 wall (and on each side of an O or C block's blade), the rest upstream and
        downstream in proportion to their lengths. With a periodic shift (m1, m2) the H passage's
        pressure side (blade 1, the j = nj - 1 wall) has blade_points + m2 - m1 points.
    nj: points across the passage, from blade 0's suction side to blade 1's pressure side.
    first_cell: wall distance of the first grid line off the blade surfaces (chords). The H topology
        fits at most 0.4 pitch cos(stagger) / (nj - 1), 0.4 of the uniform spacing across the
        passage (InputError beyond). Below it Hermite blending gives it (see ``orthogonal``); where
        that folds (a note says so) linear TFI gives it only roughly: 0.7-1.2 times in trials up to
        the bound, 1.6-2.1 times at stagger 60.
    upstream / downstream: axial length of the inflow and outflow extensions (chords).
    le_spacing / te_spacing: surface spacing at the leading and trailing edges (chords; defaults
        suit blade_points; around a blunt TE the O-type default is at most the base's thickness,
        the C- and H-type one first_cell), also the first spacing of the extensions.
    orthogonal: Hermite blending at the blade surfaces, except within ``nose`` chords (arc length)
        of the leading and trailing edges: grid lines leave the walls orthogonally with the exact
        first cell there; False gives linear TFI everywhere (first cell from the inlet clustering).
        Each wall's part starts at its own nose (shifted, the two walls' noses are at different
        i; report()["orthogonal_part_i_by_wall"]); where that folds, both walls have the part
        clear of both noses (report()["orthogonal_part_i"], with a note).
    topology: "H" (one block, the blades' surfaces on its j = 0 and j = nj - 1 lines; a base block
        behind a blunt TE), "C" (a C block around the blade and its wake, see ``_c_type``) or "O" (an
        O block of ``o_layers`` points (default nj // 2) and ``o_thickness`` chords around the blade,
        marched by the hyperbolic solver with the first cell at the wall, inside an H block of ni x nj
        points built as the H-grid around the O block's outer line; see ``_o_type``).
    o_thickness: the O or C block's thickness (chords). Default (None) 0.1; a C block whose ends,
        held on the outlet plane, fold at 0.1 chords (its folded cells all in the end columns: a
        steep outlet, NACA 6412 at stagger +-40-60) is built 0.05 chords thick instead, with a note;
        a fold elsewhere is raised. An explicit value is used as given.
    periodic_shift: how the periodic points are paired (see periodic_shift.py). "auto" (default):
        point i of the lower periodic line with point i + m of the upper one, m per extension from
        the flow angle, pitch and spacing, so that the lines across the extensions run nearly
        normal to the flow (the inlet and outlet become saw-toothed: the points of one line past
        the other's end are inflow / outflow); the shifted grid is kept only if its worst passage
        cell is no worse than the axial grid's, else the axial one. "none": i <-> i (axial inlet and
        outlet, cells skewed by the flow angle). An integer m for both extensions, or a pair (m1, m2)
        for the upstream and downstream ones (O and C types: m2 - m1 even; each |m| at most its
        extension's points - 2, InputError naming the limit); an explicit shift whose worst passage
        cell is worse than the axial grid's (or beyond 80 deg) gets a note. Every block of the
        result, "auto" or not, has positive Jacobians at every cell corner.
    method: "algebraic" (default) or "elliptic" (H topology only, InputError otherwise): the passage
        block solved by the elliptic equations from the algebraic grid, its kinks smoothed, with
        wall control on both blades: lines orthogonal to the walls with ``first_cell`` everywhere
        but at the blade edges (corners); periodic lines held; a blunt TE's base block stays
        algebraic (see elliptic_passage.py). ``tolerance`` (relative residual) and
        ``max_iterations`` apply to it; report()["converged"] says whether it converged (None for
        algebraic).
    Raises InputError for impossible input (naming it) and MeshingError if the grid would fold.
    """
    topology = str(topology).upper()
    if topology not in TOPOLOGIES:
        raise InputError(f"cascade topology must be one of {', '.join(TOPOLOGIES)}, got '{topology}'")
    check_method(method, topology)
    tolerance = positive_number(tolerance, "tolerance")
    max_iterations = integer_at_least(max_iterations, "max_iterations", 1)
    grid = _algebraic_cascade(blade, pitch, chord=chord, stagger=stagger, inlet_angle=inlet_angle,
                              outlet_angle=outlet_angle, topology=topology, ni=ni, nj=nj, first_cell=first_cell,
                              upstream=upstream, downstream=downstream, blade_points=blade_points,
                              le_spacing=le_spacing, te_spacing=te_spacing, orthogonal=orthogonal, nose=nose,
                              o_thickness=o_thickness, o_layers=o_layers, periodic_shift=periodic_shift,
                              progress=progress)
    if method == "algebraic":
        return grid
    start = time.perf_counter()
    smoothed = smooth_passage(grid, tolerance, max_iterations, progress)
    return dataclasses.replace(smoothed, seconds=grid.seconds + time.perf_counter() - start)


def _algebraic_cascade(blade, pitch, *, chord, stagger, inlet_angle, outlet_angle, topology, ni, nj, first_cell,
                       upstream, downstream, blade_points, le_spacing, te_spacing, orthogonal, nose, o_thickness,
                       o_layers, periodic_shift, progress) -> CascadeGrid:
    """cascade_grid's algebraic grid (the arguments as there, topology checked)."""
    chord = positive_number(chord, "chord")
    pitch = positive_number(pitch, "pitch")
    first_cell = positive_number(first_cell, "first_cell")
    upstream = positive_number(upstream, "upstream")
    downstream = positive_number(downstream, "downstream")
    gamma, beta1, beta2 = cascade_angles(stagger, inlet_angle, outlet_angle)
    shift = resolve_shift(periodic_shift)
    ni = integer_at_least(ni, "ni", 21)
    nj = integer_at_least(nj, "nj", 5)
    n_blade = integer_at_least(ni // 2 if blade_points is None else blade_points, "blade_points", 9)
    n_rest = ni - n_blade + 2  # upstream and downstream points, the LE and TE counted on both sides
    if n_rest < 10:
        raise InputError(f"ni = {ni} leaves {n_rest - 2} points for the inflow and outflow extensions after "
                         f"{n_blade} on the blade: use ni >= {n_blade + 8} or fewer blade_points")
    check_first_cell_resolved(first_cell, upstream + downstream + 1.0 + pitch,
                              "the passage reaches ~upstream + downstream + 1 + pitch")
    foil = blade_section(blade)
    notes: list[str] = list(foil.notes)
    prepare_progress(progress)
    start = time.perf_counter()  # the grid's work only: no imports below it

    # The section with the same number of points on both surfaces (odd total: the LE in the middle).
    le_ds = le_spacing or 0.4 / n_blade
    te_ds = te_spacing or 0.8 / n_blade
    if topology == "O" and not foil.sharp_te and not te_spacing:
        # The O block's lines turn around the base's two corners: a surface spacing much larger than
        # the base's there folds the first hyperbolic layer (NACA x4xx, first cells 1e-4-6e-3, 40-120
        # blade points: every case folded somewhere above 1.2 times the base thickness, none at 1).
        te_ds = min(te_ds, foil.te_gap / foil.chord)
    # Behind a blunt TE (C and H types) the base block's base is a wall: its lines leave it with
    # the first cell, and the surface meets them there with the same spacing (see meshloom.airfoil.base_block).
    base_walled = topology != "O" and not foil.sharp_te
    if base_walled and not te_spacing:
        te_ds = first_cell
    n_base = None if foil.sharp_te else 2 if base_walled else base_point_count(foil.te_gap / foil.chord, te_ds)
    section = foil
    foil = redistribute(foil, 2 * n_blade - 1, le_ds, te_ds, n_base)
    placed = place_section(foil.points, foil.leading_edge, foil.trailing_edge, chord, gamma)
    # A blunt TE's base, from the lower TE point (placed[-1]) to the upper one (placed[0]).
    base = None if foil.sharp_te else place_section(foil.base, foil.leading_edge, foil.trailing_edge, chord, gamma)
    if base_walled:
        base = clustered_base(base[0], base[-1], first_cell * chord)
    s = pitch * chord
    upper = placed[:n_blade][::-1]  # LE -> TE
    lower = placed[n_blade - 1:]    # LE -> TE
    check_blades_apart(placed, base, s, chord, pitch, gamma)
    if topology == "H":
        # The lines across the passage start at the walls with at most 0.4 of their uniform spacing
        # (the inlet and outlet clustering, _passage_block). Beyond that Hermite blending folds and
        # linear TFI misses the request: 0012, pitch 0.9, 2 chords asked gave 0.0044-0.0065.
        fits = 0.4 * s * math.cos(math.radians(gamma)) / (nj - 1) / chord
        if first_cell > fits:
            raise InputError(f"first cell {first_cell:g} chords does not fit the passage: it is "
                             f"{pitch * math.cos(math.radians(gamma)):.4g} chords across (pitch x cos stagger) and "
                             f"nj = {nj} points across it fit a first cell of at most {fits:.4g} chords (0.4 of "
                             "their uniform spacing): use a smaller first_cell, fewer points across (nj), or "
                             "topology 'O' or 'C' (the first cell in a block around the blade)")

    if topology == "C":
        def c_type(thickness, trial_notes):
            return _c_type(placed, s, chord, gamma, beta1, beta2, n_blade, n_rest, upstream, downstream, nj,
                           first_cell, thickness, o_layers, le_ds * chord, te_ds * chord, nose, orthogonal, progress,
                           trial_notes, start, base, shift)
        if o_thickness is not None:
            try:
                return c_type(o_thickness, notes)
            except _OutletPlaneFold as folded:  # no retry for a thickness the user chose: a plain MeshingError
                raise MeshingError(str(folded)) from None
        try:
            return c_type(DEFAULT_BLOCK_THICKNESS, list(notes))
        except _OutletPlaneFold as folded:
            where = str(folded).split(';')[0]
        # Thinner blocks while the folds stay on the outlet plane (NACA 23012, pitch 0.6, stagger -60:
        # 0.05 chords still folds there, 0.025 builds).
        for thin in THINNER_C_BLOCKS:
            try:
                return c_type(thin, notes + [f"the default {DEFAULT_BLOCK_THICKNESS:g}-chord C block folds where its "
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
    if topology == "O":
        return _o_type(placed, upper, lower, s, chord, gamma, beta1, beta2, n_rest, upstream, downstream, nj,
                       first_cell, DEFAULT_BLOCK_THICKNESS if o_thickness is None else o_thickness, o_layers, nose,
                       orthogonal, progress, notes, start, pitch, base, shift)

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
        passage = _passage_block(upper, walls[0], s, chord, gamma, beta1, beta2, n_rest, upstream, downstream,
                                 le_ds * chord, te_ds * chord, nj, first_cell * chord, nose, orthogonal, progress,
                                 trial_notes, shift=shift)
        if base is not None:  # the base block's lines depend on the shift: a candidate that folds it is rejected
            checked_base_block(base, passage.down_lines[1], passage.down_lines[0])
        return passage, walls[1]

    if shift == "auto":
        m1, m2 = _auto_shifts(upper[0], upper[-1], s, chord, beta1, beta2, n_rest, upstream, downstream,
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
    seconds = time.perf_counter() - start
    walls = [("jmin", (i_le, i_te)), ("jmax", (p.j_le, p.j_te))]
    return CascadeGrid(multi, placed, chord, s, gamma, beta1, beta2, topology, first_cell, walls,
                       _both(p.hermite) if p.orthogonal else None, seconds, notes, base, shift,
                       _extension_rows(0, p, ni), p.hermite)


def _auto_shifts(le, te, s, chord, beta1, beta2, n_rest, upstream, downstream, le_ds, te_ds, n_blade,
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


def _extension_rows(block: int, p: _Passage, ni: int) -> tuple:
    """Cell rows of the passage block in the inflow and outflow extensions (both walls periodic)."""
    return (block, (0, min(p.i_le, p.j_le) - 1)), (block, (max(p.i_te, p.j_te), ni - 2))


@dataclass
class _Passage:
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


def _passage_block(upper, lower, s, chord, gamma, beta1, beta2, n_rest, upstream, downstream, le_ds, te_ds, nj,
                   wall_spacing, nose, orthogonal, progress, notes, to_outlet: bool = False,
                   shift: tuple[int, int] = (0, 0)) -> _Passage:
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
    return _Passage(points, i_le, i_te, j_le, j_te, hermite or (), orthogonal, down_lines)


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


def _block_layers(layers: int | None, nj: int, first_cell: float, thickness: float, kind: str,
                  notes: list[str]) -> int:
    """Points across the O or C block: ``layers`` (o_layers) as given, by default nj // 2 (at least 9)
    or, where those do not fit a first cell that large in the block (NACA 2412, first cell 5e-3,
    nj 49: 24 points need 0.115 chords of 0.1), the points that take 3/4 of the uniform count."""
    n = integer_at_least(max(nj // 2, 9) if layers is None else layers, "o_layers", 5)
    if layers is None and first_cell * (n - 1) >= thickness:
        fit = math.floor(0.75 * thickness / first_cell + 1e-9)
        if fit >= 5:
            notes.append(f"the {kind} block has {fit} points across, not the default {n}: from a first cell of "
                         f"{first_cell:g} chords those do not fit in {thickness:g} chords")
            return fit
    if first_cell * (n - 1) >= thickness:
        change = "fewer o_layers" if layers is not None else "a smaller first_cell"
        raise InputError(f"first cell {first_cell:g} chords cannot grow over {n} {kind}-block points to "
                         f"o_thickness {thickness:g} chords: use a thicker {kind} block or {change}")
    return n


def _o_type(placed, upper, lower, s, chord, gamma, beta1, beta2, n_rest, upstream, downstream, nj, first_cell,
            o_thickness, o_layers, nose, orthogonal, progress, notes, start, pitch, base=None,
            shift=(0, 0)) -> CascadeGrid:
    """O-type passage grid: an O block around blade 0 (clockwise from its trailing edge, marched
    by the hyperbolic solver from the first cell to ``o_thickness`` chords) and the H block of the
    passage built around the O block's outer line instead of the blade, which has no corners: the
    outer line's upper half is part of the H block's j = 0 line, its lower half + one pitch part of
    the j = nj - 1 line, both point for point (the second a periodic connection, one pitch apart).
    The H block's lines leave the outer line orthogonally with the O block's outer spacing.
    Around a blunt trailing edge the loop takes in the base (``base``, lower TE -> upper TE) and
    starts at its middle point, where the outer line's two halves then meet (see blunt_o_loop)."""
    from ..structured.hyperbolic import hyperbolic, layer_distances  # loaded already; tests patch it here

    o_thickness = positive_number(o_thickness, "o_thickness")
    n_o = _block_layers(o_layers, nj, first_cell, o_thickness, "O", notes)
    # Clockwise from the TE (or the base's middle): lower surface, LE at n - 1, upper surface.
    loop = placed[::-1][:-1] if base is None else blunt_o_loop(placed, base)
    n = (len(loop) + 2) // 2
    n_rest -= n - len(upper)  # the outer line's base part takes points from the extensions: ni in all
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
        half = _half_difference(shift, m2 - m1, n, "an O block")
        # The outer line is split at the TE and opposite the LE, the front split moved by (m2 - m1) / 2
        # points so that its lower half, the upper wall, has m2 - m1 more points than its upper half.
        # (Moving the rear split instead, off the TE, folded the tail in every case tried.)
        split = n - 1 + half
        o_upper, o_lower = outer[split:2 * n - 1], outer[:split + 1][::-1]  # front -> rear
        # The extensions get the points the lower wall took from the upper: ni in all.
        return _passage_block(o_upper, o_lower, s, chord, gamma, beta1, beta2, n_rest + (m2 - m1) // 2, upstream,
                              downstream, ds(o_upper[1], o_upper[0]), ds(o_upper[-1], o_upper[-2]), nj, spacing,
                              nose, orthogonal, progress, trial_notes, shift=shift), split

    if shift == "auto":  # from the spacings of the unshifted halves; the split moves by a few points only
        m1, m2 = _auto_shifts(outer[n - 1], outer[0], s, chord, beta1, beta2, n_rest, upstream, downstream,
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
    _inner_block_note(notes, "O")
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
    return CascadeGrid(multi, placed, chord, s, gamma, beta1, beta2, "O", first_cell, walls,
                       None, time.perf_counter() - start, notes, base, shift, _extension_rows(1, p, ni))


def _c_type(placed, s, chord, gamma, beta1, beta2, n, n_rest, upstream, downstream, nj, first_cell, thickness,
            layers, le_ds, te_ds, nose, orthogonal, progress, notes, start, base=None, shift=(0, 0)) -> CascadeGrid:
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
    n_c = _block_layers(layers, nj, first_cell, thickness, "C", notes)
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
        half = _half_difference(shift, m1 - m2, n, "a C block")
        # The H block's walls: the outer line split opposite the LE, moved by (m1 - m2) / 2 points so
        # that the upper branch has m1 - m2 more points, each branch cut short by the downstream shift
        # (the outer line's last points past the H block's oblique outlet are outflow).
        split = i_le - half
        c_upper, c_lower = outer[split:total - max(0, -m2)], outer[max(0, m2):split + 1][::-1]  # front -> outlet
        # The upstream extension gives up what the upper branch gains: ni in all.
        return _passage_block(c_upper, c_lower, s, chord, gamma, beta1, beta2,
                              n_up - (len(c_upper) - (total - i_le)), upstream, downstream,
                              ds(c_upper[1], c_upper[0]), te_ds, nj, distances[-1] - distances[-2], nose,
                              orthogonal, progress, trial_notes, to_outlet=True, shift=(m1, 0)), split

    if shift == "auto":  # downstream from the upper wake's outer line (its partner: the lower one's, a pitch up)
        m1, m2 = _auto_shifts(outer[i_le], None, s, chord, beta1, beta2, n_up, upstream, downstream,
                              ds(outer[i_le + 1], outer[i_le]), te_ds, n, to_outlet=True,
                              down_line=outer[total - n_wake:])
        m2 += (m1 - m2) % 2  # the branches differ by an even count
        shift, (p, split) = least_skew(build, shift_candidates(m1, m2, parity=True), notes)
    else:
        p, split = explicit_shift(build, shift, notes)
    m1, m2 = shift
    points, h_le, h_end, orthogonal = p.points, p.i_le, len(p.points) - 1, p.orthogonal
    (up_a, up_b), _, teeth = shifted_pairs(h_le, h_end, h_end, m1, 0)
    _inner_block_note(notes, "C")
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
    return CascadeGrid(multi, placed, chord, s, gamma, beta1, beta2, "C", first_cell, [("jmin", wall)], None,
                       time.perf_counter() - start, notes, base, shift, extensions)


def _half_difference(shift, difference: int, n: int, block: str) -> int:
    """Half the offsets' difference: the points by which the inner block's outer line moves its front
    split. InputError unless the difference is even and leaves points on both halves."""
    if difference % 2:
        raise InputError(f"periodic shift {shift}: around {block} the two offsets must differ by an even "
                         f"number of points (they differ by {difference})")
    if abs(difference) // 2 > n - 9:
        raise InputError(f"periodic shift {shift}: around {block} the two offsets may differ by at most "
                         f"{2 * (n - 9)} points here (they differ by {difference})")
    return difference // 2


def _inner_block_note(notes: list[str], kind: str) -> None:
    """The passage block's fallback note, reworded: around an O or C block it is not at the wall."""
    fallback = "Hermite (orthogonal) blending at the blade folded this passage; the grid is linear TFI"
    if fallback in notes:
        notes[notes.index(fallback)] = (f"the passage block around the {kind} block is linear TFI (Hermite blending "
                                        f"there folded); the {kind} block holds the wall spacing and orthogonality")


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


class _OutletPlaneFold(MeshingError):
    """A C block whose folded cells are all in its two end columns, on the outlet plane."""
