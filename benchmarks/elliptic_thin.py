"""Elliptic grids around thin sharp sections (issue 3): O-grids of NACA 0004-0012 and the C-grid of
NACA 0006, 350 x 100, first cell 1.04e-5 chord, farfield 15 chords, measured side by side with the
anchor the issue names (the NACA 0012 C-grid: 33 outer iterations, 0 folds). Method: each row is
one `elliptic()` call on the hyperbolic start grid (built before the clock starts), as
`airfoil_grid(..., method="elliptic")` runs it, timed once on a shared machine, so times are noisy;
iterations, residual, folds, wall orthogonality and first-cell error are exact. A row that folds
reports the cell and iteration."""
from __future__ import annotations

import time

from meshloom import MeshingError
from meshloom.structured import elliptic, grid_quality, naca
from meshloom.structured.airfoil_grids import airfoil_grid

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
        r = elliptic(start.grid, first_cell=FIRST_CELL, **kw)
    except MeshingError as error:
        return f"| {label} | failed: {error} | | | | | | |"
    seconds = time.perf_counter() - clock
    folded = int(grid_quality(r.grid).folded)
    return (f"| {label} | {seconds:.2f} | {r.iterations} | {r.residual:.1e} | {r.converged} | {folded} | "
            f"{r.wall_angle_max_deg:.1e} | {100 * r.first_cell_max_error:.1e} |")


def run() -> list[str]:
    lines = ["| section, 350 x 100, elliptic | seconds | outer iterations | residual | converged to 1e-8 | folded | "
             "wall orthogonality [deg] (goal <= 0.5) | first-cell error [%] (goal <= 1) |",
             "|---|---:|---:|---:|---|---:|---:|---:|"]
    return lines + [_row(code, topology) for code, topology in CASES]


if __name__ == "__main__":
    print("\n".join(run()))
