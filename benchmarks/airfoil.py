"""Airfoil-grid benchmark: NACA 0012 C-grid, 350 x 100, first cell 1.04e-5 chord, farfield 15
chords (the case of issue 3), and the cost when ni and nj double (log-log slope against the
number of points). The anchor figures quoted beside ours are those the issue gives for a widely
used open-source generator on this kind of machine; that tool is not installable here, so they
are quoted, not re-measured."""
from __future__ import annotations

import time

import numpy as np

from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.airfoil.wall_spacing import points_for_growth

from timing import best_of

ANCHOR = {"hyperbolic_seconds": (0.8, 1.3), "hyperbolic_max_skew_deg": 13.3, "hyperbolic_max_normal_growth": 0.131,
          "elliptic_seconds": 187.0, "elliptic_max_skew_deg": 31.0}


def run() -> list[str]:
    foil = naca("0012")
    total, result = best_of(lambda: airfoil_grid(foil, "C", ni=350, nj=100, first_cell=1.04e-5, farfield=15.0), repeats=5)
    report = result.report()
    lines = [
        "| NACA 0012 C-grid 350 x 100 | meshloom hyperbolic | anchor (quoted) | goal |",
        "|---|---:|---:|---:|",
        f"| time, whole grid incl. surface redistribution [s] | {total:.4f} | 0.8-1.3 | <= 0.1 |",
        f"| points per second | {350 * 100 / total:,.0f} | ~35,000 | >= 1,000,000 |",
        f"| folded cells | {report['folded_cells']} | - | 0 |",
        f"| max skew [deg] (largest corner-angle deviation from 90) | {report['max_skew_deg']:.2f} | 13.3 | <= 8 |",
        f"| max normal growth | {report['max_normal_growth']:.4f} | 0.131 | <= 0.12 (see note) |",
        f"| median over grid lines of the max normal growth | {report['median_normal_growth']:.4f} | - | - |",
        f"| wall orthogonality, max deviation [deg] | {report['wall_orthogonality_max_deviation_deg']:.2e} | - | <= 0.5 |",
        f"| first cell achieved [chords] | {report['first_cell_min']:.4e} - {report['first_cell_max']:.4e} | - | 1.04e-5 +- 1 % |",
        f"| farfield distance achieved [chords] | {report['farfield_min']:.2f} - {report['farfield_max']:.2f} | - | 15 |",
    ]
    lines += ["", growth_note(1.04e-5, 15.0, 100, 0.12)]
    # Scaling: time against the number of points when ni and nj both double (4x the points each
    # step), with the quality figures of each size.
    sizes = [(176, 50), (350, 100), (700, 200), (1400, 400)]
    times, reports, farfield = [], [], []
    for ni, nj in sizes:
        t, grid = best_of(lambda: airfoil_grid(foil, "C", ni=ni, nj=nj, first_cell=1.04e-5, farfield=15.0), repeats=3)
        times.append(t)
        reports.append(grid.report())
        farfield.append(outer_spacing_ratio(grid.grid.points))
    n = np.array([a * b for a, b in sizes], float)
    slope = np.polyfit(np.log(n), np.log(times), 1)[0]
    lines += ["", "| ni x nj | points | seconds | folded cells | max skew [deg] | max normal growth | far-field / wall "
              "spacing along the layer, min (lines bunching in the outer layers: small) |",
              "|---|---:|---:|---:|---:|---:|---:|"]
    lines += [f"| {a} x {b} | {a * b:,} | {t:.4f} | {r['folded_cells']} | {r['max_skew_deg']:.2f} | "
              f"{r['max_normal_growth']:.4f} | {f:.3f} |" for (a, b), t, r, f in zip(sizes, times, reports, farfield)]
    lines += ["", f"Log-log slope of time against points: {slope:.2f} (1.0 = linear; N log N would show ~1.1 here)."]
    lines += [""] + elliptic_rows(foil)
    return lines


def growth_note(first: float, distance: float, nj: int, goal: float) -> str:
    """Why the growth goal cannot be met: the least largest growth of any spacing from ``first`` over
    nj - 1 cells to ``distance`` is the uniform geometric ratio's (any other spreads it unevenly)."""
    cells = nj - 1
    reach = lambda r: first * (r ** cells - 1) / (r - 1)  # noqa: E731 (distance of geometric cells)
    lo, hi = 1.0 + 1e-12, 2.0
    for _ in range(200):  # bisection: reach grows with r
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if reach(mid) < distance else (lo, mid)
    needed = points_for_growth(first, distance, 1 + goal)
    return (f"Note: from a first cell of {first:g} over {cells} cells to {distance:g} chords the smallest possible "
            f"largest growth is {lo - 1:.4f} (every cell {lo:.4f} times the last), so the goal of <= {goal:g} cannot "
            f"be met at nj = {nj}: it needs nj >= {needed}. The anchor's 0.131 sits on the same bound; ours exceeds "
            "it where the trailing-edge lines run ahead of their layer (area smoothing at the concave corner).")


def outer_spacing_ratio(points: np.ndarray) -> float:
    """Smallest ratio over the grid lines of the spacing along the outer layer to that along the wall."""
    spacing = np.linalg.norm(np.diff(points[:, [0, -1]], axis=0), axis=-1)
    return float((spacing[:, 1] / spacing[:, 0]).min())


def elliptic_rows(foil) -> list[str]:
    """The elliptic solver on the same case (started from the hyperbolic grid), and its cost growth."""
    rows = ["| elliptic, NACA 0012 C-grid | solver | seconds (goal <= 2 at 350 x 100) | converged to 1e-8 | folded "
            "| max skew [deg] | wall orthogonality [deg] | first cell [chords] |", "|---|---|---:|---|---:|---:|---:|---:|"]
    sizes = [(176, 50), (350, 100), (700, 200)]  # 1400 x 400 and the LU beside it: benchmarks/elliptic.py
    times = []
    for ni, nj in sizes:
        start = time.perf_counter()
        result = airfoil_grid(foil, "C", ni=ni, nj=nj, first_cell=1.04e-5, farfield=15.0, method="elliptic")
        times.append(time.perf_counter() - start)
        r = result.report()
        note = next((n for n in result.notes if n.startswith("elliptic")), "")
        rows.append(f"| {ni} x {nj} | {note} | {times[-1]:.2f} | {note.startswith('elliptic:')} | {r['folded_cells']} | "
                    f"{r['max_skew_deg']:.2f} | {r['wall_orthogonality_max_deviation_deg']:.1e} | "
                    f"{r['first_cell_min']:.4e} - {r['first_cell_max']:.4e} |")
    n = np.array([a * b for a, b in sizes], float)
    slope = np.polyfit(np.log(n), np.log(times), 1)[0]
    rows += ["", f"Elliptic log-log slope of time against points: {slope:.2f} (anchor, quoted: 187 s for 350 x 100, "
             "not converged after 1020 iterations, max skew 31 deg)."]
    return rows


if __name__ == "__main__":
    print("\n".join(run()))
