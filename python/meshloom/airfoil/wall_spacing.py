"""Wall spacing of airfoil and cascade grids: the first cell's height from a target y+ and a
flat-plate skin-friction correlation, the fewest wall-normal points whose layers grow by at most a
ratio, and the smallest first cell that double precision resolves in a grid of a given extent.
Lengths are in chords."""
from __future__ import annotations

import math

import numpy as np

from .._arrays import positive_number
from .._core import InputError

__all__ = ["first_cell_height", "points_for_growth", "check_first_cell_resolved", "FIRST_CELL_RESOLUTION"]


# Flat-plate skin friction at Reynolds number Re (turbulent, local coefficient at x = length).
_CORRELATIONS = {
    # Schlichting: Cf = (2 log10 Re - 0.65)^-2.3, for Re < 1e9.
    "schlichting": lambda re: (2.0 * math.log10(re) - 0.65) ** -2.3,
    # White (Fluid Mechanics): Cf = 0.026 Re^(-1/7).
    "white": lambda re: 0.026 * re ** (-1.0 / 7.0),
}


def first_cell_height(y_plus: float, reynolds: float, chord: float = 1.0, correlation: str = "schlichting") -> float:
    """Wall distance of the first grid point for a target ``y_plus`` at chord Reynolds number
    ``reynolds``, in the units of ``chord`` (chords by default).

    From a turbulent flat-plate estimate: the skin-friction coefficient Cf of the chosen
    ``correlation`` ("schlichting": Cf = (2 log10 Re - 0.65)^-2.3, or "white": Cf = 0.026 Re^-1/7)
    at Re, the friction velocity u_tau = U sqrt(Cf / 2), and y = y+ nu / u_tau with nu = U c / Re,
    i.e. y = y+ c / (Re sqrt(Cf / 2)). Cf taken at x = c is the smallest on the plate, so the
    estimate errs toward larger cells (y+ a little above the target upstream).
    """
    y_plus = positive_number(y_plus, "y_plus")
    reynolds = positive_number(reynolds, "reynolds")
    chord = positive_number(chord, "chord")
    if correlation not in _CORRELATIONS:
        raise InputError(f"unknown skin-friction correlation {correlation!r} (known: {', '.join(_CORRELATIONS)})")
    if correlation == "schlichting" and 2.0 * math.log10(reynolds) - 0.65 <= 0:
        raise InputError(f"Schlichting's correlation needs Re > 10^0.325, got {reynolds:g}")
    cf = _CORRELATIONS[correlation](reynolds)
    return y_plus * chord / (reynolds * math.sqrt(0.5 * cf))


# The smallest first cell, as a fraction of the grid's extent (the size of its coordinates):
# positions round at ~2.2e-16 of that, i.e. at ~2.2e-5 of a first cell at this bound. Measured on
# NACA 0012 (350 x 100, farfield 15, coordinates to ~16 chords): C and O grids held the first cell
# within 1e-4 % at 1e-11 chords (6e-13 of the extent) and missed it by 0.5 % at 1e-15, 3.6 % at
# 1e-16 (the O-grid folded there); elliptic C and O solves converged at 1e-11 chords only to a
# tolerance of 7e-4 (their round-off floor is ~2.2e-16 x extent / first cell). The cascade H
# passage was within 0.05 % at 1e-12 chords, 12 % off at 1e-14, folded at 1e-16.
FIRST_CELL_RESOLUTION = 1e-11


def check_first_cell_resolved(first_cell: float, extent: float, where: str) -> None:
    """InputError unless ``first_cell`` (chords) is at least FIRST_CELL_RESOLUTION times
    ``extent``, the size of the grid's coordinates in chords (``where`` says how it is reckoned)."""
    smallest = FIRST_CELL_RESOLUTION * extent
    if first_cell < smallest:
        eps = float(np.finfo(float).eps)
        raise InputError(f"first cell {first_cell:g} chords is below what double precision resolves in this grid: "
                         f"{where} ({extent:.3g} chords), where positions round at ~{eps * extent:.2g} chords; a first "
                         f"cell must be at least {FIRST_CELL_RESOLUTION:g} of that extent, {smallest:.2g} chords "
                         f"(rounding then stays below {eps / FIRST_CELL_RESOLUTION:.1g} of it)")


def points_for_growth(first_cell: float, distance: float, max_growth: float) -> int:
    """The fewest points from a wall to ``distance`` whose geometric layers from ``first_cell``
    (layer_distances) grow by at most the ratio ``max_growth`` (> 1) from one layer to the next."""
    if not (math.isfinite(max_growth) and max_growth > 1):
        raise InputError(f"max_growth is a ratio of consecutive spacings and must be > 1, got {max_growth!r}")
    if not (0 < first_cell < distance):
        raise InputError(f"the first cell ({first_cell:g}) must be positive and below the farfield distance "
                         f"({distance:g})")
    steps = math.ceil(math.log1p(distance * (max_growth - 1) / first_cell) / math.log(max_growth) - 1e-9)
    return max(steps, 2) + 1
