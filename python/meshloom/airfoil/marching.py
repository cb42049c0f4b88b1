"""The march from an airfoil's wall curve to the farfield, for C- and O-grids: hyperbolic
marching, or successive layers (lecture 3.3) continued by hyperbolic marching where its layers grow
thicker than the surface spacing (see ``_layers``), and marched again toward a farther distance
where the outer boundary falls short of the farfield (farfield_reach). ``march`` returns a
``Marched``: the grid, the distance its layers were solved to, and, where a correction was kept,
the march to the farfield itself, for a next step (the elliptic method) that fails on the grid
marched farther."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._core import InputError
from ..structured.folds import check_unfolded
from ..structured.grid import StructuredGrid
from ..structured.hyperbolic import hyperbolic, layer_distances
from ..structured.successive_layers import successive_layers
from .farfield_reach import march_to_farfield, nearest_distances
from .section import Airfoil

__all__ = ["Marched", "march", "layer_exponent"]


@dataclass
class Marched:
    """What ``march`` built: the grid and ``marched_to``, the chords to which its layers were solved
    from the first cell (layer_distances): the farfield, or farther where the marching fell short
    of it (farfield_reach). Where a correction was kept, ``uncorrected`` is the grid marched to the
    farfield itself and ``correction_note`` the note that says so (None otherwise)."""

    grid: StructuredGrid
    marched_to: float
    uncorrected: StructuredGrid | None = None
    correction_note: str | None = None


def march(curve: np.ndarray, topology: str, name: str, airfoil: Airfoil, nj: int, first_cell: float,
          farfield: float, layers: bool, dissipation: float, progress, notes: list[str],
          wake_cut: int | None = None) -> Marched:
    """The grid of nj points from ``curve`` (its j = 0 line) whose outer boundary reaches the
    farfield (farfield_reach), first_cell and farfield in chords of ``airfoil``. ``topology`` "C":
    an open curve, its ends marched at constant x; "O": a closed loop that does not repeat its first
    point. ``layers``: successive layers near the wall (``_layers``), else hyperbolic marching with
    ``dissipation``. ``wake_cut``: the points of each wake half of a C curve whose two halves
    coincide (a sharp trailing edge's wake cut), which successive layers move apart
    (``_layers_over_wake_cut``). The notes of the march (the layers', the correction's) are
    appended to ``notes``."""
    chord = airfoil.chord
    closed = topology == "O"
    if closed and layers:
        # Successive layers take the closed loop with its first point repeated (the seam line).
        curve = np.vstack([curve, curve[:1]])

    def to(far: float) -> tuple[StructuredGrid, list[str]]:  # far in chords
        own: list[str] = []  # the layers' notes of this march only
        if layers and wake_cut is not None:
            grid = _layers_over_wake_cut(curve, wake_cut, nj, first_cell * chord, far * chord, progress, name, own)
        elif layers:
            grid = _layers(curve, nj, first_cell * chord, far * chord, closed, progress, name, own)
        else:
            distances = layer_distances(nj, first_cell * chord, far * chord)
            ends = dict(periodic=True) if closed else dict(ends=("constant-x", "constant-x"))
            grid = hyperbolic(curve, distances, dissipation=dissipation, progress=progress, name=name, **ends)
        if far != farfield:  # a correction with a dart is a fold: the march before it is kept
            check_unfolded(grid.points, f"{topology}-grid marched to {far:.3g} chords", "the march before is kept")
        return grid, own

    reach = march_to_farfield(to, farfield,
                              lambda built: nearest_distances(airfoil.points, built[0].points[:, -1]).min() / chord)
    grid, own = reach.grid
    notes.extend(own)
    marched = Marched(grid, reach.aimed)
    if reach.passes:
        notes.append(f"marched to {reach.aimed:.3g} chords so that the outer boundary reaches the farfield at "
                     f"its nearest ({reach.passes} corrective march{'es' if reach.passes > 1 else ''}): the "
                     "marching falls short where its lines fan out")
        marched.uncorrected, marched.correction_note = reach.first[0], notes[-1]
    if reach.stopped:
        notes.append(f"farfield correction stopped: {reach.stopped}")
    return marched


def layer_exponent(first_cell: float, distance: float, layers: int) -> float:
    """The s of eq. 3.3.1 (delta_i = L (1 - exp(s i/N)) / (1 - exp(s))) whose first layer is
    ``first_cell`` high when the last one is ``distance`` away: s > 0 clusters toward the wall."""
    ratio = first_cell / distance
    if not 0 < ratio < 1 / layers:
        raise InputError(f"a first layer of {first_cell:g} in {layers} layers to {distance:g} needs clustering "
                         "toward the wall: the first layer must be thinner than the uniform one")
    first = lambda s: np.expm1(s / layers) / np.expm1(s)  # noqa: E731 (falls from 1/N at s -> 0 to 0)
    lo, hi = 1e-9, 1.0
    while first(hi) > ratio:
        hi *= 2
    for _ in range(200):  # bisection: monotone and cheap, exact to rounding
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if first(mid) > ratio else (lo, mid)
    return 0.5 * (lo + hi)


def _layers(curve: np.ndarray, nj: int, first_cell: float, farfield: float, closed: bool, progress,
            name: str, notes: list[str]) -> StructuredGrid:
    """Successive layers (lecture 3.3) over ``curve`` with the wall spacing and farfield of the
    request: layer distances of eq. 3.3.1 with L = farfield, N = nj - 1 and s from the first cell.

    The lecture's marching is explicit: once a layer is thicker than the curve's edges are long,
    lines at the concave trailing-edge corners cross within a few layers (NACA 0012, 350 x 100,
    first cell 1e-5, farfield 15 folded at layers 47-76 for every epsilon, damping, corner and
    trailing-edge spacing tried). So the layers are marched while they are thinner than half the
    shortest wall edge (the boundary layer, where the cells are what the lecture builds) and the
    hyperbolic solver continues from the last layer through the same distances to the farfield.
    epsilon = 1 (cell areas from the current base curve) keeps the layer heights those of eq. 3.3.1
    around the leading edge, so the distances continue without a jump where the solvers meet."""
    layers = nj - 1
    s = layer_exponent(first_cell, farfield, layers)
    delta = farfield * np.expm1(s * np.arange(layers + 1) / layers) / np.expm1(s)
    shortest = float(np.min(np.linalg.norm(np.diff(curve, axis=0), axis=1)))
    k = int(max(1, min(layers, np.count_nonzero(np.diff(delta) <= 0.5 * shortest))))
    # The first k distances of eq. 3.3.1 are eq. 3.3.1 again, with L = delta_k and s k / N.
    near = successive_layers(curve, float(delta[k]), k, s * k / layers, epsilon=1.0, damping=5, closed=closed,
                             progress=progress, name=name).points
    if k == layers:
        return StructuredGrid(near, name=name, metadata={"layers": k})
    last = near[:-1, -1] if closed else near[:, -1]
    rest = delta[k + 1:] - delta[k]
    if closed:
        outer = hyperbolic(last, rest, periodic=True, progress=progress).points
    else:
        outer = hyperbolic(last, rest, ends=("constant-x", "constant-x"), progress=progress).points
    notes.append(f"successive layers for the first {k} of {layers} layers (to {delta[k]:.3g} from the wall, "
                 "while layers are thinner than half the shortest wall edge), hyperbolic marching beyond")
    return StructuredGrid(np.concatenate([near, outer[:, 1:]], axis=1), name=name, metadata={"layers": k})


def _layers_over_wake_cut(curve: np.ndarray, n_wake: int, nj: int, first: float, far: float, progress,
                          name: str, notes: list[str]) -> StructuredGrid:
    """Successive layers over a C curve whose two wake halves coincide (the wake cut). The lecture's
    marching needs a curve that does not touch itself, so the halves are moved apart by a
    hair (1e-9 of the farfield distance, far below any first cell), marched, and the j = 0 line is
    put back on the cut: the wall line is exact and the cut coincides point for point."""
    gap = 1e-9 * far
    moved = curve.copy()
    moved[:n_wake, 1] -= gap      # the lower wake and the trailing edge as the lower surface's end
    moved[-n_wake:, 1] += gap
    grid = _layers(moved, nj, first, far, False, progress, name, notes)
    points = grid.points.copy()
    points[:, 0] = curve
    return StructuredGrid(points, name=name, metadata=grid.metadata)
