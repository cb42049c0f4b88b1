"""Elliptic grids around thin sharp sections (issue 3): O-grids of NACA 0004-0012 and the C-grid of
NACA 0006, 350 x 100, first cell 1.04e-5 chord, farfield 15 chords, measured side by side with the
anchor the issue names (the NACA 0012 C-grid: 33 outer iterations, 0 folds). Method: each row is
one `elliptic()` call on the hyperbolic start grid (built before the clock starts), as
`airfoil_grid(..., method="elliptic")` runs it, timed once on a shared machine, so times are noisy;
iterations, residual, folds, wall orthogonality and first-cell error are exact. A row that folds
reports the cell and iteration.

Second table: coarse grids of the thinnest sections, every size and first cell, as
`airfoil_grid(..., method="elliptic")` builds them (leading-edge spacing at most 0.6 nose radii, Q not
smoothed along xi) beside the old defaults (the anchor: 0.4 / n, and Q smoothed along xi as P is
along eta), in the same run."""
from __future__ import annotations

import itertools
import re
import time

from meshloom import MeshingError
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.structured import elliptic, grid_quality

FIRST_CELL = 1.04e-5
CASES = [("0012", "C"), ("0012", "O"), ("0010", "O"), ("0008", "O"), ("0006", "O"), ("0006", "C"), ("0005", "O"),
         ("0004", "O")]


def _row(code: str, topology: str) -> str:
    start = airfoil_grid(naca(code), topology, 350, 100, FIRST_CELL, 15.0)
    if topology == "C":
        kw = dict(wake_points=start.cuts[0][0][1] + 1)
    else:  # the branch cut from the sharp trailing edge is held, as airfoil_grid does
        kw = dict(periodic_i=True, periodic_cut=False)
    label = f"NACA {code} {topology}-grid" + (" (anchor)" if (code, topology) == ("0012", "C") else "")
    clock = time.perf_counter()
    try:
        r = elliptic(start.grid, first_cell=FIRST_CELL, smoothing_passes=(5, 0), **kw)
    except MeshingError as error:
        return f"| {label} | failed: {error} | | | | | | |"
    seconds = time.perf_counter() - clock
    folded = int(grid_quality(r.grid).folded)
    return (f"| {label} | {seconds:.2f} | {r.iterations} | {r.residual:.1e} | {r.converged} | {folded} | "
            f"{r.wall_angle_max_deg:.1e} | {100 * r.first_cell_max_error:.1e} |")


def _coarse(code: str, topology: str, ni: int, nj: int, first: float, old_defaults: bool) -> tuple[str, bool]:
    """One elliptic grid as airfoil_grid builds it, or with the old defaults: (cell text, converged unfolded)."""
    if not old_defaults:
        try:
            g = airfoil_grid(naca(code), topology, ni, nj, first, 15.0, method="elliptic")
        except MeshingError as error:
            return "folded at " + str(error).split("cell ")[1].split(":")[0], False
        ok = g.report()["folded_cells"] == 0 and not any("not converged" in note for note in g.notes)
        its = next(note.split()[1] for note in g.notes if re.match(r"elliptic: \d+ iterations", note))
        return f"{its} its, {g.report()['folded_cells']} folded", ok
    n = ni if topology == "O" else ni - 2 * (max(ni // 7, 5) - 1)  # surface points (airfoil_grid's C split)
    start = airfoil_grid(naca(code), topology, ni, nj, first, 15.0, le_spacing=0.4 / n)
    kw = dict(wake_points=start.cuts[0][0][1] + 1) if topology == "C" else dict(periodic_i=True, periodic_cut=False)
    try:
        r = elliptic(start.grid, first_cell=first, smoothing_passes=5, **kw)
    except MeshingError as error:
        return "folded at " + str(error).split("cell ")[1].split(":")[0], False
    folded = int(grid_quality(r.grid).folded)
    return f"{r.iterations} its, {folded} folded", r.converged and folded == 0


def run() -> list[str]:
    lines = ["| section, 350 x 100, elliptic | seconds | outer iterations | residual | converged to 1e-8 | folded | "
             "wall orthogonality [deg] (goal <= 0.5) | first-cell error [%] (goal <= 1) |",
             "|---|---:|---:|---:|---|---:|---:|---:|"]
    lines += [_row(code, topology) for code, topology in CASES]
    lines += ["", "| section, grid | first cell [chords] | defaults (LE spacing <= 0.6 nose radii, Q not smoothed along "
              "xi) | old defaults (anchor: 0.4 / n, Q smoothed along xi) |", "|---|---:|---|---|"]
    count = {True: 0, False: 0}
    cases = list(itertools.product(("0004", "0006"), ("O", "C"), ((120, 40), (200, 60), (350, 100)), (1e-5, 1e-4, 1e-3)))
    for code, topology, (ni, nj), first in cases:
        new, new_ok = _coarse(code, topology, ni, nj, first, False)
        old, old_ok = _coarse(code, topology, ni, nj, first, True)
        count[True] += new_ok
        count[False] += old_ok
        lines.append(f"| NACA {code} {topology} {ni} x {nj} | {first:g} | {new} | {old} |")
    lines.append(f"| converged unfolded | | {count[True]} of {len(cases)} | {count[False]} of {len(cases)} |")
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
