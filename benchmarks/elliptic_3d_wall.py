"""3-D elliptic wall control benchmark: ``elliptic_3d(..., walls={face}, first_cell=...)`` on the
cases of ``meshloom.examples.elliptic_3d_walls`` (a twisted spherical-shell patch, a
sheared cylindrical annulus with a periodic cut, a grid marched by ``hyperbolic_3d`` off a bumped
plate and then leaned), each asked for a first cell 25-50 % away from the initial grid's, and the
shell at 25^3 and 33^3 points (first cell scaled with the spacing, asked 25 % higher). Per case: the largest angle of a wall
point's first-cell edge off the wall's discrete normal and the largest first-cell height error,
before and after (measured by ``first_cells``, independently of the solver's own figures), outer
/ BiCGSTAB iterations to a relative residual of 1e-8, folded cells (cells with a corner Jacobian
of the wrong sign) and the time.

The issue's anchor (a widely used open-source generator's elliptic solver) does not run here; the
anchor measured side by side is the same solve without wall control (interior control from the
initial grid, same tolerance), which keeps the initial lean: the ratio is what wall control costs.
Times are the best of three runs on a shared 2-core machine, so noisy.
"""
from __future__ import annotations

import numpy as np

from meshloom.examples.elliptic_3d_walls import CASES, first_cells, twisted_shell
from meshloom.structured import elliptic_3d, grid_quality

from timing import best_of


def _row(name, p0, face, periodic, first_cell) -> str:
    before = first_cells(p0, face, periodic)
    t_wall, r = best_of(lambda: elliptic_3d(p0, periodic=periodic, walls={face}, first_cell=first_cell,
                                            max_iterations=400), 3)
    t_plain, plain = best_of(lambda: elliptic_3d(p0, periodic=periodic, max_iterations=400), 3)
    after, kept = first_cells(r.grid.points, face, periodic), first_cells(plain.grid.points, face, periodic)
    err = lambda m: 100 * np.abs(m["height"] / first_cell - 1).max()  # noqa: E731
    points = int(np.prod(p0.shape[:3]))
    return (f"| {name} ({face}) | {points:,} | {before['angle_deg'].max():.1f} / {err(before):.1f} | "
            f"{after['angle_deg'].max():.3f} / {err(after):.3f} | {r.iterations} / {r.linear_iterations} | "
            f"{r.residual:.1e} | {grid_quality(r.grid).summary['nonpositive_corner_jacobians']} | "
            f"{t_wall:.2f} | {t_plain:.2f} "
            f"({kept['angle_deg'].max():.1f} deg) | {t_wall / t_plain:.1f} |")


def run() -> list[str]:
    lines = ["| case (wall) | points | before: wall angle [deg] / first-cell error [%] | after: angle / error | "
             "outer / BiCGSTAB iterations | residual | folded cells | wall control [s] | "
             "anchor: no wall control [s] (its wall angle) | ratio |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, (build, face, periodic, first_cell) in CASES.items():
        lines.append(_row(name, build(), face, periodic, first_cell))
    for n in (25, 33):  # the shell with its first cell scaled with the spacing
        first = 0.02 * 16 / (n - 1)
        lines.append(_row(f"twisted-shell {n}^3", twisted_shell(n, n, first_cell=first), "kmin",
                          (False, False, False), 1.25 * first))
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
