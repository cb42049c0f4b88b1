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

H-type (h_passage.py, lecture 3.1, two periodic cuts): one block between blade 0 and blade 1 =
blade 0 + (0, pitch), its j = 0 line along blade 0's suction side and the lower periodic line,
its j = nj - 1 line along blade 1's pressure side and the same periodic line one pitch up.

O-type (o_passage.py): an O block around the blade, marched by the hyperbolic solver a short
distance from the wall, inside an H block built as above around the O block's outer line.
C-type (c_passage.py): a C block around the blade and its wake (from the trailing edge along the
outlet angle to the outlet; the wake cut is a connection of the block with itself) inside an H
block from the inlet to the outlet. The inner block's outer line is shared point for point with
the H block (inner_block.py).

The blade: blade_section.py (what the user gives, and the check that neighbouring blades do not
overlap); this module validates the input, places the blade, dispatches to the topology and
makes the CascadeGrid of the blocks it returns.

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
from .._core import InputError
from ..airfoil.base_block import clustered_base
from ..airfoil.section import place_section, redistribute
from ..airfoil.wall_spacing import check_first_cell_resolved
from ..progress import prepare as prepare_progress
from ..structured.folds import folded_mask
from ..structured.grid import StructuredGrid
from ..structured.multiblock import MultiBlockGrid
from ..structured.quality import grid_quality, max_growth_along_i
from .blade_section import blade_section, check_blades_apart
from .blunt_edge import base_figures, base_point_count
from .c_passage import c_type
from .elliptic_passage import check_method, smooth_passage
from .h_passage import h_type
from .o_passage import o_type
from .periodic_shift import resolve_shift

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
        behind a blunt TE), "C" (a C block around the blade and its wake, see c_passage.py) or "O" (an
        O block of ``o_layers`` points (default nj // 2) and ``o_thickness`` chords around the blade,
        marched by the hyperbolic solver with the first cell at the wall, inside an H block of ni x nj
        points built as the H-grid around the O block's outer line; see o_passage.py).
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
    check_blades_apart(placed, base, s, chord, pitch, gamma)
    if topology == "H":
        # The lines across the passage start at the walls with at most 0.4 of their uniform spacing
        # (the inlet and outlet clustering, h_passage.passage_block). Beyond that Hermite blending
        # folds and linear TFI misses the request: 0012, pitch 0.9, 2 chords asked gave 0.0044-0.0065.
        fits = 0.4 * s * math.cos(math.radians(gamma)) / (nj - 1) / chord
        if first_cell > fits:
            raise InputError(f"first cell {first_cell:g} chords does not fit the passage: it is "
                             f"{pitch * math.cos(math.radians(gamma)):.4g} chords across (pitch x cos stagger) and "
                             f"nj = {nj} points across it fit a first cell of at most {fits:.4g} chords (0.4 of "
                             "their uniform spacing): use a smaller first_cell, fewer points across (nj), or "
                             "topology 'O' or 'C' (the first cell in a block around the blade)")

    # The topology's blocks (h_passage.py, o_passage.py, c_passage.py), made a CascadeGrid here.
    if topology == "H":
        built = h_type(placed, section, s, chord, gamma, beta1, beta2, n_blade, n_rest, upstream, downstream, nj,
                       first_cell, le_ds, te_ds, n_base, nose, orthogonal, progress, notes, base, shift)
    elif topology == "O":
        built = o_type(placed, s, chord, gamma, beta1, beta2, n_blade, n_rest, upstream, downstream, nj, first_cell,
                       o_thickness, o_layers, nose, orthogonal, progress, notes, base, shift)
    else:
        built = c_type(placed, s, chord, gamma, beta1, beta2, n_blade, n_rest, upstream, downstream, nj, first_cell,
                       o_thickness, o_layers, le_ds, te_ds, nose, orthogonal, progress, notes, base, shift)
    return CascadeGrid(built.multiblock, built.blade, chord, s, gamma, beta1, beta2, topology, first_cell,
                       built.walls, built.orthogonal_range, time.perf_counter() - start, built.notes, base,
                       built.shift, built.extensions, built.orthogonal_ranges)


