"""3-D elliptic sliding faces benchmark: ``elliptic_3d(..., sliding=faces)`` against the same solve
with those faces fixed (the anchor the issue names: fixed side faces, the 3-D solver's behaviour
before sliding), measured side by side in the same run.

Cases: ``SLIDING_CASES`` of ``meshloom.examples.elliptic_3d_walls`` (a sheared unit box,
its sides imin/imax sliding; a sheared annulus sector with a jmin wall and sliding radial planes;
the sheared annulus with a jmin wall and its outer cylinder jmax sliding, a curved face; the
perturbed bump with a kmin wall and its four sides sliding), then the cases the issue names as
folding or poor with fixed sides: the twisted shell with walls kmax or kmin + kmax and the four
side faces sliding, the twisted shell with a kmin wall (fine with fixed sides), and the sheared
annulus with two walls meeting at an edge (jmin + kmin) with jmax and kmax sliding, at the first
cell 0.03 on both walls and at the initial heights (0.02 on jmin, 0.125 on kmin).

Side treatments, side by side: fixed (the anchor), sliding faces (edges and corners fixed),
sliding faces + edges (``sliding_edges=True``: the edges next to a sliding face slide along their
initial polyline, corners fixed) and the same with ``sliding_margin=0.3`` (each sliding point keeps
at least 0.3 of its initial index distance from its face's edges).

Per case and side treatment: the largest angle of a sliding face's first edge inward off the
face's discrete normal (``first_cells``, central differences of the face's points, so independent
of the solver; on the annulus' outer cylinder, whose points slide 1.4-1.8 cells around while its edges
stay, the face's cells next to its edges are so sheared that this normal is ~20 degrees off the
quads', to which the lines are perpendicular: the solver's ``sliding_angle_max_deg``), the wall
angle and first-cell error (the solver's figures), outer iterations, seconds (best of two on a
shared 2-core machine: noisy) and folded cells (a MeshingError when the solver cannot avoid one).
"""
from __future__ import annotations

import numpy as np

from meshloom import MeshingError
from meshloom.examples.elliptic_3d_walls import SLIDING_CASES, first_cells, sheared_annulus, twisted_shell
from meshloom.structured import elliptic_3d, grid_quality

from timing import best_of

SIDES = ("imin", "imax", "jmin", "jmax")
# name: (initial grid builder, walls, sliding faces, periodic flags, requested first cell)
HARD_CASES = {
    "twisted-shell kmax": (twisted_shell, ("kmax",), SIDES, (False, False, False), 0.0),
    "twisted-shell kmin+kmax": (twisted_shell, ("kmin", "kmax"), SIDES, (False, False, False), 0.025),
    "twisted-shell kmin": (twisted_shell, ("kmin",), SIDES, (False, False, False), 0.025),
    "sheared-annulus jmin+kmin": (sheared_annulus, ("jmin", "kmin"), ("jmax", "kmax"), (True, False, False), 0.03),
    "sheared-annulus jmin+kmin, initial heights": (sheared_annulus, ("jmin", "kmin"), ("jmax", "kmax"),
                                                   (True, False, False), 0.0),
}


def _side_angle(p, faces, periodic) -> float:
    return max(first_cells(p, f, periodic)["angle_deg"].max() for f in faces)


# label: (sliding faces, sliding edges, margin)
TREATMENTS = {
    "fixed (anchor)": (False, False, 0.0),
    "sliding faces": (True, False, 0.0),
    "faces + edges": (True, True, 0.0),
    "faces + edges, margin 0.3": (True, True, 0.3),
}


def _cells(p0, walls, faces, periodic, first_cell, slide: bool, edges: bool = False, margin: float = 0.0) -> str:
    def solve():
        return elliptic_3d(p0, periodic=periodic, walls=walls, first_cell=first_cell,
                           sliding=faces if slide else (), sliding_edges=edges, sliding_margin=margin,
                           max_iterations=300)
    try:
        seconds, r = best_of(solve, 2)
    except MeshingError as error:
        where = str(error).split(":")[0].replace("elliptic_3d ", "")
        return f"{where} | - | - | - | MeshingError"
    wall = f"{r.wall_angle_max_deg:.3f} / {100 * r.first_cell_max_error:.3f}" if walls else "-"
    folds = grid_quality(r.grid).summary["nonpositive_corner_jacobians"]
    solver = f" ({r.sliding_angle_max_deg:.1e})" if slide else ""
    return (f"{_side_angle(r.grid.points, faces, periodic):.3f}{solver} | {wall} | "
            f"{r.iterations}{'' if r.converged else ' (not converged)'} | {seconds:.2f} | {folds}")


def run() -> list[str]:
    lines = ["| case (walls; sliding) | points | initial side angle [deg] | sides | "
             "side angle [deg] (solver's, vs quads) | wall angle [deg] / first-cell error [%] | iterations | "
             "seconds | folded cells |",
             "|---|---:|---:|---|---:|---:|---:|---:|---:|"]
    for name, (build, walls, faces, periodic, first_cell) in {**SLIDING_CASES, **HARD_CASES}.items():
        p0 = build()
        label = f"{name} ({'+'.join(walls) or 'no wall'}; {'+'.join(faces)})"
        points = int(np.prod(p0.shape[:3]))
        before = _side_angle(p0, faces, periodic)
        for treatment, (slide, edges, margin) in TREATMENTS.items():
            lines.append(f"| {label} | {points:,} | {before:.1f} | {treatment} | "
                         + _cells(p0, walls, faces, periodic, first_cell, slide, edges, margin) + " |")
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
