"""3-D elliptic held walls: ``elliptic_3d(..., walls={face}, wall_control="hold", hold_layers=h)`` on
the cases of ``meshloom.structured.elliptic_3d_wall_examples`` (a twisted spherical-shell patch, a
sheared annulus with a periodic cut, a bumped plate's ``hyperbolic_3d`` grid leaned off its wall) and
two ``hyperbolic_3d`` grids of ``meshloom.structured.hyperbolic_examples`` (the sphere's latitude band
and the swept, tapered wing), held one layer deep (the shell and the bump also three). Per case: the
held first cells' largest angle off the wall's discrete normal (``first_cells``, the initial grid's,
since held), whether the held layers are bit-identical to the initial grid's, outer / BiCGSTAB
iterations to a relative residual of 1e-8, folded cells (a corner Jacobian of the wrong sign), and
the kinks of the solved points (off the boundary faces and beyond the held layers) before and after:
the largest and the mean turn of a grid line at a point (``line_turns``, degrees, all three index
directions).

The anchor measured side by side is the same solve without walls (interior control from the
initial grid, same tolerance). The ratio is not only what holding costs: the held layers shrink
the box of unknowns, and below 3,000 unknowns (the shell held three layers deep: 2,700) the box
is solved by one sparse LU rather than multigrid, so the linear iterations drop and the time per
iteration changes.
Times are the best of three runs on a shared 2-core machine, so noisy.
"""
from __future__ import annotations

import numpy as np

from meshloom.structured import elliptic_3d, grid_quality
from meshloom.structured import hyperbolic_examples as hx
from meshloom.structured.elliptic_3d_wall_examples import CASES, first_cells, line_turns, solved_points
from timing import best_of

_AXIS = {"imin": 0, "jmin": 1, "kmin": 2}


def _row(name, p0, face, periodic, layers) -> str:
    axis = _AXIS[face]
    t_hold, r = best_of(lambda: elliptic_3d(p0, periodic=periodic, walls={face}, wall_control="hold",
                                            hold_layers=layers, max_iterations=400), 3)
    t_plain, _ = best_of(lambda: elliptic_3d(p0, periodic=periodic, max_iterations=400), 3)
    p = r.grid.points
    kept = np.array_equal(np.take(p, range(layers + 1), axis=axis), np.take(p0, range(layers + 1), axis=axis))
    solved = solved_points(p0.shape, face, layers, periodic)
    before, after = line_turns(p0, periodic)[solved], line_turns(p, periodic)[solved]
    points = int(np.prod(p0.shape[:3]))
    return (f"| {name} ({face}) | {points:,} | {layers} | {first_cells(p0, face, periodic)['angle_deg'].max():.1f} | "
            f"{'yes' if kept else 'no'} | {r.iterations} / {r.linear_iterations} | {r.residual:.1e} | "
            f"{grid_quality(r.grid).summary['nonpositive_corner_jacobians']} | "
            f"{before.max():.2f} -> {after.max():.2f} | {before.mean():.3f} -> {after.mean():.3f} | "
            f"{t_hold:.2f} | {t_plain:.2f} | {t_hold / t_plain:.2f} |")


def run() -> list[str]:
    lines = ["| case (held wall) | points | layers | held wall angle [deg] | held layers bit-identical | "
             "outer / BiCGSTAB iterations | residual | folded cells | max line turn [deg] before -> after | "
             "mean line turn [deg] before -> after | hold [s] | anchor: no walls [s] | ratio |",
             "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, (build, face, periodic, _) in CASES.items():
        for layers in (1, 3) if name != "sheared-annulus" else (1,):
            lines.append(_row(name, build(), face, periodic, layers))
    lines.append(_row("sphere-band", hx.sphere_band().points, "kmin", (True, False, False), 1))
    lines.append(_row("wing", hx.wing().points, "kmin", (True, False, False), 1))
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
