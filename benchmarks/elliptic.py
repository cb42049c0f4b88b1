"""Elliptic-solver benchmark (issue 3): NACA 0012 C-grid, first cell 1.04e-5 chord, farfield 15
chords, started from the hyperbolic grid. Method: each configuration is timed once around the
`elliptic()` call alone (the hyperbolic start grid is built before the clock starts), on a shared
machine, so times are noisy; the figures that do not depend on the machine (iterations, residual,
folds, wall orthogonality, first-cell error) are exact. Rows: Hilgenstock-White wall control (the
default) against the held first line, Thomas-Middlecoff interior control, a sliding farfield; the
cost growth of the multigrid linear solver (the default) and of the sparse LU when ni and nj double
(log-log slope of time against points); and both solvers on plain Winslow annulus grids. The anchor is the figure the issue quotes
for a widely used open-source generator on this case (187 s, not converged after 1020 iterations,
max skew 31 deg); that tool is not installable here, so it is quoted, not re-measured."""
from __future__ import annotations

import time

import numpy as np

from meshloom import MeshingError
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.structured import elliptic, grid_quality

FIRST_CELL = 1.04e-5


def _start(ni, nj):
    g = airfoil_grid(naca("0012"), "C", ni, nj, FIRST_CELL, 15.0)
    return g.grid, g.cuts[0][0][1] + 1


def _timed(grid, **kw):
    kw.setdefault("smoothing_passes", (5, 0))  # as airfoil_grid runs it (Q not smoothed along xi)
    start = time.perf_counter()
    r = elliptic(grid, **kw)
    return time.perf_counter() - start, r


def _row(label, seconds, r):
    q = grid_quality(r.grid)
    return (f"| {label} | {seconds:.2f} | {r.iterations} | {r.residual:.1e} | {r.converged} | {int(q.folded)} | "
            f"{r.wall_angle_max_deg:.1e} | {100 * r.first_cell_max_error:.1e} |")


def run() -> list[str]:
    grid, wake = _start(350, 100)
    base = dict(wake_points=wake, first_cell=FIRST_CELL)
    lines = ["| NACA 0012 C-grid 350 x 100, elliptic | seconds (goal <= 2; anchor, quoted: 187) | outer iterations | "
             "residual | converged to 1e-8 | folded | wall orthogonality [deg] (goal <= 0.5) | first-cell error [%] "
             "(goal <= 1) |", "|---|---:|---:|---:|---|---:|---:|---:|"]
    for label, kw in (("Hilgenstock-White wall control (default)", {}),
                      ("first line held on the normals", dict(wall_control="hold")),
                      ("Hilgenstock-White + Thomas-Middlecoff interior", dict(interior_control="thomas-middlecoff")),
                      ("Hilgenstock-White + sliding farfield", dict(sliding=("j_max",)))):
        try:
            lines.append(_row(label, *_timed(grid, **base, **kw)))
        except MeshingError as error:
            lines.append(f"| {label} | failed: {error} | | | | | | |")

    # Cost growth on the airfoil C-grid when ni and nj double, multigrid (the default) beside the
    # sparse LU (nested-dissection order), each size timed once around elliptic() alone.
    sizes = [(176, 50), (350, 100), (700, 200), (1400, 400)]
    mg_times, lu_times = [], []
    lines += ["", "| NACA 0012 C-grid, ni x nj | points | multigrid [s] | outer iterations | BiCGSTAB iterations per "
              "solve | multigrid kept | direct LU [s] | outer iterations | LU factorizations |",
              "|---|---:|---:|---:|---:|---|---:|---:|---:|"]
    for ni, nj in sizes:
        g, w = _start(ni, nj)
        tm, rm = _timed(g, wake_points=w, first_cell=FIRST_CELL)
        td, rd = _timed(g, wake_points=w, first_cell=FIRST_CELL, linear_solver="direct")
        mg_times.append(tm)
        lu_times.append(td)
        lines.append(f"| {ni} x {nj} | {ni * nj:,} | {tm:.2f} | {rm.iterations} | "
                     f"{rm.krylov_iterations / (2 * rm.iterations):.1f} | {rm.multigrid} | {td:.2f} | {rd.iterations} | "
                     f"{rd.factorizations} |")
    n = np.log(np.array([a * b for a, b in sizes], float))
    lines += ["", f"Log-log slope of time against points: multigrid {np.polyfit(n, np.log(mg_times), 1)[0]:.2f}, "
              f"direct LU {np.polyfit(n, np.log(lu_times), 1)[0]:.2f}; N log N shows "
              f"{np.polyfit(n, n + np.log(n), 1)[0]:.2f} over these sizes (1.0 = linear)."]

    lines += ["", "| plain Winslow annulus (radii 1, 4), ni x nj | direct [s] | multigrid [s] | BiCGSTAB iterations per "
              "solve | multigrid kept |", "|---|---:|---:|---:|---|"]
    from math import pi
    mg_t, lu_t, pts = [], [], []
    for ni, nj in ((129, 49), (257, 97), (513, 193)):
        t = -2 * pi * (np.arange(ni) % (ni - 1)) / (ni - 1)
        s = np.linspace(0, 1, nj)
        T, S = np.meshgrid(t, s, indexing="ij")
        T = T + 0.15 * np.sin(3 * T) * S * (1 - S)
        p = np.stack([(1 + 3 * S ** 2) * np.cos(T), (1 + 3 * S ** 2) * np.sin(T)], axis=-1)
        kw = dict(periodic_i=True, wall_control=False, interior_control=False)
        td, _ = _timed(p, **kw)
        tm, rm = _timed(p, linear_solver="multigrid", **kw)
        lu_t.append(td)
        mg_t.append(tm)
        pts.append(ni * nj)
        lines.append(f"| {ni} x {nj} | {td:.2f} | {tm:.2f} | {rm.krylov_iterations / (2 * rm.iterations):.1f} | "
                     f"{rm.multigrid} |")
    n = np.log(np.array(pts, float))
    lines += ["", f"Annulus log-log slopes: direct {np.polyfit(n, np.log(lu_t), 1)[0]:.2f}, multigrid "
              f"{np.polyfit(n, np.log(mg_t), 1)[0]:.2f}."]
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
