"""Hyperbolic O-grid around a sharp trailing edge (issue 3): NACA 0012 and 4415, 350 x 100 and
176 x 50, first cell 1.04e-5 chord, farfield 15 chords. Each O-grid is measured side by side with
the hyperbolic C-grid of the same section and size (the topology that suits a sharp trailing edge,
and the grid whose growth the O-grid should match), in the same run: time (best of 3, whole call
incl. the surface redistribution), folded cells, max skew (all cells, and off the two cells at the
trailing edge, which are skewed by 90 deg minus half the trailing-edge angle by the topology),
max normal growth over the whole grid and on the four grid lines either side of the trailing
edge, and the first cell off the corner point. The issue's anchor (a widely used open-source
generator's hyperbolic C-grid, NACA 0012 350 x 100: normal growth 0.131) is quoted, not
re-measured: it is not installable here.

Before the trailing edge was treated as a convex corner, the same O-grids had max normal growth
139.3 (0012, 350 x 100), 3.26 (0012, 176 x 50), 2.34 (4415, 350 x 100) and 4.50 (4415, 176 x 50),
all on the trailing-edge line, whose spacing stalled for a few layers and then jumped.
Times on a shared machine are noisy."""
from __future__ import annotations

import numpy as np

from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid

from timing import best_of

FIRST, FAR = 1.04e-5, 15.0


def _te_growth(points: np.ndarray) -> float:
    """Max normal growth on the four i-lines either side of the O-grid's trailing edge."""
    spacing = np.linalg.norm(np.diff(points[np.r_[0:4, -4:0]], axis=1), axis=-1)
    return float((spacing[:, 1:] / spacing[:, :-1] - 1).max())


def run() -> list[str]:
    lines = ["| section, ni x nj | topology | seconds | folded | max skew [deg] | skew off the TE [deg] | "
             "max normal growth | growth on the TE lines | first cell [chords] |",
             "|---|---|---:|---:|---:|---:|---:|---:|---|",
             "| NACA 0012, 350 x 100: anchor (quoted) | hyperbolic C | 0.8-1.3 | - | 13.3 | - | 0.131 | - | - |"]
    for code in ("0012", "4415"):
        for ni, nj in ((350, 100), (176, 50)):
            for topology in ("O", "C"):
                t, g = best_of(lambda: airfoil_grid(naca(code), topology, ni=ni, nj=nj, first_cell=FIRST,
                                                    farfield=FAR))
                r = g.report()
                te = f"{_te_growth(g.grid.points):.3f}" if topology == "O" else "-"
                lines.append(f"| NACA {code}, {ni} x {nj} | {topology} | {t:.3f} | {r['folded_cells']} | "
                             f"{r['max_skew_deg']:.1f} | {r['max_skew_deg_excluding_trailing_edge']:.1f} | "
                             f"{r['max_normal_growth']:.3f} | {te} | {r['first_cell_min']:.4e} - "
                             f"{r['first_cell_max']:.4e} |")
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
